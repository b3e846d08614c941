//! Broadband random base acceleration: band-limited Gaussian noise with a given one-sided PSD over
//! a band, seeded and reproducible, with position, velocity and acceleration that are mutually
//! consistent and bounded.
//!
//! Per DOF, discrete white noise `w_k` (independent N(0, σ²), held over each sample: zero-order
//! hold at `fs = 1/T`) drives one continuous-time linear filter whose **position** output is
//!
//! ```text
//! X(s) = H(s) W(s),   H(s) = G(s)/s²,   G(s) = HP₄(s; f_lo) · LP₄(s; f_hi),
//! ```
//!
//! `HP₄`, `LP₄` being 4th-order Butterworth high- and low-pass filters (corners at the band
//! edges). The acceleration is `G·W`: flat, unit gain over the band. Because `G` has four zeros at
//! s = 0, `H` keeps two: position and velocity are band-passed too (stationary, zero mean, no
//! drift). `H` has relative degree 6, so in the state-space realisation `ẋ = A x + B w`,
//! `p = C x` one has `CB = CAB = CA²B = 0`: velocity `C A x` and acceleration `C A² x` are exact
//! time derivatives of the position, with no direct feed-through of the noise.
//!
//! Realisation (8 states, each second-order section scaled by its corner ω so the matrix is well
//! conditioned): w → LP(ω_h, a₁) → LP(ω_h, a₂) → ω_l²/Q(ω_l, a₁) → ω_l²/Q(ω_l, a₂) → r, with
//! `Q(ω, a) = s² + aω s + ω²`, `a₁ = 2 sin(π/8)`, `a₂ = 2 cos(π/8)` (from square roots only), and
//! `p = r̈/ω_l⁴`. The filter is discretised exactly for the held input
//! (`Φ = e^{AT}`, `Γ = ∫₀ᵀ e^{Aτ} dτ B`, from one augmented matrix exponential).
//!
//! PSD mapping: a held white sequence of variance σ² has the one-sided PSD `2σ²T·sinc²(fT)`, so
//!
//! ```text
//! σ² = S · fs / 2      (S: one-sided PSD, fs = 1/T)
//! ```
//!
//! gives the acceleration PSD `S·|G(j2πf)|²·sinc²(fT)`: `S` over the band, less the hold's
//! `sinc²` droop (−3.3 % at `f = fs/10`; `random_f_high ≤ fs/4` is enforced). `random_psd_x/y/z`
//! are in µg²/Hz (`S_SI = S·(9.80665e-6)²`), `random_psd_rx/ry/rz` in (rad/s²)²/Hz.
//!
//! Start: with `random_stationary_start` the filter state is drawn from its stationary
//! distribution (covariance `P = Σ Φᵏ Γ Γᵀ Φᵏᵀ`, by the doubling algorithm, factored by Cholesky),
//! so the output is stationary from the first sample; otherwise the filter starts at rest.
//!
//! Reproducibility: one xoshiro256** stream ([`crate::rng`]) seeded from `random_seed` gives six
//! normals per sample (three polar pairs, in DOF order x y z rx ry rz, drawn whether or not a DOF
//! is active), so the same seed gives the same output bit for bit and enabling one DOF does not
//! alter another. The filter matrices come from nalgebra at construction — `Φ`, `Γ` from its
//! matrix exponential (Padé approximant with scaling and squaring), the stationary factor from
//! its Cholesky decomposition — which use IEEE basic arithmetic and `sqrt`; the platform's `libm`
//! enters only through the exponential's choice of Padé degree and scaling power (`powf`/`log2`
//! of a matrix norm compared with fixed thresholds). The sample loop is products and sums only.
//! `tests/golden.rs` pins the output bits.

use crate::params::{DisturbanceParams, MICRO_G};
use crate::rng::Xoshiro256;
use nalgebra::linalg::Cholesky;
use nalgebra::{SMatrix, SVector};

/// Number of filter states per DOF.
pub const NX: usize = 8;

/// A filter matrix (`NX × NX`, on the stack).
pub type Mat = SMatrix<f64, NX, NX>;
/// A filter column (input `B`, `Γ`) or output row (`C`, `C A`, `C A²`) as a column vector.
pub type Vector = SVector<f64, NX>;

/// Salt mixed into `random_seed`.
const NOISE_SALT: u64 = 0x4252_4F41_4442_4E44; // "BROADBND"

/// State of the random source: plain data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomState {
    /// Generator state.
    pub rng: [u64; 4],
    /// Filter states, one row per DOF.
    pub x: [[f64; NX]; 6],
}

