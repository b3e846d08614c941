//! Section 1: the exact sampled-data transmissibility of the four Fig. 7 configurations, beside
//! the continuous-time loop (`fig7_exact.csv`), and how far the two are apart.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::{create, phase_deg, werr, DOF};
use crate::config::Case;
use crate::exact::{logspace, BaseHold, ContinuousModel, SampledDataModel};
use crate::linalg::db;
use crate::parallel;

/// Per case: (sampled − continuous, FMU hold − exact) in dB at 1, 1e3, 1e4 rad/s; slowest τ.
pub(super) type LowFreq = (Case, (f64, f64), (f64, f64), (f64, f64), f64);

/// The exact models of the four Fig. 7 configurations and their comparison at three frequencies.
pub(super) struct ExactCurves {
    pub cases: [Case; 4],
    /// Frequency grid of the curves, rad/s.
    pub grid: Vec<f64>,
    /// Sampled-data models, in the order of `cases`.
    pub models: Vec<SampledDataModel>,
    pub lowfreq: Vec<LowFreq>,
}

/// |x → x| of the exact sampled-data model for a base sine of `om` rad/s.
pub(super) fn x_to_x(m: &SampledDataModel, om: f64) -> f64 {
    m.response(om, 0, BaseHold::Exact).unwrap().pose[0].norm()
}

impl ExactCurves {
    /// Builds the models, writes `fig7_exact.csv` into `out`.
    pub fn compute(quick: bool, out: &Path) -> Result<Self, String> {
        let cases = Case::fig7();
        let n_grid = if quick { 121 } else { 401 };
        let grid = logspace(0.1, 1e4, n_grid);
        let models: Vec<SampledDataModel> = parallel::map(&cases, |c| {
            SampledDataModel::new(*c).expect("sampled-data model")
        });
        let cont: Vec<ContinuousModel> = cases
            .iter()
            .map(|c| ContinuousModel::new(*c).expect("continuous model"))
            .collect();
        write_curves(out, &cases, &grid, &models, &cont)?;
        let lowfreq = low_frequency(&cases, &models, &cont);
        Ok(Self {
            cases,
            grid,
            models,
            lowfreq,
        })
    }

    /// The markdown of section 1.
    pub fn markdown(&self, md: &mut String) {
        let _ = writeln!(md, "## 1. Exact sampled-data transmissibility (Fig. 7)\n");
        let _ = writeln!(
            md,
            "![Fig. 7](fig7_transmissibility.png)\n\n![Fig. 7 rotations](fig7_rotations.png)\n"
        );
        let _ = writeln!(md, "**Formulation** (module `exact`). Plant: `stewart::linearize` at the nominal pose (12 states: pose, velocity; inputs base pose/velocity/acceleration, leg forces). Per sample T: x_(k+1) = Φ x_k + Γ0 B_F F_k + w_k, Φ = e^(AT), Γ0 = ∫₀ᵀ e^(A(T−s)) ds (leg forces held: ZOH). Controller: the discrete LADRC, ξ_(k+1) = A_c ξ_k + B_c y_k, F_k = C_c ξ_k + D_c y_k with y_k the sampled pose (direct feedthrough at t_k, the timing of `docs/interface.md`) — its 24-state state-space is **identified from `fmu_controller::Ladrc` itself** (the law is linear between saturations: one `evaluate` + `advance` per unit vector gives each column exactly), so the analysis runs the controller's own code. Base motion e^(jωt) along one DOF: w_k = e^(jωkT) W with W = ∫₀ᵀ e^(A(T−s)) g e^(jωs) ds, g = (B_p + jωB_v − ω²B_a)e_j, from one exponential of [[A, g],[0, jω]]·T. Steady state at the sampling instants: (e^(jωT) I − A_cl) Z = (W, 0), 36×36. The response is that of the hybrid system at the sampling instants t_k — exactly what a recorder at the communication points sees.\n");
        let _ = writeln!(md, "**Two base-input variants.** *sampled* (solid): the physical sinusoid integrated exactly over each sample. *sampled, FMU hold* (CSV `sampled_fmu_hold`): what the plant FMU integrates — it holds the base to second order from the values at each step start (`docs/interface.md`), W = Γ0 c0 + Γ1 c1 + Γ2 c2 with Γm = ∫₀ᵀ e^(A(T−s)) s^m ds. They differ by O((ωT)³): this is the variant the co-simulation must reproduce.\n");
        let _ = writeln!(md, "**Assumptions.** Linear about the nominal pose (amplitudes ≤ 1.7 mm vs 162 mm legs); no saturation or end-stop contact (checked by the budgets below); ω below the Nyquist frequency π/T = 31 416 rad/s; intersample ripple not included.\n");
        let _ = writeln!(md, "| configuration | slowest closed-loop mode τ (s) | sampled − continuous at 1 rad/s | at 1e3 rad/s | at 1e4 rad/s | FMU hold − exact base at 1e3 | at 1e4 |\n|---|---|---|---|---|---|---|");
        for (c, l1, l2, l3, tau) in &self.lowfreq {
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:+.4} dB | {:+.4} dB | {:+.4} dB | {:+.4} dB | {:+.3} dB |",
                c.label(),
                tau,
                l1.0,
                l2.0,
                l3.0,
                l2.1,
                l3.1
            );
        }
        let _ = writeln!(
            md,
            "\n![sampled vs continuous](sampled_vs_continuous.png)\n"
        );
        let lf = self
            .lowfreq
            .iter()
            .find(|x| x.0.control.is_controlled())
            .map_or(0.0, |x| (x.1).0);
        let hf = self.lowfreq.iter().map(|x| (x.3).1).fold(0.0, f64::max);
        let _ = writeln!(md, "Reduction to the continuous result: uncontrolled, the sampled curves equal the continuous ones to round-off at every frequency (no sampling in the loop; tested to 1e-9). With the LADRC the sampled loop's transmissibility is {lf:+.3} dB off the continuous-time design at *all* low frequencies (x channel), not only near ω_o: the low-frequency transmissibility is the ESO's residual disturbance-tracking error, and the sample-and-hold adds an effective T/2 delay to the disturbance cancellation — a relative increase of the order of (T/2)/(3/ω_o) = ω_oT/6. It is first order in T and vanishes as T → 0: {lf:.4} dB at T = 1e-4, 0.0120 dB at 1e-5, 0.0012 dB at 1e-6 (checked by the tests). So \"at low ω·T the exact curve reduces to the continuous one\" holds for the uncontrolled loops exactly and for the LADRC loops up to this O(ω_oT) offset. At 1e4 rad/s (ωT = 1) the plant FMU's second-order base hold overstates the transmissibility by up to {hf:.2} dB — a property of the co-simulation's base input, not of the platform.\n");
        let _ = writeln!(md, "Cross terms: the layout's symmetry makes x→y, x→z, y→z, z→rx/ry/rz and the like structurally zero (≤ 1e-15 of the diagonal: numerical noise); x↔ry and y↔rx couple (the x-dominant mode rocks about y). All 18 pose entries for base x, y, z are in `fig7_exact.csv`.\n");
    }
}

