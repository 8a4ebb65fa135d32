//! Speed: analysing a 96 x 96 x 32 field (the prototype's grid, physarum.md §9) must take well
//! under a second.

mod network_support;

use std::time::Instant;

use deep_trails::trails::network::{NetworkParams, analyse};
use glam::{DQuat, DVec3};
use network_support::{ORIGIN, VOXEL, rasterise, triangle};

#[test]
fn a_96x96x32_triangle_field_analyses_well_under_a_second() {
    let dims = [96, 96, 32];
    // The prototype's triangle: side 60 voxels at mid-height, tubes ~3 voxels wide.
    let layout = triangle(60.0).placed(DQuat::from_rotation_z(0.1), DVec3::new(48.2, 47.9, 16.1));
    let field = rasterise(&layout, dims, 3.0, 20.0);
    let cues = layout.cues(2.0);
    let params = NetworkParams::default();
    // Best of three, after one warm-up run (page faults, lazy allocations).
    analyse(&field, dims, ORIGIN, VOXEL, &cues, &params).unwrap();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        let r = analyse(&field, dims, ORIGIN, VOXEL, &cues, &params).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        assert!(r.cues_connected);
        assert_eq!(r.junctions, 1);
    }
    eprintln!("analyse 96x96x32: best {best:.3} s");
    assert!(best < 0.5, "analysis took {best:.3} s");
}
