//! Joint layout of the 6-6 semi-regular hexagon (`docs/parameters.md`, "Geometry").
//!
//! Base joint pairs are centred at 0°, 120°, 240°, each joint ±γ_b around its pair centre; top
//! joint pairs are centred at 60°, 180°, 300°, ±γ_p. Leg 2k joins base angle 120k+γ_b to top angle
//! 120k+60−γ_p; leg 2k+1 joins base angle 120k+120−γ_b to top angle 120k+60+γ_p (k = 0, 1, 2).
//! Legs are numbered 0..5 here and 1..6 in the FMU variable names.
//!
//! Frames: `b_i` is in the base frame B (origin at the centre of the base joint circle, joint
//! plane z = 0). `p_i` is in the payload frame P, whose origin is the payload's centre of mass;
//! the top joint plane lies `com_height` *below* the COM, so `p_i.z = −com_height`. At the nominal
//! pose P is aligned with O and the COM sits at (0, 0, height + com_height) in O.

use nalgebra::Vector3;

pub use crate::hexagon::LEG_COUNT;
use crate::params::{ParamError, PlatformParams};

/// Joint positions and nominal configuration, computed once from the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Base joint centres `b_i` in frame B, m.
    pub base_joints: [Vector3<f64>; LEG_COUNT],
    /// Top joint centres `p_i` in frame P (relative to the payload COM), m.
    pub top_joints: [Vector3<f64>; LEG_COUNT],
    /// Nominal position of the payload COM in O, m.
    pub nominal_com: Vector3<f64>,
    /// Leg lengths at the nominal pose (payload and base at nominal), m.
    pub nominal_lengths: [f64; LEG_COUNT],
}

impl Geometry {
    /// Build the joint layout. Validates the parameters first.
    pub fn new(p: &PlatformParams) -> Result<Self, ParamError> {
        p.validate()?;
        Ok(Self::from_params_unchecked(p))
    }

    /// Joint angles (base, top) of leg `i`, rad, counter-clockwise about +z from +x.
    #[must_use]
    pub fn joint_angles(p: &PlatformParams, leg: usize) -> (f64, f64) {
        p.hexagon().joint_angles(leg)
    }

    pub(crate) fn from_params_unchecked(p: &PlatformParams) -> Self {
        let mut base_joints = [Vector3::zeros(); LEG_COUNT];
        let mut top_joints = [Vector3::zeros(); LEG_COUNT];
        let mut nominal_lengths = [0.0; LEG_COUNT];
        let nominal_com = Vector3::new(0.0, 0.0, p.height + p.com_height);
        for i in 0..LEG_COUNT {
            let (ab, ap) = Self::joint_angles(p, i);
            base_joints[i] = Vector3::new(
                p.base_joint_radius * ab.cos(),
                p.base_joint_radius * ab.sin(),
                0.0,
            );
            top_joints[i] = Vector3::new(
                p.top_joint_radius * ap.cos(),
                p.top_joint_radius * ap.sin(),
                -p.com_height,
            );
            nominal_lengths[i] = (nominal_com + top_joints[i] - base_joints[i]).norm();
        }
        Self {
            base_joints,
            top_joints,
            nominal_com,
            nominal_lengths,
        }
    }
}
