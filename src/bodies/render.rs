//! Pictures of the ornament: the network on the stress-coloured bare shell, and the bare and
//! ornamented deformed shapes side by side on one displacement and one stress scale.

use super::network::OrnamentNetwork;
use super::ornament::OrnamentResults;
use crate::fe::FeResults;
use crate::fe::render::{DeformedOptions, RenderError, deformed_canvas, displacement_scale};
use crate::render::{Camera, Canvas, Colormap, Shading, View};
use glam::Vec3;

const BACKGROUND: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [20, 20, 20];
const RIB: [u8; 3] = [220, 30, 30];
const CORE: [u8; 3] = [255, 255, 255];

/// The bare shell in its reference shape, each element coloured by the larger of its final top
/// and bottom von Mises stresses (viridis, 0 to the largest), with the network's lines drawn
/// over it in red and a colour bar in Pa.
pub fn network_png(bare: &FeResults, net: &OrnamentNetwork) -> Result<Vec<u8>, RenderError> {
    let frame = bare.frames.last().ok_or(RenderError::NoFrames)?;
    let vm: Vec<f64> = frame
        .vm_top
        .iter()
        .zip(&frame.vm_bottom)
        .map(|(t, b)| t.max(*b))
        .collect();
    if vm.iter().any(|v| !v.is_finite()) {
        return Err(RenderError::NonFinite("von Mises stress"));
    }
    let vmax = vm.iter().copied().fold(0.0, f64::max);
    let pos: Vec<Vec3> = bare
        .positions
        .iter()
        .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
        .collect();
    let (lo, hi) = pos.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let (w, h, bar) = (1000u32, 700u32, 130u32);
    let mut cam = Camera::fit(lo, hi, View::Iso, w - bar, h - 40);
    cam.centre += (0.5 * bar as f32 * cam.right - 20.0 * cam.up) / cam.scale;
    cam.width = w;
    cam.height = h;
    let mut canvas = Canvas::new(w, h, BACKGROUND).with_shading(Shading::Flat);
    for (e, c) in bare.connectivity.iter().enumerate() {
        let q: [Vec3; 4] = std::array::from_fn(|i| pos[c[i] as usize]);
        let t = if vmax > 0.0 { vm[e] / vmax } else { 0.0 };
        let col = Colormap::Viridis.rgb(t as f32);
        if c[2] == c[3] {
            canvas.triangle(&cam, [q[0], q[1], q[2]], col);
        } else {
            canvas.quad(&cam, q, col);
        }
    }
    for line in net.polylines() {
        canvas.polyline(&cam, &line, RIB, 3.0);
    }
    let degree = net.degrees();
    for (i, &p) in net.nodes.iter().enumerate() {
        if degree[i] >= 3 {
            canvas.disc(&cam, p, 4.0, CORE);
        }
    }
    canvas.text(
        10,
        8,
        &format!(
            "ornament network: {} edges, {:.2} m, on the bare shell's von Mises stress",
            net.edges.len(),
            net.total_length()
        ),
        INK,
        2,
    );
    canvas.colorbar(
        (w - bar + 20) as i64,
        70,
        18,
        h - 120,
        Colormap::Viridis,
        0.0,
        vmax as f32,
        "von Mises [Pa]",
    );
    Ok(canvas.to_png_bytes())
}

/// Bare (left) and ornamented (right) deformed shapes, drawn with the bare shell's automatic
/// displacement scale and one von Mises colour scale (the larger of the two maxima).
pub fn side_by_side_png(bare: &FeResults, orn: &OrnamentResults) -> Result<Vec<u8>, RenderError> {
    let peak = |r: &FeResults| {
        r.frames.last().map_or(0.0, |f| {
            f.vm_top
                .iter()
                .chain(&f.vm_bottom)
                .copied()
                .fold(0.0, f64::max)
        })
    };
    let opts = DeformedOptions {
        scale: Some(displacement_scale(bare, None)?),
        stress_max: Some(peak(bare).max(peak(&orn.results))),
        ..DeformedOptions::default()
    };
    let left = deformed_canvas(bare, &opts)?;
    let right = deformed_canvas(&orn.results, &opts)?;
    let (w, h) = (left.width(), left.height());
    let mut out = Canvas::new(2 * w, h + 30, BACKGROUND);
    for (dx, c) in [(0, &left), (w, &right)] {
        for y in 0..h {
            for x in 0..w {
                out.put_pixel((x + dx) as i64, y as i64, c.pixel(x, y));
            }
        }
    }
    let s = &orn.summary;
    out.text(
        10,
        h as i64 + 8,
        &format!(
            "bare shell: max displacement {:.3e} m",
            s.max_displacement_bare
        ),
        INK,
        2,
    );
    out.text(
        w as i64 + 10,
        h as i64 + 8,
        &format!(
            "with carbon ribs: {:.3e} m ({:.1}x less)",
            s.max_displacement_ornamented, s.displacement_reduction
        ),
        INK,
        2,
    );
    Ok(out.to_png_bytes())
}
