//! Where the discrete LADRC and PD designs are stable: the tuning check behind the FMUs'
//! warning (a tuning outside the range is legal, and only warned about).
//!
//! # The design loop
//!
//! Both controllers decouple the platform with F = B⁻¹U, B = J_p⁻¹H_p at the nominal pose, so
//! that each DOF is the double integrator ẍ = U (+ the disturbance) the laws are designed for.
//! Sampled at T with U held (zero-order hold) one channel is
//!
//! ```text
//! y+ = y + T v + T²/2 U,   v+ = v + T U
//! ```
//!
//! **LADRC.** In closed loop with the channel's discrete observer exactly as
//! [`crate::eso`] implements it (state p, y_held with the steady measurement gain m; law
//! U = (−k_p z1 − k_d z2 − z3)/b0, r = 0) the channel has six states (y, v, p, y_held). Its
//! one-sample matrix is identified by probing the controller's own [`EsoState`] update with
//! unit vectors (the loop is linear), and the design is stable when the spectral radius ρ of
//! that matrix is below 1. ρ depends only on θ_o = ω_o·T, θ_c = ω_c·T, ξ and b0 (b, the
//! channel's true gain, is 1 after decoupling).
//!
//! **PD.** U = −k_p y − k_d v with k_p = ω_c², k_d = 2ξω_c and the measured velocity gives the
//! 2×2 loop with characteristic polynomial z² − (2 − θ²/2 − 2ξθ) z + (1 − 2ξθ + θ²/2),
//! θ = ω_c·T. Jury's conditions: p(1) = θ² > 0; p(−1) = 4 − 4ξθ > 0 ⇔ θ < 1/ξ; |p(0)| < 1 ⇔
//! θ < 4ξ (p(0) > −1 always). Hence the closed form: stable ⇔ ω_c·T < min(1/ξ, 4ξ).
//!
//! # How this matches the real plant
//!
//! `cargo run --release -p maglev-analysis --bin stability-scan` scans the same boundary on
//! the exact lifted sampled-data loop of the platform's linearization (36 states, maglev and
//! elastic) and on this ideal plant; the README of this crate lists the measured boundaries.
//! The passive dynamics of both platforms are slow against 1/T (back-EMF damping, the elastic
//! legs' ≈ 100 rad/s), so the boundaries agree closely.

use crate::eso::{EsoDiscretisation, EsoState};
use crate::params::gains;
use nalgebra::{DMatrix, Matrix6};
use std::fmt;

/// A tuning outside the stable range of the discrete design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnstableTuning {
    /// Spectral radius of one closed-loop channel with the nominal decoupled plant (≥ 1).
    pub spectral_radius: f64,
    /// ω_o·T (LADRC only).
    pub theta_o: Option<f64>,
    /// ω_c·T.
    pub theta_c: f64,
    /// ξ.
    pub xi: f64,
    /// b0 (LADRC only).
    pub b0: Option<f64>,
}

impl fmt::Display for UnstableTuning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "tuning outside the stable range of the discrete design: "
        )?;
        if let Some(to) = self.theta_o {
            write!(f, "omega_o*T = {to}, ")?;
        }
        write!(f, "omega_c*T = {}, xi = {}", self.theta_c, self.xi)?;
        if let Some(b0) = self.b0 {
            write!(f, ", b0 = {b0}")?;
        }
        write!(
            f,
            " give a closed-loop spectral radius of {:.6} >= 1 with the decoupled platform \
             (each DOF a double integrator sampled at sample_period): the loop diverges \
             until the legs saturate at force_limit",
            self.spectral_radius
        )?;
        if self.theta_o.is_none() {
            write!(
                f,
                "; the PD is stable for omega_c*T < min(1/xi, 4 xi) = {:.4}",
                pd_stability_limit(self.xi)
            )?;
        }
        Ok(())
    }
}

/// Largest ω_c·T for which the discrete PD is stable: min(1/ξ, 4ξ) (module docs).
#[must_use]
pub fn pd_stability_limit(xi: f64) -> f64 {
    (1.0 / xi).min(4.0 * xi)
}

/// Spectral radius of the PD design loop (module docs).
#[must_use]
pub fn pd_spectral_radius(theta_c: f64, xi: f64) -> f64 {
    // z² − a z + c: roots from the quadratic formula.
    let a = 2.0 - 0.5 * theta_c * theta_c - 2.0 * xi * theta_c;
    let c = 1.0 - 2.0 * xi * theta_c + 0.5 * theta_c * theta_c;
    let disc = a * a - 4.0 * c;
    if disc >= 0.0 {
        let r = disc.sqrt();
        (0.5 * (a + r)).abs().max((0.5 * (a - r)).abs())
    } else {
        c.abs().sqrt()
    }
}

/// Check of a PD tuning: `Some` when it is outside the stable range.
#[must_use]
pub fn check_pd(theta_c: f64, xi: f64) -> Option<UnstableTuning> {
    let rho = pd_spectral_radius(theta_c, xi);
    (rho >= 1.0).then_some(UnstableTuning {
        spectral_radius: rho,
        theta_o: None,
        theta_c,
        xi,
        b0: None,
    })
}

