//! The motion of the platform's base frame B, which is bolted to the bus, in the platform's
//! terms (`docs/interface.md`): B's pose deviation from nominal (the nominal B is O), the
//! velocity of B's origin and the bus's angular velocity, their time derivatives — all in O.
//!
//! With ρ = R (p_B − c), the arm from the centre of mass to B's origin in O:
//!
//! ```text
//! x_B = r + ρ,   R_B = R R_SB,   v_B = v + ω × ρ,   a_B = a + α × ρ + ω × (ω × ρ),
//! ω_B = ω,       α_B = α.
//! ```
//!
//! Nothing is linearised: the base attitude is the exact rotation vector of R_B, and the
//! centripetal term is kept.

use crate::body::{Acceleration, Bus};
use nalgebra::Vector3;
use stewart::rotation::log_quat;

/// `[x y z, rx ry rz]`.
pub type Six = [f64; 6];

fn cat(a: &Vector3<f64>, b: &Vector3<f64>) -> Six {
    [a.x, a.y, a.z, b.x, b.y, b.z]
}

impl Bus {
    /// Arm from the centre of mass to B's origin, in O.
    #[must_use]
    pub fn mount_arm_in_o(&self) -> Vector3<f64> {
        self.state.attitude * self.mount_arm
    }

    /// B's pose deviation: origin in O (m) and rotation vector of its attitude (rad).
    #[must_use]
    pub fn base_pose(&self) -> Six {
        let s = &self.state;
        let x = s.position + self.mount_arm_in_o();
        cat(&x, &log_quat(&(s.attitude * self.mount_attitude)))
    }

    /// Velocity of B's origin (m/s) and angular velocity (rad/s), in O.
    #[must_use]
    pub fn base_velocity(&self) -> Six {
        let w = self.angular_velocity();
        cat(&(self.state.velocity + w.cross(&self.mount_arm_in_o())), &w)
    }

    /// Acceleration of B's origin (m/s²) and angular acceleration (rad/s²), in O, for the
    /// accelerations `acc` of the centre of mass (from [`Bus::acceleration`]).
    #[must_use]
    pub fn base_acceleration(&self, acc: &Acceleration) -> Six {
        let w = self.angular_velocity();
        let rho = self.mount_arm_in_o();
        let a = acc.linear + acc.angular.cross(&rho) + w.cross(&w.cross(&rho));
        cat(&a, &acc.angular)
    }

    /// The bus's own pose: centre of mass in O (m) and rotation vector of S's attitude (rad).
    #[must_use]
    pub fn com_pose(&self) -> Six {
        let s = &self.state;
        cat(&s.position, &log_quat(&s.attitude))
    }

    /// The bus's own velocity: centre of mass (m/s) and angular velocity (rad/s), in O.
    #[must_use]
    pub fn com_velocity(&self) -> Six {
        cat(&self.state.velocity, &self.angular_velocity())
    }
}
