//! The field's outputs: `field.vti` (VTK ImageData, the attractant per voxel), streamed to its
//! file, and the `field` summary section.

use super::VoxelField;
use crate::sim::outputs::{OutputError, WriteFn};
use bevy_ecs::prelude::*;
use serde_json::{Value, json};

/// `field.vti` when the scene has a field; refuses a field with non-finite values.
pub fn field_vti(world: &World) -> Result<Option<WriteFn<'_>>, OutputError> {
    let Some(field) = world.get_resource::<VoxelField>() else {
        return Ok(None);
    };
    if field.values().iter().any(|v| !v.is_finite()) {
        return Err(OutputError::invalid(
            "field.vti",
            "the field holds non-finite values",
        ));
    }
    Ok(Some(Box::new(move |w| {
        crate::io::vti::write_vti(
            w,
            "attractant",
            field.dims(),
            field.voxel_size(),
            field.origin().to_array(),
            field.values(),
        )
    })))
}

/// The `field` summary section: the grid (voxels per axis, voxel edge `voxel_size_m` and
/// `origin_m` in metres, boundary) and the final attractant over all voxels (`min`, `max`,
/// `mean`, `total`; field units, the deposit's).
pub fn field_section(world: &World) -> Option<Value> {
    let f = world.get_resource::<VoxelField>()?;
    let v = f.values();
    let (min, max) = v
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(*x), hi.max(*x))
        });
    let total = f.total();
    Some(json!({
        "dims": f.dims(),
        "voxel_size_m": shortest(f.voxel_size()),
        "origin_m": f.origin().to_array().map(shortest),
        "boundary": format!("{:?}", f.boundary()),
        "min": shortest(min),
        "max": shortest(max),
        "mean": total / v.len().max(1) as f64,
        "total": total,
    }))
}

/// `x` as the f64 of its shortest decimal form (0.05f32 is 0.05, not 0.05000000074505806).
fn shortest(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}
