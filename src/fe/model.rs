//! The FE model: the input description that a keyword deck or a structure stage builds.
//!
//! Ids are the user's (deck) ids; [`Model::validate`] checks every reference and range before any
//! work starts, so the solver can index without further checks. Units are consistent (SI in the
//! paper's runs: m, kg, s, N, Pa).

use super::error::{ModelError, Subject};
use super::loads::{BodyLoad, LoadCurve, PointLoad};
use super::material::Material;
use std::collections::BTreeMap;

/// A node: id and initial position.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// User id (> 0).
    pub id: u32,
    /// Initial position.
    pub x: [f64; 3],
}

/// A shell element: four node ids (a triangle repeats its third node as the fourth).
#[derive(Debug, Clone, PartialEq)]
pub struct Shell {
    /// User id (> 0).
    pub id: u32,
    /// Part id.
    pub part: u32,
    /// Node ids N1..N4, counter-clockwise seen from the shell's top (+normal) side.
    pub nodes: [u32; 4],
}

impl Shell {
    /// True for a degenerate quad (N3 = N4).
    pub fn is_triangle(&self) -> bool {
        self.nodes[2] == self.nodes[3]
    }
}

/// A part: ties elements to a section, a material and an hourglass definition.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Part id.
    pub id: u32,
    /// Heading (name).
    pub heading: String,
    /// Section id.
    pub section: u32,
    /// Material id.
    pub material: u32,
    /// Hourglass id (0: the `*CONTROL_HOURGLASS` default).
    pub hourglass: u32,
}

/// A shell section (`*SECTION_SHELL`).
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Section id.
    pub id: u32,
    /// Element formulation as given (we always run Belytschko-Tsay, ELFORM 2).
    pub elform: i32,
    /// Transverse shear factor (LS-DYNA default 1.0; 5/6 recommended).
    pub shear_factor: f64,
    /// Through-thickness Gauss points, 1..=5 (default 2).
    pub nip: u32,
    /// Thickness in m.
    pub thickness: f64,
}

/// Hourglass control form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HourglassForm {
    /// IHQ 1-3: viscous (a fraction QM of critical damping of each hourglass mode).
    Viscous,
    /// IHQ 4-5: stiffness (Belytschko-Tsay coefficients, accumulated incrementally).
    Stiffness,
}

/// An hourglass definition (`*HOURGLASS` or the `*CONTROL_HOURGLASS` default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hourglass {
    /// Hourglass id (0 for the control default).
    pub id: u32,
    /// LS-DYNA IHQ as given (1..=5).
    pub ihq: i32,
    /// Coefficient QM (default 0.1; keep <= 0.15).
    pub qm: f64,
}

impl Hourglass {
    /// The form IHQ selects for shells (1-3 viscous, 4-5 stiffness).
    pub fn form(&self) -> HourglassForm {
        if self.ihq >= 4 {
            HourglassForm::Stiffness
        } else {
            HourglassForm::Viscous
        }
    }
}

impl Default for Hourglass {
    fn default() -> Self {
        Self {
            id: 0,
            ihq: 1,
            qm: 0.1,
        }
    }
}

/// Where a single-point constraint applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpcTarget {
    /// One node id (`*BOUNDARY_SPC_NODE`).
    Node(u32),
    /// A node set id (`*BOUNDARY_SPC_SET`).
    Set(u32),
}

/// A single-point constraint: the fixed DOFs (bit 0..5 = x, y, z, rx, ry, rz).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spc {
    /// Node or set.
    pub target: SpcTarget,
    /// Fixed degrees of freedom as a bit mask.
    pub dofs: u8,
}

/// Mass-proportional global damping (`*DAMPING_GLOBAL`): f = -D m v per DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalDamping {
    /// Curve of D over time (0: constant `value`).
    pub curve: u32,
    /// D in 1/s (critical for the lowest mode: 2 omega_1).
    pub value: f64,
    /// Scale factors for x, y, z, rx, ry, rz (a 0 in the deck means 1).
    pub scale: [f64; 6],
}

