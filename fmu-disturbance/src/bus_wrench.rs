//! The wrench that the force sources apply to the spacecraft bus, for a free-bus system (the
//! `SpacecraftBus` FMU) instead of the built-in rigid bus of [`crate::bus`].
//!
//! Outputs `bus_fx bus_fy bus_fz` (N) and `bus_tx bus_ty bus_tz` (N·m): the resultant force on
//! the bus and its torque about the bus centre of mass, components in the bus axes (the axes of
//! `rwa_axis_*`, `rwa_mount_*`, `flutter_k_direction_*` and `flutter_k_attach_*`, which are O's
//! for the built-in bus). Wired to a SpacecraftBus's `extk_fx … extk_tz` with `extk_point_*` at
//! its centre of mass (`com_*`).
//!
//! Sources:
//! - the reaction wheel on the bus (not `rwa_on_payload`): each harmonic line of the empirical
//!   model, F = C Ω² (cos φ e₁ + sin φ e₂) (radial), C Ω² cos φ n (axial), torque
//!   C Ω² (cos φ e₁ + sin φ e₂) (radial torque), φ = h θ(t) + α, at `rwa_mount_*`: torque
//!   T + r × F about the centre of mass;
//! - each flutter mode: F = −m_e q̈ d at `flutter_k_attach_*`, with the mode's state at the
//!   current sample;
//! - thermal snaps act through the flutter modes (they kick q̇ or move u), so they are in the
//!   flutter force at the array's attachment points;
//! - the quasi-steady acceleration ([`crate::quasi_steady`]: drag, thrust) as the force
//!   `bus_mass · a(t) · d` through the centre of mass (no torque).
//!
//! The base sine and the broadband random source prescribe motion, not force: they are not in
//! this wrench. The wheel and the array are driven by their own models only (the bus's motion
//! does not feed back into them), as in the built-in bus. Everything is evaluated where the
//! other outputs are (analytic sources at t, stateful ones at the current sample), so with the
//! built-in bus's mass properties a_C = F/m and α = I⁻¹τ reproduce its base acceleration at
//! constant wheel speed (the test below).

use crate::bus::cross;
use crate::disturbance::Disturbance;
use crate::flutter::{Flutter, ModeState};
use crate::params::{DisturbanceParams, MAX_FLUTTER_MODES};
use crate::quasi_steady::QuasiSteadySource;
use crate::reaction_wheel::{LineKind, WheelSpeedProfile, MAX_LINES};

/// Output names, in [`BusWrench::at`] order.
pub const BUS_WRENCH_NAMES: [&str; 6] =
    ["bus_fx", "bus_fy", "bus_fz", "bus_tx", "bus_ty", "bus_tz"];
/// Output units, same order.
pub const BUS_WRENCH_UNITS: [&str; 6] = ["N", "N", "N", "N.m", "N.m", "N.m"];

/// One wheel line: wrench about the centre of mass per Ω² of its cos φ and sin φ parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct WrenchLine {
    harmonic: f64,
    phase: f64,
    cos: [f64; 6],
    sin: [f64; 6],
}

/// A flutter mode's wrench about the centre of mass per unit q̈: −m_e (d, r × d).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ModeWrench {
    active: bool,
    per_qdd: [f64; 6],
}

/// The bus-wrench evaluator of one Disturbance (precomputed, no allocation at run time).
#[derive(Debug, Clone)]
pub struct BusWrench {
    profile: Option<WheelSpeedProfile>,
    lines: [WrenchLine; MAX_LINES],
    n_lines: usize,
    flutter: Flutter,
    modes: [ModeWrench; MAX_FLUTTER_MODES],
    quasi_steady: Option<QuasiSteadySource>,
    bus_mass: f64,
}

/// `[f, t + r × f]`.
fn about_com(r: &[f64; 3], f: &[f64; 3], t: &[f64; 3]) -> [f64; 6] {
    let rf = cross(r, f);
    [f[0], f[1], f[2], t[0] + rf[0], t[1] + rf[1], t[2] + rf[2]]
}

