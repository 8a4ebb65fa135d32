//! Tests of `geom::point_index` (a static k-d tree over 3D points (kiddo 6 immutable tree), for
//! `f32` ([`glam::Vec3`]) or `f64` ([`glam::DVec3`]) points).

use glam::{DVec3, Vec3};

use deep_trails::geom::point_index::*;

fn grid() -> Vec<Vec3> {
    (0..25)
        .map(|k| Vec3::new((k / 5) as f32, (k % 5) as f32, 0.0))
        .collect()
}

#[test]
fn radius_query_matches_brute_force_in_order() {
    let pts = grid();
    let idx = PointIndex::build(&pts).unwrap();
    let q = Vec3::new(2.0, 2.0, 0.0);
    let hits = idx.within(q, 1.0);
    // Centre plus its four axis neighbours at exactly 1.0 (inclusive), ties by index.
    let got: Vec<u32> = hits.iter().map(|h| h.index).collect();
    assert_eq!(got, vec![12, 7, 11, 13, 17]);
    let brute = pts.iter().filter(|p| p.distance(q) <= 1.0).count();
    assert_eq!(hits.len(), brute);
}

#[test]
fn f64_and_f32_indices_agree() {
    let pts = grid();
    let dpts: Vec<DVec3> = pts.iter().map(|p| p.as_dvec3()).collect();
    let a = PointIndex::build(&pts).unwrap();
    let b = PointIndex::build(&dpts).unwrap();
    for (i, (p, d)) in pts.iter().zip(&dpts).enumerate() {
        let ha: Vec<u32> = a.nearest_n(*p, 6).iter().map(|h| h.index).collect();
        let hb: Vec<u32> = b.nearest_n(*d, 6).iter().map(|h| h.index).collect();
        assert_eq!(ha, hb, "point {i}");
        assert_eq!(ha[0], i as u32);
    }
    let knn = b.all_nearest(&dpts, 4);
    // Corner 0 = (0, 0): neighbours (0, 1) and (1, 0) at 1, then (1, 1) at sqrt 2, then
    // (0, 2) at 2.
    let got: Vec<(u32, f64)> = knn[0].iter().map(|h| (h.index, h.distance)).collect();
    assert_eq!(got[..2], [(1, 1.0), (5, 1.0)]);
    assert!((got[2].1 - 2f64.sqrt()).abs() < 1e-15 && got[2].0 == 6);
    assert_eq!(got[3], (2, 2.0));
}

#[test]
fn knn_nearest_and_bad_input() {
    let pts = grid();
    let idx = PointIndex::build(&pts).unwrap();
    let n = idx.nearest_n(Vec3::new(0.1, 0.0, 0.0), 3);
    assert_eq!(n[0].index, 0);
    assert!((n[0].distance - 0.1).abs() < 1e-6);
    assert_eq!(n.len(), 3);
    assert_eq!(idx.nearest_n(Vec3::ZERO, 100).len(), 25);
    assert_eq!(idx.nearest_one(Vec3::new(3.9, 4.2, 1.0)).unwrap().index, 24);
    let empty = PointIndex::<Vec3>::build(&[]).unwrap();
    assert!(empty.within(Vec3::ZERO, 1.0).is_empty() && empty.nearest_one(Vec3::ZERO).is_none());
    assert!(matches!(
        PointIndex::build(&[DVec3::ZERO, DVec3::new(0.0, f64::NAN, 0.0)]),
        Err(GeomError::NonFinite { index: 1, .. })
    ));
}
