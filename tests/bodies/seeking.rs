//! Tip seeking on constructed cases, on a flat plate (z = 0) and on a cylinder: bodies placed by
//! hand with `Bodies(placement: At([...]))`, the behaviours of a scene stage, stepped.

use bevy_ecs::entity::Entity;
use deep_trails::bodies::{BodyCore, BodySurface, Tentacle, TentacleOf, Tip, TipState};
use deep_trails::mesh::PolyMesh;
use deep_trails::prelude::*;
use glam::{DVec3, Vec3};

/// An n x n quad plate on [-2, 2]^2 at z = 0, or the same grid wrapped on a cylinder of radius
/// `radius` about the y axis (the x coordinate becomes arc length).
fn plate(n: usize, radius: Option<f64>) -> PolyMesh {
    use crate::support::meshes;
    match radius {
        None => meshes::grid(n, n, |u, v| DVec3::new(-2.0 + 4.0 * u, -2.0 + 4.0 * v, 0.0)),
        Some(r) => meshes::cylinder(n, 2.0, r),
    }
}

const BEHAVIOURS: &str = "SeekTips(range: RANGE, field_of_view: FOV), MigrateTips(speed: 0.02, growth: GROWTH), SurfaceConstraint(), StretchLimit(), LockTips(distance: 0.01), BodiesSteady(window: 40), RelaxLocked(rate: RELAX)";

/// A scene of one bodies stage on `mesh`: `bodies` is the `At([...])` list, one tentacle per
/// body unless `tentacles` says otherwise.
fn build(mesh: PolyMesh, bodies: &str, extra: &str, behaviours: &str) -> Simulation {
    let scene = format!(
        "Scene(name: \"bodies\", seed: 1, stages: [Stage(name: \"bodies\", spawn: [Bodies(placement: At([{bodies}]), {extra})], run: Until(max_steps: 400), systems: [{behaviours}])])"
    );
    let mut builder = Simulation::builder();
    builder
        .world_mut()
        .insert_resource(crate::support::meshes::shell(mesh));
    builder
        .build_str(&scene, "<string>")
        .unwrap_or_else(|e| panic!("{e}"))
}

fn behaviours(range: f32, fov: f32, growth: f32, relax: f32) -> String {
    BEHAVIOURS
        .replace("RANGE", &range.to_string())
        .replace("FOV", &fov.to_string())
        .replace("GROWTH", &growth.to_string())
        .replace("RELAX", &relax.to_string())
}

/// (core position, tip position, state, tentacle) of every tentacle, by core x then tip x.
fn tips(sim: &mut Simulation) -> Vec<(Vec3, Vec3, TipState, Tentacle, Entity)> {
    let world = sim.world_mut();
    let mut q = world.query::<(Entity, &Tentacle, &TentacleOf, &Tip)>();
    let cores: Vec<(Entity, Tentacle, Entity, Tip)> = q
        .iter(world)
        .map(|(e, t, of, tip)| (e, *t, of.0, *tip))
        .collect();
    let mut v: Vec<_> = cores
        .into_iter()
        .map(|(e, t, core, tip)| {
            let c = world.get::<BodyCore>(core).unwrap().position;
            (c, tip.position, tip.state, t, e)
        })
        .collect();
    v.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.1.x.total_cmp(&b.1.x)));
    v
}

#[test]
fn two_bodies_facing_each_other_lock_tip_to_tip_at_the_midpoint() {
    let mut sim = build(
        plate(16, None),
        "(at: (-0.8, 0.3, 0.0), axis: (1.0, 0.0, 0.0)), (at: (0.6, 0.3, 0.0), axis: (-1.0, 0.0, 0.0))",
        "tentacles: 1, rest_length: 0.2, max_length: 1.0",
        &behaviours(1.5, 90.0, 0.0, 0.0),
    );
    sim.run(|_, _, _| {}).unwrap();
    let t = tips(&mut sim);
    assert_eq!(t.len(), 2);
    let mid = Vec3::new(-0.1, 0.3, 0.0);
    for (_, tip, state, ..) in &t {
        assert!(matches!(state, TipState::Locked(_)), "{state:?}");
        assert!(
            tip.distance(mid) < 1e-3,
            "lock point {tip} vs midpoint {mid}"
        );
    }
    assert_eq!(t[0].2, TipState::Locked(t[1].4));
    assert_eq!(t[1].2, TipState::Locked(t[0].4));
    // The share of locked tips stopped changing: the stage converged before its step cap.
    let stats = sim
        .world()
        .resource::<deep_trails::bodies::steady::BodiesStats>();
    assert_eq!(stats.locked, 2);
    assert!(stats.steps < 400, "{} steps", stats.steps);
}

