//! Keyword-deck reader and writer: fixed and free format, unsupported input as errors or (lenient) warnings, round trip.

use crate::support::fe_models as fe_common;

use deep_trails::fe::deck::{Unsupported, read_deck, read_deck_file, write_deck};
use deep_trails::fe::model::SpcTarget;
use deep_trails::fe::run_model;

fn scene() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/fe/cantilever.k")
}

#[test]
fn reads_the_fixed_format_cantilever_deck() {
    let d = read_deck_file(&scene(), Unsupported::Error).expect("the example deck reads cleanly");
    let m = &d.model;
    assert_eq!((m.nodes.len(), m.shells.len()), (63, 40));
    assert_eq!(m.nodes[20].x, [0.5, 0.0, 0.0]);
    assert!(m.control.bwc);
    assert_eq!(m.control.end_time, 1.0);
    assert_eq!(m.control.hourglass.ihq, 4);
    assert_eq!(
        m.body_loads[0].pull(),
        [0.0, 0.0, -9.81],
        "SF 9.81 on *LOAD_BODY_Z pulls toward -Z"
    );
    assert_eq!(m.damping.unwrap().value, 84.0);
    assert_eq!(m.history_nodes, vec![21, 63]);
    assert_eq!(m.spcs[0].target, SpcTarget::Set(1));
    assert_eq!(m.node_sets[&1], vec![1, 22, 43]);
    assert_eq!(m.curves[0].value(0.15), 0.5);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
}

const FREE: &str = "*KEYWORD
*CONTROL_TERMINATION
0.1,0
*PART
p
1,1,1
*SECTION_SHELL
1,2,0.8333,2
0.01
*MAT_ELASTIC
1,1000.0,1e9,0.3
*NODE
1,0,0,0
2,1,0,0
3,1,1,0
4,0,1,0
*ELEMENT_SHELL
1,1,1,2,3,4
*BOUNDARY_SPC_NODE
1,0,1,1,1,0,0,0
*FOO_BAR
1,2,3
*LOAD_NODE_POINT
3,3,0,-1.0
*END
";

#[test]
fn free_format_unknown_keyword_fails_and_lenient_warns() {
    let d = read_deck("free.k", FREE, Unsupported::Warn).unwrap();
    assert_eq!(d.model.nodes[2].x, [1.0, 1.0, 0.0]);
    assert_eq!(d.model.sections[0].thickness, 0.01);
    assert_eq!(d.warnings.len(), 1);
    assert!(
        d.warnings[0].message.contains("*FOO_BAR") && d.warnings[0].line == 21,
        "{:?}",
        d.warnings
    );
    let e = read_deck("free.k", FREE, Unsupported::Error).unwrap_err();
    assert_eq!(e.line, 21);
    assert!(e.to_string().contains("--lenient"), "{e}");
    // A field read but not honoured (DTMIN) is listed too.
    let t = FREE.replace("0.1,0\n", "0.1,0,1e-9\n");
    let d = read_deck("free.k", &t, Unsupported::Warn).unwrap();
    assert!(
        d.warnings
            .iter()
            .any(|w| w.message.contains("DTMIN") && w.line == 3),
        "{:?}",
        d.warnings
    );
}

#[test]
fn malformed_fields_name_file_line_and_field() {
    let cases = [
        ("2,1,0,0\n", "2,abc,0,0\n", 14, "X of *NODE"),
        ("1,1,1,2,3,4\n", "1,1,1,2,x,4\n", 18, "N3 of *ELEMENT_SHELL"),
        (
            "1,1000.0,1e9,0.3\n",
            "1,1000.0,,0.3\n",
            11,
            "E of *MAT_ELASTIC",
        ),
        ("0.01\n", "-0.01\n", 9, "T1 of *SECTION_SHELL"),
    ];
    for (from, to, line, field) in cases {
        let t = FREE.replace(from, to);
        let e = read_deck("bad.k", &t, Unsupported::Warn).expect_err(to);
        let msg = e.to_string();
        assert_eq!(e.line, line, "{msg}");
        assert!(
            msg.starts_with(&format!("bad.k:{line}:")) && msg.contains(field),
            "{msg}"
        );
    }
}

#[test]
fn written_deck_reads_back_to_the_same_model_and_result() {
    let mut m = fe_common::cantilever(10, 2, 0.284);
    m.control.end_time = 0.01;
    m.control.output_dt = 0.005;
    m.damping = Some(deep_trails::fe::model::GlobalDamping {
        curve: 0,
        value: 50.0,
        scale: [1.0; 6],
    });
    let text = write_deck(&m);
    let back = read_deck("w.k", &text, Unsupported::Error)
        .expect("our own deck reads with unsupported input as errors")
        .model;
    assert_eq!(back, m);
    let a = run_model(&m).unwrap();
    let b = run_model(&back).unwrap();
    assert_eq!(a.frames, b.frames);
    assert_eq!(a.glstat, b.glstat);
}