/// The broadband random source (filter matrices and per-DOF noise levels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomSource {
    /// Discrete transition matrix Φ.
    pub phi: Mat,
    /// Discrete input vector Γ (per unit noise).
    pub gamma: Vector,
    /// Position row `C`.
    pub c_pos: Vector,
    /// Velocity row `C A`.
    pub c_vel: Vector,
    /// Acceleration row `C A²`.
    pub c_acc: Vector,
    /// Standard deviation σ of the discrete noise per DOF (SI).
    pub sigma: [f64; 6],
    /// Lower factor of the stationary covariance for unit σ.
    stationary_factor: Mat,
    seed: u64,
    stationary_start: bool,
    active: bool,
}

/// Continuous-time filter `(A, B, C_p)` with corners `f_lo`, `f_hi` in Hz.
pub fn continuous_filter(f_lo: f64, f_hi: f64) -> (Mat, Vector, Vector) {
    let two_pi = 2.0 * std::f64::consts::PI;
    let wl = two_pi * f_lo;
    let wh = two_pi * f_hi;
    let sqrt2 = 2.0_f64.sqrt();
    let a1 = (2.0 - sqrt2).sqrt(); // 2 sin(π/8)
    let a2 = (2.0 + sqrt2).sqrt(); // 2 cos(π/8)
    let mut a = Mat::zeros();
    // Section 1: LP(ω_h, a1), input w.   s0' = ω_h s1,  s1' = ω_h (w − s0 − a1 s1)
    a[(0, 1)] = wh;
    a[(1, 0)] = -wh;
    a[(1, 1)] = -wh * a1;
    // Section 2: LP(ω_h, a2), input s0.
    a[(2, 3)] = wh;
    a[(3, 2)] = -wh;
    a[(3, 3)] = -wh * a2;
    a[(3, 0)] = wh;
    // Section 3: ω_l²/Q(ω_l, a1), input s2 (the low-passed noise).
    a[(4, 5)] = wl;
    a[(5, 4)] = -wl;
    a[(5, 5)] = -wl * a1;
    a[(5, 2)] = wl;
    // Section 4: ω_l²/Q(ω_l, a2), input s4; output r = s6.
    a[(6, 7)] = wl;
    a[(7, 6)] = -wl;
    a[(7, 7)] = -wl * a2;
    a[(7, 4)] = wl;
    let mut b = Vector::zeros();
    b[1] = wh;
    // p = r̈/ω_l⁴ = ω_l s7'/ω_l⁴ = (s4 − s6 − a2 s7)/ω_l².
    let mut c = Vector::zeros();
    let inv = 1.0 / (wl * wl);
    c[4] = inv;
    c[6] = -inv;
    c[7] = -a2 * inv;
    (a, b, c)
}

/// Exact zero-order-hold discretisation `(Φ, Γ)` of `(A, B)` over `dt`.
pub fn discretize(a: &Mat, b: &Vector, dt: f64) -> (Mat, Vector) {
    // exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, 1]].
    let mut m = SMatrix::<f64, { NX + 1 }, { NX + 1 }>::zeros();
    m.fixed_view_mut::<NX, NX>(0, 0).copy_from(&(a * dt));
    m.fixed_view_mut::<NX, 1>(0, NX).copy_from(&(b * dt));
    let e = m.exp();
    (
        e.fixed_view::<NX, NX>(0, 0).into_owned(),
        e.fixed_view::<NX, 1>(0, NX).into_owned(),
    )
}

/// Stationary covariance `P = Σₖ Φᵏ Γ Γᵀ Φᵏᵀ` of `x_{k+1} = Φ x_k + Γ w_k`, unit-variance `w`, by
/// the doubling algorithm (`P ← P + Φ P Φᵀ`, `Φ ← Φ²`: after n rounds 2ⁿ terms).
pub fn stationary_covariance(phi: &Mat, gamma: &Vector) -> Mat {
    let mut p = gamma * gamma.transpose();
    let mut f = *phi;
    for _ in 0..80 {
        p += f * p * f.transpose();
        f = f * f;
        if f.norm() < 1e-30 {
            break;
        }
    }
    // Symmetrise against round-off.
    (p + p.transpose()) * 0.5
}

/// A factor `L` with `L·Lᵀ = P` of the stationary covariance: its Cholesky factor. The scaled
/// realisation keeps `P` positive definite in floating point over the valid parameter range
/// (test `stationary_factor_is_cholesky_and_reconstructs`, band edges 1e-9 Hz to `fs/4`), so
/// the fallback — the symmetric square root `V·√max(Λ, 0)`, for a `P` that round-off left only
/// semi-definite — is a safeguard.
pub fn psd_factor(p: &Mat) -> Mat {
    match Cholesky::new(*p) {
        Some(c) => c.unpack(),
        None => {
            let e = p.symmetric_eigen();
            e.eigenvectors * Mat::from_diagonal(&e.eigenvalues.map(|l| l.max(0.0).sqrt()))
        }
    }
}

