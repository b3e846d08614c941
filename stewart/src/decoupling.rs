//! Decoupling matrix of the LADRC controller (paper eqs. 21–24, `docs/parameters.md`, "LADRC").
//!
//! At the nominal pose (payload and base nominal, at rest) the payload EOM reads
//! `J_p ẍ = H_p F_a + …`, so the control matrix is `B = J_p⁻¹ H_p` and the controller applies
//! `F_a = B⁻¹ U` to make every channel a unit-gain double integrator (b0 = 1). DOF order
//! `x y z rx ry rz`, rotations with components in O; columns in leg order 1..6.

use nalgebra::Matrix6;

use crate::dynamics::{BaseMotion, BodyState, Model};
use crate::params::{ParamError, PlatformParams};

/// Smallest accepted ratio of the extreme singular values of H_p at the nominal pose.
const MIN_CONDITION: f64 = 1e-9;

fn nominal(p: &PlatformParams) -> Result<(Model, BodyState), ParamError> {
    let model = Model::new(p)?;
    let s = BodyState {
        position: model.geometry().nominal_com,
        velocity: nalgebra::Vector3::zeros(),
        attitude: nalgebra::UnitQuaternion::identity(),
        angular_velocity: nalgebra::Vector3::zeros(),
    };
    Ok((model, s))
}

/// Generalised mass J_p at the nominal pose (kg, kg·m; includes the leg inertia when the legs
/// have mass).
pub fn nominal_generalized_mass(p: &PlatformParams) -> Result<Matrix6<f64>, ParamError> {
    let (model, s) = nominal(p)?;
    Ok(model.generalized_mass(&s, &BaseMotion::at_rest()))
}

/// H_p of eq. (7) at the nominal pose (columns `[τ_i; p_i × τ_i]`).
pub fn nominal_h_p(p: &PlatformParams) -> Result<Matrix6<f64>, ParamError> {
    let (model, s) = nominal(p)?;
    Ok(model.leg_kinematics(&s, &BaseMotion::at_rest()).h_p())
}

/// The control matrix `B = J_p⁻¹ H_p` at the nominal pose.
///
/// Fails if the parameters are invalid or the geometry is singular (H_p not invertible, so no
/// `B⁻¹` exists).
pub fn decoupling_matrix(p: &PlatformParams) -> Result<Matrix6<f64>, ParamError> {
    let h = nominal_h_p(p)?;
    let sv = h.singular_values();
    let (mx, mn) = (sv.max(), sv.min());
    if mn.is_nan() || mn <= MIN_CONDITION * mx {
        return Err(ParamError::new(
            "base_pair_half_angle/top_pair_half_angle",
            format!(
                "the leg layout is singular at the nominal pose (H_p singular values {mn:e}..{mx:e})"
            ),
        ));
    }
    let j = nominal_generalized_mass(p)?;
    let Some(chol) = j.cholesky() else {
        return Err(ParamError::new(
            "mass",
            "generalised mass is not positive definite",
        ));
    };
    Ok(chol.solve(&h))
}

/// `B⁻¹ = H_p⁻¹ J_p` at the nominal pose (what the controller multiplies U with).
pub fn inverse_decoupling_matrix(p: &PlatformParams) -> Result<Matrix6<f64>, ParamError> {
    let b = decoupling_matrix(p)?;
    b.try_inverse().ok_or_else(|| {
        ParamError::new(
            "base_pair_half_angle/top_pair_half_angle",
            "decoupling matrix is singular",
        )
    })
}

/// The leg geometry a controller designer needs, at the nominal pose (payload and base
/// nominal, at rest): what the plant and controller FMUs expose as calculated parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalGeometry {
    /// Leg lengths between the joint centres, m.
    pub leg_length: [f64; 6],
    /// Unit leg directions τ_i (base joint → top joint), components in O.
    pub leg_direction: [[f64; 3]; 6],
    /// H_p of eq. (7): column i = [τ_i; p_i × τ_i] (rows 4–6 in m).
    pub h_p: Matrix6<f64>,
    /// B = J_p⁻¹ H_p (rows 1–3 in 1/kg, rows 4–6 in 1/(kg·m)); NaN where the layout is
    /// singular ([`decoupling_matrix`] fails: no controller can decouple it).
    pub b: Matrix6<f64>,
}

/// [`NominalGeometry`] of a platform.
pub fn nominal_geometry(p: &PlatformParams) -> Result<NominalGeometry, ParamError> {
    let (model, s) = nominal(p)?;
    let k = model.leg_kinematics(&s, &BaseMotion::at_rest());
    Ok(NominalGeometry {
        leg_length: k.length,
        leg_direction: k.direction.map(|d| [d.x, d.y, d.z]),
        h_p: k.h_p(),
        b: decoupling_matrix(p).unwrap_or_else(|_| Matrix6::from_element(f64::NAN)),
    })
}
