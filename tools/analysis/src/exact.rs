//! Exact steady-state response of the sampled-data loop to a sinusoidal base motion.
//!
//! # Formulation
//!
//! **Plant.** The linearization of `stewart` about the nominal pose (payload at rest, inputs
//! zero), state `x = [pose(6); velocity(6)]`, inputs `[base pose, base velocity, base
//! acceleration, leg forces, external wrench]` (stewart's documented order):
//! `ẋ = A x + B_F F + B_p p_b + B_v v_b + B_a a_b`, outputs payload pose `S x = x[0..6]` and
//! acceleration `C_a x + D_aF F + D_ap p_b + D_av v_b + D_aa a_b`.
//!
//! **Timing** (interface.md, fmu-controller/README.md). The master steps plant and controller
//! at h = T in Gauss–Seidel order: at t_k the plant's pose y_k = S x_k goes to the controller,
//! which outputs F_k at once (direct feedthrough, current-estimator form), F_k goes to the plant
//! and is held over [t_k, t_k + T) (zero-order hold). Hence, exactly, with Φ = e^{AT} and
//! Γ0 = ∫₀ᵀ e^{A(T−s)} ds:
//!
//! ```text
//! x_{k+1} = Φ x_k + Γ0 B_F F_k + w_k,      w_k = ∫₀ᵀ e^{A(T−s)} B_w u_b(t_k + s) ds
//! F_k     = C_c ξ_k + D_c y_k,   ξ_{k+1} = A_c ξ_k + B_c y_k         (the discrete LADRC)
//! ```
//!
//! **Controller.** The LADRC is linear between saturations. Its state-space `(A_c, B_c, C_c,
//! D_c)` (state ξ = per channel the observer prediction p (3) and the held measurement y_held,
//! 24 in all) is *identified from `fmu_controller::Ladrc` itself*: the law is linear in
//! (ξ, y), so one `evaluate` + `advance` per unit vector gives each column exactly (no
//! re-derivation, no truncation: the controller's own code is the model). The force limit is
//! lifted for the identification (the linear analysis assumes no saturation; the time-domain
//! budgets check it). The measurement gain m_held is the steady one (it is 0 only before the
//! first sample).
//!
//! **Base input.** For a base motion `X e^{jωt}` along DOF j, two variants ([`BaseHold`]):
//! * [`BaseHold::Exact`] — the physical sinusoid, integrated exactly over each sample:
//!   `w_k = e^{jωt_k} W`, `W = ∫₀ᵀ e^{A(T−s)} g e^{jωs} ds`, `g = (B_p + jω B_v − ω² B_a) e_j`,
//!   from one matrix exponential of `[[A, g], [0, jω]]·T` (the sinusoid's exosystem);
//! * [`BaseHold::SecondOrder`] — what the plant FMU actually integrates: it holds the base to
//!   second order from the values at the step start, `p + vτ + ½aτ²`, velocity `v + aτ`,
//!   acceleration `a`. Then `w_k = e^{jωt_k} (Γ0 c0 + Γ1 c1 + Γ2 c2)` with
//!   `Γm = ∫₀ᵀ e^{A(T−s)} s^m ds`, `c0 = g`, `c1 = (jω B_p − ω² B_v) e_j`, `c2 = −½ω² B_p e_j`
//!   (one exponential of a 48×48 block matrix, [`crate::linalg::polynomial_hold_discretisation`]).
//!   The two differ by O((ωT)³); this is the variant the FMU co-simulation must reproduce.
//!
//! **Steady state.** With the closed-loop matrix `A_cl` of `(x, ξ)`, the response at the
//! sampling instants is `(x_k, ξ_k) = Z e^{jωkT}`, `(e^{jωT} I − A_cl) Z = (W, 0)`: a 36×36
//! complex solve per frequency. Reported outputs, all at the sampling instants t_k (what a
//! recorder at the communication points sees): payload pose S x_k, leg forces F_k, payload
//! acceleration as the plant outputs it at t_k with F_k applied. The response is defined when
//! e^{jωT} is not an eigenvalue of A_cl (the maglev platform uncontrolled has eigenvalues at 1:
//! its free rigid-body positions; any ω > 0 is fine).
//!
//! **Assumptions.** Linear about the nominal pose (amplitudes ≪ 1 mm here); no force
//! saturation, no end-stop contact; ω below the Nyquist frequency π/T (31 416 rad/s), so the
//! sampled response is unambiguous. The intersample ripple is not part of these numbers. At
//! low ω·T the result tends to the continuous-time loop ([`ContinuousModel`]; the tests check
//! it).

