//! `SeekTips(...)`: every free tip pairs with the nearest free tip of another body within range
//! and field of view; a tip whose nearest candidate is already taken pairs with the next closest.

use super::components::{BodyCore, TipState};
use super::tips::{TipQuery, bodies_need, snapshot};
use crate::geom::PointIndex;
use crate::sim::Phase;
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Tip seeking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeekTips {
    /// Largest distance at which a tip sees another [m].
    pub range: f32,
    /// Full opening angle of the cone around a tentacle's direction (core to tip) in which its
    /// tip sees others; a pair needs each tip inside the other's cone [deg].
    pub field_of_view: f32,
}
}

impl Default for SeekTips {
    fn default() -> Self {
        Self {
            range: 0.8,
            field_of_view: 150.0,
        }
    }
}

/// True when `to` lies inside the cone of half-angle with cosine `cos_half` around `dir` at `from`.
fn sees(from: glam::Vec3, dir: glam::Vec3, to: glam::Vec3, cos_half: f32) -> bool {
    let d = to - from;
    d.length() < 1e-6 || d.normalize().dot(dir) >= cos_half
}

impl SimSystem for SeekTips {
    const NAME: &'static str = "SeekTips";
    const PHASE: Phase = Phase::Sense;
    const DOC: &'static str = "Free tips pair with the nearest free tip of another body in range and field of view (the next closest when it is taken).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        bodies_need()
    }
    fn validate(&self) -> Result<(), SystemError> {
        if !(self.range > 0.0 && self.range.is_finite()) {
            return Err(SystemError::invalid("range", "> 0 m", self.range));
        }
        if !(self.field_of_view > 0.0 && self.field_of_view <= 360.0) {
            return Err(SystemError::invalid(
                "field_of_view",
                "in (0, 360] deg",
                self.field_of_view,
            ));
        }
        Ok(())
    }
    fn build(&self, _world: &mut World) -> Result<SystemConfig, SystemError> {
        let range = self.range;
        let cos_half = (0.5 * self.field_of_view).to_radians().cos();
        Ok(system(
            move |mut tips: TipQuery, cores: Query<&BodyCore>| {
                let all = snapshot(&tips, &cores);
                let free: Vec<usize> = (0..all.len())
                    .filter(|&i| !matches!(all[i].state, TipState::Locked(_)))
                    .collect();
                let points: Vec<glam::Vec3> = free.iter().map(|&i| all[i].position).collect();
                let Ok(index) = PointIndex::build(&points) else {
                    return;
                };
                // Every admissible pair once (a < b), then greedy matching by (distance, a, b): the
                // closest pairs form first, and a tip whose nearest candidate was taken by a closer
                // pair gets its next closest.
                let mut pairs = Vec::new();
                for (a, &i) in free.iter().enumerate() {
                    let ti = &all[i];
                    for h in index.within(ti.position, range) {
                        let b = h.index as usize;
                        let tj = &all[free[b]];
                        if b <= a
                            || tj.core == ti.core
                            || !sees(ti.position, ti.direction, tj.position, cos_half)
                            || !sees(tj.position, tj.direction, ti.position, cos_half)
                        {
                            continue;
                        }
                        pairs.push((h.distance, a, b));
                    }
                }
                pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
                let mut partner: Vec<Option<usize>> = vec![None; free.len()];
                for (_, a, b) in pairs {
                    if partner[a].is_none() && partner[b].is_none() {
                        partner[a] = Some(b);
                        partner[b] = Some(a);
                    }
                }
                for (a, &i) in free.iter().enumerate() {
                    if let Ok((.., mut tip)) = tips.get_mut(all[i].entity) {
                        tip.state = match partner[a] {
                            Some(b) => TipState::Seeking(all[free[b]].entity),
                            None => TipState::Free,
                        };
                    }
                }
            },
        ))
    }
}
