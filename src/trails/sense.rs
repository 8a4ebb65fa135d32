//! `Sense(...)`: agents sample the field with the conical sensor array and turn toward the
//! strongest sensor (Jones 2010 sensory stage, in 3D after Physarealm).

use super::agent::{Agent, Heading, Position};
use super::sensor::{SensorCone, best, turn};
use crate::field::{Boundary, VoxelField};
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

crate::sim_params! {
/// Sensing and turning parameters (Jones 2010 symbols in brackets).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sense {
    /// Number of sensors: 1 + 8 per ring (1, 9, 17, 25, ...) [sensors].
    pub sensors: u32,
    /// Sensor angle SA: polar angle of the outer ring [deg].
    pub angle_deg: f32,
    /// Sensor offset SO [voxels].
    pub offset: f32,
    /// Rotation angle RA: turn = polar angle of the best sensor x RA / SA [deg].
    pub turn_deg: f32,
    /// Sensitivity threshold sMin: no turn when the best sample is below it [field units].
    pub threshold: f32,
    /// Re-sort the agents by voxel for memory locality every this many steps; 0 = never [steps].
    pub sort_every: u32,
}
}

impl Default for Sense {
    fn default() -> Self {
        Self {
            sensors: 17,
            angle_deg: 45.0,
            offset: 9.0,
            turn_deg: 45.0,
            threshold: 0.0,
            sort_every: 8,
        }
    }
}

impl SimSystem for Sense {
    const NAME: &'static str = "Sense";
    const PHASE: Phase = Phase::Sense;
    const DOC: &'static str = "Agents sample the field with a cone of sensors and turn toward the strongest (Jones 2010).";
    fn needs(&self, _world: &World) -> Vec<Need> {
        vec![Need {
            what: "physarum agents",
            providers: &["Agents"],
        }]
    }
    fn validate(&self) -> Result<(), SystemError> {
        if self.sensors == 0 || !(self.sensors - 1).is_multiple_of(8) {
            return Err(SystemError::invalid(
                "sensors",
                "1 + 8 x rings (1, 9, 17, 25...)",
                self.sensors,
            ));
        }
        if !(self.angle_deg > 0.0 && self.angle_deg <= 90.0) {
            return Err(SystemError::invalid(
                "angle_deg",
                "in (0, 90]",
                self.angle_deg,
            ));
        }
        if !(self.turn_deg >= 0.0 && self.turn_deg <= 180.0) {
            return Err(SystemError::invalid(
                "turn_deg",
                "in [0, 180]",
                self.turn_deg,
            ));
        }
        if !(self.offset > 0.0 && self.offset.is_finite()) {
            return Err(SystemError::invalid("offset", "> 0 voxels", self.offset));
        }
        Ok(())
    }
    fn build(&self, world: &mut World) -> Result<SystemConfig, SystemError> {
        crate::sim::require_resource::<VoxelField>(world, Self::NAME, "a `field:` section")?;
        let kernel = SenseKernel::new(self);
        let sort_every = self.sort_every as u64;
        let mut order: Vec<u32> = Vec::new();
        let mut scratch: Vec<(Vec3, Vec3)> = Vec::new();
        let mut out: Vec<Vec3> = Vec::new();
        Ok(system(
            move |field: Res<VoxelField>,
                  clock: Res<Clock>,
                  mut agents: Query<(&Position, &mut Heading), With<Agent>>| {
                scratch.clear();
                scratch.extend(agents.iter().map(|(p, h)| (p.0, h.0)));
                let n = scratch.len();
                let resort = order.len() != n
                    || (sort_every > 0
                        && clock
                            .stage_step
                            .saturating_sub(1)
                            .is_multiple_of(sort_every));
                if resort {
                    order = (0..n as u32).collect();
                    order.sort_by_key(|&i| {
                        field.index_of(scratch[i as usize].0).unwrap_or(usize::MAX)
                    });
                }
                out.resize(n, Vec3::ZERO);
                kernel.run(&field, &scratch, &order, &mut out);
                for ((_, mut h), new) in agents.iter_mut().zip(&out) {
                    if h.0 != *new {
                        h.0 = *new;
                    }
                }
            },
        ))
    }
}

/// The sensing kernel: precomputed cone, applied to agents in a locality order.
#[derive(Debug, Clone)]
pub struct SenseKernel {
    cone: SensorCone,
    offset: f32,
    ra_over_sa: f32,
    threshold: f32,
}

/// Agents per parallel work item (fixed, so the split never depends on the thread count).
const CHUNK: usize = 4096;

impl SenseKernel {
    /// Kernel for the given parameters.
    pub fn new(p: &Sense) -> Self {
        let rings = (p.sensors - 1) / 8;
        Self {
            cone: SensorCone::new(rings, 8, p.angle_deg.to_radians()),
            offset: p.offset,
            ra_over_sa: p.turn_deg / p.angle_deg,
            threshold: p.threshold,
        }
    }

