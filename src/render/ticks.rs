//! "Nice" axis ticks and their labels.
//!
//! Heckbert, "Nice numbers for graph labels", *Graphics Gems* (1990), pp. 61-63: ticks are
//! spaced by 1, 2 or 5 times a power of ten and the axis is widened to whole multiples of it.

/// Ticks for an axis covering `[min, max]`, about `target` of them (at least 2).
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Tick spacing: 1, 2 or 5 times a power of ten.
    pub step: f64,
    /// Axis start: the largest multiple of `step` not above `min`.
    pub lo: f64,
    /// Axis end: the smallest multiple of `step` not below `max`.
    pub hi: f64,
    /// Tick values from `lo` to `hi` inclusive.
    pub values: Vec<f64>,
    /// Digits after the decimal point needed to tell ticks apart.
    pub decimals: usize,
}

/// Heckbert's `nicenum`: a 1, 2, 5 or 10 times power of ten near `x` (rounded when `round`,
/// otherwise the smallest such number not below `x`).
pub fn nice_number(x: f64, round: bool) -> f64 {
    let e = x.log10().floor();
    let p = 10f64.powf(e);
    let f = x / p;
    let nf = if round {
        if f < 1.5 {
            1.0
        } else if f < 3.0 {
            2.0
        } else if f < 7.0 {
            5.0
        } else {
            10.0
        }
    } else if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nf * p
}

/// Nice ticks for `[min, max]` with about `target` ticks (Heckbert 1990, "loose labelling").
///
/// Non-finite bounds are treated as `[0, 1]`; `min > max` is swapped; an empty range
/// (`min == max`) is widened by 1 on each side (or by 10 % of `|min|` when that is larger).
pub fn nice_ticks(min: f64, max: f64, target: usize) -> Ticks {
    let (mut lo, mut hi) = if min.is_finite() && max.is_finite() {
        (min.min(max), min.max(max))
    } else {
        (0.0, 1.0)
    };
    if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = (0.1 * lo.abs()).max(1.0);
        lo -= pad;
        hi += pad;
    }
    let n = target.max(2);
    let range = nice_number(hi - lo, false);
    let step = nice_number(range / (n - 1) as f64, true);
    let start = (lo / step).floor();
    let end = (hi / step).ceil();
    let count = (end - start).round() as i64;
    // Multiply integers by the step rather than accumulating, so values are exact multiples.
    let values: Vec<f64> = (0..=count)
        .map(|k| {
            let v = (start + k as f64) * step;
            if v.abs() < 1e-12 * step { 0.0 } else { v }
        })
        .collect();
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    Ticks {
        step,
        lo: start * step,
        hi: end * step,
        values,
        decimals,
    }
}

/// Format a tick value: fixed with `decimals` digits, or scientific when the magnitude is
/// outside `[1e-4, 1e5)` (zero is always `0`).
pub fn format_tick(v: f64, decimals: usize) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-4..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        // Trim "1.00e3" to "1e3" and "2.50e-5" to "2.5e-5".
        match s.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => s,
        }
    } else {
        format!("{v:.decimals$}")
    }
}
