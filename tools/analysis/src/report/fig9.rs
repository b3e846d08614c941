//! Section 4, Fig. 9: the time response of the six DOF to the paper's base sine (`fig9.csv`),
//! the amplitudes of the table of the paper's figures, and the paper-sine budgets.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::exact_curves::{x_to_x, ExactCurves};
use super::{create, e3, make_loop, werr, Backend, Options, DOF};
use crate::exact::BaseHold;
use crate::fit::SineFit;
use crate::parallel;
use crate::scenarios::{self, Disturbance, ScenarioResult};
use crate::sim::{BaseSample, StepRecord};

/// The paper's base sine: amplitude (m) and frequency (rad/s) along x.
const BASE_AMPLITUDE: f64 = 1e-4;
const BASE_OMEGA: f64 = 60.6;

/// The paper's figures and the project's.
struct Figures {
    exact: [f64; 4],
    measured: [f64; 4],
    measured_backend: String,
    max_ratio_el_unc: (f64, f64),
    max_ratio_el_ladrc: (f64, f64),
}

/// One Fig. 9 run: pose record, fitted x amplitude, budgets.
type Fig9Run = (Vec<[f64; 6]>, f64, ScenarioResult);

/// The Fig. 9 runs: the table of figures and the budgets of the paper case.
pub(super) struct Fig9 {
    figures: Figures,
    /// Stroke and force budgets of the paper's base sine, per Fig. 7 configuration.
    pub paper_budgets: Vec<ScenarioResult>,
}

impl Fig9 {
    /// Runs the four configurations on the chosen backend, writes `fig9.csv` into `out`.
    pub fn compute(opts: &Options, out: &Path, ex: &ExactCurves) -> Result<Self, String> {
        let t9 = if opts.quick { 4.0 } else { 8.0 };
        let n9 = (t9 / 1e-4_f64).round() as u64;
        let runs9: Vec<Result<Fig9Run, String>> =
            parallel::map(&[0usize, 1, 2, 3], |&ci| run_one(opts, ex, ci, t9, n9));
        let mut rec9 = Vec::new();
        let mut amp9 = [0.0; 4];
        let mut paper_budgets = Vec::new();
        for (i, r) in runs9.into_iter().enumerate() {
            let (rec, amp, b) = r?;
            rec9.push(rec);
            amp9[i] = amp;
            paper_budgets.push(b);
        }
        write_records(out, ex, &rec9, n9)?;
        let exact_amp: Vec<f64> = (0..4)
            .map(|ci| {
                ex.models[ci]
                    .response(BASE_OMEGA, 0, BaseHold::Exact)
                    .unwrap()
                    .pose[0]
                    .norm()
                    * BASE_AMPLITUDE
            })
            .collect();
        let (max_el_unc, max_el_ladrc) = largest_ratios(ex);
        let figures = Figures {
            exact: [exact_amp[0], exact_amp[1], exact_amp[2], exact_amp[3]],
            measured: amp9,
            measured_backend: match &opts.backend {
                Backend::Fmu(_) => "FMUs".into(),
                Backend::Cores => "cores".into(),
            },
            max_ratio_el_unc: max_el_unc,
            max_ratio_el_ladrc: max_el_ladrc,
        };
        Ok(Self {
            figures,
            paper_budgets,
        })
    }

    /// The markdown of the table of the paper's figures beside the project's.
    pub fn table_markdown(&self, md: &mut String, opts: &Options) {
        let f = &self.figures;
        let _ = writeln!(md, "## The paper's figures beside the project's\n");
        let _ = writeln!(md, "Base sine along x, 1e-4 m at 60.6 rad/s (the elastic platform's resonance), steady-state payload x amplitude. *exact*: the sampled-data transmissibility (section 1) × 1e-4 m; *measured*: least-squares fit at 60.6 rad/s over the last 2 s of the {:.0} s time response from rest (Fig. 9) on the {}; *cores*: the reference values measured with the Rust cores in a loop (`cargo test -p fmu-controller`, listed in `fmu-controller/README.md`).\n", if opts.quick { 4.0 } else { 8.0 }, f.measured_backend);
        let _ = writeln!(md, "| configuration | paper | exact (a) | measured (b) | cores (reference) |\n|---|---|---|---|---|");
        let refs = ["1.674e-3", "7.9e-6", "9.27e-7", "5.50e-8"];
        let paper = ["1.7e-3 m", "—", "—", "0.6e-7 m"];
        let names = [
            "elastic, uncontrolled",
            "elastic + LADRC",
            "maglev, uncontrolled",
            "maglev + LADRC",
        ];
        for i in 0..4 {
            let _ = writeln!(
                md,
                "| {} | {} | {} m | {} m | {} m |",
                names[i],
                paper[i],
                e3(f.exact[i]),
                e3(f.measured[i]),
                refs[i]
            );
        }
        let att = |a: f64, b: f64| 20.0 * (a / b).log10();
        let _ = writeln!(md, "| attenuation elastic uncontrolled → maglev + LADRC at 60.6 rad/s | 20·log10(1.7e-3/0.6e-7) = 89.0 dB | {:.1} dB | {:.1} dB | 89.7 dB |", att(f.exact[0], f.exact[3]), att(f.measured[0], f.measured[3]));
        let _ = writeln!(md, "| \"about 100 dB\": largest ratio elastic uncontrolled / maglev + LADRC over 0.1–1e4 rad/s | about 100 dB | {:.1} dB at {:.3} rad/s | — | — |", f.max_ratio_el_unc.0, f.max_ratio_el_unc.1);
        let _ = writeln!(md, "| largest ratio elastic + LADRC / maglev + LADRC (the paper's wording in §4.2) | up to 100 dB | {:.1} dB at {:.3} rad/s | — | — |\n", f.max_ratio_el_ladrc.0, f.max_ratio_el_ladrc.1);
        let _ = writeln!(md, "The 5 % check of the tests: the exact elastic resonance amplitude {} m is {:+.1} % from the paper's 1.7e-3 m; maglev + LADRC {} m < 1e-7 m.\n", e3(f.exact[0]), 100.0 * (f.exact[0] / 1.7e-3 - 1.0), e3(f.exact[3]));
        let _ = writeln!(md, "Reading of \"about 100 dB\": the paper gives no frequency; the ratio elastic-uncontrolled / maglev+LADRC grows without bound as ω → 0 (the LADRC maglev transmissibility falls as ω², the elastic platform's tends to 1), so within 0.1–1e4 rad/s it exceeds 100 dB below a few rad/s. At the paper's test frequency both the paper's and the project's numbers give ~89–90 dB.\n");
    }