use fmu_controller::{EsoState, Inputs as CInputs, LadrcParams, LadrcState, SampleLaw};
use nalgebra::{Complex, DMatrix, DVector};
use stewart::linearize::input_index;
use stewart::{linearize, LinearModel, OperatingPoint, PlatformParams};

use crate::config::Case;
use crate::linalg::{self, c, C64};

/// How the base motion is fed to the plant over a sample (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseHold {
    /// The physical sinusoid, integrated exactly.
    Exact,
    /// Second-order hold from the values at the step start, as the plant FMU does.
    SecondOrder,
}

/// Response of the outputs to a base motion of unit complex amplitude along one DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// Payload pose `x y z rx ry rz` (m/m or rad/m for translational base DOF).
    pub pose: [C64; 6],
    /// Payload acceleration (m/s² per m of base motion, rad/s² per m).
    pub acc: [C64; 6],
    /// Leg forces (N per m of base motion).
    pub force: [C64; 6],
}

/// The discrete LADRC as a state-space: `ξ+ = A ξ + B y`, `F = C ξ + D y` (y the measured pose,
/// F the leg forces; ξ per channel `[p0, p1, p2, y_held]`).
#[derive(Debug, Clone)]
pub struct DiscreteController {
    /// 24×24.
    pub a: DMatrix<f64>,
    /// 24×6.
    pub b: DMatrix<f64>,
    /// 6×24.
    pub c: DMatrix<f64>,
    /// 6×6.
    pub d: DMatrix<f64>,
}

/// Controller state dimension.
pub const CTRL_DIM: usize = 24;

impl DiscreteController {
    /// Identify the state-space of `fmu_controller::Ladrc` for this platform and tuning by
    /// probing its `evaluate`/`advance` with unit vectors (module docs).
    pub fn ladrc(platform: &PlatformParams, params: LadrcParams) -> Result<Self, String> {
        let params = LadrcParams {
            force_limit: f64::MAX,
            ..params
        };
        let mut law =
            fmu_controller::Ladrc::for_platform(platform, params).map_err(|e| e.to_string())?;
        let gain = law.discretisation().measurement_gain();
        let template = law.state();
        let make = |v: &[f64]| -> LadrcState {
            let mut s = template;
            set_observer(&mut s, gain, v);
            s
        };
        let read = |s: &LadrcState| -> Vec<f64> {
            let mut v = vec![0.0; CTRL_DIM];
            read_observer(s, &mut v);
            v
        };
        let [a, b, cm, d] = probe_law(
            &mut law,
            (CTRL_DIM, 6),
            make,
            read,
            &CInputs::default(),
            |inp, j| inp.pose[j] = 1.0,
        )?;
        Ok(Self { a, b, c: cm, d })
    }
}