impl BusWrench {
    /// The evaluator for the sources of `d` (built from validated `p`).
    #[must_use]
    pub fn new(p: &DisturbanceParams, d: &Disturbance) -> Self {
        let mut w = Self {
            profile: None,
            lines: [WrenchLine::default(); MAX_LINES],
            n_lines: 0,
            flutter: Flutter::new(p, d.bus()),
            modes: [ModeWrench::default(); MAX_FLUTTER_MODES],
            quasi_steady: d.quasi_steady().copied(),
            bus_mass: p.bus_mass,
        };
        if let Some(wheel) = d.reaction_wheel().filter(|w| !w.on_payload) {
            w.profile = Some(wheel.profile);
            let (e1, e2, n) = (wheel.radial_basis.0, wheel.radial_basis.1, wheel.axis);
            for line in wheel.lines() {
                let c = line.coefficient;
                let s = |v: &[f64; 3]| [c * v[0], c * v[1], c * v[2]];
                let z = [0.0; 3];
                let r = &p.rwa_mount;
                let (cos, sin) = match line.kind {
                    LineKind::RadialForce => (about_com(r, &s(&e1), &z), about_com(r, &s(&e2), &z)),
                    LineKind::AxialForce => (about_com(r, &s(&n), &z), [0.0; 6]),
                    LineKind::RadialTorque => {
                        (about_com(r, &z, &s(&e1)), about_com(r, &z, &s(&e2)))
                    }
                };
                w.lines[w.n_lines] = WrenchLine {
                    harmonic: line.harmonic,
                    phase: line.phase,
                    cos,
                    sin,
                };
                w.n_lines += 1;
            }
        }
        for (m, mw) in w.modes.iter_mut().enumerate() {
            let q = &p.flutter[m];
            if !w.flutter.modes[m].active {
                continue;
            }
            let d = crate::bus::normalize(&q.direction);
            let f = [
                -q.modal_mass * d[0],
                -q.modal_mass * d[1],
                -q.modal_mass * d[2],
            ];
            *mw = ModeWrench {
                active: true,
                per_qdd: about_com(&q.attach, &f, &[0.0; 3]),
            };
        }
        w
    }

    /// The wrench on the bus at time `t` with the flutter modes in state `flutter` (the
    /// Disturbance's state at its current sample): `[fx fy fz tx ty tz]`.
    #[must_use]
    pub fn at(&self, t: f64, flutter: &[ModeState; MAX_FLUTTER_MODES]) -> [f64; 6] {
        let mut out = [0.0; 6];
        if let Some(prof) = &self.profile {
            let theta = prof.angle(t);
            let w2 = prof.speed(t) * prof.speed(t);
            for l in &self.lines[..self.n_lines] {
                let (s, c) = (l.harmonic * theta + l.phase).sin_cos();
                for k in 0..6 {
                    out[k] += w2 * (l.cos[k] * c + l.sin[k] * s);
                }
            }
        }
        for ((mw, mode), st) in self.modes.iter().zip(&self.flutter.modes).zip(flutter) {
            if mw.active {
                let qdd = mode.acceleration(st);
                for k in 0..6 {
                    out[k] += mw.per_qdd[k] * qdd;
                }
            }
        }
        if let Some(q) = &self.quasi_steady {
            let f = q.force_at(t, self.bus_mass);
            for k in 0..3 {
                out[k] += f[k];
            }
        }
        out
    }
}

