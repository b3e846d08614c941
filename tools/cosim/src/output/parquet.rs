//! Parquet results: a `time` column and one column per recorded signal, with the CSV's names,
//! as required (non-null) DOUBLE, INT32 and BOOLEAN columns, plain encoding, LZ4-compressed
//! (`LZ4_RAW`: on these columns as small as Snappy and cheaper to write), without statistics
//! (computing them costs about 5 % of a run writing every output). Rows are gathered column by
//! column and written as a row group every [`ROW_GROUP_ROWS`] rows, so a long run never holds
//! more than one row group in memory.

use super::block::{ColumnKind, ResultSink, RowBlock, Schema};
use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, DataType, DoubleType, Int32Type};
use parquet::errors::ParquetError;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::writer::{SerializedFileWriter, SerializedRowGroupWriter};
use parquet::schema::types::Type;
use std::io::{self, Write};
use std::sync::Arc;

/// Rows per row group.
pub const ROW_GROUP_ROWS: usize = 1 << 15;

fn io_err(e: ParquetError) -> io::Error {
    io::Error::other(e.to_string())
}

/// The columns of the row group being gathered.
#[derive(Default)]
struct Columns {
    time: Vec<f64>,
    real: Vec<Vec<f64>>,
    int: Vec<Vec<i32>>,
    boolean: Vec<Vec<bool>>,
}

