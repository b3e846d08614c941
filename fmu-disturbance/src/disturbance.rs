//! The SpacecraftDisturbance model: all sources summed, analytic evaluation where the sources
//! are analytic, a sample clock for the stateful ones, and a plain-data state.
//!
//! Time base. The analytic sources (base sine, reaction wheel) are evaluated exactly at any
//! time `t`. The stateful sources (broadband random filter, flutter modes, thermal snaps) live on
//! the sample grid `t_k = t_start + k·T` (`T = sample_period`, `k` an integer count, never an
//! accumulated float); between samples their contribution is held at the latest sample.
//!
//! Step rule (the same grid rule as the controllers, interface.md "Timing"): a time `t`
//! *reaches* sample k when `t_k − t ≤ 1e-6·T` ([`TIME_TOLERANCE`]), so a communication point
//! within the tolerance of `t_k` counts as `t_k`, and the round-off of a master that sums `h` in
//! floating point neither skips nor repeats a sample. [`Disturbance::step`]`(t, h)` accepts any
//! `h > 0` and advances over every sample reached in `(t, t + h]`: none for a step between two
//! samples (or the round-off sliver `h ≪ T` that ends a run a few ulps after `t_k`), n for
//! `h = n·T`. The comparisons are made against the product `t_start + k·T`; with `h = n·T` on
//! that grid the results are exactly those of the former multiples-only rule.

use crate::bus::RigidBus;
use crate::flutter::{Flutter, ModeState};
use crate::params::{
    DisturbanceParams, ParamError, MAX_FLUTTER_MODES, MAX_SNAP_EVENTS, PARAMETERS,
};
use crate::quasi_steady::QuasiSteadySource;
use crate::random::{RandomSource, RandomState, NX};
use crate::reaction_wheel::ReactionWheel;
use crate::sine::SineSource;
use crate::thermal_snap::{SnapKind, SnapState, ThermalSnap};
use std::fmt;

/// Tolerance, relative to `sample_period`, within which a time counts as a sample instant.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// Largest sample index the grid represents (2⁵³: `k·T` stays exact in `k`).
const MAX_INDEX: f64 = 9.007_199_254_740_992e15;

/// Output names in the order of [`Outputs::to_array`] (interface.md names).
pub const OUTPUT_NAMES: [&str; 24] = [
    "base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz", "base_vx", "base_vy", "base_vz",
    "base_wx", "base_wy", "base_wz", "base_ax", "base_ay", "base_az", "base_dwx", "base_dwy",
    "base_dwz", "ext_fx", "ext_fy", "ext_fz", "ext_tx", "ext_ty", "ext_tz",
];

/// Output units, same order.
pub const OUTPUT_UNITS: [&str; 24] = [
    "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m/s2",
    "m/s2", "m/s2", "rad/s2", "rad/s2", "rad/s2", "N", "N", "N", "N.m", "N.m", "N.m",
];

/// The model's outputs at one time. All vectors in O, SI, DOF order x y z rx ry rz.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Base pose deviation: translation (m), rotation vector (rad).
    pub base_pose: [f64; 6],
    /// Base velocity (m/s) and angular velocity (rad/s).
    pub base_velocity: [f64; 6],
    /// Base acceleration (m/s²) and angular acceleration (rad/s²).
    pub base_acceleration: [f64; 6],
    /// External wrench on the payload: force (N) at its centre of mass, torque (N·m) about it.
    pub ext_wrench: [f64; 6],
}

impl Outputs {
    /// The 24 outputs in [`OUTPUT_NAMES`] order.
    pub fn to_array(&self) -> [f64; 24] {
        let mut a = [0.0; 24];
        a[0..6].copy_from_slice(&self.base_pose);
        a[6..12].copy_from_slice(&self.base_velocity);
        a[12..18].copy_from_slice(&self.base_acceleration);
        a[18..24].copy_from_slice(&self.ext_wrench);
        a
    }
}

