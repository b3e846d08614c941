//! CSV results: `time,comp.var,...`, one row per output point.
//!
//! Real values (and time) are written in the shortest form that reads back to the same bits
//! (`zmij`, the layout of `ryu` with a signed exponent: `0.001`, `0.000015`, `123.0`, `-0.0`,
//! `1.5e-7`, `1e+16`), non-finite ones as `NaN`, `inf`, `-inf`;
//! Integer values as integers, Boolean values as `1` / `0`. Rows are assembled byte by byte in
//! one reused buffer, which goes to the writer in large chunks.

use super::block::{ColumnKind, ResultSink, RowBlock, Schema};
use std::io::{self, Write};

/// Bytes gathered before they go to the underlying writer.
const CHUNK: usize = 1 << 16;

/// Appends `x` in the shortest form that reads back bit-identical.
#[inline]
pub fn format_f64(buf: &mut Vec<u8>, fmt: &mut zmij::Buffer, x: f64) {
    if x.is_finite() {
        buf.extend_from_slice(fmt.format_finite(x).as_bytes());
    } else if x.is_nan() {
        buf.extend_from_slice(b"NaN");
    } else if x > 0.0 {
        buf.extend_from_slice(b"inf");
    } else {
        buf.extend_from_slice(b"-inf");
    }
}

/// Longest text of one value: `-2.2250738585072014e-308` (24 bytes), an `i32` (11), a comma.
const MAX_VALUE: usize = 25;

/// Writes CSV results to `W` (a file, a `Vec<u8>`, …): one generic writer, no per-value dispatch.
pub struct CsvWriter<W: Write> {
    out: W,
    buf: Vec<u8>,
    /// The columns as runs of one kind: (kind, first index among its kind, count).
    runs: Vec<(ColumnKind, usize, usize)>,
    n_real: usize,
    n_int: usize,
    n_bool: usize,
    /// Bytes one row can take at most.
    max_row: usize,
    float: zmij::Buffer,
    int: itoa::Buffer,
}

/// Appends `s` to `buf`, which has room for it (short copies without a `memcpy` call).
#[inline(always)]
fn put(buf: &mut Vec<u8>, s: &[u8]) {
    let n = s.len();
    assert!(buf.capacity() - buf.len() >= n && n <= 32);
    // SAFETY: room checked above; the reads stay inside `s` (overlapping copies of its first
    // and last bytes), the writes inside the spare capacity, and `set_len` covers only the n
    // bytes written.
    unsafe {
        let src = s.as_ptr();
        let dst = buf.as_mut_ptr().add(buf.len());
        if n >= 16 {
            let a = std::ptr::read_unaligned(src as *const u128);
            let b = std::ptr::read_unaligned(src.add(n - 16) as *const u128);
            std::ptr::write_unaligned(dst as *mut u128, a);
            std::ptr::write_unaligned(dst.add(n - 16) as *mut u128, b);
        } else if n >= 8 {
            let a = std::ptr::read_unaligned(src as *const u64);
            let b = std::ptr::read_unaligned(src.add(n - 8) as *const u64);
            std::ptr::write_unaligned(dst as *mut u64, a);
            std::ptr::write_unaligned(dst.add(n - 8) as *mut u64, b);
        } else {
            for k in 0..n {
                *dst.add(k) = *src.add(k);
            }
        }
        buf.set_len(buf.len() + n);
    }
}

impl<W: Write> CsvWriter<W> {
    pub fn new(out: W) -> CsvWriter<W> {
        CsvWriter {
            out,
            buf: Vec::with_capacity(CHUNK + 4096),
            runs: Vec::new(),
            n_real: 0,
            n_int: 0,
            n_bool: 0,
            max_row: 0,
            float: zmij::Buffer::new(),
            int: itoa::Buffer::new(),
        }
    }

    /// The underlying writer (after `finish`).
    pub fn into_inner(self) -> W {
        self.out
    }

    #[inline]
    fn real(&mut self, x: f64) {
        // Exact zeros are common in results (unused channels, inputs off) and cheap to spot.
        if x == 0.0 {
            put(
                &mut self.buf,
                if x.is_sign_negative() {
                    b"-0.0"
                } else {
                    b"0.0"
                },
            );
        } else if x.is_finite() {
            put(&mut self.buf, self.float.format_finite(x).as_bytes());
        } else {
            format_f64(&mut self.buf, &mut self.float, x);
        }
    }

