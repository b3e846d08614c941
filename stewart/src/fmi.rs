//! The platform parameters as FMI variables: the same names, units and defaults in the plant
//! and in every controller that computes its decoupling from them.

use crate::params::PARAMETER_NAMES;
use crate::PlatformParams;
use fmu_export::{ModelError, Real, TableBuilder, Values, Var};

/// Unit and description of each platform parameter, in `PARAMETER_NAMES` order.
pub const PARAMETER_UNITS: [(&str, &str); 24] = [
    ("m", "Radius of the base joint circle"),
    ("m", "Radius of the top joint circle"),
    ("rad", "Half-separation of each base joint pair"),
    ("rad", "Half-separation of each top joint pair"),
    ("m", "Joint plane to joint plane at the nominal pose"),
    ("kg", "Mass of payload + top platform"),
    ("kg.m2", "Inertia about the centre of mass, in P"),
    ("kg.m2", "Inertia about the centre of mass, in P"),
    ("kg.m2", "Inertia about the centre of mass, in P"),
    ("m", "Centre of mass above the top joint plane"),
    ("N/m", "Axial stiffness of each leg (0: maglev)"),
    (
        "N.s/m",
        "Axial damper of each leg, in parallel with the stiffness",
    ),
    ("N.s/m", "Back-EMF damping of each actuator (eq. 8)"),
    ("m", "Stroke half-range around the nominal leg length"),
    ("N/m", "End-stop contact stiffness (0 disables the stops)"),
    ("N.s/m", "End-stop contact damping"),
    ("kg", "Lower leg part mass (0: massless legs)"),
    ("kg", "Upper leg part mass (0: massless legs)"),
    ("m", "Lower part's centre from the base joint"),
    ("m", "Upper part's centre from the top joint"),
    ("m/s2", "Gravity in O"),
    ("m/s2", "Gravity in O"),
    ("m/s2", "Gravity in O"),
    ("s", "Longest internal integration step"),
];

/// Handles of the 24 platform parameters.
#[derive(Clone)]
pub struct PlatformParameterVars(pub [Real; 24]);

impl PlatformParameterVars {
    /// Declares the parameters with the defaults of `docs/parameters.md`.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let d = PlatformParams::default();
        Self(std::array::from_fn(|i| {
            let name = PARAMETER_NAMES[i];
            let (unit, desc) = PARAMETER_UNITS[i];
            let mut v = Var::parameter(name, d.get(name).unwrap_or(0.0))
                .unit(unit)
                .describe(desc);
            // Physical signs; the core's validate() checks the finer conditions.
            if !name.starts_with("gravity") && name != "com_height" {
                v = v.min(0.0);
            }
            t.real(v)
        }))
    }

    /// Reads and validates the parameter set.
    pub fn read(&self, v: &Values) -> Result<PlatformParams, ModelError> {
        let mut p = PlatformParams::default();
        for (i, name) in PARAMETER_NAMES.iter().enumerate() {
            p.set(name, v[self.0[i]]).map_err(|e| {
                ModelError::new(format!("parameter {}: {}", e.parameter, e.message))
            })?;
        }
        p.validate()
            .map_err(|e| ModelError::new(format!("parameter {}: {}", e.parameter, e.message)))?;
        Ok(p)
    }
}
