//! One explicit cycle as a bevy schedule, [`FeCycle`], run on the world the model is installed
//! in; its steps and their order are listed in the module docs of [`super::solver`].
//!
//! The systems read and write the dense [`FeState`] resource (which the node and shell entities
//! of [`super::entities`] index into), [`FeLoads`], [`FeTime`] and [`FeEnergy`]. The first error
//! lands in [`FeHalt`] and the remaining systems of the cycle do nothing; the driver
//! ([`super::Solver::cycle`]) returns it, and the structure stage raises it as the scene's
//! [`Fault`](crate::sim::Fault).

use super::error::RunError;
use super::integrator::{self, NodeUpdate};
use super::shell::ElementFailure;
use super::state::{FeLoads, FeState};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};

/// Which part of the analysis the cycles belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// Dynamic relaxation (pseudo-time, DR load curves, velocities scaled by DRFCTR each cycle).
    Relaxation,
    /// The transient, from t = 0 after any relaxation.
    Transient,
}

/// The FE model's simulated time, cycle count and step sizes.
///
/// This is not the scene's [`Clock`](crate::sim::Clock): that counts engine steps of the stages,
/// and a whole FE run (thousands of cycles of a few microseconds each, time in seconds, reset to
/// 0 when the transient follows dynamic relaxation) happens inside one engine step of the stage
/// that runs it.
#[derive(Debug, Resource, Clone, Copy, PartialEq)]
pub struct FeTime {
    /// Time of the current positions in s (pseudo-time during relaxation).
    pub time: f64,
    /// Cycles done (relaxation and transient).
    pub cycle: u64,
    /// Step the current velocities were integrated with in s (0 before the first cycle).
    pub dt_old: f64,
    /// Step chosen by the last element pass in s.
    pub dt_new: f64,
    /// Time-step scale factor TSSFAC (LS-DYNA *CONTROL_TIMESTEP, default 0.9).
    pub tssfac: f64,
    /// Relaxation or transient.
    pub analysis: Analysis,
    /// Velocity scale per cycle during relaxation (DRFCTR; 1 in the transient).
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

/// Fewest cycles between two kinetic-energy damping resets (kinetic-energy damping: all
/// velocities zeroed at each peak of the kinetic energy, the engine's own way to a static state).
///
/// Near the static state the kinetic energy is carried by a high-frequency mode; resetting at
/// each of its maxima (every 6 cycles on the pinched hemisphere) restarts the slow bending mode
/// from rest so often that it stalls: the hemisphere stopped at 0.0913 of a static 0.0938 (global
/// damping agrees with 0.0938). Measured with 20: hemisphere 0.09379 in 57 400 cycles, pinched
/// cylinder and cantilever unchanged (1.8362e-5 in 30 000 cycles, -8.6221e-3 in 11 000). The
/// restart from rest is stable for any spacing (see `integrator::node_chunk`).
pub const KE_RESET_MIN_CYCLES: u64 = 20;

/// The error that stopped the run; the remaining systems of the cycle skip their work.
#[derive(Debug, Resource, Clone, Default, PartialEq)]
pub struct FeHalt(pub Option<RunError>);

/// The per-cycle schedule (steps in the module docs of [`super::solver`]).
#[derive(Debug, Clone, PartialEq, Eq, Hash, ScheduleLabel)]
pub struct FeCycle;

/// Ordered steps of one cycle.
#[derive(Debug, Clone, PartialEq, Eq, Hash, SystemSet)]
pub enum CycleStep {
    /// Element loop: stress update, element nodal forces, next stable step.
    Elements,
    /// External loads.
    Loads,
    /// Nodal gather of the element forces, central-difference update, energies, time.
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
    mut now: ResMut<FeTime>,
    mut halt: ResMut<FeHalt>,
    mut pass: ResMut<LastPass>,
) {
    if halt.0.is_some() {
        return;
    }
    let dt = now.dt_old;
    match integrator::element_pass(&mut s, dt) {
        Ok(p) => {
            now.dt_new = super::timestep::global_step(now.tssfac, p.min_step.0);
            if !(now.dt_new > 0.0 && now.dt_new.is_finite()) {
                halt.0 = Some(RunError::BadTimeStep {
                    dt: now.dt_new,
                    element: s.elem_ids[p.min_step.1],
                    cycle: now.cycle,
                });
            }
            pass.internal_work = p.internal_work;
            pass.hourglass_work = p.hourglass_work;
        }
        Err((e, why)) => {
            let (element, nodes, cycle, time) =
                (s.elem_ids[e], s.element_node_ids(e), now.cycle, now.time);
            halt.0 = Some(match why {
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

fn external_loads(
    mut s: ResMut<FeState>,
    loads: Res<FeLoads>,
    now: Res<FeTime>,
    halt: Res<FeHalt>,
) {
    if halt.0.is_none() {
        integrator::external_forces(
            &mut s,
            &loads,
            now.time,
            now.analysis == Analysis::Relaxation,
        );
    }
}

fn integrate(
    mut s: ResMut<FeState>,
    loads: Res<FeLoads>,
    mut now: ResMut<FeTime>,
    mut energy: ResMut<FeEnergy>,
    mut halt: ResMut<FeHalt>,
    pass: Res<LastPass>,
) {
    if halt.0.is_some() {
        return;
    }
    energy.internal += pass.internal_work;
    energy.hourglass += pass.hourglass_work;
    let relax = now.analysis == Analysis::Relaxation;
    let u = NodeUpdate {
        dt_old: now.dt_old,
        dt_new: now.dt_new,
        damping: if relax {
            None
        } else {
            loads.damping_at(now.time)
        },
        velocity_scale: if relax { now.dr_factor } else { 1.0 },
        from_rest: energy.reset_pending,
    };
    energy.reset_pending = false;
    let p = integrator::update_nodes(&mut s, &u);
    if let Some(i) = p.bad_node {
        halt.0 = Some(RunError::NonFiniteNode {
            node: s.node_ids[i],
            cycle: now.cycle,
            time: now.time,
        });
        return;
    }
    energy.kinetic = p.kinetic;
    energy.external_work += p.external_work;
    energy.damping += p.damping_work;
    energy.since_reset += 1;
    if now.ke_damping {
        if p.kinetic < energy.previous_kinetic && energy.since_reset >= KE_RESET_MIN_CYCLES {
            energy.since_reset = 0;
            energy.reset_pending = true;
            energy.previous_kinetic = 0.0;
            energy.resets += 1;
        } else {
            energy.previous_kinetic = p.kinetic;
        }
    }
    now.time += now.dt_new;
    now.dt_old = now.dt_new;
    now.cycle += 1;
}

/// Build the per-cycle schedule (single-threaded executor; parallelism is inside the systems).
pub fn schedule() -> Schedule {
    let mut s = Schedule::new(FeCycle);
    s.set_executor(SingleThreadedExecutor::new());
    s.configure_sets((CycleStep::Elements, CycleStep::Loads, CycleStep::Integrate).chain());
    s.add_systems((
        element_forces.in_set(CycleStep::Elements),
        external_loads.in_set(CycleStep::Loads),
        integrate.in_set(CycleStep::Integrate),
    ));
    s
}