impl RandomSource {
    /// Builds the source from validated parameters.
    pub fn new(p: &DisturbanceParams) -> Self {
        let active = p.random_enabled && p.random_psd.iter().any(|&s| s != 0.0);
        let t = p.sample_period;
        let (phi, gamma, c_pos, c_vel, c_acc, stationary_factor) = if active {
            let (a, b, c) = continuous_filter(p.random_f_low, p.random_f_high);
            let (phi, gamma) = discretize(&a, &b, t);
            let c_vel = a.tr_mul(&c);
            let c_acc = a.tr_mul(&c_vel);
            let cov = stationary_covariance(&phi, &gamma);
            (phi, gamma, c, c_vel, c_acc, psd_factor(&cov))
        } else {
            (
                Mat::identity(),
                Vector::zeros(),
                Vector::zeros(),
                Vector::zeros(),
                Vector::zeros(),
                Mat::zeros(),
            )
        };
        let fs = 1.0 / t;
        let mut sigma = [0.0; 6];
        for (k, s) in sigma.iter_mut().enumerate() {
            let psd_si = if k < 3 {
                p.random_psd[k] * MICRO_G * MICRO_G
            } else {
                p.random_psd[k]
            };
            *s = if active {
                (psd_si * fs / 2.0).sqrt()
            } else {
                0.0
            };
        }
        Self {
            phi,
            gamma,
            c_pos,
            c_vel,
            c_acc,
            sigma,
            stationary_factor,
            seed: (p.random_seed as u64) ^ NOISE_SALT,
            stationary_start: p.random_stationary_start,
            active,
        }
    }

    /// Whether the source produces anything.
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// State at the start of a run (at rest, or drawn from the stationary distribution).
    pub fn initial_state(&self) -> RandomState {
        let mut rng = Xoshiro256::from_seed(self.seed);
        let mut x = [[0.0; NX]; 6];
        if self.active && self.stationary_start {
            for (dof, xd) in x.iter_mut().enumerate() {
                let mut z = [0.0; NX];
                for pair in 0..NX / 2 {
                    let (a, b) = rng.next_normal_pair();
                    z[2 * pair] = a;
                    z[2 * pair + 1] = b;
                }
                let lz = self.stationary_factor * Vector::from(z);
                for i in 0..NX {
                    xd[i] = self.sigma[dof] * lz[i];
                }
            }
        }
        RandomState { rng: rng.s, x }
    }

    /// Advances the state by one sample (draws six normals, propagates every DOF).
    #[inline]
    pub fn step(&self, st: &mut RandomState) {
        if !self.active {
            return;
        }
        let mut rng = Xoshiro256 { s: st.rng };
        let mut w = [0.0; 6];
        for pair in 0..3 {
            let (a, b) = rng.next_normal_pair();
            w[2 * pair] = a;
            w[2 * pair + 1] = b;
        }
        st.rng = rng.s;
        for dof in 0..6 {
            let wd = self.sigma[dof] * w[dof];
            let xn = self.phi * Vector::from(st.x[dof]) + self.gamma * wd;
            st.x[dof] = xn.into();
        }
    }

    /// Adds the base motion of the state `st` to the accumulators.
    #[inline]
    pub fn add(
        &self,
        st: &RandomState,
        pos: &mut [f64; 6],
        vel: &mut [f64; 6],
        acc: &mut [f64; 6],
    ) {
        if !self.active {
            return;
        }
        for dof in 0..6 {
            let x = Vector::from(st.x[dof]);
            pos[dof] += self.c_pos.dot(&x);
            vel[dof] += self.c_vel.dot(&x);
            acc[dof] += self.c_acc.dot(&x);
        }
    }

    /// Theoretical one-sided acceleration PSD of DOF `dof` at `f` Hz, in SI, including the
    /// hold's sinc² factor: `2σ²T sinc²(fT) |G(j2πf)|²`.
    pub fn acceleration_psd(&self, p: &DisturbanceParams, dof: usize, f: f64) -> f64 {
        let t = p.sample_period;
        let x = std::f64::consts::PI * f * t;
        let sinc2 = if x == 0.0 { 1.0 } else { (x.sin() / x).powi(2) };
        let g2 = butterworth4_gain2(f / p.random_f_high) * butterworth4_gain2(p.random_f_low / f);
        2.0 * self.sigma[dof] * self.sigma[dof] * t * sinc2 * g2
    }

    /// Structural identities of the realisation: `(CB, CAB, CA²B)` (all exactly zero).
    pub fn feedthrough_check(p: &DisturbanceParams) -> (f64, f64, f64) {
        let (a, b, c) = continuous_filter(p.random_f_low, p.random_f_high);
        let cv = a.tr_mul(&c);
        let ca = a.tr_mul(&cv);
        (c.dot(&b), cv.dot(&b), ca.dot(&b))
    }
}

