//! SSP 1.0 system descriptions: `.ssp` archives and bare `.ssd` files (with their `.ssv`
//! parameter sets), and the quick mode that wires FMUs by matching names. Packing is in
//! [`crate::pack`], Connectors against FMUs in [`crate::connectors`].
//!
//! Elements and attributes are matched on local names, so any namespace prefixes work.
//!
//! Sources (`Component@source`, `ParameterBinding@source`) are looked up, in this order:
//! 1. relative to the folder of the `.ssd` (for an `.ssp`: the archive's root),
//! 2. by file name in that folder (so `resources/maglev_pd_plant.ssv` finds
//!    `examples/maglev_pd_plant.ssv`),
//! 3. by file name in each `--resources DIR` given (e.g. `target/fmu/fmi2`).
//!
//! `file:` URIs are taken as paths.
//!
//! Messages name files as the user gave them: a member of an archive is `X.ssp/member`, never
//! the temporary folder the archive is unpacked into.

use crate::error::{Error, Result};
use crate::fmu::{Fmu, ValueKind};
use crate::xml::{self, Element};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Connector kinds of SSP 1.0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    Inout,
    Other(String),
}

impl ConnectorKind {
    fn parse(s: &str) -> ConnectorKind {
        match s {
            "input" => ConnectorKind::Input,
            "output" => ConnectorKind::Output,
            "parameter" => ConnectorKind::Parameter,
            "calculatedParameter" => ConnectorKind::CalculatedParameter,
            "inout" => ConnectorKind::Inout,
            o => ConnectorKind::Other(o.to_string()),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    /// From the `ssc:Real` / `ssc:Integer` / `ssc:Boolean` / `ssc:String` /
    /// `ssc:Enumeration` child (Enumeration is taken as Integer).
    pub kind_of_value: Option<ValueKind>,
    /// The type element's local name as written (`Real`, `Integer`, `Binary`, …).
    pub type_name: Option<String>,
    pub unit: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// As written in the SSD.
    pub source: String,
    /// Resolved file (None in a description that is not resolved, e.g. parsing only).
    pub path: Option<PathBuf>,
    /// The declared connectors (may be empty: connectors are then taken from the FMU).
    pub connectors: Vec<Connector>,
    /// Communication step of this component (annotation `type="cosim"` with
    /// `<CommunicationStep value="…"/>`), a multiple of the base step.
    pub step: Option<f64>,
    pub line: usize,
}

/// A connection; `None` as element means the system itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start_element: Option<String>,
    pub start_connector: String,
    pub end_element: Option<String>,
    pub end_connector: String,
    /// `suppressUnitConversion="true"`: the values pass as they are between connectors of
    /// different units (SSP 1.0), e.g. a position fed to a force as a 1 N/m coupling.
    pub suppress_unit_conversion: bool,
    pub line: usize,
}

fn end_name(e: &Option<String>, c: &str) -> String {
    match e {
        Some(e) => format!("{e}.{c}"),
        None => c.to_string(),
    }
}

impl Connection {
    /// `Connection plant.payload_x -> ctrl.payload_x`, as errors name it.
    #[must_use]
    pub fn label(&self) -> String {
        format!(
            "Connection {} -> {}",
            end_name(&self.start_element, &self.start_connector),
            end_name(&self.end_element, &self.end_connector)
        )
    }
}

/// A literal value from an SSV file or the command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Literal {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

/// A parameter value bound to a component's variable.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValue {
    pub component: String,
    pub variable: String,
    pub value: Literal,
    /// Unit declared in the SSV, if any.
    pub unit: Option<String>,
    /// Where it came from, for messages (e.g. `maglev_pd_plant.ssv: Parameter leg_stiffness`).
    pub origin: String,
    /// Bound on the component itself (unknown names are then skipped, so that one parameter
    /// set can feed several components), or on the system (names must exist).
    pub lenient: bool,
}

