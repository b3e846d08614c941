//! The controller cores on their own: timing, force limit, parameters, tuning, snapshots.
//!
//! The MIMO test plant is ẍ = B·F + f with the platform's own B (a double integrator per DOF
//! once decoupled), integrated exactly over each sample with F and f held.

#![allow(clippy::needless_range_loop)]

use fmu_controller::{
    ControllerError, Decoupling, Inputs, Ladrc, LadrcController, LadrcParams, Passive,
    PassiveParams, Pd, PdParams, SampleLaw, Sampled, DOF,
};
use nalgebra::Vector6;
use stewart::PlatformParams;

const T: f64 = 1e-4;

fn ladrc(params: LadrcParams) -> LadrcController {
    Sampled::new(
        Ladrc::for_platform(&PlatformParams::default(), params).unwrap(),
        0.0,
    )
    .unwrap()
}

/// ẍ = B F + f, exact for F, f held over h.
struct MimoPlant {
    b: nalgebra::Matrix6<f64>,
    x: Vector6<f64>,
    v: Vector6<f64>,
}

impl MimoPlant {
    fn new() -> Self {
        Self {
            b: stewart::decoupling_matrix(&PlatformParams::default()).unwrap(),
            x: Vector6::zeros(),
            v: Vector6::zeros(),
        }
    }
    fn step(&mut self, forces: &[f64; DOF], f: &[f64; DOF], h: f64) {
        let a = self.b * Vector6::from(*forces) + Vector6::from(*f);
        self.x += self.v * h + a * (0.5 * h * h);
        self.v += a * h;
    }
    fn pose(&self) -> [f64; DOF] {
        self.x.into()
    }
}

fn inputs_with_pose(pose: [f64; DOF]) -> Inputs {
    Inputs {
        pose,
        ..Inputs::default()
    }
}

