//! Parts of the schema that FMI 2.0 and FMI 3.0 share, and attribute conversions.

use crate::number::{format_f64, parse_bool, parse_f64};
use crate::*;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Default)]
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<XUnit>,
}

#[derive(Serialize, Deserialize)]
pub(crate) struct XUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<XBaseUnit>,
}

#[derive(Serialize, Deserialize, Default)]
pub(crate) struct XBaseUnit {
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none")]
    pub kg: Option<String>,
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none")]
    pub m: Option<String>,
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none")]
    pub s: Option<String>,
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none")]
    pub a: Option<String>,
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<String>,
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none")]
    pub mol: Option<String>,
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none")]
    pub cd: Option<String>,
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none")]
    pub rad: Option<String>,
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<String>,
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
pub(crate) struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<XCategory>,
}

#[derive(Serialize, Deserialize)]
pub(crate) struct XCategory {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
pub(crate) struct XDefaultExperiment {
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub start_time: Option<String>,
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none")]
    pub stop_time: Option<String>,
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub tolerance: Option<String>,
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none")]
    pub step_size: Option<String>,
}

pub(crate) fn b2s(b: bool) -> String {
    if b { "true" } else { "false" }.to_string()
}

/// Integer-typed limits are written without a fractional part.
pub(crate) fn num_for(t: VarType, x: f64) -> String {
    if t.is_real() {
        format_f64(x)
    } else {
        format!("{}", x as i64)
    }
}

pub(crate) fn start_to_str(s: &Start) -> String {
    match s {
        Start::Real(x) => format_f64(*x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b2s(*b),
        Start::String(s) => s.clone(),
    }
}

pub(crate) fn parse_start(t: VarType, s: &str) -> Option<Start> {
    Some(match t {
        VarType::Float64 | VarType::Float32 => {
            Start::Real(parse_f64(s.split_whitespace().next().unwrap_or(""))?)
        }
        VarType::Boolean => Start::Boolean(parse_bool(s.split_whitespace().next().unwrap_or(""))?),
        VarType::String | VarType::Binary => Start::String(s.to_string()),
        VarType::Clock => return None,
        _ => Start::Integer(s.split_whitespace().next()?.parse().ok()?),
    })
}

pub(crate) fn causality_to_str(c: Causality, v: FmiVersion) -> Result<&'static str, Error> {
    Ok(match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::StructuralParameter if v == FmiVersion::Fmi3 => "structuralParameter",
        Causality::StructuralParameter => {
            return Err(Error::new(
                "ModelVariables",
                "structuralParameter does not exist in FMI 2.0",
            ))
        }
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    })
}

pub(crate) fn parse_causality(s: &str) -> Option<Causality> {
    Some(match s {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "structuralParameter" => Causality::StructuralParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        _ => return None,
    })
}

pub(crate) fn variability_to_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn parse_variability(s: &str) -> Option<Variability> {
    Some(match s {
        "constant" => Variability::Constant,
        "fixed" => Variability::Fixed,
        "tunable" => Variability::Tunable,
        "discrete" => Variability::Discrete,
        "continuous" => Variability::Continuous,
        _ => return None,
    })
}

