//! One channel's discrete extended state observer against the continuous-time theory.
//!
//! Plant: the double integrator ẍ = f(t) + b0·u, y = x, with f known.

#![allow(clippy::needless_range_loop)]

use fmu_controller::{Eso, MeasurementHold};

/// Steady-state z3/F at the samples for f = F constant (y a parabola), first-order hold.
///
/// The discrete observer is the continuous one driven by the piecewise-linear interpolant ỹ,
/// whose second derivative is an impulse FT at each sample; z3 is ÿ̃ through ω³/(s+ω)³, whose
/// impulse response is h(t) = ω³t²e^{−ωt}/2, so at a sample
/// z3/F = Σ_{m≥0} θ³ m² e^{−θm}/2 = θ³/2 · q(1+q)/(1−q)³, q = e^{−θ}  (= 1 − θ⁴/240 + …).
fn foh_steady_state(theta: f64) -> f64 {
    let q = (-theta).exp();
    let one_minus_q = -(-theta).exp_m1();
    0.5 * theta.powi(3) * q * (1.0 + q) / one_minus_q.powi(3)
}

/// Theoretical estimation error e3 = f − z3 of the continuous observer (poles at −ω) after a
/// step F of f at t = 0 from a plant at rest and z(0) = (y(0), 0, 0):
/// E3(s) = F/s − F ω³ / (s (s+ω)³)  ⇒  e3(t) = F e^{−ωt} (1 + ωt + (ωt)²/2).
fn step_error_theory(f: f64, w: f64, t: f64) -> f64 {
    let a = w * t;
    f * (-a).exp() * (1.0 + a + 0.5 * a * a)
}

/// Run the discrete observer on ẍ = F (step at 0), return z3 at each sample.
fn run_step(w: f64, period: f64, f: f64, samples: usize) -> Vec<f64> {
    let mut eso = Eso::new(w, period, 1.0).unwrap();
    let mut z3 = Vec::with_capacity(samples + 1);
    for k in 0..=samples {
        let t = k as f64 * period;
        let y = 0.5 * f * t * t;
        z3.push(eso.estimate(y)[2]);
        eso.advance(y, 0.0);
    }
    z3
}

#[test]
fn step_disturbance_converges_at_the_observer_rate() {
    let f = 1e-3; // m/s²
    for &(w, period) in &[
        (1000.0, 1e-4),
        (3000.0, 1e-4),
        (300.0, 1e-4),
        (5000.0, 1e-4),
    ] {
        let theta: f64 = w * period;
        // samples up to t = 12/ω
        let n = (12.0 / theta).ceil() as usize;
        let z3 = run_step(w, period, f, n);
        let mut worst: f64 = 0.0;
        for (k, z) in z3.iter().enumerate() {
            let t = k as f64 * period;
            let err = f - z;
            worst = worst.max((err - step_error_theory(f, w, t)).abs());
        }
        // the error at t ≈ 5/ω is the triple-pole value 18.5 e^{−5} F ≈ 0.125 F
        let k5 = (5.0 / theta).round() as usize;
        let t5 = k5 as f64 * period;
        let e5 = f - z3[k5];
        println!(
            "omega_o = {w}, omega_o*T = {theta:.2}: e3(t={t5:.2e}) = {:.4} F (theory {:.4} F), \
             max |e3 - theory| = {:.2e} F",
            e5 / f,
            step_error_theory(f, w, t5) / f,
            worst / f
        );
        // O(θ²) transient deviation from the continuous response: the interpolant's offset
        // from the parabola (mean −FT²/12) acts on z3 through ω³s²/(s+ω)³, ≈ 0.02 θ² F
        assert!(worst < 0.03 * theta * theta * f, "w={w}: {worst:e}");
        assert!(((e5 - step_error_theory(f, w, t5)) / f).abs() < 0.03 * theta * theta);
        // and the steady state at the samples is exactly the first-order-hold value
        let long = run_step(w, period, f, (60.0 / theta) as usize);
        let ss = long.last().copied().unwrap_or(0.0) / f;
        let expect = foh_steady_state(theta);
        println!(
            "    steady state z3/F = 1 - {:.3e} (closed form 1 - {:.3e})",
            1.0 - ss,
            1.0 - expect
        );
        assert!((ss - expect).abs() < 1e-10, "{ss} vs {expect}");
    }
}