/// A parsed system description.
pub struct SystemDescription {
    /// The description's file for messages: the `.ssd`, or `X.ssp/SystemStructure.ssd`.
    pub file: String,
    pub name: String,
    pub components: Vec<Component>,
    /// The system's own connectors.
    pub connectors: Vec<Connector>,
    pub connections: Vec<Connection>,
    /// In order of application (system-level bindings, then each component's).
    pub parameters: Vec<ParameterValue>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// Folder the sources are resolved against.
    pub base_dir: PathBuf,
    /// Resolved `.ssv` files (source as written, resolved path), for the packer.
    pub parameter_sources: Vec<(String, PathBuf)>,
    /// The `.ssp` the description was read from, as given (None: a bare `.ssd`, quick mode).
    pub archive: Option<String>,
    /// FMUs already loaded (quick mode), one per component.
    pub loaded: Option<Vec<Arc<Fmu>>>,
    _unpacked: Option<Arc<tempfile::TempDir>>,
}

fn parse_num(file: &str, element: &str, attr: &str, s: &str) -> Result<f64> {
    model_description::parse_f64(s).ok_or_else(|| {
        Error::new(
            file,
            element,
            format!("attribute {attr}='{s}' is not a number"),
        )
    })
}

/// The type element of a Connector: (the master's value kind, the element's local name, unit).
fn type_child(el: &Element) -> (Option<ValueKind>, Option<String>, Option<String>) {
    for c in &el.children {
        let k = match c.name.as_str() {
            "Real" => Some(ValueKind::Real),
            "Integer" | "Enumeration" => Some(ValueKind::Integer),
            "Boolean" => Some(ValueKind::Boolean),
            "String" => Some(ValueKind::String),
            "Binary" => None,
            _ => continue,
        };
        return (k, Some(c.name.clone()), c.attr("unit").map(str::to_string));
    }
    (None, None, None)
}

fn parse_connectors(file: &str, owner: &str, el: Option<&Element>) -> Result<Vec<Connector>> {
    let mut out = Vec::new();
    let Some(el) = el else { return Ok(out) };
    for c in el.children_named("Connector") {
        let name = c.attr("name").ok_or_else(|| {
            Error::new(
                file,
                format!("{owner}/Connectors/Connector (line {})", c.line),
                "attribute name is missing",
            )
        })?;
        let kind = ConnectorKind::parse(c.attr("kind").unwrap_or("input"));
        let (kv, type_name, unit) = type_child(c);
        out.push(Connector {
            name: name.to_string(),
            kind,
            kind_of_value: kv,
            type_name,
            unit,
        });
    }
    Ok(out)
}

/// Looks a source up by the rules in the module documentation.
#[must_use]
pub fn resolve_source(base: &Path, source: &str, resources: &[PathBuf]) -> Option<PathBuf> {
    let s = source
        .strip_prefix("file://")
        .or_else(|| source.strip_prefix("file:"))
        .unwrap_or(source);
    let p = Path::new(s);
    if p.is_absolute() {
        return p.is_file().then(|| p.to_path_buf());
    }
    let direct = base.join(p);
    if direct.is_file() {
        return Some(direct);
    }
    let fname = p.file_name()?;
    let b = base.join(fname);
    if b.is_file() {
        return Some(b);
    }
    for r in resources {
        let c = r.join(fname);
        if c.is_file() {
            return Some(c);
        }
    }
    None
}

