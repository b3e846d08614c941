//! Section 5, beyond the paper: the reaction-wheel and broadband disturbances in the time domain,
//! one-third-octave payload acceleration against the ISS limit (`bands.csv`), stroke and force
//! budgets (`budgets.csv`, with the paper-sine rows of section 4).

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::{create, werr, DOF};
use crate::config::Case;
use crate::octave::{iss_limit_micro_g, MICRO_G};
use crate::parallel;
use crate::scenarios::{self, Disturbance, ScenarioResult};

/// The disturbance scenarios on the four Fig. 7 configurations.
pub(super) struct Budgets {
    scen: Vec<ScenarioResult>,
}

impl Budgets {
    /// Runs the scenarios, writes `bands.csv` and `budgets.csv` (after the `paper` rows).
    pub fn compute(
        quick: bool,
        out: &Path,
        cases: &[Case; 4],
        paper: &[ScenarioResult],
    ) -> Result<Self, String> {
        let log2 = if quick { 17 } else { 20 };
        let mut sjobs: Vec<(Case, Disturbance)> = Vec::new();
        for d in [Disturbance::WHEEL, Disturbance::BROADBAND] {
            for c in cases {
                sjobs.push((*c, d));
            }
        }
        let sres: Vec<Result<ScenarioResult, String>> = parallel::map(&sjobs, |(c, d)| {
            let settle = scenarios::settle_time(c)?;
            scenarios::run(c, d, None, log2, settle)
        });
        let mut scen = Vec::new();
        for r in sres {
            scen.push(r?);
        }
        write_bands(out, &scen)?;
        write_budgets(out, paper, &scen)?;
        Ok(Self { scen })
    }

    /// The markdown of section 5.
    pub fn markdown(&self, md: &mut String, paper: &[ScenarioResult]) {
        let _ = writeln!(
            md,
            "## 5. Beyond the paper: micro-g budget against the ISS limit\n"
        );
        let _ = writeln!(md, "![ISS](iss_bands.png)\n");
        let src = self
            .scen
            .iter()
            .map(|s| format!("- {}: {}", s.disturbance.label(), s.source))
            .collect::<BTreeSet<_>>();
        let _ = writeln!(md, "Disturbances (time domain, Rust cores, from rest, settling 8 τ ≥ 2 s, then a {:.1} s record at 10 kHz):\n", self.scen.first().map_or(0.0, |s| s.record));
        for s in src {
            let _ = writeln!(md, "{s}");
        }
        let _ = writeln!(md, "\nPayload (COM) and base translational acceleration per axis → one-third-octave band RMS (IEC 61260 base-10 bands, Hann window, bands with ≥ 3 FFT bins), against the ISS vibratory limit for isolated payloads **as commonly cited from SSP 41000**: 1.6 µg for 0.01–0.1 Hz, 16·f µg for 0.1–100 Hz, 1600 µg for 100–300 Hz, per band. Source check: the stored references searched (docs and pages corpora) did not contain SSP 41000 itself nor the numeric curve; they confirm the form of the requirement only — ISS microgravity requirements are verified in one-third-octave bands (DelBasso et al., *ISS Microgravity Analytical Model Correlation and Update*, AIAA 2003-1002, ntrs.nasa.gov/20100042410), the vibratory range is 0.01–300 Hz (Wetzel, *Space Station Microgravity Analysis and Assessment*, ASCE), and a specific isolation requirement curve exists for isolated racks (Tryggvason et al., Acta Astronautica 48, 2001). The numbers above are therefore the commonly cited ones, not verified against the document.\n");
        let _ = writeln!(md, "| scenario | configuration | worst payload band / limit | at (Hz, axis) | base worst / limit | payload RMS x y z (µg) | peak stroke (m) | peak / RMS leg force (N) | limits held? |\n|---|---|---|---|---|---|---|---|---|");
        for s in paper.iter().chain(&self.scen) {
            let (q, fq, ax) = s.worst_iss_ratio();
            let (qb, _, _) = s.worst_base_iss_ratio();
            let ok_stroke = s.peak_stroke < 0.01 && !s.on_stop;
            let ok_force = s.peak_force < 100.0 && !s.saturated;
            let _ = writeln!(
                md,
                "| {} | {} | {:.3e} | {:.3}, {} | {:.3} | {:.3e} {:.3e} {:.3e} | {:.3e} | {:.3e} / {:.3e} | stroke {}, force {} |",
                s.disturbance.label(),
                s.case.label(),
                q,
                fq,
                DOF[ax],
                qb,
                s.payload_rms[0] / MICRO_G,
                s.payload_rms[1] / MICRO_G,
                s.payload_rms[2] / MICRO_G,
                s.peak_stroke,
                s.peak_force,
                s.rms_force,
                if ok_stroke { "yes" } else { "**no**" },
                if ok_force { "yes" } else { "**no**" }
            );
        }
        let _ = writeln!(md, "\n(The paper-sine rows re-run the Fig. 9 case on the cores for 6.6 s from rest, so the peaks include the start-up; their band ratios concern a 1e-4 m, 9.6 Hz base sine = 37 mg, far above any on-orbit level, so only their stroke and force budgets matter.) Stroke: the LADRC holds the payload at an *inertial* pose, so any quasi-steady base acceleration a_qs makes the relative displacement grow as ½·a_qs·t²: at 1 µg the ±10 mm stroke is used up in 45 s. The zero-mean disturbances here do not show it, and a flight isolator needs a low-bandwidth centring loop on the relative position: see the section on stroke centring below.\n");
    }
}

