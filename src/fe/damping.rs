//! Ways to reach the static state: global mass-proportional damping, dynamic relaxation,
//! kinetic-energy damping (LS-DYNA *DAMPING_GLOBAL and *CONTROL_DYNAMIC_RELAXATION, Keyword
//! User's Manual; kinetic-energy damping is the engine's own option).

/// Damped leapfrog velocity update, v+ = [(1 - D dt/2) v- + dt a] / (1 + D dt/2) (central differences with
/// f = -D m v taken at the mid step; LS-DYNA Theory Manual, *DAMPING_GLOBAL):
/// stable and second order for mass-proportional damping f = -D m v.
#[inline]
pub fn damped_velocity(v_old: f64, a: f64, dt: f64, d: f64) -> f64 {
    if d == 0.0 {
        v_old + dt * a
    } else {
        ((1.0 - 0.5 * d * dt) * v_old + dt * a) / (1.0 + 0.5 * d * dt)
    }
}

/// Kinetic-energy damping state: all velocities are zeroed when KE passes a peak (the engine's own option, not an
/// LS-DYNA card).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KineticEnergyDamping {
    /// KE of the previous cycle in J.
    pub previous: f64,
    /// Number of resets so far.
    pub resets: u64,
}

impl KineticEnergyDamping {
    /// Record this cycle's KE; true when the velocities must be zeroed now (KE decreased).
    pub fn peak_passed(&mut self, ke: f64) -> bool {
        let passed = ke < self.previous;
        self.previous = if passed { 0.0 } else { ke };
        if passed {
            self.resets += 1;
        }
        passed
    }
}
