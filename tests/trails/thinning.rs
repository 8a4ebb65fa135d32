//! Tests of `trails::network::thinning` (3D thinning of a binary mask to a one-voxel-wide curve
//! skeleton).

use deep_trails::trails::network::grid::{Grid, OFFSETS26};
use deep_trails::trails::network::mask::label_components;
use deep_trails::trails::network::thinning::*;
use glam::DVec3;

fn degrees(mask: &[bool], g: &Grid) -> Vec<usize> {
    (0..mask.len())
        .filter(|&i| mask[i])
        .map(|i| {
            OFFSETS26
                .iter()
                .filter(|&&o| g.neighbour(g.coords(i), o).is_some_and(|j| mask[j]))
                .count()
        })
        .collect()
}

#[test]
fn a_thick_ring_thins_to_a_closed_curve() {
    // Torus: major radius 9, minor radius 2.6 voxels; it has one tunnel, which a
    // topology-preserving thinning must keep as a closed one-voxel curve.
    let g = Grid {
        dims: [28, 28, 12],
        origin: DVec3::ZERO,
        voxel_size: 1.0,
    };
    let c = DVec3::new(14.0, 14.0, 6.0);
    let mut mask: Vec<bool> = (0..g.len())
        .map(|i| {
            let p = Grid::centre(g.coords(i)) - c;
            let ring = (p.x.hypot(p.y) - 9.0).hypot(p.z);
            ring < 2.6
        })
        .collect();
    let before = mask.iter().filter(|m| **m).count();
    thin(&mut mask, g.dims);
    let after = mask.iter().filter(|m| **m).count();
    assert!(after < before / 10, "{after} of {before} voxels left");
    let (_, sizes) = label_components(&mask, &g);
    assert_eq!(sizes.len(), 2, "one component");
    let deg = degrees(&mask, &g);
    assert!(deg.iter().all(|&d| d == 2), "a closed curve: {deg:?}");
    // Its length is about the ring's circumference (2 pi 9 = 56.5).
    assert!((45..=70).contains(&after), "{after}");
}

#[test]
fn an_anchor_off_the_axis_stays_on_the_skeleton() {
    let g = Grid {
        dims: [30, 11, 11],
        origin: DVec3::ZERO,
        voxel_size: 1.0,
    };
    let mut mask: Vec<bool> = (0..g.len())
        .map(|i| {
            let p = Grid::centre(g.coords(i));
            (3.0..27.0).contains(&p.x) && (p.y - 5.5).hypot(p.z - 5.5) < 3.2
        })
        .collect();
    let anchor = g.index(14, 5, 8);
    assert!(mask[anchor]);
    thin_anchored(&mut mask, g.dims, &[anchor]);
    assert!(mask[anchor]);
    let (_, sizes) = label_components(&mask, &g);
    assert_eq!(sizes.len(), 2, "one component");
    let deg = degrees(&mask, &g);
    assert_eq!(deg.iter().filter(|&&d| d == 1).count(), 3, "{deg:?}");
}

#[test]
fn a_thick_bar_thins_to_a_centred_line_and_is_deterministic() {
    let g = Grid {
        dims: [30, 11, 11],
        origin: DVec3::ZERO,
        voxel_size: 1.0,
    };
    let make = || -> Vec<bool> {
        (0..g.len())
            .map(|i| {
                let p = Grid::centre(g.coords(i));
                (3.0..27.0).contains(&p.x) && (p.y - 5.5).hypot(p.z - 5.5) < 3.2
            })
            .collect()
    };
    let mut a = make();
    thin(&mut a, g.dims);
    let mut b = make();
    thin(&mut b, g.dims);
    assert_eq!(a, b);
    let deg = degrees(&a, &g);
    assert_eq!(
        deg.iter().filter(|&&d| d == 1).count(),
        2,
        "two ends: {deg:?}"
    );
    assert!(deg.iter().all(|&d| d <= 2));
    for i in (0..a.len()).filter(|&i| a[i]) {
        let p = Grid::centre(g.coords(i));
        assert!((p.y - 5.5).hypot(p.z - 5.5) <= 1.5, "off-axis voxel at {p}");
    }
    let (_, sizes) = label_components(&a, &g);
    assert_eq!(sizes.len(), 2);
}
