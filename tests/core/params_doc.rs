//! Every parameter of every registered system and spawner is declared once: the documented
//! parameters are exactly the fields serde reads, each with a doc and a unit, and each default
//! written back as `Name(field: <default>)` deserialises.

use deep_trails::sim::registry::ParamDoc;
use deep_trails::sim::{SimulationBuilder, SystemRegistry};

fn check_entry(
    kind: &str,
    name: &str,
    doc: &str,
    params: &[ParamDoc],
    fields: &[String],
    check: impl Fn(&str) -> Result<(), String>,
) {
    assert!(!doc.is_empty(), "{kind} `{name}` has no doc");
    let mut documented: Vec<&str> = params.iter().map(|p| p.name).collect();
    documented.sort_unstable();
    let mut serialized: Vec<&str> = fields.iter().map(String::as_str).collect();
    serialized.sort_unstable();
    assert_eq!(
        documented, serialized,
        "{kind} `{name}`: documented parameters vs serde fields"
    );
    for p in params {
        assert!(!p.doc.is_empty(), "`{name}.{}` has no doc", p.name);
        assert!(
            !p.unit.is_empty(),
            "`{name}.{}` has no trailing [unit] in its doc",
            p.name
        );
        assert!(
            !p.doc.contains("(default"),
            "`{name}.{}`: the default is read from `Default`, not written in the doc",
            p.name
        );
        let text = format!("({}: {})", p.name, p.default);
        check(&text).unwrap_or_else(|e| panic!("`{name}{text}` does not deserialise: {e}"));
    }
}

fn registry() -> SystemRegistry {
    SimulationBuilder::new().registry().clone()
}

#[test]
fn every_parameter_is_a_documented_field_with_a_unit() {
    let reg = registry();
    let mut n = 0;
    for e in reg.systems() {
        check_entry(
            "system",
            e.name,
            e.doc,
            &e.params,
            &e.serialized_fields,
            |t| e.check_params(t),
        );
        n += e.params.len();
    }
    for e in reg.spawners() {
        check_entry(
            "spawner",
            e.name,
            e.doc,
            &e.params,
            &e.serialized_fields,
            |t| e.check_params(t),
        );
        n += e.params.len();
    }
    // The registry holds the built-in trails, planes, mesh and structure behaviours.
    assert!(
        reg.systems().count() >= 15 && n >= 60,
        "{} systems, {n} parameters",
        reg.systems().count()
    );
}

#[test]
fn a_wrong_field_or_value_is_rejected() {
    let reg = registry();
    let diffuse = reg.system("Diffuse").expect("Diffuse is registered");
    assert!(diffuse.check_params("(rat: 1.0)").is_err());
    assert!(diffuse.check_params("(rate: \"fast\")").is_err());
    assert!(diffuse.check_params("(rate: 0.5)").is_ok());
}

#[test]
fn list_systems_prints_type_unit_default_and_doc_from_the_declaration() {
    let text = deep_trails::cli::list_systems::render(&SimulationBuilder::new());
    let reg = registry();
    let sense = reg.system("Sense").unwrap();
    let offset = sense.params.iter().find(|p| p.name == "offset").unwrap();
    assert_eq!((offset.ty, offset.unit.as_str()), ("f32", "voxels"));
    // Jones (2010) sensor offset SO = 9 voxels is the engine's default.
    assert_eq!(offset.default.parse::<f32>().unwrap(), 9.0);
    assert!(
        text.contains("- offset         f32 [voxels] = 9.0"),
        "{text}"
    );
    for e in reg.systems() {
        for p in &e.params {
            assert!(
                text.contains(&p.doc),
                "`{}.{}` doc missing from list-systems",
                e.name,
                p.name
            );
        }
    }
}
