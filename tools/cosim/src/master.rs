//! The co-simulation master: fixed communication step, Gauss–Seidel (default) or Jacobi,
//! components at their own (multiple) steps, CSV inputs, parameter overrides, optional
//! error control by step doubling with FMU-state rollback, results as CSV or Parquet
//! ([`crate::output`]).
//!
//! # Exact semantics
//!
//! Time is t_n = t_start + n·h with n an integer (never accumulated). N = (t_stop − t_start)/h
//! must be a whole number (within 1e-9 relative).
//!
//! Initialization: every component is instantiated, its parameter values are set (SSV bindings
//! in file order, then `--param`, which therefore wins), then all enter initialization mode
//! (start time t_start, stop time t_stop), the exchange below runs once at t_start, and all exit
//! initialization mode.
//!
//! At each communication point t_n (n = 0 … N):
//! 1. exchange: CSV inputs of the components are set to their values at t_n; then the schedule
//!    runs. Gauss–Seidel: the ports in topological order of the direct-feedthrough graph
//!    ([`crate::graph`]): each batch either reads some outputs of one component into the
//!    master's buffers or writes some inputs of one component from them. An input is written
//!    after its source output has been read at t_n; an output is read after every connected
//!    input it depends on directly has been written at t_n. For the plant/controller system:
//!    plant pose outputs → controller inputs → controller forces → plant force inputs → plant
//!    acceleration outputs. Jacobi: all connected outputs are read first, then all inputs are
//!    written (each input takes its source as it was before any input of t_n was written).
//!    An algebraic loop (a cycle of direct feedthrough across components) is run by lagging
//!    one of its connections, with a warning: that input is written last, so the outputs that
//!    depend on it directly are read with its value from t_{n−1} ([`crate::graph`]).
//! 2. at output points (n a multiple of the output interval / h, and n = N) a row of the
//!    recorded variables is written. They are read by the exchange's own reads
//!    ([`crate::exchange`]): a recorded output the exchange reads after the last write of an
//!    input it depends on directly is taken from the master's buffer; the others are added to
//!    the last read of their component that comes after every write of an input they depend on
//!    directly (variables other than outputs count as depending on every input), or to one
//!    read of the component after the schedule. So each component is read once per kind per
//!    batch of the schedule, and its recorded-only variables only at output points;
//! 3. every component doStep(t_n, h) (if n < N).
//!
//! A component with its own step H_c = m·h (m integer) takes part only at its own points
//! n = 0, m, 2m, … (and N: its last step is shortened to end at t_stop): its inputs are set
//! and its outputs read only then, and between its points the master holds its outputs
//! (zero-order hold) for the other components and for the results.
//!
//! Error control (`--error-control TOL`, every FMU must declare canGetAndSetFMUstate): steps
//! are h/2^k (k = 0 … 10), time counted in integer ticks of h/2^11. From t, with the exchange
//! done, the states are saved; one step of H gives outputs y₁; the states are restored and two
//! steps of H/2 (with an exchange between) give y₂. The step is accepted when
//! max |y₁ − y₂| / (TOL·(1 + |y₂|)) ≤ 1 over all real outputs (the two half steps are kept),
//! else the states are restored and H halved. After an error below 0.2 the next step is doubled
//! (when aligned). Steps never cross output points; at k = 10 the step is accepted with a
//! warning.
//!
//! No allocation happens in the stepping loop: values move through value-reference vectors and
//! buffers prepared at set-up, and rows go to the result writer in blocks of
//! [`crate::output::BLOCK_ROWS`].
//!
//! Set-up ([`Simulation::new`]) runs in stages, each its own function: the time grid
//! (`Timing`), the components' own steps, error control, the exchange plan with the recording
//! laid onto it, the parameter settings, the instances, the CSV inputs; then initialization.

use crate::error::{Error, Result};
use crate::exchange::{ExchangePlan, Ports, Recorded, SetBatch, Values};
use crate::fmu::{Fmu, Instance, LogLevel, StepOutcome, ValueKind};
use crate::graph::{PortGraph, Step};
use crate::input::InputTable;
use crate::output::{self, CsvWriter, ResultSink, RowBlock, Schema, BLOCK_ROWS};
use crate::ssp::{Literal, ParameterValue, SystemDescription};
use model_description::{Causality, Initial, ScalarVariable, Variability};
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Algorithm {
    #[default]
    GaussSeidel,
    Jacobi,
}

/// Run options (the CLI's flags).
#[derive(Clone, Debug)]
pub struct Options {
    pub start_time: Option<f64>,
    /// Default: the SSD's DefaultExperiment@stopTime.
    pub stop_time: Option<f64>,
    /// Base communication step h.
    pub step: f64,
    pub algorithm: Algorithm,
    /// `comp.var` = value, applied after the SSV bindings.
    pub params: Vec<(String, String)>,
    /// `comp.var` to record; empty: all outputs of all components.
    pub record: Vec<String>,
    /// A multiple of h; default h.
    pub output_interval: Option<f64>,
    pub input: Option<PathBuf>,
    /// Zero-order hold for Real CSV inputs too (default: linear interpolation).
    pub input_hold: bool,
    pub error_control: Option<f64>,
    /// `comp` = own communication step (a multiple of h); overrides SSD annotations.
    pub component_steps: Vec<(String, f64)>,
    pub log: LogLevel,
    /// Progress bar on stderr (shown only when stderr is a terminal and the run lasts > 1 s).
    pub progress: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            start_time: None,
            stop_time: None,
            step: 1e-3,
            algorithm: Algorithm::GaussSeidel,
            params: Vec::new(),
            record: Vec::new(),
            output_interval: None,
            input: None,
            input_hold: false,
            error_control: None,
            component_steps: Vec::new(),
            log: LogLevel::Warnings,
            progress: false,
        }
    }
}

/// Component inputs fed by one system input connector: (component, value reference, kind).
type Destinations = Vec<(usize, u32, ValueKind)>;
/// Error-control outputs of one component: (component, value references, y1, y2).
type ErrGroup = (usize, Vec<u32>, Vec<f64>, Vec<f64>);

/// A value to set before initialization.
#[derive(Clone, Debug)]
struct Setting {
    comp: usize,
    vr: u32,
    kind: ValueKind,
    value: Literal,
    origin: String,
}

