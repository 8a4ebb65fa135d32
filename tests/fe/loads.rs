//! Tests of `fe::loads` (loads).

use deep_trails::fe::loads::*;

#[test]
fn curve_interpolates_and_holds() {
    let c = LoadCurve::new(1, vec![(0.0, 0.0), (1.0, 2.0), (3.0, 2.0)]);
    assert_eq!(c.value(0.5), 1.0);
    assert_eq!(c.value(-1.0), 0.0);
    assert_eq!(c.value(10.0), 2.0);
    let mut s = c.clone();
    s.sfa = 2.0;
    s.sfo = 3.0;
    s.offo = 1.0;
    assert_eq!(s.value(1.0), 3.0 * 1.0 + 1.0);
}
