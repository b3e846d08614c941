//! Stages 1 and 2 of the set-up: the time grid t_n = t0 + n·h (n an integer, never
//! accumulated) and each component's own step H_c = m·h.

use super::options::Options;
use super::system::System;
use crate::error::{Error, Result};

fn multiple_of(x: f64, h: f64) -> Option<u64> {
    let m = (x / h).round();
    if m >= 1.0 && (m * h - x).abs() <= 1e-9 * x.abs().max(h) {
        Some(m as u64)
    } else {
        None
    }
}

/// Stage 1: the time grid t_n = t0 + n·h, n = 0 … n_steps, rows every `out_every` points.
pub(super) struct Timing {
    pub(super) t0: f64,
    pub(super) t_stop: f64,
    pub(super) h: f64,
    pub(super) n_steps: u64,
    pub(super) out_every: u64,
}

impl Timing {
    pub(super) fn of(sys: &System, opts: &Options) -> Result<Timing> {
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
pub(super) fn own_steps(sys: &System, opts: &Options, h: f64) -> Result<Vec<u64>> {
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
