//! Where the discrete LADRC and PD designs are stable: the closed-loop spectral radius of the
//! exact sampled-data loop (the plant linearization discretised over one sample with the leg
//! forces held, in closed loop with the controller's state-space identified from the
//! controller core itself, as in `maglev_analysis::exact`) scanned over ω_o·T, ω_c·T and b0.
//!
//! Three plants: the ideal decoupled one (ẍ = B·F per DOF, B = J_p⁻¹H_p: exactly a double
//! integrator per channel once the controller applies F = B⁻¹U), the maglev platform and the
//! elastic platform (parameters.md). The printed boundaries are what the controllers encode
//! in their tuning check (`fmu_controller::stability`), which evaluates the ideal per-channel
//! loop.
//!
//! Run: `cargo run --release -p maglev-analysis --bin stability-scan`.

use fmu_controller::{Inputs, Ladrc, LadrcParams, Pd, PdParams, SampleLaw};
use maglev_analysis::exact::DiscreteController;
use maglev_analysis::linalg::{block, polynomial_hold_discretisation, set_block};
use nalgebra::DMatrix;
use stewart::linearize::input_index;
use stewart::{linearize, OperatingPoint, PlatformParams};

const T: f64 = 1e-4;

#[derive(Clone, Copy, Debug, PartialEq)]
enum PlantKind {
    Ideal,
    Maglev,
    Elastic,
}

impl PlantKind {
    const ALL: [PlantKind; 3] = [PlantKind::Ideal, PlantKind::Maglev, PlantKind::Elastic];

    fn params(self) -> PlatformParams {
        match self {
            PlantKind::Elastic => PlatformParams::elastic(),
            _ => PlatformParams::default(),
        }
    }

    fn name(self) -> &'static str {
        match self {
            PlantKind::Ideal => "ideal (double integrator per DOF)",
            PlantKind::Maglev => "maglev platform",
            PlantKind::Elastic => "elastic platform",
        }
    }
}

/// One sample of the plant with the leg forces held: x+ = Φ x + Γ F, x = (pose, velocity).
struct Discrete {
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
}

/// The discretised plant of `kind` at T (computed once per kind).
fn plant(kind: PlantKind) -> &'static Discrete {
    use std::sync::OnceLock;
    static CACHE: [OnceLock<Discrete>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    CACHE[kind as usize].get_or_init(|| discretise(kind, T))
}

fn discretise(kind: PlantKind, t: f64) -> Discrete {
    let p = kind.params();
    if kind == PlantKind::Ideal {
        let b = stewart::decoupling_matrix(&p).expect("B");
        let b = DMatrix::from_fn(6, 6, |r, c| b[(r, c)]);
        let mut phi = DMatrix::identity(12, 12);
        let mut gamma = DMatrix::zeros(12, 6);
        for i in 0..6 {
            phi[(i, 6 + i)] = t;
        }
        set_block(&mut gamma, 0, 0, &(&b * (0.5 * t * t)));
        set_block(&mut gamma, 6, 0, &(&b * t));
        return Discrete { phi, gamma };
    }
    let lin = linearize(&p, &OperatingPoint::default()).expect("linearization");
    let (phi, gam) = polynomial_hold_discretisation(&lin.a, t);
    let bf = block(&lin.b, 0, input_index::LEG_FORCE, 12, 6);
    Discrete {
        gamma: &gam[0] * bf,
        phi,
    }
}

/// ρ by normalised repeated squaring (always terminates; see `fmu_controller::stability`).
fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    fmu_controller::stability::spectral_radius(m)
}

/// Closed loop of the plant and the LADRC (36 states), the controller identified from the
/// core (force limit lifted).
fn ladrc_radius(kind: PlantKind, params: LadrcParams) -> f64 {
    let d = plant(kind);
    let k = DiscreteController::ladrc(&kind.params(), params).expect("LADRC");
    let n = 12 + k.a.nrows();
    let mut s = DMatrix::zeros(6, 12);
    for i in 0..6 {
        s[(i, i)] = 1.0;
    }
    let mut m = DMatrix::zeros(n, n);
    set_block(&mut m, 0, 0, &(&d.phi + &d.gamma * &k.d * &s));
    set_block(&mut m, 0, 12, &(&d.gamma * &k.c));
    set_block(&mut m, 12, 0, &(&k.b * &s));
    set_block(&mut m, 12, 12, &k.a);
    spectral_radius(&m)
}

/// Closed loop of the plant and the PD (12 states): F = K (pose, velocity), K identified from
/// the core.
fn pd_radius(kind: PlantKind, params: PdParams) -> f64 {
    let d = plant(kind);
    let pd = Pd::for_platform(
        &kind.params(),
        PdParams {
            force_limit: f64::MAX,
            ..params
        },
    )
    .expect("PD");
    let mut k = DMatrix::zeros(6, 12);
    for j in 0..12 {
        let mut inp = Inputs::default();
        if j < 6 {
            inp.pose[j] = 1.0;
        } else {
            inp.velocity[j - 6] = 1.0;
        }
        let f = pd.evaluate(&inp).forces;
        for r in 0..6 {
            k[(r, j)] = f[r];
        }
    }
    spectral_radius(&(&d.phi + &d.gamma * k))
}