impl Columns {
    fn new(s: &Schema) -> Columns {
        let n = ROW_GROUP_ROWS;
        Columns {
            time: Vec::with_capacity(n),
            real: (0..s.n_real).map(|_| Vec::with_capacity(n)).collect(),
            int: (0..s.n_int).map(|_| Vec::with_capacity(n)).collect(),
            boolean: (0..s.n_bool).map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    /// Appends rows `from..to` of a block, column by column.
    fn append(&mut self, b: &RowBlock, from: usize, to: usize) {
        self.time.extend_from_slice(&b.time[from..to]);
        fn transpose<T: Copy>(cols: &mut [Vec<T>], rows: &[T], from: usize, to: usize) {
            let w = cols.len();
            for (j, col) in cols.iter_mut().enumerate() {
                col.extend((from..to).map(|k| rows[k * w + j]));
            }
        }
        transpose(&mut self.real, &b.real, from, to);
        transpose(&mut self.int, &b.int, from, to);
        transpose(&mut self.boolean, &b.boolean, from, to);
    }

    fn clear(&mut self) {
        self.time.clear();
        self.real.iter_mut().for_each(Vec::clear);
        self.int.iter_mut().for_each(Vec::clear);
        self.boolean.iter_mut().for_each(Vec::clear);
    }
}

/// Writes Parquet results to `W` (a file, a `Vec<u8>`, …).
pub struct ParquetWriter<W: Write + Send> {
    out: Option<W>,
    file: Option<SerializedFileWriter<W>>,
    /// Per column after `time`, in file order: (kind, index among its kind).
    order: Vec<(ColumnKind, usize)>,
    cols: Columns,
}

impl<W: Write + Send> ParquetWriter<W> {
    pub fn new(out: W) -> ParquetWriter<W> {
        ParquetWriter {
            out: Some(out),
            file: None,
            order: Vec::new(),
            cols: Columns::default(),
        }
    }

    /// The underlying writer, after `finish`.
    pub fn into_inner(self) -> Option<W> {
        self.out
    }

    fn flush_row_group(&mut self) -> io::Result<()> {
        let Some(file) = &mut self.file else {
            return Ok(());
        };
        if self.cols.time.is_empty() {
            return Ok(());
        }
        let mut rg = file.next_row_group().map_err(io_err)?;
        column::<DoubleType, W>(&mut rg, &self.cols.time)?;
        for &(kind, i) in &self.order {
            match kind {
                ColumnKind::Real => column::<DoubleType, W>(&mut rg, &self.cols.real[i])?,
                ColumnKind::Integer => column::<Int32Type, W>(&mut rg, &self.cols.int[i])?,
                ColumnKind::Boolean => column::<BoolType, W>(&mut rg, &self.cols.boolean[i])?,
            }
        }
        rg.close().map_err(io_err)?;
        self.cols.clear();
        Ok(())
    }
}

/// Writes the next column of the row group.
fn column<T: DataType, W: Write + Send>(
    rg: &mut SerializedRowGroupWriter<'_, W>,
    values: &[T::T],
) -> io::Result<()> {
    let mut c = rg
        .next_column()
        .map_err(io_err)?
        .ok_or_else(|| io::Error::other("parquet: more columns than in the schema"))?;
    c.typed::<T>()
        .write_batch(values, None, None)
        .map_err(io_err)?;
    c.close().map_err(io_err)
}

fn schema_of(s: &Schema) -> Result<Type, ParquetError> {
    let field = |name: &str, t: PhysicalType| {
        Type::primitive_type_builder(name, t)
            .with_repetition(Repetition::REQUIRED)
            .build()
            .map(Arc::new)
    };
    let mut fields = vec![field("time", PhysicalType::DOUBLE)?];
    for c in &s.columns {
        let t = match c.kind {
            ColumnKind::Real => PhysicalType::DOUBLE,
            ColumnKind::Integer => PhysicalType::INT32,
            ColumnKind::Boolean => PhysicalType::BOOLEAN,
        };
        fields.push(field(&c.name, t)?);
    }
    Type::group_type_builder("results")
        .with_fields(fields)
        .build()
}

impl<W: Write + Send> ResultSink for ParquetWriter<W> {
    fn begin(&mut self, schema: &Schema) -> io::Result<()> {
        let out = self
            .out
            .take()
            .ok_or_else(|| io::Error::other("parquet: begin called twice"))?;
        let props = WriterProperties::builder()
            .set_compression(Compression::LZ4_RAW)
            .set_dictionary_enabled(false)
            .set_statistics_enabled(EnabledStatistics::None)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_created_by(format!("cosim {}", env!("CARGO_PKG_VERSION")))
            .build();
        let t = schema_of(schema).map_err(io_err)?;
        self.file =
            Some(SerializedFileWriter::new(out, Arc::new(t), Arc::new(props)).map_err(io_err)?);
        self.order = schema.columns.iter().map(|c| (c.kind, c.index)).collect();
        self.cols = Columns::new(schema);
        Ok(())
    }

    fn write(&mut self, block: &mut RowBlock) -> io::Result<()> {
        let mut k = 0;
        while k < block.rows() {
            let room = ROW_GROUP_ROWS - self.cols.time.len();
            let to = block.rows().min(k + room);
            self.cols.append(block, k, to);
            k = to;
            if self.cols.time.len() == ROW_GROUP_ROWS {
                self.flush_row_group()?;
            }
        }
        block.clear();
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.flush_row_group()?;
        if let Some(f) = self.file.take() {
            let mut out = f.into_inner().map_err(io_err)?;
            out.flush()?;
            self.out = Some(out);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    #[test]
    fn typed_columns_read_back_in_row_groups() {
        let mut s = Schema::default();
        s.push("a.x".into(), ColumnKind::Real);
        s.push("a.n".into(), ColumnKind::Integer);
        s.push("a.on".into(), ColumnKind::Boolean);
        let rows = ROW_GROUP_ROWS + 10;
        let file = tempfile::tempfile().unwrap();
        let mut w = ParquetWriter::new(file);
        w.begin(&s).unwrap();
        let mut block = RowBlock::new(&s, 1000);
        for k in 0..rows {
            block.time.push(k as f64 * 1e-3);
            block.real.push(-(k as f64) / 3.0);
            block.int.push(k as i32 - 5);
            block.boolean.push(k % 3 == 0);
            if block.is_full() || k + 1 == rows {
                w.write(&mut block).unwrap();
            }
        }
        w.finish().unwrap();
        let r = SerializedFileReader::new(w.into_inner().unwrap()).unwrap();
        let meta = r.metadata();
        assert_eq!(meta.num_row_groups(), 2);
        assert_eq!(meta.row_group(0).num_rows() as usize, ROW_GROUP_ROWS);
        let schema = meta.file_metadata().schema_descr();
        let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
        assert_eq!(names, ["time", "a.x", "a.n", "a.on"]);
        for (k, row) in r.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            let f: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
            assert_eq!(f[0], &Field::Double(k as f64 * 1e-3));
            assert_eq!(f[1], &Field::Double(-(k as f64) / 3.0));
            assert_eq!(f[2], &Field::Int(k as i32 - 5));
            assert_eq!(f[3], &Field::Bool(k % 3 == 0));
        }
    }
}
