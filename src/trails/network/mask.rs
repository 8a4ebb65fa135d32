//! Clean-up of the binary mask before thinning: cavity filling and component selection.

use glam::DVec3;

use super::KeepComponents;
use super::grid::{Grid, OFFSETS26};

const FACES: [[i64; 3]; 6] = [
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
];

/// Fill enclosed cavities: background voxels not 6-connected to the grid border become
/// foreground (3D hole filling by flood fill from the border, the (26, 6) pairing of digital
/// topology, Kong & Rosenfeld 1989).
pub fn fill_cavities(mask: &mut [bool], grid: &Grid) {
    let [nx, ny, nz] = grid.dims;
    let mut outside = vec![false; mask.len()];
    let mut stack = Vec::new();
    for i in 0..mask.len() {
        let [x, y, z] = grid.coords(i);
        let border = x == 0 || y == 0 || z == 0 || x + 1 == nx || y + 1 == ny || z + 1 == nz;
        if border && !mask[i] {
            outside[i] = true;
            stack.push(i);
        }
    }
    while let Some(i) = stack.pop() {
        let c = grid.coords(i);
        for off in FACES {
            if let Some(j) = grid.neighbour(c, off)
                && !mask[j]
                && !outside[j]
            {
                outside[j] = true;
                stack.push(j);
            }
        }
    }
    for (m, o) in mask.iter_mut().zip(&outside) {
        *m = *m || !*o;
    }
}

/// 26-connected component labels of the mask (0 = background, labels from 1 in index order of
/// each component's first voxel) and the voxel count of each label.
pub fn label_components(mask: &[bool], grid: &Grid) -> (Vec<u32>, Vec<usize>) {
    let mut labels = vec![0u32; mask.len()];
    let mut sizes = vec![0usize];
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || labels[start] != 0 {
            continue;
        }
        let label = sizes.len() as u32;
        sizes.push(0);
        labels[start] = label;
        stack.push(start);
        while let Some(i) = stack.pop() {
            sizes[label as usize] += 1;
            let c = grid.coords(i);
            for off in OFFSETS26 {
                if let Some(j) = grid.neighbour(c, off)
                    && mask[j]
                    && labels[j] == 0
                {
                    labels[j] = label;
                    stack.push(j);
                }
            }
        }
    }
    (labels, sizes)
}

/// Clear the components the rule does not keep. `cues` are `(centre, reach)` in voxel
/// coordinates: a component is a cue component when one of its voxel centres lies within
/// `reach` of a cue centre.
pub fn keep_components(
    mask: &mut [bool],
    grid: &Grid,
    cues: &[(DVec3, f64)],
    rule: KeepComponents,
) {
    let (labels, sizes) = label_components(mask, grid);
    let mut keep = vec![false; sizes.len()];
    match rule {
        KeepComponents::All => return,
        KeepComponents::CueComponents if cues.is_empty() => return,
        KeepComponents::CueComponents => {
            for &(centre, reach) in cues {
                for i in grid.voxels_within(centre, reach) {
                    keep[labels[i] as usize] = true;
                }
            }
        }
        KeepComponents::Largest => {
            let largest = (1..sizes.len()).fold(None::<usize>, |best, l| match best {
                Some(b) if sizes[b] >= sizes[l] => Some(b),
                _ => Some(l),
            });
            if let Some(l) = largest {
                keep[l] = true;
            }
        }
    }
    keep[0] = false;
    for (m, l) in mask.iter_mut().zip(&labels) {
        *m = *m && keep[*l as usize];
    }
}
