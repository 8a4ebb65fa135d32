//! Errors of the meshing algorithms.

/// A meshing failure: bad input cloud or parameters, or an algorithm that could not proceed.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// Fewer points than a surface needs.
    #[error("the cloud has {found} points; at least {needed} are needed")]
    TooFewPoints {
        /// Points found.
        found: usize,
        /// Points needed.
        needed: usize,
    },
    /// A coordinate or normal component is not finite.
    #[error("point {index} has a non-finite {what} ({value})")]
    NonFinite {
        /// Index of the point.
        index: usize,
        /// `position` or `normal`.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The k-d tree over the points could not be built.
    #[error("{0}")]
    Index(#[from] crate::geom::GeomError),
    /// Normals are required but absent or of the wrong count.
    #[error("{0}")]
    Normals(String),
    /// A parameter is out of its valid range.
    #[error("parameter `{name}`: {message}")]
    Parameter {
        /// Parameter name as written in the scene or on the command line.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The points span no surface (they coincide or lie on a line).
    #[error("{0}")]
    Degenerate(String),
    /// The reconstruction produced no triangle.
    #[error(
        "ball pivoting produced no triangle (radii {radii:?}); the cloud may be too sparse for them"
    )]
    Empty {
        /// Radii used.
        radii: Vec<f64>,
    },
}
