//! `OrnamentAnalysis(...)`: the bare shell's FE model again, with the elements under the
//! ornament network turned into a thicker carbon-fibre shell part (the ribs), run under the same
//! supports and load; bare and ornamented results side by side.

use super::carbon::{Ply, T300_EPOXY_DENSITY};
use super::network::OrnamentNetwork;
use crate::fe::material::{Elastic, Material};
use crate::fe::model::{Model, Part, Section};
use crate::fe::state::FeState;
use crate::fe::strain_energy::{element_mass, element_strain_energy};
use crate::fe::{FeResults, StructureResults};
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Fault, Phase};
use bevy_ecs::prelude::*;
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};

/// The rib laminate (`*MAT_ELASTIC`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RibMaterial {
    /// Density in kg/m^3.
    pub density: f64,
    /// Young's modulus in Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
}

impl Default for RibMaterial {
    /// Quasi-isotropic T300 / epoxy ([`Ply::T300_EPOXY`], [`T300_EPOXY_DENSITY`]): 54.1 GPa,
    /// 0.307, 1536 kg/m^3.
    fn default() -> Self {
        let (e, nu) = Ply::T300_EPOXY.quasi_isotropic();
        Self {
            density: T300_EPOXY_DENSITY,
            youngs_modulus: e,
            poisson_ratio: nu,
        }
    }
}

crate::sim_params! {
/// Structural re-analysis of the shell with carbon-fibre ribs along the ornament.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrnamentAnalysis {
    /// Rib laminate, *MAT_ELASTIC (density kg/m^3, modulus Pa, Poisson's ratio); default
    /// quasi-isotropic T300 / epoxy [-].
    pub rib_material: RibMaterial,
    /// Thickness of the rib elements; 0 takes the rib diameter of the network [m].
    pub rib_thickness: f64,
    /// An element is a rib element when its centre lies within this distance of a network
    /// line; 0 takes half of each element's size (square root of its area) [m].
    pub rib_half_width: f64,
}
}

impl Default for OrnamentAnalysis {
    fn default() -> Self {
        Self {
            rib_material: RibMaterial::default(),
            rib_thickness: 0.0,
            rib_half_width: 0.0,
        }
    }
}

/// Bare and ornamented analyses, side by side.
#[derive(Resource, Debug, Clone)]
pub struct OrnamentResults {
    /// The ornamented model (the bare one plus the rib part).
    pub model: Model,
    /// Its results.
    pub results: FeResults,
    /// Per element of the model: true for a rib element.
    pub rib: Vec<bool>,
    /// The numbers of the `ornament` summary section.
    pub summary: OrnamentSummary,
}

/// The `ornament` summary section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrnamentSummary {
    /// Largest displacement of the bare shell at its final state [m].
    pub max_displacement_bare: f64,
    /// Largest displacement of the ornamented shell at its final state [m].
    pub max_displacement_ornamented: f64,
    /// Bare over ornamented largest displacement [1].
    pub displacement_reduction: f64,
    /// Largest von Mises stress (top or bottom) of the bare shell [Pa].
    pub max_von_mises_bare: f64,
    /// Largest von Mises stress of the ornamented shell [Pa].
    pub max_von_mises_ornamented: f64,
    /// Mass of the ribs over the mass of the bare shell [1].
    pub ornament_mass_fraction: f64,
    /// Share of the ornamented structure's strain energy held by the ribs [1].
    pub stress_share_ornament: f64,
    /// Rib elements.
    pub rib_elements: usize,
    /// Rib thickness [m].
    pub rib_thickness: f64,
    /// Rib laminate density [kg/m^3], modulus [Pa] and Poisson's ratio.
    pub rib_material: [f64; 3],
}

impl SimSystem for OrnamentAnalysis {
    const NAME: &'static str = "OrnamentAnalysis";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str = "Re-runs the bare shell's FE model with carbon-fibre rib elements along the ornament network (same supports and load).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![
            Need {
                what: "the bare shell's analysis",
                providers: &["Structure"],
            },
            Need {
                what: "the ornament network",
                providers: &["BuildOrnament"],
            },
        ]
    }
    fn validate(&self) -> Result<(), SystemError> {
        let m = &self.rib_material;
        if !(m.density > 0.0
            && m.youngs_modulus > 0.0
            && m.poisson_ratio > -1.0
            && m.poisson_ratio < 0.5)
        {
            return Err(SystemError::invalid(
                "rib_material",
                "density > 0, modulus > 0, Poisson's ratio in (-1, 0.5)",
                format!("{m:?}"),
            ));
        }
        if !(self.rib_thickness >= 0.0 && self.rib_half_width >= 0.0) {
            return Err(SystemError::invalid(
                "rib_thickness, rib_half_width",
                ">= 0 m",
                format!("{} and {}", self.rib_thickness, self.rib_half_width),
            ));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let p = self.clone();
        Ok(system(move |world: &mut World| {
            if let Err(e) = run_ornament(world, &p) {
                world
                    .resource_mut::<Fault>()
                    .raise(format!("ornament: {e}"));
            }
        }))
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + t * ab)
}

/// Which elements of `model` lie under the network: centre within the half width of a line.
pub fn rib_elements(model: &Model, net: &OrnamentNetwork, half_width: f64) -> Vec<bool> {
    let index = model.node_index().unwrap_or_default();
    let segments: Vec<(Vec3, Vec3)> = net
        .edges
        .iter()
        .map(|&[a, b]| (net.nodes[a as usize], net.nodes[b as usize]))
        .collect();
    model
        .shells
        .iter()
        .map(|s| {
            let x: Vec<DVec3> = s
                .nodes
                .iter()
                .map(|n| DVec3::from(model.nodes[index[n]].x))
                .collect();
            let k = if s.is_triangle() { 3 } else { 4 };
            let centre = x[..k].iter().sum::<DVec3>() / k as f64;
            let area = 0.5 * (x[2] - x[0]).cross(x[3] - x[1]).length();
            let reach = if half_width > 0.0 {
                half_width
            } else {
                0.5 * area.sqrt()
            };
            let c = centre.as_vec3();
            segments
                .iter()
                .any(|&(a, b)| f64::from(segment_distance(c, a, b)) <= reach)
        })
        .collect()
}