pub(crate) fn initial_to_str(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

pub(crate) fn parse_initial(s: &str) -> Option<Initial> {
    Some(match s {
        "exact" => Initial::Exact,
        "approx" => Initial::Approx,
        "calculated" => Initial::Calculated,
        _ => return None,
    })
}

pub(crate) fn kinds_to_str(k: &[DependencyKind]) -> String {
    k.iter()
        .map(|k| match k {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
            DependencyKind::Tunable => "tunable",
            DependencyKind::Discrete => "discrete",
        })
        .collect::<Vec<_>>()
        .join(" ")
}

pub(crate) fn parse_kinds(s: &str) -> Option<Vec<DependencyKind>> {
    s.split_whitespace()
        .map(|k| {
            Some(match k {
                "dependent" => DependencyKind::Dependent,
                "constant" => DependencyKind::Constant,
                "fixed" => DependencyKind::Fixed,
                "tunable" => DependencyKind::Tunable,
                "discrete" => DependencyKind::Discrete,
                _ => return None,
            })
        })
        .collect()
}

pub(crate) fn opt_num(s: &Option<String>, here: &str) -> Result<Option<f64>, Error> {
    match s {
        None => Ok(None),
        Some(t) => parse_f64(t)
            .map(Some)
            .ok_or_else(|| Error::new(here, format!("'{t}' is not a number"))),
    }
}

pub(crate) fn units_out(units: &[Unit]) -> Option<UnitDefinitions> {
    if units.is_empty() {
        return None;
    }
    let exp = |e: i32| if e == 0 { None } else { Some(e.to_string()) };
    Some(UnitDefinitions {
        units: units
            .iter()
            .map(|u| XUnit {
                name: u.name.clone(),
                base_unit: u.base_unit.as_ref().map(|b| XBaseUnit {
                    kg: exp(b.kg),
                    m: exp(b.m),
                    s: exp(b.s),
                    a: exp(b.a),
                    k: exp(b.k),
                    mol: exp(b.mol),
                    cd: exp(b.cd),
                    rad: exp(b.rad),
                    factor: if b.factor == 1.0 {
                        None
                    } else {
                        Some(format_f64(b.factor))
                    },
                    offset: if b.offset == 0.0 {
                        None
                    } else {
                        Some(format_f64(b.offset))
                    },
                }),
            })
            .collect(),
    })
}

pub(crate) fn units_in(u: Option<&UnitDefinitions>) -> Result<Vec<Unit>, Error> {
    let mut out = Vec::new();
    for x in u.iter().flat_map(|u| u.units.iter()) {
        let here = format!("UnitDefinitions/Unit[name=\"{}\"]/BaseUnit", x.name);
        let exp = |s: &Option<String>, a: &str| -> Result<i32, Error> {
            match s {
                None => Ok(0),
                Some(t) => t.trim().parse().map_err(|_| {
                    Error::new(format!("{here}@{a}"), format!("'{t}' is not an integer"))
                }),
            }
        };
        let base_unit = match &x.base_unit {
            None => None,
            Some(b) => Some(BaseUnit {
                kg: exp(&b.kg, "kg")?,
                m: exp(&b.m, "m")?,
                s: exp(&b.s, "s")?,
                a: exp(&b.a, "A")?,
                k: exp(&b.k, "K")?,
                mol: exp(&b.mol, "mol")?,
                cd: exp(&b.cd, "cd")?,
                rad: exp(&b.rad, "rad")?,
                factor: opt_num(&b.factor, &format!("{here}@factor"))?.unwrap_or(1.0),
                offset: opt_num(&b.offset, &format!("{here}@offset"))?.unwrap_or(0.0),
            }),
        };
        out.push(Unit {
            name: x.name.clone(),
            base_unit,
        });
    }
    Ok(out)
}

pub(crate) fn log_categories_out(c: &[LogCategory]) -> Option<LogCategories> {
    if c.is_empty() {
        return None;
    }
    Some(LogCategories {
        categories: c
            .iter()
            .map(|c| XCategory {
                name: c.name.clone(),
                description: c.description.clone(),
            })
            .collect(),
    })
}

pub(crate) fn log_categories_in(c: Option<&LogCategories>) -> Vec<LogCategory> {
    c.iter()
        .flat_map(|c| c.categories.iter())
        .map(|c| LogCategory {
            name: c.name.clone(),
            description: c.description.clone(),
        })
        .collect()
}

pub(crate) fn default_experiment_out(d: &DefaultExperiment) -> XDefaultExperiment {
    XDefaultExperiment {
        start_time: d.start_time.map(format_f64),
        stop_time: d.stop_time.map(format_f64),
        tolerance: d.tolerance.map(format_f64),
        step_size: d.step_size.map(format_f64),
    }
}

pub(crate) fn default_experiment_in(d: &XDefaultExperiment) -> DefaultExperiment {
    let f = |s: &Option<String>| s.as_deref().and_then(parse_f64);
    DefaultExperiment {
        start_time: f(&d.start_time),
        stop_time: f(&d.stop_time),
        tolerance: f(&d.tolerance),
        step_size: f(&d.step_size),
    }
}

pub(crate) fn serialize_root<T: Serialize>(root: &T) -> Result<String, Error> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    root.serialize(ser)
        .map_err(|e| Error::new("fmiModelDescription", format!("cannot serialize: {e}")))?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}

/// Sets causality, variability and initial of `v` from the attributes of its element `here`
/// (the same attributes in FMI 2.0 and 3.0); unknown values are errors that name the attribute.
pub(crate) fn parse_kind_attrs(
    v: &mut ScalarVariable,
    here: &str,
    causality: Option<&String>,
    variability: Option<&String>,
    initial: Option<&String>,
) -> Result<(), Error> {
    if let Some(c) = causality {
        v.causality = parse_causality(c).ok_or_else(|| {
            Error::new(
                format!("{here}@causality"),
                format!("unknown causality '{c}'"),
            )
        })?;
    }
    if let Some(c) = variability {
        v.variability = parse_variability(c).ok_or_else(|| {
            Error::new(
                format!("{here}@variability"),
                format!("unknown variability '{c}'"),
            )
        })?;
    }
    if let Some(c) = initial {
        v.initial = Some(parse_initial(c).ok_or_else(|| {
            Error::new(format!("{here}@initial"), format!("unknown initial '{c}'"))
        })?);
    }
    Ok(())
}