    fn row(&mut self, block: &RowBlock, k: usize) {
        let real = &block.real[k * self.n_real..(k + 1) * self.n_real];
        let int = &block.int[k * self.n_int..(k + 1) * self.n_int];
        let boolean = &block.boolean[k * self.n_bool..(k + 1) * self.n_bool];
        self.buf.reserve(self.max_row);
        self.real(block.time[k]);
        for r in 0..self.runs.len() {
            let (kind, first, n) = self.runs[r];
            match kind {
                ColumnKind::Real => {
                    for &x in &real[first..first + n] {
                        self.buf.push(b',');
                        self.real(x);
                    }
                }
                ColumnKind::Integer => {
                    for &x in &int[first..first + n] {
                        self.buf.push(b',');
                        put(&mut self.buf, self.int.format(x).as_bytes());
                    }
                }
                ColumnKind::Boolean => {
                    for &x in &boolean[first..first + n] {
                        self.buf.extend_from_slice(if x { b",1" } else { b",0" });
                    }
                }
            }
        }
        self.buf.push(b'\n');
    }

    fn drain(&mut self) -> io::Result<()> {
        self.out.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }
}

impl<W: Write> ResultSink for CsvWriter<W> {
    fn begin(&mut self, schema: &Schema) -> io::Result<()> {
        self.runs.clear();
        for c in &schema.columns {
            match self.runs.last_mut() {
                Some((kind, first, n)) if *kind == c.kind && *first + *n == c.index => *n += 1,
                _ => self.runs.push((c.kind, c.index, 1)),
            }
        }
        self.max_row = MAX_VALUE * (schema.columns.len() + 1) + 16;
        self.n_real = schema.n_real;
        self.n_int = schema.n_int;
        self.n_bool = schema.n_bool;
        self.buf.extend_from_slice(b"time");
        for c in &schema.columns {
            self.buf.push(b',');
            self.buf.extend_from_slice(c.name.as_bytes());
        }
        self.buf.push(b'\n');
        Ok(())
    }

    fn write(&mut self, block: &mut RowBlock) -> io::Result<()> {
        for k in 0..block.rows() {
            self.row(block, k);
            if self.buf.len() >= CHUNK {
                self.drain()?;
            }
        }
        block.clear();
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.drain()?;
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(x: f64) -> String {
        let mut b = Vec::new();
        format_f64(&mut b, &mut zmij::Buffer::new(), x);
        String::from_utf8(b).unwrap()
    }

    #[test]
    fn numbers_read_back_bit_identical_in_their_shortest_form() {
        assert_eq!(text(1e-3), "0.001");
        assert_eq!(text(1.5e-7), "1.5e-7");
        assert_eq!(text(1e16), "1e+16");
        assert_eq!(text(1.5e-5), "0.000015");
        assert_eq!(text(123.0), "123.0");
        assert_eq!(text(-0.0), "-0.0");
        assert_eq!(text(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
        // Random bit patterns: every exponent, subnormals included.
        let mut bits: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..100_000 {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            let v = f64::from_bits(bits);
            if v.is_finite() {
                assert_eq!(
                    text(v).parse::<f64>().unwrap().to_bits(),
                    v.to_bits(),
                    "{v:e}"
                );
            }
        }
    }

    #[test]
    fn rows_keep_the_column_order_and_kinds() {
        let mut s = Schema::default();
        s.push("a.x".into(), ColumnKind::Real);
        s.push("a.n".into(), ColumnKind::Integer);
        s.push("a.on".into(), ColumnKind::Boolean);
        s.push("a.y".into(), ColumnKind::Real);
        let mut block = RowBlock::new(&s, 2);
        block.time.extend([0.0, 0.25]);
        block.real.extend([0.0, 2.5e-9, f64::INFINITY, -0.0]);
        block.int.extend([-7, 42]);
        block.boolean.extend([true, false]);
        let mut w = CsvWriter::new(Vec::new());
        w.begin(&s).unwrap();
        w.write(&mut block).unwrap();
        w.finish().unwrap();
        assert_eq!(block.rows(), 0);
        assert_eq!(
            String::from_utf8(w.into_inner()).unwrap(),
            "time,a.x,a.n,a.on,a.y\n0.0,0.0,-7,1,2.5e-9\n0.25,inf,42,0,-0.0\n"
        );
    }
}
