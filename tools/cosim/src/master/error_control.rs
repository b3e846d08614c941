//! Stage 3 of the set-up: error control by step doubling with FMU-state rollback
//! (`--error-control TOL`): what it needs, checked and prepared once. Its run is
//! [`Simulation::run_error_control`](super::simulation::Simulation) in [`super::stepping`].

use super::options::Options;
use super::system::System;
use crate::description::ValueKind;
use crate::error::{Error, Result};
use crate::exchange::Values;

/// Error-control outputs of one component: (component, value references, y1, y2).
type ErrGroup = (usize, Vec<u32>, Vec<f64>, Vec<f64>);

pub(super) struct ErrorControl {
    pub(super) tol: f64,
    /// Per component: all its real outputs.
    pub(super) groups: Vec<ErrGroup>,
    pub(super) backup: Values,
}

/// Error control: steps h/2^k, k = 0 … KMAX; time in ticks of h/2^(KMAX+1), so that the
/// smallest step still has two whole half steps.
pub(super) const KMAX: u32 = 10;
pub(super) const TICK_BITS: u32 = KMAX + 1;

impl ErrorControl {
    /// Stage 3: error control, when asked for: every FMU can save its state, one base step.
    pub(super) fn plan(sys: &System, opts: &Options, mult: &[u64]) -> Result<Option<ErrorControl>> {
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
                    .filter(|v| ValueKind::of(v, sys.fmus[c].version) == Some(ValueKind::Real))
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
