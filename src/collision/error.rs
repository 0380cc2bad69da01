//! Errors of the collision layer: input that cannot be turned into collision
//! geometry. A contact is not an error: it is a
//! [`PathStatus`](super::PathStatus) in the report.

use std::path::PathBuf;
use thiserror::Error;

/// Why collision geometry, a scene or an SRDF could not be built.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A mesh file could not be read or is not usable as a shape.
    #[error("mesh {path}: {message}")]
    Mesh {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// An obstacle of a scene is invalid.
    #[error("scene obstacle {index} (`{name}`): {field}: {message}")]
    Obstacle {
        /// Its index in the scene.
        index: usize,
        /// Its name (`""` when it has none).
        name: String,
        /// The offending field.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// An SRDF file could not be read or names links the model lacks.
    #[error("SRDF {path}: {message}")]
    Srdf {
        /// The file (`<string>` when parsed from memory).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An option is out of range.
    #[error("{field} is invalid: {value}")]
    InvalidValue {
        /// The option.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The trajectory does not fit the model (joint count, no samples,
    /// non-finite values).
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// Conservative advancement stopped without deciding (a bug: please
    /// report the trajectory and scene).
    #[error("conservative advancement made no progress at t = {t} s for link `{link}`")]
    NoProgress {
        /// Time reached.
        t: f64,
        /// The link.
        link: String,
    },
}

impl CollisionError {
    /// A short machine-readable name of the error kind, used in JSON records.
    pub fn kind(&self) -> &'static str {
        match self {
            CollisionError::Mesh { .. } => "mesh",
            CollisionError::Obstacle { .. } => "invalid_obstacle",
            CollisionError::Srdf { .. } => "srdf",
            CollisionError::InvalidValue { .. } => "invalid_value",
            CollisionError::Trajectory(_) => "invalid_trajectory",
            CollisionError::NoProgress { .. } => "no_progress",
        }
    }
}
