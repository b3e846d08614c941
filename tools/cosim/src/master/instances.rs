//! Stages 6 and 7 of the set-up: the parameter settings (the system's SSV bindings, then
//! `--param`, which therefore wins) and the instances with those values set.

use super::options::Options;
use super::parameters::{parse_value, settable, Setting};
use super::system::System;
use crate::description::ValueKind;
use crate::error::{Error, Result};
use crate::fmu::Instance;
use crate::ssp::Literal;

/// Stage 6: the parameter settings: the system's (SSV bindings), then `--param`.
pub(super) fn settings(sys: &System, opts: &Options) -> Result<Vec<Setting>> {
    let mut settings = sys.settings.clone();
    for (name, value) in &opts.params {
        let el = format!("--param {name}={value}");
        let (c, v) = sys.lookup(name).map_err(|m| Error::new("", &el, m))?;
        settable(v).map_err(|m| Error::new("", &el, format!("{name} {m}")))?;
        let kind = ValueKind::of(v, sys.fmus[c].version).ok_or_else(|| {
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
pub(super) fn instantiate(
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
