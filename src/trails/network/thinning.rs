//! 3D thinning of a binary mask to a one-voxel-wide curve skeleton.
//!
//! The algorithm is Lee, Kashyap & Chu (1994), "Building skeleton models via 3-D medial
//! surface/axis thinning algorithms" (CVGIP: Graphical Models and Image Processing 56), the
//! method behind ITK's `BinaryThinningImageFilter3D` and scikit-image's `skeletonize` in 3D:
//! six directional sub-iterations (+x, -x, +y, -y, +z, -z); in each, every border voxel in that
//! direction that is neither an end point (exactly one 26-neighbour) nor non-simple becomes a
//! candidate, and the candidates are then re-checked and deleted one by one in index order.
//! Repeat until a full sweep deletes nothing.
//!
//! Lee et al. test simplicity with an Euler-characteristic table plus an octree labelling; we
//! use the equivalent characterisation by topological numbers (Bertrand & Malandain 1994, see
//! [`simple_point`](super::simple_point)). The sequential re-check also keeps voxels that became
//! end points during the sub-iteration (a guard against shortening a line from its end).
//! Deterministic: scan and deletion order are the voxel index order.

use super::simple_point::{CENTRE, FACE_BITS, is_simple, neighbour_count};

/// Thin `mask` (dims `[nx, ny, nz]`, x fastest) in place to its curve skeleton; voxels outside
/// the grid count as background. Returns the number of full sweeps done.
pub fn thin(mask: &mut [bool], dims: [usize; 3]) -> usize {
    thin_anchored(mask, dims, &[])
}

/// [`thin`] with anchor voxels (indices into `mask`) that are never deleted: the skeleton
/// keeps them and, since thinning preserves connectivity, a path from each anchor to the rest
/// of its component. Anchors outside the mask are ignored. Constrained thinning with fixed
/// points is the usual way to make a skeleton reach given sites (Lee, Kashyap & Chu 1994 keep
/// end points the same way).
pub fn thin_anchored(mask: &mut [bool], dims: [usize; 3], anchors: &[usize]) -> usize {
    let padded_dims = [dims[0] + 2, dims[1] + 2, dims[2] + 2];
    let (px, pxy) = (padded_dims[0], padded_dims[0] * padded_dims[1]);
    let mut img = vec![0u8; padded_dims[0] * padded_dims[1] * padded_dims[2]];
    let to_padded = |i: usize| {
        let (x, y, z) = (
            i % dims[0],
            (i / dims[0]) % dims[1],
            i / (dims[0] * dims[1]),
        );
        (x + 1) + px * ((y + 1) + padded_dims[1] * (z + 1))
    };
    let mut active: Vec<usize> = Vec::new();
    for (i, &m) in mask.iter().enumerate() {
        if m {
            let p = to_padded(i);
            img[p] = 1;
            active.push(p);
        }
    }
    let mut anchored = vec![false; img.len()];
    for &a in anchors.iter().filter(|&&a| a < mask.len() && mask[a]) {
        anchored[to_padded(a)] = true;
    }
    // Index offsets of the 27 neighbourhood bits in the padded image.
    let mut offsets = [0isize; 27];
    for (n, o) in offsets.iter_mut().enumerate() {
        let (dx, dy, dz) = (
            (n % 3) as isize - 1,
            ((n / 3) % 3) as isize - 1,
            (n / 9) as isize - 1,
        );
        *o = dx + px as isize * dy + pxy as isize * dz;
    }
    let gather = |img: &[u8], p: usize| -> u32 {
        let mut nb = 0u32;
        for (n, &o) in offsets.iter().enumerate() {
            nb |= (img[(p as isize + o) as usize] as u32) << n;
        }
        nb
    };
    let mut sweeps = 0;
    let mut candidates = Vec::new();
    loop {
        sweeps += 1;
        let mut changed = false;
        for face in FACE_BITS {
            candidates.clear();
            for &p in &active {
                if img[p] == 0 || anchored[p] {
                    continue;
                }
                let nb = gather(&img, p);
                if (nb >> face) & 1 == 1 || neighbour_count(nb) <= 1 || !is_simple(nb) {
                    continue;
                }
                candidates.push(p);
            }
            for &p in &candidates {
                let nb = gather(&img, p);
                if neighbour_count(nb) > 1 && is_simple(nb) {
                    img[p] = 0;
                    changed = true;
                }
            }
        }
        active.retain(|&p| img[p] == 1);
        if !changed {
            break;
        }
    }
    debug_assert!(active.iter().all(|&p| (gather(&img, p) >> CENTRE) & 1 == 1));
    for (i, m) in mask.iter_mut().enumerate() {
        *m = img[to_padded(i)] == 1;
    }
    sweeps
}
