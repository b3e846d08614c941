//! FMUs this project did not build: an fmpy container FMU (fmpy.container_fmu) wrapping the
//! project's Oscillator, and an FMU made with the PyPI package pythonfmu.
//!
//! Needs the project's Python environment `.venv` (tools/setup.sh) with fmpy and pythonfmu.

mod common;
use common::project::*;
use common::{column, read_csv};
use cosim::{Options, SystemDescription};
use std::path::{Path, PathBuf};
use std::process::Command;

fn venv_python() -> PathBuf {
    let p = workspace().join(".venv/bin/python");
    assert!(
        p.is_file(),
        "{} is missing: run tools/setup.sh (it creates the Python environment with fmpy)",
        p.display()
    );
    p
}

fn python_has(module: &str) {
    let ok = Command::new(venv_python())
        .args(["-c", &format!("import {module}")])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    assert!(
        ok,
        "the Python module {module} is missing from .venv: install it (.venv/bin/python -m pip install {module}) or rerun tools/setup.sh"
    );
}

fn python_out(code: &str) -> String {
    let o = Command::new(venv_python())
        .args(["-c", code])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap().trim().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cosim-3p")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn run_quick(fmus: &[PathBuf], o: &Options, out: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let desc = SystemDescription::quick(fmus).unwrap_or_else(|e| panic!("{e}"));
    cosim::run_description(&desc, o, out).unwrap_or_else(|e| panic!("{e}"));
    read_csv(out)
}

#[test]
fn fmpy_container_fmu_runs_like_the_fmu_inside() {
    ensure_fmus(&["Oscillator"]);
    python_has("fmpy");
    let d = scratch("container");
    let osc = fmu_path("fmi3", "Oscillator");
    let cont = d.join("OscContainer.fmu");
    let st = Command::new(venv_python())
        .arg(fixture("make_container.py"))
        .arg(&osc)
        .arg(&cont)
        .status()
        .unwrap();
    assert!(st.success(), "make_container.py failed");
    let ok = cosim::info::check(&cont, None, cosim::LogLevel::Warnings).unwrap();
    assert!(ok.starts_with("OK"), "{ok}");
    let o = Options {
        stop_time: Some(1.0),
        step: 1e-3,
        output_interval: Some(1e-2),
        ..Options::default()
    };
    let (hc, rc) = run_quick(&[cont], &o, &d.join("c.csv"));
    let (ho, ro) = run_quick(&[osc], &o, &d.join("o.csv"));
    assert_eq!(
        column(&hc, &rc, "OscContainer.x"),
        column(&ho, &ro, "Oscillator.x")
    );
    assert_eq!(
        column(&hc, &rc, "OscContainer.v"),
        column(&ho, &ro, "Oscillator.v")
    );
}

#[test]
fn pythonfmu_fmu_runs_in_a_system() {
    ensure_fmus(&["Oscillator"]);
    python_has("pythonfmu");
    let d = scratch("pythonfmu");
    let st = Command::new(workspace().join(".venv/bin/pythonfmu"))
        .arg("build")
        .arg("-f")
        .arg(fixture("PyGain.py"))
        .arg("-d")
        .arg(&d)
        .status()
        .unwrap();
    assert!(st.success(), "pythonfmu build failed");
    let py = d.join("PyGain.fmu");
    // pythonfmu binaries take libpython from the host: cosim recognises the FMU and loads the
    // libpython of the project's environment itself (module cosim::python), no --preload.
    let env = cosim::python::find().expect("a Python with a shared libpython");
    let lib = python_out(
        "import sysconfig,os;print(os.path.join(sysconfig.get_config_var('LIBDIR'),sysconfig.get_config_var('LDLIBRARY')))",
    );
    assert_eq!(
        std::fs::canonicalize(&env.libpython).unwrap(),
        std::fs::canonicalize(&lib).unwrap()
    );
    if let Err(e) = cosim::Fmu::load(&py) {
        panic!("a pythonfmu FMU loads without --preload: {e}");
    }
    let osc = fmu_path("fmi2", "Oscillator");
    let text = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="py">
  <ssd:System name="py">
    <ssd:Elements>
      <ssd:Component name="osc" source="{}"/>
      <ssd:Component name="py" source="{}"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="osc" startConnector="x" endElement="py" endConnector="u"/>
      <ssd:Connection startElement="py" startConnector="y" endElement="osc" endConnector="F"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"#,
        osc.display(),
        py.display()
    );
    let ssd = d.join("py.ssd");
    std::fs::write(&ssd, text).unwrap();
    let h = 1e-3;
    let o = Options {
        stop_time: Some(0.5),
        step: h,
        params: vec![("py.k".into(), "-5".into())],
        record: vec!["osc.x".into(), "py.z".into(), "py.y".into()],
        ..Options::default()
    };
    let out = d.join("o.csv");
    cosim::run_file(&ssd, &[], &o, &out).unwrap_or_else(|e| panic!("{e}"));
    let (hd, rows) = read_csv(&out);
    let x = column(&hd, &rows, "osc.x");
    let z = column(&hd, &rows, "py.z");
    // z' = u = x, integrated by the Python FMU with the inputs of each step's start.
    let mut acc = 0.0;
    for n in 0..x.len() {
        assert!((z[n] - acc).abs() <= 1e-12, "n {n}: {} vs {acc}", z[n]);
        acc += h * x[n];
    }
    let y = column(&hd, &rows, "py.y");
    assert!(
        (y[10] - (-5.0 * x[9])).abs() < 1e-12,
        "y = k·u of the previous step"
    );
}
