//! Typed errors. Each says what is wrong and what is allowed, so that the Python layer can show
//! it as one line.

use thiserror::Error;

/// A configuration value is missing, unknown, of the wrong type or out of range.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{field}: {message}")]
pub struct ConfigError {
    /// Dotted path of the offending field (e.g. `model.growth_rate`), or a file name.
    pub field: String,
    pub message: String,
}

impl ConfigError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ConfigError { field: field.into(), message: message.into() }
    }

    /// "`field`: got value; allowed". The value is written exactly as given, in exponent
    /// form when it is very large or small (1e300, not 301 digits).
    pub fn value(field: impl Into<String>, value: f64, allowed: &str) -> Self {
        let magnitude = value.abs();
        let text = if value != 0.0 && value.is_finite() && !(1e-5..1e16).contains(&magnitude) {
            format!("{value:e}")
        } else {
            format!("{value}")
        };
        ConfigError { field: field.into(), message: format!("got {text}; {allowed}") }
    }
}

/// A checkpoint that cannot be restored.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("checkpoint {0}")]
pub struct CheckpointError(pub String);

/// The simulation cannot go on; the message names the step, the cell and the likely cause.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{0}")]
pub struct SimulationError(pub String);