/// The ornamented model: `bare` with the `rib` elements in a new carbon part.
pub fn ornamented_model(bare: &Model, rib: &[bool], p: &OrnamentAnalysis, thickness: f64) -> Model {
    let mut m = bare.clone();
    let next = |ids: &mut dyn Iterator<Item = u32>| ids.max().unwrap_or(0) + 1;
    let part = next(&mut m.parts.iter().map(|x| x.id));
    let section = next(&mut m.sections.iter().map(|x| x.id));
    let material = next(&mut m.materials.iter().map(Material::id));
    let shell_section = m.sections.first().cloned();
    m.title = format!("{} with carbon-fibre ribs", bare.title);
    m.parts.push(Part {
        id: part,
        heading: "carbon ribs".into(),
        section,
        material,
        hourglass: 0,
    });
    m.sections.push(Section {
        id: section,
        thickness,
        ..shell_section.unwrap_or(Section {
            id: section,
            elform: 2,
            shear_factor: 5.0 / 6.0,
            nip: 2,
            thickness,
        })
    });
    m.materials.push(Material::Elastic(Elastic {
        id: material,
        ro: p.rib_material.density,
        e: p.rib_material.youngs_modulus,
        pr: p.rib_material.poisson_ratio,
    }));
    for (s, &r) in m.shells.iter_mut().zip(rib) {
        if r {
            s.part = part;
        }
    }
    m
}

/// Final-state largest displacement and von Mises stress of a run.
fn final_maxima(r: &FeResults) -> (f64, f64) {
    let Some(f) = r.frames.last() else {
        return (0.0, 0.0);
    };
    let u = f
        .displacement
        .iter()
        .map(|d| DVec3::from(*d).length())
        .fold(0.0, f64::max);
    let vm = f
        .vm_top
        .iter()
        .chain(&f.vm_bottom)
        .copied()
        .fold(0.0, f64::max);
    (u, vm)
}

fn run_ornament(world: &mut World, p: &OrnamentAnalysis) -> Result<(), String> {
    let bare = world
        .get_resource::<StructureResults>()
        .ok_or("needs the bare shell's analysis (a Structure entry)")?
        .clone();
    let net = world
        .get_resource::<OrnamentNetwork>()
        .ok_or("needs the ornament network (a BuildOrnament entry)")?
        .clone();
    let bare_mass: f64 = {
        let s = world
            .get_resource::<FeState>()
            .ok_or("needs the bare shell's FE state")?;
        (0..s.conn.len()).map(|e| element_mass(s, e)).sum()
    };
    let thickness = if p.rib_thickness > 0.0 {
        p.rib_thickness
    } else {
        2.0 * f64::from(net.rib_radius)
    };
    let rib = rib_elements(&bare.model, &net, p.rib_half_width);
    let model = ornamented_model(&bare.model, &rib, p, thickness);
    let progress = crate::sim::Progress::of(world);
    let mut fe_world = World::new();
    let solver = crate::fe::Solver::new(&mut fe_world, &model).map_err(|e| e.to_string())?;
    tracing::info!(
        "ornament: {} of {} elements are carbon ribs, {:.4} m thick",
        rib.iter().filter(|r| **r).count(),
        rib.len(),
        thickness
    );
    progress.begin("ornament fe", 1000);
    let results = solver.run(|f| progress.advance((f * 1000.0) as u64));
    progress.finish();
    let results = results.map_err(|e| e.to_string())?;
    let state = fe_world.resource::<FeState>();
    let (mut rib_energy, mut energy, mut rib_mass) = (0.0, 0.0, 0.0);
    for (e, &r) in rib.iter().enumerate() {
        let u = element_strain_energy(state, e);
        energy += u;
        if r {
            rib_energy += u;
            rib_mass += element_mass(state, e);
        }
    }
    let (u_bare, vm_bare) = final_maxima(&bare.results);
    let (u_orn, vm_orn) = final_maxima(&results);
    let summary = OrnamentSummary {
        max_displacement_bare: u_bare,
        max_displacement_ornamented: u_orn,
        displacement_reduction: if u_orn > 0.0 { u_bare / u_orn } else { 0.0 },
        max_von_mises_bare: vm_bare,
        max_von_mises_ornamented: vm_orn,
        ornament_mass_fraction: if bare_mass > 0.0 {
            rib_mass / bare_mass
        } else {
            0.0
        },
        stress_share_ornament: if energy > 0.0 {
            rib_energy / energy
        } else {
            0.0
        },
        rib_elements: rib.iter().filter(|r| **r).count(),
        rib_thickness: thickness,
        rib_material: [
            p.rib_material.density,
            p.rib_material.youngs_modulus,
            p.rib_material.poisson_ratio,
        ],
    };
    tracing::info!(
        "ornament: displacement {:.4e} -> {:.4e} m ({:.2}x), ribs {:.1} % of the shell's mass, {:.1} % of the strain energy",
        u_bare,
        u_orn,
        summary.displacement_reduction,
        100.0 * summary.ornament_mass_fraction,
        100.0 * summary.stress_share_ornament
    );
    world.insert_resource(OrnamentResults {
        model,
        results,
        rib,
        summary,
    });
    Ok(())
}
