//! Systems: broken descriptions give errors naming the file, the element and the problem;
//! Gauss–Seidel vs Jacobi, components at their own steps, CSV inputs, parameters, error
//! control, quick mode, SSP packing — on the C test FMUs, with FMI 2.0 and FMI 3.0.

mod common;
use common::*;
use cosim::{Algorithm, Options, SystemDescription};
use model_description::FmiVersion;
use std::path::{Path, PathBuf};

/// Writes `SystemStructure.ssd` into `d` and loads it.
fn load_ssd(d: &Path, text: &str) -> cosim::Result<SystemDescription> {
    let p = d.join("SystemStructure.ssd");
    std::fs::write(&p, text).unwrap();
    SystemDescription::load(&p, &[])
}

/// Loads and checks a system; returns the error text, if any.
fn check(d: &Path, text: &str) -> Result<cosim::System, cosim::Error> {
    let desc = load_ssd(d, text)?;
    let fmus = desc.load_fmus()?;
    cosim::System::new(&desc, fmus)
}

fn run(d: &Path, text: &str, opts: &Options) -> (Vec<String>, Vec<Vec<f64>>) {
    let desc = load_ssd(d, text).unwrap();
    let out = d.join("out.csv");
    cosim::run_description(&desc, opts, &out).unwrap_or_else(|e| panic!("{e}"));
    read_csv(&out)
}

fn opts(stop: f64, h: f64) -> Options {
    Options {
        stop_time: Some(stop),
        step: h,
        ..Options::default()
    }
}

/// Integrator `i` and gain `g`, or as asked.
fn fmus(d: &Path, v: FmiVersion) -> (PathBuf, PathBuf) {
    (
        build(d, &Spec::new(Model::Integrator, v, "Integ").units("N", "m")),
        build(d, &Spec::new(Model::Gain, v, "Gain").units("m", "N")),
    )
}

const LOOP: &[(&str, &str)] = &[("i.y", "g.u"), ("g.y", "i.u")];

#[test]
fn unknown_component() {
    let d = test_dir("unknown-comp");
    fmus(&d, FmiVersion::Fmi2);
    let e = check(
        &d,
        &ssd(
            &[("i", "Integ.fmu"), ("g", "Gain.fmu")],
            &[("i.y", "ctrl.u")],
            "",
        ),
    )
    .err()
    .expect("must fail");
    let s = e.to_string();
    assert!(
        s.contains("SystemStructure.ssd: Connection i.y -> ctrl.u: unknown component 'ctrl'"),
        "{s}"
    );
}

#[test]
fn unknown_connector() {
    let d = test_dir("unknown-conn");
    fmus(&d, FmiVersion::Fmi3);
    let e = check(
        &d,
        &ssd(
            &[("i", "Integ.fmu"), ("g", "Gain.fmu")],
            &[("i.payload_x", "g.u")],
            "",
        ),
    )
    .err()
    .expect("must fail");
    let s = e.to_string();
    assert!(
        s.contains("SystemStructure.ssd: Connection i.payload_x -> g.u: unknown connector"),
        "{s}"
    );
    assert!(s.contains("no variable 'payload_x'"), "{s}");
    // A connection to a connector the component does not declare is refused.
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], &[("i.y", "g.u")], "").replace(
        r#"source="Gain.fmu"/>"#,
        r#"source="Gain.fmu"><ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>"#,
    );
    let e = check(&d, &text).err().expect("must fail");
    assert!(
        e.to_string().contains(
            "Connection i.y -> g.u: unknown connector: component 'g' declares no connector 'u'"
        ),
        "{e}"
    );
}

#[test]
fn source_not_found() {
    let d = test_dir("nosource");
    let e = load_ssd(&d, &ssd(&[("i", "resources/Nothing.fmu")], &[], ""))
        .err()
        .expect("must fail");
    assert!(e.to_string().contains("Component i@source"), "{e}");
    assert!(e.problem.contains("not found"), "{e}");
}

