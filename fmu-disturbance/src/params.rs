//! Parameters of the SpacecraftDisturbance model: one plain struct ([`DisturbanceParams`]) and a
//! static table ([`PARAMETERS`]) that declares every parameter under its FMU (snake_case) name
//! with unit, default, range and description, and gives indexed get/set for the FMU wrapper.
//!
//! Every value is SI except where the name says otherwise (`*_rpm`: rpm; `random_psd_x/y/z`:
//! µg²/Hz, 1 µg = 9.80665e-6 m/s²). All parameters are "fixed" (set before the model is built).
//! Booleans and integers are carried through the table as `f64` (0/1, whole numbers); the
//! table's [`ParamSpec::kind`] tells the wrapper which FMI type to declare.

use std::f64::consts::PI;
use std::fmt;

/// Factor from a coefficient per rpm² to one per (rad/s)²: `C[N/(rad/s)²] = C[N/rpm²]·(30/π)²`.
pub const PER_RPM2: f64 = 900.0 / (PI * PI);
/// 1 µg in m/s².
pub const MICRO_G: f64 = 9.80665e-6;
/// Slots in each reaction-wheel harmonic table (radial force, axial force, radial torque).
pub const MAX_HARMONICS: usize = 12;
/// Number of flutter modes.
pub const MAX_FLUTTER_MODES: usize = 3;
/// Number of thermal snap events.
pub const MAX_SNAP_EVENTS: usize = 4;

/// FMI type of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// `Real` (FMI 2) / `Float64` (FMI 3).
    Real,
    /// `Integer` / `Int32`: a whole number within the range.
    Integer,
    /// `Boolean`: 0 (false) or 1 (true) through the table.
    Boolean,
}

/// Declaration of one parameter: everything the FMU wrapper needs for the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// FMU variable name (snake_case, flat naming convention).
    pub name: &'static str,
    /// FMI type.
    pub kind: ParamKind,
    /// Unit string ("" for dimensionless switches, integers and mixed-unit values).
    pub unit: &'static str,
    /// Default value (0/1 for Booleans).
    pub default: f64,
    /// Smallest accepted value (may be `-inf`).
    pub min: f64,
    /// Largest accepted value (may be `inf`).
    pub max: f64,
    /// One-line description.
    pub description: &'static str,
}

/// A parameter value that the model cannot run with. `parameter` names the offending parameter
/// (FMU name, or a `/`-joined group of names) so the FMU can pass a useful message to its logger.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamError {
    /// FMU name of the offending parameter.
    pub parameter: &'static str,
    /// Human-readable explanation, including the rejected value.
    pub message: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, message: impl Into<String>) -> Self {
        Self {
            parameter,
            message: message.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter `{}`: {}",
            self.parameter, self.message
        )
    }
}

impl std::error::Error for ParamError {}

/// One entry of a reaction-wheel harmonic table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicParams {
    /// Harmonic number h (the line is at h·Ω), dimensionless.
    pub harmonic: f64,
    /// Amplitude coefficient C: amplitude C·Ω² (N/(rad/s)² for forces, N·m/(rad/s)² for
    /// torques); 0 leaves the slot unused.
    pub coefficient: f64,
}

/// One solar-array flutter mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterModeParams {
    /// Undamped natural angular frequency ω, rad/s.
    pub omega: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
    /// Effective modal mass m_e, kg: the bus feels the force −m_e·q̈·d at `attach`.
    pub modal_mass: f64,
    /// Direction d of the modal motion in O (normalised by the model).
    pub direction: [f64; 3],
    /// Point of action on the bus, relative to the bus centre of mass, m, in O.
    pub attach: [f64; 3],
    /// Modal displacement at the start (q = amplitude, q̇ = 0), m; the limit-cycle amplitude if
    /// `sustained`.
    pub amplitude: f64,
    /// Self-sustained at `amplitude` (amplitude-regulated limit cycle) instead of decaying.
    pub sustained: bool,
    /// Participation in the thermal snaps (multiplies the velocity jump of every impulse and the shift of every step).
    pub snap_gain: f64,
}

/// One thermal snap event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapEventParams {
    /// Event time, s (applied at the first sample at or after it).
    pub time: f64,
    /// 0: impulse (modal velocity jump); 1: step (shift of the modal equilibrium).
    pub kind: i64,
    /// Modal velocity jump of an impulse, m/s; 0 switches an impulse off.
    pub magnitude: f64,
    /// Shift of the modal equilibrium by a step, m; 0 switches a step off.
    pub shift: f64,
}

