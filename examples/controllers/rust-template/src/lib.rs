//! `LegDamper`: the controller template. A decentralised law — each leg on its own — on the
//! project's generic controller wrapper ([`fmu_controller::fmi::ControllerFmu`]), which gives
//! the FMU its inputs, outputs, platform parameters, sample clock, FMU state and both FMI
//! versions. What a law writes is only what happens at one sample.
//!
//! Law, per leg i (N, positive extends the leg):
//!
//! ```text
//! δ   = H_pᵀ (payload_x, payload_y, payload_z, payload_rx, payload_ry, payload_rz)
//! δ̇   = H_pᵀ (payload_vx, payload_vy, payload_vz, payload_wx, payload_wy, payload_wz)
//! F_i = clamp(−leg_kp · δ_i − leg_kd · δ̇_i, ±force_limit)
//! ```
//!
//! H_p = [τ_i ; p_i × τ_i] is the plant's leg geometry at the nominal pose (leg unit vectors
//! τ_i, top joints p_i, payload frame), so δ_i is the inertial displacement of top joint i
//! along leg i (to first order), δ̇_i its velocity: a spring and a damper from each top joint
//! to inertial space ("skyhook"), which pass nothing from the base. H_p comes from the platform
//! parameters the FMU takes under the plant's names (one parameter set feeds both).

use fmu_controller::params::{not_tunable, FORCE_LIMIT, SAMPLE_PERIOD};
use fmu_controller::{
    clamp_forces, non_negative, positive, write_f64s, ControllerError, Inputs, ParamSpec, Sample,
    SampleLaw, WordReader, DOF,
};
use nalgebra::{Matrix6, Vector6};
use stewart::PlatformParams;

/// The law's parameters (the FMU's parameters beside the platform ones): the two every
/// controller has, then the law's own gains. A whole-number parameter would be
/// `ParamSpec::integer(name, default, (min, max), description)` (an FMI Integer / Int32).
const PARAMETERS: &[ParamSpec] = &[
    SAMPLE_PERIOD,
    FORCE_LIMIT,
    ParamSpec::real(
        "leg_kp",
        "N/m",
        3000.0,
        "stiffness from each top joint to inertial space, along its leg",
    )
    .tunable(),
    ParamSpec::real(
        "leg_kd",
        "N.s/m",
        200.0,
        "damping from each top joint to inertial space, along its leg",
    )
    .tunable(),
];

/// Indices into [`fmu_controller::INPUT_NAMES`] the law reads: the pose (0..6) and the velocity
/// (12..18). The wrapper declares these inputs, and the outputs' dependency on them.
const INPUTS: &[usize] = &[0, 1, 2, 3, 4, 5, 12, 13, 14, 15, 16, 17];

/// Tunable gains: the law's whole state (no dynamics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// `leg_kp`, N/m.
    pub kp: f64,
    /// `leg_kd`, N·s/m.
    pub kd: f64,
}

/// The per-leg spring-damper.
#[derive(Debug, Clone)]
pub struct LegDamper {
    sample_period: f64,
    force_limit: f64,
    gains: Gains,
    /// H_pᵀ at the nominal pose.
    hp_t: Matrix6<f64>,
}

impl LegDamper {
    /// The law for a platform, parameters by name (`param` gives each of [`PARAMETERS`]).
    pub fn new(
        platform: &PlatformParams,
        param: &dyn Fn(&str) -> f64,
    ) -> Result<Self, ControllerError> {
        let hp =
            stewart::nominal_h_p(platform).map_err(|e| ControllerError::Platform(e.to_string()))?;
        Ok(Self {
            sample_period: positive("sample_period", param("sample_period"))?,
            force_limit: non_negative("force_limit", param("force_limit"))?,
            gains: Gains {
                kp: non_negative("leg_kp", param("leg_kp"))?,
                kd: non_negative("leg_kd", param("leg_kd"))?,
            },
            hp_t: hp.transpose(),
        })
    }

    fn demand(&self, inputs: &Inputs) -> [f64; DOF] {
        let delta = self.hp_t * Vector6::from(inputs.pose);
        let rate = self.hp_t * Vector6::from(inputs.velocity);
        (-self.gains.kp * delta - self.gains.kd * rate).into()
    }
}

impl SampleLaw for LegDamper {
    type State = Gains;
    const MODEL_NAME: &'static str = "LegDamper";
    const INPUTS: &'static [usize] = INPUTS;
    const PARAMETERS: &'static [ParamSpec] = PARAMETERS;

    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    fn evaluate(&self, inputs: &Inputs) -> Sample {
        let (forces, saturated) = clamp_forces(&self.demand(inputs), self.force_limit);
        Sample {
            forces,
            virtual_control: [0.0; DOF],
            saturated,
        }
    }

    fn demanded_forces(&self, inputs: &Inputs) -> [f64; DOF] {
        self.demand(inputs)
    }

    fn advance(&mut self, _inputs: &Inputs, _applied: &Sample) {}

    fn state(&self) -> Gains {
        self.gains
    }

    fn restore(&mut self, state: &Gains) -> Result<(), ControllerError> {
        self.gains = *state;
        Ok(())
    }

    fn reset(&mut self) {}

    fn parameter(&self, name: &str) -> Option<f64> {
        Some(match name {
            "sample_period" => self.sample_period,
            "force_limit" => self.force_limit,
            "leg_kp" => self.gains.kp,
            "leg_kd" => self.gains.kd,
            _ => return None,
        })
    }

    fn set_tunable(&mut self, name: &str, value: f64) -> Result<(), ControllerError> {
        match name {
            "leg_kp" => self.gains.kp = non_negative("leg_kp", value)?,
            "leg_kd" => self.gains.kd = non_negative("leg_kd", value)?,
            _ => return Err(not_tunable(PARAMETERS, name)),
        }
        Ok(())
    }

    fn write_state(state: &Gains, out: &mut Vec<u64>) {
        write_f64s(out, &[state.kp, state.kd]);
    }

    fn read_state(words: &mut WordReader<'_>) -> Result<Gains, ControllerError> {
        let [kp, kd] = words.f64s::<2>()?;
        Ok(Gains { kp, kd })
    }
}

impl fmu_controller::fmi::ControllerLaw for LegDamper {
    const DESCRIPTION: &'static str = "Controller template: a spring leg_kp and a damper leg_kd from each top joint to inertial space, along its leg (F = -(leg_kp H_p^T pose + leg_kd H_p^T velocity))";

    fn build(
        platform: &PlatformParams,
        param: &dyn Fn(&str) -> f64,
    ) -> Result<Self, ControllerError> {
        Self::new(platform, param)
    }
}

fmu_export::export_fmu!(fmu_controller::fmi::ControllerFmu<LegDamper>);