#[test]
fn type_mismatch() {
    let d = test_dir("type");
    fmus(&d, FmiVersion::Fmi2);
    // pos is Boolean, u is Real.
    let e = check(
        &d,
        &ssd(
            &[("i", "Integ.fmu"), ("g", "Gain.fmu")],
            &[("i.pos", "g.u")],
            "",
        ),
    )
    .err()
    .expect("must fail");
    assert!(
        e.to_string().contains(
            "SystemStructure.ssd: Connection i.pos -> g.u: type mismatch: Boolean output -> Real input"
        ),
        "{e}"
    );
}

#[test]
fn unit_mismatch() {
    let d = test_dir("unit");
    build(
        &d,
        &Spec::new(Model::Integrator, FmiVersion::Fmi2, "Integ").units("N", "m"),
    );
    build(
        &d,
        &Spec::new(Model::Gain, FmiVersion::Fmi2, "Gain").units("mm", "N"),
    );
    let e = check(&d, &ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, ""))
        .err()
        .expect("must fail");
    assert!(
        e.to_string()
            .contains("SystemStructure.ssd: Connection i.y -> g.u: unit mismatch: 'm' -> 'mm'"),
        "{e}"
    );
}

#[test]
fn input_connected_twice() {
    let d = test_dir("twice");
    fmus(&d, FmiVersion::Fmi2);
    let e = check(
        &d,
        &ssd(
            &[("i", "Integ.fmu"), ("g", "Gain.fmu"), ("j", "Integ.fmu")],
            &[("i.y", "g.u"), ("j.y", "g.u")],
            "",
        ),
    )
    .err()
    .expect("must fail");
    assert!(
        e.to_string().contains(
            "Connection j.y -> g.u: input g.u is connected twice (also by Connection i.y -> g.u)"
        ),
        "{e}"
    );
}

#[test]
fn wrong_direction() {
    let d = test_dir("direction");
    fmus(&d, FmiVersion::Fmi2);
    let e = check(
        &d,
        &ssd(
            &[("i", "Integ.fmu"), ("g", "Gain.fmu")],
            &[("g.u", "i.u")],
            "",
        ),
    )
    .err()
    .expect("must fail");
    assert!(
        e.to_string()
            .contains("start connector g.u is not an output"),
        "{e}"
    );
}

#[test]
fn algebraic_loop_is_reported_with_its_cycle() {
    for v in both_versions() {
        let d = test_dir(&format!("loop-{}", v.dir_name()));
        build(&d, &Spec::new(Model::Gain, v, "Gain"));
        let text = ssd(
            &[("a", "Gain.fmu"), ("b", "Gain.fmu"), ("i", "Gain.fmu")],
            &[("a.y", "b.u"), ("b.y", "a.u")],
            "",
        );
        let sys = check(&d, &text).unwrap();
        let Err(e) = sys.gauss_seidel() else {
            panic!("must fail")
        };
        let s = e.to_string();
        assert!(s.contains("SystemStructure.ssd: algebraic loop"), "{s}");
        assert!(
            s.contains("components a, b") || s.contains("components b, a"),
            "{s}"
        );
        assert!(s.contains("a.y -> b.u") && s.contains("b.y -> a.u"), "{s}");
        // Running it with Gauss–Seidel lags one connection of the loop; Jacobi runs.
        let desc = load_ssd(&d, &text).unwrap();
        let out = d.join("o.csv");
        cosim::run_description(&desc, &opts(0.1, 0.01), &out).unwrap();
        let mut o = opts(0.1, 0.01);
        o.algorithm = Algorithm::Jacobi;
        cosim::run_description(&desc, &o, &out).unwrap();
    }
}

#[test]
fn undeclared_dependencies_mean_feedthrough() {
    let d = test_dir("undeclared");
    let mut s = Spec::new(Model::Integrator, FmiVersion::Fmi2, "Integ");
    s.undeclared_deps = true;
    build(&d, &s);
    build(&d, &Spec::new(Model::Gain, FmiVersion::Fmi2, "Gain"));
    let sys = check(&d, &ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "")).unwrap();
    let Err(e) = sys.gauss_seidel() else {
        panic!("a loop when i.y may depend on i.u")
    };
    assert!(e.to_string().contains("algebraic loop"), "{e}");
}

