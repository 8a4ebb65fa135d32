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

#[cfg(test)]
mod tests {
    use super::super::grid::{Grid, OFFSETS26};
    use super::super::mask::label_components;
    use super::*;
    use glam::DVec3;

    fn degrees(mask: &[bool], g: &Grid) -> Vec<usize> {
        (0..mask.len())
            .filter(|&i| mask[i])
            .map(|i| {
                OFFSETS26
                    .iter()
                    .filter(|&&o| g.neighbour(g.coords(i), o).is_some_and(|j| mask[j]))
                    .count()
            })
            .collect()
    }

    #[test]
    fn a_thick_ring_thins_to_a_closed_curve() {
        // Torus: major radius 9, minor radius 2.6 voxels; it has one tunnel, which a
        // topology-preserving thinning must keep as a closed one-voxel curve.
        let g = Grid {
            dims: [28, 28, 12],
            origin: DVec3::ZERO,
            voxel_size: 1.0,
        };
        let c = DVec3::new(14.0, 14.0, 6.0);
        let mut mask: Vec<bool> = (0..g.len())
            .map(|i| {
                let p = Grid::centre(g.coords(i)) - c;
                let ring = (p.x.hypot(p.y) - 9.0).hypot(p.z);
                ring < 2.6
            })
            .collect();
        let before = mask.iter().filter(|m| **m).count();
        thin(&mut mask, g.dims);
        let after = mask.iter().filter(|m| **m).count();
        assert!(after < before / 10, "{after} of {before} voxels left");
        let (_, sizes) = label_components(&mask, &g);
        assert_eq!(sizes.len(), 2, "one component");
        let deg = degrees(&mask, &g);
        assert!(deg.iter().all(|&d| d == 2), "a closed curve: {deg:?}");
        // Its length is about the ring's circumference (2 pi 9 = 56.5).
        assert!((45..=70).contains(&after), "{after}");
    }

    #[test]
    fn an_anchor_off_the_axis_stays_on_the_skeleton() {
        let g = Grid {
            dims: [30, 11, 11],
            origin: DVec3::ZERO,
            voxel_size: 1.0,
        };
        let mut mask: Vec<bool> = (0..g.len())
            .map(|i| {
                let p = Grid::centre(g.coords(i));
                (3.0..27.0).contains(&p.x) && (p.y - 5.5).hypot(p.z - 5.5) < 3.2
            })
            .collect();
        let anchor = g.index(14, 5, 8);
        assert!(mask[anchor]);
        thin_anchored(&mut mask, g.dims, &[anchor]);
        assert!(mask[anchor]);
        let (_, sizes) = label_components(&mask, &g);
        assert_eq!(sizes.len(), 2, "one component");
        let deg = degrees(&mask, &g);
        assert_eq!(deg.iter().filter(|&&d| d == 1).count(), 3, "{deg:?}");
    }

    #[test]
    fn a_thick_bar_thins_to_a_centred_line_and_is_deterministic() {
        let g = Grid {
            dims: [30, 11, 11],
            origin: DVec3::ZERO,
            voxel_size: 1.0,
        };
        let make = || -> Vec<bool> {
            (0..g.len())
                .map(|i| {
                    let p = Grid::centre(g.coords(i));
                    (3.0..27.0).contains(&p.x) && (p.y - 5.5).hypot(p.z - 5.5) < 3.2
                })
                .collect()
        };
        let mut a = make();
        thin(&mut a, g.dims);
        let mut b = make();
        thin(&mut b, g.dims);
        assert_eq!(a, b);
        let deg = degrees(&a, &g);
        assert_eq!(
            deg.iter().filter(|&&d| d == 1).count(),
            2,
            "two ends: {deg:?}"
        );
        assert!(deg.iter().all(|&d| d <= 2));
        for i in (0..a.len()).filter(|&i| a[i]) {
            let p = Grid::centre(g.coords(i));
            assert!((p.y - 5.5).hypot(p.z - 5.5) <= 1.5, "off-axis voxel at {p}");
        }
        let (_, sizes) = label_components(&a, &g);
        assert_eq!(sizes.len(), 2);
    }
}
