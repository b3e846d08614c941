//! Section 3, Fig. 8: the maglev platform's x → x transmissibility for three observer and three
//! controller bandwidths (`fig8.csv`), with where each crosses the uncontrolled curve and the
//! bump near the cutoff (`fig8_markers.csv`).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::exact_curves::x_to_x;
use super::{create, werr};
use crate::config::{Case, Control, Platform};
use crate::exact::{logspace, SampledDataModel};
use crate::parallel;

/// A marker on a Fig. 8 curve: configuration, kind (`crossing`, `bump`, `bump_gain_db`), ω in
/// rad/s, and the value (transmissibility, or the gain over the uncontrolled platform in dB).
pub(super) type Marker = (Case, String, f64, f64);

/// The markers of Fig. 8.
pub(super) struct Fig8 {
    markers: Vec<Marker>,
}

/// The uncontrolled maglev platform first, then ω_o = 300, 1000, 3000 at ω_c = 100 and
/// ω_c = 30, 300 at ω_o = 1000.
fn fig8_cases() -> Vec<Case> {
    let mut v = vec![Case::new(Platform::Maglev, Control::Uncontrolled)];
    for wo in [300.0, 1000.0, 3000.0] {
        v.push(Case::new(
            Platform::Maglev,
            Control::Ladrc {
                omega_o: wo,
                omega_c: 100.0,
            },
        ));
    }
    for wc in [30.0, 300.0] {
        v.push(Case::new(
            Platform::Maglev,
            Control::Ladrc {
                omega_o: 1000.0,
                omega_c: wc,
            },
        ));
    }
    v
}

impl Fig8 {
    /// Builds the models, writes `fig8.csv` and `fig8_markers.csv` into `out`.
    pub fn compute(quick: bool, out: &Path) -> Result<Self, String> {
        let fig8_cases = fig8_cases();
        let fig8_models: Vec<SampledDataModel> =
            parallel::map(&fig8_cases, |c| SampledDataModel::new(*c).expect("model"));
        let grid8 = logspace(0.1, 1e4, if quick { 201 } else { 801 });
        write_curves(out, &fig8_models, &grid8)?;
        let unc = &fig8_models[0];
        let mut markers: Vec<Marker> = Vec::new();
        for m in &fig8_models[1..] {
            crossings(m, unc, &grid8, &mut markers);
            bump(m, unc, &grid8, &mut markers);
        }
        let mut w = create(out, "fig8_markers.csv")?;
        writeln!(w, "case,kind,omega,value").map_err(werr)?;
        for (c, k, x, v) in &markers {
            writeln!(w, "{},{k},{x:.8e},{v:.8e}", c.slug()).map_err(werr)?;
        }
        Ok(Self { markers })
    }

    /// The markdown of section 3.
    pub fn markdown(&self, md: &mut String) {
        let _ = writeln!(md, "## 3. Fig. 8: the LADRC bandwidths\n");
        let _ = writeln!(md, "![Fig. 8](fig8_sweeps.png)\n");
        let _ = writeln!(md, "Maglev platform, x → x, sampled-data exact. Markers: where the controlled curve crosses the uncontrolled one (○) and the bump near the cutoff (▲, the largest amplification over the uncontrolled platform, from a golden-section search).\n");
        let _ = writeln!(md, "| tuning | crossings (rad/s) | bump at (rad/s) | amplification over uncontrolled |\n|---|---|---|---|");
        let mut seen: Vec<String> = Vec::new();
        for (c, _, _, _) in &self.markers {
            if seen.contains(&c.slug()) {
                continue;
            }
            seen.push(c.slug());
            let cr: Vec<String> = self
                .markers
                .iter()
                .filter(|m| m.0.slug() == c.slug() && m.1 == "crossing")
                .map(|m| format!("{:.1}", m.2))
                .collect();
            let bump = self
                .markers
                .iter()
                .find(|m| m.0.slug() == c.slug() && m.1 == "bump_gain_db");
            if let (Control::Ladrc { omega_o, omega_c }, Some(b)) = (c.control, bump) {
                let _ = writeln!(
                    md,
                    "| ω_o = {omega_o}, ω_c = {omega_c} | {} | {:.0} | {:+.2} dB |",
                    if cr.is_empty() {
                        "none".into()
                    } else {
                        cr.join(", ")
                    },
                    b.2,
                    b.3
                );
            }
        }
        let _ = writeln!(md, "\nAs the paper says: the attenuation below ω_o grows with ω_o (ω_o sets the isolation bandwidth and the low-pass cutoff); ω_c scales the level of the transmissibility; just below/around the cutoff the controlled curve rises above the uncontrolled one (the observer's estimation error), then rejoins it at high frequency where the controller no longer acts.\n");
    }
}

/// `fig8.csv`: the x → x curves.
fn write_curves(out: &Path, models: &[SampledDataModel], grid8: &[f64]) -> Result<(), String> {
    let mut w = create(out, "fig8.csv")?;
    writeln!(w, "case,omega_o,omega_c,omega,mag").map_err(werr)?;
    for m in models {
        let (wo, wc) = match m.case.control {
            Control::Ladrc { omega_o, omega_c } => (omega_o, omega_c),
            Control::Uncontrolled => (0.0, 0.0),
        };
        for &om in grid8 {
            writeln!(
                w,
                "{},{wo},{wc},{om:.10e},{:.10e}",
                m.case.slug(),
                x_to_x(m, om)
            )
            .map_err(werr)?;
        }
    }
    Ok(())
}

/// log10 of the controlled over the uncontrolled x → x transmissibility.
fn log_ratio(m: &SampledDataModel, unc: &SampledDataModel, om: f64) -> f64 {
    (x_to_x(m, om) / x_to_x(unc, om)).log10()
}

/// Where the controlled curve crosses the uncontrolled one: sign changes of the log ratio on
/// the grid, refined by bisection on log ω.
fn crossings(m: &SampledDataModel, unc: &SampledDataModel, grid8: &[f64], out: &mut Vec<Marker>) {
    let ratio = |om: f64| log_ratio(m, unc, om);
    for k in 1..grid8.len() {
        let (a, b) = (grid8[k - 1], grid8[k]);
        let (ra, rb) = (ratio(a), ratio(b));
        if ra.signum() != rb.signum() {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..60 {
                let mid = (lo * hi).sqrt();
                if ratio(mid).signum() == ra.signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let x = (lo * hi).sqrt();
            out.push((m.case, "crossing".into(), x, x_to_x(m, x)));
        }
    }
}

/// The bump: the largest amplification over the uncontrolled platform, from the grid refined
/// by golden-section search on log ω.
fn bump(m: &SampledDataModel, unc: &SampledDataModel, grid8: &[f64], out: &mut Vec<Marker>) {
    let ratio = |om: f64| log_ratio(m, unc, om);
    let (mut best, mut at) = (f64::MIN, 0.0);
    for &om in grid8 {
        let r = ratio(om);
        if r > best {
            best = r;
            at = om;
        }
    }
    let (mut lo, mut hi) = ((at / 1.05).ln(), (at * 1.05).ln());
    for _ in 0..80 {
        let m1 = lo + (hi - lo) * 0.382;
        let m2 = lo + (hi - lo) * 0.618;
        if ratio(m1.exp()) < ratio(m2.exp()) {
            lo = m1;
        } else {
            hi = m2;
        }
    }
    let x = (0.5 * (lo + hi)).exp();
    out.push((m.case, "bump".into(), x, x_to_x(m, x)));
    out.push((m.case, "bump_gain_db".into(), x, 20.0 * ratio(x)));
}