#[test]
fn observer_starts_at_the_measurement_and_outputs_feed_through() {
    let mut c = ladrc(LadrcParams::default());
    let y = [1e-3, -2e-3, 5e-4, 1e-3, 0.0, -1e-3];
    // reference = measurement: z = (y, 0, 0) gives U = 0, F = 0 exactly
    c.set_inputs(&Inputs {
        pose: y,
        reference: y,
        ..Inputs::default()
    });
    assert_eq!(c.leg_forces(), [0.0; DOF]);
    // reference 0: U = −k_p y, F = B⁻¹U, at once (direct feedthrough, nothing advanced)
    c.set_inputs(&inputs_with_pose(y));
    let (kp, _) = c.law().gains();
    let b_inv = stewart::inverse_decoupling_matrix(&PlatformParams::default()).unwrap();
    let expect = b_inv * (Vector6::from(y) * -kp);
    let f = c.leg_forces();
    for i in 0..DOF {
        assert!(
            (f[i] - expect[i]).abs() < 1e-9 * expect.amax(),
            "{f:?} vs {expect:?}"
        );
    }
    assert_eq!(c.clock().index(), 0);
    // B from the platform parameters, not fixed numbers: a heavier payload needs more force
    let heavy = PlatformParams {
        mass: 2.0 * PlatformParams::default().mass,
        ..PlatformParams::default()
    };
    let mut c2 = Sampled::new(
        Ladrc::for_platform(&heavy, LadrcParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    c2.set_inputs(&inputs_with_pose([1e-3, 0.0, 0.0, 0.0, 0.0, 0.0]));
    c.set_inputs(&inputs_with_pose([1e-3, 0.0, 0.0, 0.0, 0.0, 0.0]));
    let (f1, f2) = (c.leg_forces(), c2.leg_forces());
    for i in 0..DOF {
        assert!((f2[i] - 2.0 * f1[i]).abs() < 1e-9 * f1[i].abs().max(1e-12));
    }
}

#[test]
fn a_step_of_n_samples_equals_n_steps_of_one_sample() {
    let mut a = ladrc(LadrcParams::default());
    let mut b = ladrc(LadrcParams::default());
    let inp = Inputs {
        pose: [1e-4, 2e-4, -1e-4, 1e-3, 0.0, 3e-4],
        reference: [0.0, 1e-4, 0.0, 0.0, 0.0, 0.0],
        ..Inputs::default()
    };
    a.set_inputs(&inp);
    b.set_inputs(&inp);
    assert_eq!(a.do_step(0.0, 10.0 * T).unwrap(), 10);
    for k in 0..10 {
        assert_eq!(b.do_step(k as f64 * T, T).unwrap(), 1);
    }
    assert_eq!(a.snapshot(), b.snapshot());
    assert_eq!(a.leg_forces(), b.leg_forces());
    assert_eq!(a.clock().index(), 10);
    // the sample counter is an integer: 1e-3 s steps land exactly on t_k
    assert_eq!(a.time(), 10.0 * T);
}

#[test]
fn any_step_is_accepted_and_bad_ones_leave_the_state_alone() {
    let mut c = ladrc(LadrcParams::default());
    c.set_inputs(&inputs_with_pose([1e-4; DOF]));
    c.do_step(0.0, T).unwrap();
    // 1.5 samples from t_1: sample 1 at the start, sample 2 inside; 2.5·T is between samples
    let mut d = c.clone();
    assert_eq!(d.do_step(T, 1.5 * T).unwrap(), 2);
    assert!(!d.at_sample());
    assert_eq!(d.clock().index(), 3);
    // a step just short of a whole number of samples, within the tolerance: that many
    let mut d = c.clone();
    assert_eq!(d.do_step(T, 3.0 * T * (1.0 - 1e-7)).unwrap(), 3);
    assert!(d.at_sample());
    let before = c.snapshot();
    assert!(c.do_step(T, 0.0).is_err());
    assert!(c.do_step(T, -T).is_err());
    assert!(c.do_step(T, f64::NAN).is_err());
    assert!(matches!(
        c.do_step(5.0 * T, T),
        Err(ControllerError::TimeMismatch { .. })
    ));
    // a non-finite input is refused before it reaches the observer
    c.set_input_by_name("payload_ry", f64::NAN).unwrap();
    let err = c.do_step(T, T).unwrap_err();
    assert!(err.to_string().contains("payload_ry"), "{err}");
    c.set_input_by_name("payload_ry", 1e-4).unwrap();
    assert_eq!(c.snapshot().law, before.law);
    assert_eq!(c.snapshot().sample_index, before.sample_index);
}

#[test]
fn bad_parameters_are_rejected_with_their_name() {
    let p = PlatformParams::default();
    let cases: [(&str, LadrcParams); 7] = [
        (
            "omega_o",
            LadrcParams {
                omega_o: -1.0,
                ..Default::default()
            },
        ),
        (
            "omega_o",
            LadrcParams {
                omega_o: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "omega_c",
            LadrcParams {
                omega_c: 0.0,
                ..Default::default()
            },
        ),
        (
            "sample_period",
            LadrcParams {
                sample_period: 0.0,
                ..Default::default()
            },
        ),
        (
            "force_limit",
            LadrcParams {
                force_limit: -5.0,
                ..Default::default()
            },
        ),
        (
            "xi",
            LadrcParams {
                xi: f64::INFINITY,
                ..Default::default()
            },
        ),
        (
            "b0",
            LadrcParams {
                b0: -1.0,
                ..Default::default()
            },
        ),
    ];
    for (name, params) in cases {
        let err = Ladrc::for_platform(&p, params).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(&format!("`{name}`")), "{msg}");
        println!("rejected: {msg}");
    }
    let bad_platform = PlatformParams {
        mass: -1.0,
        ..PlatformParams::default()
    };
    let msg = Ladrc::for_platform(&bad_platform, LadrcParams::default())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("mass"), "{msg}");
    println!("rejected: {msg}");
    let msg = Pd::for_platform(
        &p,
        PdParams {
            omega_c: -3.0,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("`omega_c`"), "{msg}");
    let msg = Passive::for_platform(
        &p,
        PassiveParams {
            skyhook_damping: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("`skyhook_damping`"), "{msg}");
    // a singular B
    assert!(Decoupling::new(nalgebra::Matrix6::zeros()).is_err());
    // tuning: only the tunables, validated, and a failed retune changes nothing
    let mut c = ladrc(LadrcParams::default());
    assert!(matches!(
        c.set_tunable("xi", 0.7),
        Err(ControllerError::NotTunable("xi"))
    ));
    assert!(matches!(
        c.set_tunable("sample_period", 1e-3),
        Err(ControllerError::NotTunable(_))
    ));
    assert!(matches!(
        c.set_tunable("nonsense", 1.0),
        Err(ControllerError::UnknownParameter(_))
    ));
    let msg = c.set_tunable("omega_o", -10.0).unwrap_err().to_string();
    assert!(msg.contains("`omega_o`"), "{msg}");
    assert_eq!(c.parameter("omega_o"), Some(1000.0));
    assert_eq!(c.law().discretisation().omega_o(), 1000.0);
}

#[test]
fn force_limit_is_respected_and_the_observer_sees_the_applied_force() {
    // A constant disturbance on y and a 2 mm reference step on x with a 1 N limit: the legs
    // saturate for a while. z3 must keep estimating the true disturbance throughout, since the
    // observer is fed U_applied = B·F_clamped; had it been fed the unclamped U, z3 would be
    // off by U − U_applied (tens of m/s² here).
    let limit = 1.0;
    let mut c = ladrc(LadrcParams {
        force_limit: limit,
        ..LadrcParams::default()
    });
    let mut plant = MimoPlant::new();
    let f = [0.0, 0.02, 0.0, 0.0, 0.0, 0.0];
    let mut saturated_samples = 0;
    let mut worst_during_saturation: f64 = 0.0;
    for k in 0..5000 {
        let t = k as f64 * T;
        let mut inp = inputs_with_pose(plant.pose());
        if k >= 200 {
            inp.reference[0] = 2e-3;
        }
        c.set_inputs(&inp);
        let s = *c.outputs();
        for (i, fi) in s.forces.iter().enumerate() {
            assert!(fi.abs() <= limit, "leg {} force {fi}", i + 1);
        }
        if s.is_saturated() {
            saturated_samples += 1;
            let z = c.law().estimates(&inp);
            if k > 250 {
                worst_during_saturation = worst_during_saturation.max((z[1][2] - f[1]).abs());
            }
        }
        plant.step(&s.forces, &f, T);
        c.do_step(t, T).unwrap();
    }
    println!(
        "saturated for {saturated_samples} samples; max |z3_y − f_y| while saturated {worst_during_saturation:.3e} \
         (f_y = {})",
        f[1]
    );
    assert!(saturated_samples > 100);
    assert!(worst_during_saturation < 0.02 * f[1]);
    // and it still gets there once out of saturation
    assert!((plant.pose()[0] - 2e-3).abs() < 2e-5, "{:?}", plant.pose());
}

#[test]
fn retuning_omega_o_takes_effect_and_is_in_the_snapshot() {
    // Two identical runs with a disturbance step at 5 ms; one retunes ω_o to 3000 at 2 ms.
    let run = |retune: Option<f64>| {
        let mut c = ladrc(LadrcParams::default());
        let mut plant = MimoPlant::new();
        let mut z3 = Vec::new();
        let mut forces = Vec::new();
        let mut snap = None;
        for k in 0..200 {
            let t = k as f64 * T;
            if k == 20 {
                if let Some(wo) = retune {
                    c.set_tunable("omega_o", wo).unwrap();
                    snap = Some(c.snapshot());
                }
            }
            let f = if k >= 50 { [0.01; DOF] } else { [0.0; DOF] };
            let inp = inputs_with_pose(plant.pose());
            c.set_inputs(&inp);
            let s = *c.outputs();
            z3.push(c.law().estimates(&inp)[2][2]);
            forces.push(s.forces);
            plant.step(&s.forces, &f, T);
            c.do_step(t, T).unwrap();
        }
        (z3, forces, snap, c)
    };
    let (z3_a, f_a, _, _) = run(None);
    let (z3_b, f_b, snap, c_b) = run(Some(3000.0));
    assert_eq!(
        f_a[..21],
        f_b[..21],
        "identical until the retune takes effect"
    );
    assert_ne!(f_a[21..], f_b[21..]);
    // faster observer: after 1.5 ms (≈ 4.5/ω_o at 3000, 1.5/ω_o at 1000) the estimate of the
    // 0.01 disturbance is much further along
    let e_a = (0.01 - z3_a[65]).abs();
    let e_b = (0.01 - z3_b[65]).abs();
    println!(
        "z3 error 1.5 ms after the disturbance step: omega_o 1000: {e_a:.3e}, 3000: {e_b:.3e}"
    );
    assert!(e_b < 0.3 * e_a);
    // the snapshot carries the new ω_o and the retuned discretisation is rebuilt on restore
    let snap = snap.unwrap();
    assert_eq!(snap.law.omega_o, 3000.0);
    assert_eq!(c_b.parameter("omega_o"), Some(3000.0));
    let mut fresh = ladrc(LadrcParams::default());
    fresh.restore(&snap).unwrap();
    assert_eq!(fresh.parameter("omega_o"), Some(3000.0));
    assert_eq!(
        fresh.law().discretisation(),
        c_b.law().discretisation(),
        "restored discretisation"
    );
}

#[test]
fn snapshots_restore_bit_exactly() {
    let mut c = ladrc(LadrcParams::default());
    let mut plant = MimoPlant::new();
    let drive = |c: &mut LadrcController, plant: &mut MimoPlant, k0: usize, n: usize| {
        let mut trace = Vec::new();
        for k in k0..k0 + n {
            let t = k as f64 * T;
            let f = [1e-3 * (t * 300.0).sin(), 0.0, 2e-3, 0.0, 1e-3, 0.0];
            c.set_inputs(&inputs_with_pose(plant.pose()));
            let s = *c.outputs();
            plant.step(&s.forces, &f, T);
            c.do_step(t, T).unwrap();
            trace.push(s.forces.map(f64::to_bits));
        }
        trace
    };
    drive(&mut c, &mut plant, 0, 300);
    c.set_tunable("omega_c", 120.0).unwrap();
    let snap = c.snapshot();
    let bytes = c.serialize_state();
    let plant_saved = (plant.x, plant.v);
    let first = drive(&mut c, &mut plant, 300, 300);
    // restore from the plain-data snapshot
    (plant.x, plant.v) = plant_saved;
    let mut r = ladrc(LadrcParams::default());
    r.restore(&snap).unwrap();
    assert_eq!(r.snapshot(), snap);
    let second = drive(&mut r, &mut plant, 300, 300);
    assert_eq!(first, second);
    // and from the serialized bytes
    (plant.x, plant.v) = plant_saved;
    let mut s = ladrc(LadrcParams::default());
    s.deserialize_state(&bytes).unwrap();
    assert_eq!(s.parameter("omega_c"), Some(120.0));
    let third = drive(&mut s, &mut plant, 300, 300);
    assert_eq!(first, third);
    // corrupt or foreign bytes are refused
    assert!(s.deserialize_state(&bytes[..bytes.len() - 8]).is_err());
    let mut pd = Sampled::new(
        Pd::for_platform(&PlatformParams::default(), PdParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    assert!(pd.deserialize_state(&bytes).is_err());
    // reset: back to sample 0, initial observer
    s.reset();
    assert_eq!(s.clock().index(), 0);
    s.set_inputs(&Inputs {
        pose: [1e-3; DOF],
        reference: [1e-3; DOF],
        ..Inputs::default()
    });
    assert_eq!(s.leg_forces(), [0.0; DOF]);
}

#[test]
fn retuning_omega_c_and_b0_changes_the_outputs_at_once() {
    let mut c = ladrc(LadrcParams::default());
    c.set_inputs(&inputs_with_pose([1e-5, 0.0, 0.0, 0.0, 0.0, 0.0]));
    let f100 = c.leg_forces();
    c.set_tunable("omega_c", 200.0).unwrap();
    let f200 = c.leg_forces();
    c.set_tunable("b0", 2.0).unwrap();
    let f200_b2 = c.leg_forces();
    assert!(!c.outputs().is_saturated());
    let scale = f100.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    for i in 0..DOF {
        assert!((f200[i] - 4.0 * f100[i]).abs() <= 1e-12 * scale);
        assert!((f200_b2[i] - 2.0 * f100[i]).abs() <= 1e-12 * scale);
    }
    assert_eq!(c.snapshot().law.b0, 2.0);
}

#[test]
fn pd_law_and_limits() {
    let p = PlatformParams::default();
    let mut c = Sampled::new(Pd::for_platform(&p, PdParams::default()).unwrap(), 0.0).unwrap();
    assert_eq!(Sampled::<Pd>::input_names().count(), 24);
    let inp = Inputs {
        pose: [1e-3, 0.0, -1e-3, 0.0, 2e-3, 0.0],
        reference: [0.0, 5e-4, 0.0, 0.0, 0.0, 0.0],
        velocity: [0.0, 0.0, 1e-2, 0.0, 0.0, -3e-2],
        ..Inputs::default()
    };
    c.set_inputs(&inp);
    let (kp, kd) = c.law().gains();
    assert_eq!((kp, kd), (900.0, 60.0));
    let mut u = [0.0; DOF];
    for i in 0..DOF {
        u[i] = kp * (inp.reference[i] - inp.pose[i]) - kd * inp.velocity[i];
    }
    let expect = stewart::inverse_decoupling_matrix(&p).unwrap() * Vector6::from(u);
    let f = c.leg_forces();
    for i in 0..DOF {
        assert!((f[i] - expect[i]).abs() < 1e-9 * expect.amax());
    }
    c.set_tunable("omega_c", 60.0).unwrap();
    assert_eq!(c.law().gains(), (3600.0, 120.0));
    assert!(c.set_tunable("omega_o", 1.0).is_err());
    // limit
    let mut c = Sampled::new(
        Pd::for_platform(
            &p,
            PdParams {
                force_limit: 0.5,
                ..PdParams::default()
            },
        )
        .unwrap(),
        0.0,
    )
    .unwrap();
    c.set_inputs(&inputs_with_pose([0.05; DOF]));
    let s = *c.outputs();
    assert!(s.is_saturated());
    assert!(s.forces.iter().all(|f| f.abs() <= 0.5));
    c.do_step(0.0, 5.0 * T).unwrap();
    assert_eq!(c.do_step(5.0 * T, 0.7 * T).unwrap(), 1);
}

#[test]
fn passive_is_zero_or_skyhook() {
    let p = PlatformParams::default();
    let mut zero = Sampled::new(
        Passive::for_platform(&p, PassiveParams::default()).unwrap(),
        0.0,
    )
    .unwrap();
    let inp = Inputs {
        pose: [1e-3; DOF],
        reference: [2e-3; DOF],
        velocity: [1e-2, -2e-2, 3e-3, 0.1, 0.0, -0.05],
        ..Inputs::default()
    };
    zero.set_inputs(&inp);
    assert_eq!(zero.leg_forces(), [0.0; DOF]);
    zero.do_step(0.0, T).unwrap();
    let c = 40.0;
    let mut sky = Sampled::new(
        Passive::for_platform(
            &p,
            PassiveParams {
                skyhook_damping: c,
                ..PassiveParams::default()
            },
        )
        .unwrap(),
        0.0,
    )
    .unwrap();
    sky.set_inputs(&inp);
    let hp = stewart::nominal_h_p(&p).unwrap();
    let expect = hp.transpose() * Vector6::from(inp.velocity) * -c;
    let f = sky.leg_forces();
    for i in 0..DOF {
        assert!((f[i] - expect[i]).abs() < 1e-12 * expect.amax());
    }
    // it reads only the velocity: a NaN pose (unconnected/unused) does not block a step
    assert_eq!(
        Sampled::<Passive>::input_names().collect::<Vec<_>>(),
        fmu_controller::VELOCITY_INPUTS
    );
    sky.set_input_by_name("payload_x", f64::NAN).unwrap();
    sky.do_step(0.0, T).unwrap();
    assert!(sky.set_tunable("skyhook_damping", 1.0).is_err());
}

#[test]
fn law_metadata_is_consistent() {
    for spec in Ladrc::PARAMETERS {
        assert_eq!(
            ladrc(LadrcParams::default()).parameter(spec.name),
            Some(spec.default),
            "{}",
            spec.name
        );
    }
    let tunable: Vec<_> = Ladrc::PARAMETERS
        .iter()
        .filter(|p| p.tunable)
        .map(|p| p.name)
        .collect();
    assert_eq!(tunable, ["omega_o", "omega_c", "b0"]);
    assert_eq!(Ladrc::MODEL_NAME, "LadrcController");
    // Pose, reference, and the leg lengths of the stroke centring.
    let names: Vec<_> = Sampled::<Ladrc>::input_names().collect();
    assert_eq!(names[..12], fmu_controller::INPUT_NAMES[..12]);
    assert_eq!(names[12..], fmu_controller::LEG_LENGTH_INPUTS[..]);
}
