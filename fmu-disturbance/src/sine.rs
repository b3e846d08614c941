//! Sinusoidal base motion (the paper's test): one DOF of the base follows
//!
//! ```text
//! q(t) = A sin(ω (t − t0) + φ),  q̇ = A ω cos(…),  q̈ = −A ω² sin(…)    for t ≥ t0,
//! ```
//!
//! and the base is at rest (all zero) before `t0`.

use crate::params::DisturbanceParams;

/// The base-sine source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineSource {
    /// Amplitude (m or rad).
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// DOF 0..5.
    pub dof: usize,
    /// Phase, rad.
    pub phase: f64,
    /// Start time, s.
    pub start_time: f64,
}

impl SineSource {
    /// Builds the source from validated parameters.
    pub fn new(p: &DisturbanceParams) -> Self {
        Self {
            // One unit per parameter: m for the translations, rad for the rotations.
            amplitude: if p.sine_dof < 3 {
                p.sine_amplitude
            } else {
                p.sine_rotation_amplitude
            },
            omega: p.sine_omega,
            dof: p.sine_dof.clamp(0, 5) as usize,
            phase: p.sine_phase,
            start_time: p.sine_start_time,
        }
    }

    /// Adds the base pose, velocity and acceleration at time `t` to the accumulators.
    #[inline]
    pub fn add_at(&self, t: f64, pos: &mut [f64; 6], vel: &mut [f64; 6], acc: &mut [f64; 6]) {
        if t < self.start_time {
            return;
        }
        let arg = self.omega * (t - self.start_time) + self.phase;
        let (s, c) = arg.sin_cos();
        pos[self.dof] += self.amplitude * s;
        vel[self.dof] += self.amplitude * self.omega * c;
        acc[self.dof] -= self.amplitude * self.omega * self.omega * s;
    }
}
