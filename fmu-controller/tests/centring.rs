//! Stroke centring ([`fmu_controller::centring`]) on the plant core (stewart::Plant), no FFI:
//! `centring_bandwidth` = 0 is the controller without centring bit for bit; with centring a
//! constant 1 µg base acceleration is held at the predicted steady stroke (a/ω_n² for order 2,
//! (2ζ+1)a/ω_n² for order 3), where the inertial controller lets the stroke grow as ½at².

#![allow(clippy::needless_range_loop)]

use fmu_controller::{
    CentringParams, Inputs, Ladrc, LadrcParams, Pd, PdParams, SampleLaw, Sampled,
};
use stewart::{Plant, PlatformParams};

const H: f64 = 1e-4;
const MICRO_G: f64 = 9.80665e-6;

/// Relative displacement payload_x − base_x over a run under a constant acceleration `a`
/// along x from rest at t = 0: (final value, peak |value|).
fn run_constant_acceleration<L: SampleLaw>(
    mut ctrl: Sampled<L>,
    a: f64,
    duration: f64,
) -> (f64, f64) {
    let platform = PlatformParams::default();
    let mut plant = Plant::new(&platform).expect("plant");
    let mut pin = stewart::Inputs::default();
    let n = (duration / H).round() as u64;
    let (mut last, mut peak) = (0.0, 0.0f64);
    for k in 0..n {
        let t = k as f64 * H;
        pin.base_pose[0] = 0.5 * a * t * t;
        pin.base_vel[0] = a * t;
        pin.base_acc[0] = a;
        let out = plant.outputs(&pin);
        last = out.payload_pose[0] - pin.base_pose[0];
        peak = peak.max(last.abs());
        ctrl.set_inputs(&Inputs {
            pose: out.payload_pose,
            velocity: out.payload_vel,
            leg_lengths: out.leg_length,
            ..Inputs::default()
        });
        pin.leg_force = ctrl.outputs().forces;
        plant.step(&pin, H).expect("plant step");
        ctrl.do_step(t, H).expect("controller step");
    }
    (last, peak)
}

fn ladrc(centring: CentringParams) -> Sampled<Ladrc> {
    let p = LadrcParams {
        centring,
        ..LadrcParams::default()
    };
    Sampled::new(
        Ladrc::for_platform(&PlatformParams::default(), p).unwrap(),
        0.0,
    )
    .unwrap()
}

fn pd(centring: CentringParams) -> Sampled<Pd> {
    let p = PdParams {
        centring,
        ..PdParams::default()
    };
    Sampled::new(
        Pd::for_platform(&PlatformParams::default(), p).unwrap(),
        0.0,
    )
    .unwrap()
}

/// ω_n = 0: the leg lengths are not read and every output, state word and snapshot byte is
/// that of the controller built without centring parameters (LADRC and PD), over 2000 samples
/// of varying inputs, including leg lengths that would move a centred payload.
#[test]
fn zero_bandwidth_is_the_controller_without_centring() {
    fn check<L: SampleLaw>(mut a: Sampled<L>, mut b: Sampled<L>) {
        for k in 0..2000u32 {
            let x = f64::from(k) * 1e-3;
            let mut inp = Inputs {
                pose: std::array::from_fn(|i| 1e-4 * (x * (i as f64 + 1.3)).sin()),
                reference: std::array::from_fn(|i| 2e-5 * (x * 0.7 + i as f64).cos()),
                velocity: std::array::from_fn(|i| 1e-3 * (x * (i as f64 + 0.4)).cos()),
                leg_lengths: [0.0; 6],
            };
            a.set_inputs(&inp);
            inp.leg_lengths = std::array::from_fn(|i| 0.16 + 1e-3 * (x + i as f64).sin());
            b.set_inputs(&inp);
            let (fa, fb) = (a.outputs().forces, b.outputs().forces);
            assert!(
                fa.iter().zip(&fb).all(|(p, q)| p.to_bits() == q.to_bits()),
                "sample {k}"
            );
            a.do_step(f64::from(k) * H, H).unwrap();
            b.do_step(f64::from(k) * H, H).unwrap();
        }
        assert_eq!(a.law().state(), b.law().state());
    }
    let off = CentringParams::default();
    assert_eq!(off.bandwidth, 0.0);
    let plain_ladrc = Sampled::new(
        Ladrc::for_platform(&PlatformParams::default(), LadrcParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    check(plain_ladrc, ladrc(off));
    let plain_pd = Sampled::new(
        Pd::for_platform(&PlatformParams::default(), PdParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    check(plain_pd, pd(off));
    // And the same law as before centring existed: the closed-loop figures of
    // tests/closed_loop.rs are unchanged (they are the paper's; run there).
}

/// Constant 1 µg along x for 60 s at ω_n = 2π·0.05 rad/s: the stroke settles at the predicted
/// value (the payload lags the base by a/ω_n² resp. 3a/ω_n²), the peak is no larger than the
/// steady stroke (no overshoot at ζ = 1 for order 2; order 3 within 10 %), where without
/// centring it is ½at² = 17.7 mm.
#[test]
fn constant_acceleration_is_held_at_the_predicted_stroke() {
    let a = MICRO_G;
    let wn = 2.0 * std::f64::consts::PI * 0.05;
    for order in [2u32, 3] {
        let c = CentringParams {
            bandwidth: wn,
            order,
            damping: 1.0,
        };
        let want = c.steady_stroke(a);
        for (name, (last, peak)) in [
            ("LADRC", run_constant_acceleration(ladrc(c), a, 60.0)),
            ("PD", run_constant_acceleration(pd(c), a, 60.0)),
        ] {
            println!(
                "{name} order {order}: stroke at 60 s {:.4e} m, peak {:.4e} m, predicted {:.4e} m",
                -last, peak, want
            );
            assert!(
                (-last - want).abs() < 0.03 * want,
                "{name} order {order}: {last} vs {want}"
            );
            assert!(peak < 1.1 * want, "{name} order {order}: peak {peak}");
        }
    }
    let (last, _) = run_constant_acceleration(ladrc(CentringParams::default()), a, 20.0);
    println!(
        "LADRC without centring: stroke at 20 s {:.4e} m (½at² = {:.4e} m)",
        -last,
        0.5 * a * 400.0
    );
    assert!((-last - 0.5 * a * 400.0).abs() < 0.02 * 0.5 * a * 400.0);
}

#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;

/// A centred controller's steps (the first sample's steady-state start included) allocate
/// nothing.
#[test]
fn centred_steps_do_not_allocate() {
    for order in [2u32, 3] {
        let mut c = ladrc(CentringParams {
            bandwidth: 0.1,
            order,
            damping: 1.0,
        });
        let inp = Inputs {
            pose: [1e-4; 6],
            leg_lengths: [0.162; 6],
            ..Inputs::default()
        };
        let ((), n) = alloc_counter::count(|| {
            for k in 0..1000u32 {
                c.set_inputs(&inp);
                let _ = c.outputs();
                c.do_step(f64::from(k) * H, H).unwrap();
            }
        });
        assert_eq!(n, 0, "order {order}");
    }
}
