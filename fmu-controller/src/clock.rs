//! Sample clock of a sampled-data controller (interface.md, "Timing").
//!
//! Samples fall at t_k = t_start + k·T with the integer k counted, never accumulated in floating
//! point, so that a run of 10⁶ samples lands exactly on the grid. A communication point t
//! *counts as* t_k when |t − t_k| ≤ 1e-6·T ([`TIME_TOLERANCE`]): this absorbs the round-off of
//! masters that sum h in floating point. Sample t_k is *passed* at t when t − t_k > 1e-6·T.
//!
//! The counter k is the index of the first sample not yet taken. Between steps it is the
//! first sample not passed at the current communication point, and a step [t, t+h) takes every
//! sample from k up to (not including) the first one not passed at t + h: the sample at t
//! itself, the samples strictly inside, none at t + h (that one is taken by the next step, with
//! the inputs the master sets at t + h). A step of any h > 0 is therefore accepted, including
//! the round-off sliver h ≪ T that some masters take at the end of a run: when it ends within
//! the tolerance before t_k it takes nothing and ends *at* t_k.
//!
//! Every comparison is made against the product t_start + k·T, so the rule is exact on that
//! grid; the division (t − t_start)/T only gives the first guess.

use crate::error::{positive, ControllerError};

/// Tolerance, relative to T, within which a communication point counts as a sample instant.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// Largest sample index the clock represents (2⁵³: k·T stays exact in the index).
const MAX_INDEX: f64 = 9.007_199_254_740_992e15;

/// What one communication step [t, t+h) does on the sample grid ([`SampleClock::plan_step`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepPlan {
    /// Samples taken in the step (the one at t if t counts as a sample instant, and every one
    /// strictly inside). 0 for a step that stays between two samples.
    pub samples: u64,
    /// Whether t + h counts as a sample instant (then the outputs there are u_k of the inputs
    /// set at t + h; otherwise they hold the control of the last sample taken).
    pub ends_on_sample: bool,
}

/// Integer sample counter with its period and start time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    t_start: f64,
    period: f64,
    k: u64,
}

impl SampleClock {
    /// Clock at sample 0 = `t_start`. `period` is the parameter `sample_period`.
    pub fn new(t_start: f64, period: f64) -> Result<Self, ControllerError> {
        positive("sample_period", period)?;
        if !t_start.is_finite() {
            return Err(ControllerError::InvalidParameter {
                name: "startTime",
                value: t_start,
                requirement: "must be finite",
            });
        }
        Ok(Self {
            t_start,
            period,
            k: 0,
        })
    }

    /// Sample period T, s.
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Start time t_start, s.
    #[must_use]
    pub fn start_time(&self) -> f64 {
        self.t_start
    }

    /// Index k of the next sample to take.
    #[must_use]
    pub fn index(&self) -> u64 {
        self.k
    }

