//! Parameters of the bus: mass properties, the platform mount, the external wrench points, the
//! initial state and the integrator bound — with their validation.
//!
//! Frames: S is the bus frame (body-fixed, any origin); O is the platform's inertial frame
//! (`docs/interface.md`), which coincides with the platform's base frame B at its nominal pose.

use nalgebra::{Matrix3, Vector3};
use std::fmt;

/// Number of numbered external wrench inputs (`ext1_*` … `ext3_*`).
pub const EXT_COUNT: usize = 3;

/// A parameter value the model refuses, with the parameter's interface name.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub parameter: String,
    pub message: String,
}

impl ParamError {
    fn new(parameter: &str, message: impl Into<String>) -> Self {
        Self {
            parameter: parameter.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {}: {}", self.parameter, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Initial state: B's pose deviation from nominal and the bus's velocity, in O.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InitialState {
    /// Translation of B's origin from O's origin, m.
    pub base_position: Vector3<f64>,
    /// Rotation vector of B's attitude, rad.
    pub base_rotation: Vector3<f64>,
    /// Velocity of the bus centre of mass, m/s.
    pub com_velocity: Vector3<f64>,
    /// Angular velocity of the bus, rad/s.
    pub angular_velocity: Vector3<f64>,
}

/// Everything the bus is built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BusParams {
    /// Mass, kg.
    pub mass: f64,
    /// Inertia tensor about the centre of mass, kg·m², components in S. Off-diagonal entries are
    /// the tensor's (I_xy = −∫x y dm), so the matrix is the one in H = I ω.
    pub inertia: Matrix3<f64>,
    /// Centre of mass in S, m.
    pub com: Vector3<f64>,
    /// Origin of the platform's base frame B in S, m.
    pub mount_position: Vector3<f64>,
    /// Rotation vector of B's attitude relative to S (takes S's axes to B's axes), rad.
    pub mount_rotation: Vector3<f64>,
    /// Point of application of external wrench k, in S, m.
    pub ext_point: [Vector3<f64>; EXT_COUNT],
    /// Initial state.
    pub initial: InitialState,
    /// Longest internal RK4 step, s.
    pub max_internal_step: f64,
}

impl Default for BusParams {
    /// The 500 kg bus of the SpacecraftDisturbance defaults: principal inertia 300/350/400 kg·m²
    /// along S, centre of mass at S's origin, platform mounted 0.6 m above it, axes aligned.
    fn default() -> Self {
        Self {
            mass: 500.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(300.0, 350.0, 400.0)),
            com: Vector3::zeros(),
            mount_position: Vector3::new(0.0, 0.0, 0.6),
            mount_rotation: Vector3::zeros(),
            ext_point: [Vector3::zeros(); EXT_COUNT],
            initial: InitialState::default(),
            max_internal_step: 1e-4,
        }
    }
}

impl BusParams {
    /// Checks every value; the error names the first bad parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        let finite = |name: &str, v: &[f64]| {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(ParamError::new(name, "must be finite"))
            }
        };
        if !(self.mass > 0.0 && self.mass.is_finite()) {
            return Err(ParamError::new(
                "mass",
                format!("{} must be > 0", self.mass),
            ));
        }
        finite("inertia_*", self.inertia.as_slice())?;
        finite("com_*", self.com.as_slice())?;
        finite("mount_*", self.mount_position.as_slice())?;
        finite("mount_r*", self.mount_rotation.as_slice())?;
        for (k, p) in self.ext_point.iter().enumerate() {
            finite(&format!("ext{}_point_*", k + 1), p.as_slice())?;
        }
        let i = &self.initial;
        finite("init_*", i.base_position.as_slice())?;
        finite("init_r*", i.base_rotation.as_slice())?;
        finite("init_v*", i.com_velocity.as_slice())?;
        finite("init_w*", i.angular_velocity.as_slice())?;
        if !(self.max_internal_step > 0.0 && self.max_internal_step.is_finite()) {
            return Err(ParamError::new(
                "max_internal_step",
                format!("{} must be > 0", self.max_internal_step),
            ));
        }
        check_inertia(&self.inertia)
    }
}

/// A physical inertia tensor: positive definite, and its principal moments satisfy the triangle
/// inequality (I₁ ≤ I₂ + I₃), which every real mass distribution does.
fn check_inertia(i: &Matrix3<f64>) -> Result<(), ParamError> {
    let e = i.symmetric_eigenvalues();
    let (lo, sum) = (e.min(), e.sum());
    if !(lo > 0.0) {
        return Err(ParamError::new(
            "inertia_*",
            format!("the inertia tensor must be positive definite (smallest principal moment {lo} kg.m2)"),
        ));
    }
    // Allow for rounding of a body that is exactly flat (I₃ = I₁ + I₂).
    if e.iter().any(|&m| m > 0.5 * sum * (1.0 + 1e-12)) {
        return Err(ParamError::new(
            "inertia_*",
            format!(
                "principal moments {:.6e}, {:.6e}, {:.6e} kg.m2 violate the triangle inequality (no mass distribution has them)",
                e[0], e[1], e[2]
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_parameter() {
        assert!(BusParams::default().validate().is_ok());
        let bad = |f: fn(&mut BusParams), name: &str| {
            let mut p = BusParams::default();
            f(&mut p);
            let e = p.validate().unwrap_err();
            assert_eq!(e.parameter, name, "{e}");
        };
        bad(|p| p.mass = 0.0, "mass");
        bad(|p| p.mass = f64::NAN, "mass");
        bad(|p| p.max_internal_step = 0.0, "max_internal_step");
        bad(|p| p.inertia[(0, 0)] = -1.0, "inertia_*");
        // Positive definite but impossible: 1000 > 300 + 350.
        bad(|p| p.inertia[(2, 2)] = 1000.0, "inertia_*");
        bad(|p| p.ext_point[2].x = f64::INFINITY, "ext3_point_*");
        bad(|p| p.initial.angular_velocity.y = f64::NAN, "init_w*");
    }
}