/// A system checked against its FMUs: connections resolved to value references, the
/// feedthrough graph built. Instantiates nothing.
pub struct System {
    pub file: String,
    pub names: Vec<String>,
    pub fmus: Vec<Arc<Fmu>>,
    pub graph: PortGraph,
    step_of: Vec<Option<f64>>,
    /// Per component, per graph output / input: (value reference, kind).
    out_ports: Vec<Vec<(u32, ValueKind)>>,
    in_ports: Vec<Vec<(u32, ValueKind)>>,
    /// Inputs fed by a connection (from a component or the system): (comp, vr) -> connection.
    connected: HashMap<(usize, u32), String>,
    /// System input connectors -> the component inputs they feed.
    system_inputs: Vec<(String, Destinations)>,
    settings: Vec<Setting>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
}

fn kind_of(fmu: &Fmu, v: &ScalarVariable) -> Option<ValueKind> {
    ValueKind::of(v, fmu.version)
}

/// Whether the master may set a variable before initialization (FMI rules: parameters that
/// are not constant, inputs, and variables with initial exact/approx and a start value).
fn settable(v: &ScalarVariable) -> std::result::Result<(), String> {
    match v.causality {
        Causality::Parameter if v.variability == Variability::Constant => {
            Err("is a constant".into())
        }
        Causality::Parameter | Causality::Input => Ok(()),
        Causality::StructuralParameter => {
            Err("is a structural parameter (configuration mode is not supported)".into())
        }
        Causality::Independent => Err("is the independent variable".into()),
        _ if v.variability != Variability::Constant
            && matches!(v.initial, Some(Initial::Exact | Initial::Approx))
            && v.start.is_some() =>
        {
            Ok(())
        }
        c => Err(format!(
            "cannot be set (causality {c:?}, variability {:?})",
            v.variability
        )),
    }
}

fn literal_for(kind: ValueKind, lit: &Literal) -> std::result::Result<Literal, String> {
    Ok(match (kind, lit) {
        (ValueKind::Real, Literal::Real(x)) => Literal::Real(*x),
        (ValueKind::Real, Literal::Integer(i)) => Literal::Real(*i as f64),
        (ValueKind::Integer, Literal::Integer(i)) => match i32::try_from(*i) {
            Ok(_) => Literal::Integer(*i),
            Err(_) => return Err(format!("{i} is outside the Int32 range of the variable")),
        },
        (ValueKind::Boolean, Literal::Boolean(b)) => Literal::Boolean(*b),
        (ValueKind::String, Literal::String(s)) => Literal::String(s.clone()),
        (k, l) => {
            return Err(format!(
                "type mismatch: a {} value for a {} variable",
                match l {
                    Literal::Real(_) => "Real",
                    Literal::Integer(_) => "Integer",
                    Literal::Boolean(_) => "Boolean",
                    Literal::String(_) => "String",
                },
                k.name()
            ))
        }
    })
}

/// Parses a command-line value for a variable of this kind.
fn parse_value(kind: ValueKind, s: &str) -> std::result::Result<Literal, String> {
    match kind {
        ValueKind::Real => model_description::parse_f64(s)
            .map(Literal::Real)
            .ok_or_else(|| format!("'{s}' is not a number")),
        ValueKind::Integer => s
            .trim()
            .parse::<i32>()
            .map(|i| Literal::Integer(i64::from(i)))
            .map_err(|_| format!("'{s}' is not an integer (Int32)")),
        ValueKind::Boolean => model_description::parse_bool(s)
            .map(Literal::Boolean)
            .ok_or_else(|| format!("'{s}' is not a boolean (true/false/1/0)")),
        ValueKind::String => Ok(Literal::String(s.to_string())),
    }
}

enum End {
    System(String),
    Comp(usize, String),
}

/// A component connector resolved to its FMU variable, kind and unit.
struct Port {
    var: ScalarVariable,
    kind: ValueKind,
    unit: Option<String>,
}

/// The connections of a system resolved one by one against its FMUs: the stages of
/// [`System::new`].
struct Wiring<'a> {
    desc: &'a SystemDescription,
    fmus: &'a [Arc<Fmu>],
    names: Vec<String>,
    graph: PortGraph,
    out_ports: Vec<Vec<(u32, ValueKind)>>,
    in_ports: Vec<Vec<(u32, ValueKind)>>,
    connected: HashMap<(usize, u32), String>,
    system_inputs: Vec<(String, Destinations)>,
}

