//! Parameter bindings (`ssd:ParameterBindings`): each binding's set (an `.ssv` source or
//! inline values) mapped onto component variables, with its prefix, in order of application.

use super::sources::{resolve_source, Origin};
use super::ssv::{parse_parameter_set, parse_ssv, SsvParameter};
use super::structure::{ParameterValue, SystemDescription};
use crate::error::{Error, Result};
use crate::xml::Element;

impl SystemDescription {
    pub(super) fn read_bindings(
        &mut self,
        o: &Origin,
        component: Option<&str>,
        pb: &Element,
    ) -> Result<()> {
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