#[test]
fn doubling_omega_o_doubles_the_convergence_rate() {
    // at the same time t = 5 ms, ω = 1000 leaves ≈ 12 % of the step, ω = 2000 ≈ 0.28 %
    let f = 1.0;
    let e = |w: f64| {
        let z3 = run_step(w, 1e-4, f, 50);
        f - z3[50]
    };
    let (e1, e2) = (e(1000.0), e(2000.0));
    println!("e3(5 ms): omega_o = 1000: {e1:.4e}, omega_o = 2000: {e2:.4e}");
    assert!((e1 - step_error_theory(f, 1000.0, 5e-3)).abs() < 1e-4);
    assert!((e2 - step_error_theory(f, 2000.0, 5e-3)).abs() < 1e-4);
    assert!(e2 < 0.05 * e1);
}

/// Exact plant response to f = A sin(νt) from rest plus a held control u_k (b0).
struct Plant {
    a: f64,
    nu: f64,
    b0: f64,
    // state of the u-driven part
    xu: f64,
    vu: f64,
}

impl Plant {
    fn y(&self, t: f64) -> f64 {
        // ẍ = A sin νt from rest: x = A (t − sin(νt)/ν)/ν
        self.a * (t - (self.nu * t).sin() / self.nu) / self.nu + self.xu
    }
    fn hold(&mut self, u: f64, period: f64) {
        self.xu += period * self.vu + 0.5 * period * period * self.b0 * u;
        self.vu += period * self.b0 * u;
    }
}

#[test]
fn sinusoidal_disturbance_is_tracked_with_the_triple_pole_filter() {
    // z3 → H(jν) f with H(s) = ω³/(s+ω)³, despite a control the observer knows about.
    let (w, period, b0) = (1000.0, 1e-4, 2.0);
    let (a, nu) = (1e-3, 150.0);
    let mut eso = Eso::new(w, period, b0).unwrap();
    let mut plant = Plant {
        a,
        nu,
        b0,
        xu: 0.0,
        vu: 0.0,
    };
    // H(jν) = (1 + jν/ω)^{-3}
    let mag = (1.0 + (nu / w).powi(2)).powf(-1.5);
    let phase = -3.0 * (nu / w).atan();
    let mut worst: f64 = 0.0;
    let n = 20_000;
    for k in 0..n {
        let t = k as f64 * period;
        let y = plant.y(t);
        let z = eso.estimate(y);
        // a control signal: a slow sine plus the estimate-cancelling term (like an ADRC)
        let u = 0.3e-3 * (37.0 * t).sin() - z[2] / b0;
        if t > 0.03 {
            let expect = a * mag * (nu * t + phase).sin();
            worst = worst.max((z[2] - expect).abs());
        }
        eso.advance(y, u);
        plant.hold(u, period);
    }
    println!("sine f: max |z3 - H f| = {:.3e} of amplitude {a:e}", worst);
    assert!(worst < 1e-3 * a, "{worst:e}");
}

