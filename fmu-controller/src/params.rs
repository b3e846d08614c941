//! Declarations of the controllers' own parameters (beside the platform ones) and the pieces
//! every law shares: the common entries (`sample_period`, `force_limit`, `xi`, `omega_c`), the
//! refusal of a fixed or unknown name, and the PD gains of a bandwidth.
//!
//! The bottom layer of the laws: `ladrc`, `pd`, `passive`, `centring`, `stability` and the FMU
//! wrapper `fmi` import it; it imports only `error`.

use crate::error::ControllerError;

/// The FMI type a parameter is declared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// Float64 (FMI 2.0 Real), ≥ 0.
    Real,
    /// A whole number: Int32 (FMI 2.0 Integer) within `min..=max`, no unit. The law still
    /// receives it as an `f64` (exact for every `i32`).
    Integer {
        /// Smallest accepted value.
        min: i32,
        /// Largest accepted value.
        max: i32,
    },
}

/// Description of one controller-specific parameter, for the FMU wrappers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Interface name.
    pub name: &'static str,
    /// SI unit as written in the model description ("1" for dimensionless; unused for
    /// [`ParamKind::Integer`], which FMI declares without a unit).
    pub unit: &'static str,
    /// Default value (a whole number for [`ParamKind::Integer`]).
    pub default: f64,
    /// Tunable between steps (FMI 2.0 variability tunable; FMI 3.0 tunable in step mode).
    pub tunable: bool,
    /// One-line description.
    pub description: &'static str,
    /// The declared FMI type.
    pub kind: ParamKind,
}

impl ParamSpec {
    /// A fixed Float64 parameter.
    #[must_use]
    pub const fn real(
        name: &'static str,
        unit: &'static str,
        default: f64,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            unit,
            default,
            tunable: false,
            description,
            kind: ParamKind::Real,
        }
    }

    /// A fixed Int32 parameter in `min..=max`.
    #[must_use]
    pub const fn integer(
        name: &'static str,
        default: i32,
        (min, max): (i32, i32),
        description: &'static str,
    ) -> Self {
        Self {
            name,
            unit: "1",
            default: default as f64,
            tunable: false,
            description,
            kind: ParamKind::Integer { min, max },
        }
    }

    /// The same parameter, tunable between steps.
    #[must_use]
    pub const fn tunable(self) -> Self {
        Self {
            tunable: true,
            ..self
        }
    }

    /// The same parameter with another description.
    #[must_use]
    pub const fn describe(self, description: &'static str) -> Self {
        Self {
            description,
            ..self
        }
    }
}

/// `sample_period` T, s: every controller's first parameter.
pub const SAMPLE_PERIOD: ParamSpec =
    ParamSpec::real("sample_period", "s", 1e-4, "controller sample period T");

/// `force_limit`, N per leg.
pub const FORCE_LIMIT: ParamSpec =
    ParamSpec::real("force_limit", "N", 100.0, "actuator force limit per leg");

/// `xi`, the closed-loop damping ratio of the LADRC and the PD.
pub const XI: ParamSpec = ParamSpec::real("xi", "1", 1.0, "damping ratio of the closed loop");

/// `omega_c`, rad/s, tunable: the control bandwidth of the LADRC and the PD ([`gains`]).
#[must_use]
pub const fn omega_c(default: f64) -> ParamSpec {
    ParamSpec::real(
        "omega_c",
        "rad/s",
        default,
        "control bandwidth: k_p = omega_c^2, k_d = 2 xi omega_c",
    )
    .tunable()
}

/// k_p = ω_c², k_d = 2ξω_c (eq. 37): the LADRC's and the PD's gains.
#[must_use]
pub fn gains(omega_c: f64, xi: f64) -> (f64, f64) {
    (omega_c * omega_c, 2.0 * xi * omega_c)
}

/// The refusal of `set_tunable` for a name that is not tunable: [`ControllerError::NotTunable`]
/// for a parameter of `specs`, [`ControllerError::UnknownParameter`] otherwise.
#[must_use]
pub fn not_tunable(specs: &[ParamSpec], name: &str) -> ControllerError {
    match specs.iter().find(|s| s.name == name) {
        Some(s) => ControllerError::NotTunable(s.name),
        None => ControllerError::UnknownParameter(name.into()),
    }
}