fn parse_literal(
    file: &str,
    element: &str,
    p: &Element,
) -> Result<Option<(Literal, Option<String>)>> {
    for c in &p.children {
        let v = c.attr("value");
        let need = |v: Option<&str>| {
            v.map(str::to_string).ok_or_else(|| {
                Error::new(
                    file,
                    element,
                    format!("<{}> has no value attribute", c.name),
                )
            })
        };
        let lit = match c.name.as_str() {
            "Real" => {
                let s = need(v)?;
                Literal::Real(parse_num(file, element, "value", &s)?)
            }
            "Integer" | "Enumeration" => {
                let s = need(v)?;
                Literal::Integer(s.trim().parse().map_err(|_| {
                    Error::new(file, element, format!("value='{s}' is not an integer"))
                })?)
            }
            "Boolean" => {
                let s = need(v)?;
                Literal::Boolean(model_description::parse_bool(&s).ok_or_else(|| {
                    Error::new(file, element, format!("value='{s}' is not a boolean"))
                })?)
            }
            "String" => Literal::String(need(v)?),
            _ => continue,
        };
        return Ok(Some((lit, c.attr("unit").map(str::to_string))));
    }
    Ok(None)
}

/// One parameter of an SSV set: (name, value, unit, line).
pub type SsvParameter = (String, Literal, Option<String>, usize);

/// Reads an SSV parameter set.
pub fn parse_ssv(file: &str, text: &str) -> Result<Vec<SsvParameter>> {
    let root = xml::parse(text).map_err(|m| Error::new(file, "", m))?;
    parse_parameter_set(file, &root)
}

fn parse_parameter_set(file: &str, root: &Element) -> Result<Vec<SsvParameter>> {
    if root.name != "ParameterSet" {
        return Err(Error::new(
            file,
            root.name.clone(),
            "root element is not ssv:ParameterSet",
        ));
    }
    let mut out = Vec::new();
    for ps in root.children_named("Parameters") {
        for p in ps.children_named("Parameter") {
            let name = p.attr("name").ok_or_else(|| {
                Error::new(
                    file,
                    format!("Parameter (line {})", p.line),
                    "attribute name is missing",
                )
            })?;
            let el = format!("Parameter {name}");
            match parse_literal(file, &el, p)? {
                Some((v, unit)) => out.push((name.to_string(), v, unit, p.line)),
                None => {
                    return Err(Error::new(
                        file,
                        el,
                        "has no ssv:Real, ssv:Integer, ssv:Boolean or ssv:String value",
                    ))
                }
            }
        }
    }
    Ok(out)
}

/// Where an SSD's text comes from and how its sources are found.
struct Origin<'a> {
    /// The SSD as messages name it.
    file: &'a str,
    /// Folder the sources are resolved against.
    base: &'a Path,
    /// How messages name `base`: an archive's path (its members live in a temporary folder that
    /// no message shows); `None`: `base` itself.
    shown_base: Option<&'a str>,
    resources: &'a [PathBuf],
    resolve_components: bool,
    resolve_parameters: bool,
}

impl Origin<'_> {
    /// A resolved file as messages name it: inside an archive `X.ssp/resources/a.ssv`.
    fn show(&self, p: &Path) -> String {
        match (self.shown_base, p.strip_prefix(self.base)) {
            (Some(b), Ok(rel)) => format!("{b}/{}", rel.display()),
            _ => p.display().to_string(),
        }
    }

    /// Where a source is looked up, for "not found" messages: the system's folder, then each
    /// `--resources` folder.
    fn looked_in(&self) -> String {
        let mut s = format!(
            "looked in {}",
            self.shown_base
                .map(str::to_string)
                .unwrap_or_else(|| self.base.display().to_string())
        );
        for r in self.resources {
            s.push_str(&format!(", {}", r.display()));
        }
        if self.resources.is_empty() {
            s.push_str("; add a folder with --resources DIR");
        }
        s
    }

    fn err(&self, element: impl Into<String>, problem: impl Into<String>) -> Error {
        Error::new(self.file, element, problem)
    }
}