/// dx/dt = k_g·x with x(0) = 1: Gauss–Seidel gives x_{n+1} = (1 + h·k) x_n; Jacobi uses the
/// gain output from before its input was updated: x_{n+1} = x_n + h·k·x_{n−1} (x_{−1} = x_0).
#[test]
fn gauss_seidel_and_jacobi_differ_as_specified() {
    for v in both_versions() {
        let d = test_dir(&format!("gsj-{}", v.dir_name()));
        fmus(&d, v);
        let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "");
        let h = 0.1;
        let k = -2.0;
        let mut o = opts(1.0, h);
        o.params = vec![("i.x0".into(), "1".into()), ("g.k".into(), format!("{k}"))];
        o.record = vec!["i.y".into(), "g.y".into()];
        let (hd, rows) = run(&d, &text, &o);
        let gs = column(&hd, &rows, "i.y");
        let mut x = 1.0;
        for (n, got) in gs.iter().enumerate() {
            assert!((got - x).abs() <= 1e-15, "GS step {n}: {got} vs {x}");
            x *= 1.0 + h * k;
        }
        // g.y at t_n is k·x_n (set in the same point).
        let gy = column(&hd, &rows, "g.y");
        assert!((gy[3] - k * gs[3]).abs() < 1e-15);

        o.algorithm = Algorithm::Jacobi;
        let (hd, rows) = run(&d, &text, &o);
        let ja = column(&hd, &rows, "i.y");
        let (mut prev, mut x) = (1.0, 1.0);
        for (n, got) in ja.iter().enumerate() {
            assert!((got - x).abs() <= 1e-15, "Jacobi step {n}: {got} vs {x}");
            let next = x + h * k * prev;
            prev = x;
            x = next;
        }
        assert!((gs[5] - ja[5]).abs() > 1e-3, "the two must differ");
        assert_eq!(rows.len(), 11);
        assert!((rows[10][0] - 1.0).abs() < 1e-15);
    }
}

#[test]
fn fmi2_and_fmi3_builds_agree_exactly() {
    let mut results = Vec::new();
    for v in both_versions() {
        let d = test_dir(&format!("agree-{}", v.dir_name()));
        fmus(&d, v);
        let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "");
        let mut o = opts(2.0, 0.01);
        o.params = vec![("i.x0".into(), "0.5".into()), ("g.k".into(), "-3".into())];
        let (h, rows) = run(&d, &text, &o);
        results.push((h, rows));
    }
    assert_eq!(results[0].0, results[1].0);
    assert_eq!(results[0].1, results[1].1);
    // Default recording: all outputs of all components, Integer and Boolean included.
    assert!(results[0].0.contains(&"i.count".to_string()));
    assert!(results[0].0.contains(&"g.pos".to_string()));
}

/// The integrator at 2h: it sees its input only at its own points, its output is held.
#[test]
fn component_at_its_own_step() {
    let d = test_dir("multirate");
    fmus(&d, FmiVersion::Fmi2);
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "");
    let h = 0.1;
    let mut o = opts(1.0, h);
    o.params = vec![("i.x0".into(), "1".into()), ("g.k".into(), "-1".into())];
    o.record = vec!["i.y".into(), "i.count".into(), "g.count".into()];
    o.component_steps = vec![("i".into(), 0.2)];
    let (hd, rows) = run(&d, &text, &o);
    let y = column(&hd, &rows, "i.y");
    let mut x: f64 = 1.0;
    for (n, yn) in y.iter().enumerate().take(11) {
        if n % 2 == 0 && n > 0 {
            x *= 1.0 - 0.2;
        }
        assert!((yn - x).abs() < 1e-15, "n {n}: {yn} vs {x}");
    }
    assert_eq!(column(&hd, &rows, "i.count")[10], 5.0);
    assert_eq!(column(&hd, &rows, "g.count")[10], 10.0);
    // The SSD annotation does the same.
    let text2 = text.replace(
        r#"source="Integ.fmu"/>"#,
        r#"source="Integ.fmu"><ssd:Annotations><ssc:Annotation type="cosim"><CommunicationStep value="0.2"/></ssc:Annotation></ssd:Annotations></ssd:Component>"#,
    );
    o.component_steps.clear();
    let (_, rows2) = run(&d, &text2, &o);
    assert_eq!(rows, rows2);
    // Not a multiple: an error.
    o.component_steps = vec![("i".into(), 0.15)];
    let desc = load_ssd(&d, &text).unwrap();
    let e = cosim::run_description(&desc, &o, &d.join("x.csv")).unwrap_err();
    assert!(e.problem.contains("not a multiple"), "{e}");
}

