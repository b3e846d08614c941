//! Plant parameters, under exactly the names of the FMU interface (`docs/interface.md`), so one SSP
//! parameter set feeds the plant and the controllers alike.
//!
//! All values are SI (m, rad, kg, kg·m², N/m, N·s/m, m/s², s). The defaults are the project's
//! completion of the paper's Table 1 (`docs/parameters.md`): the maglev platform.

use std::fmt;

use nalgebra::Vector3;

use crate::hexagon::Hexagon;

/// Length of each leg part used for its rod-like transverse inertia `m·L²/12` (`docs/parameters.md`:
/// "rod-like transverse inertia m·(0.08 m)²/12"). Not an interface parameter, hence a constant.
pub const LEG_PART_LENGTH: f64 = 0.08;

/// A parameter value that the model cannot run with. `parameter` names the offending parameter
/// (interface name) so the FMU can pass a useful message to its logger.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamError {
    /// Interface name of the offending parameter (or a `/`-joined group of names).
    pub parameter: &'static str,
    /// Human-readable explanation, including the rejected value.
    pub message: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, message: impl Into<String>) -> Self {
        Self {
            parameter,
            message: message.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter `{}`: {}",
            self.parameter, self.message
        )
    }
}

impl std::error::Error for ParamError {}

/// Parameters of the Stewart platform plant. Field names are the FMU parameter names.
///
/// One plant covers both platforms: `leg_stiffness = 0` is the maglev platform (the default),
/// [`PlatformParams::elastic`] the traditional elastic one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformParams {
    /// Radius of the base joint circle, m.
    pub base_joint_radius: f64,
    /// Radius of the top joint circle, m.
    pub top_joint_radius: f64,
    /// Half-separation γ_b of each base joint pair, rad.
    pub base_pair_half_angle: f64,
    /// Half-separation γ_p of each top joint pair, rad.
    pub top_pair_half_angle: f64,
    /// Base joint plane to top joint plane at the nominal pose, m.
    pub height: f64,
    /// Payload + top platform mass, kg.
    pub mass: f64,
    /// Principal inertia about the centre of mass, axis x of P, kg·m².
    pub inertia_xx: f64,
    /// Principal inertia about the centre of mass, axis y of P, kg·m².
    pub inertia_yy: f64,
    /// Principal inertia about the centre of mass, axis z of P, kg·m².
    pub inertia_zz: f64,
    /// Height of the centre of mass above the top joint plane, m (may be negative).
    pub com_height: f64,
    /// Axial stiffness k of each leg, N/m (0: maglev).
    pub leg_stiffness: f64,
    /// Axial damper c of each leg in parallel with k, N·s/m.
    pub leg_damping: f64,
    /// Back-EMF damping C of each actuator (eq. 8), N·s/m.
    pub backemf_damping: f64,
    /// Stroke half-range around the nominal leg length, m.
    pub leg_stroke: f64,
    /// End-stop contact stiffness, N/m; 0 disables the end stops.
    pub endstop_stiffness: f64,
    /// End-stop contact damping, N·s/m.
    pub endstop_damping: f64,
    /// Mass of the lower leg part (attached to the base joint), kg; 0 with `leg_upper_mass = 0`
    /// gives massless legs.
    pub leg_lower_mass: f64,
    /// Mass of the upper leg part (attached to the top joint), kg.
    pub leg_upper_mass: f64,
    /// Distance of the lower part's centre of mass from the base joint, m.
    pub leg_lower_com: f64,
    /// Distance of the upper part's centre of mass from the top joint, m.
    pub leg_upper_com: f64,
    /// Gravity, component x in O, m/s².
    pub gravity_x: f64,
    /// Gravity, component y in O, m/s².
    pub gravity_y: f64,
    /// Gravity, component z in O, m/s².
    pub gravity_z: f64,
    /// Longest internal integration step, s.
    pub max_internal_step: f64,
}

impl Default for PlatformParams {
    /// The maglev platform of `docs/parameters.md`.
    fn default() -> Self {
        Self {
            base_joint_radius: 0.165,
            top_joint_radius: 0.165,
            base_pair_half_angle: 0.080_676_358_271_759_17,
            top_pair_half_angle: 0.080_676_358_271_759_17,
            height: 0.079,
            mass: 8.14,
            inertia_xx: 0.041,
            inertia_yy: 0.044,
            inertia_zz: 0.08,
            com_height: 0.0,
            leg_stiffness: 0.0,
            leg_damping: 0.0,
            backemf_damping: 2.0,
            leg_stroke: 0.01,
            endstop_stiffness: 1.0e6,
            endstop_damping: 200.0,
            leg_lower_mass: 0.0,
            leg_upper_mass: 0.0,
            leg_lower_com: 0.04,
            leg_upper_com: 0.04,
            gravity_x: 0.0,
            gravity_y: 0.0,
            gravity_z: 0.0,
            max_internal_step: 1.0e-4,
        }
    }
}

