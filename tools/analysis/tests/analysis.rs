//! Checks of the analysis: the exact sampled-data transmissibility (a) against the
//! swept-sine co-simulation of the FMUs (b) and of the cores, the report's table against the
//! plant and controller results, the reduction of (a) to the continuous loop, the identified
//! controller against the controller core, and the one-third-octave band RMS.
//!
//! The FMU test needs the built FMUs (`cargo run --release -p fmu-bundle`, done by
//! `tools/setup.sh`); set `MAGLEV_ANALYSIS_SKIP_FMU=1` to skip it explicitly.
//!
//! Run: `cargo test --release -p maglev-analysis` (well under a minute).

use maglev_analysis::config::{Case, Control, Platform};
use maglev_analysis::exact::{BaseHold, ContinuousModel, DiscreteController, SampledDataModel};
use maglev_analysis::linalg::db;
use maglev_analysis::octave::{third_octave_rms, Band};
use maglev_analysis::parallel;
use maglev_analysis::sim::{ClosedLoop, CoreLoop};
use maglev_analysis::sweep;

/// Frequencies of the (a) vs (b) checks, rad/s: below, at and above the resonance, and at
/// ω·T = 1.
const FREQS: [f64; 4] = [10.0, 60.6, 1000.0, 10000.0];

/// Measure `case` at FREQS on loops from `make` and compare with (a): within 1 dB of the
/// FMU-hold variant everywhere (every pose entry above noise), within 1 dB of the physical
/// sinusoid below ω·T = 0.8. Returns the largest deviations (dB).
fn check_case(case: Case, make: &(dyn Fn(Case) -> Box<dyn ClosedLoop> + Sync)) -> (f64, f64) {
    let model = SampledDataModel::new(case).unwrap();
    let res = parallel::map(&FREQS, |&w| {
        let mut lp = make(case);
        let plan = sweep::plan_for(&model, w);
        (plan, sweep::measure(lp.as_mut(), &plan).unwrap())
    });
    let (mut worst_hold, mut worst_exact) = (0.0f64, 0.0f64);
    for (plan, m) in res {
        for d in 0..3 {
            let h = model
                .response(plan.omega[d], d, BaseHold::SecondOrder)
                .unwrap();
            let e = model.response(plan.omega[d], d, BaseHold::Exact).unwrap();
            let big = h.pose.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for j in 0..6 {
                if h.pose[j].norm() < 1e-7 * big {
                    continue; // structural zero of the symmetric layout
                }
                let dh = db(m.pose[d][j]) - db(h.pose[j]);
                let de = db(m.pose[d][j]) - db(e.pose[j]);
                assert!(
                    dh.abs() < 1.0,
                    "{}: base {d} → {j} at {} rad/s: measured {:.4} dB vs exact (FMU hold) {:.4} dB",
                    case.label(),
                    plan.omega[d],
                    db(m.pose[d][j]),
                    db(h.pose[j])
                );
                worst_hold = worst_hold.max(dh.abs());
                if plan.omega[d] * case.sample_period < 0.8 {
                    assert!(
                        de.abs() < 1.0,
                        "{}: vs the physical sinusoid {de} dB",
                        case.label()
                    );
                    worst_exact = worst_exact.max(de.abs());
                }
            }
        }
    }
    (worst_hold, worst_exact)
}

#[test]
fn exact_vs_swept_sine_on_the_fmus_within_1_db() {
    let dir = maglev_analysis::fmu_loop::default_fmu_dir(2);
    if !dir.join("StewartPlatform.fmu").is_file() {
        if std::env::var_os("MAGLEV_ANALYSIS_SKIP_FMU").is_some() {
            eprintln!(
                "SKIPPED: no FMUs in {} (MAGLEV_ANALYSIS_SKIP_FMU set)",
                dir.display()
            );
            return;
        }
        panic!(
            "no FMUs in {}: build them with `cargo run --release -p fmu-bundle` (or set MAGLEV_ANALYSIS_SKIP_FMU=1)",
            dir.display()
        );
    }
    for case in Case::fig7() {
        let d2 = dir.clone();
        let (h, e) = check_case(case, &move |c| {
            Box::new(maglev_analysis::fmu_loop::FmuLoop::new(c, &d2).unwrap())
        });
        println!(
            "FMUs, {}: largest |(b) − (a, FMU hold)| {h:.2e} dB, |(b) − (a)| (ωT < 0.8) {e:.2e} dB",
            case.label()
        );
        // tighter than the 1 dB requirement: the sweep resolves the model to ~1e-3 dB
        assert!(h < 0.05, "{h}");
    }
}

