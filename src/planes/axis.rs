//! [`Axis`]: names one axis of a plane's tripod in scene files.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// One axis of a plane's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// The frame's X axis.
    X,
    /// The frame's Y axis.
    Y,
    /// The frame's Z axis (the normal of the point cloud).
    Z,
}

impl Axis {
    /// Column index 0, 1, 2.
    pub fn index(self) -> usize {
        self as usize
    }
    /// This axis of the frame `q`, in world coordinates.
    pub fn of(self, q: Quat) -> Vec3 {
        q * [Vec3::X, Vec3::Y, Vec3::Z][self.index()]
    }
}
