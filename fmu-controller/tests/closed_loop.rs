//! Plant core (stewart::Plant) and controller cores in a loop, no FFI: the paper's test case.
//!
//! Maglev platform (defaults), base sine along x: base_x = A sin ωt, A = 1e-4 m, ω = 60.6 rad/s,
//! with consistent velocity and acceleration, from rest. Communication step = T = 1e-4 s,
//! Gauss–Seidel: plant outputs → controller → plant inputs → step both.

#![allow(clippy::needless_range_loop)]

use fmu_controller::{
    Inputs, Ladrc, LadrcParams, Passive, PassiveParams, Pd, PdParams, SampleLaw, Sampled,
};
use stewart::{Plant, PlatformParams};

const A: f64 = 1e-4;
const W: f64 = 60.6;
const H: f64 = 1e-4;

/// Least-squares amplitude of the ω-component of `x(t)` over the window, with a constant, a
/// linear and a quadratic term absorbing the slow drift of the zero-stiffness platform.
fn amplitude_at(ts: &[f64], xs: &[f64], w: f64) -> f64 {
    let t0 = ts[0];
    let basis = |t: f64| {
        let s = t - t0;
        [(w * t).sin(), (w * t).cos(), 1.0, s, s * s]
    };
    let mut ata = nalgebra::Matrix5::<f64>::zeros();
    let mut atb = nalgebra::Vector5::<f64>::zeros();
    for (t, x) in ts.iter().zip(xs) {
        let b = nalgebra::Vector5::from(basis(*t));
        ata += b * b.transpose();
        atb += b * *x;
    }
    let c = ata
        .lu()
        .solve(&atb)
        .unwrap_or_else(nalgebra::Vector5::zeros);
    (c[0] * c[0] + c[1] * c[1]).sqrt()
}

struct Run {
    amplitude: [f64; 6],
    max_force: f64,
    saturated: bool,
}

/// Simulate `duration` s and return the steady-state amplitudes of the payload pose at ω,
/// fitted over the last `window` s (an integer number of periods is not needed with the fit).
fn simulate<L: SampleLaw>(
    platform: &PlatformParams,
    ctrl: Sampled<L>,
    duration: f64,
    window: f64,
) -> Run {
    simulate_at(platform, ctrl, duration, window, H)
}

/// [`simulate`] with the communication step `h` (any h > 0; t = k·h).
fn simulate_at<L: SampleLaw>(
    platform: &PlatformParams,
    mut ctrl: Sampled<L>,
    duration: f64,
    window: f64,
    h: f64,
) -> Run {
    let mut plant = Plant::new(platform).expect("plant");
    let mut pin = stewart::Inputs::default();
    let n = (duration / h).round() as u64;
    let start = ((duration - window) / h).round() as u64;
    let mut ts = Vec::new();
    let mut xs: [Vec<f64>; 6] = Default::default();
    let mut max_force: f64 = 0.0;
    let mut saturated = false;
    for k in 0..n {
        let t = k as f64 * h;
        pin.base_pose[0] = A * (W * t).sin();
        pin.base_vel[0] = A * W * (W * t).cos();
        pin.base_acc[0] = -A * W * W * (W * t).sin();
        // plant outputs (pose, velocity depend on the state only)
        let out = plant.outputs(&pin);
        if k >= start {
            ts.push(t);
            for j in 0..6 {
                xs[j].push(out.payload_pose[j]);
            }
        }
        // → controller
        ctrl.set_inputs(&Inputs {
            pose: out.payload_pose,
            velocity: out.payload_vel,
            ..Inputs::default()
        });
        let s = *ctrl.outputs();
        saturated |= s.is_saturated();
        // → plant inputs
        pin.leg_force = s.forces;
        for f in s.forces {
            max_force = max_force.max(f.abs());
        }
        // → step both
        plant.step(&pin, h).expect("plant step");
        ctrl.do_step(t, h).expect("controller step");
    }
    let mut amplitude = [0.0; 6];
    for j in 0..6 {
        amplitude[j] = amplitude_at(&ts, &xs[j], W);
    }
    Run {
        amplitude,
        max_force,
        saturated,
    }
}