    /// New heading of one agent at `pos` heading `w`.
    #[inline]
    pub fn sense_one(&self, field: &VoxelField, pos: Vec3, w: Vec3) -> Vec3 {
        let mut samples = [0f32; 64];
        let (u, v) = super::sensor::frame(w);
        let k = self.cone.len().min(64);
        for (s, d) in samples.iter_mut().zip(&self.cone.local[..k]) {
            let dir = d.x * u + d.y * v + d.z * w;
            *s = sample(field, pos + dir * self.offset);
        }
        let b = best(&samples[..k]);
        if b == 0 || samples[b] < self.threshold {
            return w;
        }
        let d = self.cone.local[b];
        turn(
            w,
            d.x * u + d.y * v + d.z * w,
            self.cone.polar[b],
            self.ra_over_sa,
        )
    }

    /// New headings for all agents (`agents[i] = (position, heading)`), visited in `order`,
    /// written to `out[i]`. Parallel over fixed chunks of `order`; each agent's result depends
    /// only on its own state, so the output is the same for any thread count.
    pub fn run(
        &self,
        field: &VoxelField,
        agents: &[(Vec3, Vec3)],
        order: &[u32],
        out: &mut [Vec3],
    ) {
        let results: Vec<Vec<Vec3>> = order
            .par_chunks(CHUNK)
            .map(|chunk| {
                chunk
                    .iter()
                    .map(|&i| {
                        let (p, w) = agents[i as usize];
                        self.sense_one(field, p, w)
                    })
                    .collect()
            })
            .collect();
        for (chunk, res) in order.chunks(CHUNK).zip(results) {
            for (&i, h) in chunk.iter().zip(res) {
                out[i as usize] = h;
            }
        }
    }
}

/// Field value at continuous voxel position `p`: nearest voxel; outside the grid -1 (walls
/// repel) unless the field is periodic; masked voxels -1.
#[inline]
pub fn sample(field: &VoxelField, p: Vec3) -> f32 {
    let [nx, ny, nz] = field.dims();
    let (mut x, mut y, mut z) = (p.x.floor() as i64, p.y.floor() as i64, p.z.floor() as i64);
    let inside = |x: i64, y: i64, z: i64| {
        x >= 0 && y >= 0 && z >= 0 && (x as usize) < nx && (y as usize) < ny && (z as usize) < nz
    };
    if !inside(x, y, z) {
        if field.boundary() != Boundary::Periodic {
            return -1.0;
        }
        x = x.rem_euclid(nx as i64);
        y = y.rem_euclid(ny as i64);
        z = z.rem_euclid(nz as i64);
    }
    let i = field.index(x as usize, y as usize, z as usize);
    if field.is_inside(i) {
        field.values()[i]
    } else {
        -1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_toward_a_hot_voxel_in_the_cone() {
        let mut f = VoxelField::new([40, 40, 40], 1.0, Vec3::ZERO, Boundary::Closed);
        let p = Vec3::new(20.5, 20.5, 10.5);
        let w = Vec3::Z;
        let k = SenseKernel::new(&Sense {
            turn_deg: 20.0,
            ..Default::default()
        });
        // Hot voxel on the outer ring, azimuth 90 degrees (the frame's v axis).
        let (u, v) = super::super::sensor::frame(w);
        let phi = 45f32.to_radians();
        let target = p + 9.0 * (phi.sin() * v + phi.cos() * w);
        let i = f.index_of(target).unwrap();
        f.values_mut()[i] = 10.0;
        let h = k.sense_one(&f, p, w);
        assert!(h.dot(v) > 0.2, "turned toward +v: {h}");
        assert!(h.dot(u).abs() < 1e-4, "no sideways component: {h}");
        assert!(
            (h.dot(w).acos() - 20f32.to_radians()).abs() < 1e-4,
            "by RA/SA x polar angle"
        );
        // Nothing hot: keeps its heading.
        let g = VoxelField::new([40, 40, 40], 1.0, Vec3::ZERO, Boundary::Closed);
        assert_eq!(k.sense_one(&g, p, w), w);
    }

    #[test]
    fn walls_repel_and_periodic_wraps() {
        let f = VoxelField::new([4, 4, 4], 1.0, Vec3::ZERO, Boundary::Closed);
        assert_eq!(sample(&f, Vec3::new(-1.0, 1.0, 1.0)), -1.0);
        let mut p = VoxelField::new([4, 4, 4], 1.0, Vec3::ZERO, Boundary::Periodic);
        let i = p.index(3, 1, 1);
        p.values_mut()[i] = 2.0;
        assert_eq!(sample(&p, Vec3::new(-0.5, 1.5, 1.5)), 2.0);
    }
}