impl SystemDescription {
    /// Loads an `.ssp` archive or a bare `.ssd` file. `resources` are extra folders in which
    /// sources are looked up by file name.
    pub fn load(path: impl AsRef<Path>, resources: &[PathBuf]) -> Result<SystemDescription> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let is_ssp = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        if !is_ssp {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Error::new(&shown, "", format!("cannot read: {e}")))?;
            let base = match path.parent() {
                Some(b) if !b.as_os_str().is_empty() => b.to_path_buf(),
                _ => PathBuf::from("."),
            };
            return Self::parse(&shown, &text, &base, resources, true);
        }
        let f = std::fs::File::open(path)
            .map_err(|e| Error::new(&shown, "", format!("cannot open: {e}")))?;
        let mut z = zip::ZipArchive::new(f)
            .map_err(|e| Error::new(&shown, "", format!("not a zip archive: {e}")))?;
        let dir = tempfile::Builder::new()
            .prefix("cosim-ssp-")
            .tempdir()
            .map_err(|e| Error::new(&shown, "", format!("cannot create a temp dir: {e}")))?;
        z.extract(dir.path())
            .map_err(|e| Error::new(&shown, "", format!("cannot unzip: {e}")))?;
        let file = format!("{shown}/SystemStructure.ssd");
        let text = std::fs::read_to_string(dir.path().join("SystemStructure.ssd"))
            .map_err(|_| Error::new(&shown, "SystemStructure.ssd", "missing from the archive"))?;
        let origin = Origin {
            file: &file,
            base: dir.path(),
            shown_base: Some(&shown),
            resources,
            resolve_components: true,
            resolve_parameters: true,
        };
        let mut d = Self::parse_in(&origin, &text)?;
        d.archive = Some(shown.clone());
        d._unpacked = Some(Arc::new(dir));
        Ok(d)
    }

    /// Parses SSD text. With `resolve`, component and parameter sources must exist (looked up
    /// relative to `base`, then in `resources`).
    pub fn parse(
        file: &str,
        text: &str,
        base: &Path,
        resources: &[PathBuf],
        resolve: bool,
    ) -> Result<SystemDescription> {
        Self::parse_in(
            &Origin {
                file,
                base,
                shown_base: None,
                resources,
                resolve_components: resolve,
                resolve_parameters: resolve,
            },
            text,
        )
    }

    /// Parses SSD text with its parameter sets, the components' sources left unresolved (for
    /// the packer, which takes the FMUs from elsewhere).
    pub(crate) fn parse_for_packing(
        file: &str,
        text: &str,
        base: &Path,
        resources: &[PathBuf],
    ) -> Result<Self> {
        Self::parse_in(
            &Origin {
                file,
                base,
                shown_base: None,
                resources,
                resolve_components: false,
                resolve_parameters: true,
            },
            text,
        )
    }

    /// The stages: root and system, default experiment, components, connections, then the
    /// parameter bindings (the system's, then each component's).
    fn parse_in(o: &Origin, text: &str) -> Result<SystemDescription> {
        let root = xml::parse(text).map_err(|m| o.err("", m))?;
        if root.name != "SystemStructureDescription" {
            return Err(o.err(
                root.name.clone(),
                "root element is not ssd:SystemStructureDescription",
            ));
        }
        let sys = root
            .child("System")
            .ok_or_else(|| o.err("SystemStructureDescription", "has no ssd:System"))?;
        let mut d = SystemDescription {
            file: o.file.to_string(),
            name: sys.attr("name").unwrap_or("system").to_string(),
            components: Vec::new(),
            connectors: parse_connectors(o.file, "System", sys.child("Connectors"))?,
            connections: read_connections(o, sys)?,
            parameters: Vec::new(),
            start_time: None,
            stop_time: None,
            base_dir: o.base.to_path_buf(),
            parameter_sources: Vec::new(),
            archive: None,
            loaded: None,
            _unpacked: None,
        };
        (d.start_time, d.stop_time) = read_default_experiment(o, &root)?;
        let mut bindings = Vec::new();
        for e in sys.child("Elements").iter().flat_map(|e| &e.children) {
            let Some(c) = read_component(o, e)? else {
                continue;
            };
            if d.components.iter().any(|x| x.name == c.name) {
                return Err(o.err(
                    format!("Component {}", c.name),
                    "a component of this name exists already",
                ));
            }
            if let Some(pb) = e.child("ParameterBindings") {
                bindings.push((c.name.clone(), pb));
            }
            d.components.push(c);
        }
        if let Some(pb) = sys.child("ParameterBindings") {
            d.read_bindings(o, None, pb)?;
        }
        for (comp, pb) in bindings {
            d.read_bindings(o, Some(&comp), pb)?;
        }
        Ok(d)
    }

    fn read_bindings(&mut self, o: &Origin, component: Option<&str>, pb: &Element) -> Result<()> {
        for b in pb.children_named("ParameterBinding") {
            let el = format!(
                "{}ParameterBinding{} (line {})",
                component
                    .map(|c| format!("Component {c}/"))
                    .unwrap_or_default(),
                b.attr("source")
                    .map(|s| format!(" {s}"))
                    .unwrap_or_default(),
                b.line
            );
            if let Some(t) = b.attr("type") {
                if t != "application/x-ssp-parameter-set" {
                    return Err(o.err(el, format!("parameter source type '{t}' is not supported")));
                }
            }
            let Some((origin, set)) = self.read_parameter_set(o, &el, b)? else {
                continue;
            };
            let prefix = b.attr("prefix").unwrap_or("");
            for (name, value, unit, line) in set {
                let full = format!("{prefix}{name}");
                let (comp, var) = match (component, full.split_once('.')) {
                    (Some(c), _) => (c.to_string(), full),
                    (None, Some((c, v))) => (c.to_string(), v.to_string()),
                    (None, None) => {
                        return Err(Error::new(
                            &origin,
                            format!("Parameter {name} (line {line})"),
                            "a system-level binding needs names of the form component.variable",
                        ))
                    }
                };
                self.parameters.push(ParameterValue {
                    component: comp,
                    variable: var,
                    value,
                    unit,
                    origin: format!("{origin}: Parameter {name}"),
                    lenient: component.is_some(),
                });
            }
        }
        Ok(())
    }

    /// The parameters of one binding and the file they come from (`None`: a source that is
    /// not resolved in this mode).
    fn read_parameter_set(
        &mut self,
        o: &Origin,
        el: &str,
        b: &Element,
    ) -> Result<Option<(String, Vec<SsvParameter>)>> {
        if let Some(src) = b.attr("source") {
            if !o.resolve_parameters {
                return Ok(None);
            }
            let p = resolve_source(o.base, src, o.resources).ok_or_else(|| {
                o.err(
                    el,
                    format!("parameter source '{src}' not found ({})", o.looked_in()),
                )
            })?;
            let shown = o.show(&p);
            let text = std::fs::read_to_string(&p)
                .map_err(|e| Error::new(&shown, "", format!("cannot read: {e}")))?;
            self.parameter_sources.push((src.to_string(), p));
            let set = parse_ssv(&shown, &text)?;
            return Ok(Some((shown, set)));
        }
        let pv = b
            .child("ParameterValues")
            .ok_or_else(|| o.err(el, "has neither a source nor inline ssd:ParameterValues"))?;
        let ps = pv
            .child("ParameterSet")
            .ok_or_else(|| o.err(el, "ParameterValues holds no ssv:ParameterSet"))?;
        Ok(Some((o.file.to_string(), parse_parameter_set(o.file, ps)?)))
    }
}