/// Interface names of all parameters, in declaration order.
pub const PARAMETER_NAMES: [&str; 24] = [
    "base_joint_radius",
    "top_joint_radius",
    "base_pair_half_angle",
    "top_pair_half_angle",
    "height",
    "mass",
    "inertia_xx",
    "inertia_yy",
    "inertia_zz",
    "com_height",
    "leg_stiffness",
    "leg_damping",
    "backemf_damping",
    "leg_stroke",
    "endstop_stiffness",
    "endstop_damping",
    "leg_lower_mass",
    "leg_upper_mass",
    "leg_lower_com",
    "leg_upper_com",
    "gravity_x",
    "gravity_y",
    "gravity_z",
    "max_internal_step",
];

impl PlatformParams {
    /// The traditional elastic platform of `docs/parameters.md` ("Elastic legs"):
    /// k = 19 304.5 N/m, c = 14.02 N·s/m, C = 0, everything else default.
    #[must_use]
    pub fn elastic() -> Self {
        Self {
            leg_stiffness: 19_304.484_721_077_693,
            leg_damping: 14.016_457_553_257_73,
            backemf_damping: 0.0,
            ..Self::default()
        }
    }

    /// These parameters with the leg masses of `docs/parameters.md` ("Leg masses"): lower part
    /// 0.25 kg at 0.04 m from the base joint, upper part 0.10 kg at 0.04 m from the top joint.
    #[must_use]
    pub fn with_leg_masses(self) -> Self {
        Self {
            leg_lower_mass: 0.25,
            leg_upper_mass: 0.1,
            leg_lower_com: 0.04,
            leg_upper_com: 0.04,
            ..self
        }
    }

    /// Gravity vector in O, m/s².
    #[must_use]
    pub fn gravity(&self) -> Vector3<f64> {
        Vector3::new(self.gravity_x, self.gravity_y, self.gravity_z)
    }

    /// The five layout numbers of the joint hexagon.
    #[must_use]
    pub fn hexagon(&self) -> Hexagon {
        Hexagon {
            base_joint_radius: self.base_joint_radius,
            top_joint_radius: self.top_joint_radius,
            base_pair_half_angle: self.base_pair_half_angle,
            top_pair_half_angle: self.top_pair_half_angle,
            height: self.height,
        }
    }

    /// `true` when the legs carry mass (the leg-inertia terms of eqs. 13–17 are active).
    #[must_use]
    pub fn has_leg_masses(&self) -> bool {
        self.leg_lower_mass > 0.0 || self.leg_upper_mass > 0.0
    }

    /// Value of a parameter by its interface name (`None` for an unknown name).
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f64> {
        self.field(name).map(|(_, v)| v)
    }

