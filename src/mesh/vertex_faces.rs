//! The faces around each vertex of an indexed mesh, in compressed-row form (a counting sort
//! of the face corners by vertex; faces appear in index order within each vertex's list).

/// Faces incident to each vertex.
#[derive(Debug, Clone, Default)]
pub struct VertexFaces {
    /// Start of each vertex's list in `faces` (`n + 1` entries).
    offsets: Vec<u32>,
    /// Face indices, grouped by vertex.
    faces: Vec<u32>,
}

impl VertexFaces {
    /// Build for `n` vertices from faces given as vertex index lists (any polygon size);
    /// `faces` is called twice (count, then fill) and must yield the same faces both times.
    pub fn build<'a, I>(n: usize, faces: impl Fn() -> I) -> Self
    where
        I: Iterator<Item = &'a [u32]>,
    {
        let mut offsets = vec![0u32; n + 1];
        for f in faces() {
            for &v in f {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut list = vec![0u32; offsets[n] as usize];
        for (fi, f) in faces().enumerate() {
            for &v in f {
                list[fill[v as usize] as usize] = fi as u32;
                fill[v as usize] += 1;
            }
        }
        Self {
            offsets,
            faces: list,
        }
    }

    /// Faces around vertex `v`, in face order.
    pub fn of(&self, v: usize) -> &[u32] {
        &self.faces[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_of_a_fan_are_listed_per_vertex() {
        let tris: [[u32; 3]; 3] = [[0, 1, 2], [0, 2, 3], [0, 3, 1]];
        let vf = VertexFaces::build(5, || tris.iter().map(|t| t.as_slice()));
        assert_eq!(vf.of(0), &[0, 1, 2]);
        assert_eq!(vf.of(1), &[0, 2]);
        assert_eq!(vf.of(3), &[1, 2]);
        assert!(vf.of(4).is_empty());
    }
}
