//! Parquet of a table of numbers (`--format parquet`): one typed column per CSV column, for pandas,
//! polars, DuckDB or Spark.
//!
//! Every column is an optional `DOUBLE` named as in the CSV, holding the CSV's values exactly (−0 as
//! 0); an undefined value (an empty CSV cell, a JSON null) is a null. The file's key-value metadata gives each column's unit (`wishbone.units`,
//! a JSON object keyed by column name, in column order) and whatever the caller adds (the design's
//! name and SHA-256). Rows go out in the CSV's order, a row group of [`ROW_GROUP`] rows at a time, so
//! memory stays bounded however large the table; the bytes depend only on the table and the
//! metadata.

use super::table::Table;
use crate::math::Real;
use bytes::Bytes;
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::column::writer::{ColumnCloseResult, ColumnWriterImpl};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{WriterProperties, WriterPropertiesPtr};
use parquet::file::writer::{SerializedFileWriter, SerializedPageWriter, TrackedWrite};
use parquet::schema::types::{ColumnDescPtr, Type, TypePtr};
use rayon::prelude::*;
use std::io::{self, Write};
use std::sync::Arc;

/// Rows per row group: 16 columns of 2¹⁷ doubles are 16 MiB, a common row-group size.
pub const ROW_GROUP: usize = 1 << 17;

/// The unit of a column, from its name's suffix (docs/conventions.md: every name ends in its unit): `deg`, `mm`,
/// `deg/mm`, `deg/deg`, `N/mm`, `Hz`, `%`, `N`, and `1` for a dimensionless one (a unit vector's
/// component, a ratio).
pub fn unit_of(column: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 8] = [
        ("_deg_per_mm", "deg/mm"),
        ("_deg_per_deg", "deg/deg"),
        ("_n_per_mm", "N/mm"),
        ("_deg", "deg"),
        ("_mm", "mm"),
        ("_hz", "Hz"),
        ("_pct", "%"),
        ("_n", "N"),
    ];
    SUFFIXES.iter().find(|(s, _)| column.ends_with(s)).map_or("1", |(_, u)| u)
}

fn io_error(e: ParquetError) -> io::Error {
    match e {
        ParquetError::External(e) => match e.downcast::<io::Error>() {
            Ok(e) => *e,
            Err(e) => io::Error::other(e),
        },
        e => io::Error::other(e),
    }
}

/// The file's schema (a table's columns in order) and writer properties (units and `metadata` in
/// the key-value metadata).
fn schema_and_properties(t: &dyn Table, metadata: &[(&str, String)]) -> Result<(TypePtr, WriterPropertiesPtr), ParquetError> {
    let header = t.header();
    // Text columns (a row's names) are required UTF-8 strings; the rest optional doubles.
    let field = |j: usize, name: &str| {
        if t.is_text(j) {
            Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
                .with_repetition(Repetition::REQUIRED)
                .with_logical_type(Some(LogicalType::String))
                .build()
        } else {
            Type::primitive_type_builder(name, PhysicalType::DOUBLE).with_repetition(Repetition::OPTIONAL).build()
        }
    };
    let fields = header.iter().enumerate().map(|(j, name)| field(j, name).map(Arc::new)).collect::<Result<Vec<_>, _>>()?;
    let schema = Arc::new(Type::group_type_builder("wishbone").with_fields(fields).build()?);
    let json = |s: &str| serde_json::Value::from(s).to_string();
    // A text column (a name) has no unit: "".
    let units: Vec<String> =
        header.iter().enumerate().map(|(j, c)| format!("{}:{}", json(c), json(if t.is_text(j) { "" } else { unit_of(c) }))).collect();
    let kv = std::iter::once(KeyValue::new("wishbone.units".into(), format!("{{{}}}", units.join(","))))
        .chain(metadata.iter().map(|(k, v)| KeyValue::new(k.to_string(), v.clone())))
        .collect();
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        // Doubles of a sweep seldom repeat: a dictionary costs more than it saves (measured on the
        // 1000 × 1000 surface, with a 16 KiB limit so that columns of distinct values fall back at
        // once: 9 % more CPU for a 6 % smaller file).
        .set_dictionary_enabled(false)
        .set_max_row_group_size(ROW_GROUP)
        .set_key_value_metadata(Some(kv))
        .build();
    Ok((schema, Arc::new(props)))
}

