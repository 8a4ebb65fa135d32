//! `Sense(...)`: agents sample the field with the conical sensor array and turn toward the
//! strongest sensor (Jones 2010 sensory stage, in 3D after Physarealm).

use super::agent::{Agent, AgentScratch, DENSE, Heading, Position, gather, write_back};
use super::sampling::{Sampling, sample_trilinear};
use super::sensor::SensorCone;
#[cfg(doc)]
use super::sensor::{best, turn};
use crate::field::{Boundary, VoxelField};
use crate::sim::registry::{Need, SimSystem, SystemConfig, SystemError, system};
use crate::sim::{Clock, Phase};
use bevy_ecs::prelude::*;
use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

crate::sim_params! {
/// Sensing and turning parameters (Jones 2010 symbols in brackets).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sense {
    /// Number of sensors: 1 + 8 per ring (1, 9, 17, 25, ...) [sensors].
    pub sensors: u32,
    /// Sensor angle SA: polar angle of the outer ring (Jones 2010, Artificial Life 16(2)) [deg].
    pub angle_deg: f32,
    /// Sensor offset SO [voxels].
    pub offset: f32,
    /// Rotation angle RA: turn = polar angle of the best sensor x RA / SA [deg].
    pub turn_deg: f32,
    /// Sensitivity threshold sMin: no turn when the best sample is below it [field units].
    pub threshold: f32,
    /// Re-sort the agents by voxel for memory locality every this many steps; 0 = never [steps].
    pub sort_every: u32,
    /// How a sensor reads the field: `Nearest` (its voxel) or `Trilinear` [Nearest].
    pub sampling: Sampling,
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
            sampling: Sampling::Nearest,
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
        // Agent state gathered from the components (query order), the locality order and the
        // new headings in that order; kept between steps so that no step allocates.
        world.init_resource::<AgentScratch>();
        let mut order: Vec<u32> = Vec::new();
        Ok(system(
            move |field: Res<VoxelField>,
                  clock: Res<Clock>,
                  mut buffers: ResMut<AgentScratch>,
                  mut agents: Query<(&Position, &mut Heading), With<Agent>>| {
                let AgentScratch {
                    state: scratch,
                    headings: out,
                    ..
                } = &mut *buffers;
                scratch.clear();
                for (p, h) in agents.contiguous_iter().expect(DENSE) {
                    gather(scratch, p.len(), |i| (p[i].0, h[i].0));
                }
                let n = scratch.len();
                let resort = order.len() != n
                    || (sort_every > 0
                        && clock
                            .stage_step
                            .saturating_sub(1)
                            .is_multiple_of(sort_every));
                if resort {
                    locality_order(&field, scratch, &mut order);
                }
                kernel.run_scattered(&field, scratch, &order, out);
                let mut at = 0;
                for (p, h) in agents.contiguous_iter_mut().expect(DENSE) {
                    let out = &out[at..at + p.len()];
                    write_back(h, |i| Heading(out[i].get()));
                    at += p.len();
                }
            },
        ))
    }
}

/// `order` = the agent indices sorted by the tile of [`TILE`]^3 voxels they are in (tiles in
/// x, then y, then z order), then by their voxel in the tile (agents outside the grid last,
/// ties by index), so that neighbouring agents sample neighbouring memory. Any order gives
/// the same headings; this one is a pure function of the positions.
///
/// Why tiles and not the linear voxel index: the sensors of the agents in one tile, up to
/// the sensor offset around it, span (16 + 2 x 10)^3 voxels, 190 KB of the field, which stays
/// in the core's L2 cache while they are sensed; in linear order the agents of one x row
/// follow each other and their sensors span 19 z-planes of the grid, 5 MB at 256^3.
fn locality_order(field: &VoxelField, agents: &[(Vec3, Vec3)], order: &mut Vec<u32>) {
    let [nx, ny, nz] = field.dims();
    let tiles = [nx, ny, nz].map(|n| n.div_ceil(TILE));
    // Tiled keys fit in 32 bits whenever the grid padded to whole tiles does; else the
    // linear index.
    let tiled = tiles.iter().product::<usize>() * TILE.pow(3) < u32::MAX as usize;
    let key = |v: usize| {
        if !tiled {
            return v as u64;
        }
        let [x, y, z] = field.coords(v);
        let tile = (z / TILE * tiles[1] + y / TILE) * tiles[0] + x / TILE;
        let within = ((z % TILE) * TILE + y % TILE) * TILE + x % TILE;
        (tile * TILE.pow(3) + within) as u64
    };
    // Packed (key << 32 | agent) keys are unique, so the unstable parallel sort has one
    // result whatever the thread count.
    let mut keys: Vec<u64> = agents
        .par_iter()
        .enumerate()
        .map(|(i, (p, _))| {
            let v = field.index_of(*p).map_or(u32::MAX as u64, key);
            (v << 32) | i as u64
        })
        .collect();
    keys.par_sort_unstable();
    order.clear();
    if keys.len() <= CHUNK {
        order.extend(keys.iter().map(|&k| k as u32));
    } else {
        order.par_extend(keys.par_iter().map(|&k| k as u32));
    }
}