/// The complete dynamic state of a [`Disturbance`]: plain data, copyable, serialisable bit for
/// bit ([`DisturbanceState::to_bytes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceState {
    /// Start time t_start of the sample grid, s.
    pub start_time: f64,
    /// Sample index k (the stateful sources are at t_k = t_start + k·T).
    pub sample_index: u64,
    /// Random source (generator and filter states).
    pub random: RandomState,
    /// Flutter modes.
    pub flutter: [ModeState; MAX_FLUTTER_MODES],
    /// Thermal snap schedule progress.
    pub snap: SnapState,
}

/// Number of 64-bit words in the serialised state.
pub const STATE_WORDS: usize = 5 + 4 + 6 * NX + 3 * MAX_FLUTTER_MODES + 2 * MAX_SNAP_EVENTS;
/// Size of the serialised state in bytes.
pub const STATE_BYTES: usize = 8 * STATE_WORDS;
const STATE_MAGIC: u64 = 0x5344_4953_5442_0001; // "SDISTB" + version 1

/// A serialised state that cannot be restored.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StateError {
    /// Wrong length.
    Length {
        /// Bytes received.
        got: usize,
    },
    /// Not a state of this model (or another format version).
    Magic,
    /// The state was saved by an instance with different parameters.
    Parameters,
    /// The state is not one the model can reach (e.g. an all-zero generator state).
    Invalid,
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateError::Length { got } => {
                write!(
                    f,
                    "serialized state has {got} bytes, expected {STATE_BYTES}"
                )
            }
            StateError::Magic => write!(f, "not a SpacecraftDisturbance state (or other version)"),
            StateError::Parameters => {
                write!(f, "state was saved with different parameters")
            }
            StateError::Invalid => write!(f, "invalid state (all-zero generator state)"),
        }
    }
}

impl std::error::Error for StateError {}

impl DisturbanceState {
    /// Bitwise equality (distinguishes −0.0/0.0 and compares NaNs by bits).
    pub fn bits_eq(&self, other: &Self) -> bool {
        self.to_words(0) == other.to_words(0)
    }

    fn to_words(&self, param_hash: u64) -> [u64; STATE_WORDS] {
        let mut w = [0u64; STATE_WORDS];
        let mut i = 0;
        let mut put = |v: u64| {
            w[i] = v;
            i += 1;
        };
        put(STATE_MAGIC);
        put(param_hash);
        put(self.start_time.to_bits());
        put(self.sample_index);
        put(0); // reserved
        for v in self.random.rng {
            put(v);
        }
        for row in &self.random.x {
            for v in row {
                put(v.to_bits());
            }
        }
        for m in &self.flutter {
            put(m.q.to_bits());
            put(m.v.to_bits());
            put(m.u.to_bits());
        }
        for v in self.snap.next_occurrence {
            put(v);
        }
        for v in self.snap.next_sample {
            put(v);
        }
        debug_assert_eq!(i, STATE_WORDS);
        w
    }

    fn from_words(w: &[u64; STATE_WORDS]) -> (Self, u64) {
        let mut i = 0;
        let mut get = || {
            i += 1;
            w[i - 1]
        };
        let _magic = get();
        let hash = get();
        let start_time = f64::from_bits(get());
        let sample_index = get();
        let _reserved = get();
        let mut rng = [0u64; 4];
        for v in &mut rng {
            *v = get();
        }
        let mut x = [[0.0; NX]; 6];
        for row in &mut x {
            for v in row {
                *v = f64::from_bits(get());
            }
        }
        let mut flutter = [ModeState::default(); MAX_FLUTTER_MODES];
        for m in &mut flutter {
            m.q = f64::from_bits(get());
            m.v = f64::from_bits(get());
            m.u = f64::from_bits(get());
        }
        let mut snap = SnapState {
            next_occurrence: [0; MAX_SNAP_EVENTS],
            next_sample: [0; MAX_SNAP_EVENTS],
        };
        for v in &mut snap.next_occurrence {
            *v = get();
        }
        for v in &mut snap.next_sample {
            *v = get();
        }
        (
            Self {
                start_time,
                sample_index,
                random: RandomState { rng, x },
                flutter,
                snap,
            },
            hash,
        )
    }