/// `x` positions of tips on the line y = 0, each from a core 0.2 m below it (heading +y).
fn line_of_tips(xs: &[f32]) -> String {
    xs.iter()
        .map(|x| format!("(at: ({x}, -0.2, 0.0), axis: (0.0, 1.0, 0.0))"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// State and entity of the tentacle whose core is at `x` (cores do not move).
fn by_core(t: &[(Vec3, Vec3, TipState, Tentacle, Entity)], x: f32) -> (TipState, Entity) {
    let r = t
        .iter()
        .find(|r| (r.0.x - x).abs() < 1e-4)
        .unwrap_or_else(|| panic!("no core at x = {x}: {t:?}"));
    (r.2, r.4)
}

#[test]
fn a_tip_whose_nearest_candidate_is_taken_seeks_the_next_closest() {
    // Tips A at 0, B at 0.3 (A's nearest), C at 0.4 (B's nearest, 0.1 away, closer than A) and D
    // at -0.5 (A's next closest). B pairs with C, so A, its nearest taken, pairs with D.
    let mut sim = build(
        plate(16, None),
        &line_of_tips(&[0.0, 0.3, 0.4, -0.5]),
        "tentacles: 1, rest_length: 0.2, max_length: 1.0",
        &behaviours(1.0, 360.0, 0.0, 0.0),
    );
    sim.step().unwrap();
    let t = tips(&mut sim);
    let (a, ea) = by_core(&t, 0.0);
    let (b, eb) = by_core(&t, 0.3);
    let (c, ec) = by_core(&t, 0.4);
    let (d, ed) = by_core(&t, -0.5);
    assert_eq!(b, TipState::Seeking(ec));
    assert_eq!(c, TipState::Seeking(eb));
    assert_eq!(a, TipState::Seeking(ed), "A takes its next closest");
    assert_eq!(d, TipState::Seeking(ea));
}

#[test]
fn a_tip_outside_the_field_of_view_is_ignored() {
    // A at the origin looks along +x with a 90 degree cone; B, 0.3 m behind it (looking at A),
    // is its nearest tip but outside the cone, so A pairs with C, 0.6 m ahead; B stays free.
    let mut sim = build(
        plate(16, None),
        "(at: (-0.2, 0.0, 0.0), axis: (1.0, 0.0, 0.0)), (at: (-0.5, 0.05, 0.0), axis: (1.0, 0.0, 0.0)), \
         (at: (0.8, 0.0, 0.0), axis: (-1.0, 0.0, 0.0))",
        "tentacles: 1, rest_length: 0.2, max_length: 1.0",
        &behaviours(0.95, 90.0, 0.0, 0.0),
    );
    sim.step().unwrap();
    let t = tips(&mut sim);
    let (a, ea) = by_core(&t, -0.2);
    let (b, _) = by_core(&t, -0.5);
    let (c, ec) = by_core(&t, 0.8);
    assert_eq!(a, TipState::Seeking(ec));
    assert_eq!(c, TipState::Seeking(ea));
    assert_eq!(b, TipState::Free, "B sees A, but A does not see B");
}

#[test]
fn tentacles_never_exceed_their_maximum_length_and_tips_stay_on_the_surface() {
    // Eight bodies of six tentacles on a cylinder of radius 2 m; tips stretch 5 cm per step
    // with no partner in range, so every tentacle runs into its 0.7 m limit on the curved shell.
    let radius = 2.0f32;
    let n = 16;
    let bodies: Vec<String> = (0..8)
        .map(|k| {
            let (u, v) = (-1.2 + 0.8 * (k % 4) as f32, if k < 4 { -0.9 } else { 0.9 });
            let (x, z) = (
                radius * (u / radius).sin(),
                radius * (u / radius).cos() - radius,
            );
            format!("(at: ({x}, {v}, {z}), axis: (1.0, 0.3, 0.0))")
        })
        .collect();
    let mut sim = build(
        plate(n, Some(f64::from(radius))),
        &bodies.join(", "),
        "tentacles: 6, rest_length: 0.1, max_length: 0.7",
        &behaviours(0.05, 30.0, 0.05, 0.1),
    );
    // Facet sag of the 0.25 m wide faces: r (1 - cos(h / 2r)).
    let h = 4.0 / n as f32;
    let sag = radius * (1.0 - (h / (2.0 * radius)).cos());
    let mut longest: f32 = 0.0;
    for _ in 0..40 {
        sim.step().unwrap();
        let world = sim.world_mut();
        let mut far: f32 = 0.0;
        let mut worst_band: f32 = 0.0;
        let rows: Vec<(Vec3, Vec3, f32)> = {
            let mut q = world.query::<(&Tentacle, &TentacleOf, &Tip)>();
            q.iter(world)
                .map(|(t, of, tip)| {
                    (
                        world.get::<BodyCore>(of.0).unwrap().position,
                        tip.position,
                        t.max_length,
                    )
                })
                .collect()
        };
        let surface = world.resource::<BodySurface>();
        for (core, tip, max) in rows {
            let len = core.distance(tip);
            assert!(len <= max + 1e-5, "tentacle {len} m > {max} m");
            longest = longest.max(len);
            // On the faceted mesh (closest point over every triangle, brute force) ...
            let d = (0..surface.triangles.len())
                .map(|t| {
                    let [a, b, c] = surface.corners(t);
                    deep_trails::geom::closest_point_on_triangle(tip, a, b, c).distance(tip)
                })
                .fold(f32::INFINITY, f32::min);
            far = far.max(d);
            // ... and so within the facet band of the analytic cylinder.
            // Between the inscribed facets and the cylinder itself.
            let rho = (tip.x * tip.x + (tip.z + radius).powi(2)).sqrt();
            assert!(rho <= radius + 1e-5, "tip outside the cylinder: {rho}");
            worst_band = worst_band.max(radius - rho);
        }
        assert!(far < 1e-5, "a tip is {far} m off the mesh");
        assert!(
            worst_band <= sag + 1e-5,
            "a tip is {worst_band} m off the cylinder (sag {sag})"
        );
    }
    assert!(longest > 0.69, "the limit was reached: longest {longest} m");
}
