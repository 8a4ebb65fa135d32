//! Colour maps for scalar fields (viridis-like and a diverging map), 8-bit RGB.

/// A perceptually ordered colour map: samples at evenly spaced stops, linearly interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colormap {
    /// Dark blue to yellow (viridis stops, Smith & van der Walt 2015).
    Viridis,
    /// Black through red and yellow to white (for intensities on a dark background).
    Inferno,
    /// Blue - white - red (for signed quantities).
    Diverging,
}

pub const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];
pub const INFERNO: [[u8; 3]; 9] = [
    [0, 0, 4],
    [31, 12, 72],
    [85, 15, 109],
    [136, 34, 106],
    [186, 54, 85],
    [227, 89, 51],
    [249, 140, 10],
    [249, 201, 50],
    [252, 255, 164],
];
const DIVERGING: [[u8; 3]; 5] = [
    [59, 76, 192],
    [141, 176, 254],
    [221, 221, 221],
    [244, 154, 123],
    [180, 4, 38],
];

impl Colormap {
    /// Colour for `t` in [0, 1] (clamped; NaN maps to 0).
    pub fn rgb(self, t: f32) -> [u8; 3] {
        let stops: &[[u8; 3]] = match self {
            Colormap::Viridis => &VIRIDIS,
            Colormap::Inferno => &INFERNO,
            Colormap::Diverging => &DIVERGING,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let x = t * (stops.len() - 1) as f32;
        let i = (x.floor() as usize).min(stops.len() - 2);
        let f = x - i as f32;
        let mut out = [0u8; 3];
        for c in 0..3 {
            let a = stops[i][c] as f32;
            let b = stops[i + 1][c] as f32;
            out[c] = (a + (b - a) * f).round() as u8;
        }
        out
    }
}
