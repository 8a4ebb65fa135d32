//! Errors of the FE solver: model validation (bad input, before any work) and run failures.

/// The model is inconsistent (found before any cycle runs).
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ModelError {
    /// A reference to an id that does not exist.
    #[error("{what} {id} referenced by {by} does not exist")]
    Missing {
        /// Kind of the missing object (node, part, ...).
        what: &'static str,
        /// The missing id.
        id: u32,
        /// Who refers to it.
        by: String,
    },
    /// Two objects of one kind share an id.
    #[error("duplicate {what} id {id}")]
    Duplicate {
        /// Kind of object.
        what: &'static str,
        /// The repeated id.
        id: u32,
    },
    /// A value outside its valid range.
    #[error("{what}: {message}")]
    Invalid {
        /// The object or field.
        what: String,
        /// What was expected.
        message: String,
    },
    /// The model has no elements.
    #[error("the model has no shell elements")]
    Empty,
}

/// The run stopped (unstable step, non-finite value, inverted element).
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RunError {
    /// A non-finite value appeared in an element.
    #[error(
        "non-finite {quantity} in shell element {element} (nodes {nodes:?}) at cycle {cycle}, t = {time:e}"
    )]
    NonFiniteElement {
        /// What went non-finite.
        quantity: &'static str,
        /// Element id.
        element: u32,
        /// Its node ids.
        nodes: [u32; 4],
        /// Cycle number.
        cycle: u64,
        /// Simulated time in s.
        time: f64,
    },
    /// An element turned inside out or collapsed (zero or negative area).
    #[error(
        "shell element {element} (nodes {nodes:?}) collapsed or inverted at cycle {cycle}, t = {time:e}: the step is unstable"
    )]
    Inverted {
        /// Element id.
        element: u32,
        /// Its node ids.
        nodes: [u32; 4],
        /// Cycle number.
        cycle: u64,
        /// Simulated time in s.
        time: f64,
    },
    /// A node's motion went non-finite.
    #[error(
        "non-finite motion of node {node} at cycle {cycle}, t = {time:e}: the step is unstable"
    )]
    NonFiniteNode {
        /// Node id.
        node: u32,
        /// Cycle number.
        cycle: u64,
        /// Simulated time in s.
        time: f64,
    },
    /// The time step dropped to zero or became non-finite.
    #[error("time step {dt:e} s is not positive at cycle {cycle} (smallest element {element})")]
    BadTimeStep {
        /// The step in s.
        dt: f64,
        /// Element controlling the step.
        element: u32,
        /// Cycle number.
        cycle: u64,
    },
}
