//! A plugin from outside the crate adds its own output file and `summary.json` section, and
//! reads the run's progress, without touching `io`: the run goes through the same library
//! calls as `deep-trails run` (build, run, build every output in memory, write atomically).

use bevy_ecs::prelude::*;
use deep_trails::prelude::*;
use deep_trails::sim::outputs::{Files, OutputRegistry};
use deep_trails::sim::{OutputError, ProgressSink, RegisterOutputs};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex};

sim_params! {
    /// Pours `amount` into every voxel each step (Emit) and records the field total (Record).
    #[derive(Debug, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct Pour {
        /// Added to every voxel each step [field units].
        amount: f32,
    }
}

/// Field total after each step.
#[derive(Resource, Default)]
struct PourTotals(Vec<f64>);

impl SimSystem for Pour {
    const NAME: &'static str = "Pour";
    const PHASE: Phase = Phase::Emit;
    const DOC: &'static str = "Adds `amount` to every voxel each step and records the total.";
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<PourTotals>();
        let a = self.amount;
        Ok(system(
            move |mut f: ResMut<VoxelField>, mut t: ResMut<PourTotals>| {
                f.values_mut().iter_mut().for_each(|v| *v += a);
                let total = f.total();
                t.0.push(total);
            },
        ))
    }
}

/// `pour/totals.csv`: `step,total` per step, totals with three decimals.
fn totals_csv(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(t) = world.get_resource::<PourTotals>() else {
        return Ok(None);
    };
    let mut text = String::from("step,total\n");
    for (k, total) in t.0.iter().enumerate() {
        text.push_str(&format!("{},{total:.3}\n", k + 1));
    }
    Ok(Some(vec![("pour/totals.csv".into(), text.into_bytes())]))
}

/// The `pour` section: steps recorded and the final total.
fn pour_section(world: &World) -> Option<serde_json::Value> {
    let t = world.get_resource::<PourTotals>()?;
    Some(serde_json::json!({ "steps": t.0.len(), "final_total": t.0.last() }))
}

struct PourPlugin;
impl bevy_app::Plugin for PourPlugin {
    fn build(&self, app: &mut bevy_app::App) {
        app.add_sim_system::<Pour>()
            .add_output("pour", totals_csv)
            .add_summary_section("pour", pour_section);
    }
}

/// A 4 x 4 x 4 field (64 voxels), 3 steps of 2.0 per voxel: totals 128, 256, 384 exactly.
const SCENE: &str = r#"Scene(
    name: "pour",
    field: Field(dims: (4, 4, 4), voxel_size: 1.0),
    stages: [Stage(name: "pouring", run: Steps(3), systems: [Pour(amount: 2.0)])],
)"#;

#[test]
fn a_plugin_writes_its_own_file_and_summary_section() {
    let mut sim = Simulation::builder()
        .add_plugin(PourPlugin)
        .build_str(SCENE, "pour.ron")
        .unwrap();
    sim.run(|_, _, _| {}).unwrap();
    let files = sim.outputs(1, 0.5).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in &files {
        deep_trails::io::write_atomic(&dir.path().join(name), bytes).unwrap();
    }

    // Analytic totals: 64 voxels x 2.0 x k after step k (exact in f32 and f64).
    let expected: String = std::iter::once("step,total\n".to_string())
        .chain((1..=3).map(|k| format!("{k},{:.3}\n", 64.0 * 2.0 * k as f64)))
        .collect();
    assert_eq!(expected, "step,total\n1,128.000\n2,256.000\n3,384.000\n");
    let written = std::fs::read(dir.path().join("pour/totals.csv")).unwrap();
    assert_eq!(written, expected.as_bytes());

    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["pour"],
        serde_json::json!({ "steps": 3, "final_total": 384.0 })
    );
    // The engine's own keys are still there, beside the built-in field output.
    assert_eq!(summary["schema_version"], 1);
    assert_eq!(summary["version"]["crate"], env!("CARGO_PKG_VERSION"));
    assert_eq!(summary["scene"]["name"], "pour");
    assert_eq!(summary["timing"]["threads"], 1);
    assert_eq!(summary["timing"]["wall_seconds"], 0.5);
    assert_eq!(summary["stages"][0]["steps"], 3);
    // the stage's time sits under timing, beside its name, not among the results
    assert!(summary["stages"][0].get("seconds").is_none());
    assert_eq!(
        summary["timing"]["stages"][0]["name"],
        summary["stages"][0]["name"]
    );
    assert!(summary["timing"]["stages"][0]["seconds"].is_f64());
    assert!(summary.get("trails").is_none() && summary.get("fe").is_none());
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names.last(), Some(&"summary.json"));
    assert_eq!(
        summary["files"],
        serde_json::json!(names),
        "files lists every file written"
    );
    assert!(names.contains(&"field.vti"), "{names:?}");
}