#[test]
fn csv_inputs_interpolate_or_hold() {
    for v in both_versions() {
        let d = test_dir(&format!("csv-{}", v.dir_name()));
        let g = build(&d, &Spec::new(Model::Gain, v, "Gain"));
        let csv = d.join("in.csv");
        std::fs::write(
            &csv,
            "time,Gain.u,Gain.bin,Gain.nin\n0,0,false,1\n0.5,10,true,2\n0.5,20,true,3\n1,0,false,4\n",
        )
        .unwrap();
        let desc = SystemDescription::quick(&[g]).unwrap();
        let mut o = opts(1.0, 0.125);
        o.input = Some(csv.clone());
        o.params = vec![("Gain.k".into(), "2".into())];
        o.record = vec!["Gain.y".into(), "Gain.ymix".into()];
        let out = d.join("out.csv");
        cosim::run_description(&desc, &o, &out).unwrap();
        let (h, rows) = read_csv(&out);
        let y = column(&h, &rows, "Gain.y");
        let expect = [0.0, 5.0, 10.0, 15.0, 40.0, 30.0, 20.0, 10.0, 0.0];
        for (a, b) in y.iter().zip(expect) {
            assert!((a - b).abs() < 1e-12, "{y:?}");
        }
        let mix = column(&h, &rows, "Gain.ymix");
        assert_eq!(mix, [1.0, 1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 4.0, 4.0]);
        o.input_hold = true;
        cosim::run_description(&desc, &o, &out).unwrap();
        let (h, rows) = read_csv(&out);
        let y = column(&h, &rows, "Gain.y");
        assert_eq!(y, [0.0, 0.0, 0.0, 0.0, 40.0, 40.0, 40.0, 40.0, 0.0]);
    }
}

#[test]
fn csv_input_cannot_feed_a_connected_input() {
    let d = test_dir("csv-connected");
    fmus(&d, FmiVersion::Fmi2);
    let csv = d.join("in.csv");
    std::fs::write(&csv, "time,g.u\n0,1\n").unwrap();
    let desc = load_ssd(&d, &ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "")).unwrap();
    let mut o = opts(1.0, 0.1);
    o.input = Some(csv);
    let e = cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap_err();
    assert!(e.to_string().contains("column g.u"), "{e}");
    assert!(e.problem.contains("is connected"), "{e}");
}

#[test]
fn parameter_sets_and_overrides() {
    let d = test_dir("ssv");
    fmus(&d, FmiVersion::Fmi3);
    std::fs::write(
        d.join("p.ssv"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p">
  <ssv:Parameters>
    <ssv:Parameter name="k"><ssv:Real value="-1"/></ssv:Parameter>
    <ssv:Parameter name="x0"><ssv:Real value="4"/></ssv:Parameter>
    <ssv:Parameter name="not_here"><ssv:Real value="4"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#,
    )
    .unwrap();
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "").replace(
        r#"source="Integ.fmu"/>"#,
        r#"source="Integ.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="resources/p.ssv"/></ssd:ParameterBindings></ssd:Component>"#,
    );
    let mut o = opts(0.1, 0.1);
    o.record = vec!["i.y".into(), "i.k".into()];
    let (h, rows) = run(&d, &text, &o);
    assert_eq!(column(&h, &rows, "i.y")[0], 4.0);
    assert_eq!(column(&h, &rows, "i.k")[0], -1.0);
    // --param wins over the SSV.
    o.params = vec![("i.x0".into(), "5".into())];
    let (h, rows) = run(&d, &text, &o);
    assert_eq!(column(&h, &rows, "i.y")[0], 5.0);
    // A system-level binding must name existing variables; a wrong type is an error.
    let bad = ssd(
        &[("i", "Integ.fmu"), ("g", "Gain.fmu")],
        LOOP,
        r#"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="x"><ssv:Parameters><ssv:Parameter name="i.k"><ssv:Boolean value="true"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#,
    );
    let e = check(&d, &bad).err().expect("must fail");
    assert!(e.to_string().contains("type mismatch"), "{e}");
    // Bad --param.
    let desc = load_ssd(&d, &text).unwrap();
    o.params = vec![("i.y".into(), "5".into())];
    let e = cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap_err();
    assert!(e.to_string().contains("--param i.y=5"), "{e}");
    o.params = vec![("q.k".into(), "5".into())];
    let e = cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap_err();
    assert!(e.problem.contains("unknown component 'q'"), "{e}");
}

