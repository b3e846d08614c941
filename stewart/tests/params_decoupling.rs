//! Parameter defaults and validation, and the LADRC decoupling matrix.

use nalgebra::{Vector3, Vector6};
use stewart::{
    decoupling_matrix, inverse_decoupling_matrix, nominal_generalized_mass, nominal_h_p, Inputs,
    Plant, PlatformParams, PARAMETER_NAMES,
};

#[test]
fn defaults_are_parameters_json() {
    let p = PlatformParams::default();
    assert_eq!(p.mass, 8.14);
    assert_eq!(p.base_pair_half_angle, 0.08067635827175917);
    assert_eq!(p.backemf_damping, 2.0);
    assert_eq!(p.leg_stiffness, 0.0);
    assert_eq!(p.max_internal_step, 1e-4);
    let e = PlatformParams::elastic();
    assert_eq!(e.leg_stiffness, 19304.484721077693);
    assert_eq!(e.leg_damping, 14.01645755325773);
    assert_eq!(e.backemf_damping, 0.0);
    assert!(p.validate().is_ok() && e.validate().is_ok());
    assert!(p.with_leg_masses().validate().is_ok());
    // name-based access covers every field
    let mut q = p;
    for (k, n) in PARAMETER_NAMES.iter().enumerate() {
        let v = q.get(n).expect("known name");
        q.set(n, v + 1e-3 * (k as f64 + 1.0)).expect("settable");
        assert_eq!(q.get(n), Some(v + 1e-3 * (k as f64 + 1.0)));
    }
    assert_ne!(q, p);
    assert!(q.get("no_such").is_none());
    assert!(q.set("no_such", 1.0).is_err());
}

#[test]
fn validation_names_the_offending_parameter() {
    let cases: Vec<(&str, PlatformParams)> = vec![
        (
            "mass",
            PlatformParams {
                mass: 0.0,
                ..Default::default()
            },
        ),
        (
            "height",
            PlatformParams {
                height: -0.1,
                ..Default::default()
            },
        ),
        (
            "top_joint_radius",
            PlatformParams {
                top_joint_radius: 0.0,
                ..Default::default()
            },
        ),
        (
            "inertia_yy",
            PlatformParams {
                inertia_yy: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "leg_damping",
            PlatformParams {
                leg_damping: -1.0,
                ..Default::default()
            },
        ),
        (
            "endstop_stiffness",
            PlatformParams {
                endstop_stiffness: -1.0,
                ..Default::default()
            },
        ),
        (
            "max_internal_step",
            PlatformParams {
                max_internal_step: 0.0,
                ..Default::default()
            },
        ),
        (
            "leg_upper_mass",
            PlatformParams {
                leg_upper_mass: -0.1,
                ..Default::default()
            },
        ),
        (
            "gravity_z",
            PlatformParams {
                gravity_z: f64::INFINITY,
                ..Default::default()
            },
        ),
        (
            "inertia_zz",
            PlatformParams {
                inertia_zz: 0.2,
                ..Default::default()
            },
        ),
        (
            "base_pair_half_angle",
            PlatformParams {
                base_pair_half_angle: 1.2,
                ..Default::default()
            },
        ),
        (
            "leg_stroke",
            PlatformParams {
                leg_stroke: 0.5,
                ..Default::default()
            },
        ),
    ];
    for (name, p) in cases {
        let err = p.validate().expect_err(name);
        assert_eq!(err.parameter, name, "{err}");
        assert!(err.to_string().contains(name));
        assert!(Plant::new(&p).is_err());
        assert!(decoupling_matrix(&p).is_err());
    }
}

#[test]
fn decoupling_matrix_maps_leg_forces_to_nominal_accelerations() {
    for p in [
        PlatformParams::default(),
        PlatformParams::elastic(),
        PlatformParams::default().with_leg_masses(),
    ] {
        let b = decoupling_matrix(&p).expect("regular");
        let binv = inverse_decoupling_matrix(&p).expect("regular");
        assert!((b * binv - nalgebra::Matrix6::identity()).norm() < 1e-10);
        let j = nominal_generalized_mass(&p).expect("valid");
        let hp = nominal_h_p(&p).expect("valid");
        assert!((j * b - hp).norm() < 1e-12 * hp.norm());
        // the plant at rest at nominal accelerates by B·F_a
        let plant = Plant::new(&p).expect("valid");
        let f = [3.0, -1.0, 2.0, 0.5, -2.5, 1.0];
        let inp = Inputs {
            leg_force: f,
            ..Default::default()
        };
        let acc = Vector6::from(plant.outputs(&inp).payload_acc);
        let want = b * Vector6::from(f);
        assert!((acc - want).norm() < 1e-12 * want.norm(), "{acc} vs {want}");
        // the columns of H_p are unit forces along the legs
        for i in 0..6 {
            let t = Vector3::new(hp[(0, i)], hp[(1, i)], hp[(2, i)]);
            assert!((t.norm() - 1.0).abs() < 1e-14);
        }
    }
    // massless legs: J_p = diag(m, m, m, Ixx, Iyy, Izz)
    let j = nominal_generalized_mass(&PlatformParams::default()).expect("valid");
    let d = [8.14, 8.14, 8.14, 0.041, 0.044, 0.08];
    for r in 0..6 {
        for c in 0..6 {
            assert_eq!(j[(r, c)], if r == c { d[r] } else { 0.0 });
        }
    }
    // a user constructs the parameters by field name
    let custom = PlatformParams {
        base_joint_radius: 0.165,
        top_joint_radius: 0.15,
        height: 0.08,
        ..PlatformParams::default()
    };
    assert!(stewart::decoupling_matrix(&custom).is_ok());
}

#[test]
fn outputs_follow_the_interface() {
    let p = PlatformParams::elastic();
    let pose = [1e-3, -2e-3, 3e-3, 0.01, -0.02, 0.03];
    let vel = [0.1, 0.2, -0.1, 0.3, -0.2, 0.1];
    let plant = Plant::with_initial(&p, &pose, &vel, 0.0).expect("valid");
    let inp = Inputs::default();
    let o = plant.outputs(&inp);
    for i in 0..6 {
        assert!((o.payload_pose[i] - pose[i]).abs() < 1e-15);
        assert_eq!(o.payload_vel[i], vel[i]);
    }
    // leg velocities are the time derivative of leg lengths along the motion
    let mut q = plant.clone();
    let h = 1e-6;
    q.step(&inp, h).expect("step");
    let o2 = q.outputs(&inp);
    for i in 0..6 {
        // trapezoidal: (l(h) − l(0))/h = (l̇(0) + l̇(h))/2 + O(h²)
        let fd = (o2.leg_length[i] - o.leg_length[i]) / h;
        let mean = 0.5 * (o.leg_velocity[i] + o2.leg_velocity[i]);
        assert!((fd - mean).abs() < 1e-8, "leg {i}: {fd} vs {mean}");
    }
    // base reaction of massless legs: −H_b F, which at rest equals the pure spring forces
    let f_total: f64 = o.base_reaction[..3]
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt();
    assert!(f_total > 0.0);
    // accelerations depend directly on the leg forces
    let mut inp2 = inp;
    inp2.leg_force[2] = 10.0;
    assert_ne!(plant.outputs(&inp2).payload_acc, o.payload_acc);
    assert_eq!(plant.outputs(&inp2).payload_pose, o.payload_pose);
}
