//! `ssd:Connectors`: `cosim pack` writes them from the FMUs (outputs and connected inputs, in
//! the FMU's order, with kind, type and unit, and the units in `ssd:Units`); `cosim run`
//! refuses an archive whose Connectors disagree with its FMUs, naming the component and the
//! Connector; errors name the archive and the component, never the folder an archive is
//! unpacked into. On the C test FMUs and on the project's FMUs and examples, FMI 2.0 and 3.0.

mod common;
use common::*;
use cosim::{Options, SystemDescription};
use model_description::FmiVersion;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

const LOOP: &[(&str, &str)] = &[("i.y", "g.u"), ("g.y", "i.u")];

fn member(ssp: &Path, name: &str) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut s = String::new();
    z.by_name(name).unwrap().read_to_string(&mut s).unwrap();
    s
}

/// Rewrites `SystemStructure.ssd` of an archive with `edit`, into `out`.
fn edited(ssp: &Path, out: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    edited_member(ssp, out, "SystemStructure.ssd", edit)
}

/// Rewrites one member of an archive with `edit`, into `out`.
fn edited_member(ssp: &Path, out: &Path, which: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let mut z = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..z.len() {
        let mut f = z.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        if name == which {
            bytes = edit(String::from_utf8(bytes).unwrap()).into_bytes();
        }
        w.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        w.write_all(&bytes).unwrap();
    }
    w.finish().unwrap();
    out.to_path_buf()
}

/// The Connector lines of one component in an SSD, as (name, kind, type element).
fn connector_lines(ssd: &str, comp: &str) -> Vec<String> {
    let at = ssd
        .find(&format!("<ssd:Component name=\"{comp}\""))
        .unwrap();
    let rest = &ssd[at..];
    let end = rest.find("</ssd:Component>").unwrap();
    rest[..end]
        .lines()
        .filter(|l| l.contains("<ssd:Connector "))
        .map(|l| l.trim().to_string())
        .collect()
}

fn packed_test_system(d: &Path, v: FmiVersion, components: &str) -> PathBuf {
    let fmu_dir = d.join("fmus");
    std::fs::create_dir_all(&fmu_dir).unwrap();
    build(
        &fmu_dir,
        &Spec::new(Model::Integrator, v, "Integ").units("N", "m"),
    );
    build(&fmu_dir, &Spec::new(Model::Gain, v, "Gain").units("m", "N"));
    let text = ssd(&[("i", components), ("g", "resources/Gain.fmu")], LOOP, "");
    let ssd_path = d.join("sys.ssd");
    std::fs::write(&ssd_path, text).unwrap();
    let out = d.join("sys.ssp");
    cosim::pack_ssp(&ssd_path, &fmu_dir, &out).unwrap();
    out
}

#[test]
fn pack_writes_outputs_and_connected_inputs_in_the_fmus_order() {
    for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let d = test_dir(&format!("conn-pack-{v:?}"));
        let ssp = packed_test_system(&d, v, "resources/Integ.fmu");
        let text = member(&ssp, "SystemStructure.ssd");
        // Integ: u (input, connected), y, pos, count, ymix (outputs); bin and nin are inputs
        // that nothing connects, k and x0 parameters: no Connector. The test FMUs define
        // their units without an SI base, so the Connectors leave the unit to the FMU.
        assert_eq!(
            connector_lines(&text, "i"),
            [
                r#"<ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>"#,
                r#"<ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>"#,
                r#"<ssd:Connector name="pos" kind="output"><ssc:Boolean/></ssd:Connector>"#,
                r#"<ssd:Connector name="count" kind="output"><ssc:Integer/></ssd:Connector>"#,
                r#"<ssd:Connector name="ymix" kind="output"><ssc:Real/></ssd:Connector>"#,
            ],
            "{text}"
        );
        assert!(!text.contains("<ssd:Units>"), "{text}");
        // The packed archive runs, and packing its own description again changes nothing.
        let desc = SystemDescription::load(&ssp, &[]).unwrap();
        assert_eq!(desc.components[0].connectors.len(), 5);
        let o = Options {
            stop_time: Some(0.5),
            step: 0.1,
            ..Options::default()
        };
        cosim::run_description(&desc, &o, &d.join("o.csv")).unwrap();
        let again = d.join("again.ssd");
        std::fs::write(&again, &text).unwrap();
        cosim::pack_ssp(&again, &d.join("fmus"), &d.join("again.ssp")).unwrap();
        assert_eq!(member(&d.join("again.ssp"), "SystemStructure.ssd"), text);
    }
}

