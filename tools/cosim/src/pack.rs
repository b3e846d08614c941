//! The deterministic `.ssp` packer: `cosim pack`.
//!
//! The archive's `SystemStructure.ssd` is the `.ssd` as written, except that every component's
//! `ssd:Connectors` are written from its FMU's own model description
//! ([`crate::connectors::from_model`]: every output, every connected input, with kind, type
//! and unit, in the FMU's order) and the units they use are defined in `ssd:Units` (from the
//! FMUs' UnitDefinitions), as SSP 1.0 requires of `ssc:Real@unit`. Connectors already in the
//! `.ssd` are replaced, so an archive always carries what its FMUs declare. Comments, layout
//! and everything else are kept byte for byte.

use crate::connectors::{self, ConnectorSpec};
use crate::error::{Error, Result};
use crate::ssp::SystemDescription;
use crate::xml::{self, Element};
use model_description::{BaseUnit, FmiVersion, ModelDescription};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";

/// Writes a deterministic `.ssp`: `SystemStructure.ssd` (the `.ssd` with the Connectors and
/// Units of its FMUs, see the module documentation), every component source taken by file name
/// from `fmu_dir` and stored under its `source` path, every `.ssv` stored under its `source`
/// path; entries sorted by name, timestamps fixed at 1980-01-01, permissions 0644, deflate.
pub fn pack_ssp(ssd: &Path, fmu_dir: &Path, out: &Path) -> Result<()> {
    pack_ssp_from(ssd, &[fmu_dir.to_path_buf()], &[], out)
}

/// As [`pack_ssp`], each FMU taken from the first of `fmu_dirs` that holds it, each `.ssv`
/// looked up as `cosim run` does: by its path from the `.ssd`'s folder, by file name there,
/// then by file name in each of `resources`.
pub fn pack_ssp_from(
    ssd: &Path,
    fmu_dirs: &[PathBuf],
    resources: &[PathBuf],
    out: &Path,
) -> Result<()> {
    let shown = ssd.display().to_string();
    let text = std::fs::read_to_string(ssd)
        .map_err(|e| Error::new(&shown, "", format!("cannot read: {e}")))?;
    let base = match ssd.parent() {
        Some(b) if !b.as_os_str().is_empty() => b,
        _ => Path::new("."),
    };
    let d = SystemDescription::parse_for_packing(&shown, &text, base, resources)?;
    let clean = |s: &str| s.strip_prefix("./").unwrap_or(s).to_string();
    let mut entries: Vec<(String, Vec<u8>)> = Vec::new();
    let mut models = Vec::new();
    for c in &d.components {
        let fname = Path::new(&c.source).file_name().unwrap_or_default();
        let Some(p) = fmu_dirs.iter().map(|d| d.join(fname)).find(|p| p.is_file()) else {
            let looked: Vec<String> = fmu_dirs.iter().map(|d| d.display().to_string()).collect();
            return Err(Error::new(
                &shown,
                format!("Component {}@source", c.name),
                format!(
                    "{} not found (looked in {}; build the project's FMUs first: \
                     cargo run --release -p fmu-bundle)",
                    Path::new(fname).display(),
                    looked.join(", ")
                ),
            ));
        };
        let bytes = std::fs::read(&p).map_err(|e| {
            Error::new(
                &shown,
                format!("Component {}@source", c.name),
                format!("cannot read {}: {e}", p.display()),
            )
        })?;
        models.push(read_model_description(&p, &bytes)?);
        let name = clean(&c.source);
        if !entries.iter().any(|(n, _)| *n == name) {
            entries.push((name, bytes));
        }
    }
    let packed = with_connectors(&shown, &text, &d, &models)?;
    // What is written must read back.
    SystemDescription::parse_for_packing(&shown, &packed, base, resources)?;
    entries.push(("SystemStructure.ssd".into(), packed.into_bytes()));
    for (src, p) in &d.parameter_sources {
        let bytes = std::fs::read(p)
            .map_err(|e| Error::new(p.display().to_string(), "", format!("cannot read: {e}")))?;
        let name = clean(src);
        if !entries.iter().any(|(n, _)| *n == name) {
            entries.push((name, bytes));
        }
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(|e| {
            Error::new(
                parent.display().to_string(),
                "",
                format!("cannot create: {e}"),
            )
        })?;
    }
    write_zip(out, &entries)
}

