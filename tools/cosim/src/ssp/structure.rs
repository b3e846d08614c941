//! The system description's types: what reading an SSD (and its SSVs) or quick mode fills in.

use crate::description::ValueKind;
use crate::fmu::Fmu;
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
    pub(super) fn parse(s: &str) -> ConnectorKind {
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
    /// Quick mode with one FMU: that FMU's `DefaultExperiment`, whose start and stop time are
    /// the system's and whose step size and tolerance are the run's defaults (the command
    /// line overrides each).
    pub fmu_experiment: Option<model_description::DefaultExperiment>,
    /// Folder the sources are resolved against.
    pub base_dir: PathBuf,
    /// Resolved `.ssv` files (source as written, resolved path), for the packer.
    pub parameter_sources: Vec<(String, PathBuf)>,
    /// The `.ssp` the description was read from, as given (None: a bare `.ssd`, quick mode).
    pub archive: Option<String>,
    /// FMUs already loaded (quick mode), one per component.
    pub loaded: Option<Vec<Arc<Fmu>>>,
    pub(super) _unpacked: Option<Arc<tempfile::TempDir>>,
}

impl SystemDescription {
    /// A description with nothing in it yet, for a reader to fill in.
    pub(super) fn empty(file: &str, name: &str, base_dir: &Path) -> SystemDescription {
        SystemDescription {
            file: file.to_string(),
            name: name.to_string(),
            components: Vec::new(),
            connectors: Vec::new(),
            connections: Vec::new(),
            parameters: Vec::new(),
            start_time: None,
            stop_time: None,
            fmu_experiment: None,
            base_dir: base_dir.to_path_buf(),
            parameter_sources: Vec::new(),
            archive: None,
            loaded: None,
            _unpacked: None,
        }
    }
}
