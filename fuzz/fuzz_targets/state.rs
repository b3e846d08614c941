//! FMU-state decoding through the export layer, as fmi2DeSerializeFMUstate and fmi2SetFMUstate
//! use it: any bytes are refused with an error or restore a state the instance can step and
//! read from, without a panic. Shared by the fmu_state_* targets (one per FMU crate: each
//! FMU's library exports the same C symbols, so two cannot link into one binary).
//!
//! Input: byte 0 picks the model (of the target's), byte 1 the mode: 0 the bytes as they are; 1 a valid state of
//! the model (after one step) with the bytes XOR-ed in at offsets taken from the input (3 bytes
//! each: offset low, high, value); 2 a valid state cut at a length from the input, followed by
//! the rest of the input.
use fmu_export::model_description::FmiVersion;
use fmu_export::{Instance, Logger, Model, SpecCell};

/// A stepped instance in Step Mode and its serialized state.
fn stepped<M: Model>(cell: &'static SpecCell<M>) -> (Instance<M>, Vec<u8>) {
    let mut i = Instance::new(cell.acquire(), Logger::collecting(), FmiVersion::Fmi2);
    i.enter_initialization(0.0, None)
        .expect("enter initialization");
    i.exit_initialization().expect("exit initialization");
    let h = i.spec.info.default_step_size;
    i.do_step(0.0, h).expect("first step");
    let s = i.get_state().expect("get state");
    let bytes = i.serialize(&s);
    (i, bytes)
}

fn forged(valid: &[u8], mode: u8, rest: &[u8]) -> Vec<u8> {
    match mode % 3 {
        0 => rest.to_vec(),
        1 => {
            let mut v = valid.to_vec();
            for c in rest.chunks_exact(3) {
                let at = usize::from(u16::from_le_bytes([c[0], c[1]])) % v.len();
                v[at] ^= c[2];
            }
            v
        }
        _ => {
            let (cut, tail) = match rest {
                [a, b, tail @ ..] => (usize::from(u16::from_le_bytes([*a, *b])), tail),
                _ => (0, rest),
            };
            let mut v = valid[..cut.min(valid.len())].to_vec();
            v.extend_from_slice(tail);
            v
        }
    }
}

pub fn check<M: Model>(cell: &'static SpecCell<M>, mode: u8, rest: &[u8]) {
    let (mut i, valid) = stepped(cell);
    let bytes = forged(&valid, mode, rest);
    let Ok(s) = i.deserialize(&bytes) else {
        return;
    };
    if i.set_state(&s).is_err() {
        return;
    }
    // The restored instance answers reads and steps (or refuses them) without a panic.
    let n = i.spec.table.entries.len() as u32;
    let reals: Vec<u32> = (0..n)
        .filter(|vr| i.spec.table.fast[*vr as usize].kind == fmu_export::Kind::Real)
        .collect();
    let mut out = vec![0.0; reals.len()];
    let _ = i.get_real(&reals, &mut out);
    let t = i.time();
    let h = i.spec.info.default_step_size;
    let _ = i.do_step(t, h);
    let _ = i.get_real(&reals, &mut out);
    let _ = i.get_state().map(|s2| i.serialize(&s2));
}

/// The target's models and its fuzz entry point.
#[macro_export]
macro_rules! models {
    ($($name:ident: $M:ty),* $(,)?) => {
        $(static $name: fmu_export::SpecCell<$M> = fmu_export::SpecCell::new();)*
        const MODELS: &[fn(u8, &[u8])] = &[$(|m, r| state::check(&$name, m, r)),*];
        libfuzzer_sys::fuzz_target!(|data: &[u8]| {
            let [model, mode, rest @ ..] = data else {
                return;
            };
            MODELS[usize::from(*model) % MODELS.len()](*mode, rest);
        });
    };
}
