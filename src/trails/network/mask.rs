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
pub(crate) fn fill_cavities(mask: &mut [bool], grid: &Grid) {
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
pub(crate) fn label_components(mask: &[bool], grid: &Grid) -> (Vec<u32>, Vec<usize>) {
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
pub(crate) fn keep_components(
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

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> Grid {
        Grid {
            dims: [n, n, n],
            origin: DVec3::ZERO,
            voxel_size: 1.0,
        }
    }

    #[test]
    fn a_hollow_ball_is_filled_and_an_open_cup_is_not() {
        let g = grid(15);
        let c = DVec3::splat(7.5);
        let shell = |i: usize| {
            let d = Grid::centre(g.coords(i)).distance(c);
            (4.0..6.0).contains(&d)
        };
        let mut mask: Vec<bool> = (0..g.len()).map(shell).collect();
        fill_cavities(&mut mask, &g);
        assert!(mask[g.index(7, 7, 7)], "the cavity is filled");
        // Open the top: the inside now reaches the border and stays background.
        let mut cup: Vec<bool> = (0..g.len())
            .map(|i| shell(i) && g.coords(i)[2] < 10)
            .collect();
        fill_cavities(&mut cup, &g);
        assert!(!cup[g.index(7, 7, 7)]);
    }

    #[test]
    fn components_are_kept_by_rule() {
        let g = grid(12);
        let mut mask = vec![false; g.len()];
        for x in 1..4 {
            mask[g.index(x, 1, 1)] = true; // 3 voxels near the origin
        }
        for x in 5..11 {
            mask[g.index(x, 8, 8)] = true; // 6 voxels far away
        }
        let mut largest = mask.clone();
        keep_components(&mut largest, &g, &[], KeepComponents::Largest);
        assert_eq!(largest.iter().filter(|m| **m).count(), 6);
        let mut near_cue = mask.clone();
        let cue = (DVec3::new(1.5, 1.5, 1.5), 1.0);
        keep_components(&mut near_cue, &g, &[cue], KeepComponents::CueComponents);
        assert_eq!(near_cue.iter().filter(|m| **m).count(), 3);
        let (_, sizes) = label_components(&mask, &g);
        assert_eq!(sizes, vec![0, 3, 6]);
    }
}
