//! Parameter values: what the master may set before initialization (the FMI rules), and the
//! values of SSV sets and of `--param` converted to the variable's kind.

use crate::description::ValueKind;
use crate::ssp::Literal;
use model_description::{Causality, Initial, ScalarVariable, Variability};

/// A value to set before initialization.
#[derive(Clone, Debug)]
pub(super) struct Setting {
    pub(super) comp: usize,
    pub(super) vr: u32,
    pub(super) kind: ValueKind,
    pub(super) value: Literal,
    pub(super) origin: String,
}

/// Whether the master may set a variable before initialization (FMI rules: parameters that
/// are not constant, inputs, and variables with initial exact/approx and a start value).
pub(super) fn settable(v: &ScalarVariable) -> std::result::Result<(), String> {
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

pub(super) fn literal_for(kind: ValueKind, lit: &Literal) -> std::result::Result<Literal, String> {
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
pub(super) fn parse_value(kind: ValueKind, s: &str) -> std::result::Result<Literal, String> {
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
