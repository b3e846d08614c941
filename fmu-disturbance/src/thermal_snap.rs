//! Thermal snap: impulse or step events at given times (e.g. eclipse exit), optionally repeating
//! with a period (the orbit), that excite the flutter modes.
//!
//! Event `e` occurs at `t_e + j·P` (j = 0, 1, …; once if P = 0) and is applied at the first
//! sample instant at or after it, sample index `k = ⌈(t − t_start)/T⌉` (counted as an integer, so
//! the schedule does not depend on floating-point time accumulation). Occurrences before the
//! start time are skipped. For each flutter mode with snap gain g:
//!
//! - impulse (kind 0) of velocity jump M (`thermal_snap_k_magnitude`, m/s): the modal velocity
//!   jumps, `q̇ += g·M` (a modal impulse per unit modal mass);
//! - step (kind 1) of shift S (`thermal_snap_k_shift`, m): the modal equilibrium shifts,
//!   `u += g·S` (the array's static thermal deformation changes; the mode rings about the new
//!   shape).
//!
//! Each event reads only the parameter of its kind (one unit per parameter); the other is
//! ignored.

use crate::params::{DisturbanceParams, MAX_SNAP_EVENTS};

/// Index meaning "no further occurrence".
pub const NEVER: u64 = u64::MAX;

/// Kind of a snap event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SnapKind {
    /// Modal velocity jump.
    Impulse,
    /// Shift of the modal equilibrium.
    Step,
}

/// One configured event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapEvent {
    /// First occurrence time, s.
    pub time: f64,
    /// Kind.
    pub kind: SnapKind,
    /// The parameter of the event's kind: velocity jump (m/s) of an impulse, equilibrium shift
    /// (m) of a step.
    pub magnitude: f64,
    /// Whether the event takes part at all (enabled and magnitude ≠ 0).
    pub active: bool,
}

/// Progress through the schedule: plain data, part of the model state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SnapState {
    /// Occurrence number j of each event's next occurrence.
    pub next_occurrence: [u64; MAX_SNAP_EVENTS],
    /// Sample index of each event's next occurrence ([`NEVER`] if none).
    pub next_sample: [u64; MAX_SNAP_EVENTS],
}

/// The snap schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalSnap {
    /// The events.
    pub events: [SnapEvent; MAX_SNAP_EVENTS],
    /// Repeat period, s (0: once).
    pub period: f64,
    start_time: f64,
    sample_period: f64,
}

impl ThermalSnap {
    /// Builds the schedule from validated parameters, for a run starting at `start_time`.
    pub fn new(p: &DisturbanceParams, start_time: f64) -> Self {
        let mut events = [SnapEvent {
            time: 0.0,
            kind: SnapKind::Impulse,
            magnitude: 0.0,
            active: false,
        }; MAX_SNAP_EVENTS];
        for (e, ev) in events.iter_mut().enumerate() {
            let q = &p.thermal_snap[e];
            let (kind, magnitude) = if q.kind == 1 {
                (SnapKind::Step, q.shift)
            } else {
                (SnapKind::Impulse, q.magnitude)
            };
            *ev = SnapEvent {
                time: q.time,
                kind,
                magnitude,
                active: p.thermal_snap_enabled && magnitude != 0.0,
            };
        }
        Self {
            events,
            period: p.thermal_snap_period,
            start_time,
            sample_period: p.sample_period,
        }
    }

    /// Sample index of occurrence `j` of event `e`, or [`NEVER`].
    fn sample_of(&self, e: usize, j: u64) -> u64 {
        let ev = &self.events[e];
        if !ev.active || (self.period == 0.0 && j > 0) {
            return NEVER;
        }
        let t = ev.time + j as f64 * self.period;
        let x = (t - self.start_time) / self.sample_period;
        if x < -1e-9 {
            return NEVER; // before the start (only for a non-repeating event)
        }
        let k = (x - 1e-9).ceil().max(0.0);
        if k >= 1.8e19 {
            NEVER
        } else {
            k as u64
        }
    }