/// Stable intervals of `stable(x)` over a log grid of [lo, hi], edges refined by bisection
/// (to 1e-4 relative).
fn stable_intervals(lo: f64, hi: f64, stable: &dyn Fn(f64) -> bool) -> Vec<(f64, f64)> {
    let n = 241;
    let xs: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    let flags: Vec<bool> = xs.iter().map(|x| stable(*x)).collect();
    let refine = |mut a: f64, mut b: f64| {
        // stable(a) != stable(b)
        let sa = stable(a);
        while b / a > 1.0 + 1e-4 {
            let m = (a * b).sqrt();
            if stable(m) == sa {
                a = m;
            } else {
                b = m;
            }
        }
        (a * b).sqrt()
    };
    let mut out = Vec::new();
    let mut start = if flags[0] { Some(lo) } else { None };
    for i in 1..n {
        if flags[i] != flags[i - 1] {
            let edge = refine(xs[i - 1], xs[i]);
            if flags[i] {
                start = Some(edge);
            } else if let Some(s) = start.take() {
                out.push((s, edge));
            }
        }
    }
    if let Some(s) = start {
        out.push((s, hi));
    }
    out
}

fn show(iv: &[(f64, f64)], hi: f64) -> String {
    if iv.is_empty() {
        return "unstable everywhere".into();
    }
    iv.iter()
        .map(|(a, b)| {
            if *b >= hi {
                format!("[{a:.4}, ≥{hi})")
            } else {
                format!("[{a:.4}, {b:.4}]")
            }
        })
        .collect::<Vec<_>>()
        .join(" ∪ ")
}

fn ladrc(theta_o: f64, theta_c: f64, b0: f64) -> LadrcParams {
    LadrcParams {
        omega_o: theta_o / T,
        omega_c: theta_c / T,
        b0,
        sample_period: T,
        ..LadrcParams::default()
    }
}

fn main() {
    println!("T = {T} s; spectral radius of the closed loop < 1 ⇔ stable.");
    let r0 = ladrc_radius(PlantKind::Maglev, LadrcParams::default());
    println!("paper tuning (ω_o·T 0.1, ω_c·T 0.01, b0 1) on the maglev platform: ρ = {r0:.9}");
    let (lo, hi) = (1e-3, 1e3);
    println!("\nLADRC, b0 = 1, ξ = 1: stable range of ω_o·T for each ω_c·T");
    for theta_c in [1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3, 0.5] {
        for kind in PlantKind::ALL {
            let iv = stable_intervals(lo, hi, &|x| {
                ladrc_radius(kind, ladrc(x, theta_c, 1.0)) < 1.0
            });
            println!(
                "  ω_c·T = {theta_c:<6} {:<34} ω_o·T ∈ {}",
                kind.name(),
                show(&iv, hi)
            );
        }
    }
    println!(
        "\nLADRC, ω_c·T = 0.01, ξ = 1: stable range of ω_o·T for each b0 (the plant's b is 1)"
    );
    for b0 in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0] {
        for kind in PlantKind::ALL {
            let iv = stable_intervals(lo, hi, &|x| ladrc_radius(kind, ladrc(x, 0.01, b0)) < 1.0);
            println!(
                "  b0 = {b0:<5} {:<34} ω_o·T ∈ {}",
                kind.name(),
                show(&iv, hi)
            );
        }
    }
    println!("\nLADRC, paper bandwidths (ω_o·T 0.1, ω_c·T 0.01): stable range of b0");
    for kind in PlantKind::ALL {
        let iv = stable_intervals(1e-3, 1e3, &|b0| {
            ladrc_radius(kind, ladrc(0.1, 0.01, b0)) < 1.0
        });
        println!("  {:<34} b0 ∈ {}", kind.name(), show(&iv, 1e3));
    }
    println!("\nThe controllers' own check (one channel, ideal plant; fmu_controller::stability):");
    for (theta_c, b0) in [
        (1e-3, 1.0),
        (1e-2, 1.0),
        (0.1, 1.0),
        (0.5, 1.0),
        (1e-2, 0.2),
        (1e-2, 5.0),
    ] {
        let iv = stable_intervals(lo, hi, &|x| {
            let p = ladrc(x, theta_c, b0);
            let disc = fmu_controller::EsoDiscretisation::new(p.omega_o, T, b0).expect("disc");
            fmu_controller::stability::check_ladrc(&disc, p.omega_c, p.xi).is_none()
        });
        println!(
            "  ω_c·T = {theta_c:<6} b0 = {b0:<4} ω_o·T ∈ {}",
            show(&iv, hi)
        );
    }
    println!("\nPD: stable range of ω_c·T for each ξ");
    for xi in [0.5, 0.7, 1.0, 2.0] {
        for kind in PlantKind::ALL {
            let iv = stable_intervals(1e-4, 10.0, &|x| {
                pd_radius(
                    kind,
                    PdParams {
                        omega_c: x / T,
                        xi,
                        sample_period: T,
                        ..PdParams::default()
                    },
                ) < 1.0
            });
            println!(
                "  ξ = {xi:<4} {:<34} ω_c·T ∈ {}",
                kind.name(),
                show(&iv, 10.0)
            );
        }
    }
    let _ = Ladrc::MODEL_NAME;
}