impl<'a> Wiring<'a> {
    fn new(desc: &'a SystemDescription, fmus: &'a [Arc<Fmu>]) -> Wiring<'a> {
        let names: Vec<String> = desc.components.iter().map(|c| c.name.clone()).collect();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let n = names.len();
        Wiring {
            desc,
            fmus,
            graph: PortGraph::new(&name_refs),
            names,
            out_ports: vec![Vec::new(); n],
            in_ports: vec![Vec::new(); n],
            connected: HashMap::new(),
            system_inputs: Vec::new(),
        }
    }

    fn err(&self, label: &str, problem: String) -> Error {
        Error::new(&self.desc.file, label, problem)
    }

    /// One end of a connection: a system connector or a component's connector.
    fn end(&self, label: &str, element: &Option<String>, connector: &str) -> Result<End> {
        match element {
            None if self.desc.connectors.iter().any(|k| k.name == connector) => {
                Ok(End::System(connector.to_string()))
            }
            None => Err(self.err(label, format!("the system has no connector '{connector}'"))),
            Some(e) => match self.names.iter().position(|n| n == e) {
                None => Err(self.err(label, format!("unknown component '{e}'"))),
                Some(i) => Ok(End::Comp(i, connector.to_string())),
            },
        }
    }

    /// A component connector: declared in the SSD (when the component declares any), a
    /// variable of the FMU of a kind the master moves, of the declared kind; its unit is the
    /// declared one, else the FMU's.
    fn port(&self, label: &str, c: usize, name: &str) -> Result<Port> {
        let comp = &self.desc.components[c];
        let decl = comp.connectors.iter().find(|k| k.name == name);
        if !comp.connectors.is_empty() && decl.is_none() {
            return Err(self.err(
                label,
                format!(
                    "unknown connector: component '{}' declares no connector '{name}'",
                    comp.name
                ),
            ));
        }
        let fmu = &self.fmus[c];
        let v = fmu.variable(name).ok_or_else(|| {
            self.err(
                label,
                format!(
                    "unknown connector: component '{}' ({}) has no variable '{name}'",
                    comp.name, fmu.file
                ),
            )
        })?;
        let kind = kind_of(fmu, v).ok_or_else(|| {
            self.err(
                label,
                format!(
                    "{}.{name} has type {:?}, which the master does not move",
                    comp.name, v.var_type
                ),
            )
        })?;
        if let Some(dk) = decl.and_then(|d| d.kind_of_value) {
            if dk != kind {
                return Err(self.err(label, format!(
                    "type mismatch: connector {}.{name} is declared {} in the SSD but the FMU's variable is {}",
                    comp.name,
                    dk.name(),
                    kind.name()
                )));
            }
        }
        let unit = decl.and_then(|d| d.unit.clone()).or_else(|| fmu.unit_of(v));
        Ok(Port {
            var: v.clone(),
            kind,
            unit,
        })
    }

    /// Checks one connection and records it.
    fn connect(&mut self, conn: &crate::ssp::Connection) -> Result<()> {
        let label = conn.label();
        let a = self.end(&label, &conn.start_element, &conn.start_connector)?;
        let b = self.end(&label, &conn.end_element, &conn.end_connector)?;
        match (a, b) {
            (End::System(_), End::System(_)) => {
                Err(self.err(&label, "connects the system to itself".into()))
            }
            (End::Comp(ca, va), End::System(_)) => {
                let p = self.port(&label, ca, &va)?;
                if p.var.causality != Causality::Output {
                    return Err(self.err(
                        &label,
                        format!(
                            "{}.{va} is not an output (causality {:?})",
                            self.names[ca], p.var.causality
                        ),
                    ));
                }
                Ok(())
            }
            (End::System(s), End::Comp(cb, vb)) => self.system_input(&label, s, cb, &vb),
            (End::Comp(ca, va), End::Comp(cb, vb)) => {
                self.link(&label, ca, &va, cb, &vb, conn.suppress_unit_conversion)
            }
        }
    }

    /// Marks input `vr` of `c` as fed by connection `label`; an input is fed once.
    fn feed(&mut self, label: &str, c: usize, name: &str, vr: u32) -> Result<()> {
        if let Some(prev) = self.connected.get(&(c, vr)) {
            return Err(self.err(
                label,
                format!(
                    "input {}.{name} is connected twice (also by {prev})",
                    self.names[c]
                ),
            ));
        }
        self.connected.insert((c, vr), label.to_string());
        Ok(())
    }

    /// A system input connector feeding a component input (its values come from the CSV).
    fn system_input(&mut self, label: &str, s: String, cb: usize, vb: &str) -> Result<()> {
        let p = self.port(label, cb, vb)?;
        if p.var.causality != Causality::Input {
            return Err(self.err(
                label,
                format!(
                    "{}.{vb} is not an input (causality {:?})",
                    self.names[cb], p.var.causality
                ),
            ));
        }
        let vr = p.var.value_reference;
        self.feed(label, cb, vb, vr)?;
        match self.system_inputs.iter_mut().find(|(n, _)| *n == s) {
            Some((_, d)) => d.push((cb, vr, p.kind)),
            None => self.system_inputs.push((s, vec![(cb, vr, p.kind)])),
        }
        Ok(())
    }

    /// An output of one component feeding an input of another: direction, kind and unit
    /// checked, both ports added to the graph.
    fn link(
        &mut self,
        label: &str,
        ca: usize,
        va: &str,
        cb: usize,
        vb: &str,
        raw_units: bool,
    ) -> Result<()> {
        let o = self.port(label, ca, va)?;
        let i = self.port(label, cb, vb)?;
        let problem = if o.var.causality != Causality::Output {
            Some(format!(
                "start connector {}.{va} is not an output (causality {:?})",
                self.names[ca], o.var.causality
            ))
        } else if i.var.causality != Causality::Input {
            Some(format!(
                "end connector {}.{vb} is not an input (causality {:?})",
                self.names[cb], i.var.causality
            ))
        } else if o.kind != i.kind {
            Some(format!(
                "type mismatch: {} output -> {} input",
                o.kind.name(),
                i.kind.name()
            ))
        } else if o.kind == ValueKind::String {
            Some("String connections are not supported".into())
        } else {
            match (&o.unit, &i.unit) {
                (Some(x), Some(y)) if x != y && !raw_units => {
                    Some(format!("unit mismatch: '{x}' -> '{y}'"))
                }
                _ => None,
            }
        };
        if let Some(p) = problem {
            return Err(self.err(label, p));
        }
        self.feed(label, cb, vb, i.var.value_reference)?;
        let oi = self.graph.output(ca, va);
        if oi == self.out_ports[ca].len() {
            self.out_ports[ca].push((o.var.value_reference, o.kind));
        }
        let ii = self.graph.input(cb, vb);
        if ii == self.in_ports[cb].len() {
            self.in_ports[cb].push((i.var.value_reference, i.kind));
        }
        self.graph.edges.push(((ca, oi), (cb, ii)));
        Ok(())
    }

    /// Direct feedthrough between the connected ports of each component.
    fn feedthrough(&mut self) {
        for (c, fmu) in self.fmus.iter().enumerate() {
            for (o, &(vo, _)) in self.out_ports[c].iter().enumerate() {
                for (i, &(vi, _)) in self.in_ports[c].iter().enumerate() {
                    if fmu.output_depends_on(vo, vi) {
                        self.graph.feedthrough[c][o].push(i);
                    }
                }
            }
        }
    }
}

impl System {
    /// Checks a description against its FMUs (one per component, in order): unknown component
    /// or connector, connector direction, type and unit mismatches, inputs connected twice,
    /// parameter values. Errors name the description's file and the element.
    pub fn new(desc: &SystemDescription, fmus: Vec<Arc<Fmu>>) -> Result<System> {
        let mut w = Wiring::new(desc, &fmus);
        for conn in &desc.connections {
            w.connect(conn)?;
        }
        w.feedthrough();
        let Wiring {
            names,
            graph,
            out_ports,
            in_ports,
            connected,
            system_inputs,
            ..
        } = w;
        let mut sys = System {
            file: desc.file.clone(),
            names,
            fmus,
            graph,
            step_of: desc.components.iter().map(|c| c.step).collect(),
            out_ports,
            in_ports,
            connected,
            system_inputs,
            settings: Vec::new(),
            start_time: desc.start_time,
            stop_time: desc.stop_time,
        };
        for p in &desc.parameters {
            if let Some(s) = sys.check_parameter(p)? {
                sys.settings.push(s);
            }
        }
        Ok(sys)
    }

