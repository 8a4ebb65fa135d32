//! The field's output: `field.vti` (VTK ImageData, the attractant per voxel), streamed to its
//! file.

use super::VoxelField;
use crate::sim::outputs::{OutputError, WriteFn};
use bevy_ecs::prelude::*;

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