    /// The schedule's state at the start of a run: first occurrences at or after the start.
    pub fn initial_state(&self) -> SnapState {
        let mut st = SnapState {
            next_occurrence: [0; MAX_SNAP_EVENTS],
            next_sample: [NEVER; MAX_SNAP_EVENTS],
        };
        for e in 0..MAX_SNAP_EVENTS {
            let ev = &self.events[e];
            if !ev.active {
                continue;
            }
            let mut j = 0u64;
            if self.period > 0.0 && ev.time < self.start_time {
                j = ((self.start_time - ev.time) / self.period - 1e-12)
                    .ceil()
                    .max(0.0) as u64;
                // Guard against round-off: step back/forward to the first occurrence ≥ start.
                while j > 0 && ev.time + (j - 1) as f64 * self.period >= self.start_time {
                    j -= 1;
                }
                while ev.time + j as f64 * self.period < self.start_time - 1e-9 * self.sample_period
                {
                    j += 1;
                }
            }
            st.next_occurrence[e] = j;
            st.next_sample[e] = self.sample_of(e, j);
        }
        st
    }

    /// Calls `apply(kind, magnitude)` for every occurrence due at sample `k` (or earlier and not
    /// yet applied), in event order, and advances the state.
    #[inline]
    pub fn fire(&self, st: &mut SnapState, k: u64, mut apply: impl FnMut(SnapKind, f64)) {
        for e in 0..MAX_SNAP_EVENTS {
            while st.next_sample[e] <= k {
                apply(self.events[e].kind, self.events[e].magnitude);
                st.next_occurrence[e] += 1;
                st.next_sample[e] = self.sample_of(e, st.next_occurrence[e]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::SnapEventParams;

    #[test]
    fn events_land_on_the_right_samples() {
        let mut p = DisturbanceParams {
            thermal_snap_enabled: true,
            thermal_snap_period: 0.5,
            sample_period: 1e-3,
            ..DisturbanceParams::default()
        };
        p.thermal_snap[0].time = 0.2;
        p.thermal_snap[0].magnitude = 1.0;
        p.thermal_snap[1].time = 0.30005; // between samples 300 and 301 → 301
        p.thermal_snap[1].magnitude = 2.0;
        let snap = ThermalSnap::new(&p, 0.0);
        let mut st = snap.initial_state();
        let mut fired = vec![];
        for k in 0..=1300u64 {
            snap.fire(&mut st, k, |_, m| fired.push((k, m)));
        }
        assert_eq!(
            fired,
            vec![(200, 1.0), (301, 2.0), (700, 1.0), (801, 2.0), (1200, 1.0)]
        );
        // Starting later skips earlier occurrences.
        let snap = ThermalSnap::new(&p, 0.75);
        let st = snap.initial_state();
        assert_eq!(st.next_occurrence[0], 2); // 1.2 s
        assert_eq!(st.next_sample[0], 450);
    }

    #[test]
    fn each_kind_reads_its_own_parameter() {
        let mut p = DisturbanceParams {
            thermal_snap_enabled: true,
            sample_period: 1e-3,
            ..DisturbanceParams::default()
        };
        // Impulse: the velocity jump in m/s; its shift is ignored.
        p.thermal_snap[0] = SnapEventParams {
            time: 0.1,
            kind: 0,
            magnitude: 2e-3,
            shift: 7.0,
        };
        // Step: the equilibrium shift in m; its velocity jump is ignored.
        p.thermal_snap[1] = SnapEventParams {
            time: 0.2,
            kind: 1,
            magnitude: 9.0,
            shift: 5e-4,
        };
        // A step with no shift is off even though it has a velocity jump.
        p.thermal_snap[2] = SnapEventParams {
            time: 0.3,
            kind: 1,
            magnitude: 1.0,
            shift: 0.0,
        };
        // An impulse with no velocity jump is off even though it has a shift.
        p.thermal_snap[3] = SnapEventParams {
            time: 0.4,
            kind: 0,
            magnitude: 0.0,
            shift: 1.0,
        };
        let snap = ThermalSnap::new(&p, 0.0);
        assert!(!snap.events[2].active && !snap.events[3].active);
        let mut st = snap.initial_state();
        let mut fired = vec![];
        for k in 0..=500u64 {
            snap.fire(&mut st, k, |kind, m| fired.push((k, kind, m)));
        }
        assert_eq!(
            fired,
            vec![(100, SnapKind::Impulse, 2e-3), (200, SnapKind::Step, 5e-4)]
        );
    }
}
