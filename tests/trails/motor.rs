//! Tests of `trails::motor` (`Move(...)`).

use deep_trails::field::VoxelField;
use deep_trails::sim::StreamRng;
use deep_trails::trails::agent::Occupancy;
use glam::Vec3;

use deep_trails::field::Boundary;
use deep_trails::trails::motor::*;

#[test]
fn blocked_by_an_occupied_voxel_and_by_walls() {
    let f = VoxelField::new([5, 5, 5], 1.0, Vec3::ZERO, Boundary::Closed);
    let mut occ = Occupancy::new(f.len());
    let a = Vec3::new(1.5, 1.5, 1.5);
    let b = Vec3::new(2.5, 1.5, 1.5);
    occ.set(f.index_of(a).unwrap());
    occ.set(f.index_of(b).unwrap());
    let p = Move::default();
    let mut rng = StreamRng::new(1, 0, 0);
    let (pa, _, moved) = motor(&p, &f, &mut occ, a, Vec3::X, &mut rng);
    assert!(!moved && pa == a, "target held by agent 1");
    let (pb, _, moved) = motor(&p, &f, &mut occ, b, Vec3::Y, &mut rng);
    assert!(moved && pb == b + Vec3::Y);
    assert!(occ.is_set(f.index_of(pb).unwrap()));
    assert!(!occ.is_set(f.index_of(b).unwrap()));
    let edge = Vec3::new(4.5, 1.5, 1.5);
    occ.set(f.index_of(edge).unwrap());
    let (pe, _, moved) = motor(&p, &f, &mut occ, edge, Vec3::X, &mut rng);
    assert!(!moved && pe == edge, "clamped at the wall");
    let wrap = Move {
        border: Border::Wrap,
        ..Default::default()
    };
    let (pw, _, moved) = motor(&wrap, &f, &mut occ, edge, Vec3::X, &mut rng);
    assert!(moved && (pw.x - 0.5).abs() < 1e-5, "wrapped to {pw}");
}