#[test]
fn pack_replaces_connectors_that_disagree_with_the_fmu() {
    let d = test_dir("conn-replace");
    let ssp = packed_test_system(&d, FmiVersion::Fmi2, "resources/Integ.fmu");
    let wrong = member(&ssp, "SystemStructure.ssd").replace(
        r#"<ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>"#,
        r#"<ssd:Connector name="y" kind="input"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="gone" kind="output"><ssc:Real/></ssd:Connector>"#,
    );
    let p = d.join("wrong.ssd");
    std::fs::write(&p, wrong).unwrap();
    cosim::pack_ssp(&p, &d.join("fmus"), &d.join("fixed.ssp")).unwrap();
    assert_eq!(
        member(&d.join("fixed.ssp"), "SystemStructure.ssd"),
        member(&ssp, "SystemStructure.ssd")
    );
}

#[test]
fn pack_refuses_a_connection_to_a_variable_the_fmu_lacks() {
    let d = test_dir("conn-pack-missing");
    let fmu_dir = d.join("fmus");
    std::fs::create_dir_all(&fmu_dir).unwrap();
    build(
        &fmu_dir,
        &Spec::new(Model::Integrator, FmiVersion::Fmi2, "Integ"),
    );
    build(&fmu_dir, &Spec::new(Model::Gain, FmiVersion::Fmi2, "Gain"));
    let text = ssd(
        &[("i", "resources/Integ.fmu"), ("g", "resources/Gain.fmu")],
        &[("i.y", "g.v")],
        "",
    );
    std::fs::write(d.join("s.ssd"), text).unwrap();
    let e = cosim::pack_ssp(&d.join("s.ssd"), &fmu_dir, &d.join("s.ssp")).unwrap_err();
    assert!(
        e.to_string()
            .contains("Connection i.y -> g.v: component 'g' (Gain) has no variable 'v'"),
        "{e}"
    );
}

