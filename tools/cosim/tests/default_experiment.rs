//! Quick mode with one FMU takes the FMU's own `DefaultExperiment` (start, stop, step, and the
//! tolerance of `--error-control` without a value), as fmpy and fmusim do, says which values
//! it took, and lets every option override them. A system, or several FMUs, has no step of
//! its own: `--step` is then required, with an error that says so.

mod common;

use common::{both_versions, build, model_description, read_csv, test_dir, Model, Spec};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the `cosim` binary; returns (success, stderr).
fn cosim(args: &[&str]) -> (bool, String) {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_cosim"));
    let o = Command::new(exe).args(args).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `cosim run --fmu FMU -o OUT --quiet` with `extra` options.
fn run_one(fmu: &str, out: &str, extra: &[&str]) -> (bool, String) {
    let mut args = vec!["run", "--fmu", fmu, "-o", out, "--quiet"];
    args.extend_from_slice(extra);
    cosim(&args)
}

fn times(csv: &Path) -> Vec<f64> {
    let (_, rows) = read_csv(csv);
    rows.iter().map(|r| r[0]).collect()
}

#[test]
fn one_fmu_runs_its_own_experiment_and_options_override_it() {
    for v in both_versions() {
        let d = test_dir(&format!("default-experiment-{v:?}"));
        // The test FMUs declare startTime 0, stopTime 1, stepSize 0.01 and no tolerance.
        let fmu = build(&d, &Spec::new(Model::Integrator, v, "Integ"));
        let fmu = fmu.display().to_string();
        let out = d.join("o.csv");
        let o = out.display().to_string();

        let (ok, err) = run_one(&fmu, &o, &[]);
        assert!(ok, "{err}");
        assert!(
            err.contains(
                "from the FMU's DefaultExperiment: startTime = 0, stopTime = 1, stepSize = 0.01"
            ),
            "{err}"
        );
        let t = times(&out);
        assert_eq!(t.len(), 101, "{v:?}");
        assert_eq!(*t.last().unwrap(), 1.0);

        // Options override; only what was not given is reported as taken.
        let (ok, err) = run_one(&fmu, &o, &["--stop-time", "0.5", "--step", "0.05"]);
        assert!(ok, "{err}");
        assert!(err.contains("DefaultExperiment: startTime = 0 ("), "{err}");
        let t = times(&out);
        assert_eq!((t.len(), *t.last().unwrap()), (11, 0.5));

        // Everything given: nothing taken, nothing said.
        let (ok, err) = run_one(
            &fmu,
            &o,
            &["--start-time", "0", "--stop-time", "0.1", "--step", "0.01"],
        );
        assert!(ok, "{err}");
        assert!(!err.contains("DefaultExperiment"), "{err}");

        // --error-control without TOL needs the FMU's tolerance, which this one lacks.
        let (ok, err) = run_one(&fmu, &o, &["--error-control"]);
        assert!(!ok);
        assert!(
            err.contains(
                "--error-control: no value given and the FMU's DefaultExperiment has none"
            ),
            "{err}"
        );
    }
}

#[test]
fn the_fmus_tolerance_drives_error_control_without_a_value() {
    for v in both_versions() {
        let d = test_dir(&format!("default-tolerance-{v:?}"));
        let mut spec = Spec::new(Model::Integrator, v, "IntegTol");
        let mut md = model_description(&spec);
        md.default_experiment.as_mut().unwrap().tolerance = Some(1e-6);
        spec.xml = Some(md.to_xml(v).unwrap());
        let fmu = build(&d, &spec).display().to_string();
        let o = d.join("o.csv").display().to_string();
        let (ok, err) = run_one(&fmu, &o, &["--error-control"]);
        assert!(ok, "{err}");
        assert!(err.contains("stepSize = 0.01, tolerance = 1e-6"), "{err}");
    }
}

#[test]
fn several_fmus_need_a_step() {
    let d = test_dir("default-experiment-two");
    let v = model_description::FmiVersion::Fmi3;
    let a = build(&d, &Spec::new(Model::Integrator, v, "IntegA"))
        .display()
        .to_string();
    let b = build(&d, &Spec::new(Model::Gain, v, "GainB"))
        .display()
        .to_string();
    let o = d.join("o.csv").display().to_string();
    let (ok, err) = cosim(&[
        "run",
        "--fmu",
        &a,
        "--fmu",
        &b,
        "-o",
        &o,
        "--quiet",
        "--stop-time",
        "0.1",
    ]);
    assert!(!ok);
    assert!(
        err.contains("--step: no value given (an FMU's DefaultExperiment supplies it only in quick mode with one --fmu)"),
        "{err}"
    );
}
