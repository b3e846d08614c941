//! Section 6: the sensor-noise trade-off — maglev + LADRC under the broadband disturbance for a
//! grid of observer bandwidths and pose-noise levels (`noise.csv`).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::{create, werr};
use crate::noise::SensorNoise;
use crate::octave::MICRO_G;
use crate::parallel;
use crate::scenarios::{self, Disturbance, ScenarioResult};

/// The runs of the study: (ω_o in rad/s, σ_t in m) and the result of each.
pub(super) struct NoiseStudy {
    jobs: Vec<(f64, f64)>,
    results: Vec<ScenarioResult>,
}

impl NoiseStudy {
    /// Runs the grid, writes `noise.csv` into `out`.
    pub fn compute(quick: bool, out: &Path) -> Result<Self, String> {
        let nlog2 = if quick { 16 } else { 19 };
        let mut jobs: Vec<(f64, f64)> = Vec::new();
        for &wo in &scenarios::NOISE_OMEGA_O {
            for &s in &scenarios::NOISE_SIGMA {
                jobs.push((wo, s));
            }
        }
        let nres: Vec<Result<ScenarioResult, String>> = parallel::map(&jobs, |(wo, s)| {
            let case = scenarios::noise_case(*wo);
            let noise = (*s > 0.0).then(|| SensorNoise::isotropic(*s, 1));
            scenarios::run(&case, &Disturbance::BROADBAND, noise, nlog2, 1.0)
        });
        let mut results = Vec::new();
        for r in nres {
            results.push(r?);
        }
        let study = Self { jobs, results };
        study.write_csv(out)?;
        Ok(study)
    }

    fn runs(&self) -> impl Iterator<Item = (f64, f64, &ScenarioResult)> {
        self.jobs
            .iter()
            .zip(&self.results)
            .map(|(&(wo, s), r)| (wo, s, r))
    }

    /// `noise.csv`: in-band and total payload acceleration, worst ISS band, forces.
    fn write_csv(&self, out: &Path) -> Result<(), String> {
        let mut w = create(out, "noise.csv")?;
        writeln!(w, "omega_o,sigma_m,inband_rms_ug_x,inband_rms_ug_y,inband_rms_ug_z,total_rms_ug_x,worst_iss_ratio,worst_band_hz,rms_force_n,peak_force_n,saturated").map_err(werr)?;
        for (wo, s, r) in self.runs() {
            let ib = r.payload_inband_rms();
            let (q, f, _) = r.worst_iss_ratio();
            writeln!(
                w,
                "{wo},{s:e},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.4},{:.5e},{:.5e},{}",
                ib[0] / MICRO_G,
                ib[1] / MICRO_G,
                ib[2] / MICRO_G,
                r.payload_rms[0] / MICRO_G,
                q,
                f,
                r.rms_force,
                r.peak_force,
                r.saturated
            )
            .map_err(werr)?;
        }
        Ok(())
    }

    /// The markdown of section 6.
    pub fn markdown(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "## 6. Sensor noise: the trade-off the paper's conclusion names\n"
        );
        let _ = writeln!(md, "![noise](noise_tradeoff.png)\n");
        let _ = writeln!(md, "Noise model: the controller's own `fmu_controller::SensorNoise` (the controller FMUs' parameters `sensor_noise_translation`, `sensor_noise_rotation`, `sensor_noise_seed`): white Gaussian noise added to the pose the controller uses at every sample (σ_t on x y z, σ_r = σ_t/0.165 m on rx ry rz, counter-based generator, seed 1); the plant's true pose is untouched. Maglev + LADRC, ω_c = 100, broadband disturbance of section 5; in-band (0.1–300 Hz one-third-octave bands) payload x acceleration RMS and the worst band against the ISS limit.\n");
        let _ = writeln!(md, "| ω_o (rad/s) | σ_t per sample (m) | ASD σ_t·√(2T) (m/√Hz) | in-band RMS x (µg) | worst band / ISS limit | RMS / peak leg force (N) | saturated |\n|---|---|---|---|---|---|---|");
        for (wo, s, r) in self.runs() {
            let (q, fq, _) = r.worst_iss_ratio();
            let _ = writeln!(
                md,
                "| {wo} | {s:.0e} | {:.1e} | {:.4} | {:.2e} ({:.1} Hz) | {:.3e} / {:.3e} | {} |",
                s * (2.0 * 1e-4_f64).sqrt(),
                r.payload_inband_rms()[0] / MICRO_G,
                q,
                fq,
                r.rms_force,
                r.peak_force,
                r.saturated
            );
        }
        self.best_markdown(md);
        let _ = writeln!(md, "\nWithout noise a higher ω_o isolates better (Fig. 8); with noise the observer passes more of it to the forces as ω_o grows (the ESO's noise gain rises with ω_o: z3 sees noise through ω_o³), so the payload acceleration has a minimum over ω_o whose position falls as the noise grows (table above) — the compromise between attenuation and noise filtering the paper's conclusion names. For scale: with this (already well isolated) disturbance, a pose sensor of ~1e-11 m/√Hz (σ = 1e-9 m per 0.1 ms sample) already dominates the payload acceleration at every ω_o ≥ 1000 rad/s.\n");
    }

    /// The table of the best ω_o per noise level.
    fn best_markdown(&self, md: &mut String) {
        let mut sig: Vec<f64> = self.jobs.iter().map(|(_, s)| *s).collect();
        sig.sort_by(f64::total_cmp);
        sig.dedup();
        let _ = writeln!(
            md,
            "\n| σ_t (m) | ω_o with the lowest in-band payload acceleration | its in-band RMS x (µg) |\n|---|---|---|"
        );
        for s in sig {
            let best = self
                .runs()
                .filter(|(_, ss, _)| *ss == s)
                .map(|(wo, _, r)| (wo, r.payload_inband_rms()[0] / MICRO_G))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((wo, v)) = best {
                let _ = writeln!(md, "| {s:.0e} | {wo} | {v:.4} |");
            }
        }
    }
}