/// Declares the six outputs (after the parameters, so that the other value references stay).
pub fn declare(t: &mut fmu_export::TableBuilder) -> [fmu_export::Real; 6] {
    std::array::from_fn(|i| {
        t.real(
            fmu_export::Var::output(BUS_WRENCH_NAMES[i])
                .unit(BUS_WRENCH_UNITS[i])
                .describe(if i < 3 {
                    "Force of the wheel, flutter (incl. thermal snap) and quasi-steady sources on the bus, in the bus axes; for a free bus (SpacecraftBus extk_*)"
                } else {
                    "Torque of those sources about the bus centre of mass, in the bus axes"
                }),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wheel_and_flutter() -> DisturbanceParams {
        let mut p = DisturbanceParams {
            sine_enabled: false,
            rwa_enabled: true,
            rwa_speed_rpm: 2400.0,
            rwa_speed_final_rpm: 2400.0,
            flutter_enabled: true,
            thermal_snap_enabled: true,
            quasi_steady_enabled: true,
            quasi_steady_ramp_duration: 1.0,
            quasi_steady_orbit_variation: 0.3,
            quasi_steady_orbit_period: 2.0,
            ..DisturbanceParams::default()
        };
        p.quasi_steady_direction = [0.2, -1.0, 0.4];
        p.rwa_axis = [0.3, -0.2, 0.9];
        p.flutter[0].amplitude = 1e-3;
        p.flutter[1].sustained = true;
        p.flutter[1].amplitude = 2e-4;
        p
    }

    /// With the built-in bus's mass properties, F/m and I⁻¹τ of the wrench are the built-in
    /// bus's centre-of-mass accelerations: base acceleration = com_to_base(F/m, I⁻¹τ).
    #[test]
    fn reproduces_the_built_in_bus_at_constant_speed() {
        let p = wheel_and_flutter();
        let mut d = Disturbance::new(&p, 0.0).unwrap();
        let bw = BusWrench::new(&p, &d);
        let bus = *d.bus();
        let mut worst: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for n in 0..3000 {
            let t = n as f64 * 1e-3;
            if n > 0 {
                d.step(t - 1e-3, 1e-3);
            }
            let w = bw.at(t, &d.state().flutter);
            let acc = [
                w[0] / bus.mass,
                w[1] / bus.mass,
                w[2] / bus.mass,
                w[3] / bus.inertia[0],
                w[4] / bus.inertia[1],
                w[5] / bus.inertia[2],
            ];
            let want = bus.com_to_base(&acc);
            let got = d.outputs_at(t).base_acceleration;
            for k in 0..6 {
                worst = worst.max((want[k] - got[k]).abs());
                peak = peak.max(got[k].abs());
            }
        }
        println!("bus wrench vs built-in bus acceleration over 3 s (wheel 2400 rpm, flutter, snap at 1 s, quasi-steady): {:.1e} of the peak", worst / peak);
        assert!(peak > 0.0 && worst <= 1e-12 * peak, "{worst} vs {peak}");
    }

    #[test]
    fn wheel_fundamental_and_payload_wheel() {
        // Static imbalance alone: |F| = U_s Ω² in the radial plane, torque r × F.
        let mut p = DisturbanceParams {
            sine_enabled: false,
            rwa_enabled: true,
            rwa_dynamic_imbalance: 0.0,
            ..DisturbanceParams::default()
        };
        let off = crate::params::HarmonicParams {
            harmonic: 1.0,
            coefficient: 0.0,
        };
        p.rwa_radial_force = [off; crate::params::MAX_HARMONICS];
        p.rwa_radial_torque = p.rwa_radial_force;
        p.rwa_axial_force = p.rwa_radial_force;
        let d = Disturbance::new(&p, 0.0).unwrap();
        let bw = BusWrench::new(&p, &d);
        let om = p.rwa_speed_rpm * std::f64::consts::PI / 30.0;
        let w = bw.at(0.37, &d.state().flutter);
        let f = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        assert!((f - p.rwa_static_imbalance * om * om).abs() < 1e-12 * f);
        assert!(
            w[2].abs() < 1e-15 * f,
            "radial force has no axial part for a z axis"
        );
        let rf = cross(&p.rwa_mount, &[w[0], w[1], w[2]]);
        for k in 0..3 {
            assert!((w[3 + k] - rf[k]).abs() < 1e-15);
        }
        // A wheel on the payload pushes the payload, not the bus.
        p.rwa_on_payload = true;
        let d = Disturbance::new(&p, 0.0).unwrap();
        assert_eq!(
            BusWrench::new(&p, &d).at(0.37, &d.state().flutter),
            [0.0; 6]
        );
    }
}