/// The model description inside an FMU's bytes (no binary is loaded: packing needs none).
fn read_model_description(p: &Path, bytes: &[u8]) -> Result<ModelDescription> {
    let shown = p.display().to_string();
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| Error::new(&shown, "", format!("not a zip archive: {e}")))?;
    let mut xml = String::new();
    z.by_name("modelDescription.xml")
        .map_err(|_| Error::new(&shown, "modelDescription.xml", "missing from the archive"))?
        .read_to_string(&mut xml)
        .map_err(|e| Error::new(&shown, "modelDescription.xml", format!("cannot read: {e}")))?;
    ModelDescription::from_xml(&xml).map_err(|e| {
        Error::new(
            &shown,
            format!("modelDescription.xml: {}", e.element),
            e.problem,
        )
    })
}

/// The SSD text with each component's Connectors written from its model description (one per
/// component, in order) and the units they use defined in `ssd:Units`.
pub fn with_connectors(
    file: &str,
    text: &str,
    d: &SystemDescription,
    models: &[ModelDescription],
) -> Result<String> {
    let root = xml::parse(text).map_err(|m| Error::new(file, "", m))?;
    let p = Prefixes::of(&root);
    let elements: Vec<&Element> = root
        .child("System")
        .and_then(|s| s.child("Elements"))
        .map(|e| e.children_named("Component").collect())
        .unwrap_or_default();
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    let mut units: BTreeMap<String, (BaseUnit, String)> = BTreeMap::new();
    for (c, md) in d.components.iter().zip(models) {
        check_connections(file, d, &c.name, md)?;
        let connected = |v: &str| {
            d.connections.iter().any(|k| {
                (k.start_element.as_deref() == Some(&c.name) && k.start_connector == v)
                    || (k.end_element.as_deref() == Some(&c.name) && k.end_connector == v)
            })
        };
        let specs = connectors::from_model(md, &connected);
        for u in specs.iter().filter_map(|s| s.unit.as_ref()) {
            if let Some(b) = connectors::unit_definition(md, u) {
                let owner = format!("component {} ({})", c.name, md.model_name);
                add_unit(file, &mut units, u, b, &owner)?;
            }
        }
        let Some(e) = elements.iter().find(|e| e.attr("name") == Some(&c.name)) else {
            continue;
        };
        edits.extend(connectors_edit(text, e, &p, &specs));
    }
    if let Some(e) = units_edit(file, text, &root, &p, &mut units)? {
        edits.push(e);
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_string();
    for (a, b, s) in edits {
        out.replace_range(a..b, &s);
    }
    Ok(out)
}

/// Every connection end on this component names a variable of its FMU.
fn check_connections(
    file: &str,
    d: &SystemDescription,
    comp: &str,
    md: &ModelDescription,
) -> Result<()> {
    for k in &d.connections {
        for (e, v) in [
            (&k.start_element, &k.start_connector),
            (&k.end_element, &k.end_connector),
        ] {
            if e.as_deref() == Some(comp) && !md.variables.iter().any(|x| &x.name == v) {
                return Err(Error::new(
                    file,
                    k.label(),
                    format!(
                        "component '{comp}' ({}) has no variable '{v}'",
                        md.model_name
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The prefixes the document uses: `ssd:` from the root's own name, `ssc:` from its
/// declarations (declared on the written elements when the document lacks it).
struct Prefixes {
    ssd: String,
    ssc: String,
    ssc_decl: String,
}

impl Prefixes {
    fn of(root: &Element) -> Prefixes {
        let ssd = match root.qname.split_once(':') {
            Some((p, _)) => format!("{p}:"),
            None => String::new(),
        };
        match root.prefix_of(SSC_NS) {
            Some("") => Prefixes {
                ssd,
                ssc: String::new(),
                ssc_decl: String::new(),
            },
            Some(pre) => Prefixes {
                ssd,
                ssc: format!("{pre}:"),
                ssc_decl: String::new(),
            },
            None => Prefixes {
                ssd,
                ssc: "ssc:".into(),
                ssc_decl: format!(" xmlns:ssc=\"{SSC_NS}\""),
            },
        }
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The whitespace that indents the line up to `at` (empty if other text precedes it).
fn indent_of(text: &str, at: usize) -> &str {
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let ind = &text[start..at];
    if ind.chars().all(|c| c == ' ' || c == '\t') {
        ind
    } else {
        ""
    }
}

fn connectors_xml(p: &Prefixes, ind: &str, specs: &[ConnectorSpec]) -> String {
    let (d, c) = (&p.ssd, &p.ssc);
    let mut s = format!("<{d}Connectors{}>\n", p.ssc_decl);
    for k in specs {
        let unit = k
            .unit
            .as_ref()
            .map(|u| format!(" unit=\"{}\"", escape(u)))
            .unwrap_or_default();
        s.push_str(&format!(
            "{ind}  <{d}Connector name=\"{}\" kind=\"{}\"><{c}{}{unit}/></{d}Connector>\n",
            escape(&k.name),
            k.kind,
            k.type_name
        ));
    }
    s.push_str(&format!("{ind}</{d}Connectors>"));
    s
}

/// Replaces the component's Connectors, or inserts them as its first child (an FMU without
/// Connectors gets no `ssd:Connectors`: SSP wants at least one Connector in it).
fn connectors_edit(
    text: &str,
    e: &Element,
    p: &Prefixes,
    specs: &[ConnectorSpec],
) -> Option<(usize, usize, String)> {
    let existing = e.child("Connectors");
    if specs.is_empty() {
        return existing.map(|k| (k.start, k.end, String::new()));
    }
    if let Some(k) = existing {
        return Some((
            k.start,
            k.end,
            connectors_xml(p, indent_of(text, k.start), specs),
        ));
    }
    let ind = indent_of(text, e.start);
    let inner = format!("{ind}  ");
    let xml = connectors_xml(p, &inner, specs);
    if e.is_empty() {
        // `<ssd:Component …/>` becomes `<ssd:Component …>…</ssd:Component>`.
        let close = format!(">\n{inner}{xml}\n{ind}</{}>", e.qname);
        Some((e.end - 2, e.end, close))
    } else {
        Some((e.open_end, e.open_end, format!("\n{inner}{xml}")))
    }
}

fn add_unit(
    file: &str,
    units: &mut BTreeMap<String, (BaseUnit, String)>,
    name: &str,
    b: &BaseUnit,
    owner: &str,
) -> Result<()> {
    match units.get(name) {
        Some((old, by)) if old != b => Err(Error::new(
            file,
            format!("Units/Unit {name}"),
            format!(
                "defined as {} by {by} but as {} by {owner}",
                base_unit_attrs(old),
                base_unit_attrs(b)
            ),
        )),
        Some(_) => Ok(()),
        None => {
            units.insert(name.to_string(), (b.clone(), owner.to_string()));
            Ok(())
        }
    }
}

fn base_unit_attrs(b: &BaseUnit) -> String {
    let mut s = String::new();
    for (k, v) in [
        ("kg", b.kg),
        ("m", b.m),
        ("s", b.s),
        ("A", b.a),
        ("K", b.k),
        ("mol", b.mol),
        ("cd", b.cd),
        ("rad", b.rad),
    ] {
        if v != 0 {
            s.push_str(&format!(" {k}=\"{v}\""));
        }
    }
    if b.factor != 1.0 {
        s.push_str(&format!(
            " factor=\"{}\"",
            model_description::format_f64(b.factor)
        ));
    }
    if b.offset != 0.0 {
        s.push_str(&format!(
            " offset=\"{}\"",
            model_description::format_f64(b.offset)
        ));
    }
    s
}

/// A `ssc:Unit` of the SSD's own `ssd:Units`.
fn read_unit(file: &str, u: &Element) -> Result<(String, BaseUnit)> {
    let name = u
        .attr("name")
        .ok_or_else(|| Error::new(file, "Units/Unit", "attribute name is missing"))?;
    let el = format!("Units/Unit {name}/BaseUnit");
    let b = u.child("BaseUnit");
    let int = |k: &str| -> Result<i32> {
        match b.and_then(|b| b.attr(k)) {
            None => Ok(0),
            Some(v) => v
                .trim()
                .parse()
                .map_err(|_| Error::new(file, &el, format!("{k}='{v}' is not an integer"))),
        }
    };
    let real = |k: &str, default: f64| -> Result<f64> {
        match b.and_then(|b| b.attr(k)) {
            None => Ok(default),
            Some(v) => model_description::parse_f64(v)
                .ok_or_else(|| Error::new(file, &el, format!("{k}='{v}' is not a number"))),
        }
    };
    Ok((
        name.to_string(),
        BaseUnit {
            kg: int("kg")?,
            m: int("m")?,
            s: int("s")?,
            a: int("A")?,
            k: int("K")?,
            mol: int("mol")?,
            cd: int("cd")?,
            rad: int("rad")?,
            factor: real("factor", 1.0)?,
            offset: real("offset", 0.0)?,
        },
    ))
}

/// Writes `ssd:Units` with the FMUs' units and those the SSD defined already (a unit both
/// define differently is an error). The element goes where SSP 1.0 puts it: after `ssd:System`
/// (and `ssd:Enumerations`), before `ssd:DefaultExperiment` and `ssd:Annotations`.
fn units_edit(
    file: &str,
    text: &str,
    root: &Element,
    p: &Prefixes,
    units: &mut BTreeMap<String, (BaseUnit, String)>,
) -> Result<Option<(usize, usize, String)>> {
    let existing = root.child("Units");
    for u in existing.iter().flat_map(|u| u.children_named("Unit")) {
        let (name, b) = read_unit(file, u)?;
        add_unit(file, units, &name, &b, "the SSD's ssd:Units")?;
    }
    if units.is_empty() {
        return Ok(None);
    }
    let xml = |ind: &str| {
        let mut s = format!("<{}Units{}>\n", p.ssd, p.ssc_decl);
        for (name, (b, _)) in units.iter() {
            s.push_str(&format!(
                "{ind}  <{c}Unit name=\"{}\"><{c}BaseUnit{}/></{c}Unit>\n",
                escape(name),
                base_unit_attrs(b),
                c = p.ssc
            ));
        }
        s.push_str(&format!("{ind}</{}Units>", p.ssd));
        s
    };
    if let Some(u) = existing {
        return Ok(Some((u.start, u.end, xml(indent_of(text, u.start)))));
    }
    let next = root
        .children
        .iter()
        .find(|c| c.name == "DefaultExperiment" || c.name == "Annotations");
    Ok(Some(match next {
        Some(n) => {
            let ind = indent_of(text, n.start);
            (n.start, n.start, format!("{}\n{ind}", xml(ind)))
        }
        None => {
            let ind = root
                .child("System")
                .map(|s| indent_of(text, s.start))
                .unwrap_or("");
            let at = text[..root.end].rfind("</").unwrap_or(root.end);
            (at, at, format!("{ind}{}\n", xml(ind)))
        }
    }))
}

/// Writes a zip with fixed timestamps and the entries in the given order (deflate).
pub fn write_zip(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<()> {
    use std::io::Write;
    let shown = out.display().to_string();
    let f = std::fs::File::create(out)
        .map_err(|e| Error::new(&shown, "", format!("cannot create: {e}")))?;
    let mut z = zip::ZipWriter::new(std::io::BufWriter::new(f));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        z.start_file(name.as_str(), opts)
            .and_then(|()| z.write_all(bytes).map_err(Into::into))
            .map_err(|e| Error::new(&shown, name.as_str(), format!("cannot write: {e}")))?;
    }
    z.finish()
        .map_err(|e| Error::new(&shown, "", format!("cannot finish: {e}")))?;
    Ok(())
}

/// Packs every `*.ssd` of `examples` (sorted by name) for both FMI versions:
/// `out_root/fmi2/<example>.ssp` with the FMUs of `fmu_root/fmi2/`, and the same for `fmi3`.
/// Returns the archives written. A missing FMU is an error naming the example and the FMU.
pub fn pack_examples(examples: &Path, fmu_root: &Path, out_root: &Path) -> Result<Vec<PathBuf>> {
    let shown = examples.display().to_string();
    let mut ssds: Vec<PathBuf> = std::fs::read_dir(examples)
        .map_err(|e| Error::new(&shown, "", format!("cannot read the folder: {e}")))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "ssd"))
        .collect();
    ssds.sort();
    if ssds.is_empty() {
        return Err(Error::new(&shown, "", "no .ssd files"));
    }
    let mut written = Vec::new();
    for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let fmus = fmu_root.join(v.dir_name());
        for ssd in &ssds {
            let stem = ssd.file_stem().unwrap_or_default();
            let out = out_root
                .join(v.dir_name())
                .join(format!("{}.ssp", stem.to_string_lossy()));
            pack_ssp(ssd, &fmus, &out)?;
            written.push(out);
        }
    }
    Ok(written)
}