/// `fig7_exact.csv`: every curve (exact, FMU hold, continuous) for base x, y, z.
fn write_curves(
    out: &Path,
    cases: &[Case; 4],
    grid: &[f64],
    models: &[SampledDataModel],
    cont: &[ContinuousModel],
) -> Result<(), String> {
    let mut w = create(out, "fig7_exact.csv")?;
    writeln!(w, "case,variant,base,out,omega,mag,phase_deg").map_err(werr)?;
    let rows: Vec<String> = parallel::map(&[0usize, 1, 2, 3], |&ci| {
        let mut s = String::new();
        let (m, cm) = (&models[ci], &cont[ci]);
        for &om in grid {
            for d in 0..3 {
                let r = [
                    ("sampled", m.response(om, d, BaseHold::Exact)),
                    ("sampled_fmu_hold", m.response(om, d, BaseHold::SecondOrder)),
                    ("continuous", cm.response(om, d)),
                ];
                for (name, resp) in r {
                    let Some(resp) = resp else { continue };
                    for j in 0..6 {
                        let z = resp.pose[j];
                        let _ = writeln!(
                            s,
                            "{},{name},{},{},{om:.8e},{:.8e},{:.4}",
                            cases[ci].slug(),
                            DOF[d],
                            DOF[j],
                            z.norm(),
                            phase_deg(z)
                        );
                    }
                }
            }
        }
        s
    });
    for r in rows {
        w.write_all(r.as_bytes()).map_err(werr)?;
    }
    Ok(())
}

/// The low-frequency comparison sampled vs continuous, and the base-hold effect.
fn low_frequency(
    cases: &[Case; 4],
    models: &[SampledDataModel],
    cont: &[ContinuousModel],
) -> Vec<LowFreq> {
    let mut lowfreq = Vec::new();
    for (ci, case) in cases.iter().enumerate() {
        let at = |om: f64| {
            let a = models[ci].response(om, 0, BaseHold::Exact).unwrap().pose[0];
            let h = models[ci]
                .response(om, 0, BaseHold::SecondOrder)
                .unwrap()
                .pose[0];
            let c = cont[ci].response(om, 0).unwrap().pose[0];
            (db(a) - db(c), db(h) - db(a))
        };
        lowfreq.push((
            *case,
            at(1.0),
            at(1e3),
            at(1e4),
            models[ci].slowest_time_constant(),
        ));
    }
    lowfreq
}