    fn check_parameter(&self, p: &ParameterValue) -> Result<Option<Setting>> {
        let Some(c) = self.names.iter().position(|n| *n == p.component) else {
            return Err(Error::new(
                &p.origin,
                "",
                format!("unknown component '{}'", p.component),
            ));
        };
        let fmu = &self.fmus[c];
        let Some(v) = fmu.variable(&p.variable) else {
            if p.lenient {
                return Ok(None);
            }
            return Err(Error::new(
                &p.origin,
                "",
                format!(
                    "component '{}' ({}) has no variable '{}'",
                    p.component, fmu.file, p.variable
                ),
            ));
        };
        let where_ = format!("{}.{}", p.component, p.variable);
        settable(v).map_err(|m| Error::new(&p.origin, &where_, m))?;
        let kind = kind_of(fmu, v).ok_or_else(|| {
            Error::new(
                &p.origin,
                &where_,
                format!("type {:?} is not supported", v.var_type),
            )
        })?;
        let value = literal_for(kind, &p.value).map_err(|m| Error::new(&p.origin, &where_, m))?;
        if let (Some(a), Some(b)) = (&p.unit, fmu.unit_of(v)) {
            if *a != b {
                return Err(Error::new(
                    &p.origin,
                    &where_,
                    format!(
                        "unit mismatch: the parameter set gives '{a}', the variable is in '{b}'"
                    ),
                ));
            }
        }
        Ok(Some(Setting {
            comp: c,
            vr: v.value_reference,
            kind,
            value,
            origin: p.origin.clone(),
        }))
    }

    /// Resolves `comp.var` to (component, variable).
    pub fn lookup(&self, name: &str) -> std::result::Result<(usize, &ScalarVariable), String> {
        let (c, v) = name
            .split_once('.')
            .ok_or_else(|| format!("'{name}' is not of the form component.variable"))?;
        let ci = self.names.iter().position(|n| n == c).ok_or_else(|| {
            format!(
                "unknown component '{c}' (components: {})",
                self.names.join(", ")
            )
        })?;
        let var = self.fmus[ci].variable(v).ok_or_else(|| {
            format!(
                "component '{c}' ({}) has no variable '{v}'",
                self.fmus[ci].file
            )
        })?;
        Ok((ci, var))
    }

    /// The Gauss–Seidel schedule with each algebraic loop broken by lagging one of its
    /// connections ([`crate::graph`]), with a warning on stderr naming the loop and the lag.
    pub fn gauss_seidel_lagging(&self) -> Vec<Step> {
        let (steps, lags) = self.graph.gauss_seidel_lagging();
        for l in &lags {
            eprintln!(
                "cosim: warning: {}: algebraic loop {}: Gauss–Seidel lags {} -> {} (written last in each exchange; the outputs that depend on it directly see its value from the previous communication point)",
                self.file,
                l.cycle.join(" -> "),
                l.from,
                l.to
            );
        }
        steps
    }

    /// The Gauss–Seidel schedule, or the algebraic-loop error.
    pub fn gauss_seidel(&self) -> Result<Vec<Step>> {
        self.graph.gauss_seidel().map_err(|cyc| {
            let mut comps: Vec<&str> = cyc
                .iter()
                .filter_map(|p| p.split_once('.').map(|(c, _)| c))
                .collect();
            comps.dedup();
            let mut path = cyc.join(" -> ");
            if let Some(f) = cyc.first() {
                path.push_str(" -> ");
                path.push_str(f);
            }
            Error::new(
                &self.file,
                "algebraic loop",
                format!(
                    "a cycle of direct feedthrough through components {}: {path} (each output feeds the next input; each input feeds the next output directly); Gauss–Seidel cannot order it: use --algorithm jacobi or a component without direct feedthrough",
                    comps.join(", ")
                ),
            )
        })
    }
}

// ---------------------------------------------------------------- run-time structures

/// CSV inputs of one component: value references, table columns and buffers.
struct CsvSet {
    comp: usize,
    batch: SetBatch, // *_src hold table columns
}

struct CsvInputs {
    table: InputTable,
    sets: Vec<CsvSet>,
    cursor: usize,
    interpolate: bool,
}

impl CsvInputs {
    fn apply(&mut self, insts: &mut [Instance], at: &[bool], t: f64) -> Result<()> {
        self.table.seek(t, &mut self.cursor);
        let c = self.cursor;
        for s in &mut self.sets {
            if !at[s.comp] {
                continue;
            }
            let b = &mut s.batch;
            for (d, &k) in b.r_buf.iter_mut().zip(&b.r_src) {
                *d = self.table.value(k, t, c, self.interpolate);
            }
            for (d, &k) in b.i_buf.iter_mut().zip(&b.i_src) {
                *d = self.table.value(k, t, c, false).round() as i32;
            }
            for (d, &k) in b.b_buf.iter_mut().zip(&b.b_src) {
                *d = self.table.value(k, t, c, false) != 0.0;
            }
            b.write(&mut insts[s.comp])?;
        }
        Ok(())
    }
}

struct ErrorControl {
    tol: f64,
    /// Per component: all its real outputs.
    groups: Vec<ErrGroup>,
    backup: Values,
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub steps: u64,
    pub rows: u64,
    /// Rejected steps (error control).
    pub rejected: u64,
    /// Set when a component asked to stop.
    pub terminated_at: Option<f64>,
    pub wall: Duration,
}

/// An instantiated, initialized system, ready to step.
pub struct Simulation {
    file: String,
    pub names: Vec<String>,
    insts: Vec<Instance>,
    mult: Vec<u64>,
    next: Vec<u64>,
    /// Per component: whether it takes part at the current point, and whether its recorded
    /// variables are read there.
    at: Vec<bool>,
    full: Vec<bool>,
    all: Vec<bool>,
    plan: ExchangePlan,
    csv: Option<CsvInputs>,
    /// Column names after `time`.
    pub columns: Vec<String>,
    block: RowBlock,
    t0: f64,
    h: f64,
    n_steps: u64,
    out_every: u64,
    ec: Option<ErrorControl>,
    progress: bool,
    /// Communication points done so far (bench).
    n_done: u64,
}