    /// Time of the next sample to take, t_k = t_start + k·T, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time_of(self.k)
    }

    /// t_j = t_start + j·T, s (a product, never a sum).
    #[must_use]
    pub fn time_of(&self, j: u64) -> f64 {
        self.t_start + j as f64 * self.period
    }

    /// The tolerance 1e-6·T, s.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        TIME_TOLERANCE * self.period
    }

    /// Index of the first sample not passed at `t` (the smallest j with t − t_j ≤ 1e-6·T);
    /// `None` for a non-finite `t` or one beyond 2⁵³ samples.
    #[must_use]
    pub fn first_not_passed(&self, t: f64) -> Option<u64> {
        let x = (t - self.t_start) / self.period - TIME_TOLERANCE;
        if x.is_nan() || x >= MAX_INDEX {
            return None;
        }
        let tol = self.tolerance();
        let mut j = if x > 0.0 { x.ceil() as u64 } else { 0 };
        // The division is only a guess: settle it on the product grid (at most a step or two).
        while j > 0 && t - self.time_of(j - 1) <= tol {
            j -= 1;
        }
        while t - self.time_of(j) > tol {
            j += 1;
        }
        Some(j)
    }

    /// What the communication step [t, t+h) does (module docs). Refuses h ≤ 0 or non-finite,
    /// and a `t` more than one sample away from the counter (a master out of step with the
    /// controller); one sample of slack absorbs a master whose t differs from the end of its
    /// previous step by round-off right at a tolerance boundary.
    pub fn plan_step(&self, t: f64, h: f64) -> Result<StepPlan, ControllerError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ControllerError::NonPositiveStep { h });
        }
        let mismatch = ControllerError::TimeMismatch {
            t,
            expected: self.time(),
        };
        let at_start = self.first_not_passed(t).ok_or(mismatch.clone())?;
        if at_start > self.k.saturating_add(1) || at_start.saturating_add(1) < self.k {
            return Err(mismatch);
        }
        let end = t + h;
        let m = self.first_not_passed(end).ok_or(mismatch)?.max(self.k);
        Ok(StepPlan {
            samples: m - self.k,
            ends_on_sample: self.time_of(m) - end <= self.tolerance(),
        })
    }

    /// Advance the counter by `n` samples.
    pub fn advance(&mut self, n: u64) {
        self.k = self.k.saturating_add(n);
    }

    /// Set the counter (snapshot restore).
    pub fn set_index(&mut self, k: u64) {
        self.k = k;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1e-4;

    fn plan(c: &SampleClock, t: f64, h: f64) -> (u64, bool) {
        let p = c.plan_step(t, h).unwrap();
        (p.samples, p.ends_on_sample)
    }

    #[test]
    fn whole_and_fractional_steps() {
        let mut c = SampleClock::new(0.0, T).unwrap();
        assert_eq!(plan(&c, 0.0, T), (1, true));
        assert_eq!(plan(&c, 0.0, 10.0 * T), (10, true));
        assert_eq!(plan(&c, 0.0, 1e-3), (10, true));
        // half a sample: sample 0 taken at the start, t = T/2 between samples
        assert_eq!(plan(&c, 0.0, 0.5 * T), (1, false));
        // 2.5 samples: 0, 1, 2 taken; 2.5·T between samples
        assert_eq!(plan(&c, 0.0, 2.5 * T), (3, false));
        c.advance(3);
        // from 2.5·T: sample 3 inside, 5·T is a sample instant (not taken)
        assert_eq!(plan(&c, 2.5 * T, 2.5 * T), (2, true));
        // from 2.5·T by a sliver: nothing, still between samples
        assert_eq!(plan(&c, 2.5 * T, 1e-13), (0, false));
        // ending within the tolerance before t_3: nothing taken, ends on sample 3
        assert_eq!(plan(&c, 2.5 * T, 0.5 * T - 5e-11), (0, true));
        // ending just beyond the tolerance before t_3: also nothing, between samples
        assert_eq!(plan(&c, 2.5 * T, 0.5 * T - 2e-10), (0, false));
        // ending within the tolerance after t_3: sample 3 is the end point, not taken
        assert_eq!(plan(&c, 2.5 * T, 0.5 * T + 5e-11), (0, true));
        // beyond it: taken
        assert_eq!(plan(&c, 2.5 * T, 0.5 * T + 2e-10), (1, false));
    }

    #[test]
    fn round_off_slivers_at_a_sample_instant() {
        let mut c = SampleClock::new(0.0, T).unwrap();
        c.advance(10_000);
        // a master summing time lands a few ulps off t_10000 = 1 s
        let t = 0.999_999_999_999_906_2;
        assert_eq!(c.first_not_passed(t), Some(10_000));
        assert_eq!(plan(&c, t, 1.0 - t), (0, true));
        // a step from a point within the tolerance after t_k takes sample k
        assert_eq!(plan(&c, 1.0 + 3e-11, T), (1, true));
    }

    #[test]
    fn refuses_bad_steps_and_a_master_out_of_step() {
        let c = SampleClock::new(0.0, T).unwrap();
        assert!(c.plan_step(0.0, 0.0).is_err());
        assert!(c.plan_step(0.0, -T).is_err());
        assert!(c.plan_step(0.0, f64::NAN).is_err());
        assert!(c.plan_step(0.0, f64::INFINITY).is_err());
        assert!(c.plan_step(f64::NAN, T).is_err());
        assert!(c.plan_step(1e300, T).is_err());
        assert!(matches!(
            c.plan_step(1.0, T),
            Err(ControllerError::TimeMismatch { .. })
        ));
        // within one sample is round-off slack
        assert!(c.plan_step(0.5 * T, T).is_ok());
    }

    #[test]
    fn counter_is_integer_and_grid_exact() {
        let mut c = SampleClock::new(0.25, T).unwrap();
        for _ in 0..1_000_000 {
            c.advance(1);
        }
        assert_eq!(c.index(), 1_000_000);
        assert_eq!(c.time(), 0.25 + 1_000_000.0 * T);
        for j in [0u64, 1, 7, 12_345, 1_000_000] {
            let tj = c.time_of(j);
            assert_eq!(c.first_not_passed(tj), Some(j));
            assert_eq!(c.first_not_passed(tj + 0.9 * c.tolerance()), Some(j));
            assert_eq!(c.first_not_passed(tj + 1.1 * c.tolerance()), Some(j + 1));
        }
        assert!(SampleClock::new(0.0, -1.0).is_err());
    }
}
