//! The **SpacecraftDisturbance** FMU: the on-orbit disturbances that the Stewart platform must
//! isolate, as base motion (`base_x` … `base_dwz`) and as an external wrench on the payload
//! (`ext_fx` … `ext_tz`), under the plant's input names (`docs/interface.md`). The physics core
//! ([`Disturbance`]) is plain Rust without FFI; [`fmu`] exports it through `fmu-export`, mapping
//! [`PARAMETERS`] and [`OUTPUT_NAMES`] (and the bus wrench of [`bus_wrench`]) to FMI variables.
//!
//! Sources, each switched on by a parameter, summed:
//! 1. [`sine`]: sinusoidal base motion (the paper's test; on by default);
//! 2. [`reaction_wheel`]: Masterson–Miller–Grogan empirical harmonic model of a reaction wheel
//!    (default table: Ithaco E-type wheel), constant speed or linear run-up, on the bus or on the
//!    payload;
//! 3. [`flutter`]: solar-array flutter modes reacting on the bus, free or self-sustained;
//! 4. [`thermal_snap`]: impulse / step events that excite the flutter modes;
//! 5. [`random`]: band-limited Gaussian base acceleration with a given PSD;
//! 6. [`quasi_steady`]: quasi-steady bus acceleration (drag: constant, ramped, orbital
//!    variation) as base motion and as a force on a free bus.
//!
//! Force and torque sources move the base through the rigid bus of [`bus`].
//!
//! ```
//! use spacecraft_disturbance::{Disturbance, DisturbanceParams};
//! let p = DisturbanceParams { random_enabled: true, ..DisturbanceParams::default() };
//! let mut d = Disturbance::new(&p, 0.0).unwrap();
//! d.step(0.0, 1e-3); // ten samples of 1e-4 s
//! let y = d.outputs_at(1e-3);
//! assert!(y.base_pose[0].is_finite());
//! ```

// Negated float comparisons (`!(x > 0.0)`) are deliberate: they reject NaN too. Index loops
// mirror the matrix formulas.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop,
    clippy::wrong_self_convention
)]

pub mod bus;
pub mod bus_wrench;
pub mod disturbance;
pub mod flutter;
pub mod fmu;
pub mod params;
pub mod quasi_steady;
pub mod random;
pub mod reaction_wheel;
pub mod rng;
pub mod sine;
pub mod thermal_snap;

pub use disturbance::{
    Disturbance, DisturbanceState, Outputs, StateError, OUTPUT_NAMES, OUTPUT_UNITS, STATE_BYTES,
};
pub use params::{
    DisturbanceParams, FlutterModeParams, HarmonicParams, ParamError, ParamKind, ParamSpec,
    SnapEventParams, MAX_FLUTTER_MODES, MAX_HARMONICS, MAX_SNAP_EVENTS, MICRO_G, PARAMETERS,
    PER_RPM2,
};