/// Edge of the cubic tiles of [`locality_order`] [voxels].
const TILE: usize = 16;

/// The sensing kernel: precomputed cone, applied to agents in a locality order.
#[derive(Debug, Clone)]
pub struct SenseKernel {
    cone: SensorCone,
    offset: f32,
    ra_over_sa: f32,
    threshold: f32,
    /// Per sensor, cos and sin of its turn angle `polar x RA / SA` (computed once: the cone has
    /// only one polar angle per ring).
    turn_cs: Vec<(f32, f32)>,
    /// The first 17 local sensor directions by component (x, y, z), zero-padded: what
    /// [`cone_voxels`](Self::cone_voxels) reads one sensor at a time.
    soa: [[f32; 17]; 3],
    /// How the sensors read the field.
    sampling: Sampling,
}

/// Agents per parallel work item (fixed, so the split never depends on the thread count).
const CHUNK: usize = 4096;

impl SenseKernel {
    /// Kernel for the given parameters.
    pub fn new(p: &Sense) -> Self {
        let rings = (p.sensors - 1) / 8;
        let cone = SensorCone::new(rings, 8, p.angle_deg.to_radians());
        let ra_over_sa = p.turn_deg / p.angle_deg;
        let turn_cs = cone
            .polar
            .iter()
            .map(|&phi| {
                let a = phi * ra_over_sa;
                (a.cos(), a.sin())
            })
            .collect();
        let mut soa = [[0f32; 17]; 3];
        for (j, d) in cone.local.iter().take(17).enumerate() {
            (soa[0][j], soa[1][j], soa[2][j]) = (d.x, d.y, d.z);
        }
        Self {
            cone,
            offset: p.offset,
            ra_over_sa,
            threshold: p.threshold,
            turn_cs,
            soa,
            sampling: p.sampling,
        }
    }

    /// The sensor cone, in the agent's local frame.
    pub fn cone(&self) -> &SensorCone {
        &self.cone
    }

    /// RA / SA, the share of the best sensor's polar angle an agent turns by.
    pub fn ra_over_sa(&self) -> f32 {
        self.ra_over_sa
    }

    /// New heading of one agent at `pos` heading `w`: the same result as sampling every sensor,
    /// taking [`best`] and applying [`turn`], in one pass without the sample array.
    #[inline]
    pub fn sense_one(&self, field: &VoxelField, pos: Vec3, w: Vec3) -> Vec3 {
        match self.sampling {
            Sampling::Nearest => self.sense_one_by(field, pos, w, sample),
            Sampling::Trilinear => self.sense_one_by(field, pos, w, sample_trilinear),
        }
    }

