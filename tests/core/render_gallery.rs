//! End-to-end pictures through the public render API: a shaded mesh with lines, discs and
//! oriented squares, a line plot, and a heat map of a maximum-intensity projection.
//!
//! Set `DEEP_TRAILS_RENDER_OUT=/some/dir` to keep the PNGs for a visual check.

use std::f32::consts::TAU;
use std::path::PathBuf;

use deep_trails::render::{
    Camera, Canvas, Colormap, Heatmap, LinePlot, Marker, Scale, Shading, View,
    max_intensity_projection,
};
use glam::Vec3;

fn out_dir() -> (Option<tempfile::TempDir>, PathBuf) {
    match std::env::var_os("DEEP_TRAILS_RENDER_OUT") {
        Some(d) => (None, PathBuf::from(d)),
        None => {
            let t = tempfile::tempdir().unwrap();
            let p = t.path().to_path_buf();
            (Some(t), p)
        }
    }
}

/// Torus quads (major radius 2, minor 0.7) around Z.
fn torus(nu: usize, nv: usize) -> Vec<[Vec3; 4]> {
    let p = |i: usize, j: usize| {
        let (u, v) = (TAU * i as f32 / nu as f32, TAU * j as f32 / nv as f32);
        let r = 2.0 + 0.7 * v.cos();
        Vec3::new(r * u.cos(), r * u.sin(), 0.7 * v.sin())
    };
    let mut q = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            q.push([p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    q
}

fn scene(view: View) -> Canvas {
    let (min, max) = (Vec3::new(-2.7, -2.7, -0.7), Vec3::new(2.7, 2.7, 1.5));
    let cam = Camera::fit(min, max, view, 640, 480);
    let mut c = Canvas::new(640, 480, [250, 250, 250]).with_shading(Shading::LAMBERT);
    for (k, q) in torus(48, 24).iter().enumerate() {
        let t = (k % 24) as f32 / 23.0;
        c.quad(&cam, *q, Colormap::Viridis.rgb(t));
    }
    // A helix of line segments around the tube and discs at its vertices.
    let helix: Vec<Vec3> = (0..=200)
        .map(|i| {
            let u = TAU * i as f32 / 200.0;
            let v = 8.0 * u;
            let r = 2.0 + 0.75 * v.cos();
            Vec3::new(r * u.cos(), r * u.sin(), 0.75 * v.sin())
        })
        .collect();
    c.polyline(&cam, &helix, [220, 40, 40], 2.0);
    for p in helix.iter().step_by(20) {
        c.disc(&cam, *p, 4.0, [20, 20, 20]);
    }
    // Oriented squares floating above the torus, normals tilted outwards.
    for k in 0..12 {
        let a = TAU * k as f32 / 12.0;
        let centre = Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 1.3);
        let normal = Vec3::new(a.cos(), a.sin(), 2.0);
        c.oriented_square(&cam, centre, normal, 0.25, [250, 160, 30]);
    }
    c.text(8, 8, &format!("torus {view:?}"), [0, 0, 0], 2);
    c.marker_2d(600.0, 30.0, Marker::Circle, 8.0, [0, 0, 200]);
    c.colorbar(600, 80, 14, 200, Colormap::Viridis, 0.0, 1.0, "v");
    c
}

#[test]
fn mesh_scene_is_deterministic_and_depth_correct() {
    let (_keep, dir) = out_dir();
    for view in [View::Iso, View::Top, View::Front, View::Side] {
        let a = scene(view);
        let b = scene(view);
        assert_eq!(
            a.to_png_bytes(),
            b.to_png_bytes(),
            "{view:?} not deterministic"
        );
        a.save_png(&dir.join(format!("torus_{view:?}.png")))
            .unwrap();
    }
    // Top view: the torus hole at the image centre shows the background, the tube at radius 2
    // does not.
    let top = scene(View::Top);
    assert_eq!(top.pixel(320, 240), [250, 250, 250]);
    let cam = Camera::fit(
        Vec3::new(-2.7, -2.7, -0.7),
        Vec3::new(2.7, 2.7, 1.5),
        View::Top,
        640,
        480,
    );
    // A point on the tube top at 195 degrees, clear of the helix and the squares.
    let a = 195f32.to_radians();
    let tube_top = Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 0.7);
    let (x, y, d_top) = cam.project(tube_top);
    assert_ne!(top.pixel(x as u32, y as u32), [250, 250, 250]);
    // The depth there is the tube top (z = 0.7, faceting sag < 0.01), not its bottom.
    assert!((top.depth_at(x as u32, y as u32) - d_top).abs() < 0.05);
}

