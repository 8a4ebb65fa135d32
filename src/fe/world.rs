//! The FE world: nodes and shell elements as bevy entities, the per-cycle schedule of systems over
//! resources.
//!
//! Entities are the handles that scenes, tests and exports see ([`FeNode`] with [`NodeMass`],
//! [`NodeConstraint`], [`NodeMotion`]; [`ShellElement`] with [`ShellResult`]). One cycle is the
//! [`FeStep`] schedule, chained in [`FeStepSystems`] order:
//! 1. `element_forces`: Belytschko-Tsay element loop (stress update, nodal forces, next step);
//! 2. `gather_forces`: nodal internal forces from the element forces;
//! 3. `external_loads`: gravity through its load curve, point loads;
//! 4. `integrate`: central-difference update with damping and constraints, energies, clock.
//!
//! The hot loop keeps structure-of-arrays in the [`FeState`] resource; entities are synced from it
//! by the [`FeSync`] schedule at output times. Measured (`benches/fe_cycle.rs` group `gather`,
//! 100 x 100 mesh, this shared 2-core machine): summing the 4 node positions of every element
//! took 41.8 us from the dense arrays and 585 us through `Query::get` on the node entities, 14x
//! slower, which is why the cycle reads the arrays.

use super::error::RunError;
use super::integrator::{self, NodeUpdate};
use super::shell::ElementFailure;
use super::state::{FeLoads, FeState};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use glam::DVec3;

/// An FE node entity: user id and index into the dense arrays.
#[derive(Debug, Component, Clone, Copy, PartialEq, Eq)]
pub struct FeNode {
    /// User (deck) id.
    pub id: u32,
    /// Index in [`FeState`] arrays.
    pub index: u32,
}

/// Lumped mass of a node.
#[derive(Debug, Component, Clone, Copy, PartialEq)]
pub struct NodeMass {
    /// Translational mass (with added mass) in kg.
    pub mass: f64,
    /// Rotary inertia in kg m^2.
    pub rotary_inertia: f64,
}

/// Fixed DOFs of a node (bit 0..5 = x, y, z, rx, ry, rz).
#[derive(Debug, Component, Clone, Copy, PartialEq, Eq)]
pub struct NodeConstraint {
    /// Bit mask of fixed DOFs.
    pub dofs: u8,
}

/// Motion of a node, synced from the dense arrays at output times.
#[derive(Debug, Component, Clone, Copy, PartialEq, Default)]
pub struct NodeMotion {
    /// Position in m.
    pub position: DVec3,
    /// Displacement from the initial position in m.
    pub displacement: DVec3,
    /// Velocity in m/s.
    pub velocity: DVec3,
    /// Angular velocity in rad/s.
    pub angular_velocity: DVec3,
    /// Internal force in N.
    pub force: DVec3,
    /// Internal moment in N m.
    pub moment: DVec3,
}

/// A shell element entity.
#[derive(Debug, Component, Clone, Copy, PartialEq)]
pub struct ShellElement {
    /// User (deck) id.
    pub id: u32,
    /// Index in [`FeState`] element arrays.
    pub index: u32,
    /// Part id.
    pub part: u32,
    /// Node entities N1..N4.
    pub nodes: [Entity; 4],
}

/// Integration-point results of an element, synced at output times.
#[derive(Debug, Component, Clone, Copy, PartialEq, Default)]
pub struct ShellResult {
    /// Von Mises stress at the bottom integration point in Pa.
    pub von_mises_bottom: f64,
    /// Von Mises stress at the top integration point in Pa.
    pub von_mises_top: f64,
    /// Largest effective plastic strain over the integration points.
    pub plastic_strain: f64,
    /// The element has been eroded.
    pub eroded: bool,
}

/// Which phase the run is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Dynamic relaxation (pseudo-time, DR curves, velocity scaling).
    Relaxation,
    /// The transient.
    Transient,
}

/// Simulated time and step sizes.
#[derive(Debug, Resource, Clone, Copy, PartialEq)]
pub struct FeClock {
    /// Time of the current positions in s (pseudo-time during relaxation).
    pub time: f64,
    /// Cycles done.
    pub cycle: u64,
    /// Step the current velocities were integrated with (0 before the first cycle).
    pub dt_old: f64,
    /// Step chosen by the last element pass.
    pub dt_new: f64,
    /// Time-step scale factor TSSFAC.
    pub tssfac: f64,
    /// Phase.
    pub phase: Phase,
    /// Velocity scale per cycle during relaxation (DRFCTR).
    pub dr_factor: f64,
    /// Kinetic-energy damping on.
    pub ke_damping: bool,
}

