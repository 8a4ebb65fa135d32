//! The trails in 3D: the field's isosurface at the network analysis threshold, polygonised by
//! surface nets ([`crate::geom::surface_nets`]), drawn shaded by the rasteriser as
//! `trails.png` and written as `trails_iso.ply` (binary, metres, Z up) for Blender and Rhino.
//!
//! The surface encloses every voxel centre whose attractant is above the threshold the
//! network analysis cut its mask at; the field is padded with one layer of zero attractant, so
//! trails that reach the field's faces close there and the surface is always closed. The
//! picture is an isometric view of the field's box (drawn in grey) with the surface coloured by
//! height (viridis, bottom to top of the field) under two-sided Lambert shading, and the cues
//! as red discs.

use crate::field::VoxelField;
use crate::geom::{Inside, ScalarGrid, surface_nets};
use crate::mesh::PolyMesh;
use crate::render::{Camera, Canvas, Colormap, Shading, View};
use glam::{DVec3, Vec3};

/// Picture settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrailsPicture {
    /// Image width (pixels, default 1000).
    pub width: u32,
    /// Image height (pixels, default 800).
    pub height: u32,
    /// Viewing direction (default [`View::Iso`]).
    pub view: View,
}

impl Default for TrailsPicture {
    fn default() -> Self {
        Self {
            width: 1000,
            height: 800,
            view: View::Iso,
        }
    }
}

/// Background of the picture.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// The closed surface around the voxel centres of `field` above `threshold` (metres,
/// counter-clockwise outside); empty when `threshold` is not positive (nothing was cut).
pub fn trails_surface(field: &VoxelField, threshold: f32) -> PolyMesh {
    if threshold.is_nan() || threshold <= 0.0 {
        return PolyMesh::default();
    }
    let h = f64::from(field.voxel_size());
    let origin = field.origin().as_dvec3() + DVec3::splat(0.5 * h);
    let Ok(grid) = ScalarGrid::with_padding(origin, h, field.dims(), field.values(), 0.0) else {
        // a field from the engine always has voxels and a positive voxel size
        return PolyMesh::default();
    };
    let s = surface_nets(&grid, threshold, Inside::Above);
    PolyMesh {
        positions: s.positions,
        triangles: s.triangles,
        quads: Vec::new(),
    }
}

/// The picture of `surface` inside the box of `field`, with `cues` (world metres) marked.
pub fn trails_canvas(
    surface: &PolyMesh,
    field: &VoxelField,
    cues: &[Vec3],
    pic: &TrailsPicture,
) -> Canvas {
    let lo = field.origin();
    let extent = Vec3::from_array(field.dims().map(|n| n as f32)) * field.voxel_size();
    let hi = lo + extent;
    let cam = Camera::fit(lo, hi, pic.view, pic.width, pic.height);
    let mut canvas = Canvas::new(pic.width, pic.height, BACKGROUND).with_shading(Shading::LAMBERT);
    let height = extent.z.max(f32::MIN_POSITIVE);
    for t in &surface.triangles {
        let v = t.map(|i| surface.positions[i as usize].as_vec3());
        let z = (v[0].z + v[1].z + v[2].z) / 3.0;
        let colour = Colormap::Viridis.rgb(((z - lo.z) / height).clamp(0.0, 1.0));
        canvas.triangle(&cam, v, colour);
    }
    let corner = |c: usize| {
        Vec3::new(
            if c & 1 == 0 { lo.x } else { hi.x },
            if c & 2 == 0 { lo.y } else { hi.y },
            if c & 4 == 0 { lo.z } else { hi.z },
        )
    };
    for a in 0..8usize {
        for bit in [1usize, 2, 4] {
            if a & bit == 0 {
                canvas.line(&cam, corner(a), corner(a | bit), [150, 150, 150], 1.0);
            }
        }
    }
    for &c in cues {
        canvas.disc(&cam, c, 5.0, [220, 30, 30]);
    }
    let title = if surface.triangles.is_empty() {
        "trails: no attractant above the network threshold".to_string()
    } else {
        "trails: attractant above the network threshold, by height".to_string()
    };
    canvas.text(8, 8, &title, [0, 0, 0], 2);
    canvas
}
