//! Same seed → bit-identical outputs, different seed → different; snapshot/restore and
//! serialise/deserialise reproduce a run bit for bit; communication steps of any size land on
//! the same sample grid; no drift of position over a long random run.

mod common;
use common::*;
use spacecraft_disturbance::{Disturbance, DisturbanceParams, StateError, STATE_BYTES};

fn everything_on() -> DisturbanceParams {
    let mut p = DisturbanceParams {
        rwa_enabled: true,
        rwa_speed_rpm: 500.0,
        rwa_speed_final_rpm: 2500.0,
        rwa_ramp_start: 0.2,
        rwa_ramp_duration: 1.0,
        flutter_enabled: true,
        thermal_snap_enabled: true,
        thermal_snap_period: 0.3,
        random_enabled: true,
        random_psd: [1.0, 2.0, 3.0, 1e-10, 1e-10, 1e-10],
        random_seed: 77,
        ..DisturbanceParams::default()
    };
    p.thermal_snap[0].time = 0.05;
    p.thermal_snap[1].time = 0.1;
    p.thermal_snap[1].kind = 1;
    p.thermal_snap[1].shift = 1e-4;
    p.flutter[1].amplitude = 1e-3;
    p.flutter[1].sustained = true;
    p
}

fn bits(run: &[[f64; 24]]) -> Vec<u64> {
    run.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn same_seed_same_bits_different_seed_different() {
    let p = everything_on();
    let a = run_samples(&mut Disturbance::new(&p, 0.0).unwrap(), 20_000);
    let b = run_samples(&mut Disturbance::new(&p, 0.0).unwrap(), 20_000);
    assert_eq!(bits(&a), bits(&b), "same seed must give the same bits");

    let q = DisturbanceParams {
        random_seed: 78,
        ..p
    };
    let c = run_samples(&mut Disturbance::new(&q, 0.0).unwrap(), 20_000);
    let differing = a.iter().zip(&c).filter(|(x, y)| x[..18] != y[..18]).count();
    println!(
        "random_seed 77 vs 78: {differing} of {} samples differ",
        a.len()
    );
    assert!(differing > a.len() * 99 / 100);

    // The wheel's phases have their own seed.
    let r = DisturbanceParams {
        rwa_phase_seed: 2,
        ..p
    };
    let e = run_samples(&mut Disturbance::new(&r, 0.0).unwrap(), 1000);
    assert_ne!(bits(&a[..1001]), bits(&e));

    // A reset gives the initial run again.
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let _ = run_samples(&mut d, 5000);
    d.reset(0.0);
    assert_eq!(bits(&run_samples(&mut d, 20_000)), bits(&a));
}

#[test]
fn enabling_one_dof_does_not_change_another() {
    let base = DisturbanceParams {
        random_enabled: true,
        random_psd: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..all_off()
    };
    let more = DisturbanceParams {
        random_psd: [1.0, 5.0, 0.0, 0.0, 0.0, 1e-9],
        ..base
    };
    let a = run_samples(&mut Disturbance::new(&base, 0.0).unwrap(), 5000);
    let b = run_samples(&mut Disturbance::new(&more, 0.0).unwrap(), 5000);
    for c in [col::POS, col::VEL, col::ACC] {
        let xa: Vec<u64> = column(&a, c).iter().map(|v| v.to_bits()).collect();
        let xb: Vec<u64> = column(&b, c).iter().map(|v| v.to_bits()).collect();
        assert_eq!(xa, xb, "x channel changed when y, rz were switched on");
    }
    assert!(column(&b, col::ACC + 1).iter().any(|&v| v != 0.0));
}

#[test]
fn snapshot_restore_is_bit_exact() {
    let p = everything_on();
    let mut d = Disturbance::new(&p, 0.25).unwrap();
    let _ = run_samples(&mut d, 7_777);
    let snap = d.state();
    let bytes = d.serialize_state();
    assert_eq!(bytes.len(), STATE_BYTES);
    let reference = run_samples(&mut d, 10_000);

    // 1. set_state on the same instance.
    d.set_state(&snap).unwrap();
    assert!(d.state().bits_eq(&snap));
    assert_eq!(bits(&run_samples(&mut d, 10_000)), bits(&reference));

    // 2. deserialise into a fresh instance (other start, other progress).
    let mut e = Disturbance::new(&p, 0.0).unwrap();
    let _ = run_samples(&mut e, 123);
    e.deserialize_state(&bytes).unwrap();
    assert!(e.state().bits_eq(&snap));
    assert_eq!(e.start_time(), 0.25);
    assert_eq!(bits(&run_samples(&mut e, 10_000)), bits(&reference));

    // 3. the analytic part is a function of time only: outputs_at agrees too.
    let t = e.time();
    assert_eq!(
        e.outputs_at(t).to_array().map(f64::to_bits),
        d.outputs_at(t).to_array().map(f64::to_bits)
    );

    // 4. refuse a state from other parameters, or garbage.
    let mut f = Disturbance::new(
        &DisturbanceParams {
            random_seed: 1,
            ..p
        },
        0.0,
    )
    .unwrap();
    assert_eq!(f.deserialize_state(&bytes), Err(StateError::Parameters));
    assert!(matches!(
        f.deserialize_state(&bytes[..10]),
        Err(StateError::Length { .. })
    ));
    let mut bad = bytes;
    bad[0] ^= 1;
    assert_eq!(f.deserialize_state(&bad), Err(StateError::Magic));
    let mut zero_rng = snap;
    zero_rng.random.rng = [0; 4];
    assert_eq!(f.set_state(&zero_rng), Err(StateError::Invalid));
}

#[test]
fn communication_steps_land_on_the_sample_grid() {
    let p = everything_on();
    let t_end = 0.5;
    let mut fine = Disturbance::new(&p, 0.0).unwrap();
    fine.advance_to(t_end);
    // Steps of 1, 7, 100 samples and of a non-representable 1e-3 all end on the same sample.
    for h in [1e-4_f64, 7e-4, 1e-2, 1e-3] {
        let mut d = Disturbance::new(&p, 0.0).unwrap();
        let mut t = 0.0;
        let mut k = 0u64;
        while t < t_end - 1e-12 {
            let hh = h.min(t_end - t);
            d.step(t, hh);
            k += 1;
            t = (k as f64 * h).min(t_end);
        }
        assert_eq!(d.sample_index(), 5000, "h = {h}");
        assert!(d.state().bits_eq(&fine.state()), "h = {h}");
    }
    // A step shorter than a sample holds the stateful part.
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    assert_eq!(d.step(0.0, 0.4e-4), 0);
    assert_eq!(d.step(0.4e-4, 0.6e-4), 1);
}

#[test]
fn no_drift_over_a_long_random_run() {
    let p = DisturbanceParams {
        random_enabled: true,
        random_f_low: 0.5,
        random_f_high: 20.0,
        random_psd: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        sample_period: 1e-3,
        ..all_off()
    };
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let n = 2_000_000; // 2000 s, 1000 correlation times of the band's low edge
    let mut x = Vec::with_capacity(n + 1);
    let mut v = Vec::with_capacity(n + 1);
    x.push(d.outputs().base_pose[0]);
    v.push(d.outputs().base_velocity[0]);
    for _ in 0..n {
        d.advance_samples(1);
        let o = d.outputs();
        x.push(o.base_pose[0]);
        v.push(o.base_velocity[0]);
    }
    let stats = |s: &[f64]| {
        let m = s.iter().sum::<f64>() / s.len() as f64;
        let var = s.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / s.len() as f64;
        (m, var.sqrt())
    };
    let (mean, sd) = stats(&x);
    let q = x.len() / 4;
    let (_, sd_first) = stats(&x[..q]);
    let (_, sd_last) = stats(&x[3 * q..]);
    let maxabs = x.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    // Theoretical position rms: ∫ S|G|²sinc²/(2πf)⁴ df.
    let src = d.random_source();
    let mut var_th = 0.0;
    let df = 1e-3;
    let mut f = df / 2.0;
    while f < 400.0 {
        var_th += src.acceleration_psd(&p, 0, f) / (2.0 * std::f64::consts::PI * f).powi(4) * df;
        f += df;
    }
    let sd_th = var_th.sqrt();
    let (vmean, vsd) = stats(&v);
    println!(
        "2000 s random run, band [0.5, 20] Hz, 1 µg²/Hz: position mean {mean:.3e} m = {:.4} σ, σ = {sd:.4e} m (theory {sd_th:.4e}, {:+.3}), σ first/last quarter {:.4e}/{:.4e}, max |x| = {:.2} σ; velocity mean {:.4} σ_v",
        mean / sd,
        sd / sd_th - 1.0,
        sd_first,
        sd_last,
        maxabs / sd,
        vmean / vsd
    );
    assert!((mean / sd).abs() < 0.02);
    assert!((sd / sd_th - 1.0).abs() < 0.1);
    assert!(sd_last / sd_first > 0.8 && sd_last / sd_first < 1.25);
    assert!(maxabs < 6.0 * sd);
    assert!((vmean / vsd).abs() < 0.01);
}