#[test]
fn exact_vs_swept_sine_on_the_cores_within_1_db() {
    for case in [Case::fig7()[0], Case::fig7()[3]] {
        let (h, e) = check_case(case, &|c| Box::new(CoreLoop::new(c)));
        println!(
            "cores, {}: largest |(b) − (a, FMU hold)| {h:.2e} dB, |(b) − (a)| {e:.2e} dB",
            case.label()
        );
        assert!(h < 0.05, "{h}");
    }
}

#[test]
fn table_numbers_match_the_paper_and_the_core_results() {
    let amp = |case: Case| {
        SampledDataModel::new(case)
            .unwrap()
            .response(60.6, 0, BaseHold::Exact)
            .unwrap()
            .pose[0]
            .norm()
            * 1e-4
    };
    let [el, el_l, mg, mg_l] = Case::fig7().map(amp);
    println!("exact × 1e-4 m at 60.6 rad/s: elastic {el:.4e}, elastic+LADRC {el_l:.4e}, maglev {mg:.4e}, maglev+LADRC {mg_l:.4e}");
    // the paper
    assert!((el / 1.7e-3 - 1.0).abs() < 0.05, "elastic resonance {el:e}");
    assert!(mg_l < 1e-7, "maglev + LADRC {mg_l:e}");
    // the time-domain results with the cores (fmu-controller/README.md), 1 %
    for (got, want) in [
        (el, 1.674e-3),
        (mg, 9.27e-7),
        (mg_l, 5.50e-8),
        (el_l, 7.9e-6),
    ] {
        assert!((got / want - 1.0).abs() < 0.01, "{got:e} vs {want:e}");
    }
    // the paper's 60.6 rad/s is the elastic platform's x-dominant resonance: a local maximum
    let m = SampledDataModel::new(Case::fig7()[0]).unwrap();
    let t = |w: f64| m.response(w, 0, BaseHold::Exact).unwrap().pose[0].norm();
    assert!(t(60.6) > t(59.0) && t(60.6) > t(62.0));
}

#[test]
fn exact_curve_reduces_to_the_continuous_loop() {
    // Uncontrolled: no sampling in the loop, equal at every frequency.
    for platform in Platform::ALL {
        let case = Case::new(platform, Control::Uncontrolled);
        let (s, c) = (
            SampledDataModel::new(case).unwrap(),
            ContinuousModel::new(case).unwrap(),
        );
        for w in [0.1, 1.0, 60.6, 1e3, 1e4] {
            for d in 0..3 {
                let (a, b) = (
                    s.response(w, d, BaseHold::Exact).unwrap(),
                    c.response(w, d).unwrap(),
                );
                for j in 0..6 {
                    let scale = b.pose.iter().map(|z| z.norm()).fold(0.0, f64::max);
                    assert!(
                        (a.pose[j] - b.pose[j]).norm() < 1e-9 * scale,
                        "{platform:?} {w} {d} {j}"
                    );
                }
            }
        }
    }
    // LADRC: the sampled loop tends to the continuous design as T → 0, first order in T.
    for platform in Platform::ALL {
        let dev = |t: f64, w: f64| {
            let case = Case {
                sample_period: t,
                ..Case::new(platform, Control::PAPER_LADRC)
            };
            let s = SampledDataModel::new(case).unwrap();
            let c = ContinuousModel::new(case).unwrap();
            db(s.response(w, 0, BaseHold::Exact).unwrap().pose[0])
                - db(c.response(w, 0).unwrap().pose[0])
        };
        let (d4, d5, d6) = (dev(1e-4, 1.0), dev(1e-5, 1.0), dev(1e-6, 1.0));
        println!("{platform:?} + LADRC, sampled − continuous at 1 rad/s: T=1e-4 {d4:.4} dB, 1e-5 {d5:.5} dB, 1e-6 {d6:.6} dB");
        assert!(d4.abs() < 0.2);
        assert!(d6.abs() < 0.002, "{d6}");
        assert!((d4 / d5 - 10.0).abs() < 1.5, "first order: {}", d4 / d5);
        for w in [0.1, 1.0, 10.0, 60.6] {
            assert!(dev(1e-6, w).abs() < 0.01, "{platform:?} {w}");
        }
    }
}

