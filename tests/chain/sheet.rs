//! Sheet remeshing of constructed clouds: uneven, noisy samples of known surfaces, with stray
//! points, a sampling gap and a detached patch, give one FE-ready quad piece on the surface.

use super::assert_fe_ready;
use crate::support::split_mix::SplitMix;
use deep_trails::mesh::load::measure;
use deep_trails::mesh::sheet::{SheetParams, sheet_quads};
use deep_trails::mesh::{MeshMethod, MeshParams, OrientedCloud, PolyMesh, reconstruct};
use glam::DVec3;

/// Samples of `z = f(x, y)` over the square [-a, a]^2: `n` points, denser toward +x (density
/// ratio 3 across the square), height noise uniform in +-`noise`, none inside the disc `gap`
/// (centre, radius), normals from the gradient.
fn height_cloud(
    f: impl Fn(f64, f64) -> (f64, DVec3),
    a: f64,
    n: usize,
    noise: f64,
    gap: (DVec3, f64),
    rng: &mut SplitMix,
) -> OrientedCloud {
    let (mut points, mut normals) = (Vec::new(), Vec::new());
    while points.len() < n {
        let (u, v, keep) = (rng.unit(), rng.unit(), rng.unit());
        // density 1 at x = -a up to 3 at x = +a
        if 3.0 * keep > 1.0 + 2.0 * u {
            continue;
        }
        let (x, y) = (a * (2.0 * u - 1.0), a * (2.0 * v - 1.0));
        if DVec3::new(x, y, 0.0).distance(gap.0) < gap.1 {
            continue;
        }
        let (z, nrm) = f(x, y);
        points.push(DVec3::new(x, y, z + noise * (2.0 * rng.unit() - 1.0)));
        normals.push(nrm);
    }
    OrientedCloud::new(points, normals)
}

/// Saddle z = c (x^2 - y^2) and its unit normal.
fn saddle(c: f64) -> impl Fn(f64, f64) -> (f64, DVec3) {
    move |x, y| {
        let z = c * (x * x - y * y);
        (z, DVec3::new(-2.0 * c * x, 2.0 * c * y, 1.0).normalize())
    }
}

fn sheet(cell: f64) -> MeshParams {
    MeshParams {
        method: MeshMethod::Sheet(SheetParams {
            cell,
            ..SheetParams::default()
        }),
        ..MeshParams::default()
    }
}

/// Mean and largest |z - f(x, y)| over the mesh vertices at least `rim` inside the sampled
/// square [-a, a]^2 (the grid overhangs the samples by up to a cell, where the surface is
/// extrapolated, not sampled).
fn height_error(mesh: &PolyMesh, a: f64, rim: f64, f: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let e: Vec<f64> = mesh
        .positions
        .iter()
        .filter(|p| p.x.abs() <= a - rim && p.y.abs() <= a - rim)
        .map(|p| (p.z - f(p.x, p.y)).abs())
        .collect();
    assert!(!e.is_empty(), "no vertex inside the sampled square");
    (
        e.iter().sum::<f64>() / e.len() as f64,
        e.iter().copied().fold(0.0, f64::max),
    )
}

/// A noisy, uneven saddle with a sampling gap and 5 % stray points up to 0.4 m off the
/// surface: one FE-ready piece, gap closed, vertices on the saddle. The saddle is harmonic
/// (its Laplacian c (2 - 2) is zero), so Laplacian smoothing leaves it in place: the error left
/// is the +-0.01 m noise averaged over the ~20 points around each node plus the stray points
/// the reweighting does not remove: mean 0.01 m, largest 0.05 m allowed.
#[test]
fn noisy_saddle_with_gap_and_strays_gives_one_fe_ready_piece_on_the_surface() {
    let mut rng = SplitMix(7);
    let c = 0.15;
    let mut cloud = height_cloud(
        saddle(c),
        1.5,
        6000,
        0.01,
        (DVec3::new(0.3, -0.4, 0.0), 0.25),
        &mut rng,
    );
    for _ in 0..300 {
        let p = DVec3::new(
            3.0 * rng.unit() - 1.5,
            3.0 * rng.unit() - 1.5,
            0.8 * rng.unit() - 0.4,
        );
        cloud.points.push(p);
        cloud.normals.push(DVec3::Z);
    }
    let (mesh, report) = reconstruct(cloud, &sheet(0.15)).expect("sheet");
    assert_fe_ready(&report, "saddle");
    let s = report.sheet.expect("sheet stats");
    assert!(
        s.closing_cells + s.gap_cells > 0,
        "the sampling gap is closed: {s:?}"
    );
    assert_eq!(report.boundary_loops, 1, "one rim, no hole");
    let (mean, max) = height_error(&mesh, 1.5, 0.3, |x, y| c * (x * x - y * y));
    assert!(
        mean <= 0.01 && max <= 0.05,
        "saddle error mean {mean} max {max}"
    );
    // the sheet covers the sampled square: area 9 m^2 (saddle area factor ~1.04) within 10 %
    assert!(
        (report.area - 9.0 * 1.04).abs() <= 0.1 * 9.0,
        "area {}",
        report.area
    );
}

