//! Evenly spaced sample clouds of analytic surfaces with outward unit normals, shared by tests,
//! benches and the example clouds.
//!
//! - sphere and hemisphere: the Fibonacci (golden-angle) spiral lattice, whose points have equal
//!   area shares on the sphere (Gonzalez 2010, "Measurement of areas on a sphere using Fibonacci
//!   and latitude-longitude lattices");
//! - torus and cylinder: rings of constant arc-length spacing, ring `k` rotated by `k` times the
//!   golden fraction of its own step so neighbouring rings interleave (hexagon-like spacing);
//! - disc: Vogel's sunflower spiral (r = R sqrt(i / n), golden-angle turns; Vogel 1979).
//!
//! All samplers are deterministic. [`flip_normals`] flips a pseudo-random subset of normals
//! (SplitMix64 hashing of the index) for orientation-repair tests.

use deep_trails::mesh::OrientedCloud;
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// The golden angle in radians, pi (3 - sqrt 5).
const GOLDEN_ANGLE: f64 = 2.399_963_229_728_653;
/// Fractional part of the golden ratio.
const GOLDEN_FRACTION: f64 = 0.618_033_988_749_895;

/// Hexagonal lattice spacing for `n` points on area `area`: s = sqrt(2 A / (sqrt 3 n)).
pub fn hex_spacing(area: f64, n: usize) -> f64 {
    (2.0 * area / (3f64.sqrt() * n as f64)).sqrt()
}

/// `n` points on a sphere of `radius` centred at the origin (Fibonacci lattice, Gonzalez 2010).
pub fn sphere(n: usize, radius: f64) -> OrientedCloud {
    let mut cloud = OrientedCloud::default();
    for i in 0..n {
        let z = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
        let rho = (1.0 - z * z).max(0.0).sqrt();
        let phi = GOLDEN_ANGLE * i as f64;
        let nrm = DVec3::new(rho * phi.cos(), rho * phi.sin(), z);
        cloud.points.push(nrm * radius);
        cloud.normals.push(nrm);
    }
    cloud
}

/// About `n` points on the upper half (z >= 0) of a sphere of `radius`: the z > 0 half of a
/// 2n-point Fibonacci lattice plus a ring of points on the rim circle z = 0 at the same spacing.
pub fn hemisphere(n: usize, radius: f64) -> OrientedCloud {
    let full = sphere(2 * n, radius);
    let mut cloud = OrientedCloud::default();
    for (p, nrm) in full.points.iter().zip(&full.normals) {
        if p.z > 0.0 {
            cloud.points.push(*p);
            cloud.normals.push(*nrm);
        }
    }
    let s = hex_spacing(4.0 * PI * radius * radius, 2 * n);
    let m = (TAU * radius / s).round().max(3.0) as usize;
    for k in 0..m {
        let a = TAU * k as f64 / m as f64;
        let nrm = DVec3::new(a.cos(), a.sin(), 0.0);
        cloud.points.push(nrm * radius);
        cloud.normals.push(nrm);
    }
    cloud
}

/// About `n` points on a torus about the z axis with major radius `major` and tube radius
/// `minor`; surface area 4 pi^2 R r.
pub fn torus(n: usize, major: f64, minor: f64) -> OrientedCloud {
    let s = hex_spacing(4.0 * PI * PI * major * minor, n);
    let rings = ((TAU * minor) / (s * 3f64.sqrt() / 2.0)).round().max(3.0) as usize;
    let mut cloud = OrientedCloud::default();
    for k in 0..rings {
        let v = TAU * k as f64 / rings as f64;
        let circle = major + minor * v.cos();
        let m = (TAU * circle / s).round().max(3.0) as usize;
        let shift = (k as f64 * GOLDEN_FRACTION).fract();
        for j in 0..m {
            let u = TAU * (j as f64 + shift) / m as f64;
            let nrm = DVec3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
            let centre = DVec3::new(major * u.cos(), major * u.sin(), 0.0);
            cloud.points.push(centre + nrm * minor);
            cloud.normals.push(nrm);
        }
    }
    cloud
}

/// About `n` points on the open lateral surface of a vertical cylinder of `radius` and
/// `height` (z from 0 to height), outward radial normals; area 2 pi r h.
pub fn cylinder(n: usize, radius: f64, height: f64) -> OrientedCloud {
    let s = hex_spacing(TAU * radius * height, n);
    let m = (TAU * radius / s).round().max(3.0) as usize;
    let rows = (height / (s * 3f64.sqrt() / 2.0)).round().max(1.0) as usize;
    let mut cloud = OrientedCloud::default();
    for k in 0..=rows {
        let z = height * k as f64 / rows as f64;
        let shift = 0.5 * (k % 2) as f64;
        for j in 0..m {
            let u = TAU * (j as f64 + shift) / m as f64;
            let nrm = DVec3::new(u.cos(), u.sin(), 0.0);
            cloud.points.push(nrm * radius + DVec3::Z * z);
            cloud.normals.push(nrm);
        }
    }
    cloud
}

/// About `n` points on a flat disc of `radius` in the plane z = `height`, normals +z: a Vogel
/// spiral filling radius R - s/2 plus a rim ring at R with the same spacing s.
pub fn disc(n: usize, radius: f64, height: f64) -> OrientedCloud {
    let s = hex_spacing(PI * radius * radius, n);
    let rim = (TAU * radius / s).round().max(3.0) as usize;
    let inner = n.saturating_sub(rim).max(1);
    let fill = radius - 0.5 * s;
    let mut cloud = OrientedCloud::default();
    for i in 0..inner {
        let r = fill * ((i as f64 + 0.5) / inner as f64).sqrt();
        let a = GOLDEN_ANGLE * i as f64;
        cloud
            .points
            .push(DVec3::new(r * a.cos(), r * a.sin(), height));
        cloud.normals.push(DVec3::Z);
    }
    for k in 0..rim {
        let a = TAU * k as f64 / rim as f64;
        cloud
            .points
            .push(DVec3::new(radius * a.cos(), radius * a.sin(), height));
        cloud.normals.push(DVec3::Z);
    }
    cloud
}

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a well-mixed 64-bit hash of `x`.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Flip each normal with probability `share` (pseudo-random by index and `seed`); returns how
/// many were flipped.
pub fn flip_normals(cloud: &mut OrientedCloud, share: f64, seed: u64) -> usize {
    let mut flipped = 0;
    for (i, n) in cloud.normals.iter_mut().enumerate() {
        let u = (splitmix64(seed ^ splitmix64(i as u64)) >> 11) as f64 / (1u64 << 53) as f64;
        if u < share {
            *n = -*n;
            flipped += 1;
        }
    }
    flipped
}
