//! Planes wrap the surface their curves span: constructed curve sets on known surfaces (a
//! half-cylinder vault of arcs, a hemispherical dome of meridians, a saddle of parabolas, a
//! helicoid ramp of helices), curves up to 0.5 m apart, planes born anywhere in the curves'
//! bounding volume. Measured against the analytic surface (tests/support/surfaces.rs):
//! - distance of the plane origins to the surface: mean <= 0.02 m, 95th percentile <= 0.05 m;
//! - normals: >= 95 % within 25 deg of the surface normal, all on one side of it;
//! - coverage: >= 90 % of the patch area (midpoint samples) within 0.1 m of a plane;
//! - the cloud meshes by ball pivoting into one component, no non-manifold edge or vertex.
//!
//! And the reason for the quadric fit: the paper's centroid cohesion on the same vault pulls
//! the sheet inside the cylinder (Taubin 1995: a Laplacian step moves a point along the normal
//! by about its mean curvature times the squared neighbourhood radius).

use crate::support::surfaces::{Surface, polylines_obj};
use deep_trails::geom::PointIndex;
use deep_trails::mesh::{MeshParams, OrientedCloud, reconstruct};
use deep_trails::planes::{PlanesStats, PointCloud};
use deep_trails::sim::Simulation;
use glam::DVec3;

/// The planes systems of these tests; `FIT` is replaced by the surface fit. The surface
/// radius 0.6 m is the least that still reaches both neighbouring curves (0.5 m apart at most)
/// from a plane anywhere between them, with a margin; the fit's cost grows with its square.
const SYSTEMS: &str = "CurveCohesion(weight: 0.05, radius: 0.6, fallback_weight: 0.02, slack: 0.15), \
    FrameAlignment(rate: 0.2, radius: 0.6), \
    SurfaceCohesion(fit: FIT, weight: 0.2, radius: 0.6, align_rate: 0.3, curve_weight: 20), \
    Separation(weight: 0.01, radius: 0.15), \
    PlaneIntegrate(damping: 0.3, max_speed: 0.02, tolerance: 1e-4, window: 20), PlaneCloud(k: 8)";

/// What one run measured.
#[derive(Debug)]
struct Wrap {
    steps: u64,
    converged: bool,
    mean: f64,
    p95: f64,
    /// Mean signed offset along the outward normal, m (negative: inside).
    signed: f64,
    /// Share of normals within 25 deg of the surface normal (either side).
    aligned: f64,
    /// Share of normals on the majority side.
    one_side: f64,
    coverage: f64,
    components: usize,
    nonmanifold: (usize, usize),
}

/// Run `count` planes on the curves of `surface` (`points` per curve) with the given fit. The
/// counts give about one plane per 0.01 m^2 of surface (vault 3.8 m^2: 360): an even cover of
/// that density has planes 0.11 m apart, every surface point within 0.065 m of one, inside the
/// 0.1 m coverage radius; the helicoid keeps 450 for its 2.6 m^2 (with 270 it did not settle
/// on its twist within the 800 steps).
fn wrap(surface: &Surface, points: usize, count: u32, fit: &str, max_steps: u32) -> Wrap {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("curves.obj");
    std::fs::write(&path, polylines_obj(&surface.curve_set(points))).unwrap();
    let scene = format!(
        r#"Scene(name: "wrap", seed: 5, stages: [Stage(name: "planes",
            spawn: [Trajectories(source: Obj("{}"), spacing: 0.05), Planes(count: {count}, margin: 0.1)],
            run: Until(max_steps: {max_steps}),
            systems: [{}])])"#,
        path.display(),
        SYSTEMS.replace("FIT", fit)
    );
    let mut sim = Simulation::from_scene_str(&scene).unwrap();
    sim.run(|_, _, _| {}).unwrap();
    let stats = sim.world().resource::<PlanesStats>().clone();
    let cloud = sim.world().resource::<PointCloud>().clone();
    measure(surface, &cloud, stats)
}

