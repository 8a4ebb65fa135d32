//! Keyword-deck writer for the same subset the reader takes. Data cards are written in
//! comma-separated free format with shortest round-trip numbers, so reading the file back gives
//! exactly the same model; `$` comment lines name the fields.

use crate::fe::constraints;
use crate::fe::material::Material;
use crate::fe::model::{Model, SpcTarget};
use std::fmt::Write;

fn row(out: &mut String, vals: &[String]) {
    out.push_str(&vals.join(","));
    out.push('\n');
}

fn f(v: f64) -> String {
    // Rust's Display for f64 is the shortest text that reads back to the same value.
    format!("{v:?}")
}

/// The model as keyword-deck text. Kinetic-energy damping and the static stop have no keyword
/// and are noted in a comment only.
pub fn write_deck(m: &Model) -> String {
    let mut o = String::new();
    let c = &m.control;
    o.push_str(
        "$ written by deep-trails (free format: comma-separated fields)\n*KEYWORD\n*TITLE\n",
    );
    let _ = writeln!(
        o,
        "{}",
        if m.title.is_empty() {
            "deep trails"
        } else {
            &m.title
        }
    );
    o.push_str("*CONTROL_TERMINATION\n$ ENDTIM,ENDCYC\n");
    row(&mut o, &[f(c.end_time), c.end_cycle.to_string()]);
    o.push_str("*CONTROL_TIMESTEP\n$ DTINIT,TSSFAC,ISDO,TSLIMT,DT2MS\n");
    row(
        &mut o,
        &[f(0.0), f(c.tssfac), c.isdo.to_string(), f(0.0), f(c.dt2ms)],
    );
    o.push_str("*CONTROL_SHELL\n$ WRPANG,ESORT,IRNXX,ISTUPD,THEORY,BWC\n");
    row(
        &mut o,
        &[
            "20.0".into(),
            "0".into(),
            "-1".into(),
            "0".into(),
            "2".into(),
            if c.bwc { "1" } else { "2" }.into(),
        ],
    );
    o.push_str("*CONTROL_HOURGLASS\n$ IHQ,QH\n");
    row(&mut o, &[c.hourglass.ihq.to_string(), f(c.hourglass.qm)]);
    if let Some(dr) = &c.dynamic_relaxation {
        o.push_str("*CONTROL_DYNAMIC_RELAXATION\n$ NRCYCK,DRTOL,DRFCTR,DRTERM,TSSFDR,IRELAL,EDTTL,IDRFLG\n");
        row(
            &mut o,
            &[
                dr.nrcyck.to_string(),
                f(dr.drtol),
                f(dr.drfctr),
                f(dr.drterm),
                "0.0".into(),
                "0".into(),
                "0.0".into(),
                "1".into(),
            ],
        );
    }
    if c.kinetic_energy_damping || c.static_tolerance > 0.0 {
        let _ = writeln!(
            o,
            "$ note: kinetic-energy damping = {}, static stop tolerance = {} (no keyword; not read back)",
            c.kinetic_energy_damping, c.static_tolerance
        );
    }
    for h in &m.hourglasses {
        o.push_str("*HOURGLASS\n$ HGID,IHQ,QM\n");
        row(&mut o, &[h.id.to_string(), h.ihq.to_string(), f(h.qm)]);
    }
    for p in &m.parts {
        o.push_str("*PART\n");
        let _ = writeln!(
            o,
            "{}",
            if p.heading.is_empty() {
                "part"
            } else {
                &p.heading
            }
        );
        o.push_str("$ PID,SECID,MID,EOSID,HGID\n");
        row(
            &mut o,
            &[
                p.id.to_string(),
                p.section.to_string(),
                p.material.to_string(),
                "0".into(),
                p.hourglass.to_string(),
            ],
        );
    }
    for s in &m.sections {
        o.push_str("*SECTION_SHELL\n$ SECID,ELFORM,SHRF,NIP\n");
        row(
            &mut o,
            &[
                s.id.to_string(),
                s.elform.to_string(),
                f(s.shear_factor),
                s.nip.to_string(),
            ],
        );
        o.push_str("$ T1,T2,T3,T4\n");
        row(
            &mut o,
            &std::array::from_fn::<String, 4, _>(|_| f(s.thickness)),
        );
    }
    for mat in &m.materials {
        match mat {
            Material::Elastic(e) => {
                o.push_str("*MAT_ELASTIC\n$ MID,RO,E,PR\n");
                row(&mut o, &[e.id.to_string(), f(e.ro), f(e.e), f(e.pr)]);
            }
            Material::PlasticKinematic(p) => {
                o.push_str("*MAT_PLASTIC_KINEMATIC\n$ MID,RO,E,PR,SIGY,ETAN,BETA\n");
                row(
                    &mut o,
                    &[
                        p.id.to_string(),
                        f(p.ro),
                        f(p.e),
                        f(p.pr),
                        f(p.sigy),
                        f(p.etan),
                        f(p.beta),
                    ],
                );
                o.push_str("$ SRC,SRP,FS,VP\n");
                row(&mut o, &[f(p.src), f(p.srp), f(p.fs), f(p.vp)]);
            }
        }
    }
    o.push_str("*NODE\n$ NID,X,Y,Z\n");
    for n in &m.nodes {
        row(&mut o, &[n.id.to_string(), f(n.x[0]), f(n.x[1]), f(n.x[2])]);
    }
    o.push_str("*ELEMENT_SHELL\n$ EID,PID,N1,N2,N3,N4\n");
    for s in &m.shells {
        let mut v = vec![s.id.to_string(), s.part.to_string()];
        v.extend(s.nodes.iter().map(|n| n.to_string()));
        row(&mut o, &v);
    }
    for (sid, ids) in &m.node_sets {
        o.push_str("*SET_NODE_LIST\n$ SID\n");
        let _ = writeln!(o, "{sid}");
        for chunk in ids.chunks(8) {
            row(
                &mut o,
                &chunk.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
            );
        }
    }
    for spc in &m.spcs {
        let (kw, id) = match spc.target {
            SpcTarget::Node(n) => (
                "*BOUNDARY_SPC_NODE\n$ NID,CID,DOFX,DOFY,DOFZ,DOFRX,DOFRY,DOFRZ\n",
                n,
            ),
            SpcTarget::Set(s) => (
                "*BOUNDARY_SPC_SET\n$ NSID,CID,DOFX,DOFY,DOFZ,DOFRX,DOFRY,DOFRZ\n",
                s,
            ),
        };
        o.push_str(kw);
        let mut v = vec![id.to_string(), "0".into()];
        for a in 0..3 {
            v.push(u8::from(spc.dofs & constraints::translation(a) != 0).to_string());
        }
        for a in 0..3 {
            v.push(u8::from(spc.dofs & constraints::rotation(a) != 0).to_string());
        }
        row(&mut o, &v);
    }
    for cv in &m.curves {
        o.push_str("*DEFINE_CURVE\n$ LCID,SIDR,SFA,SFO,OFFA,OFFO\n");
        row(
            &mut o,
            &[
                cv.id.to_string(),
                cv.sidr.to_string(),
                f(cv.sfa),
                f(cv.sfo),
                f(cv.offa),
                f(cv.offo),
            ],
        );
        o.push_str("$ A1,O1\n");
        for (a, v) in &cv.points {
            row(&mut o, &[f(*a), f(*v)]);
        }
    }
    for b in &m.body_loads {
        let _ = writeln!(
            o,
            "*LOAD_BODY_{}\n$ LCID,SF,LCIDDR (SF > 0 pulls toward -axis)",
            ["X", "Y", "Z"][b.axis]
        );
        row(
            &mut o,
            &[b.curve.to_string(), f(b.sf), b.curve_dr.to_string()],
        );
    }
    if !m.point_loads.is_empty() {
        o.push_str("*LOAD_NODE_POINT\n$ NID,DOF,LCID,SF\n");
        for p in &m.point_loads {
            row(
                &mut o,
                &[
                    p.node.to_string(),
                    p.dof.to_string(),
                    p.curve.to_string(),
                    f(p.sf),
                ],
            );
        }
    }
    if let Some(d) = &m.damping {
        o.push_str("*DAMPING_GLOBAL\n$ LCID,VALDMP,STX,STY,STZ,SRX,SRY,SRZ\n");
        let mut v = vec![d.curve.to_string(), f(d.value)];
        v.extend(d.scale.iter().map(|s| f(*s)));
        row(&mut o, &v);
    }
    if !m.history_nodes.is_empty() {
        o.push_str("*DATABASE_HISTORY_NODE\n");
        for chunk in m.history_nodes.chunks(8) {
            row(
                &mut o,
                &chunk.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
            );
        }
    }
    o.push_str("*DATABASE_GLSTAT\n$ DT\n");
    row(&mut o, &[f(c.output_dt)]);
    o.push_str("*END\n");
    o
}