/// Plant-state forcing over one sample of period `period` by the unit base motion `e^{jωt}`
/// along `dof` (12-vector): exact, or through the second-order hold with the hold integrals
/// `gam` of [`linalg::polynomial_hold_discretisation`].
pub(crate) fn base_forcing(
    lin: &LinearModel,
    gam: &[DMatrix<f64>; 3],
    period: f64,
    omega: f64,
    dof: usize,
    hold: BaseHold,
) -> DVector<C64> {
    let b = &lin.b;
    let bp = linalg::column(b, input_index::BASE_POSE + dof);
    let bv = linalg::column(b, input_index::BASE_VEL + dof);
    let ba = linalg::column(b, input_index::BASE_ACC + dof);
    let jw = c(0.0, omega);
    let g: DVector<C64> = DVector::from_fn(12, |r, _| c(bp[r], 0.0) + jw * bv[r] + jw * jw * ba[r]);
    match hold {
        BaseHold::Exact => {
            let gm = DMatrix::from_column_slice(12, 1, g.as_slice());
            let w = linalg::sinusoid_forcing(&lin.a, &gm, omega, period);
            linalg::column(&w, 0)
        }
        BaseHold::SecondOrder => {
            let c1: DVector<C64> = DVector::from_fn(12, |r, _| jw * bp[r] + jw * jw * bv[r]);
            let c2: DVector<C64> = DVector::from_fn(12, |r, _| jw * jw * bp[r] * 0.5);
            let g0 = linalg::to_complex(&gam[0]);
            let g1 = linalg::to_complex(&gam[1]);
            let g2 = linalg::to_complex(&gam[2]);
            g0 * g + g1 * c1 + g2 * c2
        }
    }
}

/// Sets the observer words of `s`'s six channels from `v[0..24]` (per channel the three
/// predicted states, then the held measurement), with measurement gain `gain`.
pub(crate) fn set_observer(s: &mut LadrcState, gain: [f64; 3], v: &[f64]) {
    for i in 0..6 {
        s.channels[i] = EsoState {
            predicted: [v[4 * i], v[4 * i + 1], v[4 * i + 2]],
            y_held: v[4 * i + 3],
            gain,
        };
    }
}

/// Reads the observer words of `s` into `v[0..24]`, in the order of [`set_observer`].
pub(crate) fn read_observer(s: &LadrcState, v: &mut [f64]) {
    for i in 0..6 {
        let ch = &s.channels[i];
        v[4 * i..4 * i + 3].copy_from_slice(&ch.predicted);
        v[4 * i + 3] = ch.y_held;
    }
}

/// `[A, B, C, D]` of a LADRC law that is linear between saturations, by unit probes of one
/// `evaluate` + `advance` each: column j of A and C from the state `make(e_j)` under the inputs
/// `base`, column j of B and D from `make(0)` under `base` with input j set by `unit(_, j)`.
/// `dims` = (state words, inputs); `read` gives the state words after the step.
pub(crate) fn probe_law(
    law: &mut fmu_controller::Ladrc,
    dims: (usize, usize),
    make: impl Fn(&[f64]) -> LadrcState,
    read: impl Fn(&LadrcState) -> Vec<f64>,
    base: &CInputs,
    unit: impl Fn(&mut CInputs, usize),
) -> Result<[DMatrix<f64>; 4], String> {
    let (nx, nu) = dims;
    let mut a = DMatrix::zeros(nx, nx);
    let mut b = DMatrix::zeros(nx, nu);
    let mut cm = DMatrix::zeros(6, nx);
    let mut d = DMatrix::zeros(6, nu);
    let zero = vec![0.0; nx];
    for j in 0..nx {
        let mut v = zero.clone();
        v[j] = 1.0;
        law.restore(&make(&v)).map_err(|e| e.to_string())?;
        let s = law.evaluate(base);
        law.advance(base, &s);
        let next = read(&law.state());
        for r in 0..6 {
            cm[(r, j)] = s.forces[r];
        }
        for r in 0..nx {
            a[(r, j)] = next[r];
        }
    }
    for j in 0..nu {
        law.restore(&make(&zero)).map_err(|e| e.to_string())?;
        let mut inp = *base;
        unit(&mut inp, j);
        let s = law.evaluate(&inp);
        law.advance(&inp, &s);
        let next = read(&law.state());
        for r in 0..6 {
            d[(r, j)] = s.forces[r];
        }
        for r in 0..nx {
            b[(r, j)] = next[r];
        }
    }
    Ok([a, b, cm, d])
}

