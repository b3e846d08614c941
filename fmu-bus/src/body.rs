//! The bus as a free rigid body: state, loads, equations of motion and the integrator.
//!
//! State (all in O except the body rates): centre-of-mass position `r` and velocity `v`, the
//! attitude quaternion `q` of S (it takes S's axes to their current directions in O, so a vector
//! with components `x_S` in S has components `R(q) x_S` in O), and the angular velocity `w` with
//! components in S. Newton's law for the centre of mass and Euler's equations about it, with the
//! full inertia tensor `I` in S:
//!
//! ```text
//! ṙ = v,   m v̇ = F,   q̇ = ½ q ⊗ (0, w),   I ẇ = τ − w × I w     (F in O; τ about the CoM, in S)
//! ```
//!
//! Integration: classical RK4 with `n = ceil(h / max_internal_step)` equal substeps (1e-9
//! relative tolerance on the count, so h = 3·1e-4 is three substeps), the quaternion
//! renormalised after each substep. The loads are held over a communication step, each in its
//! own frame: the platform's reaction in O (torque about B's origin, which moves with the bus),
//! the external wrenches in S (they turn with the bus, as a wheel or an array bolted to it does).

use crate::params::{BusParams, EXT_COUNT};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use stewart::rotation::exp_quat;

/// A force and a torque.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
}

impl Wrench {
    /// From `[fx, fy, fz, tx, ty, tz]`.
    #[must_use]
    pub fn from_six(w: &[f64; 6]) -> Self {
        Self {
            force: Vector3::new(w[0], w[1], w[2]),
            torque: Vector3::new(w[3], w[4], w[5]),
        }
    }
}

/// Everything that pushes on the bus during a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// The platform legs' wrench on the base: components in O, torque about B's origin.
    pub reaction: Wrench,
    /// External wrench k: force in S at `ext_point[k]`, torque in S.
    pub ext: [Wrench; EXT_COUNT],
}

/// The complete dynamic state (plain data, bit-exact serialisation in [`crate::state`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BusState {
    /// Simulation time, s.
    pub time: f64,
    /// Centre-of-mass position in O, m.
    pub position: Vector3<f64>,
    /// Centre-of-mass velocity in O, m/s.
    pub velocity: Vector3<f64>,
    /// Attitude of S in O.
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity, components in S, rad/s.
    pub body_rate: Vector3<f64>,
}

/// Time derivative of the state vector (r, v, q, w).
#[derive(Clone, Copy)]
struct Rate {
    r: Vector3<f64>,
    v: Vector3<f64>,
    q: Quaternion<f64>,
    w: Vector3<f64>,
}

/// The state being integrated (the quaternion not yet renormalised).
#[derive(Clone, Copy)]
struct Y {
    r: Vector3<f64>,
    v: Vector3<f64>,
    q: Quaternion<f64>,
    w: Vector3<f64>,
}

impl Y {
    fn add(&self, k: &Rate, h: f64) -> Y {
        Y {
            r: self.r + k.r * h,
            v: self.v + k.v * h,
            q: self.q + k.q * h,
            w: self.w + k.w * h,
        }
    }
}

/// Linear and angular acceleration of the centre of mass (in O) and body acceleration (in S).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Acceleration {
    /// Centre-of-mass acceleration in O, m/s².
    pub linear: Vector3<f64>,
    /// Angular acceleration in O, rad/s² (= R ẇ, since the ω × ω term vanishes).
    pub angular: Vector3<f64>,
    /// ẇ, components in S, rad/s².
    pub body: Vector3<f64>,
}

/// The integration diverged (a non-finite state); the state is left as it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diverged {
    pub time: f64,
}

impl std::fmt::Display for Diverged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the bus state became non-finite in the step from t = {} s (state kept)",
            self.time
        )
    }
}

/// The free rigid bus.
#[derive(Debug, Clone)]
pub struct Bus {
    pub(crate) params: BusParams,
    inv_inertia: Matrix3<f64>,
    /// Arm from the centre of mass to B's origin, in S.
    pub(crate) mount_arm: Vector3<f64>,
    /// Attitude of B relative to S.
    pub(crate) mount_attitude: UnitQuaternion<f64>,
    /// Arms from the centre of mass to the external wrench points, in S.
    ext_arm: [Vector3<f64>; EXT_COUNT],
    pub(crate) state: BusState,
}

impl Bus {
    /// Builds the bus at its initial state at `t0` (`params` must have passed
    /// [`BusParams::validate`]; the inverse of a validated inertia exists).
    #[must_use]
    pub fn new(params: &BusParams, t0: f64) -> Self {
        let inv_inertia = params
            .inertia
            .try_inverse()
            .unwrap_or_else(Matrix3::identity);
        let mount_attitude = exp_quat(&params.mount_rotation);
        let mount_arm = params.mount_position - params.com;
        let mut bus = Self {
            params: *params,
            inv_inertia,
            mount_arm,
            mount_attitude,
            ext_arm: params.ext_point.map(|p| p - params.com),
            state: BusState {
                time: t0,
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                attitude: UnitQuaternion::identity(),
                body_rate: Vector3::zeros(),
            },
        };
        bus.state = bus.initial_state(t0);
        bus
    }