/// Dynamic relaxation (`*CONTROL_DYNAMIC_RELAXATION`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicRelaxation {
    /// Cycles between convergence checks (default 250).
    pub nrcyck: u32,
    /// Convergence tolerance on KE / KE_peak (default 0.001).
    pub drtol: f64,
    /// Velocity scale factor per cycle (default 0.995).
    pub drfctr: f64,
    /// Pseudo-time at which relaxation stops even if not converged (default: none, 0).
    pub drterm: f64,
}

impl Default for DynamicRelaxation {
    fn default() -> Self {
        Self {
            nrcyck: 250,
            drtol: 1e-3,
            drfctr: 0.995,
            drterm: 0.0,
        }
    }
}

/// Run control.
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// End time ENDTIM in s.
    pub end_time: f64,
    /// End cycle ENDCYC (0: none).
    pub end_cycle: u64,
    /// Time-step scale factor TSSFAC (default 0.9).
    pub tssfac: f64,
    /// Characteristic length rule ISDO: 0 = area / longest side, 1 = area / longest diagonal.
    pub isdo: i32,
    /// DT2MS: < 0 adds mass to elements whose step is below |DT2MS| (s); 0: off.
    pub dt2ms: f64,
    /// Default hourglass control (`*CONTROL_HOURGLASS`).
    pub hourglass: Hourglass,
    /// Belytschko-Wong-Chiang warping projection (`*CONTROL_SHELL` BWC = 1); LS-DYNA default off (2).
    pub bwc: bool,
    /// Dynamic relaxation before the transient, when present.
    pub dynamic_relaxation: Option<DynamicRelaxation>,
    /// Kinetic-energy damping (our own option, not a keyword): zero all velocities at each KE peak.
    pub kinetic_energy_damping: bool,
    /// Stop early when the static state is reached: KE / IE below this after the loads are constant (0: off).
    pub static_tolerance: f64,
    /// Output interval in s for histories and VTK frames (`*DATABASE_GLSTAT` DT; 0: end_time / 100).
    pub output_dt: f64,
}

impl Default for Control {
    fn default() -> Self {
        Self {
            end_time: 0.0,
            end_cycle: 0,
            tssfac: 0.9,
            isdo: 0,
            dt2ms: 0.0,
            hourglass: Hourglass::default(),
            bwc: false,
            dynamic_relaxation: None,
            kinetic_energy_damping: false,
            static_tolerance: 0.0,
            output_dt: 0.0,
        }
    }
}

/// The whole model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Model {
    /// Title.
    pub title: String,
    /// Nodes in input order.
    pub nodes: Vec<Node>,
    /// Shell elements in input order.
    pub shells: Vec<Shell>,
    /// Parts.
    pub parts: Vec<Part>,
    /// Sections.
    pub sections: Vec<Section>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Per-part hourglass definitions.
    pub hourglasses: Vec<Hourglass>,
    /// Node sets: id -> node ids.
    pub node_sets: BTreeMap<u32, Vec<u32>>,
    /// Single-point constraints.
    pub spcs: Vec<Spc>,
    /// Load curves.
    pub curves: Vec<LoadCurve>,
    /// Body loads (gravity).
    pub body_loads: Vec<BodyLoad>,
    /// Nodal point loads.
    pub point_loads: Vec<PointLoad>,
    /// Global damping.
    pub damping: Option<GlobalDamping>,
    /// Run control.
    pub control: Control,
    /// Node ids written to `nodout.csv`.
    pub history_nodes: Vec<u32>,
}

fn index_of<T>(
    items: &[T],
    id: impl Fn(&T) -> u32,
    what: &'static str,
) -> Result<BTreeMap<u32, usize>, ModelError> {
    let mut map = BTreeMap::new();
    for (i, item) in items.iter().enumerate() {
        if map.insert(id(item), i).is_some() {
            return Err(ModelError::Duplicate { what, id: id(item) });
        }
    }
    Ok(map)
}

fn invalid(what: Subject, message: impl Into<String>) -> ModelError {
    ModelError::Invalid {
        what,
        message: message.into(),
    }
}

