//! `AnalyseNetwork(...)`: measure the trail network once when the stage ends (a `Finish`
//! system); the result is the [`Network`] resource and the `network` section of summary.json.

use super::cue::Cue;
use super::network::{CueSite, NetworkParams, NetworkReport, analyse};
use crate::field::VoxelField;
use crate::sim::registry::{ParamDoc, SimSystem, SystemConfig, param, system};
use crate::sim::{Fault, Phase, StableId};
use bevy_ecs::prelude::*;

/// The analysed network of the last `AnalyseNetwork` run.
#[derive(Resource, Debug, Clone)]
pub struct Network(pub NetworkReport);

const PARAMS: &[ParamDoc] = &[
    param(
        "threshold_fraction",
        "1",
        "mask level as a fraction of the percentile",
    ),
    param(
        "percentile",
        "%",
        "percentile of the field away from the cues",
    ),
    param(
        "cue_exclusion",
        "voxels",
        "margin around cues left out of the percentile",
    ),
    param(
        "fill_holes",
        "bool",
        "fill enclosed cavities before thinning",
    ),
    param("keep", "-", "All, CueComponents or Largest"),
    param(
        "spur_length",
        "voxels",
        "terminal branches shorter than this that end at no cue are pruned",
    ),
    param(
        "prune_free_ends",
        "bool",
        "with cues, prune every terminal branch that ends at no cue",
    ),
    param(
        "junction_merge_distance",
        "voxels",
        "junctions closer than this are merged",
    ),
    param(
        "cue_tolerance",
        "voxels",
        "ends this close to a cue are joined to its centre",
    ),
    param(
        "cue_snap",
        "voxels",
        "cues a branch passes this close to join it; junctions this close to a cue move onto it",
    ),
    param(
        "simplify_tolerance",
        "voxels",
        "Douglas-Peucker tolerance for lengths",
    ),
    param(
        "angle_window",
        "voxels",
        "[from, to] arc length for branch directions at junctions",
    ),
];

impl SimSystem for NetworkParams {
    const NAME: &'static str = "AnalyseNetwork";
    const PHASE: Phase = Phase::Finish;
    const DOC: &'static str = "Skeleton graph of the thresholded field: length, junctions and angles, cue connectivity, Steiner and MST lengths.";
    const PARAMS: &'static [ParamDoc] = PARAMS;
    fn validate(&self) -> Result<(), String> {
        NetworkParams::validate(self).map_err(|e| e.to_string())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, String> {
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