/// Writes `t` as Parquet to `w`, with `metadata` (key, value) in the file's key-value metadata
/// after the units.
pub fn write_parquet(t: &dyn Table, metadata: &[(&str, String)], w: &mut dyn Write) -> io::Result<()> {
    let columns = t.header().len();
    let (schema, props) = schema_and_properties(t, metadata).map_err(io_error)?;
    // The writer wants to own a `Send` sink: it writes into a buffer that is handed on to `w` after
    // every row group (its offsets count what went through it, not what the buffer holds).
    let mut file = SerializedFileWriter::new(Vec::new(), schema, props.clone()).map_err(io_error)?;
    // The numbers' columns, encoded ahead; the texts' are written in their places in between.
    let descr: Vec<ColumnDescPtr> =
        file.schema_descr().columns().iter().enumerate().filter(|(j, _)| !t.is_text(*j)).map(|(_, c)| c.clone()).collect();
    let n = t.len();
    let groups = (0..n).step_by(ROW_GROUP).map(|first| first..(first + ROW_GROUP).min(n));
    // A producer thread has the pool form and encode the next row group while this thread splices
    // the last one into the file and hands it to `w`, so that neither waits for the other (as the
    // CSV's writer overlaps formatting and writing).
    let (tx, rx) = std::sync::mpsc::sync_channel::<Result<Vec<Encoded>, ParquetError>>(1);
    std::thread::scope(|scope| {
        let (descr, props, groups_ahead) = (&descr, &props, groups.clone());
        scope.spawn(move || {
            let mut blocks = Vec::new();
            for rows in groups_ahead {
                // The writer stopped (an error): so do we.
                if tx.send(encode_group(t, descr, props, rows, &mut blocks)).is_err() {
                    return;
                }
            }
        });
        for (rows, encoded) in groups.zip(rx) {
            let mut group = file.next_row_group().map_err(io_error)?;
            let mut numbers = encoded.map_err(io_error)?.into_iter();
            let mut k = 0;
            for j in 0..columns {
                if t.is_text(j) {
                    let Some(mut column) = group.next_column().map_err(io_error)? else { break };
                    let strings: Vec<ByteArray> = rows.clone().map(|i| ByteArray::from(t.text(i, k))).collect();
                    column.typed::<ByteArrayType>().write_batch(&strings, None, None).map_err(io_error)?;
                    column.close().map_err(io_error)?;
                    k += 1;
                } else if let Some((bytes, close)) = numbers.next() {
                    group.append_column(&bytes, close).map_err(io_error)?;
                }
            }
            group.close().map_err(io_error)?;
            file.flush()?;
            w.write_all(file.inner_mut())?;
            file.inner_mut().clear();
        }
        Ok::<_, io::Error>(())
    })?;
    let rest = file.into_inner().map_err(io_error)?;
    w.write_all(&rest)
}

/// A column chunk encoded on its own: its bytes, and what
/// [`SerializedRowGroupWriter::append_column`] needs to splice them into the file.
///
/// [`SerializedRowGroupWriter::append_column`]: parquet::file::writer::SerializedRowGroupWriter::append_column
type Encoded = (Bytes, ColumnCloseResult);

/// The double columns (those of `descr`) of the row group of `rows`, encoded: the rows formed in
/// parallel a block at a time into `blocks`, each block by column (NaN for a null) so that a column
/// is read in runs of a block rather than a value a row apart; then each column chunk encoded and
/// compressed on its own, in parallel.
fn encode_group(
    t: &dyn Table,
    descr: &[ColumnDescPtr],
    props: &WriterPropertiesPtr,
    rows: std::ops::Range<usize>,
    blocks: &mut Vec<Real>,
) -> Result<Vec<Encoded>, ParquetError> {
    let (cols, m) = (descr.len(), rows.len());
    if cols == 0 {
        return Ok(Vec::new());
    }
    blocks.resize(m.div_ceil(BLOCK) * BLOCK * cols, 0.0);
    blocks.par_chunks_mut(BLOCK * cols).enumerate().for_each_init(Vec::new, |row, (b, block)| {
        for (r, i) in (rows.start + b * BLOCK..(rows.start + (b + 1) * BLOCK).min(rows.end)).enumerate() {
            row.clear();
            t.row(i, row);
            debug_assert_eq!(row.len(), cols);
            // As the CSV: a non-finite value is null, and −0 is 0.
            for (j, v) in row.iter().enumerate() {
                block[j * BLOCK + r] = v.filter(|v| v.is_finite()).map_or(Real::NAN, |v| v + 0.0);
            }
        }
    });
    let blocks = &*blocks;
    (0..cols)
        .into_par_iter()
        .map(|j| {
            let runs = (0..m).step_by(BLOCK).map(|r| &blocks[r * cols + j * BLOCK..][..BLOCK.min(m - r)]);
            encode_doubles(descr[j].clone(), props, m, runs)
        })
        .collect()
}

