//! The cell grid of sheet remeshing: which cells of an even grid the shell covers (closing,
//! corner joins, the largest piece, gap filling), and the quads and nodes over those cells.

use std::collections::VecDeque;

/// A boolean cell grid, row-major (`i` along the first axis).
/// What [`Cells::tidy`] changed, in cells (and pieces).
pub(super) struct Tidied {
    pub gap_cells: usize,
    pub pinch_cells: usize,
    pub dropped_cells: usize,
    pub dropped_pieces: usize,
}

pub struct Cells {
    /// Cells along the first axis.
    pub nu: usize,
    /// Cells along the second axis.
    pub nv: usize,
    /// Whether each cell is part of the shell.
    pub on: Vec<bool>,
}

impl Cells {
    pub(super) fn at(&self, i: isize, j: isize) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.nu
            && (j as usize) < self.nv
            && self.on[j as usize * self.nu + i as usize]
    }

    pub fn count(&self) -> usize {
        self.on.iter().filter(|c| **c).count()
    }

    /// One pass of dilation (`grow`) or erosion by the 3x3 square.
    pub fn morph(&mut self, grow: bool) {
        let mut next = self.on.clone();
        for j in 0..self.nv as isize {
            for i in 0..self.nu as isize {
                let mut any = false;
                let mut all = true;
                for dj in -1..=1 {
                    for di in -1..=1 {
                        let c = self.at(i + di, j + dj);
                        any |= c;
                        all &= c;
                    }
                }
                next[j as usize * self.nu + i as usize] = if grow { any } else { all };
            }
        }
        self.on = next;
    }

    /// Edge-connected pieces of the cells that are `on == value`: a label per cell (usize::MAX
    /// for the others) and the size of each piece, labelled in row-major order of first cell.
    pub fn pieces(&self, value: bool) -> (Vec<usize>, Vec<usize>) {
        let mut label = vec![usize::MAX; self.on.len()];
        let mut sizes = Vec::new();
        let mut queue = VecDeque::new();
        for start in 0..self.on.len() {
            if self.on[start] != value || label[start] != usize::MAX {
                continue;
            }
            let l = sizes.len();
            let mut size = 0;
            label[start] = l;
            queue.push_back(start);
            while let Some(c) = queue.pop_front() {
                size += 1;
                let (i, j) = ((c % self.nu) as isize, (c / self.nu) as isize);
                for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                    let (a, b) = (i + di, j + dj);
                    if a < 0 || b < 0 || a as usize >= self.nu || b as usize >= self.nv {
                        continue;
                    }
                    let n = b as usize * self.nu + a as usize;
                    if self.on[n] == value && label[n] == usize::MAX {
                        label[n] = l;
                        queue.push_back(n);
                    }
                }
            }
            sizes.push(size);
        }
        (label, sizes)
    }

    /// Turn on every off cell not edge-connected to the grid's rim; returns the cells added.
    pub fn fill_gaps(&mut self) -> usize {
        let (label, _) = self.pieces(false);
        let mut outside = vec![false; label.len().max(1)];
        for j in 0..self.nv {
            for i in 0..self.nu {
                if i == 0 || j == 0 || i + 1 == self.nu || j + 1 == self.nv {
                    let l = label[j * self.nu + i];
                    if l != usize::MAX {
                        outside[l] = true;
                    }
                }
            }
        }
        let mut added = 0;
        for (c, l) in label.iter().enumerate() {
            if *l != usize::MAX && !outside[*l] {
                self.on[c] = true;
                added += 1;
            }
        }
        added
    }

    /// Keep the largest edge-connected piece (the first in row-major order on a tie); returns
    /// (cells dropped, pieces dropped).
    pub fn keep_largest(&mut self) -> (usize, usize) {
        let (label, sizes) = self.pieces(true);
        let Some(best) = (0..sizes.len()).max_by_key(|&l| (sizes[l], std::cmp::Reverse(l))) else {
            return (0, 0);
        };
        let mut dropped = 0;
        for (c, l) in label.iter().enumerate() {
            if *l != usize::MAX && *l != best {
                self.on[c] = false;
                dropped += 1;
            }
        }
        (dropped, sizes.len() - 1)
    }

    /// The clean-up both sheet maps apply: join corner contacts (so pieces meeting at a corner
    /// stay in the shell), keep the largest piece, then fill gaps and join corners until
    /// neither changes anything.
    pub(super) fn tidy(&mut self, counts: &[usize]) -> Tidied {
        let mut pinch_cells = self.join_corners(counts);
        let (dropped_cells, dropped_pieces) = self.keep_largest();
        let mut gap_cells = 0;
        loop {
            let g = self.fill_gaps();
            let c = self.join_corners(counts);
            gap_cells += g;
            pinch_cells += c;
            if g == 0 && c == 0 {
                break;
            }
        }
        Tidied {
            gap_cells,
            pinch_cells,
            dropped_cells,
            dropped_pieces,
        }
    }

    /// Join cells that meet only at a corner by turning on one of the two other cells at that
    /// corner (the one holding more points, the first on a tie); returns the cells added.
    pub fn join_corners(&mut self, counts: &[usize]) -> usize {
        let mut added = 0;
        loop {
            let mut changed = false;
            for j in 1..self.nv {
                for i in 1..self.nu {
                    // the four cells around grid node (i, j)
                    let c = [
                        (j - 1) * self.nu + i - 1,
                        (j - 1) * self.nu + i,
                        j * self.nu + i,
                        j * self.nu + i - 1,
                    ];
                    let on = c.map(|k| self.on[k]);
                    let pick = match on {
                        [true, false, true, false] => Some((c[1], c[3])),
                        [false, true, false, true] => Some((c[0], c[2])),
                        _ => None,
                    };
                    if let Some((a, b)) = pick {
                        let k = if counts[b] > counts[a] { b } else { a };
                        self.on[k] = true;
                        added += 1;
                        changed = true;
                    }
                }
            }
            if !changed {
                return added;
            }
        }
    }
}