/// The sampled-data loop of one [`Case`] (module docs).
#[derive(Debug, Clone)]
pub struct SampledDataModel {
    /// The configuration.
    pub case: Case,
    /// The plant linearization at the nominal pose.
    pub lin: LinearModel,
    /// Sample period T, s.
    pub period: f64,
    phi: DMatrix<f64>,
    gam: [DMatrix<f64>; 3],
    ctrl: Option<DiscreteController>,
    /// Closed-loop one-sample matrix of (x, ξ).
    acl: DMatrix<f64>,
}

fn cols(m: &DMatrix<f64>, c0: usize, n: usize) -> DMatrix<f64> {
    linalg::block(m, 0, c0, m.nrows(), n)
}

impl SampledDataModel {
    /// Build the model: linearize, discretise, identify the controller, close the loop.
    pub fn new(case: Case) -> Result<Self, String> {
        let p = case.platform.params();
        let lin = linearize(&p, &OperatingPoint::default()).map_err(|e| e.to_string())?;
        let t = case.sample_period;
        let (phi, gam) = linalg::polynomial_hold_discretisation(&lin.a, t);
        let ctrl = match case.ladrc_params() {
            None => None,
            Some(lp) => Some(DiscreteController::ladrc(&p, lp)?),
        };
        let bf = cols(&lin.b, input_index::LEG_FORCE, 6);
        let acl = match &ctrl {
            None => phi.clone(),
            Some(k) => {
                let n = 12 + CTRL_DIM;
                let mut m = DMatrix::zeros(n, n);
                let mut s = DMatrix::zeros(6, 12);
                for i in 0..6 {
                    s[(i, i)] = 1.0;
                }
                let g0bf = &gam[0] * &bf;
                linalg::set_block(&mut m, 0, 0, &(&phi + &g0bf * &k.d * &s));
                linalg::set_block(&mut m, 0, 12, &(&g0bf * &k.c));
                linalg::set_block(&mut m, 12, 0, &(&k.b * &s));
                linalg::set_block(&mut m, 12, 12, &k.a);
                m
            }
        };
        Ok(Self {
            case,
            lin,
            period: t,
            phi,
            gam,
            ctrl,
            acl,
        })
    }

    /// Φ = e^{AT}.
    #[must_use]
    pub fn phi(&self) -> &DMatrix<f64> {
        &self.phi
    }

    /// The identified controller, if any.
    #[must_use]
    pub fn controller(&self) -> Option<&DiscreteController> {
        self.ctrl.as_ref()
    }

    /// Closed-loop one-sample matrix.
    #[must_use]
    pub fn closed_loop_matrix(&self) -> &DMatrix<f64> {
        &self.acl
    }

    /// Eigenvalues of the closed-loop one-sample matrix.
    #[must_use]
    pub fn eigenvalues(&self) -> Vec<C64> {
        self.acl
            .clone()
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect()
    }

    /// Largest modulus of the eigenvalues below 1 − 1e-9 (eigenvalues at 1 are the free
    /// rigid-body positions of the uncontrolled maglev platform).
    #[must_use]
    pub fn spectral_radius_decaying(&self) -> f64 {
        self.eigenvalues()
            .iter()
            .map(|z| z.norm())
            .filter(|r| *r < 1.0 - 1e-9)
            .fold(0.0, f64::max)
    }

    /// Whether every eigenvalue is inside the unit circle or at 1 (free positions).
    #[must_use]
    pub fn is_stable(&self) -> bool {
        self.eigenvalues()
            .iter()
            .all(|z| z.norm() < 1.0 - 1e-9 || (z - c(1.0, 0.0)).norm() < 1e-7)
    }

    /// Time constant of the slowest decaying closed-loop mode, s.
    #[must_use]
    pub fn slowest_time_constant(&self) -> f64 {
        let r = self.spectral_radius_decaying();
        if r <= 0.0 {
            self.period
        } else {
            -self.period / r.ln()
        }
    }