/// Error control: steps h/2^k, k = 0 … KMAX; time in ticks of h/2^(KMAX+1), so that the
/// smallest step still has two whole half steps.
const KMAX: u32 = 10;
const TICK_BITS: u32 = KMAX + 1;

fn multiple_of(x: f64, h: f64) -> Option<u64> {
    let m = (x / h).round();
    if m >= 1.0 && (m * h - x).abs() <= 1e-9 * x.abs().max(h) {
        Some(m as u64)
    } else {
        None
    }
}

fn output_error(e: std::io::Error) -> Error {
    Error::new("", "output", format!("cannot write: {e}"))
}

// ---------------------------------------------------------------- set-up, stage by stage

/// Stage 1: the time grid t_n = t0 + n·h, n = 0 … n_steps, rows every `out_every` points.
struct Timing {
    t0: f64,
    t_stop: f64,
    h: f64,
    n_steps: u64,
    out_every: u64,
}

impl Timing {
    fn of(sys: &System, opts: &Options) -> Result<Timing> {
        let h = opts.step;
        if !(h > 0.0 && h.is_finite()) {
            return Err(Error::new(
                "",
                "--step",
                format!("must be positive, not {h}"),
            ));
        }
        let t0 = opts.start_time.or(sys.start_time).unwrap_or(0.0);
        let t_stop = opts.stop_time.or(sys.stop_time).ok_or_else(|| {
            Error::new(
                &sys.file,
                "DefaultExperiment",
                "no stop time: give --stop-time or ssd:DefaultExperiment@stopTime",
            )
        })?;
        let n_steps = multiple_of(t_stop - t0, h).ok_or_else(|| {
            Error::new(
                "",
                "--stop-time",
                format!(
                    "stop time − start time = {} is not a positive whole number of steps of {h}",
                    t_stop - t0
                ),
            )
        })?;
        let out_every = match opts.output_interval {
            None => 1,
            Some(dt) => multiple_of(dt, h).ok_or_else(|| {
                Error::new(
                    "",
                    "--output-interval",
                    format!("{dt} is not a multiple of the step {h}"),
                )
            })?,
        };
        Ok(Timing {
            t0,
            t_stop,
            h,
            n_steps,
            out_every,
        })
    }
}

/// Stage 2: each component's own step as a multiple of h (SSD annotation, then
/// `--component-step`).
fn own_steps(sys: &System, opts: &Options, h: f64) -> Result<Vec<u64>> {
    let mut mult = vec![1u64; sys.names.len()];
    for (c, s) in sys.step_of.iter().enumerate() {
        if let Some(s) = s {
            mult[c] = multiple_of(*s, h).ok_or_else(|| {
                Error::new(
                    &sys.file,
                    format!("Component {} CommunicationStep", sys.names[c]),
                    format!("{s} is not a multiple of the base step {h}"),
                )
            })?;
        }
    }
    for (name, s) in &opts.component_steps {
        let c = sys.names.iter().position(|x| x == name).ok_or_else(|| {
            Error::new(
                "",
                "--component-step",
                format!("unknown component '{name}'"),
            )
        })?;
        mult[c] = multiple_of(*s, h).ok_or_else(|| {
            Error::new(
                "",
                "--component-step",
                format!("{s} for {name} is not a multiple of the base step {h}"),
            )
        })?;
    }
    Ok(mult)
}

impl ErrorControl {
    /// Stage 3: error control, when asked for: every FMU can save its state, one base step.
    fn plan(sys: &System, opts: &Options, mult: &[u64]) -> Result<Option<ErrorControl>> {
        let Some(tol) = opts.error_control else {
            return Ok(None);
        };
        if tol.is_nan() || tol <= 0.0 {
            return Err(Error::new("", "--error-control", "must be positive"));
        }
        if mult.iter().any(|&m| m != 1) {
            return Err(Error::new(
                "",
                "--error-control",
                "cannot be combined with components at their own steps",
            ));
        }
        let cannot: Vec<String> = sys
            .fmus
            .iter()
            .zip(&sys.names)
            .filter(|(f, _)| !f.can_get_and_set_state())
            .map(|(f, nm)| format!("{nm} ({})", f.file))
            .collect();
        if !cannot.is_empty() {
            return Err(Error::new(
                "",
                "--error-control",
                format!(
                    "needs FMUs that can get and set their state (canGetAndSetFMUstate); these cannot: {}",
                    cannot.join(", ")
                ),
            ));
        }
        let groups = (0..sys.names.len())
            .map(|c| {
                let vrs: Vec<u32> = sys.fmus[c]
                    .outputs()
                    .filter(|v| kind_of(&sys.fmus[c], v) == Some(ValueKind::Real))
                    .map(|v| v.value_reference)
                    .collect();
                let k = vrs.len();
                (c, vrs, vec![0.0; k], vec![0.0; k])
            })
            .collect();
        Ok(Some(ErrorControl {
            tol,
            groups,
            backup: Values::default(),
        }))
    }
}

/// Stage 4: the variables to record, in column order: `--record`, or every non-String output
/// of every component.
fn recorded_variables(sys: &System, opts: &Options) -> Result<Vec<Recorded>> {
    let mut rec = Vec::new();
    if opts.record.is_empty() {
        for (c, fmu) in sys.fmus.iter().enumerate() {
            for v in fmu.outputs() {
                if let Some(kind) = kind_of(fmu, v).filter(|k| *k != ValueKind::String) {
                    rec.push(Recorded {
                        comp: c,
                        vr: v.value_reference,
                        kind,
                        name: format!("{}.{}", sys.names[c], v.name),
                        is_output: true,
                    });
                }
            }
        }
        return Ok(rec);
    }
    for name in &opts.record {
        let el = format!("--record {name}");
        let (c, v) = sys.lookup(name).map_err(|m| Error::new("", &el, m))?;
        let kind = kind_of(&sys.fmus[c], v)
            .filter(|k| *k != ValueKind::String)
            .ok_or_else(|| {
                Error::new("", &el, format!("type {:?} cannot be recorded", v.var_type))
            })?;
        rec.push(Recorded {
            comp: c,
            vr: v.value_reference,
            kind,
            name: name.clone(),
            is_output: v.causality == Causality::Output,
        });
    }
    Ok(rec)
}