#[test]
fn run_refuses_connectors_that_disagree_with_the_fmu() {
    let d = test_dir("conn-refuse");
    let ssp = packed_test_system(&d, FmiVersion::Fmi3, "resources/Integ.fmu");
    let y = r#"<ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>"#;
    let cases = [
        (
            r#"<ssd:Connector name="yy" kind="output"><ssc:Real/></ssd:Connector>"#,
            "Component i/Connector yy: the component's FMU (Integ, resources/Integ.fmu) has no variable 'yy'",
        ),
        (
            r#"<ssd:Connector name="y" kind="input"><ssc:Real/></ssd:Connector>"#,
            "Component i/Connector y: kind 'input' disagrees with the FMU (Integ): the variable's causality is output",
        ),
        (
            r#"<ssd:Connector name="y" kind="output"><ssc:Boolean/></ssd:Connector>"#,
            "Component i/Connector y: type ssc:Boolean disagrees with the FMU (Integ): the variable is Float64 (ssc:Real)",
        ),
        (
            r#"<ssd:Connector name="y" kind="output"><ssc:Real unit="mm"/></ssd:Connector>"#,
            "Component i/Connector y: unit 'mm' disagrees with the FMU (Integ): the variable's unit is 'm'",
        ),
        (
            r#"<ssd:Connector name="k" kind="parameter"><ssc:Real/></ssd:Connector>
               <ssd:Connector name="k" kind="parameter"><ssc:Real/></ssd:Connector>"#,
            "Component i/Connector k: is declared twice",
        ),
    ];
    for (k, (line, want)) in cases.iter().enumerate() {
        let bad = edited(&ssp, &d.join(format!("bad{k}.ssp")), |t| {
            let at = t.find(y).unwrap(); // the first one: component i
            format!("{}{line}{}", &t[..at], &t[at + y.len()..])
        });
        let desc = SystemDescription::load(&bad, &[]).unwrap();
        let e = desc.load_fmus().err().expect("must be refused");
        let text = e.to_string();
        assert!(
            text.starts_with(&format!("{}/SystemStructure.ssd: ", bad.display())),
            "{text}"
        );
        assert!(text.contains(want), "{text}\nwanted: {want}");
    }
    // Without a type or a unit a Connector takes the FMU's: accepted.
    let bare = edited(&ssp, &d.join("bare.ssp"), |t| {
        t.replacen(y, r#"<ssd:Connector name="y" kind="output"/>"#, 1)
    });
    SystemDescription::load(&bare, &[])
        .unwrap()
        .load_fmus()
        .unwrap();
}

// ------------------------------------------------------------ the project's FMUs and examples

fn examples() -> Vec<PathBuf> {
    let dir = common::project::workspace().join("examples");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "ssd"))
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no examples/*.ssd");
    v
}

const MODELS: &[&str] = &[
    "StewartPlatform",
    "LadrcController",
    "PdController",
    "PassiveController",
    "SpacecraftDisturbance",
];

#[test]
fn committed_examples_carry_exactly_the_connectors_pack_writes() {
    common::project::ensure_fmus(MODELS);
    let t = common::project::target_dir();
    for ssd in examples() {
        let committed = std::fs::read_to_string(&ssd).unwrap();
        for v in ["fmi2", "fmi3"] {
            let out = test_dir(&format!("conn-ex-{v}")).join("x.ssp");
            cosim::pack_ssp(&ssd, &t.join("fmu").join(v), &out).unwrap();
            let packed = member(&out, "SystemStructure.ssd");
            assert!(
                packed == committed,
                "{}: its Connectors or Units differ from what `cosim pack` writes from the {v} \
                 FMUs (an FMU gained or lost a variable?); write the packed description back: \
                 target/release/cosim pack {0} --fmu-dir target/fmu/{v} -o /tmp/x.ssp && \
                 unzip -p /tmp/x.ssp SystemStructure.ssd > {0}",
                ssd.display()
            );
            for unit in ["\"m\"", "\"rad\"", "\"N\""] {
                assert!(
                    packed.contains(&format!("<ssc:Unit name={unit}>")),
                    "{}: unit {unit} is not defined in ssd:Units",
                    ssd.display()
                );
            }
        }
    }
}

/// Runs the `cosim` binary; returns (success, stderr).
fn cosim(args: &[&str]) -> (bool, String) {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_cosim"));
    let o = Command::new(exe).args(args).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn errors_name_the_archive_and_the_component_never_the_extraction_folder() {
    common::project::ensure_fmus(MODELS);
    let t = common::project::target_dir();
    let ws = common::project::workspace();
    let d = test_dir("conn-names");
    for v in ["fmi2", "fmi3"] {
        let ssp = d.join(format!("paper_ladrc_{v}.ssp"));
        cosim::pack_ssp(
            &ws.join("examples/paper_ladrc.ssd"),
            &t.join("fmu").join(v),
            &ssp,
        )
        .unwrap();
        let ssp_s = ssp.display().to_string();
        let out = d.join("o.csv").display().to_string();
        let base = [
            "run",
            &ssp_s,
            "--step",
            "1e-4",
            "--stop-time",
            "1e-3",
            "--quiet",
        ];
        // An FMU refusing its parameters during initialization.
        let mut args = base.to_vec();
        args.extend([
            "-o",
            &out,
            "--log",
            "quiet",
            "--param",
            "controller.omega_o=0",
        ]);
        let (ok, err) = cosim(&args);
        assert!(!ok, "omega_o = 0 must fail");
        let want = format!(
            "cosim: error: {ssp_s}/SystemStructure.ssd (Component controller, source \
             resources/LadrcController.fmu): "
        );
        assert!(err.contains(&want), "{err}\nwanted: {want}");
        assert!(err.contains("omega_o"), "{err}");
        // The temporary folders of the master (and tempfile's default names).
        for folder in ["cosim-ssp-", "cosim-fmu-", "/.tmp"] {
            assert!(
                !err.contains(folder),
                "{v}: the error shows {folder}: {err}"
            );
        }
        // A parameter set inside the archive that gives a parameter a value of another type.
        let bad = edited_member(
            &ssp,
            &d.join(format!("bad_{v}.ssp")),
            "resources/paper_ladrc_plant.ssv",
            |s| {
                let good = r#"<ssv:Parameter name="mass"><ssv:Real value="8.14"/></ssv:Parameter>"#;
                assert!(s.contains(good), "{s}");
                s.replace(
                    good,
                    r#"<ssv:Parameter name="mass"><ssv:Boolean value="true"/></ssv:Parameter>"#,
                )
            },
        );
        let bad_s = bad.display().to_string();
        let mut args = base.to_vec();
        args[1] = &bad_s;
        args.extend(["-o", &out]);
        let (ok, err) = cosim(&args);
        assert!(!ok, "a Boolean mass must fail");
        assert!(
            err.contains(&format!(
                "{bad_s}/resources/paper_ladrc_plant.ssv: Parameter mass"
            )),
            "{err}"
        );
        assert!(!err.contains("cosim-ssp-"), "{err}");
    }
}

#[test]
fn suppress_unit_conversion_passes_values_between_units() {
    let d = test_dir("conn-suppress");
    build(
        &d,
        &Spec::new(Model::Integrator, FmiVersion::Fmi2, "Integ").units("N", "m"),
    );
    build(
        &d,
        &Spec::new(Model::Gain, FmiVersion::Fmi2, "Gain").units("N", "N"),
    );
    let text = ssd(&[("i", "Integ.fmu"), ("g", "Gain.fmu")], LOOP, "");
    let p = d.join("s.ssd");
    std::fs::write(&p, &text).unwrap();
    let desc = SystemDescription::load(&p, &[]).unwrap();
    let e = cosim::System::new(&desc, desc.load_fmus().unwrap())
        .err()
        .expect("m -> N must be refused");
    assert!(e.to_string().contains("unit mismatch: 'm' -> 'N'"), "{e}");
    let raw = text.replace(
        r#"endElement="g" endConnector="u"/>"#,
        r#"endElement="g" endConnector="u" suppressUnitConversion="true"/>"#,
    );
    std::fs::write(&p, raw).unwrap();
    let desc = SystemDescription::load(&p, &[]).unwrap();
    assert!(desc.connections[0].suppress_unit_conversion);
    cosim::System::new(&desc, desc.load_fmus().unwrap()).unwrap();
}
