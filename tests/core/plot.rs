//! Tests of `render::plot` (line plots of histories (FE displacements, energies, counts over steps)
//! as PNG).

use deep_trails::render::raster::Canvas;

use deep_trails::render::plot::*;

fn count(c: &Canvas, colour: [u8; 3]) -> usize {
    (0..c.height())
        .flat_map(|j| (0..c.width()).map(move |i| (i, j)))
        .filter(|&(i, j)| c.pixel(i, j) == colour)
        .count()
}

#[test]
fn axes_cover_the_data_with_nice_ticks() {
    let p = LinePlot::new("t").series("a", vec![(0.0, -3.7), (1.0, 12.2)]);
    let (xt, yt) = p.axes();
    assert!(xt.lo <= 0.0 && xt.hi >= 1.0);
    // y: [-3.7, 12.2] with 6 ticks: range nice(15.9) = 20, step nice(4) = 5 -> -5 .. 15.
    assert_eq!((yt.lo, yt.hi, yt.step), (-5.0, 15.0, 5.0));
}

#[test]
fn a_straight_series_is_drawn_on_the_diagonal_of_its_axes() {
    // y = x on [0, 1]: axes are exactly [0, 1] x [0, 1], so the curve runs corner to corner.
    let p = LinePlot::new("").size(400, 300).series(
        "id",
        (0..=10)
            .map(|i| (i as f64 / 10.0, i as f64 / 10.0))
            .collect(),
    );
    let c = p.render();
    let col = PALETTE[0];
    let (left, top) = (MARGIN_LEFT, MARGIN_TOP);
    let (right, bottom) = (400 - MARGIN_RIGHT, 300 - MARGIN_BOTTOM);
    // Midpoint of the diagonal.
    let (mx, my) = ((left + right - 1) / 2, (top + bottom - 1) / 2);
    let near = (-2..=2).any(|d| c.pixel(mx as u32, (my + d) as u32) == col);
    assert!(near, "curve not through the centre of the plot area");
    // Nothing of the curve colour outside the plot area (except the legend sample).
    assert!(count(&c, col) > 200);
    assert_eq!(c.pixel(5, 5), BACKGROUND);
}

#[test]
fn series_get_distinct_colours_and_nan_breaks_lines() {
    let p = LinePlot::new("")
        .series("a", vec![(0.0, 0.0), (1.0, 1.0)])
        .series("b", vec![(0.0, 1.0), (f64::NAN, 0.5), (1.0, 0.0)]);
    assert_ne!(p.all_series()[0].colour, p.all_series()[1].colour);
    let c = p.render();
    // Series b only has its legend sample, since both of its segments touch the NaN point.
    let b = count(&c, PALETTE[1]);
    assert!(b > 0 && b < 80, "{b}");
    assert!(count(&c, PALETTE[0]) > 300);
}

#[test]
fn empty_plot_renders_axes() {
    let c = LinePlot::new("empty").render();
    assert!(count(&c, INK) > 100);
}
