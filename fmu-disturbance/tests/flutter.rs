//! Flutter modes: free decay at the configured frequency and damping; thermal snaps excite
//! them (impulse: amplitude Δv/ω_d; step: new equilibrium); a sustained mode holds its amplitude.

mod common;
use common::*;
use spacecraft_disturbance::{Disturbance, DisturbanceParams};

/// Local maxima of `x` refined by parabolic interpolation: (time, value).
fn peaks(x: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let mut out = vec![];
    for i in 1..x.len() - 1 {
        if x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0 {
            let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
            let den = a - 2.0 * b + c;
            let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
            out.push(((i as f64 + off) * dt, b - 0.25 * (a - c) * off));
        }
    }
    out
}

/// The modal coordinate of mode 1 recovered from base_z: base_z = −(m_e/m_bus)·q for a mode
/// along z (base offset along z, so rotations do not move base_z).
fn modal_q(run: &[[f64; 24]], p: &DisturbanceParams, mode: usize) -> Vec<f64> {
    let g = -p.flutter[mode].modal_mass / p.bus_mass;
    column(run, col::POS + 2).iter().map(|z| z / g).collect()
}

fn one_mode(omega: f64, zeta: f64) -> DisturbanceParams {
    let mut p = DisturbanceParams {
        flutter_enabled: true,
        sample_period: 1e-3,
        ..all_off()
    };
    p.flutter[0].omega = omega;
    p.flutter[0].damping_ratio = zeta;
    p.flutter[0].direction = [0.0, 0.0, 1.0];
    p.flutter[1].modal_mass = 0.0;
    p.flutter[2].modal_mass = 0.0;
    p
}

#[test]
fn free_decay_at_configured_frequency_and_damping() {
    for (omega, zeta) in [(3.0, 0.005), (12.0, 0.02)] {
        let mut p = one_mode(omega, zeta);
        p.flutter[0].amplitude = 1e-3;
        let mut d = Disturbance::new(&p, 0.0).unwrap();
        let n = (40.0 * 2.0 * std::f64::consts::PI / omega / p.sample_period) as usize; // 40 cycles
        let run = run_samples(&mut d, n);
        let q = modal_q(&run, &p, 0);
        assert!((q[0] - 1e-3).abs() < 1e-15);
        let pk = peaks(&q, p.sample_period);
        let cycles = pk.len() - 1;
        let (t0, a0) = pk[0];
        let (t1, a1) = pk[cycles];
        let wd = 2.0 * std::f64::consts::PI * cycles as f64 / (t1 - t0);
        let delta = (a0 / a1).ln() / cycles as f64;
        let zeta_meas = delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt();
        let wd_expect = omega * (1.0 - zeta * zeta).sqrt();
        println!(
            "free decay ω = {omega} rad/s, ζ = {zeta}: {cycles} cycles, ω_d measured {wd:.6} (expected {wd_expect:.6}, {:+.1e}), ζ measured {zeta_meas:.6} ({:+.1e})",
            wd / wd_expect - 1.0,
            zeta_meas / zeta - 1.0
        );
        assert!((wd / wd_expect - 1.0).abs() < 1e-3);
        assert!((zeta_meas / zeta - 1.0).abs() < 1e-2);
    }
}

#[test]
fn impulse_snap_rings_the_mode() {
    let mut p = one_mode(3.0, 0.005);
    p.thermal_snap_enabled = true;
    p.thermal_snap[0].time = 1.0;
    p.thermal_snap[0].kind = 0;
    p.thermal_snap[0].magnitude = 1e-3; // m/s
    p.flutter[0].snap_gain = 2.0;
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let run = run_samples(&mut d, 12_000);
    let q = modal_q(&run, &p, 0);
    // At rest until the snap at sample 1000, then q̇ jumps by g·M = 2e-3 m/s.
    assert!(q[..1000].iter().all(|&v| v == 0.0));
    let v = column(&run, col::VEL + 2);
    let g = -p.flutter[0].modal_mass / p.bus_mass;
    assert!((v[1000] / g - 2e-3).abs() < 1e-15);
    let pk = peaks(&q[1000..], p.sample_period);
    let wd = 3.0 * (1.0f64 - 0.005 * 0.005).sqrt();
    // First peak a quarter period later: amplitude ≈ (Δv/ω_d)·e^{−ζω t}.
    let (tp, ap) = pk[0];
    let expect = 2e-3 / wd * (-0.005 * 3.0 * tp).exp();
    println!("impulse snap: first peak {ap:.6e} m at +{tp:.4} s, expected {expect:.6e}");
    assert!((ap / expect - 1.0).abs() < 5e-3);
}

#[test]
fn step_snap_moves_the_equilibrium() {
    let mut p = one_mode(12.0, 0.05);
    p.thermal_snap_enabled = true;
    p.thermal_snap[0].time = 0.5;
    p.thermal_snap[0].kind = 1;
    p.thermal_snap[0].shift = 1e-3; // m
    p.thermal_snap[0].magnitude = 0.5; // an impulse's m/s: ignored by a step
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let run = run_samples(&mut d, 30_000);
    let q = modal_q(&run, &p, 0);
    let last = q[q.len() - 1];
    println!("step snap: q settles to {last:.6e} m (equilibrium 1e-3)");
    assert!((last - 1e-3).abs() < 1e-6);
    // Overshoot like a step response of ζ = 0.05: peak ≈ 1 + e^{−ζπ/√(1−ζ²)}.
    let peak = q.iter().cloned().fold(0.0, f64::max);
    let expect = 1e-3 * (1.0 + (-0.05 * std::f64::consts::PI / (1.0f64 - 0.0025).sqrt()).exp());
    assert!((peak / expect - 1.0).abs() < 2e-3, "{peak} vs {expect}");
}

#[test]
fn sustained_mode_holds_its_amplitude() {
    let mut p = one_mode(6.0, 0.05);
    p.flutter[0].amplitude = 1e-3;
    p.flutter[0].sustained = true;
    p.thermal_snap_enabled = true;
    p.thermal_snap[0].time = 5.0;
    p.thermal_snap[0].magnitude = 3e-3; // kick it well off its limit cycle
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let run = run_samples(&mut d, 100_000); // 100 s, ~ 30 relaxation times 1/(ζω)
    let q = modal_q(&run, &p, 0);
    // Before the kick: an exact sinusoid of amplitude 1e-3.
    let early = peaks(&q[..5000], p.sample_period);
    for (_, a) in &early {
        assert!((a / 1e-3 - 1.0).abs() < 1e-5, "{a}");
    }
    let late = peaks(&q[80_000..], p.sample_period);
    let amp_late = late.iter().map(|x| x.1).sum::<f64>() / late.len() as f64;
    let wd =
        2.0 * std::f64::consts::PI * (late.len() - 1) as f64 / (late[late.len() - 1].0 - late[0].0);
    let peak_after_kick = q[5000..10_000].iter().cloned().fold(0.0, f64::max);
    println!(
        "sustained mode: amplitude before kick {:.6e}, peak after kick {peak_after_kick:.3e}, amplitude 75-100 s later {amp_late:.6e} (set 1e-3), frequency {wd:.5} rad/s (ω = 6)",
        early[0].1
    );
    assert!(peak_after_kick > 1.2e-3);
    assert!((amp_late / 1e-3 - 1.0).abs() < 1e-2);
    assert!((wd / 6.0 - 1.0).abs() < 1e-3);
}