    /// Base forcing over one sample for a unit base motion along `dof` (12-vector).
    fn forcing(&self, omega: f64, dof: usize, hold: BaseHold) -> DVector<C64> {
        base_forcing(&self.lin, &self.gam, self.period, omega, dof, hold)
    }

    /// Steady-state response at the sampling instants to the base motion `e^{jωt}` along
    /// `dof` (0..6), per unit complex amplitude. `None` if e^{jωT} is a closed-loop eigenvalue.
    #[must_use]
    pub fn response(&self, omega: f64, dof: usize, hold: BaseHold) -> Option<Response> {
        let w = self.forcing(omega, dof, hold);
        let n = self.acl.nrows();
        let z = c(0.0, omega * self.period).exp();
        let m = DMatrix::from_fn(n, n, |r, k| {
            let d = if r == k { z } else { c(0.0, 0.0) };
            d - c(self.acl[(r, k)], 0.0)
        });
        let mut rhs = DVector::<C64>::zeros(n);
        for r in 0..12 {
            rhs[r] = w[r];
        }
        let sol = m.lu().solve(&rhs)?;
        let x: Vec<C64> = (0..12).map(|r| sol[r]).collect();
        let mut force = [c(0.0, 0.0); 6];
        if let Some(k) = &self.ctrl {
            for r in 0..6 {
                let mut f = c(0.0, 0.0);
                for j in 0..6 {
                    f += x[j] * k.d[(r, j)];
                }
                for j in 0..CTRL_DIM {
                    f += sol[12 + j] * k.c[(r, j)];
                }
                force[r] = f;
            }
        }
        Some(self.outputs(&x, &force, omega, dof))
    }

    fn outputs(&self, x: &[C64], force: &[C64; 6], omega: f64, dof: usize) -> Response {
        output_map(&self.lin, x, force, omega, dof)
    }
}

/// Pose and acceleration outputs from the plant state x (12), leg forces and the base motion
/// `e^{jωt}` along `dof` at the instant considered.
fn output_map(lin: &LinearModel, x: &[C64], force: &[C64; 6], omega: f64, dof: usize) -> Response {
    let jw = c(0.0, omega);
    let mut pose = [c(0.0, 0.0); 6];
    pose.copy_from_slice(&x[..6]);
    let mut acc = [c(0.0, 0.0); 6];
    for r in 0..6 {
        let row = 6 + r;
        let mut a = c(0.0, 0.0);
        for j in 0..12 {
            a += x[j] * lin.c[(row, j)];
        }
        for j in 0..6 {
            a += force[j] * lin.d[(row, input_index::LEG_FORCE + j)];
        }
        a += c(lin.d[(row, input_index::BASE_POSE + dof)], 0.0)
            + jw * lin.d[(row, input_index::BASE_VEL + dof)]
            + jw * jw * lin.d[(row, input_index::BASE_ACC + dof)];
        acc[r] = a;
    }
    Response {
        pose,
        acc,
        force: *force,
    }
}

/// The same plant in closed loop with the **continuous-time** LADRC of the paper (eqs. 31–38,
/// observer (31) with gains (32), law (38), decoupling F = B⁻¹U): the design the sampled loop
/// approximates. Uncontrolled cases are the plain plant.
#[derive(Debug, Clone)]
pub struct ContinuousModel {
    /// The configuration.
    pub case: Case,
    /// The plant linearization.
    pub lin: LinearModel,
    a: DMatrix<f64>,
    /// Control law F = K s (s the closed-loop state), 6 × n.
    k: DMatrix<f64>,
}

