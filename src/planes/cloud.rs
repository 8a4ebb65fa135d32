//! `PlaneCloud(...)`: at the end of the planes stage, orient the normals consistently and hand
//! on the [`PointCloud`] (plane origins with their frame Z axes as normals) to the mesh stage.
//!
//! This is where a scene orients its normals, once: the mesh stage keeps the orientation of a
//! cloud marked [`PointCloud::oriented`].

use super::plane::{AgentPlane, PlaneState, PlaneVelocity};
use super::stats::PlanesStats;
use crate::geom::orient_normals;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Fault, Phase, StableId};
use bevy_ecs::prelude::*;
use glam::{DVec3, Quat, Vec3};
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
    /// True when the normals were oriented consistently (`PlaneCloud(orient: true)`).
    pub oriented: bool,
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
                  clock: Res<Clock>,
                  state: Option<ResMut<PlaneState>>,
                  mut stats: ResMut<PlanesStats>,
                  mut fault: ResMut<Fault>,
                  mut planes: PlaneRowsMut| {
                let Some(mut state) = state else { return };
                if let Err(e) = state.gather(&planes.as_readonly(), clock.step) {
                    fault.raise(e);
                    return;
                }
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

/// The plane components `PlaneCloud` reads, with the frames writable.
type PlaneRowsMut<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static StableId,
        &'static mut AgentPlane,
        &'static PlaneVelocity,
    ),
>;

/// Orient the gathered planes' Z axes (Hoppe et al. 1992 minimum-spanning-tree propagation,
/// [`orient_normals`]), write flipped frames back (a half turn about X: Z and Y reverse, the
/// tripod stays right-handed) and build the cloud.
fn hand_off(
    p: &PlaneCloud,
    state: &mut PlaneState,
    planes: &mut PlaneRowsMut,
) -> Result<(PointCloud, u64), String> {
    let mut normals: Vec<Vec3> = state.rotations.iter().map(|q| *q * Vec3::Z).collect();
    let mut flips = 0;
    let oriented = p.orient && state.len() > 1;
    if oriented {
        let knn = state.index.all_nearest(&state.origins, p.k);
        let points: Vec<DVec3> = state.origins.iter().map(|o| o.as_dvec3()).collect();
        let mut n64: Vec<DVec3> = normals.iter().map(|n| n.as_dvec3()).collect();
        let flipped = orient_normals(&points, &mut n64, &knn, p.k);
        let half = Quat::from_rotation_x(std::f32::consts::PI);
        for k in (0..state.len()).filter(|&k| flipped[k]) {
            flips += 1;
            state.rotations[k] = (state.rotations[k] * half).normalize();
            normals[k] = state.rotations[k] * Vec3::Z;
            if let Ok((_, _, mut plane, _)) = planes.get_mut(state.entities[k]) {
                plane.rotation = state.rotations[k];
            }
        }
    }
    Ok((
        PointCloud {
            ids: state.ids.clone(),
            points: state.origins.clone(),
            normals,
            oriented,
        },
        flips,
    ))
}
