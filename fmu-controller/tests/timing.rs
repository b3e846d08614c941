//! The timing rule for communication steps that are not whole samples, on the controller
//! cores: held outputs between samples, samples inside a step on the inputs from its start,
//! the 1e-6·T tolerance and the round-off sliver, snapshots between samples, tunables between
//! samples, and the saturation record. (Whole-sample steps: `golden.rs`; the same rules through
//! the C API: the FMU crates' `fmi_timing` tests.)

use fmu_controller::{Inputs, Ladrc, LadrcController, LadrcParams, Pd, PdParams, Sampled, DOF};
use stewart::PlatformParams;

const T: f64 = 1e-4;

fn ladrc() -> LadrcController {
    Sampled::new(
        Ladrc::for_platform(&PlatformParams::default(), LadrcParams::default()).unwrap(),
        0.0,
    )
    .unwrap()
}

/// A smooth test measurement at time t (all six DOF, µm-scale).
fn pose(t: f64) -> Inputs {
    Inputs {
        pose: std::array::from_fn(|i| 1e-6 * ((300.0 + 40.0 * i as f64) * t + i as f64).sin()),
        reference: [2e-7, 0.0, 0.0, 0.0, 1e-7, 0.0],
        ..Inputs::default()
    }
}

#[test]
fn half_sample_steps_hold_the_output_and_sample_on_the_grid() {
    // B steps at T/2 and sees new inputs at every half point; A steps at T. At the sample
    // instants both see the same inputs: the outputs must agree bit for bit, and at the half
    // points B holds its last output whatever the inputs are.
    let (mut a, mut b) = (ladrc(), ladrc());
    for k in 0..500u64 {
        let t = k as f64 * T;
        a.set_inputs(&pose(t));
        b.set_inputs(&pose(t));
        let ua = a.leg_forces();
        assert_eq!(
            ua.map(f64::to_bits),
            b.leg_forces().map(f64::to_bits),
            "k = {k}"
        );
        assert!(b.at_sample());
        assert_eq!(b.do_step(t, 0.5 * T).unwrap(), 1);
        assert!(!b.at_sample());
        b.set_inputs(&pose(t + 0.5 * T));
        assert_eq!(b.leg_forces(), ua, "held between samples");
        assert_eq!(b.do_step(t + 0.5 * T, 0.5 * T).unwrap(), 0);
        assert_eq!(a.do_step(t, T).unwrap(), 1);
    }
    assert_eq!(a.snapshot().law, b.snapshot().law);
}

#[test]
fn steps_of_two_and_a_half_samples_use_the_inputs_from_the_step_start() {
    // C steps at 2.5·T. Reference D steps at T and is given, at each of its samples, the
    // inputs C holds then: C's samples 0, 1, 2 see the inputs set at 0, samples 3, 4 those set
    // at 2.5·T, sample 5 those set at 5·T, …
    let (mut c, mut d) = (ladrc(), ladrc());
    let mut d_last = [0.0; DOF];
    for j in 0..400u64 {
        let t = j as f64 * 2.5 * T;
        let inp = pose(t);
        c.set_inputs(&inp);
        let uc = c.leg_forces();
        let on_sample = j % 2 == 0;
        assert_eq!(c.at_sample(), on_sample);
        if on_sample {
            // t = t_k: u_k of the inputs set now, at once
            d.set_inputs(&inp);
            assert_eq!(uc, d.leg_forces());
        } else {
            // between samples: the control of the last sample, taken on the previous inputs
            assert_eq!(uc, d_last);
        }
        let n = c.do_step(t, 2.5 * T).unwrap();
        assert_eq!(n, if on_sample { 3 } else { 2 });
        for _ in 0..n {
            d.set_inputs(&inp);
            d_last = d.leg_forces();
            let k = d.clock().index();
            d.do_step(k as f64 * T, T).unwrap();
        }
        assert_eq!(c.snapshot().law, d.snapshot().law, "j = {j}");
    }
}

#[test]
fn float_summed_time_and_the_final_sliver_take_no_extra_sample() {
    // A master summing t += T for 1 s ends at 0.9999999999999062 and takes a last step of
    // 9.4e-14 s. Every communication point is within 1e-6·T of the grid: the run must equal
    // the one on the product grid bit for bit, and the sliver must take no sample.
    let (mut a, mut b) = (ladrc(), ladrc());
    let mut t = 0.0f64;
    let mut k = 0u64;
    while t < 1.0 {
        let h = T.min(1.0 - t);
        a.set_inputs(&pose(k as f64 * T));
        b.set_inputs(&pose(k as f64 * T));
        assert_eq!(a.leg_forces(), b.leg_forces());
        let n = a.do_step(t, h).unwrap();
        if h < 1e-12 {
            println!("sliver step from t = {t:?} with h = {h:e}: {n} samples");
            assert_eq!(n, 0, "the sliver takes no sample");
            assert!(a.at_sample(), "and ends on sample 10000");
        } else {
            assert_eq!(n, 1);
            b.do_step(k as f64 * T, T).unwrap();
            k += 1;
        }
        t += h;
    }
    assert_eq!(t, 1.0);
    assert_eq!(k, 10_000);
    assert_eq!(a.clock().index(), 10_000);
    let (sa, sb) = (a.snapshot(), b.snapshot());
    assert_eq!(
        (sa.law, sa.sample_index, sa.at_sample),
        (sb.law, sb.sample_index, sb.at_sample)
    );
    // the outputs at t = 1 are u_10000 of the inputs set there, for both
    a.set_inputs(&pose(1.0));
    b.set_inputs(&pose(1.0));
    assert_eq!(a.leg_forces(), b.leg_forces());
}