    /// Set a parameter by its interface name. Only checks that the name exists and the value is
    /// finite; call [`PlatformParams::validate`] on the complete set.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let Some((canonical, _)) = self.field(name) else {
            return Err(ParamError::new(
                "(unknown)",
                format!("no plant parameter named `{name}`"),
            ));
        };
        if !value.is_finite() {
            return Err(ParamError::new(
                canonical,
                format!("must be finite, got {value}"),
            ));
        }
        let slot = match canonical {
            "base_joint_radius" => &mut self.base_joint_radius,
            "top_joint_radius" => &mut self.top_joint_radius,
            "base_pair_half_angle" => &mut self.base_pair_half_angle,
            "top_pair_half_angle" => &mut self.top_pair_half_angle,
            "height" => &mut self.height,
            "mass" => &mut self.mass,
            "inertia_xx" => &mut self.inertia_xx,
            "inertia_yy" => &mut self.inertia_yy,
            "inertia_zz" => &mut self.inertia_zz,
            "com_height" => &mut self.com_height,
            "leg_stiffness" => &mut self.leg_stiffness,
            "leg_damping" => &mut self.leg_damping,
            "backemf_damping" => &mut self.backemf_damping,
            "leg_stroke" => &mut self.leg_stroke,
            "endstop_stiffness" => &mut self.endstop_stiffness,
            "endstop_damping" => &mut self.endstop_damping,
            "leg_lower_mass" => &mut self.leg_lower_mass,
            "leg_upper_mass" => &mut self.leg_upper_mass,
            "leg_lower_com" => &mut self.leg_lower_com,
            "leg_upper_com" => &mut self.leg_upper_com,
            "gravity_x" => &mut self.gravity_x,
            "gravity_y" => &mut self.gravity_y,
            "gravity_z" => &mut self.gravity_z,
            _ => &mut self.max_internal_step,
        };
        *slot = value;
        Ok(())
    }

    fn field(&self, name: &str) -> Option<(&'static str, f64)> {
        let v = match name {
            "base_joint_radius" => self.base_joint_radius,
            "top_joint_radius" => self.top_joint_radius,
            "base_pair_half_angle" => self.base_pair_half_angle,
            "top_pair_half_angle" => self.top_pair_half_angle,
            "height" => self.height,
            "mass" => self.mass,
            "inertia_xx" => self.inertia_xx,
            "inertia_yy" => self.inertia_yy,
            "inertia_zz" => self.inertia_zz,
            "com_height" => self.com_height,
            "leg_stiffness" => self.leg_stiffness,
            "leg_damping" => self.leg_damping,
            "backemf_damping" => self.backemf_damping,
            "leg_stroke" => self.leg_stroke,
            "endstop_stiffness" => self.endstop_stiffness,
            "endstop_damping" => self.endstop_damping,
            "leg_lower_mass" => self.leg_lower_mass,
            "leg_upper_mass" => self.leg_upper_mass,
            "leg_lower_com" => self.leg_lower_com,
            "leg_upper_com" => self.leg_upper_com,
            "gravity_x" => self.gravity_x,
            "gravity_y" => self.gravity_y,
            "gravity_z" => self.gravity_z,
            "max_internal_step" => self.max_internal_step,
            _ => return None,
        };
        let canonical = PARAMETER_NAMES.iter().copied().find(|n| *n == name)?;
        Some((canonical, v))
    }

    /// Check that the parameters describe a physical platform the model can simulate.
    ///
    /// Rejects non-finite values; non-positive radii, height, mass, inertias, stroke and
    /// `max_internal_step`; negative stiffnesses, dampings, leg masses and leg centre distances;
    /// pair half-angles outside [0, π/3) (the pairs would overlap); inertias violating the
    /// triangle inequality (no rigid body has them); a stroke not shorter than the nominal leg.
    pub fn validate(&self) -> Result<(), ParamError> {
        for name in PARAMETER_NAMES {
            let v = self.get(name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(ParamError::new(name, format!("must be finite, got {v}")));
            }
        }
        let positive = [
            ("base_joint_radius", self.base_joint_radius),
            ("top_joint_radius", self.top_joint_radius),
            ("height", self.height),
            ("mass", self.mass),
            ("inertia_xx", self.inertia_xx),
            ("inertia_yy", self.inertia_yy),
            ("inertia_zz", self.inertia_zz),
            ("leg_stroke", self.leg_stroke),
            ("max_internal_step", self.max_internal_step),
        ];
        for (name, v) in positive {
            if v <= 0.0 {
                return Err(ParamError::new(name, format!("must be > 0, got {v}")));
            }
        }
        let non_negative = [
            ("leg_stiffness", self.leg_stiffness),
            ("leg_damping", self.leg_damping),
            ("backemf_damping", self.backemf_damping),
            ("endstop_stiffness", self.endstop_stiffness),
            ("endstop_damping", self.endstop_damping),
            ("leg_lower_mass", self.leg_lower_mass),
            ("leg_upper_mass", self.leg_upper_mass),
            ("leg_lower_com", self.leg_lower_com),
            ("leg_upper_com", self.leg_upper_com),
        ];
        for (name, v) in non_negative {
            if v < 0.0 {
                return Err(ParamError::new(name, format!("must be >= 0, got {v}")));
            }
        }
        let third = std::f64::consts::FRAC_PI_3;
        for (name, v) in [
            ("base_pair_half_angle", self.base_pair_half_angle),
            ("top_pair_half_angle", self.top_pair_half_angle),
        ] {
            if !(0.0..third).contains(&v) {
                return Err(ParamError::new(
                    name,
                    format!("must lie in [0, pi/3) rad so the joint pairs do not overlap, got {v}"),
                ));
            }
        }
        let (ixx, iyy, izz) = (self.inertia_xx, self.inertia_yy, self.inertia_zz);
        let slack = 1e-12 * (ixx + iyy + izz);
        for (name, big, a, b) in [
            ("inertia_xx", ixx, iyy, izz),
            ("inertia_yy", iyy, izz, ixx),
            ("inertia_zz", izz, ixx, iyy),
        ] {
            if big > a + b + slack {
                return Err(ParamError::new(
                    name,
                    format!(
                        "principal inertias must satisfy the triangle inequality \
                         (no rigid body has {name} = {big} > {a} + {b})"
                    ),
                ));
            }
        }
        let l0 = self.hexagon().nominal_leg_length();
        if l0.is_nan() || l0 <= 0.0 {
            return Err(ParamError::new(
                "height",
                "geometry gives a zero nominal leg length".to_string(),
            ));
        }
        if self.leg_stroke >= l0 {
            return Err(ParamError::new(
                "leg_stroke",
                format!(
                    "must be shorter than the nominal leg length {l0} m, got {}",
                    self.leg_stroke
                ),
            ));
        }
        Ok(())
    }
}