    /// [`sense_one`](Self::sense_one) with the sensors read by `read`.
    #[inline(always)]
    fn sense_one_by(
        &self,
        field: &VoxelField,
        pos: Vec3,
        w: Vec3,
        read: impl Fn(&VoxelField, Vec3) -> f32,
    ) -> Vec3 {
        let (u, v) = super::sensor::frame(w);
        let k = self.cone.len().min(64);
        let local = &self.cone.local[..k];
        let d = local[0];
        let mut best_dir = d.x * u + d.y * v + d.z * w;
        let mut best_val = read(field, pos + best_dir * self.offset);
        let mut b = 0;
        for (j, d) in local.iter().enumerate().skip(1) {
            let dir = d.x * u + d.y * v + d.z * w;
            let s = read(field, pos + dir * self.offset);
            // Strict `>`: ties keep the earlier sensor, as `best` does.
            if s > best_val {
                best_val = s;
                best_dir = dir;
                b = j;
            }
        }
        if b == 0 || best_val < self.threshold || self.cone.polar[b] == 0.0 {
            return w;
        }
        let (ca, sa) = self.turn_cs[b];
        super::sensor::turn_by(w, best_dir, ca, sa)
    }

    /// New headings for all agents (`agents[i] = (position, heading)`), visited in `order`
    /// (a permutation of the agents), written to `out[i]`. See
    /// [`run_ordered`](Self::run_ordered).
    pub fn run(
        &self,
        field: &VoxelField,
        agents: &[(Vec3, Vec3)],
        order: &[u32],
        out: &mut [Vec3],
    ) {
        let mut slots = Vec::new();
        self.run_scattered(field, agents, order, &mut slots);
        for (o, s) in out.iter_mut().zip(&slots) {
            *o = s.get();
        }
    }

    /// [`run`](Self::run) into `slots[i]` (resized to the agents), written from the parallel
    /// chunks as they go: no serial scatter from visiting order to agent order after the
    /// kernel (a cache miss per agent, one at a time).
    pub(crate) fn run_scattered(
        &self,
        field: &VoxelField,
        agents: &[(Vec3, Vec3)],
        order: &[u32],
        slots: &mut Vec<HeadingSlot>,
    ) {
        slots.resize_with(agents.len(), HeadingSlot::default);
        let slots = &slots[..];
        let run = |chunk: &[u32]| {
            self.run_chunk(field, agents, chunk, |k, h| slots[chunk[k] as usize].set(h))
        };
        if order.len() <= CHUNK {
            // one chunk: no hand-off to the pool (a wake-up and a wait from the calling thread,
            // which dominates small populations stepped thousands of times)
            run(order);
        } else {
            order.par_chunks(CHUNK).for_each(run);
        }
    }

    /// New headings of the agents `order[k]`, written to `out[k]` (in visiting order).
    /// Parallel over fixed chunks of `order`; each agent's result depends only on its own
    /// state, so the output is the same for any thread count.
    pub fn run_ordered(
        &self,
        field: &VoxelField,
        agents: &[(Vec3, Vec3)],
        order: &[u32],
        out: &mut [Vec3],
    ) {
        out.par_chunks_mut(CHUNK)
            .zip(order.par_chunks(CHUNK))
            .for_each(|(out, chunk)| self.run_chunk(field, agents, chunk, |k, h| out[k] = h));
    }

