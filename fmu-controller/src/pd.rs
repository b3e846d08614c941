//! Decoupled PD controller on the measured inertial pose, through the same decoupling as the
//! LADRC:
//!
//! ```text
//! U_i = k_p (r_i − y_i) − k_d v_i,   k_p = ω_c²,  k_d = 2ξω_c,   F_a = B⁻¹U
//! ```
//!
//! with y the measured pose (`payload_x` … `payload_rz`) and v the measured payload velocity
//! (`payload_vx` … `payload_wz`, the plant outputs of the same names — extra inputs of this
//! controller; the plant's pose and velocity outputs depend on no input, so there is no
//! algebraic loop). Using the measured velocity rather than a filtered derivative of the pose
//! keeps the PD free of filter lag and of an extra tuning parameter; the derivative acts on the
//! measurement only (no derivative kick from reference steps), as in the LADRC's law (36).
//!
//! Since B maps leg forces to accelerations, every DOF of the (uncoupled part of the) plant
//! becomes ẍ = U + f: a double integrator with both closed-loop poles at −ω_c for ξ = 1, but
//! without disturbance cancellation — the difference from the LADRC is exactly the observer.
//! Same sampling, timing and force limit as every controller. Default `omega_c` = 30 rad/s.
//! `omega_c` is tunable; the law is stateless.

use crate::decoupling::Decoupling;
use crate::error::{positive, ControllerError};
use crate::io::{clamp_forces, Inputs, Sample, DOF};
use crate::ladrc::gains;
use crate::sampled::{write_f64s, ParamSpec, SampleLaw, Sampled, WordReader};
use crate::stability::UnstableTuning;

/// PD parameters (interface names).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdParams {
    /// `sample_period`, s (fixed).
    pub sample_period: f64,
    /// `force_limit`, N per leg (fixed).
    pub force_limit: f64,
    /// `omega_c`, control bandwidth, rad/s (tunable).
    pub omega_c: f64,
    /// `xi`, damping ratio (fixed).
    pub xi: f64,
}

impl Default for PdParams {
    fn default() -> Self {
        Self {
            sample_period: 1e-4,
            force_limit: 100.0,
            omega_c: 30.0,
            xi: 1.0,
        }
    }
}

/// Parameter table of the PD controller.
pub const PD_PARAMETERS: &[ParamSpec] = &[
    ParamSpec {
        name: "sample_period",
        unit: "s",
        default: 1e-4,
        tunable: false,
        description: "controller sample period T",
    },
    ParamSpec {
        name: "force_limit",
        unit: "N",
        default: 100.0,
        tunable: false,
        description: "actuator force limit per leg",
    },
    ParamSpec {
        name: "omega_c",
        unit: "rad/s",
        default: 30.0,
        tunable: true,
        description: "control bandwidth: k_p = omega_c^2, k_d = 2 xi omega_c",
    },
    ParamSpec {
        name: "xi",
        unit: "1",
        default: 1.0,
        tunable: false,
        description: "damping ratio of the closed loop",
    },
];

impl PdParams {
    /// Check every value; the error names the parameter.
    pub fn validate(&self) -> Result<(), ControllerError> {
        positive("sample_period", self.sample_period)?;
        positive("force_limit", self.force_limit)?;
        positive("omega_c", self.omega_c)?;
        positive("xi", self.xi)?;
        Ok(())
    }

    /// Value by interface name.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "sample_period" => self.sample_period,
            "force_limit" => self.force_limit,
            "omega_c" => self.omega_c,
            "xi" => self.xi,
            _ => return None,
        })
    }

    /// Set by interface name (before initialization).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ControllerError> {
        let slot = match name {
            "sample_period" => &mut self.sample_period,
            "force_limit" => &mut self.force_limit,
            "omega_c" => &mut self.omega_c,
            "xi" => &mut self.xi,
            _ => return Err(ControllerError::UnknownParameter(name.into())),
        };
        *slot = value;
        Ok(())
    }
}

/// State of the PD law: only its tunable parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdState {
    /// `omega_c` in effect.
    pub omega_c: f64,
}

/// The PD law (inside [`Sampled`]: [`PdController`]).
#[derive(Debug, Clone)]
pub struct Pd {
    params: PdParams,
    decoupling: Decoupling,
    kp: f64,
    kd: f64,
}

