//! `PlaneCloud(...)`: at the end of the planes stage, orient the normals consistently and hand
//! on the [`PointCloud`] (plane origins with their frame Z axes as normals) to the mesh stage.

use super::orient::orient_normals;
use super::plane::{AgentPlane, PlaneState};
use super::stats::PlanesStats;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Fault, Phase};
use bevy_ecs::prelude::*;
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// The oriented point cloud handed to the mesh stage, in plane [`StableId`](crate::sim::StableId) order.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Stable ids of the planes.
    pub ids: Vec<u64>,
    /// Plane origins, m.
    pub points: Vec<Vec3>,
    /// Unit normals (frame Z axes).
    pub normals: Vec<Vec3>,
}

crate::sim_params! {
/// Hand-off parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlaneCloud {
    /// Orient the normals consistently first [bool].
    pub orient: bool,
    /// Neighbours per point of the orientation graph [points].
    pub k: usize,
}
}

impl Default for PlaneCloud {
    fn default() -> Self {
        Self { orient: true, k: 8 }
    }
}

impl SimSystem for PlaneCloud {
    const NAME: &'static str = "PlaneCloud";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str =
        "At stage end: orient plane normals consistently (Hoppe 1992) and hand on the point cloud.";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "agent planes",
            providers: &["Planes"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(1..=64).contains(&self.k) {
            return Err(SystemError::invalid("k", "in [1, 64]", self.k));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        world.init_resource::<PlanesStats>();
        let p = self.clone();
        Ok(system(
            move |mut commands: Commands,
                  state: Option<ResMut<PlaneState>>,
                  mut stats: ResMut<PlanesStats>,
                  mut fault: ResMut<Fault>,
                  mut planes: Query<&mut AgentPlane>| {
                let Some(mut state) = state else { return };
                match hand_off(&p, &mut state, &mut planes) {
                    Ok((cloud, flips)) => {
                        stats.flipped_normals_fixed += flips;
                        commands.insert_resource(cloud);
                    }
                    Err(e) => fault.raise(e),
                }
            },
        ))
    }
}

/// Read the planes (components are the truth), orient, write flipped frames back (a half turn
/// about X: Z and Y reverse, the tripod stays right-handed) and build the cloud.
fn hand_off(
    p: &PlaneCloud,
    state: &mut PlaneState,
    planes: &mut Query<&mut AgentPlane>,
) -> Result<(PointCloud, u64), String> {
    for k in 0..state.len() {
        if let Ok(plane) = planes.get(state.entities[k]) {
            state.origins[k] = plane.origin;
            state.rotations[k] = plane.rotation;
        }
    }
    if let Some(k) = (0..state.len()).find(|&k| !state.origins[k].is_finite()) {
        return Err(format!("plane {} has a non-finite origin", state.ids[k]));
    }
    let mut normals: Vec<Vec3> = state.rotations.iter().map(|q| *q * Vec3::Z).collect();
    let mut flips = 0;
    if p.orient && state.len() > 1 {
        let flipped = orient_normals(&state.origins, &mut normals, p.k)?;
        let half = Quat::from_rotation_x(std::f32::consts::PI);
        for k in (0..state.len()).filter(|&k| flipped[k]) {
            flips += 1;
            state.rotations[k] = (state.rotations[k] * half).normalize();
            normals[k] = state.rotations[k] * Vec3::Z;
            if let Ok(mut plane) = planes.get_mut(state.entities[k]) {
                plane.rotation = state.rotations[k];
            }
        }
    }
    state.reindex()?;
    Ok((
        PointCloud {
            ids: state.ids.clone(),
            points: state.origins.clone(),
            normals,
        },
        flips,
    ))
}