fn read_default_experiment(o: &Origin, root: &Element) -> Result<(Option<f64>, Option<f64>)> {
    let Some(de) = root.child("DefaultExperiment") else {
        return Ok((None, None));
    };
    let num = |a: &str| {
        de.attr(a)
            .map(|s| parse_num(o.file, "DefaultExperiment", a, s))
            .transpose()
    };
    Ok((num("startTime")?, num("stopTime")?))
}

/// One element of `ssd:Elements`: a component, `None` for elements that are skipped, an error
/// for what the master does not support (nested systems, signal dictionaries, other types).
fn read_component(o: &Origin, e: &Element) -> Result<Option<Component>> {
    match e.name.as_str() {
        "Component" => {}
        "System" => {
            return Err(o.err(
                format!("System {} (line {})", e.attr("name").unwrap_or("?"), e.line),
                "nested systems are not supported",
            ))
        }
        "SignalDictionaryReference" => {
            return Err(o.err(
                format!("SignalDictionaryReference (line {})", e.line),
                "signal dictionaries are not supported",
            ))
        }
        _ => return Ok(None),
    }
    let name = e.attr("name").ok_or_else(|| {
        o.err(
            format!("Component (line {})", e.line),
            "attribute name is missing",
        )
    })?;
    let el = format!("Component {name}");
    if let Some(t) = e.attr("type") {
        if t != "application/x-fmu-sharedlibrary" {
            return Err(o.err(
                el,
                format!("type '{t}' is not supported (only application/x-fmu-sharedlibrary)"),
            ));
        }
    }
    if e.attr("implementation") == Some("ModelExchange") {
        return Err(o.err(
            el,
            "implementation ModelExchange is not supported (Co-Simulation only)",
        ));
    }
    let source = e
        .attr("source")
        .ok_or_else(|| o.err(&el, "attribute source is missing"))?;
    let path = if o.resolve_components {
        Some(resolve_source(o.base, source, o.resources).ok_or_else(|| {
            o.err(
                format!("{el}@source"),
                format!("'{source}' not found ({})", o.looked_in()),
            )
        })?)
    } else {
        None
    };
    Ok(Some(Component {
        name: name.to_string(),
        source: source.to_string(),
        path,
        connectors: parse_connectors(o.file, &el, e.child("Connectors"))?,
        step: read_step_annotation(o, &el, e)?,
        line: e.line,
    }))
}