    /// Serialises the state (little-endian words: magic, parameter hash, then the fields).
    /// `param_hash` is [`Disturbance::param_hash`] of the owning instance.
    pub fn to_bytes(&self, param_hash: u64) -> [u8; STATE_BYTES] {
        let w = self.to_words(param_hash);
        let mut b = [0u8; STATE_BYTES];
        for (k, v) in w.iter().enumerate() {
            b[8 * k..8 * k + 8].copy_from_slice(&v.to_le_bytes());
        }
        b
    }

    /// Parses a serialised state; returns it with the parameter hash it was saved with.
    pub fn from_bytes(bytes: &[u8]) -> Result<(Self, u64), StateError> {
        if bytes.len() != STATE_BYTES {
            return Err(StateError::Length { got: bytes.len() });
        }
        let mut w = [0u64; STATE_WORDS];
        for (k, v) in w.iter_mut().enumerate() {
            let mut a = [0u8; 8];
            a.copy_from_slice(&bytes[8 * k..8 * k + 8]);
            *v = u64::from_le_bytes(a);
        }
        if w[0] != STATE_MAGIC {
            return Err(StateError::Magic);
        }
        Ok(Self::from_words(&w))
    }
}

/// FNV-1a hash of all parameter values (bits), in table order.
fn hash_params(p: &DisturbanceParams) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..PARAMETERS.len() {
        let v = p.get(i).expect("index in table");
        for byte in v.to_bits().to_le_bytes() {
            h ^= byte as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The SpacecraftDisturbance model.
#[derive(Debug, Clone)]
pub struct Disturbance {
    params: DisturbanceParams,
    param_hash: u64,
    sample_period: f64,
    bus: RigidBus,
    sine: Option<SineSource>,
    quasi_steady: Option<QuasiSteadySource>,
    rwa: Option<ReactionWheel>,
    flutter: Flutter,
    snap: ThermalSnap,
    random: RandomSource,
    state: DisturbanceState,
}

impl Disturbance {
    /// Validates `params` and builds the model with its sample grid starting at `start_time`
    /// (the state is the initial state at `t_start`, snaps due at `t_start` applied).
    pub fn new(params: &DisturbanceParams, start_time: f64) -> Result<Self, ParamError> {
        params.validate()?;
        if !start_time.is_finite() {
            return Err(ParamError::new(
                "start_time",
                format!("start time {start_time} is not finite"),
            ));
        }
        let bus = RigidBus {
            mass: params.bus_mass,
            inertia: params.bus_inertia,
            base_offset: params.bus_base_offset,
        };
        let random = RandomSource::new(params);
        let flutter = Flutter::new(params, &bus);
        let snap = ThermalSnap::new(params, start_time);
        let mut d = Self {
            params: *params,
            param_hash: hash_params(params),
            sample_period: params.sample_period,
            bus,
            sine: params.sine_enabled.then(|| SineSource::new(params)),
            quasi_steady: params
                .quasi_steady_enabled
                .then(|| QuasiSteadySource::new(params)),
            rwa: params.rwa_enabled.then(|| ReactionWheel::new(params, &bus)),
            flutter,
            snap,
            random,
            state: DisturbanceState {
                start_time,
                sample_index: 0,
                random: RandomState {
                    rng: [0; 4],
                    x: [[0.0; NX]; 6],
                },
                flutter: [ModeState::default(); MAX_FLUTTER_MODES],
                snap: SnapState {
                    next_occurrence: [0; MAX_SNAP_EVENTS],
                    next_sample: [0; MAX_SNAP_EVENTS],
                },
            },
        };
        d.reset(start_time);
        Ok(d)
    }

    /// Returns to the initial state with the sample grid starting at `start_time`.
    pub fn reset(&mut self, start_time: f64) {
        if start_time.to_bits() != self.state.start_time.to_bits() {
            self.snap = ThermalSnap::new(&self.params, start_time);
        }
        self.state.start_time = start_time;
        self.state.sample_index = 0;
        self.state.random = self.random.initial_state();
        self.state.flutter = self.flutter.initial_state();
        self.state.snap = self.snap.initial_state();
        self.fire_snaps();
    }

    /// The parameters the model was built with.
    pub fn params(&self) -> &DisturbanceParams {
        &self.params
    }

    /// Hash of the parameters (stored in serialised states to refuse a mismatched restore).
    pub fn param_hash(&self) -> u64 {
        self.param_hash
    }

    /// The rigid bus.
    pub fn bus(&self) -> &RigidBus {
        &self.bus
    }

    /// The reaction wheel, if enabled.
    pub fn reaction_wheel(&self) -> Option<&ReactionWheel> {
        self.rwa.as_ref()
    }

    /// The quasi-steady acceleration source, if enabled.
    pub fn quasi_steady(&self) -> Option<&QuasiSteadySource> {
        self.quasi_steady.as_ref()
    }

    /// The random source.
    pub fn random_source(&self) -> &RandomSource {
        &self.random
    }

    /// Sample period T, s.
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }

    /// Start of the sample grid, s.
    pub fn start_time(&self) -> f64 {
        self.state.start_time
    }

    /// Current sample index k.
    pub fn sample_index(&self) -> u64 {
        self.state.sample_index
    }

    /// Time of the current sample, `t_start + k·T` (a product, not an accumulated sum).
    pub fn time(&self) -> f64 {
        self.time_of_sample(self.state.sample_index)
    }

    /// Time of sample `k`.
    pub fn time_of_sample(&self, k: u64) -> f64 {
        self.state.start_time + k as f64 * self.sample_period
    }

    /// Wheel speed Ω(t), rad/s (0 if the wheel is off).
    pub fn wheel_speed(&self, t: f64) -> f64 {
        self.rwa.as_ref().map_or(0.0, |w| w.profile.speed(t))
    }

    fn fire_snaps(&mut self) {
        let k = self.state.sample_index;
        let modes = &self.flutter.modes;
        let flutter = &mut self.state.flutter;
        self.snap.fire(&mut self.state.snap, k, |kind, magnitude| {
            for (mode, st) in modes.iter().zip(flutter.iter_mut()) {
                if !mode.active {
                    continue;
                }
                let dm = mode.snap_gain * magnitude;
                match kind {
                    SnapKind::Impulse => st.v += dm,
                    SnapKind::Step => st.u += dm,
                }
            }
        });
    }

    /// Advances the stateful sources by `n` samples. No heap allocation.
    pub fn advance_samples(&mut self, n: u64) {
        for _ in 0..n {
            self.random.step(&mut self.state.random);
            for (mode, st) in self.flutter.modes.iter().zip(self.state.flutter.iter_mut()) {
                if mode.active {
                    mode.step(st, self.sample_period);
                }
            }
            self.state.sample_index += 1;
            self.fire_snaps();
        }
    }

    /// Index of the last sample reached at `t` (the largest k with `t_k − t ≤ 1e-6·T`; 0
    /// before the start), compared on the product grid. Saturates at 2⁵³ samples (`None`
    /// beyond, or for a non-finite `t`).
    pub fn last_sample_reached(&self, t: f64) -> Option<u64> {
        let x = (t - self.state.start_time) / self.sample_period + TIME_TOLERANCE;
        if !(x < MAX_INDEX) {
            return None;
        }
        let tol = TIME_TOLERANCE * self.sample_period;
        let mut k = if x > 0.0 { x.floor() as u64 } else { 0 };
        // The division is only a guess: settle it on the product grid (a step at most).
        while self.time_of_sample(k + 1) - t <= tol {
            k += 1;
        }
        while k > 0 && self.time_of_sample(k) - t > tol {
            k -= 1;
        }
        Some(k)
    }

    /// Index of the last sample at or before `t` (within 1e-6·T of a sample); `u64::MAX`
    /// beyond 2⁵³ samples.
    pub fn sample_index_at(&self, t: f64) -> u64 {
        self.last_sample_reached(t).unwrap_or(u64::MAX)
    }

    /// Advances the stateful sources to the last sample reached at `t` (never back). A
    /// non-finite `t`, or one beyond 2⁵³ samples, leaves the state unchanged.
    pub fn advance_to(&mut self, t: f64) {
        if let Some(target) = self.last_sample_reached(t) {
            if target > self.state.sample_index {
                self.advance_samples(target - self.state.sample_index);
            }
        }
    }

    /// One communication step from `t` to `t + h`, any `h > 0`: advances the stateful sources
    /// over every sample reached in (t, t + h] (module docs: to the last sample within 1e-6·T
    /// of or before `t + h`). Returns the number of samples advanced. No heap allocation.
    pub fn step(&mut self, t: f64, h: f64) -> u64 {
        let before = self.state.sample_index;
        self.advance_to(t + h);
        self.state.sample_index - before
    }

    /// The outputs at time `t`: the analytic sources exactly at `t`, the stateful ones at the
    /// current sample (call after [`Disturbance::step`] to `t`).
    pub fn outputs_at(&self, t: f64) -> Outputs {
        let mut o = Outputs::default();
        self.add_analytic(t, &mut o);
        self.add_stateful(&mut o);
        o
    }

    /// The outputs at the current sample time.
    pub fn outputs(&self) -> Outputs {
        self.outputs_at(self.time())
    }

    /// The analytic sources alone (sine, quasi-steady, reaction wheel) at `t`: a pure function of `t`.
    pub fn analytic_outputs_at(&self, t: f64) -> Outputs {
        let mut o = Outputs::default();
        self.add_analytic(t, &mut o);
        o
    }

    /// The stateful sources alone (random, flutter) at the current sample.
    pub fn stateful_outputs(&self) -> Outputs {
        let mut o = Outputs::default();
        self.add_stateful(&mut o);
        o
    }

    fn add_analytic(&self, t: f64, o: &mut Outputs) {
        if let Some(s) = &self.sine {
            s.add_at(
                t,
                &mut o.base_pose,
                &mut o.base_velocity,
                &mut o.base_acceleration,
            );
        }
        if let Some(q) = &self.quasi_steady {
            q.add_at(
                t,
                &mut o.base_pose,
                &mut o.base_velocity,
                &mut o.base_acceleration,
            );
        }
        if let Some(w) = &self.rwa {
            w.add_at(
                t,
                &mut o.base_pose,
                &mut o.base_velocity,
                &mut o.base_acceleration,
                &mut o.ext_wrench,
            );
        }
    }

    fn add_stateful(&self, o: &mut Outputs) {
        self.random.add(
            &self.state.random,
            &mut o.base_pose,
            &mut o.base_velocity,
            &mut o.base_acceleration,
        );
        self.flutter.add(
            &self.state.flutter,
            &mut o.base_pose,
            &mut o.base_velocity,
            &mut o.base_acceleration,
        );
    }

    /// Snapshot of the complete state (plain data).
    pub fn state(&self) -> DisturbanceState {
        self.state
    }

    /// Restores a snapshot taken from an instance with the same parameters. Refuses a state the
    /// model cannot reach (all-zero generator state, non-finite start time).
    pub fn set_state(&mut self, st: &DisturbanceState) -> Result<(), StateError> {
        if st.random.rng == [0; 4] || !st.start_time.is_finite() {
            return Err(StateError::Invalid);
        }
        if st.start_time.to_bits() != self.state.start_time.to_bits() {
            self.snap = ThermalSnap::new(&self.params, st.start_time);
        }
        self.state = *st;
        Ok(())
    }

    /// The complete state serialised to bytes (FMI `serializeFMUstate`).
    pub fn serialize_state(&self) -> [u8; STATE_BYTES] {
        self.state.to_bytes(self.param_hash)
    }

    /// Restores a serialised state; refuses one saved with different parameters.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let (st, hash) = DisturbanceState::from_bytes(bytes)?;
        if hash != self.param_hash {
            return Err(StateError::Parameters);
        }
        self.set_state(&st)
    }
}