/// Rows formed at a time, and the values handed to the column writer at once: a multiple of its
/// mini-batch (1024 values, after which it decides whether a page is full), so pages break where a
/// single call with the whole column would break them.
const BLOCK: usize = 4096;

/// The definition levels of a run with no null.
static DEFINED: [i16; BLOCK] = [1; BLOCK];

/// One optional DOUBLE column chunk of the `m` values of `runs` (NaN: null), encoded into a buffer
/// of its own.
fn encode_doubles<'a>(
    descr: ColumnDescPtr,
    props: &WriterPropertiesPtr,
    m: usize,
    runs: impl Iterator<Item = &'a [Real]>,
) -> Result<Encoded, ParquetError> {
    // Room for the values uncompressed and Snappy's worst case (n + n/6 + 32 bytes a page), so
    // the buffer never grows by copying.
    let mut sink = TrackedWrite::new(Vec::with_capacity(m * 10 + 4096));
    let mut column = ColumnWriterImpl::<DoubleType>::new(descr, props.clone(), Box::new(SerializedPageWriter::new(&mut sink)));
    let (mut values, mut defined) = (Vec::new(), Vec::new());
    for run in runs {
        if !run.iter().any(|v| v.is_nan()) {
            column.write_batch(run, Some(&DEFINED[..run.len()]), None)?;
            continue;
        }
        values.clear();
        defined.clear();
        for &v in run {
            defined.push(i16::from(!v.is_nan()));
            if !v.is_nan() {
                values.push(v);
            }
        }
        column.write_batch(&values, Some(&defined), None)?;
    }
    let close = column.close()?;
    Ok((Bytes::from(sink.into_inner()?), close))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::ALL;
    use crate::sweep::SURFACE_COLUMNS;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    /// Three columns of `n` rows: one always defined; one null in a short stretch and in the last
    /// rows (so some blocks have no null and some have a few); one with each kind of value the
    /// writers map (none, NaN, ±∞, −0) among ordinary ones, so every block has nulls.
    struct Synthetic(usize);

    impl Table for Synthetic {
        fn header(&self) -> Vec<&'static str> {
            vec!["travel_mm", "camber_deg", "motion_ratio"]
        }
        fn len(&self) -> usize {
            self.0
        }
        fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
            let x = i as Real;
            let sometimes = !(5000..5100).contains(&i) && i + 10 < self.0;
            let odd = match i % 11 {
                0 => None,
                1 => Some(Real::NAN),
                2 => Some(Real::INFINITY),
                3 => Some(Real::NEG_INFINITY),
                4 => Some(-0.0),
                _ => Some(x.sqrt() * 1.1),
            };
            out.extend([Some(x * 0.1 - 3.0), sometimes.then(|| (x * 1e-3).sin()), odd]);
        }
    }

    /// [`Synthetic`] after a text column of names.
    struct Named(Synthetic, Vec<String>);

    impl Table for Named {
        fn header(&self) -> Vec<&'static str> {
            std::iter::once("case").chain(self.0.header()).collect()
        }
        fn len(&self) -> usize {
            self.0.len()
        }
        fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
            self.0.row(i, out)
        }
        fn text_columns(&self) -> usize {
            1
        }
        fn text(&self, i: usize, _: usize) -> &str {
            &self.1[i]
        }
    }

    fn parquet(t: &dyn Table) -> Vec<u8> {
        let mut out = Vec::new();
        write_parquet(t, &[], &mut out).unwrap();
        out
    }

    /// The straightforward writer, as this one was before it encoded in parallel: each row
    /// group's columns one after the other, each column's values in one call to the writer.
    fn serial(t: &dyn Table) -> Vec<u8> {
        let (schema, props) = schema_and_properties(t, &[]).unwrap();
        let mut file = SerializedFileWriter::new(Vec::new(), schema, props).unwrap();
        let rows: Vec<Vec<Option<Real>>> = (0..t.len())
            .map(|i| {
                let mut row = Vec::new();
                t.row(i, &mut row);
                row
            })
            .collect();
        for group in rows.chunks(ROW_GROUP) {
            let mut g = file.next_row_group().unwrap();
            let mut j = 0;
            while let Some(mut column) = g.next_column().unwrap() {
                let cells: Vec<Option<Real>> = group.iter().map(|r| r[j].filter(|v| v.is_finite()).map(|v| v + 0.0)).collect();
                let values: Vec<Real> = cells.iter().flatten().copied().collect();
                let defined: Vec<i16> = cells.iter().map(|v| i16::from(v.is_some())).collect();
                column.typed::<DoubleType>().write_batch(&values, Some(&defined), None).unwrap();
                column.close().unwrap();
                j += 1;
            }
            g.close().unwrap();
        }
        file.into_inner().unwrap()
    }

    /// Column chunks encoded in parallel, a block of values at a time, and spliced into the file
    /// give the bytes of the serial writer: the same pages, statistics and page index. Empty, one
    /// row, a short block alone, and two row groups whose last block is short.
    #[test]
    fn the_file_is_the_serial_writers_to_the_byte() {
        for n in [0, 1, BLOCK - 1, ROW_GROUP + 2 * BLOCK + 17] {
            let t = Synthetic(n);
            let file = parquet(&t);
            assert!(file == serial(&t), "{n} rows: other bytes than the serial writer's");
            assert!(file == parquet(&t), "{n} rows: two writes differ");
        }
    }

    /// A text column goes first in each row group, before the double columns spliced in.
    #[test]
    fn text_columns_come_first_in_every_row_group() {
        let n = ROW_GROUP + 5;
        let t = Named(Synthetic(n), (0..n).map(|i| format!("case {i}")).collect());
        let reader = SerializedFileReader::new(Bytes::from(parquet(&t))).unwrap();
        assert_eq!(reader.num_row_groups(), 2);
        let names: Vec<String> = reader.metadata().file_metadata().schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
        assert_eq!(names, ["case", "travel_mm", "camber_deg", "motion_ratio"]);
        for (i, r) in reader.get_row_iter(None).unwrap().enumerate() {
            let r = r.unwrap();
            let mut fields = r.get_column_iter().map(|(_, f)| f);
            assert_eq!(fields.next(), Some(&Field::Str(format!("case {i}"))), "row {i}");
            assert_eq!(fields.next(), Some(&Field::Double(i as Real * 0.1 - 3.0)), "row {i}");
        }
    }

    /// Read back by the parquet crate: every value to the bit, a null where the CSV is empty
    /// (none, NaN, ±∞), −0 as 0, in two row groups.
    #[test]
    fn values_read_back_exactly_with_nulls_where_the_csv_is_empty() {
        let t = Synthetic(ROW_GROUP + 2 * BLOCK + 17);
        let reader = SerializedFileReader::new(Bytes::from(parquet(&t))).unwrap();
        assert_eq!(reader.num_row_groups(), 2);
        let mut row = Vec::new();
        let mut nulls = [0; 3];
        for (i, r) in reader.get_row_iter(None).unwrap().enumerate() {
            row.clear();
            t.row(i, &mut row);
            for (j, (_, f)) in r.unwrap().get_column_iter().enumerate() {
                let want = row[j].filter(|v| v.is_finite()).map(|v| (v + 0.0).to_bits());
                let got = match f {
                    Field::Double(v) => Some(v.to_bits()),
                    Field::Null => None,
                    f => panic!("row {i} column {j}: not a double: {f:?}"),
                };
                assert_eq!(got, want, "row {i} column {j}");
                nulls[j] += usize::from(got.is_none());
            }
        }
        assert_eq!(nulls[0], 0);
        assert_eq!(nulls[1], 110);
        assert!(nulls[2] > t.0 / 3, "{nulls:?}");
    }

    #[test]
    fn units_by_suffix_agree_with_the_column_catalogue() {
        for c in ALL {
            let catalogue = if c.unit.is_empty() { "1" } else { c.unit };
            assert_eq!(unit_of(c.name), catalogue, "{}", c.name);
        }
        assert!(SURFACE_COLUMNS.iter().all(|c| ALL.iter().any(|a| a.name == *c)), "the surface's columns are the sweep's");
        for (name, unit) in [
            ("camber_gain_deg_per_mm", "deg/mm"),
            ("roll_steer_deg_per_deg", "deg/deg"),
            ("wheel_rate_n_per_mm", "N/mm"),
            ("ride_frequency_hz", "Hz"),
            ("anti_dive_pct", "%"),
            ("track_mm", "mm"),
            ("roll_deg", "deg"),
            ("motion_ratio", "1"),
        ] {
            assert_eq!(unit_of(name), unit, "{name}");
        }
    }
}
