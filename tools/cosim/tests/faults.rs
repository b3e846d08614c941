//! Faults during a run: a test FMU (tests/fixtures/faultfmu.c) returns Discard, Error or Fatal
//! from doStep at a chosen time. `cosim run` stops cleanly: exit status 1, the rows computed
//! so far are in the CSV, and the message names the component, the function, the time and
//! the status. With --error-control, a Discard is retried at smaller steps until the FMU takes
//! them.

mod common;

use common::{read_csv, test_dir, Model, Spec};
use model_description::FmiVersion;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Which fault the FMU injects.
#[derive(Clone, Copy, Debug)]
struct Fault {
    /// 2 Discard, 3 Error, 4 Fatal.
    status: u8,
    /// A step ending after this time fails …
    time: f64,
    /// … when longer than this (0: every such step).
    max_step: f64,
}

fn status_name(s: u8) -> &'static str {
    ["OK", "Warning", "Discard", "Error", "Fatal"][usize::from(s)]
}

/// Compiles faultfmu.c for `v` and `fault`, and zips it with the Integrator's description.
fn fault_fmu(dir: &Path, v: FmiVersion, name: &str, fault: Fault) -> PathBuf {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let so = dir.join(format!("{name}.so"));
    let mut cmd = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()));
    cmd.args(["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o"])
        .arg(&so)
        .arg(fixtures.join("faultfmu.c"))
        .arg("-DMODEL=2")
        .arg(format!("-DTOKEN=\"{}\"", common::TOKEN))
        .arg(format!("-DFAULT_STATUS={}", fault.status))
        .arg(format!("-DFAULT_TIME={:e}", fault.time))
        .arg(format!("-DFAULT_MAX_STEP={:e}", fault.max_step));
    if v == FmiVersion::Fmi3 {
        cmd.arg("-DFMI3");
    }
    let st = cmd.status().expect("running the C compiler (cc)");
    assert!(st.success(), "compiling tests/fixtures/faultfmu.c failed");
    let xml = common::model_description(&Spec::new(Model::Integrator, v, name))
        .to_xml(v)
        .unwrap();
    let path = dir.join(format!("{name}.fmu"));
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    z.start_file("modelDescription.xml", o).unwrap();
    z.write_all(xml.as_bytes()).unwrap();
    z.start_file(format!("binaries/{}/{name}.so", v.linux_platform()), o)
        .unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    path
}

/// `cosim run --fmu <fmu> --step h --stop-time 1 [extra]`: (success, stderr, CSV path).
fn run(dir: &Path, fmu: &Path, h: f64, extra: &[&str]) -> (bool, String, PathBuf) {
    let csv = dir.join("out.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg("--fmu")
        .arg(fmu)
        .args(["--step", &h.to_string(), "--stop-time", "1"])
        .arg("--param")
        .arg("Faulty.k=2")
        .args(extra)
        .arg("--output")
        .arg(&csv)
        .output()
        .expect("running cosim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        csv,
    )
}

fn versions() -> [FmiVersion; 2] {
    [FmiVersion::Fmi2, FmiVersion::Fmi3]
}

fn fname(v: FmiVersion) -> &'static str {
    match v {
        FmiVersion::Fmi2 => "fmi2DoStep",
        FmiVersion::Fmi3 => "fmi3DoStep",
    }
}

#[test]
fn a_failing_step_stops_the_run_with_the_rows_so_far_and_a_precise_message() {
    for v in versions() {
        for status in [2u8, 3, 4] {
            let dir = test_dir(&format!("faults-{}-{status}", v.dir_name()));
            let fault = Fault {
                status,
                time: 0.5,
                max_step: 0.0,
            };
            let fmu = fault_fmu(&dir, v, "Faulty", fault);
            let (ok, err, csv) = run(&dir, &fmu, 0.1, &[]);
            let case = format!("{v:?}, {}", status_name(status));
            assert!(!ok, "{case}: the run should fail: {err}");
            for word in ["Faulty", fname(v), "t = 0.5 s", status_name(status)] {
                assert!(err.contains(word), "{case}: '{word}' missing from: {err}");
            }
            assert!(
                err.contains("injected fault"),
                "{case}: FMU's message missing: {err}"
            );
            // The rows up to the last completed step (t = 0.5) are in the file.
            let (h, rows) = read_csv(&csv);
            let time = common::column(&h, &rows, "time");
            assert_eq!(time.len(), 6, "{case}: rows {time:?}");
            assert!((time[5] - 0.5).abs() < 1e-12, "{case}: {time:?}");
            let y = common::column(&h, &rows, "Faulty.y");
            assert!(y.iter().all(|x| x.is_finite()), "{case}: {y:?}");
        }
    }
}

#[test]
fn error_control_retries_a_discarded_step_at_smaller_steps() {
    for v in versions() {
        let dir = test_dir(&format!("faults-ec-{}", v.dir_name()));
        // From t = 0.5 on, the FMU takes no step longer than 0.03 s: h = 0.1 is discarded,
        // h/4 = 0.025 is taken.
        let fault = Fault {
            status: 2,
            time: 0.5,
            max_step: 0.03,
        };
        let fmu = fault_fmu(&dir, v, "Faulty", fault);
        let (ok, err, csv) = run(&dir, &fmu, 0.1, &["--error-control", "1e-3"]);
        assert!(
            ok,
            "{v:?}: error control should get past the discarded steps: {err}"
        );
        let (h, rows) = read_csv(&csv);
        let time = common::column(&h, &rows, "time");
        assert!(
            (time.last().unwrap() - 1.0).abs() < 1e-12,
            "{v:?}: {time:?}"
        );
        // Without error control the same FMU stops the run at the first long step after 0.5.
        let (ok, err, _) = run(&dir, &fmu, 0.1, &[]);
        assert!(!ok && err.contains("Discard"), "{v:?}: {err}");
    }
}
