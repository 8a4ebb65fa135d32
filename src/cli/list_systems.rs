//! `deep-trails list-systems`: the registry, with phases, parameters, units and defaults.

use super::CliError;
use crate::sim::SimulationBuilder;
use crate::sim::registry::ParamDoc;
use std::fmt::Write as _;

/// Render the registry as text.
pub fn render(builder: &SimulationBuilder) -> String {
    let reg = builder.registry();
    let mut s = String::from("Systems (write them in a stage's `systems: [...]`):\n");
    for e in reg.systems() {
        entry(
            &mut s,
            e.name,
            &e.phase.map(|p| format!("{p:?}")),
            e.doc,
            &e.params,
            &e.defaults,
        );
    }
    s.push_str("\nSpawners (write them in a stage's `spawn: [...]`):\n");
    for e in reg.spawners() {
        entry(&mut s, e.name, &None, e.doc, &e.params, &e.defaults);
    }
    s
}

fn entry(
    s: &mut String,
    name: &str,
    phase: &Option<String>,
    doc: &str,
    params: &[ParamDoc],
    defaults: &str,
) {
    let phase = phase
        .as_deref()
        .map(|p| format!("  [phase {p}]"))
        .unwrap_or_default();
    let _ = writeln!(s, "\n  {name}{phase}\n    {doc}");
    let _ = writeln!(
        s,
        "    defaults: {name}{}",
        defaults.trim_start_matches(|c: char| c != '(')
    );
    for p in params {
        let _ = writeln!(
            s,
            "    - {:<14} {} [{}] = {}\n        {}",
            p.name, p.ty, p.unit, p.default, p.doc
        );
    }
}

/// Run the command.
pub fn run() -> Result<(), CliError> {
    super::print(&render(&SimulationBuilder::new()));
    Ok(())
}
