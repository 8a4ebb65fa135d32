//! The FE pictures (fe::render): deformed shape coloured by von Mises with its colour bar and
//! scale factor, and the history-node plot. Checked for behaviour (size, where colours land,
//! legend and title pixels), not pixel for pixel.

use crate::support::fe_models as fe_common;

use deep_trails::fe::render::{self, DeformedOptions, HistoryOptions, RenderError};
use deep_trails::fe::{FeResults, run_model};
use deep_trails::render::{Colormap, View};
use fe_common::*;

/// Static cantilever strip (Euler-Bernoulli): bending stress is largest at the clamped root and
/// falls to zero at the free tip (sigma ~ (L - x)^2).
fn cantilever_results() -> FeResults {
    let mut m = cantilever(20, 2, 0.0);
    m.control.kinetic_energy_damping = true;
    m.control.static_tolerance = 1e-6;
    m.control.end_time = 5.0;
    m.control.output_dt = 0.01;
    run_model(&m).unwrap()
}

fn dist(a: [u8; 3], b: [u8; 3]) -> i32 {
    (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).sum()
}

#[test]
fn deformed_picture_colours_the_root_hot_the_tip_cold_and_has_a_legend() {
    let r = cantilever_results();
    let opts = DeformedOptions {
        view: View::Top,
        ..Default::default()
    };
    let c = render::deformed_canvas(&r, &opts).unwrap();
    assert_eq!((c.width(), c.height()), (900, 650));
    let png = render::deformed_png(&r, &opts).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), (900, 650), "IHDR size");
    // Mesh pixels: colours of the viridis scale (not white, not the near-black edges or text)
    // in the plot area left of the colour bar.
    let (hot, cold) = (Colormap::Viridis.rgb(1.0), Colormap::Viridis.rgb(0.0));
    let mut cols: Vec<(u32, [u8; 3])> = Vec::new();
    for y in 50..c.height() {
        for x in 0..c.width() - 130 {
            let p = c.pixel(x, y);
            let on_scale = (0..=20).any(|k| dist(p, Colormap::Viridis.rgb(k as f32 / 20.0)) < 12);
            if on_scale {
                cols.push((x, p));
            }
        }
    }
    assert!(cols.len() > 5_000, "only {} mesh pixels", cols.len());
    let xmin = cols.iter().map(|c| c.0).min().unwrap();
    let xmax = cols.iter().map(|c| c.0).max().unwrap();
    // The strip spans most of the plot width in the top view (0.5 m x 0.05 m).
    assert!(xmax - xmin > 600, "{xmin}..{xmax}");
    let root: Vec<[u8; 3]> = cols
        .iter()
        .filter(|c| c.0 < xmin + 15)
        .map(|c| c.1)
        .collect();
    let tip: Vec<[u8; 3]> = cols
        .iter()
        .filter(|c| c.0 > xmax - 15)
        .map(|c| c.1)
        .collect();
    for p in &root {
        assert!(
            dist(*p, hot) < dist(*p, cold),
            "root pixel {p:?} is not on the hot end"
        );
    }
    for p in &tip {
        assert!(
            dist(*p, cold) < dist(*p, hot),
            "tip pixel {p:?} is not on the cold end"
        );
    }
    // Colour bar: hot at the top, cold at the bottom, in its band on the right.
    let bar_x = c.width() - 130 + 20 + 9;
    let column: Vec<[u8; 3]> = (0..c.height()).map(|y| c.pixel(bar_x, y)).collect();
    let first = column
        .iter()
        .position(|p| dist(*p, hot) < 12)
        .expect("bar top");
    let last = column
        .iter()
        .rposition(|p| dist(*p, cold) < 12)
        .expect("bar bottom");
    assert!(last > first + 300, "bar {first}..{last}");
    // Legend ticks and title: dark text pixels right of the bar and in the title band.
    let dark = |x0: u32, x1: u32, y0: u32, y1: u32| {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| c.pixel(x, y).iter().all(|&v| v < 60))
            .count()
    };
    assert!(
        dark(bar_x + 12, c.width(), 74, c.height() - 20) > 50,
        "no tick labels"
    );
    assert!(dark(0, 600, 0, 44) > 200, "no title / scale factor text");
}

#[test]
fn automatic_scale_draws_the_largest_displacement_at_a_tenth_of_the_model() {
    let r = cantilever_results();
    let s = render::displacement_scale(&r, None).unwrap();
    // Diagonal of 0.5 x 0.05 is 0.5025 m; tip sag about 8.6e-3 m (Euler-Bernoulli): s ~ 5.8.
    let umax = r
        .frames
        .last()
        .unwrap()
        .displacement
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    let diag = (0.5f64 * 0.5 + 0.05 * 0.05).sqrt();
    assert!((s * umax / (0.1 * diag) - 1.0).abs() < 1e-12, "{s}");
    assert!((s / 5.83 - 1.0).abs() < 0.02, "{s}");
    assert_eq!(render::displacement_scale(&r, Some(3.0)).unwrap(), 3.0);
}

#[test]
fn history_plot_has_the_moving_components_of_every_history_node() {
    let r = cantilever_results();
    let plot = render::history_plot(&r, &HistoryOptions::default()).unwrap();
    let names: Vec<&str> = plot.all_series().iter().map(|s| s.name.as_str()).collect();
    // Tip nodes 21 and 63: u_z sags, u_x shortens by ~ (3/5) delta^2 / L (a few 1e-4 m, above
    // the 1e-3 cut), u_y stays 0 with nu = 0.
    for n in ["node 21 uz", "node 63 uz", "node 21 ux", "node 63 ux"] {
        assert!(names.contains(&n), "{names:?}");
    }
    assert!(!names.iter().any(|n| n.ends_with("uy")), "{names:?}");
    let uz = &plot.all_series()[names.iter().position(|n| *n == "node 21 uz").unwrap()];
    assert_eq!(
        uz.points.len(),
        r.nodout.iter().filter(|row| row.1 == 21).count()
    );
    let png = render::history_png(&r, &HistoryOptions::default()).unwrap();
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), (900, 500));
    let mut none = r.clone();
    none.nodout.clear();
    assert!(matches!(
        render::history_png(&none, &HistoryOptions::default()),
        Err(RenderError::NoHistory)
    ));
    let mut bad = r.clone();
    bad.frames.last_mut().unwrap().vm_top[0] = f64::NAN;
    assert!(matches!(
        render::deformed_png(&bad, &DeformedOptions::default()),
        Err(RenderError::NonFinite(_))
    ));
}
