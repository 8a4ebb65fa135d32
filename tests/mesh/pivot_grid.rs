//! Tests of `mesh::ball_pivot::grid` (uniform voxel grid over the points, the spatial index of the
//! paper (Bernardini et al).

use glam::DVec3;

use deep_trails::mesh::ball_pivot::grid::*;

/// A number in [0, 1) from `i` (SplitMix-like hashing): pseudo-random clouds.
fn unit_hash(i: u64) -> f64 {
    let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn grid_query_matches_brute_force() {
    // a pseudo-random cloud (SplitMix-like hashing), queried at several radii
    let h = unit_hash;
    let pts: Vec<DVec3> = (0..2000u64)
        .map(|i| DVec3::new(h(3 * i), 0.5 * h(3 * i + 1), 2.0 * h(3 * i + 2)))
        .collect();
    let grid = Grid::new(&pts, 0.07);
    let mut got = Vec::new();
    for (qi, r) in [(0usize, 0.05), (7, 0.1), (99, 0.3), (1500, 1.0)] {
        let q = pts[qi] + DVec3::new(0.01, -0.02, 0.005);
        grid.within_into(q, r, &mut got);
        let want: Vec<u32> = (0..pts.len() as u32)
            .filter(|&i| pts[i as usize].distance_squared(q) <= r * r)
            .collect();
        assert_eq!(got, want, "query {qi} radius {r}");
    }
    // a query far outside the bounds finds nothing
    grid.within_into(DVec3::splat(-10.0), 1.0, &mut got);
    assert!(got.is_empty());
}

#[test]
fn grid_query_keeps_points_exactly_on_its_sphere() {
    // an integer lattice in cells of side 1: the queries' spheres pass exactly through
    // lattice points, which sit on cell faces, edges and corners
    let pts: Vec<DVec3> = (0..6)
        .flat_map(|z| {
            (0..6).flat_map(move |y| (0..6).map(move |x| DVec3::new(x as f64, y as f64, z as f64)))
        })
        .collect();
    let grid = Grid::new(&pts, 1.0);
    for (q, r2) in [
        (DVec3::new(2.0, 2.0, 2.0), 1.0),
        (DVec3::new(2.0, 3.0, 1.0), 2.0),
        (DVec3::new(3.0, 3.0, 3.0), 3.0),
        (DVec3::new(2.0, 2.0, 2.0), 5.0),
        (DVec3::new(2.5, 2.5, 2.5), 0.75),
        (DVec3::new(0.0, 0.0, 0.0), 4.0),
    ] {
        let mut seen = Vec::new();
        grid.for_each_near(q, f64::sqrt(r2), |i, _| seen.push(i));
        let on_or_in = pts.iter().filter(|p| p.distance_squared(q) <= r2).count();
        assert!(on_or_in > 1, "query {q} holds lattice points");
        for (i, p) in pts.iter().enumerate() {
            if p.distance_squared(q) <= r2 {
                assert!(
                    seen.contains(&(i as u32)),
                    "point {p} of query {q}, r^2 {r2}"
                );
            }
        }
    }
}

#[test]
fn nearest_matches_brute_force_with_ties_to_the_lower_index() {
    // a pseudo-random cloud plus an integer lattice (many equal distances), queried from its
    // own points (skipped) and from free points, with and without a start radius
    let h = unit_hash;
    let mut pts: Vec<DVec3> = (0..1500u64)
        .map(|i| DVec3::new(h(3 * i), 0.3 * h(3 * i + 1), h(3 * i + 2)))
        .collect();
    pts.extend(
        (0..125).map(|i| DVec3::new((i % 5) as f64, ((i / 5) % 5) as f64, (i / 25) as f64) + 3.0),
    );
    let grid = Grid::new(&pts, Grid::neighbour_cell(&pts));
    let brute = |q: DVec3, k: usize, skip: u32| {
        let mut all: Vec<(u32, f64)> = (0..pts.len() as u32)
            .filter(|&i| i != skip)
            .map(|i| (i, pts[i as usize].distance(q)))
            .collect();
        all.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        all.truncate(k);
        all
    };
    let mut got = Vec::new();
    for (skip, k, start) in [
        (0u32, 12, 0.0),
        (17, 1, 0.0),
        (1400, 30, 1e-6),
        (1500, 12, 0.0),
        (1562, 6, 0.5),
        (1624, 26, 10.0),
    ] {
        let q = pts[skip as usize];
        grid.nearest_into(q, k, skip, start, &mut got);
        assert_eq!(got, brute(q, k, skip), "point {skip}, k {k}, start {start}");
    }
    // a free point between lattice points, and more neighbours than there are points
    let q = DVec3::splat(4.5);
    grid.nearest_into(q, 8, u32::MAX, 0.0, &mut got);
    assert_eq!(got, brute(q, 8, u32::MAX));
    assert!(
        got.iter().all(|x| (x.1 - 0.75f64.sqrt()).abs() < 1e-12),
        "the 8 corners of the lattice cell"
    );
    grid.nearest_into(q, 5000, u32::MAX, 0.0, &mut got);
    assert_eq!(got.len(), pts.len());
    assert_eq!(got, brute(q, 5000, u32::MAX));
}
