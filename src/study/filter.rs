//! The validity filter. Casalnuovo & Erioli (Deep Trails, sec. 3.3): "all configurations where
//! three of the cues form a bifurcation (cues laying on the same X, Y or Z coordinate) lead to a
//! non-manifold mesh in the intersection area, and should therefore be avoided". A layout is
//! rejected before it runs when three cues share a coordinate within a tolerance; a mesh that
//! comes out non-manifold or in several pieces is rejected after the mesh stage.

use crate::mesh::PolyMesh;
use crate::mesh::metrics::topology;

/// Why a layout or its mesh was rejected.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// Three cues (0-based indices, ascending) share coordinate `axis` (0 X, 1 Y, 2 Z): their
    /// values span `spread` m, within the tolerance.
    SharedCoordinate {
        /// 0, 1 or 2.
        axis: usize,
        /// The three cues, ascending.
        cues: [usize; 3],
        /// Largest minus smallest of their coordinates, m.
        spread: f64,
        /// The tolerance, m.
        tolerance: f64,
    },
    /// The mesh has non-manifold edges (used by three or more faces) or vertices.
    NonManifold {
        /// Edges used by three or more faces.
        edges: usize,
        /// Vertices whose faces are not one fan.
        vertices: usize,
    },
    /// The mesh is in more than one connected piece.
    Pieces(usize),
    /// The mesh has no face.
    Empty,
    /// The chain failed for this layout (the message of the failure).
    Failed(String),
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rejection::SharedCoordinate {
                axis,
                cues,
                spread,
                tolerance,
            } => write!(
                f,
                "cues {}, {} and {} share {} within {tolerance} m (spread {spread:.4} m)",
                cues[0],
                cues[1],
                cues[2],
                ["X", "Y", "Z"][*axis]
            ),
            Rejection::NonManifold { edges, vertices } => {
                write!(f, "non-manifold mesh ({edges} edges, {vertices} vertices)")
            }
            Rejection::Pieces(n) => write!(f, "mesh in {n} pieces"),
            Rejection::Empty => write!(f, "empty mesh"),
            Rejection::Failed(m) => write!(f, "chain failed: {m}"),
        }
    }
}

/// The first triple of cues sharing an X, Y or Z coordinate within `tolerance` (m), axes in
/// order X, Y, Z. Along one axis, a triple within the tolerance exists exactly when three
/// consecutive values of the sorted coordinates span at most the tolerance; of those, the one
/// with the smallest leading value is reported.
pub fn shared_coordinate(cues: &[[f64; 3]], tolerance: f64) -> Option<Rejection> {
    for axis in 0..3 {
        let mut order: Vec<usize> = (0..cues.len()).collect();
        order.sort_by(|&a, &b| cues[a][axis].total_cmp(&cues[b][axis]).then(a.cmp(&b)));
        for w in order.windows(3) {
            let spread = cues[w[2]][axis] - cues[w[0]][axis];
            if spread <= tolerance {
                let mut three = [w[0], w[1], w[2]];
                three.sort_unstable();
                return Some(Rejection::SharedCoordinate {
                    axis,
                    cues: three,
                    spread,
                    tolerance,
                });
            }
        }
    }
    None
}

/// Rejection of a mesh that is empty, non-manifold or in several pieces.
pub fn mesh_rejection(mesh: &PolyMesh) -> Option<Rejection> {
    if mesh.face_count() == 0 {
        return Some(Rejection::Empty);
    }
    let t = topology(mesh);
    if t.nonmanifold_edges > 0 || t.nonmanifold_vertices > 0 {
        return Some(Rejection::NonManifold {
            edges: t.nonmanifold_edges,
            vertices: t.nonmanifold_vertices,
        });
    }
    (t.components > 1).then_some(Rejection::Pieces(t.components))
}