    /// New headings of the agents `chunk[k]`, handed to `emit(k, heading)`.
    ///
    /// Bit for bit [`sense_one`](Self::sense_one) per agent, in three passes over blocks of
    /// [`BLOCK`] agents: the voxel of every sensor (arithmetic only), then the samples (memory
    /// only), then the turn. Measured at 256^3 with 1 M agents: 84 % of sensing was the wait
    /// for the samples' cache misses, one agent at a time, while the per-agent arithmetic
    /// between the loads kept the core from having the next agent's misses in flight; the
    /// gather pass alone issues them back to back.
    fn run_chunk(
        &self,
        field: &VoxelField,
        agents: &[(Vec3, Vec3)],
        chunk: &[u32],
        mut emit: impl FnMut(usize, Vec3),
    ) {
        let k = self.cone.len().min(64);
        if field.len() >= OUTSIDE as usize || k > 17 || self.sampling != Sampling::Nearest {
            // Grids beyond u32 indices, cones beyond the usual 17 sensors and interpolated
            // readings: one pass.
            for (j, &i) in chunk.iter().enumerate() {
                let (p, w) = agents[i as usize];
                emit(j, self.sense_one(field, p, w));
            }
            return;
        }
        let local = &self.cone.local[..k];
        let values = field.values();
        let grid = Grid::of(field);
        let wide = crate::cpu::has_avx2();
        let mut voxels = [0u32; BLOCK * 17];
        let mut frames = [(Vec3::ZERO, Vec3::ZERO); BLOCK];
        let mut state = [(Vec3::ZERO, Vec3::ZERO); BLOCK];
        let mut picks = [(0u8, 0f32); BLOCK];
        for (nb, block) in chunk.chunks(BLOCK).enumerate() {
            // The block's agents first, in one loop of independent loads: `order`
            // visits them out of table order, and each is a cache miss.
            for (s, &i) in state.iter_mut().zip(block) {
                *s = agents[i as usize];
            }
            let state = &state[..block.len()];
            match grid {
                Some(grid) => self.cone_voxels(&grid, state, &mut frames, &mut voxels, wide),
                None => {
                    for (a, &(p, w)) in state.iter().enumerate() {
                        let (u, v) = super::sensor::frame(w);
                        frames[a] = (u, v);
                        for (j, d) in local.iter().enumerate() {
                            let dir = d.x * u + d.y * v + d.z * w;
                            // A grid below u32::MAX voxels: `usize::MAX` becomes OUTSIDE.
                            voxels[j * BLOCK + a] = voxel_of(field, p + dir * self.offset) as u32;
                        }
                    }
                }
            }
            if let Some(mask) = field.mask() {
                for row in voxels[..k * BLOCK].chunks_mut(BLOCK) {
                    for s in &mut row[..block.len()] {
                        if *s != OUTSIDE && !mask[*s as usize] {
                            *s = OUTSIDE;
                        }
                    }
                }
            }
            for (a, pick) in picks[..block.len()].iter_mut().enumerate() {
                let at = |j: usize| {
                    let s = voxels[j * BLOCK + a];
                    if s == OUTSIDE {
                        -1.0
                    } else {
                        values[s as usize]
                    }
                };
                let mut b = 0;
                let mut best_val = at(0);
                for j in 1..k {
                    let v = at(j);
                    // Strict `>`: ties keep the earlier sensor, as `best` does.
                    if v > best_val {
                        best_val = v;
                        b = j;
                    }
                }
                *pick = (b as u8, best_val);
            }
            for (a, &(_, w)) in state.iter().enumerate() {
                let (b, best_val) = (picks[a].0 as usize, picks[a].1);
                let h = if b == 0 || best_val < self.threshold || self.cone.polar[b] == 0.0 {
                    w
                } else {
                    let (u, v) = frames[a];
                    let d = local[b];
                    let (ca, sa) = self.turn_cs[b];
                    super::sensor::turn_by(w, d.x * u + d.y * v + d.z * w, ca, sa)
                };
                emit(nb * BLOCK + a, h);
            }
        }
    }
}

/// One agent's new heading, written from any thread: three relaxed atomic stores of the
/// components' bits (plain stores on x86-64), so the parallel chunks can each write their
/// agents' slots in agent order without `unsafe`. Each agent is written by one chunk.
#[derive(Debug, Default)]
pub(crate) struct HeadingSlot([AtomicU32; 3]);

impl HeadingSlot {
    #[inline]
    fn set(&self, h: Vec3) {
        for (s, v) in self.0.iter().zip(h.to_array()) {
            s.store(v.to_bits(), Relaxed);
        }
    }
    /// The heading written last.
    #[inline]
    pub(crate) fn get(&self) -> Vec3 {
        let [x, y, z] = &self.0;
        Vec3::new(
            f32::from_bits(x.load(Relaxed)),
            f32::from_bits(y.load(Relaxed)),
            f32::from_bits(z.load(Relaxed)),
        )
    }
}

