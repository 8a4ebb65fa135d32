//! Tests of `render::overlay` (2D overlay drawing on a [`Canvas`]).

use deep_trails::render::colormap::Colormap;
use deep_trails::render::font;
use deep_trails::render::raster::Canvas;

use deep_trails::render::overlay::*;

const BG: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [0, 0, 0];

fn inked(c: &Canvas) -> Vec<(u32, u32)> {
    let mut v = Vec::new();
    for j in 0..c.height() {
        for i in 0..c.width() {
            if c.pixel(i, j) != BG {
                v.push((i, j));
            }
        }
    }
    v
}

#[test]
fn text_stays_inside_its_box_and_fills_it() {
    for scale in [1u32, 3] {
        let s = "Hi, 42 g/m^2\nEnergy [J]";
        let (x, y) = (7i64, 5i64);
        let (w, h) = font::text_size(s, scale);
        let mut c = Canvas::new(260, 70, BG);
        c.text(x, y, s, INK, scale);
        let px = inked(&c);
        assert!(!px.is_empty());
        for &(i, j) in &px {
            let inside = (i as i64) >= x
                && (i as i64) < x + w as i64
                && (j as i64) >= y
                && (j as i64) < y + h as i64;
            assert!(inside, "scale {scale}: ink at ({i}, {j}) outside box");
        }
        // The box is tight: ink touches all four sides ('H' left/top, 'E' bottom,
        // the '2' of "m^2" right side, which is the widest line's last glyph).
        assert!(px.iter().any(|&(i, _)| i as i64 == x));
        assert!(px.iter().any(|&(_, j)| j as i64 == y));
        assert!(px.iter().any(|&(i, _)| i as i64 == x + w as i64 - 1));
        assert!(px.iter().any(|&(_, j)| j as i64 == y + h as i64 - 1));
    }
}

#[test]
fn text_scale_multiplies_ink() {
    let mut a = Canvas::new(40, 20, BG);
    a.text(0, 0, "A", INK, 1);
    let mut b = Canvas::new(40, 20, BG);
    b.text(0, 0, "A", INK, 2);
    assert_eq!(4 * inked(&a).len(), inked(&b).len());
}

#[test]
fn rect_and_lines_hit_expected_pixels() {
    let mut c = Canvas::new(10, 10, BG);
    c.rect_2d(2, 3, 4, 5, INK);
    let px = inked(&c);
    // Perimeter of a 4 x 5 pixel box: 2*4 + 2*5 - 4 = 14 pixels.
    assert_eq!(px.len(), 14);
    assert!(px.contains(&(2, 3)) && px.contains(&(5, 7)) && !px.contains(&(3, 4)));

    let mut l = Canvas::new(10, 10, BG);
    l.line_2d(1.0, 4.0, 8.0, 4.0, INK, 1.0);
    // Square caps: columns 1..=8 of row 4, nothing else.
    let px = inked(&l);
    assert_eq!(px, (1..=8).map(|i| (i, 4)).collect::<Vec<_>>());
}

#[test]
fn markers_are_centred() {
    for m in [Marker::Cross, Marker::Plus, Marker::Circle, Marker::Dot] {
        let mut c = Canvas::new(21, 21, BG);
        c.marker_2d(10.0, 10.0, m, 5.0, INK);
        let px = inked(&c);
        assert!(!px.is_empty(), "{m:?}");
        let n = px.len() as f32;
        let mx = px.iter().map(|p| p.0 as f32).sum::<f32>() / n;
        let my = px.iter().map(|p| p.1 as f32).sum::<f32>() / n;
        assert!(
            (mx - 10.0).abs() < 0.6 && (my - 10.0).abs() < 0.6,
            "{m:?} {mx} {my}"
        );
        assert!(
            px.iter()
                .all(|p| p.0.abs_diff(10) <= 6 && p.1.abs_diff(10) <= 6)
        );
    }
}

#[test]
fn vertical_colorbar_runs_min_at_bottom_to_max_at_top() {
    let mut c = Canvas::new(80, 140, BG);
    c.colorbar(10, 20, 12, 100, Colormap::Viridis, 0.0, 1.0, "v");
    assert_eq!(c.pixel(15, 20), Colormap::Viridis.rgb(1.0 - 0.5 / 100.0));
    assert_eq!(c.pixel(15, 119), Colormap::Viridis.rgb(0.5 / 100.0));
    // Tick labels to the right of the bar on a white background are black.
    assert!((20..120).any(|j| (27..60).any(|i| c.pixel(i, j) == INK)));
}
