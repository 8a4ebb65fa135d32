//! `AnalyseNetwork(...)`: measure the trail network once when the stage ends (a `Finish`
//! system); the result is the [`Network`] resource and the `network` section of summary.json.

use super::cue::Cue;
use super::network::{CueSite, NetworkParams, NetworkReport, analyse};
use crate::field::VoxelField;
use crate::sim::registry::{SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Fault, Phase, StableId};
use bevy_ecs::prelude::*;

/// The analysed network of the last `AnalyseNetwork` run.
#[derive(Resource, Debug, Clone)]
pub struct Network(pub NetworkReport);

impl SimSystem for NetworkParams {
    const NAME: &'static str = "AnalyseNetwork";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str = "Skeleton graph of the thresholded field: length, junctions and angles, cue connectivity, Steiner and MST lengths.";
    fn validate(&self) -> Result<(), SystemError> {
        NetworkParams::validate(self).map_err(|e| e.to_string().into())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let p = self.clone();
        Ok(system(
            move |mut commands: Commands,
                  field: Res<VoxelField>,
                  mut fault: ResMut<Fault>,
                  cues: Query<(&StableId, &Cue)>| {
                let mut sites: Vec<(StableId, CueSite)> = cues
                    .iter()
                    .map(|(id, c)| {
                        (
                            *id,
                            CueSite::new(c.spec.centre().as_dvec3(), c.spec.radius() as f64),
                        )
                    })
                    .collect();
                sites.sort_by_key(|(id, _)| *id);
                let sites: Vec<CueSite> = sites.into_iter().map(|(_, s)| s).collect();
                match analyse(
                    field.values(),
                    field.dims(),
                    field.origin().as_dvec3(),
                    field.voxel_size() as f64,
                    &sites,
                    &p,
                ) {
                    Ok(report) => commands.insert_resource(Network(report)),
                    Err(e) => fault.raise(format!("network analysis: {e}")),
                }
            },
        ))
    }
}
