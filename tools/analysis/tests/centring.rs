//! Stroke centring end to end: on the FMUs (FMI 2.0, `target/fmu/fmi2`), `centring_bandwidth`
//! = 0 with the leg lengths wired is today's loop bit for bit, and the centred swept sine above
//! f_1dB is the exact centred curve within 1 dB; on the cores, 600 s under 1 µg plus the
//! reaction wheel: no end-stop contact and the stroke bounded at the predicted value, where the
//! paper's controller reaches its end stop. Needs the FMUs (`tools/setup.sh`); set
//! `MAGLEV_ANALYSIS_SKIP_FMU=1` to skip the FMU tests explicitly.

use fmu_controller::CentringParams;
use maglev_analysis::centring::{quasi_steady_run, CHOSEN};
use maglev_analysis::centring_fmu::{swept_sine, CentredFmuLoop};
use maglev_analysis::fmu_loop::{default_fmu_dir, FmuLoop};
use maglev_analysis::sim::{ramped_sine, BaseSample, ClosedLoop};
use maglev_analysis::{Case, Control, Platform};

fn fmu_dir() -> Option<std::path::PathBuf> {
    let dir = default_fmu_dir(2);
    if dir.join("LadrcController.fmu").is_file() {
        return Some(dir);
    }
    if std::env::var_os("MAGLEV_ANALYSIS_SKIP_FMU").is_some() {
        eprintln!("SKIPPED: no FMUs in {}", dir.display());
        return None;
    }
    panic!(
        "no FMUs in {}: build them with `bash tools/setup.sh`",
        dir.display()
    );
}

fn paper_sine(_k: u64, t: f64) -> BaseSample {
    let (p, v, a) = ramped_sine(t, 1e-4, 60.6, 0.0);
    let mut b = BaseSample::default();
    b.pose[0] = p;
    b.vel[0] = v;
    b.acc[0] = a;
    b
}

#[test]
fn zero_bandwidth_on_the_fmus_is_todays_loop_bit_for_bit() {
    let Some(dir) = fmu_dir() else { return };
    let rec = |lp: &mut dyn ClosedLoop| {
        let mut v = Vec::new();
        lp.run(5000, &mut paper_sine, &mut |_, r| {
            v.extend(
                r.pose
                    .iter()
                    .chain(&r.force)
                    .chain(&r.acc)
                    .map(|x| x.to_bits()),
            );
        })
        .unwrap();
        v
    };
    let case = Case::new(Platform::Maglev, Control::PAPER_LADRC);
    let today = rec(&mut FmuLoop::new(case, &dir).unwrap());
    let wired = rec(&mut CentredFmuLoop::new(&dir, CentringParams::default()).unwrap());
    assert_eq!(today.len(), wired.len());
    assert!(today == wired, "centring_bandwidth = 0 changed the loop");
}

#[test]
fn centred_swept_sine_on_the_fmus_matches_the_exact_curve_above_f_1db() {
    let Some(dir) = fmu_dir() else { return };
    // f_1dB of the chosen design (order 2, ζ = 1, ω_n = 2π·0.01 rad/s) is 56 Hz.
    let pts = swept_sine(&dir, CHOSEN, &[60.0, 120.0, 300.0]).unwrap();
    for p in &pts {
        let db = 20.0 * (p.measured / p.exact).log10();
        println!(
            "{:.0} Hz: FMUs {:.4e}, exact {:.4e}, {db:+.3} dB",
            p.f, p.measured, p.exact
        );
        assert!(db.abs() < 1.0, "{} Hz: {db} dB", p.f);
    }
}

#[test]
fn six_hundred_seconds_of_drag_stay_inside_the_stroke_with_centring() {
    let with = quasi_steady_run(CHOSEN, 600.0, 18).unwrap();
    let without = quasi_steady_run(CentringParams::default(), 60.0, 18).unwrap();
    println!(
        "with centring: end stop {:?}, peak stroke {:.4e} m, at 600 s {:.4e} m",
        with.end_stop, with.peak_stroke, with.final_stroke
    );
    println!("without: end stop at {:?} s", without.end_stop);
    assert!(with.end_stop.is_none());
    assert!(with.peak_stroke < 0.5 * 0.01, "{}", with.peak_stroke);
    // bounded: the stroke at 600 s is the steady one (no growth over the last 5 min)
    assert!((with.final_stroke - with.peak_stroke).abs() < 0.02 * with.peak_stroke);
    let t = without
        .end_stop
        .expect("the paper's controller reaches its end stop");
    assert!(t > 40.0 && t < 55.0, "{t}");
}
