//! Tests of `render::colormap` (colour maps for scalar fields (viridis-like and a diverging map),
//! 8-bit RGB).

use deep_trails::render::colormap::*;

#[test]
fn ends_match_stops() {
    assert_eq!(Colormap::Viridis.rgb(0.0), VIRIDIS[0]);
    assert_eq!(Colormap::Viridis.rgb(1.0), VIRIDIS[8]);
    assert_eq!(Colormap::Inferno.rgb(f32::NAN), INFERNO[0]);
}
