//! Reading the SSD's structure: root and system, default experiment, components (with their
//! connectors and own steps), connections; the parameter bindings are read by
//! [`super::bindings`].

use super::sources::{resolve_source, Origin};
use super::ssv::parse_num;
use super::structure::{Component, Connection, Connector, ConnectorKind, SystemDescription};
use crate::description::ValueKind;
use crate::error::{Error, Result};
use crate::xml::{self, Element};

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

impl SystemDescription {
    /// The stages: root and system, default experiment, components, connections, then the
    /// parameter bindings (the system's, then each component's).
    pub(super) fn parse_in(o: &Origin, text: &str) -> Result<SystemDescription> {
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
        let name = sys.attr("name").unwrap_or("system");
        let mut d = SystemDescription::empty(o.file, name, o.base);
        d.connectors = parse_connectors(o.file, "System", sys.child("Connectors"))?;
        d.connections = read_connections(o, sys)?;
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