/// One-sample matrix of a LADRC channel with the double integrator (state y, v, p0, p1, p2,
/// y_held), identified from the observer code itself.
#[must_use]
pub fn ladrc_channel_matrix(disc: &EsoDiscretisation, kp: f64, kd: f64) -> Matrix6<f64> {
    let t = disc.period();
    let b0 = disc.b0();
    let gain = disc.measurement_gain();
    let mut m = Matrix6::zeros();
    for j in 0..6 {
        let mut x = [0.0; 6];
        x[j] = 1.0;
        let (y, v) = (x[0], x[1]);
        let mut ch = EsoState {
            predicted: [x[2], x[3], x[4]],
            y_held: x[5],
            gain,
        };
        let d = ch.deviation(y);
        let u = (kp * (-y - d[0]) - kd * d[1] - d[2]) / b0;
        ch.advance(disc, y, u);
        let next = [
            y + t * v + 0.5 * t * t * u,
            v + t * u,
            ch.predicted[0],
            ch.predicted[1],
            ch.predicted[2],
            ch.y_held,
        ];
        for (r, value) in next.iter().enumerate() {
            m[(r, j)] = *value;
        }
    }
    m
}

/// Spectral radius of the LADRC design loop (module docs).
#[must_use]
pub fn ladrc_spectral_radius(disc: &EsoDiscretisation, kp: f64, kd: f64) -> f64 {
    let m = ladrc_channel_matrix(disc, kp, kd);
    spectral_radius(&DMatrix::from_fn(6, 6, |r, c| m[(r, c)]))
}

/// Spectral radius ρ(M) = lim ‖M^n‖^{1/n} by 60 normalised squarings (n = 2⁶⁰): a fixed,
/// small amount of work that always terminates (an eigenvalue solver's QR iteration need not
/// converge in a bounded number of steps on the nearly defective matrices of a fast
/// observer). Jordan blocks of size m bias the estimate by a factor n^{(m−1)/n} — 1 + 1e-16
/// here — and rounding in the squarings by a few ulps of ln ρ per squaring, so the result is
/// good to ~1e-12 relative: ample for telling ρ < 1 from ρ ≥ 1 outside a hair's breadth.
#[must_use]
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    let mut b = m.clone();
    // M^(2^j) = e^{log_scale} · B with ‖B‖ = 1.
    let mut log_scale = 0.0f64;
    let mut n = 1.0f64;
    let norm = |b: &DMatrix<f64>| b.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let s = norm(&b);
    if !(s > 0.0 && s.is_finite()) {
        return if s == 0.0 { 0.0 } else { f64::NAN };
    }
    b /= s;
    log_scale += s.ln();
    for _ in 0..60 {
        b = &b * &b;
        let s = norm(&b);
        if s == 0.0 {
            return 0.0; // nilpotent
        }
        b /= s;
        log_scale = 2.0 * log_scale + s.ln();
        n *= 2.0;
    }
    (log_scale / n).exp()
}

/// Check of a LADRC tuning: `Some` when it is outside the stable range.
#[must_use]
pub fn check_ladrc(disc: &EsoDiscretisation, omega_c: f64, xi: f64) -> Option<UnstableTuning> {
    let (kp, kd) = gains(omega_c, xi);
    let rho = ladrc_spectral_radius(disc, kp, kd);
    // A NaN radius (never expected from finite matrices) counts as unstable: warn rather
    // than stay silent.
    (rho.is_nan() || rho >= 1.0).then_some(UnstableTuning {
        spectral_radius: rho,
        theta_o: Some(disc.omega_o() * disc.period()),
        theta_c: omega_c * disc.period(),
        xi,
        b0: Some(disc.b0()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectral_radius_by_squaring() {
        // a rotation scaled by 0.9 (complex pair), a Jordan block at 0.95, a nilpotent part
        let (c, s) = (0.6f64, 0.8f64);
        let m = DMatrix::from_row_slice(
            5,
            5,
            &[
                0.9 * c,
                -0.9 * s,
                0.0,
                0.0,
                0.0, //
                0.9 * s,
                0.9 * c,
                0.0,
                0.0,
                0.0, //
                0.0,
                0.0,
                0.95,
                1.0,
                0.0, //
                0.0,
                0.0,
                0.0,
                0.95,
                0.0, //
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        assert!(
            (spectral_radius(&m) - 0.95).abs() < 1e-12,
            "{}",
            spectral_radius(&m)
        );
        assert!((spectral_radius(&(m * 2.0)) - 1.9).abs() < 1e-12);
        assert_eq!(spectral_radius(&DMatrix::zeros(3, 3)), 0.0);
        let nil = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        assert_eq!(spectral_radius(&nil), 0.0);
    }

    #[test]
    fn pd_closed_form_boundary() {
        for xi in [0.3, 0.7, 1.0, 2.0] {
            let lim = pd_stability_limit(xi);
            assert!(pd_spectral_radius(lim * 0.999, xi) < 1.0, "xi {xi}");
            assert!(pd_spectral_radius(lim * 1.001, xi) > 1.0, "xi {xi}");
        }
        assert!(check_pd(100.0 * 1e-4, 1.0).is_none());
        assert!(check_pd(1.2, 1.0).is_some());
    }

    #[test]
    fn paper_tuning_is_stable_and_its_radius_matches_the_design_poles() {
        let disc = EsoDiscretisation::new(1000.0, 1e-4, 1.0).unwrap();
        let (kp, kd) = gains(100.0, 1.0);
        let rho = ladrc_spectral_radius(&disc, kp, kd);
        // With b0 = b the observer and the control poles separate: the slowest are the
        // double control pole e^{−ω_c T}.
        let design = (-100.0f64 * 1e-4).exp();
        println!("rho = {rho}, e^(-omega_c T) = {design}");
        assert!(
            rho < 1.0 && (rho - design).abs() < 1e-3,
            "{rho} vs {design}"
        );
        assert!(check_ladrc(&disc, 100.0, 1.0).is_none());
    }
}
