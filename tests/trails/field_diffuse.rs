//! Tests of `field::diffuse` (diffusion fused with evaporation, on 6-, 18- or 26-neighbour
//! stencils).

use deep_trails::field::grid::{Boundary, VoxelField};

use deep_trails::field::diffuse::*;
use glam::Vec3;

fn field(n: usize, b: Boundary) -> VoxelField {
    VoxelField::new([n, n + 1, n + 2], 1.0, Vec3::ZERO, b)
}

fn noisy(f: &mut VoxelField) {
    let mut r = deep_trails::sim::StreamRng::new(3, 0, 0);
    for v in f.values_mut() {
        *v = r.f32() * 10.0;
    }
}

#[test]
fn closed_conserves_for_every_stencil() {
    for stencil in [Stencil::N6, Stencil::N18, Stencil::N26] {
        let d = Diffuse {
            stencil,
            evaporation: 0.0,
            face: 1.0,
            edge: 0.5,
            corner: 0.25,
            ..Default::default()
        };
        let mut f = field(9, Boundary::Closed);
        noisy(&mut f);
        let t0 = f.total();
        for _ in 0..50 {
            f.diffuse(d.coefficients());
        }
        let rel = (f.total() - t0).abs() / t0;
        assert!(rel < 1e-6, "{stencil:?}: relative drift {rel}");
    }
}

#[test]
fn periodic_conserves_and_absorbing_loses() {
    let d = Diffuse {
        evaporation: 0.0,
        ..Default::default()
    };
    let mut p = field(7, Boundary::Periodic);
    noisy(&mut p);
    let mut a = field(7, Boundary::Absorbing);
    a.values_mut().copy_from_slice(p.values());
    let t0 = p.total();
    for _ in 0..30 {
        p.diffuse(d.coefficients());
        a.diffuse(d.coefficients());
    }
    assert!((p.total() - t0).abs() / t0 < 1e-6);
    assert!(a.total() < 0.9 * t0);
}

#[test]
fn evaporation_scales_total_exactly() {
    let e = 0.07;
    let d = Diffuse {
        evaporation: e,
        ..Default::default()
    };
    let mut f = field(8, Boundary::Closed);
    noisy(&mut f);
    for _ in 0..20 {
        let t0 = f.total();
        f.diffuse(d.coefficients());
        let ratio = f.total() / t0;
        assert!((ratio - (1.0 - e as f64)).abs() < 1e-6, "ratio {ratio}");
    }
}

#[test]
fn impulse_spreads_identically_along_axes() {
    for stencil in [Stencil::N6, Stencil::N18, Stencil::N26] {
        let d = Diffuse {
            stencil,
            evaporation: 0.0,
            edge: 0.7,
            corner: 0.3,
            ..Default::default()
        };
        let n = 21;
        let mut f = VoxelField::new([n, n, n], 1.0, Vec3::ZERO, Boundary::Closed);
        let c = n / 2;
        let i = f.index(c, c, c);
        f.values_mut()[i] = 1000.0;
        for _ in 0..6 {
            f.diffuse(d.coefficients());
        }
        for k in 1..=7 {
            let vx = f.values()[f.index(c + k, c, c)];
            let vy = f.values()[f.index(c, c + k, c)];
            let vz = f.values()[f.index(c, c, c + k)];
            let tol = 1e-6 * vx.abs().max(1e-30);
            assert!(
                (vx - vy).abs() <= tol && (vx - vz).abs() <= tol,
                "{stencil:?} k={k}: {vx} {vy} {vz}"
            );
            let dxy = f.values()[f.index(c + k, c + 1, c)];
            let dyz = f.values()[f.index(c, c + k, c + 1)];
            let dzx = f.values()[f.index(c + 1, c, c + k)];
            assert!(
                (dxy - dyz).abs() <= 1e-6 * dxy.abs().max(1e-30)
                    && (dxy - dzx).abs() <= 1e-6 * dxy.abs().max(1e-30)
            );
        }
    }
}

