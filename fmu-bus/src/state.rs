//! Bit-exact serialisation of [`BusState`] for FMU get/set/serialize.

use crate::body::BusState;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Magic word: "SCBUS" + format version 1.
const MAGIC: u64 = 0x5343_4255_5300_0001;
/// Words: magic, time, r (3), v (3), q (4), w (3).
const WORDS: usize = 15;
/// Length of [`to_bytes`].
pub const STATE_BYTES: usize = 8 * WORDS;

/// Little-endian f64 bit patterns.
#[must_use]
pub fn to_bytes(s: &BusState) -> [u8; STATE_BYTES] {
    let q = s.attitude.quaternion();
    let w = [
        f64::from_bits(MAGIC),
        s.time,
        s.position.x,
        s.position.y,
        s.position.z,
        s.velocity.x,
        s.velocity.y,
        s.velocity.z,
        q.w,
        q.i,
        q.j,
        q.k,
        s.body_rate.x,
        s.body_rate.y,
        s.body_rate.z,
    ];
    let mut out = [0u8; STATE_BYTES];
    for (k, x) in w.iter().enumerate() {
        out[8 * k..8 * k + 8].copy_from_slice(&x.to_bits().to_le_bytes());
    }
    out
}

/// Parses [`to_bytes`]; refuses a wrong length, another model's state, non-finite values and a
/// quaternion that is not unit (to 1e-12).
pub fn from_bytes(b: &[u8]) -> Result<BusState, String> {
    if b.len() != STATE_BYTES {
        return Err(format!(
            "SpacecraftBus state has {} bytes, expected {STATE_BYTES}",
            b.len()
        ));
    }
    let word = |k: usize| {
        let mut a = [0u8; 8];
        a.copy_from_slice(&b[8 * k..8 * k + 8]);
        u64::from_le_bytes(a)
    };
    if word(0) != MAGIC {
        return Err("not a SpacecraftBus state (or another format version)".into());
    }
    let mut w = [0.0; WORDS - 1];
    for (k, x) in w.iter_mut().enumerate() {
        *x = f64::from_bits(word(k + 1));
    }
    if !w.iter().all(|x| x.is_finite()) {
        return Err("SpacecraftBus state holds a non-finite value".into());
    }
    let q = Quaternion::new(w[7], w[8], w[9], w[10]);
    if (q.norm() - 1.0).abs() > 1e-12 {
        return Err(format!(
            "SpacecraftBus attitude quaternion has norm {}",
            q.norm()
        ));
    }
    Ok(BusState {
        time: w[0],
        position: Vector3::new(w[1], w[2], w[3]),
        velocity: Vector3::new(w[4], w[5], w[6]),
        attitude: UnitQuaternion::new_unchecked(q),
        body_rate: Vector3::new(w[11], w[12], w[13]),
    })
}
