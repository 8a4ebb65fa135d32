//! Critical time step of the shell (LS-DYNA Theory Manual, time step control:
//! dt = TSSFAC min_e L_s / c).

/// Element critical step L_s / c, c the plane-stress wave speed (LS-DYNA Theory Manual, time step control).
pub fn element_step(length: f64, wave_speed: f64) -> f64 {
    length / wave_speed
}

/// Global step: TSSFAC times the smallest element step.
pub fn global_step(tssfac: f64, min_element_step: f64) -> f64 {
    tssfac * min_element_step
}