/// Step doubling: the error-controlled run is much closer to exp(k·t) than the fixed-step run.
#[test]
fn error_control_reduces_the_coupling_error() {
    let d = test_dir("ec");
    fmus(&d, FmiVersion::Fmi2);
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "");
    let mut o = opts(1.0, 0.1);
    o.params = vec![("i.x0".into(), "1".into()), ("g.k".into(), "-1".into())];
    o.record = vec!["i.y".into()];
    let (h, rows) = run(&d, &text, &o);
    let fixed = (column(&h, &rows, "i.y")[10] - (-1.0f64).exp()).abs();
    o.error_control = Some(1e-6);
    let desc = load_ssd(&d, &text).unwrap();
    let out = d.join("ec.csv");
    let sum = cosim::run_description(&desc, &o, &out).unwrap();
    assert!(sum.rejected > 0, "{sum:?}");
    let (h, rows) = read_csv(&out);
    assert_eq!(rows.len(), 11, "rows at the output points only");
    let ec = (column(&h, &rows, "i.y")[10] - (-1.0f64).exp()).abs();
    assert!(ec < fixed / 20.0, "error control {ec} vs fixed {fixed}");
    // FMUs without state handling are refused.
    let mut s = Spec::new(Model::Gain, FmiVersion::Fmi2, "Gain");
    s.can_state = false;
    build(&d, &s);
    let desc = load_ssd(&d, &text).unwrap();
    let e = cosim::run_description(&desc, &o, &out).unwrap_err();
    assert!(
        e.problem.contains("canGetAndSetFMUstate") && e.problem.contains("g ("),
        "{e}"
    );
}

#[test]
fn quick_mode_connects_by_names() {
    for v in both_versions() {
        let d = test_dir(&format!("quick-{}", v.dir_name()));
        let i = build(
            &d,
            &Spec::new(Model::Integrator, v, "Integ")
                .rename("y", "x")
                .rename("u", "f"),
        );
        let g = build(
            &d,
            &Spec::new(Model::Gain, v, "Gain")
                .rename("u", "x")
                .rename("y", "f"),
        );
        let desc = SystemDescription::quick(&[i, g]).unwrap();
        assert_eq!(desc.connections.len(), 2);
        let mut o = opts(1.0, 0.1);
        o.params = vec![
            ("Integ.x0".into(), "1".into()),
            ("Gain.k".into(), "-2".into()),
        ];
        o.record = vec!["Integ.x".into()];
        let out = d.join("o.csv");
        cosim::run_description(&desc, &o, &out).unwrap();
        let (h, rows) = read_csv(&out);
        let x = column(&h, &rows, "Integ.x");
        assert!((x[10] - 0.8f64.powi(10)).abs() < 1e-14, "{x:?}");
    }
}

#[test]
fn stop_time_must_be_a_whole_number_of_steps() {
    let d = test_dir("stop");
    fmus(&d, FmiVersion::Fmi2);
    let desc = load_ssd(&d, &ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "")).unwrap();
    let e = cosim::run_description(&desc, &opts(1.05, 0.1), &d.join("o.csv")).unwrap_err();
    assert!(e.problem.contains("whole number of steps"), "{e}");
    let mut o = opts(1.0, 0.1);
    o.output_interval = Some(0.25);
    let e = cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap_err();
    assert!(e.to_string().contains("--output-interval"), "{e}");
    o.output_interval = Some(0.5);
    cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap();
    let (_, rows) = read_csv(&d.join("o.csv"));
    assert_eq!(rows.len(), 3);
}

