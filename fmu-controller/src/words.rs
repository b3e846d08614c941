//! The word format of serialized controller state: f64s as their bit patterns in `u64` words,
//! read back in order with every read checked. Used by `sampled` (the snapshot frame) and by
//! each law's `write_state`/`read_state`; imports only `error`.

use crate::error::ControllerError;

/// Reads words back in order; every read is checked.
#[derive(Debug)]
pub struct WordReader<'a> {
    words: &'a [u64],
    pos: usize,
}

impl<'a> WordReader<'a> {
    /// Reader over `words`.
    #[must_use]
    pub fn new(words: &'a [u64]) -> Self {
        Self { words, pos: 0 }
    }

    /// Next raw word.
    pub fn word(&mut self) -> Result<u64, ControllerError> {
        let w = self
            .words
            .get(self.pos)
            .copied()
            .ok_or_else(|| ControllerError::Snapshot("truncated".into()))?;
        self.pos += 1;
        Ok(w)
    }

    /// Next f64 (bit pattern).
    pub fn f64(&mut self) -> Result<f64, ControllerError> {
        self.word().map(f64::from_bits)
    }

    /// Next N f64s.
    pub fn f64s<const N: usize>(&mut self) -> Result<[f64; N], ControllerError> {
        let mut out = [0.0; N];
        for x in &mut out {
            *x = self.f64()?;
        }
        Ok(out)
    }

    /// Whether every word was consumed.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pos == self.words.len()
    }
}

/// Append f64s bit-exactly.
pub fn write_f64s(out: &mut Vec<u64>, xs: &[f64]) {
    out.extend(xs.iter().map(|x| x.to_bits()));
}