/// The PD law with its sample clock: the core of the `PdController` FMU.
pub type PdController = Sampled<Pd>;

impl Pd {
    /// PD with decoupling matrix B.
    pub fn new(decoupling: Decoupling, params: PdParams) -> Result<Self, ControllerError> {
        params.validate()?;
        let (kp, kd) = gains(params.omega_c, params.xi);
        Ok(Self {
            params,
            decoupling,
            kp,
            kd,
        })
    }

    /// PD for a platform: B = J_p⁻¹H_p at the nominal pose from its parameters.
    pub fn for_platform(
        platform: &stewart::PlatformParams,
        params: PdParams,
    ) -> Result<Self, ControllerError> {
        params.validate()?;
        Self::new(Decoupling::from_platform(platform)?, params)
    }

    /// Parameters in effect.
    #[must_use]
    pub fn params(&self) -> &PdParams {
        &self.params
    }

    /// The decoupling B, B⁻¹.
    #[must_use]
    pub fn decoupling(&self) -> &Decoupling {
        &self.decoupling
    }

    /// (k_p, k_d).
    #[must_use]
    pub fn gains(&self) -> (f64, f64) {
        (self.kp, self.kd)
    }

    /// The virtual control U before the force limit.
    #[inline]
    fn law(&self, inputs: &Inputs) -> [f64; DOF] {
        let mut u = [0.0; DOF];
        for (i, ui) in u.iter_mut().enumerate() {
            *ui = self.kp * (inputs.reference[i] - inputs.pose[i]) - self.kd * inputs.velocity[i];
        }
        u
    }

    /// Change the control bandwidth.
    pub fn set_omega_c(&mut self, omega_c: f64) -> Result<(), ControllerError> {
        positive("omega_c", omega_c)?;
        self.params.omega_c = omega_c;
        (self.kp, self.kd) = gains(omega_c, self.params.xi);
        Ok(())
    }
}

impl SampleLaw for Pd {
    type State = PdState;
    const MODEL_NAME: &'static str = "PdController";
    const INPUTS: &'static [usize] =
        &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17];
    const PARAMETERS: &'static [ParamSpec] = PD_PARAMETERS;

    fn sample_period(&self) -> f64 {
        self.params.sample_period
    }

    #[inline]
    fn evaluate(&self, inputs: &Inputs) -> Sample {
        let u = self.law(inputs);
        let (forces, saturated) =
            clamp_forces(&self.decoupling.leg_forces(&u), self.params.force_limit);
        let virtual_control = if saturated == 0 {
            u
        } else {
            self.decoupling.virtual_control(&forces)
        };
        Sample {
            forces,
            virtual_control,
            saturated,
        }
    }

    fn unstable_tuning(&self) -> Option<UnstableTuning> {
        crate::stability::check_pd(
            self.params.omega_c * self.params.sample_period,
            self.params.xi,
        )
    }

    fn demanded_forces(&self, inputs: &Inputs) -> [f64; DOF] {
        self.decoupling.leg_forces(&self.law(inputs))
    }

    fn advance(&mut self, _inputs: &Inputs, _applied: &Sample) {}

    fn state(&self) -> PdState {
        PdState {
            omega_c: self.params.omega_c,
        }
    }

    fn restore(&mut self, s: &PdState) -> Result<(), ControllerError> {
        self.set_omega_c(s.omega_c)
    }

    fn reset(&mut self) {}

    fn parameter(&self, name: &str) -> Option<f64> {
        self.params.get(name)
    }

    fn set_tunable(&mut self, name: &str, value: f64) -> Result<(), ControllerError> {
        match name {
            "omega_c" => self.set_omega_c(value),
            "sample_period" => Err(ControllerError::NotTunable("sample_period")),
            "force_limit" => Err(ControllerError::NotTunable("force_limit")),
            "xi" => Err(ControllerError::NotTunable("xi")),
            _ => Err(ControllerError::UnknownParameter(name.into())),
        }
    }

    fn write_state(s: &PdState, out: &mut Vec<u64>) {
        write_f64s(out, &[s.omega_c]);
    }

    fn read_state(r: &mut WordReader<'_>) -> Result<PdState, ControllerError> {
        Ok(PdState { omega_c: r.f64()? })
    }
}