#[test]
fn ssp_pack_is_deterministic_and_runs() {
    let d = test_dir("pack");
    let fmu_dir = d.join("fmus");
    std::fs::create_dir_all(&fmu_dir).unwrap();
    fmus(&fmu_dir, FmiVersion::Fmi2);
    let ex = d.join("examples");
    std::fs::create_dir_all(&ex).unwrap();
    std::fs::write(
        ex.join("p.ssv"),
        r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="x0"><ssv:Real value="2"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#,
    )
    .unwrap();
    let text = ssd(
        &[("i", "resources/Integ.fmu"), ("g", "resources/Gain.fmu")],
        LOOP,
        "",
    )
    .replace(
        r#"source="resources/Integ.fmu"/>"#,
        r#"source="resources/Integ.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="resources/p.ssv"/></ssd:ParameterBindings></ssd:Component>"#,
    );
    let ssd_path = ex.join("sys.ssd");
    std::fs::write(&ssd_path, &text).unwrap();
    let a = d.join("a/sys.ssp");
    let b = d.join("b/sys.ssp");
    cosim::pack_ssp(&ssd_path, &fmu_dir, &a).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100));
    cosim::pack_ssp(&ssd_path, &fmu_dir, &b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let z = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
    let names: Vec<String> = z.file_names().map(|n| n.unwrap().into_owned()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    for n in [
        "SystemStructure.ssd",
        "resources/Integ.fmu",
        "resources/p.ssv",
    ] {
        assert!(names.iter().any(|x| x == n), "{names:?}");
    }
    // Runs from the archive and from the bare .ssd (with --resources).
    let mut o = opts(0.5, 0.1);
    o.record = vec!["i.y".into()];
    cosim::run_file(&a, &[], &o, &d.join("o1.csv")).unwrap();
    cosim::run_file(
        &ssd_path,
        std::slice::from_ref(&fmu_dir),
        &o,
        &d.join("o2.csv"),
    )
    .unwrap();
    let r1 = read_csv(&d.join("o1.csv"));
    let r2 = read_csv(&d.join("o2.csv"));
    assert_eq!(r1, r2);
    assert_eq!(r1.1[0][1], 2.0);
    // An error inside an .ssp names the archive's SystemStructure.ssd.
    let e = cosim::run_file(
        &a,
        &[],
        &Options {
            record: vec!["i.nope".into()],
            ..o.clone()
        },
        &d.join("o3.csv"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no variable 'nope'"), "{e}");
}

#[test]
fn other_namespace_prefixes_work() {
    let d = test_dir("prefixes");
    fmus(&d, FmiVersion::Fmi2);
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "")
        .replace("ssd:", "s:")
        .replace("xmlns:ssd=", "xmlns:s=");
    let sys = check(&d, &text).unwrap();
    assert!(sys.gauss_seidel().is_ok());
}

#[test]
fn broken_fmu_inside_an_ssp_is_named_by_its_source() {
    use std::io::Write;
    let d = tempfile::tempdir().unwrap();
    // An FMU whose modelDescription.xml is not XML, packed into an .ssp.
    let mut fmu = Vec::new();
    {
        let mut z = zip::ZipWriter::new(std::io::Cursor::new(&mut fmu));
        z.start_file(
            "modelDescription.xml",
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        z.write_all(b"<fmiModelDescription fmiVersion=\"2.0\"")
            .unwrap();
        z.finish().unwrap();
    }
    let ssd = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="b">
  <ssd:System name="b"><ssd:Elements><ssd:Component name="plant" source="resources/Broken.fmu"/></ssd:Elements></ssd:System>
</ssd:SystemStructureDescription>"#;
    let ssp = d.path().join("broken.ssp");
    {
        let mut z = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
        let o = zip::write::SimpleFileOptions::default();
        z.start_file("SystemStructure.ssd", o).unwrap();
        z.write_all(ssd.as_bytes()).unwrap();
        z.start_file("resources/Broken.fmu", o).unwrap();
        z.write_all(&fmu).unwrap();
        z.finish().unwrap();
    }
    let desc = SystemDescription::load(&ssp, &[]).unwrap();
    let Err(e) = desc.load_fmus() else {
        panic!("a broken FMU loaded")
    };
    let text = e.to_string();
    assert!(text.contains("broken.ssp"), "{text}");
    assert!(
        text.contains("Component plant, source resources/Broken.fmu"),
        "{text}"
    );
    assert!(text.contains("modelDescription.xml"), "{text}");
}