fn measure(surface: &Surface, cloud: &PointCloud, stats: PlanesStats) -> Wrap {
    let n = cloud.points.len();
    let mut dist = Vec::with_capacity(n);
    let (mut signed, mut aligned, mut up) = (0.0, 0usize, 0usize);
    for (p, nrm) in cloud.points.iter().zip(&cloud.normals) {
        let (d, foot, sn) = surface.closest(p.as_dvec3());
        dist.push(d);
        signed += (p.as_dvec3() - foot).dot(sn);
        let c = nrm.as_dvec3().dot(sn);
        if c.abs() >= 25f64.to_radians().cos() {
            aligned += 1;
        }
        if c > 0.0 {
            up += 1;
        }
    }
    dist.sort_by(f64::total_cmp);
    let points: Vec<DVec3> = cloud.points.iter().map(|p| p.as_dvec3()).collect();
    let normals: Vec<DVec3> = cloud.normals.iter().map(|p| p.as_dvec3()).collect();
    let index = PointIndex::build(&points).unwrap();
    let samples = surface.area_samples(120);
    let total: f64 = samples.iter().map(|s| s.1).sum();
    let covered: f64 = samples
        .iter()
        .filter(|s| index.nearest_one(s.0).is_some_and(|h| h.distance <= 0.1))
        .map(|s| s.1)
        .sum();
    let (_, report) = reconstruct(OrientedCloud::new(points, normals), &MeshParams::default())
        .expect("ball pivoting");
    Wrap {
        steps: stats.steps,
        converged: stats.converged,
        mean: dist.iter().sum::<f64>() / n as f64,
        p95: dist[((0.95 * n as f64).ceil() as usize).min(n) - 1],
        signed: signed / n as f64,
        aligned: aligned as f64 / n as f64,
        one_side: up.max(n - up) as f64 / n as f64,
        coverage: covered / total,
        components: report.components,
        nonmanifold: (report.nonmanifold_edges, report.nonmanifold_vertices),
    }
}

/// The targets every surface must meet, and the stage ended by its equilibrium rule (mean
/// displacement below 1e-4 m/step for 20 steps), not by the step cap.
fn assert_wraps(name: &str, w: &Wrap) {
    eprintln!("{name}: {w:?}");
    assert!(
        w.converged,
        "{name}: no equilibrium within {} steps",
        w.steps
    );
    assert!(
        w.mean <= 0.02,
        "{name}: mean distance {:.4} m > 0.02 m",
        w.mean
    );
    assert!(
        w.p95 <= 0.05,
        "{name}: 95th percentile {:.4} m > 0.05 m",
        w.p95
    );
    assert!(
        w.aligned >= 0.95,
        "{name}: {:.3} of normals within 25 deg",
        w.aligned
    );
    assert!(
        w.one_side == 1.0,
        "{name}: only {:.4} of normals on one side",
        w.one_side
    );
    assert!(
        w.coverage >= 0.9,
        "{name}: coverage {:.3} < 0.9",
        w.coverage
    );
    assert_eq!(w.components, 1, "{name}: mesh components");
    assert_eq!(
        w.nonmanifold,
        (0, 0),
        "{name}: non-manifold edges, vertices"
    );
}

#[test]
fn vault_arcs_half_a_metre_apart() {
    // Radius 0.8 m, 1.5 m long: four arcs 0.5 m apart. Beyond the targets, no shrinkage: the
    // mean signed offset along the outward normal is within a quarter of the 0.02 m target.
    let s = Surface::vault(0.8, 1.5, 0.5);
    let w = wrap(&s, 60, 360, "Quadric", 800);
    assert_wraps("vault", &w);
    assert!(
        w.signed.abs() < 0.005,
        "vault: mean signed offset {:.4} m",
        w.signed
    );
}

#[test]
fn centroid_cohesion_pulls_the_vault_inward() {
    // The same vault and planes with the paper's centroid rule, for the 400 steps the quadric
    // fit needs to settle: the Laplacian step moves the sheet toward the cylinder's axis
    // (Taubin 1995), so its mean signed offset is inward, beyond the 0.02 m target.
    let s = Surface::vault(0.8, 1.5, 0.5);
    let centroid = wrap(&s, 60, 360, "Centroid", 400);
    eprintln!("vault, centroid fit: {centroid:?}");
    assert!(
        centroid.signed < -0.02,
        "centroid fit: mean signed offset {:.4} m (expected inward of -0.02 m)",
        centroid.signed
    );
}

#[test]
fn dome_meridians() {
    // Radius 0.8 m, 11 meridians: 0.46 m apart at the springing line.
    let s = Surface::dome(0.8, 11);
    let w = wrap(&s, 40, 390, "Quadric", 800);
    assert_wraps("dome", &w);
}

#[test]
fn saddle_parabolas_half_a_metre_apart() {
    // z = 0.4 (x² − y²) over 2 m × 1.5 m: four parabolas 0.5 m apart.
    let s = Surface::saddle(0.4, 1.0, 0.75, 0.5);
    let w = wrap(&s, 60, 330, "Quadric", 800);
    assert_wraps("saddle", &w);
}

#[test]
fn helicoid_ramp_helices() {
    // Pitch 0.5 m/rad, radii 0.5 to 1.3 m, a half turn: three helices 0.4 m apart.
    let s = Surface::helicoid(0.5, (0.5, 1.3), std::f64::consts::PI, 0.4);
    let w = wrap(&s, 80, 450, "Quadric", 800);
    assert_wraps("helicoid", &w);
}