/// All parameters of the SpacecraftDisturbance model. Field names are the FMU names; array
/// entries map to numbered FMU names (`bus_inertia[0]` ↔ `bus_inertia_xx`,
/// `rwa_radial_force[2].harmonic` ↔ `rwa_radial_force_harmonic_3`, `flutter[0].omega` ↔
/// `flutter_1_omega`, …); [`PARAMETERS`] is the authoritative list with units and defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceParams {
    /// Sample period T of the stateful sources, s.
    pub sample_period: f64,

    /// Switch: sinusoidal base motion.
    pub sine_enabled: bool,
    /// Amplitude of a translation sine (DOF 0–2), m.
    pub sine_amplitude: f64,
    /// Amplitude of a rotation sine (DOF 3–5), rad.
    pub sine_rotation_amplitude: f64,
    /// Angular frequency, rad/s.
    pub sine_omega: f64,
    /// DOF 0..5 = x y z rx ry rz.
    pub sine_dof: i64,
    /// Phase, rad.
    pub sine_phase: f64,
    /// Start time, s.
    pub sine_start_time: f64,

    /// Bus mass, kg.
    pub bus_mass: f64,
    /// Bus principal inertia (xx, yy, zz) about its centre of mass, kg·m², axes of O.
    pub bus_inertia: [f64; 3],
    /// Base frame origin relative to the bus centre of mass, m, in O.
    pub bus_base_offset: [f64; 3],

    /// Switch: reaction-wheel assembly.
    pub rwa_enabled: bool,
    /// The wheel acts on the payload (external wrench) instead of the bus.
    pub rwa_on_payload: bool,
    /// Wheel speed before the ramp, rpm.
    pub rwa_speed_rpm: f64,
    /// Wheel speed after the ramp, rpm.
    pub rwa_speed_final_rpm: f64,
    /// Ramp start, s.
    pub rwa_ramp_start: f64,
    /// Ramp duration, s.
    pub rwa_ramp_duration: f64,
    /// Spin axis in O (normalised by the model).
    pub rwa_axis: [f64; 3],
    /// Wheel centre relative to the bus (or payload) centre of mass, m, in O.
    pub rwa_mount: [f64; 3],
    /// Static imbalance U_s, kg·m.
    pub rwa_static_imbalance: f64,
    /// Dynamic imbalance U_d, kg·m².
    pub rwa_dynamic_imbalance: f64,
    /// Seed of the harmonics' phases.
    pub rwa_phase_seed: i64,
    /// Radial force harmonics (besides the fundamental from U_s), C in N/(rad/s)².
    pub rwa_radial_force: [HarmonicParams; MAX_HARMONICS],
    /// Axial force harmonics, C in N/(rad/s)².
    pub rwa_axial_force: [HarmonicParams; MAX_HARMONICS],
    /// Radial torque harmonics (besides the fundamental from U_d), C in N·m/(rad/s)².
    pub rwa_radial_torque: [HarmonicParams; MAX_HARMONICS],

    /// Switch: solar-array flutter.
    pub flutter_enabled: bool,
    /// The flutter modes.
    pub flutter: [FlutterModeParams; MAX_FLUTTER_MODES],

    /// Switch: thermal snap events.
    pub thermal_snap_enabled: bool,
    /// Repeat period of the events, s (0: once).
    pub thermal_snap_period: f64,
    /// The snap events.
    pub thermal_snap: [SnapEventParams; MAX_SNAP_EVENTS],

    /// Switch: broadband random base acceleration.
    pub random_enabled: bool,
    /// Seed of the random source.
    pub random_seed: i64,
    /// Lower band edge, Hz.
    pub random_f_low: f64,
    /// Upper band edge, Hz.
    pub random_f_high: f64,
    /// One-sided acceleration PSD per DOF: x y z in µg²/Hz, rx ry rz in (rad/s²)²/Hz.
    pub random_psd: [f64; 6],
    /// Start the filter in its stationary distribution.
    pub random_stationary_start: bool,

    /// Switch: quasi-steady bus acceleration (drag, thrust; [`crate::quasi_steady`]).
    pub quasi_steady_enabled: bool,
    /// Level L, m/s².
    pub quasi_steady_level: f64,
    /// Direction in O (normalised by the model).
    pub quasi_steady_direction: [f64; 3],
    /// Start time t0, s.
    pub quasi_steady_start_time: f64,
    /// Ramp duration D, s (0: a step).
    pub quasi_steady_ramp_duration: f64,
    /// Relative once-per-orbit variation ε.
    pub quasi_steady_orbit_variation: f64,
    /// Orbit period, s.
    pub quasi_steady_orbit_period: f64,
    /// Phase of the orbital variation at t0, rad.
    pub quasi_steady_orbit_phase: f64,
}

/// Conversion between a typed field and the table's `f64` carrier.
trait ParamField {
    fn to_param(&self) -> f64;
    fn from_param(v: f64) -> Self;
}

impl ParamField for f64 {
    fn to_param(&self) -> f64 {
        *self
    }
    fn from_param(v: f64) -> Self {
        v
    }
}

impl ParamField for bool {
    fn to_param(&self) -> f64 {
        if *self {
            1.0
        } else {
            0.0
        }
    }
    fn from_param(v: f64) -> Self {
        v != 0.0
    }
}

impl ParamField for i64 {
    fn to_param(&self) -> f64 {
        *self as f64
    }
    fn from_param(v: f64) -> Self {
        v as i64
    }
}

macro_rules! parameter_table {
    ($( $kind:ident $name:literal [$($path:tt)+] $unit:literal, $def:expr, $min:expr, $max:expr,
        $desc:literal; )*) => {
        /// Every parameter of the model, in a fixed order (the index used by
        /// [`DisturbanceParams::get`] / [`DisturbanceParams::set`]).
        pub const PARAMETERS: &[ParamSpec] = &[
            $( ParamSpec {
                name: $name,
                kind: ParamKind::$kind,
                unit: $unit,
                default: $def,
                min: $min,
                max: $max,
                description: $desc,
            }, )*
        ];

        impl DisturbanceParams {
            fn raw_get(&self, index: usize) -> Option<f64> {
                let mut i = 0usize;
                $(
                    if index == i {
                        return Some(ParamField::to_param(&self.$($path)+));
                    }
                    i += 1;
                )*
                let _ = i;
                None
            }

            fn raw_set(&mut self, index: usize, value: f64) -> bool {
                let mut i = 0usize;
                $(
                    if index == i {
                        self.$($path)+ = ParamField::from_param(value);
                        return true;
                    }
                    i += 1;
                )*
                let _ = i;
                false
            }
        }
    };
}