/// Energy accounts in J.
#[derive(Debug, Resource, Clone, Copy, PartialEq, Default)]
pub struct FeEnergy {
    /// Kinetic energy at the last whole step.
    pub kinetic: f64,
    /// Internal (stress) work.
    pub internal: f64,
    /// Hourglass work.
    pub hourglass: f64,
    /// External work.
    pub external_work: f64,
    /// Energy removed by damping (global, relaxation, kinetic-energy resets).
    pub damping: f64,
    /// Kinetic energy of the previous cycle (kinetic-energy damping peak detection).
    pub previous_kinetic: f64,
    /// Kinetic-energy damping resets.
    pub resets: u64,
    /// The next nodal update starts from rest.
    pub reset_pending: bool,
    /// Cycles since the last kinetic-energy damping reset.
    pub since_reset: u64,
}

/// Fewest cycles between two kinetic-energy damping resets (fe.md §3.5c).
///
/// Near the static state the kinetic energy is carried by a high-frequency mode; resetting at
/// each of its maxima (every 6 cycles on the pinched hemisphere) restarts the slow bending mode
/// from rest so often that it stalls: the hemisphere stopped at 0.0913 of a static 0.0938 (global
/// damping agrees with 0.0938). Measured with 20: hemisphere 0.09379 in 57 400 cycles, pinched
/// cylinder and cantilever unchanged (1.8362e-5 in 30 000 cycles, -8.6221e-3 in 11 000). The
/// restart from rest is stable for any spacing (see `integrator::node_chunk`).
pub const KE_RESET_MIN_CYCLES: u64 = 20;

/// Run status: the first error stops the remaining systems.
#[derive(Debug, Resource, Clone, Default, PartialEq)]
pub struct FeStatus {
    /// The error that stopped the run.
    pub error: Option<RunError>,
    /// Eroded elements so far.
    pub eroded: usize,
}

/// The per-cycle schedule.
#[derive(Debug, Clone, PartialEq, Eq, Hash, ScheduleLabel)]
pub struct FeStep;

/// The entity sync schedule (run at output times).
#[derive(Debug, Clone, PartialEq, Eq, Hash, ScheduleLabel)]
pub struct FeSync;

/// Ordered phases of one cycle.
#[derive(Debug, Clone, PartialEq, Eq, Hash, SystemSet)]
pub enum FeStepSystems {
    /// Element loop.
    Elements,
    /// Nodal gather.
    Gather,
    /// External loads.
    Loads,
    /// Time integration.
    Integrate,
}

/// Work done by the elements in the last element pass, handed to `integrate`.
#[derive(Debug, Resource, Clone, Copy, PartialEq, Default)]
pub struct LastPass {
    /// Internal work increment in J.
    pub internal_work: f64,
    /// Hourglass work increment in J.
    pub hourglass_work: f64,
}

fn element_forces(
    mut s: ResMut<FeState>,
    mut clock: ResMut<FeClock>,
    mut status: ResMut<FeStatus>,
    mut pass: ResMut<LastPass>,
) {
    if status.error.is_some() {
        return;
    }
    let dt = clock.dt_old;
    match integrator::element_pass(&mut s, dt) {
        Ok(p) => {
            status.eroded += p.eroded;
            clock.dt_new = super::timestep::global_step(clock.tssfac, p.min_step.0);
            if !(clock.dt_new > 0.0 && clock.dt_new.is_finite()) {
                status.error = Some(RunError::BadTimeStep {
                    dt: clock.dt_new,
                    element: s.elem_ids[p.min_step.1],
                    cycle: clock.cycle,
                });
            }
            pass.internal_work = p.internal_work;
            pass.hourglass_work = p.hourglass_work;
        }
        Err((e, why)) => {
            let (element, nodes, cycle, time) = (
                s.elem_ids[e],
                s.element_node_ids(e),
                clock.cycle,
                clock.time,
            );
            status.error = Some(match why {
                ElementFailure::Inverted => RunError::Inverted {
                    element,
                    nodes,
                    cycle,
                    time,
                },
                ElementFailure::NonFinite => RunError::NonFiniteElement {
                    quantity: "force",
                    element,
                    nodes,
                    cycle,
                    time,
                },
            });
        }
    }
}

fn gather_forces(mut s: ResMut<FeState>, status: Res<FeStatus>) {
    if status.error.is_none() {
        integrator::gather(&mut s);
    }
}

fn external_loads(
    mut s: ResMut<FeState>,
    loads: Res<FeLoads>,
    clock: Res<FeClock>,
    status: Res<FeStatus>,
) {
    if status.error.is_none() {
        integrator::external_forces(&mut s, &loads, clock.time, clock.phase == Phase::Relaxation);
    }
}