/// A spherical cap (radius 2 m, 1.2 m wide) is convex: Laplacian smoothing lowers a node by
/// about half the neighbour-mean offset h^2 / (4 R) (h the cell) per pass, 4 passes ~ 0.011 m at
/// h = 0.15 m, so the mean error allowed is 0.02 m.
#[test]
fn spherical_cap_stays_within_two_centimetres() {
    let r = 2.0;
    let cap = move |x: f64, y: f64| {
        let z = (r * r - x * x - y * y).sqrt();
        (z, DVec3::new(x, y, z) / r)
    };
    let mut rng = SplitMix(11);
    let cloud = height_cloud(cap, 1.2, 5000, 0.005, (DVec3::splat(10.0), 0.0), &mut rng);
    let (mesh, report) = reconstruct(cloud, &sheet(0.15)).expect("sheet");
    assert_fe_ready(&report, "cap");
    let (mean, max) = height_error(&mesh, 1.2, 0.3, |x, y| (r * r - x * x - y * y).sqrt());
    assert!(
        mean <= 0.02 && max <= 0.05,
        "cap error mean {mean} max {max}"
    );
}

/// Two patches of the plane z = 0.1 x, one detached by 1 m: the larger is the shell, the other
/// is dropped and reported; the plane is reproduced.
#[test]
fn detached_patch_is_dropped() {
    let mut points = Vec::new();
    let mut patch = |x0: f64, y0: f64, w: f64, d: f64| {
        let step = 0.05;
        for i in 0..(w / step).round() as usize {
            for j in 0..(d / step).round() as usize {
                let x = x0 + (i as f64 + 0.5) * step;
                points.push(DVec3::new(x, y0 + (j as f64 + 0.5) * step, 0.1 * x));
            }
        }
    };
    // the shell: 3 x 2 m; detached: a 0.5 m square 1 m beyond its -x edge
    patch(0.0, 0.0, 3.0, 2.0);
    patch(-1.5, 0.75, 0.5, 0.5);
    let normals = vec![DVec3::new(-0.1, 0.0, 1.0).normalize(); points.len()];
    let cloud = OrientedCloud::new(points, normals);
    let p = SheetParams {
        cell: 0.1,
        ..SheetParams::default()
    };
    let (quads, stats) = sheet_quads(&cloud, &p, &Default::default()).expect("sheet");
    let mesh = PolyMesh::from(quads);
    let report = measure(&mesh, &MeshParams::default());
    assert_fe_ready(&report, "patches");
    assert_eq!(stats.dropped_pieces, 1, "{stats:?}");
    // 6 m^2 on a plane of slope 0.1 (area factor sqrt(1.01)); the grid may overhang the
    // sampled rim by up to one cell along the 10 m perimeter: +- 1 m^2
    let expected = 6.0 * 1.01f64.sqrt();
    assert!(
        (report.area - expected).abs() <= 1.0,
        "area {} vs {expected}",
        report.area
    );
    // the points are coplanar, so the principal plane is theirs and every node lies on it
    let off = mesh
        .positions
        .iter()
        .map(|v| (v.z - 0.1 * v.x).abs())
        .fold(0.0, f64::max);
    assert!(off <= 1e-9, "largest distance off the plane {off}");
}