/// |LP₄(jΩ)|² of the normalised 4th-order Butterworth low-pass at `x = f/f_c`: `1/(1 + x⁸)`
/// (the high-pass is the same at `f_c/f`).
pub fn butterworth4_gain2(x: f64) -> f64 {
    1.0 / (1.0 + x.powi(8))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_gain_is_the_butterworth_product() {
        // |G(jω)| from the continuous state-space: G = s² H, H = C (sI − A)⁻¹ B, solved by a
        // complex LU at a few frequencies.
        use nalgebra::Complex;
        let (f_lo, f_hi) = (2.0, 300.0);
        let (a, b, c) = continuous_filter(f_lo, f_hi);
        for &f in &[0.5, 2.0, 5.0, 20.0, 100.0, 300.0, 900.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let m = SMatrix::<Complex<f64>, NX, NX>::from_fn(|i, j| {
                Complex::new(-a[(i, j)], if i == j { w } else { 0.0 })
            });
            let z = m.lu().solve(&b.map(|x| Complex::new(x, 0.0))).unwrap();
            let h = c.map(|x| Complex::new(x, 0.0)).dot(&z);
            let g2 = h.norm_sqr() * w.powi(4);
            let expect = butterworth4_gain2(f / f_hi) * butterworth4_gain2(f_lo / f);
            assert!((g2 / expect - 1.0).abs() < 1e-9, "f={f}: {g2} vs {expect}");
        }
    }

    /// (T, f_lo, f_hi) over the valid range: band edges from 1e-9 Hz to fs/4, wide and narrow.
    fn parameter_grid() -> Vec<(f64, f64, f64)> {
        let mut v = Vec::new();
        for t in [1e-7, 1e-4, 1e-2, 1.0] {
            let fs4 = 0.25 / t;
            for (lo, hi) in [
                (1e-9, fs4),
                (1e-9, 1.000001e-9),
                (1e-3, 0.01 * fs4),
                (1.0, 1.00001),
                (0.96 * fs4, fs4),
            ] {
                if hi <= fs4 {
                    v.push((t, lo, hi));
                }
            }
        }
        v
    }

    #[test]
    fn stationary_factor_is_cholesky_and_reconstructs() {
        for (t, lo, hi) in parameter_grid() {
            let (a, b, _) = continuous_filter(lo, hi);
            let (phi, gamma) = discretize(&a, &b, t);
            let p = stationary_covariance(&phi, &gamma);
            assert!(
                Cholesky::new(p).is_some(),
                "T={t} band {lo}..{hi}: P not definite"
            );
            let l = psd_factor(&p);
            let err = (l * l.transpose() - p).amax() / p.amax();
            assert!(
                err < 1e-14,
                "T={t} band {lo}..{hi}: |LLᵀ − P| = {err:e}·|P|"
            );
            // P is the fixed point of P = Φ P Φᵀ + Γ Γᵀ.
            let fixed = (phi * p * phi.transpose() + gamma * gamma.transpose() - p).amax();
            assert!(fixed < 1e-12 * p.amax(), "T={t} band {lo}..{hi}: {fixed:e}");
        }
    }

    #[test]
    fn semidefinite_covariance_still_factors() {
        // Rank 2 in 8 dimensions: Cholesky fails or meets round-off pivots; either way L·Lᵀ = P.
        let v = Vector::from_fn(|i, _| 1.0 + i as f64);
        let w = Vector::from_fn(|i, _| (i as f64 * 0.7).cos());
        let p = v * v.transpose() + w * w.transpose() * 1e-3;
        let l = psd_factor(&p);
        let err = (l * l.transpose() - p).amax() / p.amax();
        assert!(err < 1e-12, "{err:e}");
    }

    #[test]
    fn discretisation_is_a_semigroup() {
        // Φ(2T) = Φ(T)², Γ(2T) = Φ(T)Γ(T) + Γ(T): the exponential is consistent across steps.
        for (t, lo, hi) in parameter_grid() {
            let (a, b, _) = continuous_filter(lo, hi);
            let (p1, g1) = discretize(&a, &b, t);
            let (p2, g2) = discretize(&a, &b, 2.0 * t);
            assert!((p1 * p1 - p2).amax() < 1e-13, "T={t} band {lo}..{hi}");
            let eg = (p1 * g1 + g1 - g2).amax() / g2.amax();
            assert!(eg < 1e-12, "T={t} band {lo}..{hi}: {eg:e}");
        }
    }

    #[test]
    fn no_feedthrough() {
        let p = DisturbanceParams {
            random_f_low: 0.1,
            random_f_high: 1000.0,
            ..DisturbanceParams::default()
        };
        assert_eq!(RandomSource::feedthrough_check(&p), (0.0, 0.0, 0.0));
    }
}