parameter_table! {
    Real "sample_period" [sample_period] "s", 1e-4, 1e-7, 1.0, "Sample period T of the stateful sources (random filter, flutter modes, thermal snap); their time is counted in whole samples t_k = t_start + k*T.";
    Boolean "sine_enabled" [sine_enabled] "", 1.0, 0.0, 1.0, "Switch: sinusoidal base motion (the paper's test).";
    Real "sine_amplitude" [sine_amplitude] "m", 1e-4, f64::NEG_INFINITY, f64::INFINITY, "Amplitude A of the base sine along x, y or z (sine_dof 0-2); a rotation sine takes sine_rotation_amplitude.";
    Real "sine_omega" [sine_omega] "rad/s", 60.6, 0.0, f64::INFINITY, "Angular frequency w of the base sine.";
    Integer "sine_dof" [sine_dof] "", 0.0, 0.0, 5.0, "DOF of the base sine: 0..5 = x y z rx ry rz.";
    Real "sine_phase" [sine_phase] "rad", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Phase p: pose = A sin(w (t - t0) + p) for t >= t0.";
    Real "sine_start_time" [sine_start_time] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Start time t0 of the base sine (the base is at rest before).";
    Real "bus_mass" [bus_mass] "kg", 500.0, 1e-9, f64::INFINITY, "Mass of the rigid spacecraft bus (everything but the isolated payload).";
    Real "bus_inertia_xx" [bus_inertia[0]] "kg.m2", 300.0, 1e-9, f64::INFINITY, "Bus principal inertia about its centre of mass, axis x of O (bus axes aligned with O).";
    Real "bus_inertia_yy" [bus_inertia[1]] "kg.m2", 350.0, 1e-9, f64::INFINITY, "Bus principal inertia about its centre of mass, axis y of O (bus axes aligned with O).";
    Real "bus_inertia_zz" [bus_inertia[2]] "kg.m2", 400.0, 1e-9, f64::INFINITY, "Bus principal inertia about its centre of mass, axis z of O (bus axes aligned with O).";
    Real "bus_base_offset_x" [bus_base_offset[0]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Position of the base frame origin relative to the bus centre of mass, component x in O.";
    Real "bus_base_offset_y" [bus_base_offset[1]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Position of the base frame origin relative to the bus centre of mass, component y in O.";
    Real "bus_base_offset_z" [bus_base_offset[2]] "m", 0.6, f64::NEG_INFINITY, f64::INFINITY, "Position of the base frame origin relative to the bus centre of mass, component z in O.";
    Boolean "rwa_enabled" [rwa_enabled] "", 0.0, 0.0, 1.0, "Switch: reaction-wheel assembly (Masterson-Miller-Grogan empirical harmonic model).";
    Boolean "rwa_on_payload" [rwa_on_payload] "", 0.0, 0.0, 1.0, "The wheel (or a cryocooler modelled the same way) sits on the payload: its wrench goes to ext_fx..ext_tz instead of moving the bus.";
    Real "rwa_speed_rpm" [rwa_speed_rpm] "rpm", 1500.0, f64::NEG_INFINITY, f64::INFINITY, "Wheel speed before the ramp (constant speed if equal to rwa_speed_final_rpm).";
    Real "rwa_speed_final_rpm" [rwa_speed_final_rpm] "rpm", 1500.0, f64::NEG_INFINITY, f64::INFINITY, "Wheel speed after the ramp.";
    Real "rwa_ramp_start" [rwa_ramp_start] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Time at which the linear speed ramp starts.";
    Real "rwa_ramp_duration" [rwa_ramp_duration] "s", 0.0, 0.0, f64::INFINITY, "Duration of the linear speed ramp (0: a speed step, phase stays continuous).";
    Real "rwa_axis_x" [rwa_axis[0]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Wheel spin axis, component x in O (normalised by the model).";
    Real "rwa_axis_y" [rwa_axis[1]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Wheel spin axis, component y in O (normalised by the model).";
    Real "rwa_axis_z" [rwa_axis[2]] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Wheel spin axis, component z in O (normalised by the model).";
    Real "rwa_mount_x" [rwa_mount[0]] "m", 0.4, f64::NEG_INFINITY, f64::INFINITY, "Wheel centre relative to the bus centre of mass (to the payload centre of mass if rwa_on_payload), component x in O.";
    Real "rwa_mount_y" [rwa_mount[1]] "m", 0.3, f64::NEG_INFINITY, f64::INFINITY, "Wheel centre relative to the bus centre of mass (to the payload centre of mass if rwa_on_payload), component y in O.";
    Real "rwa_mount_z" [rwa_mount[2]] "m", -0.2, f64::NEG_INFINITY, f64::INFINITY, "Wheel centre relative to the bus centre of mass (to the payload centre of mass if rwa_on_payload), component z in O.";
    Real "rwa_static_imbalance" [rwa_static_imbalance] "kg.m", 7.160e-6, 0.0, f64::INFINITY, "Static imbalance U_s: fundamental radial force U_s*W^2 (default: Ithaco E-type wheel, 0.7160 g.cm).";
    Real "rwa_dynamic_imbalance" [rwa_dynamic_imbalance] "kg.m2", 2.9536e-6, 0.0, f64::INFINITY, "Dynamic imbalance U_d: fundamental radial torque U_d*W^2 (default: Ithaco E-type wheel, 29.536 g.cm2).";
    Integer "rwa_phase_seed" [rwa_phase_seed] "", 1.0, 0.0, 2147483647.0, "Seed of the harmonics' phases (uniform on [0, 2 pi), one per table slot).";
    Real "rwa_radial_force_harmonic_1" [rwa_radial_force[0].harmonic] "1", 2.0, 0.0, f64::INFINITY, "Harmonic number h_1 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_1" [rwa_radial_force[0].coefficient] "N/(rad/s)2", 2.984e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_1 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_2" [rwa_radial_force[1].harmonic] "1", 3.0, 0.0, f64::INFINITY, "Harmonic number h_2 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_2" [rwa_radial_force[1].coefficient] "N/(rad/s)2", 7.77e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_2 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_3" [rwa_radial_force[2].harmonic] "1", 4.0, 0.0, f64::INFINITY, "Harmonic number h_3 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_3" [rwa_radial_force[2].coefficient] "N/(rad/s)2", 1.036e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_3 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_4" [rwa_radial_force[3].harmonic] "1", 4.43, 0.0, f64::INFINITY, "Harmonic number h_4 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_4" [rwa_radial_force[3].coefficient] "N/(rad/s)2", 1.28e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_4 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_5" [rwa_radial_force[4].harmonic] "1", 5.0, 0.0, f64::INFINITY, "Harmonic number h_5 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_5" [rwa_radial_force[4].coefficient] "N/(rad/s)2", 8.49e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_5 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_6" [rwa_radial_force[5].harmonic] "1", 5.38, 0.0, f64::INFINITY, "Harmonic number h_6 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_6" [rwa_radial_force[5].coefficient] "N/(rad/s)2", 9.85e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_6 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_7" [rwa_radial_force[6].harmonic] "1", 5.6, 0.0, f64::INFINITY, "Harmonic number h_7 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_7" [rwa_radial_force[6].coefficient] "N/(rad/s)2", 1.849e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_7 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_8" [rwa_radial_force[7].harmonic] "1", 6.0, 0.0, f64::INFINITY, "Harmonic number h_8 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_8" [rwa_radial_force[7].coefficient] "N/(rad/s)2", 6.18e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_8 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_9" [rwa_radial_force[8].harmonic] "1", 6.39, 0.0, f64::INFINITY, "Harmonic number h_9 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_9" [rwa_radial_force[8].coefficient] "N/(rad/s)2", 4.02e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_9 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_10" [rwa_radial_force[9].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_10 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_10" [rwa_radial_force[9].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_10 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_11" [rwa_radial_force[10].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_11 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_11" [rwa_radial_force[10].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_11 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_force_harmonic_12" [rwa_radial_force[11].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_12 of the radial force table (frequency h*W).";
    Real "rwa_radial_force_coefficient_12" [rwa_radial_force[11].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_12 of the radial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_1" [rwa_axial_force[0].harmonic] "1", 1.0, 0.0, f64::INFINITY, "Harmonic number h_1 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_1" [rwa_axial_force[0].coefficient] "N/(rad/s)2", 2.95e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_1 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_2" [rwa_axial_force[1].harmonic] "1", 2.0, 0.0, f64::INFINITY, "Harmonic number h_2 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_2" [rwa_axial_force[1].coefficient] "N/(rad/s)2", 1.416e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_2 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_3" [rwa_axial_force[2].harmonic] "1", 2.9, 0.0, f64::INFINITY, "Harmonic number h_3 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_3" [rwa_axial_force[2].coefficient] "N/(rad/s)2", 7.14e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_3 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_4" [rwa_axial_force[3].harmonic] "1", 3.88, 0.0, f64::INFINITY, "Harmonic number h_4 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_4" [rwa_axial_force[3].coefficient] "N/(rad/s)2", 3.6e-10 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_4 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_5" [rwa_axial_force[4].harmonic] "1", 4.29, 0.0, f64::INFINITY, "Harmonic number h_5 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_5" [rwa_axial_force[4].coefficient] "N/(rad/s)2", 2.491e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_5 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_6" [rwa_axial_force[5].harmonic] "1", 4.85, 0.0, f64::INFINITY, "Harmonic number h_6 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_6" [rwa_axial_force[5].coefficient] "N/(rad/s)2", 1.087e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_6 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_7" [rwa_axial_force[6].harmonic] "1", 5.4, 0.0, f64::INFINITY, "Harmonic number h_7 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_7" [rwa_axial_force[6].coefficient] "N/(rad/s)2", 3.01e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_7 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_8" [rwa_axial_force[7].harmonic] "1", 5.81, 0.0, f64::INFINITY, "Harmonic number h_8 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_8" [rwa_axial_force[7].coefficient] "N/(rad/s)2", 1.362e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_8 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_9" [rwa_axial_force[8].harmonic] "1", 6.16, 0.0, f64::INFINITY, "Harmonic number h_9 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_9" [rwa_axial_force[8].coefficient] "N/(rad/s)2", 7.05e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_9 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_10" [rwa_axial_force[9].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_10 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_10" [rwa_axial_force[9].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_10 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_11" [rwa_axial_force[10].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_11 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_11" [rwa_axial_force[10].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_11 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_axial_force_harmonic_12" [rwa_axial_force[11].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_12 of the axial force table (frequency h*W).";
    Real "rwa_axial_force_coefficient_12" [rwa_axial_force[11].coefficient] "N/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_12 of the axial force table: amplitude C*W^2 N (0: slot unused).";
    Real "rwa_radial_torque_harmonic_1" [rwa_radial_torque[0].harmonic] "1", 2.0, 0.0, f64::INFINITY, "Harmonic number h_1 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_1" [rwa_radial_torque[0].coefficient] "N.m/(rad/s)2", 7.44e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_1 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_2" [rwa_radial_torque[1].harmonic] "1", 2.9, 0.0, f64::INFINITY, "Harmonic number h_2 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_2" [rwa_radial_torque[1].coefficient] "N.m/(rad/s)2", 3.09e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_2 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_3" [rwa_radial_torque[2].harmonic] "1", 3.88, 0.0, f64::INFINITY, "Harmonic number h_3 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_3" [rwa_radial_torque[2].coefficient] "N.m/(rad/s)2", 4.72e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_3 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_4" [rwa_radial_torque[3].harmonic] "1", 4.0, 0.0, f64::INFINITY, "Harmonic number h_4 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_4" [rwa_radial_torque[3].coefficient] "N.m/(rad/s)2", 1.21e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_4 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_5" [rwa_radial_torque[4].harmonic] "1", 4.43, 0.0, f64::INFINITY, "Harmonic number h_5 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_5" [rwa_radial_torque[4].coefficient] "N.m/(rad/s)2", 4.12e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_5 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_6" [rwa_radial_torque[5].harmonic] "1", 5.2, 0.0, f64::INFINITY, "Harmonic number h_6 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_6" [rwa_radial_torque[5].coefficient] "N.m/(rad/s)2", 9.24e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_6 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_7" [rwa_radial_torque[6].harmonic] "1", 5.4, 0.0, f64::INFINITY, "Harmonic number h_7 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_7" [rwa_radial_torque[6].coefficient] "N.m/(rad/s)2", 1.027e-08 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_7 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_8" [rwa_radial_torque[7].harmonic] "1", 5.6, 0.0, f64::INFINITY, "Harmonic number h_8 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_8" [rwa_radial_torque[7].coefficient] "N.m/(rad/s)2", 6.3e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_8 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_9" [rwa_radial_torque[8].harmonic] "1", 5.81, 0.0, f64::INFINITY, "Harmonic number h_9 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_9" [rwa_radial_torque[8].coefficient] "N.m/(rad/s)2", 8.51e-09 * PER_RPM2, 0.0, f64::INFINITY, "Amplitude coefficient C_9 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_10" [rwa_radial_torque[9].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_10 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_10" [rwa_radial_torque[9].coefficient] "N.m/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_10 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_11" [rwa_radial_torque[10].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_11 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_11" [rwa_radial_torque[10].coefficient] "N.m/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_11 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Real "rwa_radial_torque_harmonic_12" [rwa_radial_torque[11].harmonic] "1", 0.0, 0.0, f64::INFINITY, "Harmonic number h_12 of the radial torque table (frequency h*W).";
    Real "rwa_radial_torque_coefficient_12" [rwa_radial_torque[11].coefficient] "N.m/(rad/s)2", 0.0, 0.0, f64::INFINITY, "Amplitude coefficient C_12 of the radial torque table: amplitude C*W^2 N.m (0: slot unused).";
    Boolean "flutter_enabled" [flutter_enabled] "", 0.0, 0.0, 1.0, "Switch: solar-array flutter modes (modal oscillators reacting on the bus).";
    Real "flutter_1_omega" [flutter[0].omega] "rad/s", 3.0, 1e-9, f64::INFINITY, "Undamped natural angular frequency of flutter mode 1.";
    Real "flutter_1_damping_ratio" [flutter[0].damping_ratio] "1", 0.005, 0.0, 0.99, "Damping ratio of flutter mode 1.";
    Real "flutter_1_modal_mass" [flutter[0].modal_mass] "kg", 20.0, 0.0, f64::INFINITY, "Effective modal mass of flutter mode 1: it pushes the bus with -m q'' along the direction (0: mode off).";
    Real "flutter_1_direction_x" [flutter[0].direction[0]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 1, component x in O (normalised by the model).";
    Real "flutter_1_direction_y" [flutter[0].direction[1]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 1, component y in O (normalised by the model).";
    Real "flutter_1_direction_z" [flutter[0].direction[2]] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 1, component z in O (normalised by the model).";
    Real "flutter_1_attach_x" [flutter[0].attach[0]] "m", 1.8, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 1 acts on the bus, relative to the bus centre of mass, component x in O.";
    Real "flutter_1_attach_y" [flutter[0].attach[1]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 1 acts on the bus, relative to the bus centre of mass, component y in O.";
    Real "flutter_1_attach_z" [flutter[0].attach[2]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 1 acts on the bus, relative to the bus centre of mass, component z in O.";
    Real "flutter_1_amplitude" [flutter[0].amplitude] "m", 0.0, 0.0, f64::INFINITY, "Modal displacement amplitude of flutter mode 1 at the start (q = amplitude, q' = 0), and the limit-cycle amplitude if flutter_1_sustained.";
    Boolean "flutter_1_sustained" [flutter[0].sustained] "", 0.0, 0.0, 1.0, "Flutter mode 1 is self-sustained at flutter_1_amplitude (amplitude-regulated limit cycle) instead of decaying.";
    Real "flutter_1_snap_gain" [flutter[0].snap_gain] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Participation of flutter mode 1 in the thermal snaps (multiplies the velocity jump of every impulse and the shift of every step).";
    Real "flutter_2_omega" [flutter[1].omega] "rad/s", 8.0, 1e-9, f64::INFINITY, "Undamped natural angular frequency of flutter mode 2.";
    Real "flutter_2_damping_ratio" [flutter[1].damping_ratio] "1", 0.005, 0.0, 0.99, "Damping ratio of flutter mode 2.";
    Real "flutter_2_modal_mass" [flutter[1].modal_mass] "kg", 8.0, 0.0, f64::INFINITY, "Effective modal mass of flutter mode 2: it pushes the bus with -m q'' along the direction (0: mode off).";
    Real "flutter_2_direction_x" [flutter[1].direction[0]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 2, component x in O (normalised by the model).";
    Real "flutter_2_direction_y" [flutter[1].direction[1]] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 2, component y in O (normalised by the model).";
    Real "flutter_2_direction_z" [flutter[1].direction[2]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 2, component z in O (normalised by the model).";
    Real "flutter_2_attach_x" [flutter[1].attach[0]] "m", 1.8, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 2 acts on the bus, relative to the bus centre of mass, component x in O.";
    Real "flutter_2_attach_y" [flutter[1].attach[1]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 2 acts on the bus, relative to the bus centre of mass, component y in O.";
    Real "flutter_2_attach_z" [flutter[1].attach[2]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 2 acts on the bus, relative to the bus centre of mass, component z in O.";
    Real "flutter_2_amplitude" [flutter[1].amplitude] "m", 0.0, 0.0, f64::INFINITY, "Modal displacement amplitude of flutter mode 2 at the start (q = amplitude, q' = 0), and the limit-cycle amplitude if flutter_2_sustained.";
    Boolean "flutter_2_sustained" [flutter[1].sustained] "", 0.0, 0.0, 1.0, "Flutter mode 2 is self-sustained at flutter_2_amplitude (amplitude-regulated limit cycle) instead of decaying.";
    Real "flutter_2_snap_gain" [flutter[1].snap_gain] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Participation of flutter mode 2 in the thermal snaps (multiplies the velocity jump of every impulse and the shift of every step).";
    Real "flutter_3_omega" [flutter[2].omega] "rad/s", 21.0, 1e-9, f64::INFINITY, "Undamped natural angular frequency of flutter mode 3.";
    Real "flutter_3_damping_ratio" [flutter[2].damping_ratio] "1", 0.01, 0.0, 0.99, "Damping ratio of flutter mode 3.";
    Real "flutter_3_modal_mass" [flutter[2].modal_mass] "kg", 3.0, 0.0, f64::INFINITY, "Effective modal mass of flutter mode 3: it pushes the bus with -m q'' along the direction (0: mode off).";
    Real "flutter_3_direction_x" [flutter[2].direction[0]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 3, component x in O (normalised by the model).";
    Real "flutter_3_direction_y" [flutter[2].direction[1]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 3, component y in O (normalised by the model).";
    Real "flutter_3_direction_z" [flutter[2].direction[2]] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of motion of flutter mode 3, component z in O (normalised by the model).";
    Real "flutter_3_attach_x" [flutter[2].attach[0]] "m", 2.5, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 3 acts on the bus, relative to the bus centre of mass, component x in O.";
    Real "flutter_3_attach_y" [flutter[2].attach[1]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 3 acts on the bus, relative to the bus centre of mass, component y in O.";
    Real "flutter_3_attach_z" [flutter[2].attach[2]] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Point where flutter mode 3 acts on the bus, relative to the bus centre of mass, component z in O.";
    Real "flutter_3_amplitude" [flutter[2].amplitude] "m", 0.0, 0.0, f64::INFINITY, "Modal displacement amplitude of flutter mode 3 at the start (q = amplitude, q' = 0), and the limit-cycle amplitude if flutter_3_sustained.";
    Boolean "flutter_3_sustained" [flutter[2].sustained] "", 0.0, 0.0, 1.0, "Flutter mode 3 is self-sustained at flutter_3_amplitude (amplitude-regulated limit cycle) instead of decaying.";
    Real "flutter_3_snap_gain" [flutter[2].snap_gain] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Participation of flutter mode 3 in the thermal snaps (multiplies the velocity jump of every impulse and the shift of every step).";
    Boolean "thermal_snap_enabled" [thermal_snap_enabled] "", 0.0, 0.0, 1.0, "Switch: thermal snap events (excite the flutter modes).";
    Real "thermal_snap_period" [thermal_snap_period] "s", 0.0, 0.0, f64::INFINITY, "Repeat period of the snap events, e.g. the orbit period (0: each event once).";
    Real "thermal_snap_1_time" [thermal_snap[0].time] "s", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Time of snap event 1 (applied at the first sample at or after it).";
    Integer "thermal_snap_1_kind" [thermal_snap[0].kind] "", 0.0, 0.0, 1.0, "Kind of snap event 1: 0 impulse (modal velocity jump), 1 step (shift of the modal equilibrium).";
    Real "thermal_snap_1_magnitude" [thermal_snap[0].magnitude] "m/s", 1e-3, f64::NEG_INFINITY, f64::INFINITY, "Modal velocity jump of snap event 1 when it is an impulse (kind 0); a step takes thermal_snap_1_shift. 0: the impulse is off.";
    Real "thermal_snap_2_time" [thermal_snap[1].time] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Time of snap event 2 (applied at the first sample at or after it).";
    Integer "thermal_snap_2_kind" [thermal_snap[1].kind] "", 0.0, 0.0, 1.0, "Kind of snap event 2: 0 impulse (modal velocity jump), 1 step (shift of the modal equilibrium).";
    Real "thermal_snap_2_magnitude" [thermal_snap[1].magnitude] "m/s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Modal velocity jump of snap event 2 when it is an impulse (kind 0); a step takes thermal_snap_2_shift. 0: the impulse is off.";
    Real "thermal_snap_3_time" [thermal_snap[2].time] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Time of snap event 3 (applied at the first sample at or after it).";
    Integer "thermal_snap_3_kind" [thermal_snap[2].kind] "", 0.0, 0.0, 1.0, "Kind of snap event 3: 0 impulse (modal velocity jump), 1 step (shift of the modal equilibrium).";
    Real "thermal_snap_3_magnitude" [thermal_snap[2].magnitude] "m/s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Modal velocity jump of snap event 3 when it is an impulse (kind 0); a step takes thermal_snap_3_shift. 0: the impulse is off.";
    Real "thermal_snap_4_time" [thermal_snap[3].time] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Time of snap event 4 (applied at the first sample at or after it).";
    Integer "thermal_snap_4_kind" [thermal_snap[3].kind] "", 0.0, 0.0, 1.0, "Kind of snap event 4: 0 impulse (modal velocity jump), 1 step (shift of the modal equilibrium).";
    Real "thermal_snap_4_magnitude" [thermal_snap[3].magnitude] "m/s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Modal velocity jump of snap event 4 when it is an impulse (kind 0); a step takes thermal_snap_4_shift. 0: the impulse is off.";
    Boolean "random_enabled" [random_enabled] "", 0.0, 0.0, 1.0, "Switch: broadband band-limited Gaussian base acceleration.";
    Integer "random_seed" [random_seed] "", 1.0, 0.0, 2147483647.0, "Seed of the broadband random source (same seed, same output bit for bit).";
    Real "random_f_low" [random_f_low] "Hz", 1.0, 1e-9, f64::INFINITY, "Lower band edge (4th-order Butterworth high-pass corner).";
    Real "random_f_high" [random_f_high] "Hz", 100.0, 1e-9, f64::INFINITY, "Upper band edge (4th-order Butterworth low-pass corner); at most 1/(4 sample_period).";
    Real "random_psd_x" [random_psd[0]] "ug2/Hz", 1.0, 0.0, f64::INFINITY, "One-sided PSD of the base acceleration along x over the band (1 ug = 9.80665e-6 m/s2).";
    Real "random_psd_y" [random_psd[1]] "ug2/Hz", 1.0, 0.0, f64::INFINITY, "One-sided PSD of the base acceleration along y over the band (1 ug = 9.80665e-6 m/s2).";
    Real "random_psd_z" [random_psd[2]] "ug2/Hz", 1.0, 0.0, f64::INFINITY, "One-sided PSD of the base acceleration along z over the band (1 ug = 9.80665e-6 m/s2).";
    Real "random_psd_rx" [random_psd[3]] "(rad/s2)2/Hz", 0.0, 0.0, f64::INFINITY, "One-sided PSD of the base angular acceleration about x over the band.";
    Real "random_psd_ry" [random_psd[4]] "(rad/s2)2/Hz", 0.0, 0.0, f64::INFINITY, "One-sided PSD of the base angular acceleration about y over the band.";
    Real "random_psd_rz" [random_psd[5]] "(rad/s2)2/Hz", 0.0, 0.0, f64::INFINITY, "One-sided PSD of the base angular acceleration about z over the band.";
    Boolean "random_stationary_start" [random_stationary_start] "", 1.0, 0.0, 1.0, "Start the random filter in its stationary distribution (no start-up transient) instead of at rest.";
    Boolean "quasi_steady_enabled" [quasi_steady_enabled] "", 0.0, 0.0, 1.0, "Switch: quasi-steady bus acceleration (atmospheric drag with its orbital variation, thrust) as base motion and bus force.";
    Real "quasi_steady_level" [quasi_steady_level] "m/s2", 9.80665e-6, f64::NEG_INFINITY, f64::INFINITY, "Level L of the quasi-steady acceleration (default 1 ug): a = L (min((t - t0)/D, 1) + e sin(2 pi (t - t0)/P + p)) along the direction.";
    Real "quasi_steady_direction_x" [quasi_steady_direction[0]] "1", 1.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of the quasi-steady acceleration, component x in O (normalised by the model).";
    Real "quasi_steady_direction_y" [quasi_steady_direction[1]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of the quasi-steady acceleration, component y in O.";
    Real "quasi_steady_direction_z" [quasi_steady_direction[2]] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Direction of the quasi-steady acceleration, component z in O.";
    Real "quasi_steady_start_time" [quasi_steady_start_time] "s", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Start time t0 of the quasi-steady acceleration (the base is at rest before).";
    Real "quasi_steady_ramp_duration" [quasi_steady_ramp_duration] "s", 0.0, 0.0, f64::INFINITY, "Duration D of the linear ramp of the level from 0 at t0 (0: a step).";
    Real "quasi_steady_orbit_variation" [quasi_steady_orbit_variation] "1", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Relative amplitude e of the once-per-orbit variation of the drag (day/night density bulge).";
    Real "quasi_steady_orbit_period" [quasi_steady_orbit_period] "s", 5400.0, 1.0, f64::INFINITY, "Orbit period P of the drag variation.";
    Real "quasi_steady_orbit_phase" [quasi_steady_orbit_phase] "rad", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Phase p of the orbital variation at t0.";
    Real "sine_rotation_amplitude" [sine_rotation_amplitude] "rad", 1e-4, f64::NEG_INFINITY, f64::INFINITY, "Amplitude A of the base sine about x, y or z (sine_dof 3-5); declared last so that the other value references stay as they were.";
    Real "thermal_snap_1_shift" [thermal_snap[0].shift] "m", 1e-3, f64::NEG_INFINITY, f64::INFINITY, "Shift of the modal equilibrium by snap event 1 when it is a step (kind 1); an impulse takes thermal_snap_1_magnitude. 0: the step is off. Declared after the original table so that the other value references stay as they were.";
    Real "thermal_snap_2_shift" [thermal_snap[1].shift] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Shift of the modal equilibrium by snap event 2 when it is a step (kind 1); an impulse takes thermal_snap_2_magnitude. 0: the step is off. Declared after the original table so that the other value references stay as they were.";
    Real "thermal_snap_3_shift" [thermal_snap[2].shift] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Shift of the modal equilibrium by snap event 3 when it is a step (kind 1); an impulse takes thermal_snap_3_magnitude. 0: the step is off. Declared after the original table so that the other value references stay as they were.";
    Real "thermal_snap_4_shift" [thermal_snap[3].shift] "m", 0.0, f64::NEG_INFINITY, f64::INFINITY, "Shift of the modal equilibrium by snap event 4 when it is a step (kind 1); an impulse takes thermal_snap_4_magnitude. 0: the step is off. Declared after the original table so that the other value references stay as they were.";
}

const ZERO_HARMONIC: HarmonicParams = HarmonicParams {
    harmonic: 0.0,
    coefficient: 0.0,
};
const ZERO_MODE: FlutterModeParams = FlutterModeParams {
    omega: 0.0,
    damping_ratio: 0.0,
    modal_mass: 0.0,
    direction: [0.0; 3],
    attach: [0.0; 3],
    amplitude: 0.0,
    sustained: false,
    snap_gain: 0.0,
};
const ZERO_SNAP: SnapEventParams = SnapEventParams {
    time: 0.0,
    kind: 0,
    magnitude: 0.0,
    shift: 0.0,
};

impl DisturbanceParams {
    /// All fields zero / false (not a valid parameter set; the base for [`Default`]).
    const ZERO: Self = Self {
        sample_period: 0.0,
        sine_enabled: false,
        sine_amplitude: 0.0,
        sine_rotation_amplitude: 0.0,
        sine_omega: 0.0,
        sine_dof: 0,
        sine_phase: 0.0,
        sine_start_time: 0.0,
        bus_mass: 0.0,
        bus_inertia: [0.0; 3],
        bus_base_offset: [0.0; 3],
        rwa_enabled: false,
        rwa_on_payload: false,
        rwa_speed_rpm: 0.0,
        rwa_speed_final_rpm: 0.0,
        rwa_ramp_start: 0.0,
        rwa_ramp_duration: 0.0,
        rwa_axis: [0.0; 3],
        rwa_mount: [0.0; 3],
        rwa_static_imbalance: 0.0,
        rwa_dynamic_imbalance: 0.0,
        rwa_phase_seed: 0,
        rwa_radial_force: [ZERO_HARMONIC; MAX_HARMONICS],
        rwa_axial_force: [ZERO_HARMONIC; MAX_HARMONICS],
        rwa_radial_torque: [ZERO_HARMONIC; MAX_HARMONICS],
        flutter_enabled: false,
        flutter: [ZERO_MODE; MAX_FLUTTER_MODES],
        thermal_snap_enabled: false,
        thermal_snap_period: 0.0,
        thermal_snap: [ZERO_SNAP; MAX_SNAP_EVENTS],
        random_enabled: false,
        random_seed: 0,
        random_f_low: 0.0,
        random_f_high: 0.0,
        random_psd: [0.0; 6],
        random_stationary_start: false,
        quasi_steady_enabled: false,
        quasi_steady_level: 0.0,
        quasi_steady_direction: [0.0; 3],
        quasi_steady_start_time: 0.0,
        quasi_steady_ramp_duration: 0.0,
        quasi_steady_orbit_variation: 0.0,
        quasi_steady_orbit_period: 0.0,
        quasi_steady_orbit_phase: 0.0,
    };

    /// Index of the parameter named `name` in [`PARAMETERS`].
    pub fn index_of(name: &str) -> Option<usize> {
        PARAMETERS.iter().position(|p| p.name == name)
    }

    /// Value of parameter `index` (Booleans as 0/1, integers as whole numbers), `None` if the
    /// index is out of range.
    pub fn get(&self, index: usize) -> Option<f64> {
        self.raw_get(index)
    }

    /// Value of the parameter named `name`.
    pub fn get_by_name(&self, name: &str) -> Option<f64> {
        Self::index_of(name).and_then(|i| self.get(i))
    }

    /// Sets parameter `index`, checking the value against its declaration (type, range) only;
    /// cross-parameter checks are in [`DisturbanceParams::validate`].
    pub fn set(&mut self, index: usize, value: f64) -> Result<(), ParamError> {
        let spec = PARAMETERS
            .get(index)
            .ok_or_else(|| ParamError::new("?", format!("no parameter with index {index}")))?;
        check_against_spec(spec, value)?;
        self.raw_set(index, value);
        Ok(())
    }

    /// Sets the parameter named `name` (see [`DisturbanceParams::set`]).
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let index = Self::index_of(name)
            .ok_or_else(|| ParamError::new("?", format!("no parameter named `{name}`")))?;
        self.set(index, value)
    }

    /// Checks every parameter against its declaration and the cross-parameter conditions the
    /// model needs. The error names the first offending parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (i, spec) in PARAMETERS.iter().enumerate() {
            let v = self.raw_get(i).expect("index in table");
            check_against_spec(spec, v)?;
        }
        // The typed fields can hold values the table cannot express (e.g. a Boolean set directly
        // in Rust is always fine, an i64 out of range is caught above). Cross checks:
        let t = self.sample_period;
        if self.rwa_enabled {
            let n = norm3(&self.rwa_axis);
            if !(n > 1e-12) {
                return Err(ParamError::new(
                    "rwa_axis_x/rwa_axis_y/rwa_axis_z",
                    "the wheel axis must be a non-zero vector",
                ));
            }
            let tables: [(&'static str, &[HarmonicParams; MAX_HARMONICS]); 3] = [
                ("rwa_radial_force_harmonic_*", &self.rwa_radial_force),
                ("rwa_axial_force_harmonic_*", &self.rwa_axial_force),
                ("rwa_radial_torque_harmonic_*", &self.rwa_radial_torque),
            ];
            for (name, table) in tables {
                for (k, h) in table.iter().enumerate() {
                    if h.coefficient != 0.0 && !(h.harmonic > 0.0) {
                        return Err(ParamError::new(
                            name,
                            format!(
                                "slot {} has a non-zero coefficient but harmonic number {} \
                                 (must be > 0)",
                                k + 1,
                                h.harmonic
                            ),
                        ));
                    }
                }
            }
        }
        if self.flutter_enabled {
            for (m, mode) in self.flutter.iter().enumerate() {
                if mode.modal_mass != 0.0 && !(norm3(&mode.direction) > 1e-12) {
                    return Err(ParamError::new(
                        FLUTTER_DIRECTION_NAMES[m],
                        "the direction of an active flutter mode must be a non-zero vector",
                    ));
                }
                if mode.sustained && !(mode.amplitude > 0.0) {
                    return Err(ParamError::new(
                        FLUTTER_AMPLITUDE_NAMES[m],
                        "a sustained flutter mode needs an amplitude > 0",
                    ));
                }
                if mode.omega * t > 0.5 {
                    return Err(ParamError::new(
                        FLUTTER_OMEGA_NAMES[m],
                        format!(
                            "omega*sample_period = {} is too coarse (at most 0.5)",
                            mode.omega * t
                        ),
                    ));
                }
            }
        }
        if self.thermal_snap_enabled
            && self.thermal_snap_period != 0.0
            && self.thermal_snap_period < t
        {
            return Err(ParamError::new(
                "thermal_snap_period",
                format!(
                    "{} s is shorter than sample_period ({} s); use 0 for no repeat",
                    self.thermal_snap_period, t
                ),
            ));
        }
        if self.quasi_steady_enabled && !(norm3(&self.quasi_steady_direction) > 1e-12) {
            return Err(ParamError::new(
                "quasi_steady_direction_x/y/z",
                "the direction of the quasi-steady acceleration must be a non-zero vector",
            ));
        }
        if self.random_enabled {
            if !(self.random_f_high > self.random_f_low) {
                return Err(ParamError::new(
                    "random_f_high",
                    format!(
                        "{} Hz must exceed random_f_low = {} Hz",
                        self.random_f_high, self.random_f_low
                    ),
                ));
            }
            if self.random_f_high * t > 0.25 {
                return Err(ParamError::new(
                    "random_f_high",
                    format!(
                        "{} Hz is above 1/(4 sample_period) = {} Hz",
                        self.random_f_high,
                        0.25 / t
                    ),
                ));
            }
            if 2.0 * PI * self.random_f_low * t < 1e-12 {
                return Err(ParamError::new(
                    "random_f_low",
                    "band too low for the sample period (2 pi f_low T < 1e-12)",
                ));
            }
        }
        Ok(())
    }
}

const FLUTTER_DIRECTION_NAMES: [&str; MAX_FLUTTER_MODES] = [
    "flutter_1_direction_x/y/z",
    "flutter_2_direction_x/y/z",
    "flutter_3_direction_x/y/z",
];
const FLUTTER_AMPLITUDE_NAMES: [&str; MAX_FLUTTER_MODES] = [
    "flutter_1_amplitude",
    "flutter_2_amplitude",
    "flutter_3_amplitude",
];
const FLUTTER_OMEGA_NAMES: [&str; MAX_FLUTTER_MODES] =
    ["flutter_1_omega", "flutter_2_omega", "flutter_3_omega"];

fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn check_against_spec(spec: &ParamSpec, v: f64) -> Result<(), ParamError> {
    if v.is_nan() {
        return Err(ParamError::new(spec.name, "value is NaN"));
    }
    match spec.kind {
        ParamKind::Real => {
            if v.is_infinite() {
                return Err(ParamError::new(
                    spec.name,
                    format!("value {v} is not finite"),
                ));
            }
        }
        ParamKind::Integer => {
            if v.fract() != 0.0 || v.is_infinite() {
                return Err(ParamError::new(
                    spec.name,
                    format!("value {v} is not a whole number"),
                ));
            }
        }
        ParamKind::Boolean => {
            if v != 0.0 && v != 1.0 {
                return Err(ParamError::new(
                    spec.name,
                    format!("value {v} is not a Boolean (0 or 1)"),
                ));
            }
        }
    }
    if v < spec.min || v > spec.max {
        return Err(ParamError::new(
            spec.name,
            format!(
                "value {v} {} outside [{}, {}]",
                spec.unit, spec.min, spec.max
            ),
        ));
    }
    Ok(())
}

impl Default for DisturbanceParams {
    /// The table's defaults: the paper's base sine on (1e-4 m along x at 60.6 rad/s), every
    /// other source off but fully parameterised (the RWA with the Ithaco E-type wheel table).
    fn default() -> Self {
        let mut p = Self::ZERO;
        for (i, spec) in PARAMETERS.iter().enumerate() {
            p.raw_set(i, spec.default);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_consistent() {
        let p = DisturbanceParams::default();
        p.validate().expect("defaults validate");
        let mut names: Vec<&str> = PARAMETERS.iter().map(|s| s.name).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(n, names.len(), "duplicate parameter names");
        for (i, spec) in PARAMETERS.iter().enumerate() {
            assert_eq!(p.get(i), Some(spec.default), "{}", spec.name);
            assert!(
                spec.min <= spec.default && spec.default <= spec.max,
                "{}",
                spec.name
            );
            assert!(
                spec.name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
                "{} is not snake_case",
                spec.name
            );
        }
        assert!(p.get(PARAMETERS.len()).is_none());
    }

    #[test]
    fn every_index_addresses_a_distinct_field() {
        // Setting parameter i to a distinctive value must change parameter i only.
        let base = DisturbanceParams::default();
        for (i, spec) in PARAMETERS.iter().enumerate() {
            let mut p = base;
            let v = match spec.kind {
                ParamKind::Boolean => 1.0 - spec.default,
                ParamKind::Integer => {
                    if spec.default < spec.max {
                        spec.default + 1.0
                    } else {
                        spec.default - 1.0
                    }
                }
                ParamKind::Real => {
                    if spec.max.is_finite() {
                        0.5 * (spec.min.max(0.0) + spec.max) + 1e-3
                    } else {
                        spec.default.abs() * 1.5 + 0.123
                    }
                }
            };
            p.set(i, v).unwrap_or_else(|e| panic!("{e}"));
            for (j, s) in PARAMETERS.iter().enumerate() {
                if j == i {
                    assert_eq!(p.get(j), Some(v), "{}", s.name);
                } else {
                    assert_eq!(p.get(j), base.get(j), "{} changed {}", spec.name, s.name);
                }
            }
        }
    }

    #[test]
    fn errors_name_the_parameter() {
        let mut p = DisturbanceParams::default();
        let e = p.set_by_name("sine_dof", 6.0).unwrap_err();
        assert_eq!(e.parameter, "sine_dof");
        let e = p.set_by_name("bus_mass", -1.0).unwrap_err();
        assert_eq!(e.parameter, "bus_mass");
        let e = p.set_by_name("sine_enabled", 0.5).unwrap_err();
        assert_eq!(e.parameter, "sine_enabled");
        let e = p.set_by_name("random_seed", 1.5).unwrap_err();
        assert_eq!(e.parameter, "random_seed");
        assert!(p.set_by_name("no_such_parameter", 1.0).is_err());

        let mut q = DisturbanceParams {
            random_enabled: true,
            random_f_low: 10.0,
            random_f_high: 5.0,
            ..DisturbanceParams::default()
        };
        assert_eq!(q.validate().unwrap_err().parameter, "random_f_high");
        q.random_f_high = 5000.0;
        assert_eq!(q.validate().unwrap_err().parameter, "random_f_high");
        let q = DisturbanceParams {
            rwa_enabled: true,
            rwa_axis: [0.0; 3],
            ..DisturbanceParams::default()
        };
        assert!(q.validate().unwrap_err().parameter.starts_with("rwa_axis"));
        let q = DisturbanceParams {
            bus_mass: 0.0,
            ..DisturbanceParams::default()
        };
        assert_eq!(q.validate().unwrap_err().parameter, "bus_mass");
    }

    #[test]
    fn default_wheel_table_is_the_e_wheel() {
        let p = DisturbanceParams::default();
        // 2nd radial force harmonic of the E-wheel: 2.984e-8 N/rpm².
        assert_eq!(p.rwa_radial_force[0].harmonic, 2.0);
        assert!((p.rwa_radial_force[0].coefficient / PER_RPM2 - 2.984e-8).abs() < 1e-20);
        // The fundamental from U_s reproduces the table's 7.852e-8 N/rpm².
        assert!((p.rwa_static_imbalance / PER_RPM2 - 7.852e-8).abs() < 1e-11);
        assert!((p.rwa_dynamic_imbalance / PER_RPM2 - 3.239e-8).abs() < 1e-11);
        assert_eq!(p.rwa_axial_force[0].harmonic, 1.0);
    }
}
