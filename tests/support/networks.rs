//! Synthetic fields for the network tests: exact Steiner trees rasterised as tubes.

use deep_trails::trails::network::CueSite;
use glam::{DQuat, DVec3};

/// Voxel size of the synthetic fields (metres).
pub const VOXEL: f64 = 0.01;
/// Grid corner of the synthetic fields (metres); deliberately not the origin.
pub const ORIGIN: DVec3 = DVec3::new(-0.3, 0.2, 1.0);

/// A tree layout in voxel coordinates: segments and terminal (cue) points.
#[derive(Clone, Debug)]
pub struct Layout {
    pub segments: Vec<(DVec3, DVec3)>,
    pub terminals: Vec<DVec3>,
}

impl Layout {
    /// Total segment length (voxels).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|(a, b)| a.distance(*b)).sum()
    }

    /// The layout rotated by `q` about the origin, then moved by `centre`.
    pub fn placed(&self, q: DQuat, centre: DVec3) -> Layout {
        let f = |p: DVec3| q * p + centre;
        Layout {
            segments: self.segments.iter().map(|(a, b)| (f(*a), f(*b))).collect(),
            terminals: self.terminals.iter().map(|p| f(*p)).collect(),
        }
    }

    /// Cue sites at the terminals (world coordinates), `radius` in voxels.
    pub fn cues(&self, radius: f64) -> Vec<CueSite> {
        self.terminals
            .iter()
            .map(|p| CueSite::new(ORIGIN + *p * VOXEL, radius * VOXEL))
            .collect()
    }
}

/// The Steiner minimal tree of an equilateral triangle of side `a`, centred on the origin in
/// the xy plane: three spokes of length a / sqrt 3 meeting at 120 degrees. Length sqrt(3) a.
pub fn triangle(a: f64) -> Layout {
    let r = a / 3f64.sqrt();
    let terminals: Vec<DVec3> = (0..3)
        .map(|k| {
            let t = 0.3 + k as f64 * std::f64::consts::TAU / 3.0;
            DVec3::new(t.cos(), t.sin(), 0.0) * r
        })
        .collect();
    Layout {
        segments: terminals.iter().map(|t| (DVec3::ZERO, *t)).collect(),
        terminals,
    }
}

/// The Steiner minimal tree of a square of side `a` (the double-Y), centred on the origin in
/// the xy plane. Length (1 + sqrt 3) a; Steiner points a (1 - 1/sqrt 3) apart.
pub fn square(a: f64) -> Layout {
    let h = a / 2.0;
    let sx = h - a / (2.0 * 3f64.sqrt());
    let (s1, s2) = (DVec3::new(-sx, 0.0, 0.0), DVec3::new(sx, 0.0, 0.0));
    let t = [
        DVec3::new(-h, -h, 0.0),
        DVec3::new(-h, h, 0.0),
        DVec3::new(h, -h, 0.0),
        DVec3::new(h, h, 0.0),
    ];
    Layout {
        segments: vec![(s1, t[0]), (s1, t[1]), (s2, t[2]), (s2, t[3]), (s1, s2)],
        terminals: t.to_vec(),
    }
}

/// Orientations the tests place layouts in: axis-aligned, in-plane 22.5 degrees (the worst case
/// for voxel-step weights), tilted, and arbitrary oblique 3D rotations.
pub fn orientations() -> Vec<(&'static str, DQuat)> {
    vec![
        ("axis-aligned", DQuat::IDENTITY),
        (
            "in-plane 22.5 deg",
            DQuat::from_rotation_z(22.5f64.to_radians()),
        ),
        (
            "tilted 35 deg about x",
            DQuat::from_rotation_x(35f64.to_radians()),
        ),
        (
            "oblique (1,2,3) 1.1 rad",
            DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 1.1),
        ),
        (
            "oblique (-2,1,0.5) 2.3 rad",
            DQuat::from_axis_angle(DVec3::new(-2.0, 1.0, 0.5).normalize(), 2.3),
        ),
        (
            "oblique euler 0.7/0.9/0.4",
            DQuat::from_euler(glam::EulerRot::ZXY, 0.7, 0.9, 0.4),
        ),
    ]
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Rasterise tubes of Gaussian profile `exp(-(d / radius)^2)` around the segments (voxel
/// coordinates) on a grid of `dims`, plus cue peaks of height `peak` and radius 1.5 voxels at
/// the terminals (so that the threshold has to look away from them).
pub fn rasterise(layout: &Layout, dims: [usize; 3], radius: f64, peak: f32) -> Vec<f32> {
    let mut field = vec![0.0f32; dims[0] * dims[1] * dims[2]];
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let p = DVec3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5);
                let d = layout
                    .segments
                    .iter()
                    .map(|(a, b)| segment_distance(p, *a, *b))
                    .fold(f64::INFINITY, f64::min);
                let mut v = (-(d / radius).powi(2)).exp();
                for t in &layout.terminals {
                    v += peak as f64 * (-(p.distance(*t) / 1.5).powi(2)).exp();
                }
                field[x + dims[0] * (y + dims[1] * z)] = v as f32;
            }
        }
    }
    field
}

/// A cube grid of `n` voxels a side, 1 m voxels, corner at the origin: the frame of the
/// hand-drawn masks and skeletons of the network-analysis tests.
pub fn unit_cube_grid(n: usize) -> deep_trails::trails::network::grid::Grid {
    deep_trails::trails::network::grid::Grid {
        dims: [n, n, n],
        origin: DVec3::ZERO,
        voxel_size: 1.0,
    }
}