/// Continuous observer (31) and plant integrated together with fine RK4; u piecewise constant
/// on a 1 ms grid, f = F + A sin(νt). Returns z at t = j·T_out for the given output period.
fn continuous_reference(w: f64, b0: f64, t_end: f64, h: f64, t_out: f64) -> Vec<[f64; 3]> {
    let (ff, a, nu) = (2e-3, 1e-3, 400.0);
    let u_of = |t: f64| {
        let j = (t / 1e-3 + 1e-9).floor();
        1e-3 * (0.7 * j).sin()
    };
    let rhs = |t: f64, s: &[f64; 5], u: f64| -> [f64; 5] {
        let f = ff + a * (nu * t).sin();
        let e = s[0] - s[2];
        [
            s[1],
            f + b0 * u,
            s[3] + 3.0 * w * e,
            s[4] + 3.0 * w * w * e + b0 * u,
            w * w * w * e,
        ]
    };
    let steps = (t_end / h).round() as usize;
    let every = (t_out / h).round() as usize;
    let mut s = [0.0; 5];
    let mut out = vec![[s[2], s[3], s[4]]];
    for i in 0..steps {
        let t = i as f64 * h;
        let u = u_of(t + 0.5 * h); // constant on the step (grid aligned)
        let k1 = rhs(t, &s, u);
        let add = |s: &[f64; 5], k: &[f64; 5], c: f64| {
            let mut r = *s;
            for j in 0..5 {
                r[j] += c * k[j];
            }
            r
        };
        let k2 = rhs(t + 0.5 * h, &add(&s, &k1, 0.5 * h), u);
        let k3 = rhs(t + 0.5 * h, &add(&s, &k2, 0.5 * h), u);
        let k4 = rhs(t + h, &add(&s, &k3, h), u);
        for j in 0..5 {
            s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        if (i + 1) % every == 0 {
            out.push([s[2], s[3], s[4]]);
        }
    }
    // plant y at the same instants is needed by the discrete observer: recompute alongside
    out
}

/// The plant output y(t) of the same system, by the same RK4 (plant only; exact enough).
fn plant_samples(b0: f64, t_end: f64, h: f64, t_out: f64) -> Vec<f64> {
    let (ff, a, nu) = (2e-3, 1e-3, 400.0);
    let u_of = |t: f64| {
        let j = (t / 1e-3 + 1e-9).floor();
        1e-3 * (0.7 * j).sin()
    };
    let steps = (t_end / h).round() as usize;
    let every = (t_out / h).round() as usize;
    let (mut x, mut v) = (0.0f64, 0.0f64);
    let mut out = vec![x];
    for i in 0..steps {
        let t = i as f64 * h;
        let u = u_of(t + 0.5 * h);
        // exact for the polynomial part; RK4 on the sine part is O(h⁴)
        let acc = |t: f64| ff + a * (nu * t).sin() + b0 * u;
        let (a1, a2, a3) = (acc(t), acc(t + 0.5 * h), acc(t + h));
        let k_v = h / 6.0 * (a1 + 4.0 * a2 + a3);
        let k_x = h * v + h * h / 6.0 * (a1 + 2.0 * a2);
        x += k_x;
        v += k_v;
        if (i + 1) % every == 0 {
            out.push(x);
        }
    }
    out
}

#[test]
fn discrete_observer_converges_to_the_continuous_one_as_t_goes_to_zero() {
    let (w, b0, t_end, h) = (1000.0, 1.0, 0.02, 1e-6);
    let u_of = |t: f64| {
        let j = (t / 1e-3 + 1e-9).floor();
        1e-3 * (0.7 * j).sin()
    };
    let mut errors = Vec::new();
    for &period in &[4e-4, 2e-4, 1e-4, 5e-5] {
        let zc = continuous_reference(w, b0, t_end, h, period);
        let ys = plant_samples(b0, t_end, h, period);
        let mut eso = Eso::new(w, period, b0).unwrap();
        let mut err = [0.0f64; 3];
        let mut peak = [0.0f64; 3];
        for (k, y) in ys.iter().enumerate() {
            let z = eso.estimate(*y);
            for j in 0..3 {
                err[j] = err[j].max((z[j] - zc[k][j]).abs());
                peak[j] = peak[j].max(zc[k][j].abs());
            }
            let t = k as f64 * period;
            eso.advance(*y, u_of(t + 0.5 * period));
        }
        let rel: Vec<f64> = (0..3).map(|j| err[j] / peak[j]).collect();
        println!(
            "T = {period:.1e} (omega_o T = {:.2}): max relative error z1 {:.2e}, z2 {:.2e}, z3 {:.2e}",
            w * period,
            rel[0],
            rel[1],
            rel[2]
        );
        errors.push(rel);
    }
    for pair in errors.windows(2) {
        for j in 0..3 {
            // second order: halving T divides the error by about 4
            assert!(
                pair[1][j] < pair[0][j] / 3.0,
                "z{} not O(T²): {pair:?}",
                j + 1
            );
        }
    }
    let last = errors.last().unwrap();
    assert!(last.iter().all(|e| *e < 1e-4), "{last:?}");
}

#[test]
fn stable_and_accurate_at_omega_o_t_one_half() {
    // ω_o T = 0.5: the step response still follows the continuous theory, and a long run
    // with a persistent sinusoidal disturbance stays bounded.
    let (w, period) = (5000.0, 1e-4);
    let f = 1.0;
    let z3 = run_step(w, period, f, 200);
    let worst = z3
        .iter()
        .enumerate()
        .map(|(k, z)| ((f - z) - step_error_theory(f, w, k as f64 * period)).abs())
        .fold(0.0, f64::max);
    println!("omega_o T = 0.5: max |e3 - theory| = {worst:.2e} F");
    assert!(worst < 0.03 * 0.25 * f);
    // converged by t = 100 samples = 50/ω to the first-order-hold steady state, 1 − 2.6e-4
    let bias = 1.0 - z3[100] / f;
    println!("omega_o T = 0.5: steady-state bias of z3 {bias:.3e} F");
    assert!((z3[100] / f - foh_steady_state(0.5)).abs() < 1e-12);
    assert!(bias.abs() < 3e-4);

    let mut eso = Eso::new(w, period, 1.0).unwrap();
    let (a, nu) = (1.0, 300.0);
    let mut max_err: f64 = 0.0;
    for k in 0..200_000 {
        let t = k as f64 * period;
        let y = a * (t - (nu * t).sin() / nu) / nu;
        let z = eso.estimate(y);
        if k > 1000 {
            let mag = (1.0 + (nu / w).powi(2)).powf(-1.5);
            let ph = -3.0 * (nu / w).atan();
            max_err = max_err.max((z[2] - a * mag * (nu * t + ph).sin()).abs());
        }
        eso.advance(y, 0.0);
    }
    println!("omega_o T = 0.5, 20 s of sine: max |z3 - H f| = {max_err:.2e} A");
    assert!(max_err < 1e-2 * a);
}

#[test]
fn large_offset_and_high_bandwidth_keep_precision() {
    // ω_o = 3000 (ω_o³ = 2.7e10), T = 1e-4: z2, z3 must not depend on the absolute pose.
    // Dyadic samples y_k = y0 + c·k² are exact in f64 (c = 2⁻⁴⁷, k < 90, y0 = 2⁻⁸ ≈ 3.9 mm), so
    // any difference between the runs with and without the offset would be the algorithm's
    // round-off: the deviation form makes them bit-identical.
    let (w, period) = (3000.0, 1e-4);
    let c = 2f64.powi(-47);
    let f = 2.0 * c / (period * period); // ≈ 1.4e-6 m/s²
    let run = |y0: f64| {
        let mut eso = Eso::new(w, period, 1.0).unwrap();
        let mut z = [0.0; 3];
        for k in 0..90u32 {
            let y = y0 + c * f64::from(k * k);
            z = eso.estimate(y);
            eso.advance(y, 0.0);
        }
        z
    };
    let y0 = 2f64.powi(-8);
    let (z_off, z_0) = (run(y0), run(0.0));
    println!(
        "omega_o = 3000, T = 1e-4, offset {y0:e} m, f = {f:.3e}: z3 = {:.15e} (no offset {:.15e})",
        z_off[2], z_0[2]
    );
    assert_eq!(z_off[1].to_bits(), z_0[1].to_bits());
    assert_eq!(z_off[2].to_bits(), z_0[2].to_bits());
    // z1 = y + (z1 − y) only rounds in the final addition
    assert!(((z_off[0] - y0) - z_0[0]).abs() <= 2.0 * f64::EPSILON * y0);
    // converged (27/ω) to the exact first-order-hold steady state
    assert!((z_0[2] / f - foh_steady_state(w * period)).abs() < 1e-8);
}

#[test]
fn zero_order_hold_variant_is_first_order_accurate() {
    // The plain ZOH discretisation (y held over the sample) for comparison: its deviation
    // from the continuous step response is O(θ), an order worse than the first-order hold.
    let (w, period, f) = (1000.0, 1e-4, 1.0);
    let mut worst = [0.0f64; 2];
    for (slot, hold) in [MeasurementHold::FirstOrder, MeasurementHold::ZeroOrder]
        .into_iter()
        .enumerate()
    {
        let mut eso = Eso::with_hold(w, period, 1.0, hold).unwrap();
        for k in 0..200 {
            let t = k as f64 * period;
            let y = 0.5 * f * t * t;
            let e3 = f - eso.estimate(y)[2];
            worst[slot] = worst[slot].max((e3 - step_error_theory(f, w, t)).abs());
            eso.advance(y, 0.0);
        }
    }
    println!(
        "omega_o T = 0.1, max |e3 - theory|: first-order hold {:.2e} F, zero-order hold {:.2e} F",
        worst[0], worst[1]
    );
    assert!(worst[1] > 10.0 * worst[0]);
}