/// Stage 5: the exchange plan of the chosen algorithm, with the recording laid onto it.
fn exchange_plan(sys: &System, opts: &Options) -> Result<ExchangePlan> {
    let steps = match opts.algorithm {
        Algorithm::GaussSeidel => sys.gauss_seidel_lagging(),
        Algorithm::Jacobi => sys.graph.jacobi(),
    };
    let rec = recorded_variables(sys, opts)?;
    let ports = Ports {
        fmus: &sys.fmus,
        outputs: &sys.out_ports,
        inputs: &sys.in_ports,
        edges: &sys.graph.edges,
    };
    Ok(ExchangePlan::build(&ports, &steps, &rec))
}

/// Stage 6: the parameter settings: the system's (SSV bindings), then `--param`.
fn settings(sys: &System, opts: &Options) -> Result<Vec<Setting>> {
    let mut settings = sys.settings.clone();
    for (name, value) in &opts.params {
        let el = format!("--param {name}={value}");
        let (c, v) = sys.lookup(name).map_err(|m| Error::new("", &el, m))?;
        settable(v).map_err(|m| Error::new("", &el, format!("{name} {m}")))?;
        let kind = kind_of(&sys.fmus[c], v).ok_or_else(|| {
            Error::new("", &el, format!("type {:?} is not supported", v.var_type))
        })?;
        let lit = parse_value(kind, value).map_err(|m| Error::new("", &el, m))?;
        settings.push(Setting {
            comp: c,
            vr: v.value_reference,
            kind,
            value: lit,
            origin: el,
        });
    }
    Ok(settings)
}

/// Stage 7: instances, their parameter values set.
fn instantiate(
    sys: &System,
    opts: &Options,
    settings: &[Setting],
    scratch: usize,
) -> Result<Vec<Instance>> {
    let mut insts = Vec::with_capacity(sys.names.len());
    for (fmu, name) in sys.fmus.iter().zip(&sys.names) {
        let mut inst = Instance::new(fmu, name, opts.log)?;
        inst.reserve_scratch(scratch.max(64));
        insts.push(inst);
    }
    for s in settings {
        let inst = &mut insts[s.comp];
        let r = match (&s.value, s.kind) {
            (Literal::Real(x), _) => inst.set_real(&[s.vr], &[*x]),
            (Literal::Integer(i), _) => inst.set_integer(&[s.vr], &[*i as i32]),
            (Literal::Boolean(b), _) => inst.set_boolean(&[s.vr], &[*b]),
            (Literal::String(x), _) => inst.set_string(s.vr, x),
        };
        r.map_err(|e| Error::new(&s.origin, e.element, e.problem))?;
    }
    Ok(insts)
}

impl CsvInputs {
    /// Stage 8: the CSV input table, each column resolved to the inputs it feeds.
    fn plan(sys: &System, opts: &Options, insts: &mut [Instance]) -> Result<Option<CsvInputs>> {
        let Some(p) = &opts.input else {
            return Ok(None);
        };
        let table = InputTable::load(p)?;
        let mut sets: Vec<CsvSet> = Vec::new();
        for (col, name) in table.columns.iter().enumerate() {
            for (c, vr, k) in Self::destinations(sys, &table.file, name)? {
                let i = match sets.iter().position(|s| s.comp == c) {
                    Some(i) => i,
                    None => {
                        sets.push(CsvSet {
                            comp: c,
                            batch: SetBatch::default(),
                        });
                        sets.len() - 1
                    }
                };
                sets[i].batch.push(k, vr, col);
            }
        }
        for s in &sets {
            insts[s.comp].reserve_scratch(s.batch.len());
        }
        Ok(Some(CsvInputs {
            table,
            sets,
            cursor: 0,
            interpolate: !opts.input_hold,
        }))
    }

    /// The inputs a column feeds: those of a system input connector, or one unconnected
    /// component input `comp.var`.
    fn destinations(sys: &System, file: &str, name: &str) -> Result<Destinations> {
        if let Some((_, d)) = sys.system_inputs.iter().find(|(s, _)| s == name) {
            return Ok(d.clone());
        }
        let el = format!("column {name}");
        let (c, v) = sys.lookup(name).map_err(|m| Error::new(file, &el, m))?;
        if v.causality != Causality::Input {
            return Err(Error::new(
                file,
                &el,
                format!("{name} is not an input (causality {:?})", v.causality),
            ));
        }
        if let Some(conn) = sys.connected.get(&(c, v.value_reference)) {
            return Err(Error::new(
                file,
                &el,
                format!("input {name} is connected ({conn}): it cannot also come from the CSV"),
            ));
        }
        let k = kind_of(&sys.fmus[c], v)
            .filter(|k| *k != ValueKind::String)
            .ok_or_else(|| {
                Error::new(file, &el, format!("type {:?} is not supported", v.var_type))
            })?;
        Ok(vec![(c, v.value_reference, k)])
    }
}

impl Simulation {
    /// Instantiates, sets parameters, initializes. See the module documentation.
    pub fn new(sys: &System, opts: &Options) -> Result<Simulation> {
        let n = sys.names.len();
        let time = Timing::of(sys, opts)?;
        let mult = own_steps(sys, opts, time.h)?;
        let mut ec = ErrorControl::plan(sys, opts, &mult)?;
        let plan = exchange_plan(sys, opts)?;
        let settings = settings(sys, opts)?;
        let mut insts = instantiate(sys, opts, &settings, plan.max_bool_batch)?;
        let csv = CsvInputs::plan(sys, opts, &mut insts)?;
        if let Some(e) = &mut ec {
            e.backup = plan.values.clone();
        }
        let mut sim = Simulation {
            file: sys.file.clone(),
            names: sys.names.clone(),
            insts,
            mult,
            next: vec![0; n],
            at: vec![true; n],
            full: vec![true; n],
            all: vec![true; n],
            columns: plan.schema.columns.iter().map(|c| c.name.clone()).collect(),
            block: RowBlock::new(&plan.schema, BLOCK_ROWS),
            plan,
            csv,
            t0: time.t0,
            h: time.h,
            n_steps: time.n_steps,
            out_every: time.out_every,
            ec,
            progress: opts.progress,
            n_done: 0,
        };
        sim.initialize(time.t_stop)?;
        Ok(sim)
    }

