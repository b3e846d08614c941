//! SSV parameter sets (`ssv:ParameterSet`, in a file or inline in a binding) and the literal
//! values they hold.

use super::structure::Literal;
use crate::error::{Error, Result};
use crate::xml::{self, Element};

pub(super) fn parse_num(file: &str, element: &str, attr: &str, s: &str) -> Result<f64> {
    model_description::parse_f64(s).ok_or_else(|| {
        Error::new(
            file,
            element,
            format!("attribute {attr}='{s}' is not a number"),
        )
    })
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

pub(super) fn parse_parameter_set(file: &str, root: &Element) -> Result<Vec<SsvParameter>> {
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
