//! The rows a result sink receives: the [`Schema`] of the recorded columns, a [`RowBlock`] of
//! rows filled by the master without allocating, and the [`ResultSink`] a writer implements.

use std::io;

/// The type of a recorded column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    Real,
    Integer,
    Boolean,
}

/// One recorded column: its name (`comp.var`), kind and index among the columns of its kind.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    pub name: String,
    pub kind: ColumnKind,
    pub index: usize,
}

/// The recorded columns after `time`, in output order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Schema {
    pub columns: Vec<Column>,
    /// Number of Real, Integer and Boolean columns.
    pub n_real: usize,
    pub n_int: usize,
    pub n_bool: usize,
}

impl Schema {
    /// Appends a column; returns its index among the columns of its kind.
    pub fn push(&mut self, name: String, kind: ColumnKind) -> usize {
        let n = match kind {
            ColumnKind::Real => &mut self.n_real,
            ColumnKind::Integer => &mut self.n_int,
            ColumnKind::Boolean => &mut self.n_bool,
        };
        let index = *n;
        *n += 1;
        self.columns.push(Column { name, kind, index });
        index
    }
}

/// Rows of results, stored row-major by kind: row `k`'s Real values are
/// `real[k * n_real .. (k + 1) * n_real]`, and so on. Its capacity is fixed when it is made, so
/// that filling it never allocates.
#[derive(Clone, Debug, Default)]
pub struct RowBlock {
    pub time: Vec<f64>,
    pub real: Vec<f64>,
    pub int: Vec<i32>,
    pub boolean: Vec<bool>,
}

impl RowBlock {
    /// A block for `rows` rows of `schema`.
    #[must_use]
    pub fn new(schema: &Schema, rows: usize) -> RowBlock {
        RowBlock {
            time: Vec::with_capacity(rows),
            real: Vec::with_capacity(rows * schema.n_real),
            int: Vec::with_capacity(rows * schema.n_int),
            boolean: Vec::with_capacity(rows * schema.n_bool),
        }
    }

    #[must_use]
    pub fn rows(&self) -> usize {
        self.time.len()
    }

    #[must_use]
    pub fn is_full(&self) -> bool {
        self.time.len() == self.time.capacity()
    }

    pub fn clear(&mut self) {
        self.time.clear();
        self.real.clear();
        self.int.clear();
        self.boolean.clear();
    }
}

/// Where the rows of a run go. `write` is called once per full block (and once with the last,
/// partly filled block before `finish`); it leaves `block` empty and may swap its buffers for
/// others of the same capacity.
pub trait ResultSink {
    /// Called once before the first block.
    fn begin(&mut self, schema: &Schema) -> io::Result<()>;
    fn write(&mut self, block: &mut RowBlock) -> io::Result<()>;
    /// Writes out everything still buffered.
    fn finish(&mut self) -> io::Result<()>;
}

/// Rows per block handed from the master to a writer.
pub const BLOCK_ROWS: usize = 1024;