impl SenseKernel {
    /// Pass 1 of [`run_ordered`](Self::run_ordered) on a grid without periodic faces: each
    /// agent's frame, and the voxel of sensor `j` of agent `a` (`OUTSIDE` off the grid,
    /// before the mask) into `voxels[j * BLOCK + a]`.
    ///
    /// The same arithmetic as [`voxel_of`] on `p + (d.x u + d.y v + d.z w) offset`, component
    /// by component in the same order, but across the block's agents at once: their
    /// positions and frames by component, one sensor direction at a time, the floor in float
    /// arithmetic ([`floor_lane`]: a coordinate off the grid lands off it, NaN at 0, as with
    /// `floor_i64`) and the bounds as unsigned compares, without a branch, so the loop runs
    /// in vector lanes over a whole block. Measured: `voxel_of`, called per sensor and not
    /// inlined, was 13 % of the full step; lanes across the 17 sensors of one agent (two of 8
    /// and a scalar one) with a float-to-int cast per lane were 20 %.
    #[inline]
    fn cone_voxels(
        &self,
        grid: &Grid,
        state: &[(Vec3, Vec3)],
        frames: &mut [(Vec3, Vec3); BLOCK],
        voxels: &mut [u32; BLOCK * 17],
        wide: bool,
    ) {
        cone_voxels_dispatch(self, grid, state, frames, voxels, wide)
    }
}

crate::cpu::avx2_dispatch! {
    /// [`cone_voxels_body`], 8 lanes wide where `wide` (AVX2, read once per sensing pass).
    fn cone_voxels_dispatch(
        kernel: &SenseKernel,
        grid: &Grid,
        state: &[(Vec3, Vec3)],
        frames: &mut [(Vec3, Vec3); BLOCK],
        voxels: &mut [u32; BLOCK * 17];
        wide: bool
    ) => cone_voxels_body, if wide
}

/// See [`SenseKernel::cone_voxels`].
#[inline(always)]
fn cone_voxels_body(
    kernel: &SenseKernel,
    grid: &Grid,
    state: &[(Vec3, Vec3)],
    frames: &mut [(Vec3, Vec3); BLOCK],
    voxels: &mut [u32; BLOCK * 17],
) {
    let k = kernel.cone.len();
    let [lx, ly, lz] = &kernel.soa;
    let off = kernel.offset;
    let [nx, ny, nz] = grid.dims;
    // The block's positions and frames (u, v, w) by component; lanes past the block's agents
    // stay zero and their voxels are never read.
    let mut c = [[0f32; BLOCK]; 12];
    for (a, &(p, w)) in state.iter().enumerate() {
        let (u, v) = super::sensor::frame(w);
        frames[a] = (u, v);
        let all = [p.x, p.y, p.z, u.x, u.y, u.z, v.x, v.y, v.z, w.x, w.y, w.z];
        for (lane, x) in c.iter_mut().zip(all) {
            lane[a] = x;
        }
    }
    let [px, py, pz, ux, uy, uz, vx, vy, vz, wx, wy, wz] = &c;
    for (j, row) in voxels.chunks_exact_mut(BLOCK).take(k).enumerate() {
        let (dx, dy, dz) = (lx[j], ly[j], lz[j]);
        for a in 0..BLOCK {
            // `d.x * u + d.y * v + d.z * w` and `p + dir * offset`, per component.
            let qx = px[a] + (dx * ux[a] + dy * vx[a] + dz * wx[a]) * off;
            let qy = py[a] + (dx * uy[a] + dy * vy[a] + dz * wy[a]) * off;
            let qz = pz[a] + (dx * uz[a] + dy * vz[a] + dz * wz[a]) * off;
            let (x, y, z) = (floor_lane(qx), floor_lane(qy), floor_lane(qz));
            let inside = (x < nx) & (y < ny) & (z < nz);
            let i = x.wrapping_add(nx.wrapping_mul(y.wrapping_add(ny.wrapping_mul(z))));
            row[a] = if inside { i } else { OUTSIDE };
        }
    }
}

