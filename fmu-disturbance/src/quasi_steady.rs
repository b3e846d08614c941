//! Quasi-steady bus acceleration: atmospheric drag (with its once-per-orbit variation),
//! constant thrust, slow attitude manoeuvres. Along a fixed unit direction `d` of O the bus
//! (base) acceleration is, for τ = t − t0 ≥ 0,
//!
//! ```text
//! a(τ) = L · ( r(τ) + ε · sin(Ω τ + φ) ),   r(τ) = min(τ / D, 1)   (r = 1 for D = 0),
//! ```
//!
//! with L the level (m/s²), D the ramp duration, ε the relative orbital variation of the drag
//! (density bulge: day/night side), Ω = 2π / P_orbit and φ its phase. The base is at rest
//! before t0 (pose, velocity and acceleration zero) and the velocity and pose are the exact
//! integrals of a(τ) from rest at t0:
//!
//! ```text
//! ramp  (τ < D): v = L τ²/(2D),               p = L τ³/(6D)
//! ramp  (τ ≥ D): v = L (τ − D/2),             p = L (D²/6 + D (τ − D)/2 + (τ − D)²/2)
//! orbit term:    v = L ε (cos φ − cos(Ωτ+φ))/Ω,  p = L ε (τ cos φ/Ω + (sin φ − sin(Ωτ+φ))/Ω²)
//! ```
//!
//! So the pose grows as ½·L·τ² without bound: a quasi-steady acceleration is what a
//! stroke-centring loop of the controller has to follow (an inertially held payload leaves
//! its ±10 mm stroke at 1 µg after about 45 s). Translation only: the drag force acts through
//! the bus centre of mass, so the bus does not rotate and every point of it, the base frame
//! included, has the same acceleration.
//!
//! As a bus wrench ([`crate::bus_wrench`]) the same source is the force `m_bus · a(t) · d`
//! through the bus centre of mass (no torque): a free SpacecraftBus of mass `bus_mass` then
//! accelerates at a(t) when the payload's suspension carries no load.

use crate::params::DisturbanceParams;
use std::f64::consts::PI;

/// The quasi-steady acceleration source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiSteadySource {
    /// Level L, m/s².
    pub level: f64,
    /// Unit direction d in O.
    pub direction: [f64; 3],
    /// Start time t0, s.
    pub start_time: f64,
    /// Ramp duration D, s (0: a step at t0).
    pub ramp_duration: f64,
    /// Relative amplitude ε of the once-per-orbit variation.
    pub orbit_variation: f64,
    /// Orbital angular rate Ω = 2π / P, rad/s.
    pub orbit_rate: f64,
    /// Phase φ of the variation at t0, rad.
    pub orbit_phase: f64,
}

impl QuasiSteadySource {
    /// Builds the source from validated parameters (the direction is normalised).
    #[must_use]
    pub fn new(p: &DisturbanceParams) -> Self {
        Self {
            level: p.quasi_steady_level,
            direction: crate::bus::normalize(&p.quasi_steady_direction),
            start_time: p.quasi_steady_start_time,
            ramp_duration: p.quasi_steady_ramp_duration,
            orbit_variation: p.quasi_steady_orbit_variation,
            orbit_rate: 2.0 * PI / p.quasi_steady_orbit_period,
            orbit_phase: p.quasi_steady_orbit_phase,
        }
    }

    /// The scalar (pose, velocity, acceleration) along the direction at time `t`, m, m/s, m/s².
    #[must_use]
    pub fn along(&self, t: f64) -> (f64, f64, f64) {
        let tau = t - self.start_time;
        if !(tau >= 0.0) {
            return (0.0, 0.0, 0.0);
        }
        let d = self.ramp_duration;
        let (mut p, mut v, mut a) = if d > 0.0 && tau < d {
            (tau * tau * tau / (6.0 * d), tau * tau / (2.0 * d), tau / d)
        } else {
            let s = tau - d;
            (d * d / 6.0 + 0.5 * d * s + 0.5 * s * s, 0.5 * d + s, 1.0)
        };
        if self.orbit_variation != 0.0 {
            let (w, e, ph) = (self.orbit_rate, self.orbit_variation, self.orbit_phase);
            let (s0, c0) = ph.sin_cos();
            let (s, c) = (w * tau + ph).sin_cos();
            a += e * s;
            v += e * (c0 - c) / w;
            p += e * (tau * c0 / w + (s0 - s) / (w * w));
        }
        (self.level * p, self.level * v, self.level * a)
    }