/// A component's own communication step: annotation `type="cosim"` with
/// `<CommunicationStep value="…"/>`.
fn read_step_annotation(o: &Origin, el: &str, e: &Element) -> Result<Option<f64>> {
    let mut step = None;
    for anns in e.children_named("Annotations") {
        for a in anns.children_named("Annotation") {
            if a.attr("type") != Some("cosim") {
                continue;
            }
            if let Some(v) = a.child("CommunicationStep").and_then(|cs| cs.attr("value")) {
                step = Some(parse_num(o.file, el, "CommunicationStep@value", v)?);
            }
        }
    }
    Ok(step)
}

fn read_connections(o: &Origin, sys: &Element) -> Result<Vec<Connection>> {
    let mut out = Vec::new();
    for c in sys
        .child("Connections")
        .iter()
        .flat_map(|cs| cs.children_named("Connection"))
    {
        let here = || format!("Connection (line {})", c.line);
        let need = |a: &str| {
            c.attr(a)
                .map(str::to_string)
                .ok_or_else(|| o.err(here(), format!("attribute {a} is missing")))
        };
        if let Some(t) = c.children.iter().find(|t| {
            matches!(
                t.name.as_str(),
                "LinearTransformation"
                    | "BooleanMappingTransformation"
                    | "IntegerMappingTransformation"
                    | "EnumerationMappingTransformation"
            )
        }) {
            return Err(o.err(here(), format!("ssc:{} is not supported", t.name)));
        }
        out.push(Connection {
            start_element: c.attr("startElement").map(str::to_string),
            start_connector: need("startConnector")?,
            end_element: c.attr("endElement").map(str::to_string),
            end_connector: need("endConnector")?,
            suppress_unit_conversion: c
                .attr("suppressUnitConversion")
                .and_then(model_description::parse_bool)
                .unwrap_or(false),
            line: c.line,
        });
    }
    Ok(out)
}

