//! The entry point: a converged field in, a [`NetworkReport`] out.

use glam::DVec3;

use super::graph::SkeletonGraph;
use super::grid::Grid;
use super::mask::{fill_cavities, keep_components};
use super::mst::minimum_spanning_tree_length;
use super::prune::{VoxelCue, clean};
use super::report::measure;
use super::scale::NetworkScale;
use super::steiner::steiner_minimal_tree_length;
use super::thinning::thin_anchored;
use super::threshold::{binary_mask, reference_level};
use super::{CueSite, NetworkError, NetworkParams, NetworkReport};

/// Analyse the trail network of a converged field.
///
/// `field` is dense with dims `[nx, ny, nz]`, x fastest (`index = x + nx * (y + ny * z)`);
/// voxel `(i, j, k)` has its centre at `origin + (i + 0.5, j + 0.5, k + 0.5) * voxel_size`
/// (metres). `cues` are world-space centres and radii (metres). Every input is checked before
/// any work starts. What it does:
///
/// 1. Threshold at `threshold_fraction` x the `percentile`-th percentile of the field away
///    from the cues; fill cavities; keep the components `params.keep` selects.
/// 2. Thin to a curve skeleton (Lee, Kashyap & Chu 1994).
/// 3. Measure the tube radius (mask volume over skeleton length) and derive the omitted
///    thresholds from it and the cue spacing ([`NetworkParams::thresholds`]). Build the
///    skeleton graph; join terminals to the cues they reach; merge close junctions; prune
///    spurs; dissolve degree-2 nodes.
/// 4. Measure branch lengths along Douglas-Peucker polylines, junction angles, cue
///    connectivity, and the Steiner and spanning tree lengths of the cue centres.
pub fn analyse(
    field: &[f32],
    dims: [usize; 3],
    origin: DVec3,
    voxel_size: f64,
    cues: &[CueSite],
    params: &NetworkParams,
) -> Result<NetworkReport, NetworkError> {
    validate(field, dims, origin, voxel_size, cues, params)?;
    let grid = Grid {
        dims,
        origin,
        voxel_size,
    };
    let voxel_cues: Vec<VoxelCue> = cues
        .iter()
        .map(|c| VoxelCue {
            centre: grid.to_voxel(c.centre),
            radius: c.radius / voxel_size,
        })
        .collect();
    let excluded: Vec<(DVec3, f64)> = voxel_cues.iter().map(|c| (c.centre, c.radius)).collect();
    let level = reference_level(
        field,
        &grid,
        &excluded,
        params.cue_exclusion,
        params.percentile,
    )
    .unwrap_or(0.0);
    let threshold = (level as f64 * params.threshold_fraction) as f32;
    let mut mask = binary_mask(field, threshold);
    if params.fill_holes {
        fill_cavities(&mut mask, &grid);
    }
    let reach: Vec<(DVec3, f64)> = voxel_cues
        .iter()
        .map(|c| (c.centre, c.radius + params.cue_tolerance))
        .collect();
    keep_components(&mut mask, &grid, &reach, params.keep);
    let foreground = mask.iter().filter(|m| **m).count();
    let anchors = cue_anchors(&mask, &grid, &reach);
    let sweeps = thin_anchored(&mut mask, dims, &anchors);
    let mut graph = SkeletonGraph::from_skeleton(&mask, &grid);
    tracing::debug!(
        threshold,
        foreground,
        sweeps,
        nodes = graph.nodes.len(),
        branches = graph.branches.len(),
        "network skeleton"
    );
    let skeleton = mask.iter().filter(|m| **m).count();
    let voxel_centres: Vec<DVec3> = voxel_cues.iter().map(|c| c.centre).collect();
    let scale = NetworkScale::new(foreground, skeleton, &voxel_centres);
    let thresholds = params.thresholds(&scale);
    tracing::debug!(
        tube_radius = scale.tube_radius,
        spur_length = thresholds.spur_length,
        junction_merge_distance = thresholds.junction_merge_distance,
        angle_window = ?thresholds.angle_window,
        "network thresholds"
    );
    clean(&mut graph, &voxel_cues, params, &thresholds);
    let m = measure(
        &graph,
        &grid,
        &voxel_cues,
        params.cue_tolerance,
        params.measure(),
        thresholds.angle_window,
    );
    let centres: Vec<DVec3> = cues.iter().map(|c| c.centre).collect();
    let (steiner_length, mst_length) = if centres.len() >= 2 {
        (
            Some(steiner_minimal_tree_length(&centres)),
            Some(minimum_spanning_tree_length(&centres)),
        )
    } else {
        (None, None)
    };
    Ok(NetworkReport {
        length: m.length,
        junctions: m.junction_angles_deg.len(),
        junction_angles_deg: m.junction_angles_deg,
        cues_connected: m.cues_connected,
        steiner_length,
        mst_length,
        graph: m.graph,
        threshold,
        scale,
        thresholds,
    })
}

/// Per cue, the mask voxel nearest its centre within `reach` (centre, radius in voxels; the
/// lowest index on a tie), kept through thinning. A trail that runs into a cue or passes it a
/// voxel or two off, within the thresholded tube, then has a skeleton branch that reaches the
/// cue: without the anchor, thinning of a tube whose end or side bulges toward the cue leaves
/// no branch there, or one that stops short and is pruned as a spur.
fn cue_anchors(mask: &[bool], grid: &Grid, reach: &[(DVec3, f64)]) -> Vec<usize> {
    reach
        .iter()
        .filter_map(|&(centre, r)| {
            grid.voxels_within(centre, r)
                .into_iter()
                .filter(|&i| mask[i])
                .map(|i| (Grid::centre(grid.coords(i)).distance(centre), i))
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                .map(|(_, i)| i)
        })
        .collect()
}

/// Check the grid, the field values, the cues and the parameters.
fn validate(
    field: &[f32],
    dims: [usize; 3],
    origin: DVec3,
    voxel_size: f64,
    cues: &[CueSite],
    params: &NetworkParams,
) -> Result<(), NetworkError> {
    params.validate()?;
    if dims.contains(&0) {
        return Err(NetworkError::EmptyGrid(dims));
    }
    let expected = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .unwrap_or(usize::MAX);
    if field.len() != expected {
        return Err(NetworkError::FieldSize {
            dims,
            expected,
            got: field.len(),
        });
    }
    if !(voxel_size.is_finite() && voxel_size > 0.0) {
        return Err(NetworkError::Geometry {
            field: "voxel_size",
            value: voxel_size.to_string(),
            expected: "a finite length > 0 (metres)",
        });
    }
    if !origin.is_finite() {
        return Err(NetworkError::Geometry {
            field: "origin",
            value: format!("{origin}"),
            expected: "a finite point (metres)",
        });
    }
    if let Some(i) = field.iter().position(|v| !v.is_finite()) {
        let (x, y, z) = (
            i % dims[0],
            (i / dims[0]) % dims[1],
            i / (dims[0] * dims[1]),
        );
        return Err(NetworkError::NonFinite {
            x,
            y,
            z,
            value: field[i],
        });
    }
    for (index, cue) in cues.iter().enumerate() {
        if !cue.centre.is_finite() {
            return Err(NetworkError::Cue {
                index,
                field: "centre",
                value: format!("{}", cue.centre),
                expected: "a finite point (metres)",
            });
        }
        if !(cue.radius.is_finite() && cue.radius >= 0.0) {
            return Err(NetworkError::Cue {
                index,
                field: "radius",
                value: cue.radius.to_string(),
                expected: "a finite radius >= 0 (metres)",
            });
        }
    }
    Ok(())
}