impl Model {
    /// Node id -> index.
    pub fn node_index(&self) -> Result<BTreeMap<u32, usize>, ModelError> {
        index_of(&self.nodes, |n| n.id, "node")
    }

    /// Check every reference and range; called before any work starts.
    pub fn validate(&self) -> Result<(), ModelError> {
        if self.shells.is_empty() {
            return Err(ModelError::Empty);
        }
        let nodes = self.node_index()?;
        let parts = index_of(&self.parts, |p| p.id, "part")?;
        let sections = index_of(&self.sections, |s| s.id, "section")?;
        let materials = index_of(&self.materials, |m| m.id(), "material")?;
        let hgs = index_of(&self.hourglasses, |h| h.id, "hourglass")?;
        let curves = index_of(&self.curves, |c| c.id, "load curve")?;
        index_of(&self.shells, |s| s.id, "shell element")?;
        for n in &self.nodes {
            if n.x.iter().any(|c| !c.is_finite()) {
                return Err(invalid(Subject::Node(n.id), "coordinates must be finite"));
            }
        }
        for s in &self.shells {
            for &n in &s.nodes {
                if !nodes.contains_key(&n) {
                    return Err(ModelError::Missing {
                        what: "node",
                        id: n,
                        by: Subject::Shell(s.id),
                    });
                }
            }
            let distinct = (0..4)
                .filter(|&i| !s.nodes[..i].contains(&s.nodes[i]))
                .count();
            let degenerate_ok =
                s.nodes[0] != s.nodes[1] && s.nodes[1] != s.nodes[2] && s.nodes[0] != s.nodes[2];
            if distinct < 3 || !degenerate_ok || (distinct == 3 && !s.is_triangle()) {
                return Err(invalid(
                    Subject::Shell(s.id),
                    "needs 4 distinct nodes, or 3 with N3 = N4 for a triangle",
                ));
            }
            if !parts.contains_key(&s.part) {
                return Err(ModelError::Missing {
                    what: "part",
                    id: s.part,
                    by: Subject::Shell(s.id),
                });
            }
        }
        for p in &self.parts {
            let by = || Subject::Part(p.id);
            if !sections.contains_key(&p.section) {
                return Err(ModelError::Missing {
                    what: "section",
                    id: p.section,
                    by: by(),
                });
            }
            if !materials.contains_key(&p.material) {
                return Err(ModelError::Missing {
                    what: "material",
                    id: p.material,
                    by: by(),
                });
            }
            if p.hourglass != 0 && !hgs.contains_key(&p.hourglass) {
                return Err(ModelError::Missing {
                    what: "hourglass",
                    id: p.hourglass,
                    by: by(),
                });
            }
        }
        for s in &self.sections {
            let what = || Subject::Section(s.id);
            if !(s.thickness > 0.0 && s.thickness.is_finite()) {
                return Err(invalid(what(), "thickness T1 must be positive"));
            }
            if !(1..=5).contains(&s.nip) {
                return Err(invalid(
                    what(),
                    format!("NIP = {} is not supported (1..=5)", s.nip),
                ));
            }
            if !(s.shear_factor > 0.0 && s.shear_factor <= 1.0) {
                return Err(invalid(what(), "SHRF must be in (0, 1]"));
            }
        }
        for m in &self.materials {
            m.validate()?;
        }
        for h in self
            .hourglasses
            .iter()
            .chain(std::iter::once(&self.control.hourglass))
        {
            if !((1..=5).contains(&h.ihq) && h.qm >= 0.0 && h.qm <= 1.0) {
                return Err(invalid(
                    Subject::Hourglass(h.id),
                    "IHQ must be 1..=5 and QM in [0, 1]",
                ));
            }
        }
        for c in &self.curves {
            c.validate()?;
        }
        let curve_ref = |id: u32, by: Subject| {
            if id != 0 && !curves.contains_key(&id) {
                Err(ModelError::Missing {
                    what: "load curve",
                    id,
                    by,
                })
            } else {
                Ok(())
            }
        };
        for (index, b) in self.body_loads.iter().enumerate() {
            curve_ref(b.curve, Subject::BodyLoad { index, dr: false })?;
            curve_ref(b.curve_dr, Subject::BodyLoad { index, dr: true })?;
        }
        for (index, p) in self.point_loads.iter().enumerate() {
            let by = Subject::PointLoad {
                index,
                node: p.node,
            };
            curve_ref(p.curve, by)?;
            if !nodes.contains_key(&p.node) {
                return Err(ModelError::Missing {
                    what: "node",
                    id: p.node,
                    by,
                });
            }
        }
        if let Some(d) = &self.damping {
            curve_ref(d.curve, Subject::Keyword("*DAMPING_GLOBAL"))?;
            if !(d.value >= 0.0) {
                return Err(invalid(
                    Subject::Keyword("*DAMPING_GLOBAL"),
                    "VALDMP must be >= 0",
                ));
            }
        }
        for (sid, ids) in &self.node_sets {
            for n in ids {
                if !nodes.contains_key(n) {
                    return Err(ModelError::Missing {
                        what: "node",
                        id: *n,
                        by: Subject::NodeSet(*sid),
                    });
                }
            }
        }
        for (index, spc) in self.spcs.iter().enumerate() {
            match spc.target {
                SpcTarget::Node(n) if !nodes.contains_key(&n) => {
                    return Err(ModelError::Missing {
                        what: "node",
                        id: n,
                        by: Subject::Spc { index, set: false },
                    });
                }
                SpcTarget::Set(s) if !self.node_sets.contains_key(&s) => {
                    return Err(ModelError::Missing {
                        what: "node set",
                        id: s,
                        by: Subject::Spc { index, set: true },
                    });
                }
                _ => {}
            }
        }
        for (i, n) in self.history_nodes.iter().enumerate() {
            if !nodes.contains_key(n) {
                return Err(ModelError::Missing {
                    what: "node",
                    id: *n,
                    by: Subject::HistoryNode(i),
                });
            }
        }
        let c = &self.control;
        if !(c.end_time > 0.0 && c.end_time.is_finite()) && c.end_cycle == 0 {
            return Err(invalid(
                Subject::Keyword("*CONTROL_TERMINATION"),
                "ENDTIM must be positive (or ENDCYC set)",
            ));
        }
        if !(c.tssfac > 0.0 && c.tssfac <= 1.0) {
            return Err(invalid(
                Subject::Keyword("*CONTROL_TIMESTEP"),
                "TSSFAC must be in (0, 1]",
            ));
        }
        if !c.dt2ms.is_finite() || !(0..=1).contains(&c.isdo) {
            return Err(invalid(
                Subject::Keyword("*CONTROL_TIMESTEP"),
                "DT2MS must be finite and ISDO 0 or 1",
            ));
        }
        if !(c.output_dt >= 0.0 && c.output_dt.is_finite()) {
            return Err(invalid(
                Subject::Keyword("*DATABASE_GLSTAT"),
                "DT must be >= 0",
            ));
        }
        if let Some(dr) = &c.dynamic_relaxation
            && !(dr.drfctr > 0.0 && dr.drfctr <= 1.0 && dr.drtol > 0.0 && dr.nrcyck > 0)
        {
            return Err(invalid(
                Subject::Keyword("*CONTROL_DYNAMIC_RELAXATION"),
                "needs NRCYCK > 0, DRTOL > 0, 0 < DRFCTR <= 1",
            ));
        }
        Ok(())
    }

    /// Fixed-DOF mask per node id (SPCs on nodes and node sets merged).
    pub fn constraint_masks(&self) -> BTreeMap<u32, u8> {
        let mut out = BTreeMap::new();
        for spc in &self.spcs {
            let ids: &[u32] = match &spc.target {
                SpcTarget::Node(n) => std::slice::from_ref(n),
                SpcTarget::Set(s) => self.node_sets.get(s).map_or(&[], |v| v.as_slice()),
            };
            for &n in ids {
                *out.entry(n).or_insert(0) |= spc.dofs;
            }
        }
        out
    }
}