fn integrate(
    mut s: ResMut<FeState>,
    loads: Res<FeLoads>,
    mut clock: ResMut<FeClock>,
    mut energy: ResMut<FeEnergy>,
    mut status: ResMut<FeStatus>,
    pass: Res<LastPass>,
) {
    if status.error.is_some() {
        return;
    }
    energy.internal += pass.internal_work;
    energy.hourglass += pass.hourglass_work;
    let relax = clock.phase == Phase::Relaxation;
    let u = NodeUpdate {
        dt_old: clock.dt_old,
        dt_new: clock.dt_new,
        damping: if relax {
            None
        } else {
            loads.damping_at(clock.time)
        },
        velocity_scale: if relax { clock.dr_factor } else { 1.0 },
        from_rest: energy.reset_pending,
    };
    energy.reset_pending = false;
    let p = integrator::update_nodes(&mut s, &u);
    if let Some(i) = p.bad_node {
        status.error = Some(RunError::NonFiniteNode {
            node: s.node_ids[i],
            cycle: clock.cycle,
            time: clock.time,
        });
        return;
    }
    energy.kinetic = p.kinetic;
    energy.external_work += p.external_work;
    energy.damping += p.damping_work;
    energy.since_reset += 1;
    if clock.ke_damping {
        if p.kinetic < energy.previous_kinetic && energy.since_reset >= KE_RESET_MIN_CYCLES {
            energy.since_reset = 0;
            energy.reset_pending = true;
            energy.previous_kinetic = 0.0;
            energy.resets += 1;
        } else {
            energy.previous_kinetic = p.kinetic;
        }
    }
    clock.time += clock.dt_new;
    clock.dt_old = clock.dt_new;
    clock.cycle += 1;
}

fn sync_nodes(s: Res<FeState>, mut q: Query<(&FeNode, &mut NodeMotion)>) {
    for (n, mut m) in &mut q {
        let i = n.index as usize;
        *m = NodeMotion {
            position: s.x[i],
            displacement: s.x[i] - s.x0[i],
            velocity: s.v[i],
            angular_velocity: s.w[i],
            force: s.f_int[i],
            moment: s.m_int[i],
        };
    }
}

fn sync_shells(s: Res<FeState>, mut q: Query<(&ShellElement, &mut ShellResult)>) {
    for (e, mut r) in &mut q {
        let i = e.index as usize;
        let (bottom, top, eps) = s.element_results(i);
        *r = ShellResult {
            von_mises_bottom: bottom,
            von_mises_top: top,
            plastic_strain: eps,
            eroded: s.elem[i].eroded,
        };
    }
}

/// Spawn node and element entities for a built state; returns the node entities in index order.
pub fn spawn_entities(world: &mut World, s: &FeState, part_ids: &[u32]) -> Vec<Entity> {
    let nodes: Vec<Entity> = world
        .spawn_batch((0..s.node_ids.len()).map(|i| {
            (
                FeNode {
                    id: s.node_ids[i],
                    index: i as u32,
                },
                NodeMass {
                    mass: s.mass[i],
                    rotary_inertia: s.inertia[i],
                },
                NodeConstraint { dofs: s.fixed[i] },
                NodeMotion {
                    position: s.x0[i],
                    ..Default::default()
                },
            )
        }))
        .collect();
    let elems: Vec<_> = (0..s.elem_ids.len())
        .map(|e| {
            (
                ShellElement {
                    id: s.elem_ids[e],
                    index: e as u32,
                    part: part_ids[s.elem_part[e] as usize],
                    nodes: s.conn[e].map(|n| nodes[n as usize]),
                },
                ShellResult::default(),
            )
        })
        .collect();
    world.spawn_batch(elems);
    nodes
}

/// Build the per-cycle schedule (single-threaded executor; parallelism is inside the systems).
pub fn step_schedule() -> Schedule {
    let mut s = Schedule::new(FeStep);
    s.set_executor(SingleThreadedExecutor::new());
    s.configure_sets(
        (
            FeStepSystems::Elements,
            FeStepSystems::Gather,
            FeStepSystems::Loads,
            FeStepSystems::Integrate,
        )
            .chain(),
    );
    s.add_systems((
        element_forces.in_set(FeStepSystems::Elements),
        gather_forces.in_set(FeStepSystems::Gather),
        external_loads.in_set(FeStepSystems::Loads),
        integrate.in_set(FeStepSystems::Integrate),
    ));
    s
}

/// Build the sync schedule.
pub fn sync_schedule() -> Schedule {
    let mut s = Schedule::new(FeSync);
    s.set_executor(SingleThreadedExecutor::new());
    s.add_systems((sync_nodes, sync_shells));
    s
}