#[test]
fn steps_within_the_tolerance_window() {
    let mut c = ladrc();
    c.set_inputs(&pose(0.0));
    // ends 5e-11 s (0.5·1e-6·T) before t_1: no sample inside, ends on sample 1
    assert_eq!(c.do_step(0.0, T - 5e-11).unwrap(), 1);
    assert!(c.at_sample());
    assert_eq!(c.clock().index(), 1);
    // ends 5e-11 s after t_2: that counts as t_2 (not passed), one sample (t_1)
    assert_eq!(c.do_step(T - 5e-11, T + 1e-10).unwrap(), 1);
    assert!(c.at_sample());
    // a sliver at a sample instant: nothing happens, the outputs stay u_k of the inputs
    let u = c.leg_forces();
    assert_eq!(c.do_step(2.0 * T + 5e-11, 1e-12).unwrap(), 0);
    assert!(c.at_sample());
    assert_eq!(c.leg_forces(), u);
    // beyond the tolerance: 2e-10 s after t_2 sample 2 is passed (taken), t is between samples
    assert_eq!(c.do_step(2.0 * T + 5e-11 + 1e-12, 1.5e-10).unwrap(), 1);
    assert!(!c.at_sample());
}

#[test]
fn snapshots_between_samples_restore_bit_exactly() {
    let mut c = ladrc();
    let drive = |c: &mut LadrcController, j0: u64, n: u64| {
        let mut trace = Vec::new();
        for j in j0..j0 + n {
            let t = j as f64 * 2.5 * T;
            c.set_inputs(&pose(t));
            trace.push(c.leg_forces().map(f64::to_bits));
            c.do_step(t, 2.5 * T).unwrap();
        }
        trace
    };
    drive(&mut c, 0, 101);
    assert!(!c.at_sample(), "the snapshot is taken between samples");
    let snap = c.snapshot();
    let bytes = c.serialize_state();
    let first = drive(&mut c, 101, 200);
    let mut r = ladrc();
    r.restore(&snap).unwrap();
    assert_eq!(drive(&mut r, 101, 200), first);
    let mut s = ladrc();
    s.deserialize_state(&bytes).unwrap();
    assert!(!s.at_sample());
    assert_eq!(drive(&mut s, 101, 200), first);
    // a corrupt sample-instant flag is refused
    let mut bad = bytes.clone();
    let flag_word = 4 + 4 * DOF + 2 * DOF + 2; // after index, inputs, output, mask, fresh
    bad[8 * flag_word] = 7;
    assert!(ladrc().deserialize_state(&bad).is_err());
}

#[test]
fn tunables_between_samples_act_from_the_next_sample() {
    let mut c = ladrc();
    c.set_inputs(&pose(1e-3));
    c.do_step(0.0, 0.5 * T).unwrap();
    let held = c.leg_forces();
    c.set_tunable("omega_c", 200.0).unwrap();
    assert_eq!(c.leg_forces(), held, "between samples the output is held");
    c.do_step(0.5 * T, 0.5 * T).unwrap();
    assert!(c.at_sample());
    let u = c.leg_forces();
    c.set_tunable("omega_c", 100.0).unwrap();
    assert_ne!(
        c.leg_forces(),
        u,
        "at a sample instant the gains act at once"
    );
}

#[test]
fn the_first_saturated_sample_is_recorded_with_its_demand() {
    let platform = PlatformParams::default();
    let mut c = Sampled::new(
        Pd::for_platform(
            &platform,
            PdParams {
                force_limit: 0.5,
                ..PdParams::default()
            },
        )
        .unwrap(),
        0.0,
    )
    .unwrap();
    let mut inp = Inputs::default();
    for k in 0..20u64 {
        inp.reference[2] = if k >= 7 { 1e-3 } else { 0.0 };
        c.set_inputs(&inp);
        c.do_step(k as f64 * 0.5 * T, 0.5 * T).unwrap();
        if k < 7 {
            assert!(c.first_saturation().is_none());
        }
    }
    let s = *c.first_saturation().unwrap();
    println!("{s:?}");
    // the reference step is set at t = 3.5·T (between samples): the first sample to use it is
    // t_4, taken in the step from 3.5·T
    assert_eq!(s.sample, 4);
    assert_eq!(s.time, 4.0 * T);
    assert!(s.demanded.abs() > 0.5 && s.applied.abs() == 0.5);
    assert_eq!(s.demanded.signum(), s.applied.signum());
    c.reset();
    assert!(c.first_saturation().is_none());
}
