//! The cross-checks of section 2 (FMU backend only): the FMI 3.0 builds against the FMI 2.0
//! ones at a few sweep points, and the analysis loop against the co-simulation master itself.

use std::path::Path;

use super::exact_curves::ExactCurves;
use super::{Backend, Options};
use crate::config::Case;
use crate::fmu_loop::{self, FmuLoop};
use crate::parallel;
use crate::sim::{BaseSample, ClosedLoop, StepRecord};
use crate::sweep;

/// The notes on the FMI 3.0 spot check and on the master run, "not run" on the cores.
pub(super) fn notes(opts: &Options, exact: &ExactCurves) -> Result<(String, String), String> {
    if let (Backend::Fmu(dir2), Some(dir3)) = (&opts.backend, &opts.fmi3_dir) {
        let fmi3_note = fmi3_spot_check(exact, dir2, dir3);
        let master_note = master_cross_check(exact.cases[3], dir2)?;
        Ok((fmi3_note, master_note))
    } else {
        Ok((
            String::from("not run (cores backend)"),
            String::from("not run (cores backend)"),
        ))
    }
}

/// The same sweep runs on the FMI 2.0 and the FMI 3.0 builds: their largest relative
/// difference over all 18 pose entries.
fn fmi3_spot_check(ex: &ExactCurves, dir2: &Path, dir3: &Path) -> String {
    let spots: Vec<(usize, f64)> = vec![(3, 60.6), (3, 1000.0), (0, 60.6), (2, 10.0)];
    let res: Vec<Result<f64, String>> = parallel::map(&spots, |(ci, om)| {
        let plan = sweep::plan_for(&ex.models[*ci], *om);
        let mut l2 = FmuLoop::new(ex.cases[*ci], dir2)?;
        let mut l3 = FmuLoop::new(ex.cases[*ci], dir3)?;
        let a = sweep::measure(&mut l2, &plan)?;
        let b = sweep::measure(&mut l3, &plan)?;
        let mut dev: f64 = 0.0;
        for d in 0..3 {
            for j in 0..6 {
                let s = a.pose[d][j].norm().max(1e-300);
                dev = dev.max((a.pose[d][j] - b.pose[d][j]).norm() / s);
            }
        }
        Ok(dev)
    });
    let mut worst: f64 = 0.0;
    let mut errs = Vec::new();
    for r in res {
        match r {
            Ok(v) => worst = worst.max(v),
            Err(e) => errs.push(e),
        }
    }
    if errs.is_empty() {
        format!(
            "FMI 3.0 builds (`{}`) at 4 points (maglev + LADRC at 60.6 and 1000 rad/s, elastic uncontrolled at 60.6, maglev uncontrolled at 10 rad/s): largest relative difference from the FMI 2.0 results over all 18 pose entries {worst:.1e}",
            dir3.display()
        )
    } else {
        format!("FMI 3.0 spot check failed: {}", errs.join("; "))
    }
}

/// The paper's base sine on maglev + LADRC for 0.5 s, run by the master (`cosim::Simulation`)
/// and by the analysis loop: their largest pose difference.
fn master_cross_check(case: Case, dir2: &Path) -> Result<String, String> {
    let n = 5000u64;
    let mut src = |_k: u64, t: f64| {
        let mut b = BaseSample::default();
        b.pose[0] = 1e-4 * (60.6 * t).sin();
        b.vel[0] = 1e-4 * 60.6 * (60.6 * t).cos();
        b.acc[0] = -1e-4 * 60.6 * 60.6 * (60.6 * t).sin();
        b
    };
    Ok(match fmu_loop::master_run(&case, dir2, n, &mut src) {
        Ok(rows) => {
            let mut lp = FmuLoop::new(case, dir2)?;
            let mut mine: Vec<[f64; 6]> = Vec::new();
            lp.run(n + 1, &mut src, &mut |_, r: &StepRecord| mine.push(r.pose))?;
            let mut dev: f64 = 0.0;
            let mut peak: f64 = 0.0;
            for (k, (_, p)) in rows.iter().enumerate().take(mine.len()) {
                for j in 0..6 {
                    dev = dev.max((p[j] - mine[k][j]).abs());
                    peak = peak.max(mine[k][j].abs());
                }
            }
            format!(
                "the same FMUs run by the master itself (`cosim::Simulation`, quick mode, base motion from a CSV input table on the grid), maglev + LADRC under the paper's base sine for 0.5 s ({} rows): largest |Δ pose| {:.1e} (peak |pose| {:.1e}) — the analysis loop and the master agree {}",
                rows.len(),
                dev,
                peak,
                if dev <= 1e-12 * peak.max(1e-300) { "to round-off" } else { "only approximately" }
            )
        }
        Err(e) => format!("master run failed: {e}"),
    })
}