#[test]
fn outputs_keep_the_plugins_registration_order() {
    let sim = Simulation::builder()
        .add_plugin(PourPlugin)
        .build_str(SCENE, "pour.ron")
        .unwrap();
    let reg = sim.world().resource::<OutputRegistry>();
    // Built-in plugins first (field, trails, planes, mesh, fe, bodies), then the user's.
    let sections: Vec<_> = reg.sections().collect();
    assert_eq!(
        sections,
        [
            "field", "trails", "network", "planes", "mesh", "isomesh", "fe", "bodies", "ornament",
            "pour"
        ]
    );
    assert_eq!(reg.outputs().next(), Some("field"));
    assert_eq!(reg.outputs().last(), Some("pour"));
}

/// Two outputs writing one file, or an output that fails, stop the run's outputs as a whole.
#[test]
fn a_failing_or_clashing_output_builds_nothing() {
    fn clash(_: &World) -> Result<Option<Files>, OutputError> {
        Ok(Some(vec![("pour/totals.csv".into(), b"other".to_vec())]))
    }
    fn broken(_: &World) -> Result<Option<Files>, OutputError> {
        Err(OutputError::invalid("broken.bin", "no data"))
    }
    struct Extra(fn(&World) -> Result<Option<Files>, OutputError>);
    impl bevy_app::Plugin for Extra {
        fn build(&self, app: &mut bevy_app::App) {
            app.add_output("extra", self.0);
        }
    }
    for (f, says) in [
        (
            clash as fn(&World) -> _,
            "outputs `pour` and `extra` both write pour/totals.csv",
        ),
        (broken, "broken.bin: no data; nothing written"),
    ] {
        let mut sim = Simulation::builder()
            .add_plugin(PourPlugin)
            .add_plugin(Extra(f))
            .build_str(SCENE, "pour.ron")
            .unwrap();
        sim.run(|_, _, _| {}).unwrap();
        let e = sim.outputs(1, 0.0).unwrap_err();
        assert_eq!(e.to_string(), says);
    }
}

/// Records every progress call as text.
#[derive(Clone, Default)]
struct Recorder(Arc<Mutex<Vec<String>>>);

impl ProgressSink for Recorder {
    fn begin(&self, label: &str, total: u64) {
        self.0
            .lock()
            .unwrap()
            .push(format!("begin {label} {total}"));
    }
    fn advance(&self, position: u64) {
        self.0.lock().unwrap().push(format!("advance {position}"));
    }
    fn finish(&self) {
        self.0.lock().unwrap().push("finish".into());
    }
}

#[test]
fn stages_report_progress_through_the_installed_sink() {
    let two = SCENE.replace(
        r#"[Stage(name: "pouring", run: Steps(3), systems: [Pour(amount: 2.0)])]"#,
        r#"[Stage(name: "pouring", run: Steps(3), systems: [Pour(amount: 2.0)]),
            Stage(name: "more", run: Steps(2), systems: [Pour(amount: 1.0)])]"#,
    );
    let mut sim = Simulation::builder()
        .add_plugin(PourPlugin)
        .build_str(&two, "pour.ron")
        .unwrap();
    let rec = Recorder::default();
    sim.set_progress(rec.clone());
    sim.run(|_, _, _| {}).unwrap();
    let calls = rec.0.lock().unwrap().clone();
    assert_eq!(
        calls,
        [
            "begin pouring 3",
            "advance 1",
            "advance 2",
            "advance 3",
            "finish",
            "begin more 2",
            "advance 1",
            "advance 2",
            "finish"
        ]
    );
}
