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
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use rayon::prelude::*;
use std::io::{self, Write};
use std::sync::Arc;

/// Rows per row group: 16 columns of 2¹⁷ doubles are 16 MiB, a common row-group size.
pub const ROW_GROUP: usize = 1 << 17;

/// The unit of a column, from its name's suffix (SPEC §1: every name ends in its unit): `deg`, `mm`,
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

/// Writes `t` as Parquet to `w`, with `metadata` (key, value) in the file's key-value metadata
/// after the units.
pub fn write_parquet(t: &dyn Table, metadata: &[(&str, String)], w: &mut dyn Write) -> io::Result<()> {
    let header = t.header();
    let texts = t.text_columns();
    // Text columns (a row's names) are required UTF-8 strings; the rest optional doubles.
    let field = |j: usize, name: &str| {
        if j < texts {
            Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
                .with_repetition(Repetition::REQUIRED)
                .with_logical_type(Some(LogicalType::String))
                .build()
        } else {
            Type::primitive_type_builder(name, PhysicalType::DOUBLE).with_repetition(Repetition::OPTIONAL).build()
        }
    };
    let fields =
        header.iter().enumerate().map(|(j, name)| field(j, name).map(Arc::new)).collect::<Result<Vec<_>, _>>().map_err(io_error)?;
    let schema = Arc::new(Type::group_type_builder("wishbone").with_fields(fields).build().map_err(io_error)?);
    let json = |s: &str| serde_json::Value::from(s).to_string();
    // A text column (a name) has no unit: "".
    let units: Vec<String> =
        header.iter().enumerate().map(|(j, c)| format!("{}:{}", json(c), json(if j < texts { "" } else { unit_of(c) }))).collect();
    let kv = std::iter::once(KeyValue::new("wishbone.units".into(), format!("{{{}}}", units.join(","))))
        .chain(metadata.iter().map(|(k, v)| KeyValue::new(k.to_string(), v.clone())))
        .collect();
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        // Doubles of a sweep seldom repeat: trying a dictionary first only costs time.
        .set_dictionary_enabled(false)
        .set_max_row_group_size(ROW_GROUP)
        .set_key_value_metadata(Some(kv))
        .build();
    // The writer wants to own a `Send` sink: it writes into a buffer that is handed on to `w` after
    // every row group (its offsets count what went through it, not what the buffer holds).
    let mut file = SerializedFileWriter::new(Vec::new(), schema, Arc::new(props)).map_err(io_error)?;
    let n = t.len();
    let cols = header.len() - texts;
    let mut rows: Vec<Option<Real>> = Vec::new();
    let (mut values, mut defined) = (Vec::new(), Vec::new());
    for first in (0..n).step_by(ROW_GROUP) {
        let m = ROW_GROUP.min(n - first);
        // The group's rows, formed in parallel (row-major), then written a column at a time.
        rows.clear();
        rows.resize(m * cols, None);
        rows.par_chunks_mut(cols).enumerate().for_each_init(Vec::new, |row, (i, out)| {
            row.clear();
            t.row(first + i, row);
            debug_assert_eq!(row.len(), cols);
            // As the CSV: a non-finite value is null, and −0 is 0.
            out.iter_mut().zip(row.iter()).for_each(|(o, v)| *o = v.filter(|v| v.is_finite()).map(|v| v + 0.0));
        });
        let mut group = file.next_row_group().map_err(io_error)?;
        for k in 0..texts {
            let Some(mut column) = group.next_column().map_err(io_error)? else { break };
            let strings: Vec<ByteArray> = (first..first + m).map(|i| ByteArray::from(t.text(i, k))).collect();
            column.typed::<ByteArrayType>().write_batch(&strings, None, None).map_err(io_error)?;
            column.close().map_err(io_error)?;
        }
        let mut j = 0;
        while let Some(mut column) = group.next_column().map_err(io_error)? {
            values.clear();
            defined.clear();
            for v in rows[j..].iter().step_by(cols) {
                defined.push(i16::from(v.is_some()));
                values.extend(*v);
            }
            column.typed::<DoubleType>().write_batch(&values, Some(&defined), None).map_err(io_error)?;
            column.close().map_err(io_error)?;
            j += 1;
        }
        group.close().map_err(io_error)?;
        file.flush()?;
        w.write_all(&std::mem::take(file.inner_mut()))?;
    }
    let rest = file.into_inner().map_err(io_error)?;
    w.write_all(&rest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::ALL;
    use crate::sweep::SURFACE_COLUMNS;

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