/// `bands.csv`: base and payload one-third-octave band RMS per axis, with the ISS limit.
fn write_bands(out: &Path, scen: &[ScenarioResult]) -> Result<(), String> {
    let mut w = create(out, "bands.csv")?;
    writeln!(w, "scenario,case,signal,axis,f_centre,rms_ug,limit_ug").map_err(werr)?;
    for s in scen {
        for (sig, bands) in [("base", &s.base_bands), ("payload", &s.payload_bands)] {
            for (ax, b) in bands.iter().enumerate() {
                for (band, r) in b.bands.iter().zip(&b.rms) {
                    writeln!(
                        w,
                        "{},{},{sig},{},{:.6e},{:.6e},{}",
                        s.disturbance.slug(),
                        s.case.slug(),
                        DOF[ax],
                        band.centre,
                        r / MICRO_G,
                        iss_limit_micro_g(band.centre)
                            .map_or(String::new(), |l| format!("{l:.6e}"))
                    )
                    .map_err(werr)?;
                }
            }
        }
    }
    Ok(())
}

/// `budgets.csv`: stroke, force and ISS budgets of the paper-sine rows and the scenarios.
fn write_budgets(
    out: &Path,
    paper: &[ScenarioResult],
    scen: &[ScenarioResult],
) -> Result<(), String> {
    let mut w = create(out, "budgets.csv")?;
    writeln!(w, "scenario,case,peak_stroke_m,rms_stroke_m,on_stop,peak_force_n,rms_force_n,saturated,payload_rms_ug_x,payload_rms_ug_y,payload_rms_ug_z,worst_iss_ratio,worst_band_hz,worst_axis").map_err(werr)?;
    for s in paper.iter().chain(scen) {
        let (q, f, ax) = s.worst_iss_ratio();
        writeln!(
            w,
            "{},{},{:.4e},{:.4e},{},{:.4e},{:.4e},{},{:.4e},{:.4e},{:.4e},{:.4e},{:.4},{}",
            s.disturbance.slug(),
            s.case.slug(),
            s.peak_stroke,
            s.rms_stroke,
            s.on_stop,
            s.peak_force,
            s.rms_force,
            s.saturated,
            s.payload_rms[0] / MICRO_G,
            s.payload_rms[1] / MICRO_G,
            s.payload_rms[2] / MICRO_G,
            q,
            f,
            DOF[ax]
        )
        .map_err(werr)?;
    }
    Ok(())
}