    /// Adds the base pose, velocity and acceleration at time `t` to the accumulators.
    #[inline]
    pub fn add_at(&self, t: f64, pos: &mut [f64; 6], vel: &mut [f64; 6], acc: &mut [f64; 6]) {
        let (p, v, a) = self.along(t);
        for k in 0..3 {
            pos[k] += p * self.direction[k];
            vel[k] += v * self.direction[k];
            acc[k] += a * self.direction[k];
        }
    }

    /// The force on a bus of mass `bus_mass` (kg) at time `t`, N, in O: `m · a(t) · d`.
    #[must_use]
    pub fn force_at(&self, t: f64, bus_mass: f64) -> [f64; 3] {
        let a = self.along(t).2 * bus_mass;
        [
            a * self.direction[0],
            a * self.direction[1],
            a * self.direction[2],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::MICRO_G;

    fn source(ramp: f64, eps: f64) -> QuasiSteadySource {
        QuasiSteadySource {
            level: MICRO_G,
            direction: crate::bus::normalize(&[1.0, 2.0, -0.5]),
            start_time: 3.0,
            ramp_duration: ramp,
            orbit_variation: eps,
            orbit_rate: 2.0 * PI / 5400.0,
            orbit_phase: 0.7,
        }
    }

    /// Velocity and pose are the integrals of the acceleration: checked against a fine
    /// trapezoidal integration of a(t) (and of v(t)) from rest, over two orbits.
    #[test]
    fn derivatives_are_exact_integrals() {
        for (ramp, eps) in [(0.0, 0.0), (400.0, 0.0), (250.0, 0.3), (0.0, -0.5)] {
            let s = source(ramp, eps);
            let h = 0.01;
            let (mut vi, mut pi) = (0.0, 0.0);
            // From rest at t0, where a already has its (step) value.
            let (_, mut v_prev, mut a_prev) = s.along(s.start_time);
            let mut worst_v: f64 = 0.0;
            let mut worst_p: f64 = 0.0;
            let n = (2.0 * 5400.0 / h) as usize;
            for k in 1..=n {
                let t = s.start_time + k as f64 * h;
                let (p, v, a) = s.along(t);
                vi += 0.5 * h * (a_prev + a);
                pi += 0.5 * h * (v_prev + v);
                (a_prev, v_prev) = (a, v);
                worst_v = worst_v.max((vi - v).abs() / v.abs().max(1e-12));
                if t > s.start_time + 10.0 {
                    worst_p = worst_p.max((pi - p).abs() / p.abs());
                }
            }
            assert!(
                worst_v < 2e-4 && worst_p < 2e-4,
                "ramp {ramp} eps {eps}: {worst_v} {worst_p}"
            );
        }
    }

    #[test]
    fn constant_level_and_rest_before_start() {
        let s = source(0.0, 0.0);
        assert_eq!(s.along(2.999), (0.0, 0.0, 0.0));
        let (p, v, a) = s.along(3.0 + 45.0);
        assert_eq!(a, MICRO_G);
        assert!((v - MICRO_G * 45.0).abs() < 1e-18);
        // ½ a t²: 9.9 mm after 45 s at 1 µg (the stroke an inertially held payload uses up).
        assert!((p - 0.5 * MICRO_G * 45.0 * 45.0).abs() < 1e-15);
        assert!((p - 9.93e-3).abs() < 1e-5);
        let (mut pos, mut vel, mut acc) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        s.add_at(48.0, &mut pos, &mut vel, &mut acc);
        let n = (acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]).sqrt();
        assert!((n - MICRO_G).abs() < 1e-20 && acc[3..] == [0.0; 3]);
        assert!((acc[1] / acc[0] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ramp_is_continuous_and_orbit_term_has_its_period() {
        let s = source(100.0, 0.0);
        let (p1, v1, a1) = s.along(3.0 + 100.0 - 1e-9);
        let (p2, v2, a2) = s.along(3.0 + 100.0);
        // 1 ns before the end of the ramp: every value within 1e-9 s times its derivative.
        assert!((a1 - a2).abs() < 1e-10 * a2 && (v1 - v2).abs() < 1e-10 * v2);
        assert!((p1 - p2).abs() < 1e-10 * p2);
        assert!((s.along(53.0).2 - 0.5 * MICRO_G).abs() < 1e-20);
        let s = source(0.0, 0.2);
        let a0 = s.along(100.0).2;
        let a1 = s.along(100.0 + 5400.0).2;
        assert!((a0 - a1).abs() < 1e-15 * MICRO_G.max(1.0));
        let amax = (0..5400)
            .map(|k| s.along(3.0 + k as f64).2)
            .fold(0.0, f64::max);
        assert!((amax - 1.2 * MICRO_G).abs() < 1e-3 * MICRO_G);
    }
}
