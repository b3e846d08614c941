//! Golden runs: the closed loop (stewart::Plant + controller core, Gauss–Seidel) at
//! communication steps h = n·T on integer time must give, bit for bit, the results of the
//! whole-samples timing rule the controllers had before they accepted any h > 0. The hashes
//! below were recorded from that code (FNV-1a over the bit patterns of the six leg forces at
//! every communication point and of the final payload pose).

use fmu_controller::{
    Inputs, Ladrc, LadrcParams, Passive, PassiveParams, Pd, PdParams, SampleLaw, Sampled,
    SensorNoise,
};
use stewart::{Plant, PlatformParams};

const T: f64 = 1e-4;
const A: f64 = 1e-4;
const W: f64 = 60.6;

fn fnv(h: u64, x: f64) -> u64 {
    x.to_bits().to_le_bytes().iter().fold(h, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `steps` communication steps of `n`·T from t = 0 (t = j·n·T, a product), base sine along x
/// and a 10 µm reference step on y at 50 ms. Returns the hash.
fn run<L: SampleLaw>(mut ctrl: Sampled<L>, n: u64, steps: u64) -> u64 {
    let platform = PlatformParams::default();
    let mut plant = Plant::new(&platform).unwrap();
    let mut pin = stewart::Inputs::default();
    let h = n as f64 * T;
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for j in 0..steps {
        let t = (j * n) as f64 * T;
        pin.base_pose[0] = A * (W * t).sin();
        pin.base_vel[0] = A * W * (W * t).cos();
        pin.base_acc[0] = -A * W * W * (W * t).sin();
        let out = plant.outputs(&pin);
        let mut inp = Inputs {
            pose: out.payload_pose,
            velocity: out.payload_vel,
            ..Inputs::default()
        };
        if t >= 0.05 {
            inp.reference[1] = 1e-5;
        }
        ctrl.set_inputs(&inp);
        pin.leg_force = ctrl.leg_forces();
        for f in pin.leg_force {
            hash = fnv(hash, f);
        }
        plant.step(&pin, h).unwrap();
        assert_eq!(ctrl.do_step(t, h).unwrap(), n);
    }
    for x in plant.outputs(&pin).payload_pose {
        hash = fnv(hash, x);
    }
    hash
}

fn ladrc(params: LadrcParams, noise: Option<SensorNoise>) -> Sampled<Ladrc> {
    let mut c = Sampled::new(
        Ladrc::for_platform(&PlatformParams::default(), params).unwrap(),
        0.0,
    )
    .unwrap();
    c.set_sensor_noise(noise);
    c
}

fn pd() -> Sampled<Pd> {
    Sampled::new(
        Pd::for_platform(&PlatformParams::default(), PdParams::default()).unwrap(),
        0.0,
    )
    .unwrap()
}

fn skyhook() -> Sampled<Passive> {
    Sampled::new(
        Passive::for_platform(
            &PlatformParams::default(),
            PassiveParams {
                skyhook_damping: 50.0,
                ..PassiveParams::default()
            },
        )
        .unwrap(),
        0.0,
    )
    .unwrap()
}

#[test]
fn whole_sample_steps_are_bit_identical_to_the_former_rule() {
    let saturating = LadrcParams {
        force_limit: 0.05,
        ..LadrcParams::default()
    };
    let noise = Some(SensorNoise::isotropic(1e-9, 7));
    let cases: [(&str, u64, u64); 10] = [
        (
            "ladrc h=T",
            run(ladrc(LadrcParams::default(), None), 1, 2000),
            0x5374171511b1d0ee,
        ),
        (
            "ladrc h=4T",
            run(ladrc(LadrcParams::default(), None), 4, 500),
            0x986e57136fc21b08,
        ),
        (
            "ladrc saturating h=T",
            run(ladrc(saturating, None), 1, 2000),
            0x7bbba9a8df039609,
        ),
        (
            "ladrc saturating h=3T",
            run(ladrc(saturating, None), 3, 700),
            0x0fcf4e72d71fc47c,
        ),
        (
            "ladrc noise h=T",
            run(ladrc(LadrcParams::default(), noise), 1, 2000),
            0x2c522b00298bba33,
        ),
        (
            "ladrc noise h=5T",
            run(ladrc(LadrcParams::default(), noise), 5, 400),
            0xbca9513d31f8b9ed,
        ),
        ("pd h=T", run(pd(), 1, 2000), 0x391534d21b0ddd7b),
        ("pd h=4T", run(pd(), 4, 500), 0x78a76e13ec2ca7cc),
        ("skyhook h=T", run(skyhook(), 1, 2000), 0x319e2ba5abe6af4a),
        ("skyhook h=4T", run(skyhook(), 4, 500), 0x70f6b450414ea6d5),
    ];
    for (name, got, _) in cases {
        println!("{name}: {got:#018x}");
    }
    for (name, got, want) in cases {
        assert_eq!(got, want, "{name}: {got:#018x} vs golden {want:#018x}");
    }
}