impl SystemDescription {
    /// Quick mode: the FMUs connected by matching names (an input takes the output of the same
    /// name of another component). Components are named after the models (`_2`, `_3`, … for
    /// repeats). An input name that two other components output is an error.
    pub fn quick(paths: &[PathBuf]) -> Result<SystemDescription> {
        let mut fmus = Vec::new();
        for p in paths {
            fmus.push(Fmu::load(p)?);
        }
        Self::quick_from(fmus)
    }

    /// Quick mode from FMUs already loaded.
    pub fn quick_from(fmus: Vec<Arc<Fmu>>) -> Result<SystemDescription> {
        let mut names: Vec<String> = Vec::new();
        for f in &fmus {
            let base = f.md.model_name.clone();
            let mut n = base.clone();
            let mut k = 2;
            while names.contains(&n) {
                n = format!("{base}_{k}");
                k += 1;
            }
            names.push(n);
        }
        let mut connections = Vec::new();
        for (j, g) in fmus.iter().enumerate() {
            for inp in g.inputs() {
                let sources: Vec<usize> = fmus
                    .iter()
                    .enumerate()
                    .filter(|(i, f)| *i != j && f.outputs().any(|o| o.name == inp.name))
                    .map(|(i, _)| i)
                    .collect();
                if sources.len() > 1 {
                    return Err(Error::new(
                        "quick mode",
                        format!("input {}.{}", names[j], inp.name),
                        format!(
                            "ambiguous: output {} of {}",
                            inp.name,
                            sources
                                .iter()
                                .map(|i| names[*i].as_str())
                                .collect::<Vec<_>>()
                                .join(" and ")
                        ),
                    ));
                }
                if let Some(&i) = sources.first() {
                    connections.push(Connection {
                        start_element: Some(names[i].clone()),
                        start_connector: inp.name.clone(),
                        end_element: Some(names[j].clone()),
                        end_connector: inp.name.clone(),
                        suppress_unit_conversion: false,
                        line: 0,
                    });
                }
            }
        }
        let start = fmus
            .iter()
            .filter_map(|f| f.md.default_experiment.as_ref()?.start_time)
            .next();
        Ok(SystemDescription {
            file: "quick mode".into(),
            name: "quick".into(),
            components: fmus
                .iter()
                .zip(&names)
                .map(|(f, n)| Component {
                    name: n.clone(),
                    source: f.file.clone(),
                    path: Some(PathBuf::from(&f.file)),
                    connectors: Vec::new(),
                    step: None,
                    line: 0,
                })
                .collect(),
            connectors: Vec::new(),
            connections,
            parameters: Vec::new(),
            start_time: start,
            stop_time: None,
            base_dir: PathBuf::from("."),
            parameter_sources: Vec::new(),
            archive: None,
            loaded: Some(fmus),
            _unpacked: None,
        })
    }

    /// The FMUs of the components (loaded now unless the description holds them already),
    /// with their declared Connectors checked against them ([`crate::connectors::check`]).
    ///
    /// Each FMU is named in messages as the system names it: `X.ssp/SystemStructure.ssd
    /// (Component controller, source resources/LadrcController.fmu)` (never the temporary
    /// folder an archive is unpacked into); for a bare `.ssd` the file found is added.
    pub fn load_fmus(&self) -> Result<Vec<Arc<Fmu>>> {
        if let Some(l) = &self.loaded {
            return Ok(l.clone());
        }
        let mut out = Vec::new();
        for c in &self.components {
            let p = c.path.as_ref().ok_or_else(|| {
                Error::new(
                    &self.file,
                    format!("Component {}@source", c.name),
                    "not resolved",
                )
            })?;
            let found = if self.archive.is_some() {
                String::new()
            } else {
                format!(" = {}", p.display())
            };
            let shown = format!(
                "{} (Component {}, source {}{found})",
                self.file, c.name, c.source
            );
            out.push(Fmu::load_as(p, shown)?);
        }
        crate::connectors::check(self, &out)?;
        Ok(out)
    }
}