    /// Enter initialization mode, one exchange at t0, exit.
    fn initialize(&mut self, t_stop: f64) -> Result<()> {
        for inst in &mut self.insts {
            inst.enter_initialization_mode(None, self.t0, Some(t_stop))?;
        }
        self.exchange_at(self.t0, true)?;
        for inst in &mut self.insts {
            inst.exit_initialization_mode()?;
        }
        Ok(())
    }

    /// The exchange at time t: CSV inputs, then the plan; `all`: every component takes part
    /// and reads its recorded variables, else as `at` and `full` say.
    #[inline]
    fn exchange_at(&mut self, t: f64, all: bool) -> Result<()> {
        let (at, full) = if all {
            (&self.all, &self.all)
        } else {
            (&self.at, &self.full)
        };
        if let Some(csv) = &mut self.csv {
            csv.apply(&mut self.insts, at, t)?;
        }
        self.plan.exchange(&mut self.insts, at, full)
    }

    /// Appends the row at time t; a full block goes to the sink.
    #[inline]
    fn emit_row(&mut self, t: f64, sink: &mut dyn ResultSink, sum: &mut Summary) -> Result<()> {
        self.plan.gather_row(t, &mut self.block);
        sum.rows += 1;
        if self.block.is_full() {
            sink.write(&mut self.block).map_err(output_error)?;
        }
        Ok(())
    }

    /// The schema of the rows (column names and kinds after `time`).
    #[must_use]
    pub fn schema(&self) -> &Schema {
        &self.plan.schema
    }

    /// Runs to the stop time writing CSV results to `w`, then terminates the instances.
    pub fn run<W: Write>(&mut self, w: W) -> Result<Summary> {
        self.run_into(&mut CsvWriter::new(w))
    }

    /// Runs to the stop time handing the rows to `sink`, then terminates the instances.
    pub fn run_into(&mut self, sink: &mut dyn ResultSink) -> Result<Summary> {
        let start = Instant::now();
        sink.begin(&self.plan.schema).map_err(output_error)?;
        let run = if self.ec.is_some() {
            self.run_error_control(sink)
        } else {
            self.run_fixed(sink)
        };
        let mut sum = match run {
            Ok(sum) => sum,
            Err(e) => {
                // A failed step: the rows computed before it are kept, then the error reported.
                if self.block.rows() > 0 {
                    let _ = sink.write(&mut self.block);
                }
                let _ = sink.finish();
                return Err(e);
            }
        };
        for inst in &mut self.insts {
            inst.terminate()?;
        }
        if self.block.rows() > 0 {
            sink.write(&mut self.block).map_err(output_error)?;
        }
        sink.finish().map_err(output_error)?;
        sum.wall = start.elapsed();
        Ok(sum)
    }

    /// Marks which components take part at point n and which read their recorded variables.
    #[inline]
    fn mark(&mut self, n: u64, out_point: bool) {
        for c in 0..self.at.len() {
            self.at[c] = n == self.next[c] || n == self.n_steps;
            self.full[c] = out_point || self.mult[c] > 1;
        }
    }

    fn run_fixed(&mut self, sink: &mut dyn ResultSink) -> Result<Summary> {
        let mut sum = Summary::default();
        let n_steps = self.n_steps;
        let mut bar = Progress::new(self.progress);
        let mut n: u64 = 0;
        loop {
            let t = self.t0 + n as f64 * self.h;
            let out_point = n % self.out_every == 0 || n == n_steps;
            self.mark(n, out_point);
            self.exchange_at(t, false)?;
            if out_point {
                self.emit_row(t, sink, &mut sum)?;
            }
            if n == n_steps || sum.terminated_at.is_some() {
                break;
            }
            for c in 0..self.insts.len() {
                if self.at[c] {
                    let m = self.mult[c].min(n_steps - n);
                    let out = self.insts[c].do_step(t, m as f64 * self.h, true)?;
                    self.next[c] = n + m;
                    if out == StepOutcome::Terminated {
                        eprintln!(
                            "cosim: {} asked to terminate the simulation at t = {}",
                            self.names[c],
                            self.t0 + (n + m) as f64 * self.h
                        );
                        sum.terminated_at = Some(self.t0 + (n + m) as f64 * self.h);
                    }
                }
            }
            n += 1;
            sum.steps += 1;
            if n & 1023 == 0 {
                bar.update(n, n_steps);
            }
            if sum.terminated_at.is_some() {
                // One more exchange and row at the point reached.
                for c in 0..self.next.len() {
                    self.next[c] = n;
                }
                let t = self.t0 + n as f64 * self.h;
                self.at.iter_mut().for_each(|a| *a = true);
                self.exchange_at(t, true)?;
                self.emit_row(t, sink, &mut sum)?;
                break;
            }
        }
        bar.finish();
        self.n_done = n;
        Ok(sum)
    }

    fn step_all(&mut self, t: f64, h: f64) -> Result<bool> {
        let mut term = false;
        for inst in &mut self.insts {
            term |= inst.do_step(t, h, false)? == StepOutcome::Terminated;
        }
        Ok(term)
    }

    fn save_all(&mut self) -> Result<()> {
        for inst in &mut self.insts {
            inst.save_state()?;
        }
        let ec = self.ec.as_mut().expect("error control");
        let v = &self.plan.values;
        ec.backup.r.copy_from_slice(&v.r);
        ec.backup.i.copy_from_slice(&v.i);
        ec.backup.b.copy_from_slice(&v.b);
        Ok(())
    }

    fn restore_all(&mut self) -> Result<()> {
        for inst in &mut self.insts {
            inst.restore_state()?;
        }
        let ec = self.ec.as_ref().expect("error control");
        let v = &mut self.plan.values;
        v.r.copy_from_slice(&ec.backup.r);
        v.i.copy_from_slice(&ec.backup.i);
        v.b.copy_from_slice(&ec.backup.b);
        Ok(())
    }

    fn read_err(&mut self, second: bool) -> Result<()> {
        let ec = self.ec.as_mut().expect("error control");
        for (c, vrs, a, b) in &mut ec.groups {
            let buf = if second { b } else { a };
            self.insts[*c].get_real(vrs, buf)?;
        }
        Ok(())
    }

