//! Tests of `geom::surface_nets` (naive surface nets (Gibson 1998, "Constrained elastic surface
//! nets")).

use glam::DVec3;

use deep_trails::geom::surface_nets::*;
use deep_trails::mesh::PolyMesh;
use deep_trails::mesh::metrics::topology;

/// A grid of `n` samples per axis, `h` apart, centred on the origin, sampling `f`.
fn sample(n: usize, h: f64, f: impl Fn(DVec3) -> f64) -> ScalarGrid {
    let origin = DVec3::splat(-(n as f64 - 1.0) * h / 2.0);
    let mut values = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p = origin + DVec3::new(i as f64, j as f64, k as f64) * h;
                values.push(f(p) as f32);
            }
        }
    }
    ScalarGrid::new(origin, h, [n; 3], values).unwrap()
}

fn check_closed_manifold(s: &IsoSurface) -> deep_trails::mesh::metrics::Topology {
    let mesh = PolyMesh {
        positions: s.positions.clone(),
        triangles: s.triangles.clone(),
        quads: Vec::new(),
    };
    let t = topology(&mesh);
    assert_eq!(t.boundary_edges, 0, "{t:?}");
    assert_eq!(t.nonmanifold_edges, 0, "{t:?}");
    assert_eq!(t.nonmanifold_vertices, 0, "{t:?}");
    assert_eq!(t.misoriented_edges, 0, "{t:?}");
    assert_eq!(t.components, 1, "{t:?}");
    // every edge shared by exactly two faces: 3F = 2E
    assert_eq!(3 * t.faces, 2 * t.edges);
    t
}

#[test]
fn sphere_area_volume_and_euler_characteristic() {
    // radius 1 sampled 0.1 apart: 10 cells per radius
    let r = 1.0;
    let s = surface_nets(&sample(27, 0.1, |p| p.length() - r), 0.0, Inside::Below);
    let t = check_closed_manifold(&s);
    assert_eq!(t.euler, 2);
    let area = 4.0 * std::f64::consts::PI * r * r;
    let volume = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    eprintln!(
        "sphere: area ratio {:.5}, volume ratio {:.5}",
        s.area() / area,
        s.volume() / volume
    );
    // vertices are means of edge crossings, slightly inside the sphere: 2 % at 10 cells per radius
    assert!((s.area() / area - 1.0).abs() < 0.02, "area {}", s.area());
    assert!(
        (s.volume() / volume - 1.0).abs() < 0.02,
        "volume {}",
        s.volume()
    );
}

#[test]
fn torus_has_euler_characteristic_zero() {
    let (big, small) = (1.0, 0.4);
    let f = |p: DVec3| {
        let q = (p.x * p.x + p.y * p.y).sqrt() - big;
        (q * q + p.z * p.z).sqrt() - small
    };
    let s = surface_nets(&sample(37, 0.08, f), 0.0, Inside::Below);
    let t = check_closed_manifold(&s);
    assert_eq!(t.euler, 0);
    let volume = 2.0 * std::f64::consts::PI.powi(2) * big * small * small;
    eprintln!("torus: volume ratio {:.5}", s.volume() / volume);
    assert!(
        (s.volume() / volume - 1.0).abs() < 0.03,
        "volume {}",
        s.volume()
    );
}

#[test]
fn inside_above_flips_nothing_but_the_side() {
    // a density bump: inside above the level gives the same sphere, outward wound
    let g = sample(21, 0.1, |p| 1.0 - p.length());
    let s = surface_nets(&g, 0.3, Inside::Above);
    check_closed_manifold(&s);
    assert!(s.volume() > 0.0);
}

#[test]
fn padding_closes_a_level_set_cut_by_the_grid() {
    // a half space cut by the grid: open without padding, a closed box with it
    let g = sample(8, 0.1, |p| p.z);
    let open = surface_nets(&g, 0.0, Inside::Below);
    let closed = surface_nets(&g.padded(1.0), 0.0, Inside::Below);
    let t = topology(&PolyMesh {
        positions: open.positions.clone(),
        triangles: open.triangles.clone(),
        quads: Vec::new(),
    });
    assert!(t.boundary_edges > 0);
    assert_eq!(check_closed_manifold(&closed).euler, 2);
}

#[test]
fn bad_grids_are_refused() {
    assert!(matches!(
        ScalarGrid::new(DVec3::ZERO, 1.0, [2, 2, 2], vec![0.0; 7]),
        Err(GridError::Size { .. })
    ));
    assert!(ScalarGrid::new(DVec3::ZERO, 0.0, [2, 2, 2], vec![0.0; 8]).is_err());
    assert!(ScalarGrid::new(DVec3::ZERO, 1.0, [0, 2, 2], vec![]).is_err());
    // one sample thin: no cell, no surface; padded, a closed one around the inside sample
    let thin = ScalarGrid::new(DVec3::ZERO, 1.0, [1, 1, 1], vec![-1.0]).unwrap();
    assert!(surface_nets(&thin, 0.0, Inside::Below).triangles.is_empty());
    let t = check_closed_manifold(&surface_nets(&thin.padded(1.0), 0.0, Inside::Below));
    assert_eq!(t.euler, 2);
}
