//! Errors of the network analysis: bad field geometry, bad values, bad cues, bad parameters.

use thiserror::Error;

/// Why a network analysis refused its input. Every check runs before any work starts.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NetworkError {
    /// The field slice does not hold `nx * ny * nz` values.
    #[error("network analysis: the field has {got} values but dims {dims:?} need {expected}")]
    FieldSize {
        /// Grid dimensions given.
        dims: [usize; 3],
        /// `nx * ny * nz`.
        expected: usize,
        /// Length of the slice given.
        got: usize,
    },
    /// A grid dimension is zero.
    #[error("network analysis: dims {0:?} must all be at least 1")]
    EmptyGrid([usize; 3]),
    /// A field value is NaN or infinite.
    #[error("network analysis: field value at voxel ({x}, {y}, {z}) is {value}; expected a finite number")]
    NonFinite {
        /// Voxel x.
        x: usize,
        /// Voxel y.
        y: usize,
        /// Voxel z.
        z: usize,
        /// The offending value.
        value: f32,
    },
    /// The grid's voxel size or origin is unusable.
    #[error("network analysis: `{field}` is {value}; expected {expected}")]
    Geometry {
        /// `voxel_size` or `origin`.
        field: &'static str,
        /// The offending value, as text.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A cue site is unusable.
    #[error("network analysis: cue {index}: `{field}` is {value}; expected {expected}")]
    Cue {
        /// Position of the cue in the list (0-based).
        index: usize,
        /// `centre` or `radius`.
        field: &'static str,
        /// The offending value, as text.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A [`NetworkParams`](super::NetworkParams) field is out of range.
    #[error("network analysis: parameter `{field}` is {value}; expected {expected}")]
    Param {
        /// Field name as written in a scene.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}
