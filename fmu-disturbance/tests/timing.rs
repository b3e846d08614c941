//! The sample-grid rule of the stateful sources for communication steps of any h > 0, on the
//! core: whole-sample steps bit-identical to the former rule (golden hashes recorded from it),
//! the tolerance window, round-off slivers, and float-summed time. The FMI-level versions of
//! these checks are in `tests/fmi_timing.rs`.

use spacecraft_disturbance::{Disturbance, DisturbanceParams};

const T: f64 = 1e-4;

fn everything_on() -> DisturbanceParams {
    let mut p = DisturbanceParams {
        rwa_enabled: true,
        rwa_speed_rpm: 500.0,
        rwa_speed_final_rpm: 2500.0,
        rwa_ramp_start: 0.02,
        rwa_ramp_duration: 0.1,
        flutter_enabled: true,
        thermal_snap_enabled: true,
        thermal_snap_period: 0.03,
        random_enabled: true,
        random_psd: [1.0, 2.0, 3.0, 1e-10, 1e-10, 1e-10],
        random_seed: 77,
        ..DisturbanceParams::default()
    };
    p.thermal_snap[0].time = 0.005;
    p.thermal_snap[1].time = 0.01;
    p.thermal_snap[1].kind = 1;
    p.thermal_snap[1].shift = 1e-4;
    p.flutter[1].amplitude = 1e-3;
    p.flutter[1].sustained = true;
    p
}

fn fnv(h: u64, x: f64) -> u64 {
    x.to_bits().to_le_bytes().iter().fold(h, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `steps` steps of n·T from `t0` (t = t0 + j·n·T, a product); hash of every output after
/// every step.
fn golden_run(t0: f64, n: u64, steps: u64) -> u64 {
    let mut d = Disturbance::new(&everything_on(), t0).unwrap();
    let h = n as f64 * T;
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for j in 0..steps {
        let t = t0 + (j * n) as f64 * T;
        assert_eq!(d.step(t, h), n);
        for x in d.outputs_at(t + h).to_array() {
            hash = fnv(hash, x);
        }
    }
    hash
}

#[test]
fn whole_sample_steps_are_bit_identical_to_the_former_rule() {
    // Re-pinned when the random filter's Φ, Γ moved to nalgebra's exponential (ulp-level change).
    let cases: [(&str, u64, u64); 4] = [
        ("h=T", golden_run(0.0, 1, 3000), 0x8f5be8af95aa70d5),
        ("h=7T", golden_run(0.0, 7, 430), 0x7b5703a621fd0d21),
        ("h=10T", golden_run(0.0, 10, 300), 0x1150aad8bd2c94f9),
        (
            "h=T from 0.25 s",
            golden_run(0.25, 1, 3000),
            0x3e15848a16c4c40f,
        ),
    ];
    for (name, got, _) in cases {
        println!("{name}: {got:#018x}");
    }
    for (name, got, want) in cases {
        assert_eq!(got, want, "{name}: {got:#018x} vs golden {want:#018x}");
    }
}

#[test]
fn the_tolerance_window_and_round_off_slivers() {
    let d = Disturbance::new(&everything_on(), 0.0).unwrap();
    let tol = 1e-6 * T;
    assert_eq!(d.last_sample_reached(T - 0.5 * tol), Some(1));
    assert_eq!(d.last_sample_reached(T - 2.0 * tol), Some(0));
    assert_eq!(d.last_sample_reached(T + 0.5 * tol), Some(1));
    assert_eq!(d.last_sample_reached(-1.0), Some(0));
    assert_eq!(d.last_sample_reached(f64::NAN), None);
    assert_eq!(d.last_sample_reached(1e300), None);
    // OMSimulator's summed time: 10⁴ steps of T end 9.4e-14 s before 1 s
    let mut d = Disturbance::new(&everything_on(), 0.0).unwrap();
    let mut t = 0.0f64;
    for _ in 0..10_000 {
        assert_eq!(d.step(t, T), 1);
        t += T;
    }
    assert_eq!(d.sample_index(), 10_000);
    assert_eq!(d.step(t, 1.0 - t), 0, "the sliver takes no sample");
    // steps between samples take none, the one that reaches a sample takes it
    assert_eq!(d.step(1.0, 0.3 * T), 0);
    assert_eq!(d.step(1.0 + 0.3 * T, 0.3 * T), 0);
    assert_eq!(d.step(1.0 + 0.6 * T, 0.4 * T), 1);
    // a non-finite time changes nothing
    let before = d.state();
    assert_eq!(d.step(t, f64::NAN), 0);
    assert!(d.state().bits_eq(&before));
}