    /// The markdown of section 4.
    pub fn markdown(&self, md: &mut String) {
        let _ = writeln!(md, "## 4. Fig. 9: time response to the paper's base sine\n");
        let _ = writeln!(md, "![Fig. 9](fig9_time_response.png)\n");
        let _ = writeln!(md, "All six payload DOF from rest, base 1e-4 sin(60.6 t) m along x, on the {}. The elastic platform builds up its resonance (1.7 mm); the maglev + LADRC payload settles within ~0.1 s to 5.5e-8 m; the rotations respond through the x ↔ ry coupling.\n", self.figures.measured_backend);
    }
}

/// One configuration from rest under the base sine for `t9` s (`n9` steps): the pose record,
/// the x amplitude fitted over the last 2 s, and the budgets (on the cores, which record the
/// strokes: same numbers).
fn run_one(
    opts: &Options,
    ex: &ExactCurves,
    ci: usize,
    t9: f64,
    n9: u64,
) -> Result<Fig9Run, String> {
    let mut lp = make_loop(&opts.backend, ex.cases[ci])?;
    let mut rec: Vec<[f64; 6]> = Vec::with_capacity(n9 as usize);
    let w0 = BASE_OMEGA;
    let t_fit = t9 - 2.0;
    let mut fit = SineFit::new(&[w0], t_fit, 2.0, 1);
    lp.run(
        n9,
        &mut |_, t| {
            let mut b = BaseSample::default();
            b.pose[0] = BASE_AMPLITUDE * (w0 * t).sin();
            b.vel[0] = BASE_AMPLITUDE * w0 * (w0 * t).cos();
            b.acc[0] = -BASE_AMPLITUDE * w0 * w0 * (w0 * t).sin();
            b
        },
        &mut |_, r: &StepRecord| {
            rec.push(r.pose);
            if r.t >= t_fit - 1e-9 {
                fit.add(r.t, &[r.pose[0]]);
            }
        },
    )?;
    let amp = fit.solve()[0].amplitude[0].norm();
    let settle = 0.0;
    let b = scenarios::run(&ex.cases[ci], &Disturbance::PaperSine, None, 16, settle)?;
    Ok((rec, amp, b))
}

/// `fig9.csv`: every 10th sample of the four pose records.
fn write_records(
    out: &Path,
    ex: &ExactCurves,
    rec9: &[Vec<[f64; 6]>],
    n9: u64,
) -> Result<(), String> {
    let mut w = create(out, "fig9.csv")?;
    write!(w, "t").map_err(werr)?;
    for c in &ex.cases {
        for d in DOF {
            write!(w, ",{}_{d}", c.slug()).map_err(werr)?;
        }
    }
    writeln!(w).map_err(werr)?;
    for k in (0..n9 as usize).step_by(10) {
        write!(w, "{:.6}", k as f64 * 1e-4).map_err(werr)?;
        for r in rec9 {
            for j in 0..6 {
                write!(w, ",{:.8e}", r[k][j]).map_err(werr)?;
            }
        }
        writeln!(w).map_err(werr)?;
    }
    Ok(())
}

/// The largest ratios elastic uncontrolled / maglev + LADRC and elastic + LADRC / maglev +
/// LADRC over the grid of section 1: (dB, rad/s) each.
fn largest_ratios(ex: &ExactCurves) -> ((f64, f64), (f64, f64)) {
    let mut max_el_unc = (0.0, 0.0);
    let mut max_el_ladrc = (0.0, 0.0);
    for &om in &ex.grid {
        let m3 = x_to_x(&ex.models[3], om);
        let r0 = 20.0 * (x_to_x(&ex.models[0], om) / m3).log10();
        let r1 = 20.0 * (x_to_x(&ex.models[1], om) / m3).log10();
        if r0 > max_el_unc.0 {
            max_el_unc = (r0, om);
        }
        if r1 > max_el_ladrc.0 {
            max_el_ladrc = (r1, om);
        }
    }
    (max_el_unc, max_el_ladrc)
}