/// `floor(x)` as `u32` bits of an `i32`, in float arithmetic only so that it runs in vector
/// lanes (a float-to-int cast saturates in Rust, which the compiler does one lane at a time):
/// [`floor_i64`] for x in [-2, 2^22] and NaN (0); below -2 it gives -2 and above 2^22 it
/// gives 2^22, which lie off any grid of [`Grid`] as `floor_i64`'s values do.
///
/// The clamped x plus 1.5 x 2^23 lies in [2^23, 2^24], where floats are the integers: the
/// sum rounds x to the nearest integer r, exactly; floor is r, or r - 1 where r > x, and its
/// integer is the bit pattern of floor + 1.5 x 2^23 less that of 1.5 x 2^23 (one unit in the
/// last place per integer up there). The magic-number rounding of Hacker's Delight (H. S.
/// Warren, 2nd ed., 2013, sec. 17-2).
#[inline(always)]
fn floor_lane(x: f32) -> u32 {
    const MAGIC: f32 = 12_582_912.0; // 1.5 x 2^23
    let c = if x.is_nan() {
        0.0
    } else {
        x.clamp(-2.0, FLOOR_LANE_MAX)
    };
    let r = (c + MAGIC) - MAGIC;
    let f = if r > c { r - 1.0 } else { r };
    (f + MAGIC).to_bits().wrapping_sub(MAGIC.to_bits())
}

/// Largest grid size per axis of [`Grid`]: where [`floor_lane`] stops being exact (2^22).
const FLOOR_LANE_MAX: f32 = 4_194_304.0;

/// A grid without periodic faces whose voxel indices fit in `u32` below [`OUTSIDE`]: the
/// sizes the vectorised sensor pass compares against.
#[derive(Debug, Clone, Copy)]
struct Grid {
    dims: [u32; 3],
}

impl Grid {
    /// The field's grid, unless it is periodic (sensors wrap) or too large.
    fn of(field: &VoxelField) -> Option<Self> {
        let [nx, ny, nz] = field.dims();
        let fits = field.len() < OUTSIDE as usize
            && [nx, ny, nz].iter().all(|&n| n as f32 <= FLOOR_LANE_MAX);
        (field.boundary() != Boundary::Periodic && fits).then_some(Self {
            dims: [nx as u32, ny as u32, nz as u32],
        })
    }
}

/// Agents per block of [`SenseKernel::run_ordered`]'s passes: their 17 sensor voxels fit in
/// 9 KiB, in L1 between the passes.
const BLOCK: usize = 128;

/// [`voxel_of`] for a sample that reads -1 (outside a non-periodic grid, or masked), and its
/// `u32` form in the blocked kernel.
const OUTSIDE: u32 = u32::MAX;

/// The voxel [`sample`] reads at `p`, or `usize::MAX` where it reads -1.
#[inline(always)]
fn voxel_of(field: &VoxelField, p: Vec3) -> usize {
    let [nx, ny, nz] = field.dims();
    let (mut x, mut y, mut z) = (floor_i64(p.x), floor_i64(p.y), floor_i64(p.z));
    let inside = |x: i64, y: i64, z: i64| {
        x >= 0 && y >= 0 && z >= 0 && (x as usize) < nx && (y as usize) < ny && (z as usize) < nz
    };
    if !inside(x, y, z) {
        if field.boundary() != Boundary::Periodic {
            return usize::MAX;
        }
        x = x.rem_euclid(nx as i64);
        y = y.rem_euclid(ny as i64);
        z = z.rem_euclid(nz as i64);
    }
    let i = field.index(x as usize, y as usize, z as usize);
    if field.is_inside(i) { i } else { usize::MAX }
}

/// `x.floor()` as an integer. The default x86-64 target has no rounding instruction (SSE4.1),
/// so `f32::floor` is a library call; seventeen sensors take 51 of them per agent. Truncation
/// corrected by one below zero is exact for |x| < 2^31; beyond that (and for NaN, which both
/// map to 0) it falls back to `floor`.
#[inline]
pub fn floor_i64(x: f32) -> i64 {
    if x.abs() < 2_147_483_648.0 {
        let t = x as i32;
        (t - i32::from(x < t as f32)) as i64
    } else {
        x.floor() as i64
    }
}

/// Field value at continuous voxel position `p`: nearest voxel; outside the grid -1 (walls
/// repel) unless the field is periodic; masked voxels -1.
#[inline]
pub fn sample(field: &VoxelField, p: Vec3) -> f32 {
    match voxel_of(field, p) {
        usize::MAX => -1.0,
        i => field.values()[i],
    }
}
