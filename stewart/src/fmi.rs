//! The platform parameters as FMI variables: the same names, units and defaults in the plant
//! and in every controller that computes its decoupling from them.

use crate::decoupling::NominalGeometry;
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

/// Handles of the nominal leg geometry, calculated parameters (see [`NominalGeometry`]):
/// `nominal_leg_length_i` (m), `nominal_leg_direction_i_x|y|z` (1), `nominal_h_p_r_c` and
/// `nominal_b_r_c` (row r = DOF x y z rx ry rz as 1..6, column c = leg 1..6).
#[derive(Clone)]
pub struct NominalGeometryVars {
    length: [Real; 6],
    direction: [[Real; 3]; 6],
    h_p: [[Real; 6]; 6],
    b: [[Real; 6]; 6],
}

const DOF_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

impl NominalGeometryVars {
    /// Declares the 90 calculated parameters.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let mut c = |name: String, unit: &str, desc: String| {
            t.real(Var::calculated_parameter(&name).unit(unit).describe(&desc))
        };
        let length = std::array::from_fn(|i| {
            c(
                format!("nominal_leg_length_{}", i + 1),
                "m",
                format!("Length of leg {} at the nominal pose", i + 1),
            )
        });
        let direction = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                c(
                    format!("nominal_leg_direction_{}_{}", i + 1, ["x", "y", "z"][k]),
                    "1",
                    format!(
                        "Unit direction of leg {} (base joint to top joint) at the nominal pose, {} component in O",
                        i + 1,
                        ["x", "y", "z"][k]
                    ),
                )
            })
        });
        let h_p = std::array::from_fn(|r| {
            std::array::from_fn(|col| {
                c(
                    format!("nominal_h_p_{}_{}", r + 1, col + 1),
                    if r < 3 { "1" } else { "m" },
                    format!(
                        "H_p (eq. 7) at the nominal pose: row {} ({}), column {} (leg {}): [tau_i; p_i x tau_i]",
                        r + 1,
                        DOF_NAMES[r],
                        col + 1,
                        col + 1
                    ),
                )
            })
        });
        let b = std::array::from_fn(|r| {
            std::array::from_fn(|col| {
                c(
                    format!("nominal_b_{}_{}", r + 1, col + 1),
                    if r < 3 { "1/kg" } else { "1/(kg.m)" },
                    format!(
                        "Decoupling matrix B = J_p^-1 H_p at the nominal pose: row {} ({}), column {} (leg {})",
                        r + 1,
                        DOF_NAMES[r],
                        col + 1,
                        col + 1
                    ),
                )
            })
        });
        Self {
            length,
            direction,
            h_p,
            b,
        }
    }

    /// Writes the values (plain stores: fine on any call path).
    pub fn write(&self, v: &mut Values, g: &NominalGeometry) {
        for i in 0..6 {
            v[self.length[i]] = g.leg_length[i];
            for k in 0..3 {
                v[self.direction[i][k]] = g.leg_direction[i][k];
            }
            for r in 0..6 {
                v[self.h_p[r][i]] = g.h_p[(r, i)];
                v[self.b[r][i]] = g.b[(r, i)];
            }
        }
    }
}
