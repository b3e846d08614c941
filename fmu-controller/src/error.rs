//! The one error type of the controller cores.
//!
//! Every variant carries enough context for an FMU logger message: parameter errors name the
//! interface parameter, timing errors give the offending time and step.

use std::fmt;

/// Why a controller refused a parameter, a step, an input or a snapshot.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerError {
    /// A parameter value outside its domain. `name` is the interface parameter name.
    InvalidParameter {
        /// Interface name of the parameter.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A platform parameter rejected by the plant model's validation (message names it).
    Platform(String),
    /// No parameter of that name exists on this controller.
    UnknownParameter(String),
    /// The parameter exists but cannot be changed after initialization.
    NotTunable(&'static str),
    /// The decoupling matrix B (or the leg direction matrix) is unusable.
    Decoupling(String),
    /// A communication step h ≤ 0 or not finite.
    NonPositiveStep {
        /// The rejected step size, s.
        h: f64,
    },
    /// The communication point is more than one sample away from the controller's sample
    /// clock (or beyond 2⁵³ samples from the start).
    TimeMismatch {
        /// The master's communication point, s.
        t: f64,
        /// The controller's current sample instant t_start + k·T, s.
        expected: f64,
    },
    /// A used input is NaN or infinite at a step; the state was left untouched.
    NonFiniteInput {
        /// Interface name of the input.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A serialized snapshot that does not decode (wrong kind, length or content).
    Snapshot(String),
}

impl fmt::Display for ControllerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter {
                name,
                value,
                requirement,
            } => write!(f, "invalid parameter `{name}` = {value}: {requirement}"),
            Self::Platform(msg) => write!(f, "{msg}"),
            Self::UnknownParameter(name) => write!(f, "no controller parameter named `{name}`"),
            Self::NotTunable(name) => {
                write!(f, "parameter `{name}` is fixed after initialization")
            }
            Self::Decoupling(msg) => write!(f, "decoupling matrix: {msg}"),
            Self::NonPositiveStep { h } => {
                write!(f, "communication step {h} s must be finite and > 0")
            }
            Self::TimeMismatch { t, expected } => write!(
                f,
                "communication point {t} s is out of step with the controller's sample clock \
                 (next sample at {expected} s)"
            ),
            Self::NonFiniteInput { name, value } => {
                write!(f, "input `{name}` is not finite ({value}); step refused")
            }
            Self::Snapshot(msg) => write!(f, "controller snapshot: {msg}"),
        }
    }
}

impl std::error::Error for ControllerError {}

/// `Ok` if `value` is finite and > 0, else an [`ControllerError::InvalidParameter`].
pub fn positive(name: &'static str, value: f64) -> Result<f64, ControllerError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControllerError::InvalidParameter {
            name,
            value,
            requirement: "must be finite and > 0",
        })
    }
}

/// `Ok` if `value` is finite and ≥ 0, else an [`ControllerError::InvalidParameter`].
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, ControllerError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ControllerError::InvalidParameter {
            name,
            value,
            requirement: "must be finite and >= 0",
        })
    }
}