#[test]
fn plot_of_a_damped_oscillation() {
    let (_keep, dir) = out_dir();
    let t: Vec<f64> = (0..=400).map(|i| i as f64 * 0.005).collect();
    let u: Vec<(f64, f64)> = t
        .iter()
        .map(|&t| (t, -12.0 * (1.0 - (-2.0 * t).exp() * (15.0 * t).cos())))
        .collect();
    let e: Vec<(f64, f64)> = t.iter().map(|&t| (t, -6.0 * (-4.0 * t).exp())).collect();
    let plot = LinePlot::new("Tip displacement")
        .x_label("time [s]")
        .y_label("displacement [mm]")
        .series("u_z node 41", u)
        .series("envelope", e);
    let path = dir.join("plot_displacement.png");
    plot.save_png(&path).unwrap();
    let back = Canvas::read_png(&path).unwrap();
    assert_eq!((back.width(), back.height()), (800, 500));
    assert_eq!(back.as_rgb(), plot.render().as_rgb());
}

#[test]
fn heatmap_of_projected_blobs() {
    let (_keep, dir) = out_dir();
    let dims = [64usize, 48, 32];
    let blobs = [
        (Vec3::new(16.0, 12.0, 8.0), 3.0),
        (Vec3::new(44.0, 30.0, 20.0), 5.0),
    ];
    let mut vol = vec![0.0f32; dims.iter().product()];
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let p = Vec3::new(x as f32, y as f32, z as f32);
                vol[x + dims[0] * (y + dims[1] * z)] = blobs
                    .iter()
                    .map(|(c, s)| (-(p - *c).length_squared() / (2.0 * s * s)).exp())
                    .sum::<f32>()
                    + 1e-3;
            }
        }
    }
    for axis in 0..3 {
        let (img, w, h) = max_intensity_projection(&vol, dims, axis).unwrap();
        // Cue markers at the blob centres, mapped into this projection (module orientation
        // table): axis 0 -> (y, nz-1-z), 1 -> (x, nz-1-z), 2 -> (x, ny-1-y).
        let markers: Vec<(f32, f32)> = blobs
            .iter()
            .map(|(c, _)| match axis {
                0 => (c.y + 0.5, dims[2] as f32 - 1.0 - c.z + 0.5),
                1 => (c.x + 0.5, dims[2] as f32 - 1.0 - c.z + 0.5),
                _ => (c.x + 0.5, dims[1] as f32 - 1.0 - c.y + 0.5),
            })
            .collect();
        for &(mx, my) in &markers {
            // The projection peaks (~1) exactly at each blob centre.
            let v = img[mx as usize + w * my as usize];
            assert!(v > 0.99, "axis {axis}: {v} at marker");
        }
        let hm = Heatmap::new(&img, w, h)
            .unwrap()
            .colormap(Colormap::Inferno)
            .scale(if axis == 2 { Scale::Log } else { Scale::Linear })
            .markers(&markers)
            .title(&format!("MIP along {}", ["X", "Y", "Z"][axis]))
            .label("deposit");
        hm.save_png(&dir.join(format!("mip_axis{axis}.png")))
            .unwrap();
    }
}