/// The quads over the kept cells of a [`Cells`] grid: grid nodes numbered in row-major order,
/// quads counter-clockwise in the grid's (i, j) axes, and each node's neighbours along the grid
/// lines of kept cells.
pub(super) struct GridTopology {
    /// Nodes per grid row (cells + 1).
    pub mu: usize,
    /// Shell node of each grid node (`u32::MAX` where no kept cell touches it).
    pub node: Vec<u32>,
    /// Grid node of each shell node.
    pub ids: Vec<usize>,
    /// One quad per kept cell.
    pub quads: Vec<[u32; 4]>,
    /// Neighbours of each shell node along grid lines bordering a kept cell.
    pub neighbours: Vec<Vec<u32>>,
}

impl GridTopology {
    /// Number the nodes of the kept cells and link them.
    pub(super) fn new(cells: &Cells) -> Self {
        let (nu, nv) = (cells.nu, cells.nv);
        let (mu, mv) = (nu + 1, nv + 1);
        let mut node = vec![u32::MAX; mu * mv];
        let mut cells_ij = Vec::new();
        for j in 0..nv {
            for i in 0..nu {
                if cells.on[j * nu + i] {
                    cells_ij.push((i, j));
                    for (a, b) in [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)] {
                        node[b * mu + a] = 0;
                    }
                }
            }
        }
        let mut ids = Vec::new();
        for (k, slot) in node.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = ids.len() as u32;
                ids.push(k);
            }
        }
        let edge_used = |a: usize, b: usize| node[a] != u32::MAX && node[b] != u32::MAX;
        let neighbours: Vec<Vec<u32>> = ids
            .iter()
            .map(|&k| {
                let (i, j) = (k % mu, k / mu);
                let mut out = Vec::with_capacity(4);
                let cell_on = |ci: isize, cj: isize| cells.at(ci, cj);
                let (ii, jj) = (i as isize, j as isize);
                // an edge exists when a kept cell lies on one of its sides
                if i + 1 < mu && edge_used(k, k + 1) && (cell_on(ii, jj - 1) || cell_on(ii, jj)) {
                    out.push(node[k + 1]);
                }
                if i > 0 && edge_used(k, k - 1) && (cell_on(ii - 1, jj - 1) || cell_on(ii - 1, jj))
                {
                    out.push(node[k - 1]);
                }
                if j + 1 < mv && edge_used(k, k + mu) && (cell_on(ii - 1, jj) || cell_on(ii, jj)) {
                    out.push(node[k + mu]);
                }
                if j > 0 && edge_used(k, k - mu) && (cell_on(ii - 1, jj - 1) || cell_on(ii, jj - 1))
                {
                    out.push(node[k - mu]);
                }
                out
            })
            .collect();
        let quads = cells_ij
            .iter()
            .map(|&(i, j)| {
                [
                    node[j * mu + i],
                    node[j * mu + i + 1],
                    node[(j + 1) * mu + i + 1],
                    node[(j + 1) * mu + i],
                ]
            })
            .collect();
        Self {
            mu,
            node,
            ids,
            quads,
            neighbours,
        }
    }
}