#[test]
fn unit_rate_equal_weights_is_the_27_mean() {
    let d = Diffuse {
        evaporation: 0.0,
        ..Default::default()
    };
    let mut f = VoxelField::new([5, 5, 5], 1.0, Vec3::ZERO, Boundary::Periodic);
    noisy(&mut f);
    let before = f.values().to_vec();
    f.diffuse(d.coefficients());
    let (x, y, z) = (2usize, 2usize, 2usize);
    let mut s = 0.0;
    for dz in -1i64..=1 {
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                s += before[f.index(
                    (x as i64 + dx) as usize,
                    (y as i64 + dy) as usize,
                    (z as i64 + dz) as usize,
                )];
            }
        }
    }
    let got = f.values()[f.index(x, y, z)];
    assert!((got - s / 27.0).abs() < 1e-5, "{got} vs {}", s / 27.0);
}

/// Steady field of a unit point source at the centre voxel of a 33^3 absorbing grid under
/// `d` (300 steps: 0.9^300 of the start is left), and the ratios of its values at pairs of
/// lattice offsets at the same distance from the source, an axis and an off-axis direction:
/// (3,0,0)/(2,2,1), (5,0,0)/(4,3,0), (6,0,0)/(4,4,2), (7,0,0)/(6,3,2) (off-axis over axis).
fn point_source_ratios(d: &Diffuse) -> [f32; 4] {
    let n = 33;
    let mut f = VoxelField::new([n; 3], 1.0, Vec3::ZERO, Boundary::Absorbing);
    let c = n / 2;
    let centre = f.index(c, c, c);
    for _ in 0..300 {
        f.values_mut()[centre] += 1.0;
        f.diffuse(d.coefficients());
    }
    let at = |o: [usize; 3]| f.values()[f.index(c + o[0], c + o[1], c + o[2])];
    [
        ([3, 0, 0], [2, 2, 1]),
        ([5, 0, 0], [4, 3, 0]),
        ([6, 0, 0], [4, 4, 2]),
        ([7, 0, 0], [6, 3, 2]),
    ]
    .map(|(axis, off)| at(off) / at(axis))
}

#[test]
fn isotropic_weights_give_a_round_steady_field() {
    // Faces 14, edges 3, corners 1: the 27-point Laplacian whose leading error term is
    // isotropic (sum w x^4 = 3 sum w x^2 y^2; Patra & Karttunen 2006, Numer. Methods Partial
    // Differ. Equ. 22, 936): the steady field of a point source under diffusion and
    // evaporation depends on the distance only, to 2 % from 3 voxels out.
    let iso = Diffuse {
        face: 14.0,
        edge: 3.0,
        corner: 1.0,
        ..Default::default()
    };
    let r = point_source_ratios(&iso);
    assert!(r.iter().all(|x| (x - 1.0).abs() < 0.02), "{r:?}");
    // Equal weights (the 3x3x3 mean) put 8-20 % more off the axes at the same distance:
    // trails along diagonals spread their field farther than along axes.
    let mean = Diffuse {
        face: 1.0,
        edge: 1.0,
        corner: 1.0,
        ..Default::default()
    };
    let r = point_source_ratios(&mean);
    assert!(r.iter().all(|x| *x > 1.05), "{r:?}");
}

#[test]
fn decay_flushes_to_zero_below_the_smallest_normal_float() {
    // A closed field of equal values under evaporation alone decays by `keep` per sweep,
    // exactly (every neighbour sum cancels: the diffusion adds w (s - n u) = 0). From 1e-36
    // at keep 0.5 it passes below f32::MIN_POSITIVE (1.18e-38) after 7 sweeps (1e-36 / 2^7 =
    // 7.8e-39): the sweep flushes such values to zero instead of keeping subnormals, and
    // leaves normal values as IEEE arithmetic gives them.
    let mut f = field(6, Boundary::Closed);
    f.values_mut().iter_mut().for_each(|v| *v = 1e-36);
    let d = Diffuse {
        stencil: Stencil::N26,
        evaporation: 0.5,
        ..Default::default()
    };
    let mut want = 1e-36f32;
    for sweep in 1..=8 {
        f.diffuse(d.coefficients());
        want *= 0.5;
        let expect = if want < f32::MIN_POSITIVE { 0.0 } else { want };
        assert!(
            f.values().iter().all(|&v| v == expect),
            "sweep {sweep}: want {expect:e}, got {:e}..{:e}",
            f.values().iter().cloned().fold(f32::INFINITY, f32::min),
            f.values().iter().cloned().fold(0.0, f32::max)
        );
    }
    assert!(f.values().iter().all(|&v| v == 0.0));
}