    /// The state of the `init_*` parameters: B at its given pose deviation (the nominal B is O),
    /// the centre of mass moving at `init_v*`, the bus turning at `init_w*` (in O).
    #[must_use]
    pub fn initial_state(&self, t0: f64) -> BusState {
        let i = &self.params.initial;
        let attitude = exp_quat(&i.base_rotation) * self.mount_attitude.inverse();
        BusState {
            time: t0,
            position: i.base_position - attitude * self.mount_arm,
            velocity: i.com_velocity,
            attitude,
            body_rate: attitude.inverse() * i.angular_velocity,
        }
    }

    #[must_use]
    pub fn params(&self) -> &BusParams {
        &self.params
    }

    #[must_use]
    pub fn state(&self) -> &BusState {
        &self.state
    }

    /// Replaces the state (the caller has checked it: finite, unit quaternion).
    pub fn set_state(&mut self, s: BusState) {
        self.state = s;
    }

    /// Resultant force in O and torque about the centre of mass in S, at attitude `q`.
    fn resultant(&self, q: &UnitQuaternion<f64>, loads: &Loads) -> (Vector3<f64>, Vector3<f64>) {
        let inv = q.inverse();
        let f_reaction_s = inv * loads.reaction.force;
        let mut f_s = Vector3::zeros();
        let mut tau_s = inv * loads.reaction.torque + self.mount_arm.cross(&f_reaction_s);
        for (w, arm) in loads.ext.iter().zip(&self.ext_arm) {
            f_s += w.force;
            tau_s += w.torque + arm.cross(&w.force);
        }
        (loads.reaction.force + q * f_s, tau_s)
    }

    /// ẇ from Euler's equations.
    fn euler(&self, w: &Vector3<f64>, tau_s: &Vector3<f64>) -> Vector3<f64> {
        let i = &self.params.inertia;
        self.inv_inertia * (tau_s - w.cross(&(i * w)))
    }

    fn rate(&self, y: &Y, loads: &Loads) -> Rate {
        let q = UnitQuaternion::new_normalize(y.q);
        let (f, tau) = self.resultant(&q, loads);
        Rate {
            r: y.v,
            v: f / self.params.mass,
            q: y.q * Quaternion::from_parts(0.0, y.w) * 0.5,
            w: self.euler(&y.w, &tau),
        }
    }

    /// Accelerations at the current state under `loads`.
    #[must_use]
    pub fn acceleration(&self, loads: &Loads) -> Acceleration {
        let s = &self.state;
        let (f, tau) = self.resultant(&s.attitude, loads);
        let body = self.euler(&s.body_rate, &tau);
        Acceleration {
            linear: f / self.params.mass,
            angular: s.attitude * body,
            body,
        }
    }

    /// Number of RK4 substeps for a step `h`.
    #[must_use]
    pub fn substeps(&self, h: f64) -> u64 {
        let x = h / self.params.max_internal_step;
        (x * (1.0 - 1e-9)).ceil().max(1.0) as u64
    }

    /// Advances by `h` with `loads` held. No heap allocation.
    pub fn step(&mut self, loads: &Loads, h: f64) -> Result<(), Diverged> {
        let s = self.state;
        let n = self.substeps(h);
        let hs = h / n as f64;
        let mut y = Y {
            r: s.position,
            v: s.velocity,
            q: *s.attitude.quaternion(),
            w: s.body_rate,
        };
        for _ in 0..n {
            let k1 = self.rate(&y, loads);
            let k2 = self.rate(&y.add(&k1, 0.5 * hs), loads);
            let k3 = self.rate(&y.add(&k2, 0.5 * hs), loads);
            let k4 = self.rate(&y.add(&k3, hs), loads);
            let c = hs / 6.0;
            y = Y {
                r: y.r + (k1.r + (k2.r + k3.r) * 2.0 + k4.r) * c,
                v: y.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * c,
                q: (y.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * c).normalize(),
                w: y.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * c,
            };
        }
        let finite =
            y.r.iter()
                .chain(y.v.iter())
                .chain(y.w.iter())
                .all(|x| x.is_finite())
                && y.q.coords.iter().all(|x| x.is_finite());
        if !finite {
            return Err(Diverged { time: s.time });
        }
        self.state = BusState {
            time: s.time + h,
            position: y.r,
            velocity: y.v,
            attitude: UnitQuaternion::new_unchecked(y.q),
            body_rate: y.w,
        };
        Ok(())
    }

    /// Angular velocity in O, rad/s.
    #[must_use]
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.state.attitude * self.state.body_rate
    }

    /// Linear momentum in O, kg·m/s.
    #[must_use]
    pub fn linear_momentum(&self) -> Vector3<f64> {
        self.state.velocity * self.params.mass
    }

    /// Angular momentum about O's origin, components in O, kg·m²/s:
    /// `R I w + r × m v`.
    #[must_use]
    pub fn angular_momentum(&self) -> Vector3<f64> {
        let s = &self.state;
        s.attitude * (self.params.inertia * s.body_rate) + s.position.cross(&self.linear_momentum())
    }

    /// Kinetic energy, J.
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        let s = &self.state;
        0.5 * (self.params.mass * s.velocity.norm_squared()
            + s.body_rate.dot(&(self.params.inertia * s.body_rate)))
    }
}