#[test]
fn identified_controller_reproduces_the_controller_core() {
    use fmu_controller::{Inputs, Ladrc, LadrcParams, SampleLaw, Sampled};
    let platform = Platform::Maglev.params();
    let params = LadrcParams {
        omega_o: 3000.0,
        omega_c: 300.0,
        ..LadrcParams::default()
    };
    let k = DiscreteController::ladrc(&platform, params).unwrap();
    let mut core = Sampled::new(Ladrc::for_platform(&platform, params).unwrap(), 0.0).unwrap();
    // Random test inputs: seeded Gaussian draws of 1e-8 on every channel.
    let gauss = maglev_analysis::noise::SensorNoise {
        sigma_translation: 1e-8,
        sigma_rotation: 1e-8,
        seed: 3,
    };
    let mut rng = 0u64;
    let draw = |k: &mut u64| {
        *k += 1;
        gauss.at(*k)
    };
    // one sample first: afterwards the observer's measurement gain is the steady one
    core.set_inputs(&Inputs {
        pose: draw(&mut rng),
        ..Inputs::default()
    });
    core.do_step(0.0, 1e-4).unwrap();
    let s1 = core.law().state();
    let mut xi = nalgebra::DVector::<f64>::zeros(24);
    for i in 0..6 {
        for q in 0..3 {
            xi[4 * i + q] = s1.channels[i].predicted[q];
        }
        xi[4 * i + 3] = s1.channels[i].y_held;
    }
    let mut worst: f64 = 0.0;
    for step in 1..2000u32 {
        let y = draw(&mut rng);
        core.set_inputs(&Inputs {
            pose: y,
            ..Inputs::default()
        });
        let f_core = core.leg_forces();
        let yv = nalgebra::DVector::from_column_slice(&y);
        let f_lin = &k.c * &xi + &k.d * &yv;
        let scale = f_core.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for i in 0..6 {
            worst = worst.max((f_core[i] - f_lin[i]).abs() / scale);
        }
        xi = &k.a * &xi + &k.b * &yv;
        core.do_step(f64::from(step) * 1e-4, 1e-4).unwrap();
    }
    println!(
        "identified LADRC vs core over 2000 random samples: max relative force error {worst:.1e}"
    );
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn third_octave_band_rms_of_a_sinusoid_is_its_rms() {
    let dt = 1e-3;
    let n = 1 << 16; // 65.5 s, bins 0.0153 Hz
    for (f, a) in [(10.0, 1.0), (1.0, 0.25), (63.0, 3e-6), (5.3, 2.0)] {
        let x: Vec<f64> = (0..n)
            .map(|k| a * (2.0 * std::f64::consts::PI * f * k as f64 * dt + 0.3).sin() + 0.7)
            .collect();
        let s = third_octave_rms(&x, dt, 0.5, 200.0);
        let band = Band::range(0.5, 200.0)
            .into_iter()
            .find(|b| b.lower <= f && f < b.upper)
            .unwrap();
        let i = s.bands.iter().position(|b| b.index == band.index).unwrap();
        let want = a / 2f64.sqrt();
        println!(
            "sine {a} at {f} Hz: band {:.3} Hz RMS {:.6e} (want {want:.6e}), total {:.6e}",
            band.centre, s.rms[i], s.total_rms
        );
        assert!(
            (s.rms[i] / want - 1.0).abs() < 0.01,
            "{} vs {want}",
            s.rms[i]
        );
        for (k, r) in s.rms.iter().enumerate() {
            if k != i {
                assert!(
                    *r < 0.05 * want,
                    "leak into band {}: {r}",
                    s.bands[k].centre
                );
            }
        }
        assert!((s.total_rms / want - 1.0).abs() < 0.01);
    }
}
