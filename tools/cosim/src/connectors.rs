//! `ssd:Connectors` and the FMUs behind them: the Connectors a component's FMU implies (what
//! `cosim pack` writes into an archive, so that the description cannot drift from the FMUs),
//! and the check that declared Connectors agree with the FMU (what `cosim run` refuses).
//!
//! SSP 1.0 rules followed here: a Connector's kind follows the FMU variable's causality; its
//! type element (`ssc:Real`, `ssc:Integer`, `ssc:Boolean`, `ssc:String`, `ssc:Binary`) must be
//! the variable's ("if the type of the connector differs from the type of the underlying FMU
//! variable this constitutes an error"); `ssc:Real@unit` names a unit defined in the `ssd:Units`
//! of the same file. A Connector without a type or unit takes the variable's.
//!
//! [`SystemDescription::load_fmus`] is here, not in [`crate::ssp`]: loading a description's
//! FMUs includes this check, and the SSP reader stays a layer below it.

use crate::error::{Error, Result};
use crate::fmu::Fmu;
use crate::ssp::{Component, Connector, ConnectorKind, SystemDescription};
use model_description::{BaseUnit, Causality, ModelDescription, VarType};
use std::sync::Arc;

/// The declared unit of a variable (its own, else its declared type's); it lives a layer
/// down, where the loader uses it too.
pub use crate::description::unit_of;

/// A Connector as `cosim pack` writes it.
#[derive(Clone, Debug, PartialEq)]
pub struct ConnectorSpec {
    pub name: String,
    /// `input`, `output`, `parameter` or `calculatedParameter`.
    pub kind: &'static str,
    /// Local name of the SSC type element: `Real`, `Integer`, `Boolean`, `String`, `Binary`.
    pub type_name: &'static str,
    /// Only for `Real`, and only when the FMU defines the unit with its SI base (otherwise the
    /// Connector leaves the unit to the FMU, as SSP allows).
    pub unit: Option<String>,
}

/// The SSC type element of an FMU variable type (`None`: a clock, which SSP 1.0 cannot carry).
#[must_use]
pub fn ssc_type(t: VarType) -> Option<&'static str> {
    Some(match t {
        VarType::Float64 | VarType::Float32 => "Real",
        VarType::Int64
        | VarType::Int32
        | VarType::Int16
        | VarType::Int8
        | VarType::UInt64
        | VarType::UInt32
        | VarType::UInt16
        | VarType::UInt8
        | VarType::Enumeration => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Binary => "Binary",
        VarType::Clock => return None,
    })
}

/// The SSP connector kind of an FMI causality (`None`: not a connector, e.g. a local).
#[must_use]
pub fn kind_of(c: Causality) -> Option<&'static str> {
    Some(match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter | Causality::StructuralParameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Local | Causality::Independent => return None,
    })
}

/// The SI definition of a unit in the FMU's UnitDefinitions (None: undefined, or defined
/// without a BaseUnit).
#[must_use]
pub fn unit_definition<'a>(md: &'a ModelDescription, unit: &str) -> Option<&'a BaseUnit> {
    md.unit_definitions
        .iter()
        .find(|u| u.name == unit)
        .and_then(|u| u.base_unit.as_ref())
}

/// The Connectors of a component: one per output of its FMU and per other variable that
/// `connected` accepts (the inputs, or parameters, that the system connects), in the FMU's
/// order. Unconnected inputs get none (SSP engines wire an unconnected input Connector
/// unpredictably). Locals and clocks are never Connectors.
#[must_use]
pub fn from_model(md: &ModelDescription, connected: &dyn Fn(&str) -> bool) -> Vec<ConnectorSpec> {
    md.variables
        .iter()
        .filter(|v| v.causality == Causality::Output || connected(&v.name))
        .filter_map(|v| {
            let type_name = ssc_type(v.var_type)?;
            let unit = (type_name == "Real")
                .then(|| unit_of(md, v))
                .flatten()
                .filter(|u| unit_definition(md, u).is_some());
            Some(ConnectorSpec {
                name: v.name.clone(),
                kind: kind_of(v.causality)?,
                type_name,
                unit,
            })
        })
        .collect()
}

impl SystemDescription {
    /// The FMUs of the components (loaded now unless the description holds them already),
    /// with their declared Connectors checked against them ([`check`]).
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
        check(self, &out)?;
        Ok(out)
    }
}

/// Checks every declared Connector of every component against its FMU (one per component, in
/// order): the variable exists, and kind, type and unit agree. Errors name the description's
/// file, the component and the Connector.
pub fn check(desc: &SystemDescription, fmus: &[Arc<Fmu>]) -> Result<()> {
    for (c, f) in desc.components.iter().zip(fmus) {
        for (i, k) in c.connectors.iter().enumerate() {
            let el = format!("Component {}/Connector {}", c.name, k.name);
            let err = |p: String| Error::new(&desc.file, &el, p);
            if c.connectors[..i].iter().any(|o| o.name == k.name) {
                return Err(err("is declared twice".into()));
            }
            check_one(c, f, k).map_err(err)?;
        }
    }
    Ok(())
}

fn check_one(c: &Component, f: &Fmu, k: &Connector) -> Result<(), String> {
    let md = &f.md;
    let v = f.variable(&k.name).ok_or_else(|| {
        format!(
            "the component's FMU ({}, {}) has no variable '{}'",
            md.model_name, c.source, k.name
        )
    })?;
    let want = kind_of(v.causality);
    let have = match &k.kind {
        ConnectorKind::Input => "input",
        ConnectorKind::Output => "output",
        ConnectorKind::Parameter => "parameter",
        ConnectorKind::CalculatedParameter => "calculatedParameter",
        ConnectorKind::Inout => "inout",
        ConnectorKind::Other(s) => s.as_str(),
    };
    if want != Some(have) {
        let causality = match want {
            Some(k) => k.to_string(),
            None => format!("{:?}", v.causality).to_lowercase(),
        };
        return Err(format!(
            "kind '{have}' disagrees with the FMU ({}): the variable's causality is {causality}",
            md.model_name
        ));
    }
    if let Some(t) = &k.type_name {
        let t = if t == "Enumeration" { "Integer" } else { t };
        let fmu_t = ssc_type(v.var_type);
        if fmu_t != Some(t) {
            return Err(format!(
                "type ssc:{t} disagrees with the FMU ({}): the variable is {:?}{}",
                md.model_name,
                v.var_type,
                fmu_t.map(|x| format!(" (ssc:{x})")).unwrap_or_default()
            ));
        }
    }
    if let Some(u) = &k.unit {
        let fmu_u = unit_of(md, v);
        if fmu_u.as_deref() != Some(u.as_str()) {
            return Err(format!(
                "unit '{u}' disagrees with the FMU ({}): {}",
                md.model_name,
                match fmu_u {
                    Some(x) => format!("the variable's unit is '{x}'"),
                    None => "the variable declares no unit".into(),
                }
            ));
        }
    }
    Ok(())
}