impl ContinuousModel {
    /// Build the continuous closed loop.
    pub fn new(case: Case) -> Result<Self, String> {
        let p = case.platform.params();
        let lin = linearize(&p, &OperatingPoint::default()).map_err(|e| e.to_string())?;
        let bf = cols(&lin.b, input_index::LEG_FORCE, 6);
        match case.ladrc_params() {
            None => Ok(Self {
                case,
                a: lin.a.clone(),
                k: DMatrix::zeros(6, 12),
                lin,
            }),
            Some(lp) => {
                let binv = stewart::inverse_decoupling_matrix(&p).map_err(|e| e.to_string())?;
                let binv = DMatrix::from_fn(6, 6, |r, k| binv[(r, k)]);
                let (wo, wc, b0) = (lp.omega_o, lp.omega_c, lp.b0);
                let (kp, kd) = (wc * wc, 2.0 * lp.xi * wc);
                let n = 12 + 18;
                // U_i = −(kp z1 + kd z2 + z3)/b0 (r = 0), F = B⁻¹ U.
                let mut ku = DMatrix::zeros(6, n);
                for i in 0..6 {
                    ku[(i, 12 + 3 * i)] = -kp / b0;
                    ku[(i, 12 + 3 * i + 1)] = -kd / b0;
                    ku[(i, 12 + 3 * i + 2)] = -1.0 / b0;
                }
                let k = &binv * &ku;
                let mut a = DMatrix::zeros(n, n);
                linalg::set_block(&mut a, 0, 0, &lin.a);
                let top = linalg::block(&a, 0, 0, 12, n) + &bf * &k;
                linalg::set_block(&mut a, 0, 0, &top);
                // observers: ż = A_o z + b0 e2 U + L y, A_o = [[−3wo,1,0],[−3wo²,0,1],[−wo³,0,0]]
                let l = [3.0 * wo, 3.0 * wo * wo, wo * wo * wo];
                for i in 0..6 {
                    let r0 = 12 + 3 * i;
                    for q in 0..3 {
                        a[(r0 + q, r0)] += -l[q];
                        a[(r0 + q, i)] += l[q];
                    }
                    a[(r0, r0 + 1)] += 1.0;
                    a[(r0 + 1, r0 + 2)] += 1.0;
                    for j in 0..n {
                        a[(r0 + 1, j)] += b0 * ku[(i, j)];
                    }
                }
                Ok(Self { case, lin, a, k })
            }
        }
    }

    /// Closed-loop state matrix.
    #[must_use]
    pub fn state_matrix(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// Steady-state response to the base motion `e^{jωt}` along `dof`.
    #[must_use]
    pub fn response(&self, omega: f64, dof: usize) -> Option<Response> {
        let n = self.a.nrows();
        let jw = c(0.0, omega);
        let b = &self.lin.b;
        let m = DMatrix::from_fn(n, n, |r, k| {
            let d = if r == k { jw } else { c(0.0, 0.0) };
            d - c(self.a[(r, k)], 0.0)
        });
        let mut rhs = DVector::<C64>::zeros(n);
        for r in 0..12 {
            rhs[r] = c(b[(r, input_index::BASE_POSE + dof)], 0.0)
                + jw * b[(r, input_index::BASE_VEL + dof)]
                + jw * jw * b[(r, input_index::BASE_ACC + dof)];
        }
        let s = m.lu().solve(&rhs)?;
        let x: Vec<C64> = (0..12).map(|r| s[r]).collect();
        let mut force = [c(0.0, 0.0); 6];
        for r in 0..6 {
            let mut f = c(0.0, 0.0);
            for j in 0..n {
                f += s[j] * self.k[(r, j)];
            }
            force[r] = f;
        }
        Some(output_map(&self.lin, &x, &force, omega, dof))
    }
}

/// `n` log-spaced frequencies from `lo` to `hi` inclusive.
#[must_use]
pub fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![lo];
    }
    let (a, b) = (lo.log10(), hi.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

/// Complex ratio helper: `z / w`.
#[must_use]
pub fn ratio(z: C64, w: C64) -> C64 {
    z / w
}

/// Magnitude of a complex number as plain f64 (for tables).
#[must_use]
pub fn mag(z: Complex<f64>) -> f64 {
    z.norm()
}