#[test]
fn ladrc_isolates_the_paper_base_sine() {
    let platform = PlatformParams::default();
    let params = LadrcParams::default(); // ω_o = 1000, ω_c = 100, ξ = 1, b0 = 1, T = 1e-4
    let ladrc = Sampled::new(Ladrc::for_platform(&platform, params).unwrap(), 0.0).unwrap();
    let controlled = simulate(&platform, ladrc, 2.0, 1.0);

    let passive = Sampled::new(
        Passive::for_platform(&platform, PassiveParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    let uncontrolled = simulate(&platform, passive, 6.0, 2.0);

    let pd = Sampled::new(
        Pd::for_platform(&platform, PdParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    let pd_run = simulate(&platform, pd, 3.0, 1.0);

    let sky = Sampled::new(
        Passive::for_platform(
            &platform,
            PassiveParams {
                skyhook_damping: 50.0,
                ..PassiveParams::default()
            },
        )
        .unwrap(),
        0.0,
    )
    .unwrap();
    let sky_run = simulate(&platform, sky, 3.0, 1.0);

    println!(
        "base sine x: 1e-4 m at 60.6 rad/s, maglev platform, T = h = 1e-4 s; steady-state payload x amplitude:"
    );
    println!(
        "  LADRC (omega_o 1000, omega_c 100): {:.3e} m   (paper: 0.6e-7 m; max |F| {:.3e} N)",
        controlled.amplitude[0], controlled.max_force
    );
    println!(
        "  PD (omega_c 30, xi 1):            {:.3e} m   (max |F| {:.3e} N)",
        pd_run.amplitude[0], pd_run.max_force
    );
    println!(
        "  skyhook (50 N.s/m per leg):        {:.3e} m",
        sky_run.amplitude[0]
    );
    println!(
        "  uncontrolled (PassiveController):  {:.3e} m",
        uncontrolled.amplitude[0]
    );
    println!(
        "  LADRC other DOF (y z rx ry rz): {:?}",
        &controlled.amplitude[1..]
    );
    println!(
        "  uncontrolled other DOF:         {:?}",
        &uncontrolled.amplitude[1..]
    );

    assert!(!controlled.saturated);
    assert!(
        controlled.amplitude[0] < 1e-7,
        "LADRC amplitude {:e}",
        controlled.amplitude[0]
    );
    assert!(
        (5e-7..2e-6).contains(&uncontrolled.amplitude[0]),
        "uncontrolled amplitude {:e}",
        uncontrolled.amplitude[0]
    );
    assert!(controlled.amplitude[0] < 0.1 * uncontrolled.amplitude[0]);
    assert!(pd_run.amplitude[0] < uncontrolled.amplitude[0]);
    assert!(sky_run.amplitude[0] < uncontrolled.amplitude[0]);
    assert_eq!(uncontrolled.max_force, 0.0);
}

#[test]
fn ladrc_parameter_sweeps_in_the_loop() {
    // The paper's sweeps (parameters.md) and the measurement-hold variant, for the record;
    // asserts only the expected orderings.
    let platform = PlatformParams::default();
    let run = |params: LadrcParams| {
        let c = Sampled::new(Ladrc::for_platform(&platform, params).unwrap(), 0.0).unwrap();
        simulate(&platform, c, 1.5, 0.75).amplitude[0]
    };
    let base = LadrcParams::default();
    let mut by_wo = Vec::new();
    for wo in [300.0, 1000.0, 3000.0] {
        let a = run(LadrcParams {
            omega_o: wo,
            ..base
        });
        println!("  omega_o = {wo:6}, omega_c = 100: x amplitude {a:.3e} m");
        by_wo.push(a);
    }
    let mut by_wc = Vec::new();
    for wc in [30.0, 100.0, 300.0] {
        let a = run(LadrcParams {
            omega_c: wc,
            ..base
        });
        println!("  omega_o =   1000, omega_c = {wc:5}: x amplitude {a:.3e} m");
        by_wc.push(a);
    }
    let zoh = run(LadrcParams {
        measurement_hold: fmu_controller::MeasurementHold::ZeroOrder,
        ..base
    });
    println!("  default tuning, zero-order-hold observer discretisation: {zoh:.3e} m");
    assert!(by_wo[0] > by_wo[1] && by_wo[1] > by_wo[2], "{by_wo:?}");
    assert!(by_wc[0] > by_wc[1] && by_wc[1] > by_wc[2], "{by_wc:?}");
    assert!((zoh - by_wo[1]).abs() < 0.05 * by_wo[1]);
}

#[test]
fn same_controllers_on_the_other_platform_variants() {
    // No change to the controller but its platform parameters (one parameter set feeds both):
    // the elastic platform and the maglev platform with leg masses.
    let variants = [
        ("elastic", PlatformParams::elastic()),
        (
            "maglev + leg masses",
            PlatformParams::default().with_leg_masses(),
        ),
    ];
    for (name, platform) in variants {
        let ladrc = Sampled::new(
            Ladrc::for_platform(&platform, LadrcParams::default()).unwrap(),
            0.0,
        )
        .unwrap();
        let controlled = simulate(&platform, ladrc, 2.0, 1.0).amplitude[0];
        let passive = Sampled::new(
            Passive::for_platform(&platform, PassiveParams::default()).unwrap(),
            0.0,
        )
        .unwrap();
        let uncontrolled = simulate(&platform, passive, 8.0, 2.0).amplitude[0];
        println!(
            "  {name}: payload x amplitude LADRC {controlled:.3e} m, uncontrolled {uncontrolled:.3e} m"
        );
        assert!(controlled < 0.1 * uncontrolled, "{name}");
    }
}

/// Payload x RMS over the last second of 2 s with no disturbance: only sensor noise moves it.
fn noise_driven_rms(omega_o: f64, noise: Option<fmu_controller::SensorNoise>) -> f64 {
    let platform = PlatformParams::default();
    let params = LadrcParams {
        omega_o,
        ..LadrcParams::default()
    };
    let mut ctrl = Sampled::new(Ladrc::for_platform(&platform, params).unwrap(), 0.0).unwrap();
    ctrl.set_sensor_noise(noise);
    let mut plant = Plant::new(&platform).unwrap();
    let mut pin = stewart::Inputs::default();
    let (mut s2, mut m) = (0.0, 0usize);
    for k in 0..20_000u64 {
        let t = k as f64 * H;
        let out = plant.outputs(&pin);
        if k >= 10_000 {
            s2 += out.payload_pose[0] * out.payload_pose[0];
            m += 1;
        }
        ctrl.set_inputs(&Inputs {
            pose: out.payload_pose,
            velocity: out.payload_vel,
            ..Inputs::default()
        });
        pin.leg_force = ctrl.leg_forces();
        plant.step(&pin, H).unwrap();
        ctrl.do_step(t, H).unwrap();
    }
    (s2 / m as f64).sqrt()
}

#[test]
fn sensor_noise_passes_more_with_a_wider_observer() {
    assert_eq!(
        noise_driven_rms(1000.0, None),
        0.0,
        "no noise, no disturbance: no motion"
    );
    let noise = Some(fmu_controller::SensorNoise::isotropic(1e-9, 3));
    let r: Vec<f64> = [300.0, 1000.0, 3000.0]
        .iter()
        .map(|w| noise_driven_rms(*w, noise))
        .collect();
    println!("payload x RMS from 1e-9 m sensor noise, omega_o = 300/1000/3000: {:.3e} / {:.3e} / {:.3e} m", r[0], r[1], r[2]);
    assert!(r[0] > 0.0 && r[0] < r[1] && r[1] < r[2], "{r:?}");
    // Reproducible: the draw depends on seed and sample index only.
    assert_eq!(noise_driven_rms(1000.0, noise).to_bits(), r[1].to_bits());
}

#[test]
fn steps_shorter_longer_than_and_no_multiple_of_the_sample_period() {
    // The paper's base sine with the master at h = T/2 (faster than the controller) and
    // h = 2.5·T (slower, no multiple): the steady payload amplitude within 10 % of h = T.
    let platform = PlatformParams::default();
    let ladrc = || {
        Sampled::new(
            Ladrc::for_platform(&platform, LadrcParams::default()).unwrap(),
            0.0,
        )
        .unwrap()
    };
    let pd = || {
        Sampled::new(
            Pd::for_platform(&platform, PdParams::default()).unwrap(),
            0.0,
        )
        .unwrap()
    };
    let t = LadrcParams::default().sample_period;
    for (name, runs) in [
        (
            "LADRC",
            [0.5, 1.0, 2.5].map(|n| simulate_at(&platform, ladrc(), 2.0, 1.0, n * t)),
        ),
        (
            "PD",
            [0.5, 1.0, 2.5].map(|n| simulate_at(&platform, pd(), 3.0, 1.0, n * t)),
        ),
    ] {
        let a = runs.each_ref().map(|r| r.amplitude[0]);
        println!(
            "{name}: payload x amplitude at h = T/2, T, 2.5T: {:.4e} / {:.4e} / {:.4e} m \
             ({:+.2} % / {:+.2} % of h = T)",
            a[0],
            a[1],
            a[2],
            100.0 * (a[0] / a[1] - 1.0),
            100.0 * (a[2] / a[1] - 1.0)
        );
        for r in &runs {
            assert!(!r.saturated, "{name}");
        }
        assert!((a[0] / a[1] - 1.0).abs() < 0.1, "{name}: h = T/2 {a:?}");
        assert!((a[2] / a[1] - 1.0).abs() < 0.1, "{name}: h = 2.5T {a:?}");
    }
}