    /// The largest error estimate of the two tries of a step.
    fn step_error(&self) -> f64 {
        let ec = self.ec.as_ref().expect("error control");
        let mut err: f64 = 0.0;
        for (_, _, a, b) in &ec.groups {
            for (x, y) in a.iter().zip(b) {
                let e = (x - y).abs() / (ec.tol * (1.0 + y.abs()));
                if e > err || e.is_nan() {
                    err = if e.is_nan() { f64::INFINITY } else { e };
                }
            }
        }
        err
    }

    /// Tries a step of `st` ticks from `tick` as one step and as two halves; returns whether a
    /// component asked to terminate. Leaves the two half steps done.
    fn try_step(&mut self, tick: u64, st: u64, hu: f64) -> Result<bool> {
        let time = |tick: u64| self.t0 + tick as f64 * hu;
        let (t, t_half, t_end) = (time(tick), time(tick + st / 2), time(tick + st));
        self.save_all()?;
        let mut term = self.step_all(t, st as f64 * hu)?;
        self.exchange_at(t_end, true)?;
        self.read_err(false)?;
        self.restore_all()?;
        let half = st / 2;
        term |= self.step_all(t, half as f64 * hu)?;
        self.exchange_at(t_half, true)?;
        term |= self.step_all(t_half, (st - half) as f64 * hu)?;
        self.exchange_at(t_end, true)?;
        self.read_err(true)?;
        Ok(term)
    }

    fn run_error_control(&mut self, sink: &mut dyn ResultSink) -> Result<Summary> {
        let mut sum = Summary::default();
        let hu = self.h / f64::from(1u32 << TICK_BITS);
        let total: u64 = self.n_steps << TICK_BITS;
        let out_ticks: u64 = self.out_every << TICK_BITS;
        let mut bar = Progress::new(self.progress);
        let mut k: u32 = 0;
        let mut tick: u64 = 0;
        let mut warned = false;
        let t0 = self.t0;
        let time = move |tick: u64| t0 + tick as f64 * hu;
        self.exchange_at(time(0), true)?;
        self.emit_row(time(0), sink, &mut sum)?;
        while tick < total {
            let st: u64 = 1 << (TICK_BITS - k);
            let term = match self.try_step(tick, st, hu) {
                Ok(term) => term,
                // A discarded step is one an FMU cannot take in one piece: retry it shorter.
                Err(e) if k < KMAX && crate::fmu::is_discard(&e) => {
                    sum.rejected += 1;
                    self.restore_all()?;
                    k += 1;
                    continue;
                }
                Err(e) => return Err(e),
            };
            let err = self.step_error();
            if err > 1.0 && k < KMAX {
                sum.rejected += 1;
                self.restore_all()?;
                k += 1;
                continue;
            }
            if err > 1.0 && !warned {
                eprintln!(
                    "cosim: error control: tolerance not met at t = {} with the smallest step h/{}; going on",
                    time(tick),
                    1u32 << KMAX
                );
                warned = true;
            }
            tick += st;
            sum.steps += 1;
            if tick % out_ticks == 0 || tick == total {
                self.emit_row(time(tick), sink, &mut sum)?;
            }
            if term {
                sum.terminated_at = Some(time(tick));
                break;
            }
            if err < 0.2 && k > 0 && tick % (2 * st) == 0 {
                k -= 1;
            }
            if tick & 1023 == 0 {
                bar.update(tick, total);
            }
        }
        bar.finish();
        Ok(sum)
    }

    /// Bench floor: `count` rounds of only the FMI calls the exchange makes when nothing is
    /// recorded (every get and set of the plan, on its prepared value references and buffers,
    /// without copying between slots) and every component's doStep at step h.
    pub fn bench_fmi_calls_only(&mut self, count: u64) -> Result<Duration> {
        let start = Instant::now();
        for _ in 0..count {
            let t = self.t0 + self.n_done as f64 * self.h;
            self.plan.fmi_calls_only(&mut self.insts)?;
            for inst in &mut self.insts {
                inst.do_step(t, self.h, true)?;
            }
            self.n_done += 1;
        }
        Ok(start.elapsed())
    }

    /// The file of the system, for messages.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Number of communication steps of a run.
    #[must_use]
    pub fn n_steps(&self) -> u64 {
        self.n_steps
    }
}

/// The progress bar on stderr (`indicatif`): shown only when enabled, stderr is a terminal and
/// the run has lasted over a second.
struct Progress {
    on: bool,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(enabled: bool) -> Progress {
        use std::io::IsTerminal;
        Progress {
            on: enabled && std::io::stderr().is_terminal(),
            start: Instant::now(),
            bar: None,
        }
    }

    fn update(&mut self, done: u64, total: u64) {
        if !self.on {
            return;
        }
        if self.bar.is_none() && self.start.elapsed() < Duration::from_secs(1) {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let style = indicatif::ProgressStyle::with_template(
                "[{bar:40}] {percent:>3}%  {elapsed} elapsed, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("#>-");
            indicatif::ProgressBar::new(total)
                .with_style(style)
                .with_elapsed(self.start.elapsed())
        });
        bar.set_position(done);
    }

    fn finish(&mut self) {
        // The summary line that follows says how long the run took.
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// Loads a system (`.ssp` / `.ssd`), checks it, runs it and writes the results to `out`.
pub fn run_file(
    system: &std::path::Path,
    resources: &[PathBuf],
    opts: &Options,
    out: &std::path::Path,
) -> Result<Summary> {
    let desc = SystemDescription::load(system, resources)?;
    run_description(&desc, opts, out)
}

/// Runs a loaded description, writing the results to `out`: Parquet for a `.parquet` file,
/// else CSV.
pub fn run_description(
    desc: &SystemDescription,
    opts: &Options,
    out: &std::path::Path,
) -> Result<Summary> {
    let fmus = desc.load_fmus()?;
    let sys = System::new(desc, fmus)?;
    let mut sim = Simulation::new(&sys, opts)?;
    let shown = out.display().to_string();
    let mut sink =
        output::open(out).map_err(|e| Error::new(&shown, "", format!("cannot create: {e}")))?;
    sim.run_into(sink.as_mut()).map_err(|mut e| {
        if e.file.is_empty() && e.element == "output" {
            e.file = shown.clone();
        }
        e
    })
}
