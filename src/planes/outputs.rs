//! The planes stage's outputs: `planes.ply` (oriented point cloud), `planes.png`, and the
//! `planes` summary section ([`super::planes_section`]).

use super::PointCloud;
use crate::io::ply::{PlyFormat, encode_point_cloud};
use crate::sim::outputs::{Files, OutputError};
use bevy_ecs::prelude::*;

/// `planes.ply`: the oriented point cloud (binary PLY, x y z nx ny nz).
pub fn planes_ply(world: &World) -> Result<Option<Files>, OutputError> {
    let Some(cloud) = world.get_resource::<PointCloud>() else {
        return Ok(None);
    };
    let points: Vec<_> = cloud.points.iter().map(|p| p.as_dvec3()).collect();
    let normals: Vec<_> = cloud.normals.iter().map(|n| n.as_dvec3()).collect();
    let mut bytes = Vec::new();
    encode_point_cloud(&mut bytes, &points, &normals, PlyFormat::Binary)
        .map_err(|e| OutputError::encode("planes.ply", e))?;
    Ok(Some(vec![("planes.ply".into(), bytes)]))
}

/// `planes.png`: the planes as squares (see [`super::planes_png`]).
pub fn planes_picture(world: &World) -> Result<Option<Files>, OutputError> {
    Ok(super::planes_png(world).map(|png| vec![("planes.png".into(), png)]))
}
