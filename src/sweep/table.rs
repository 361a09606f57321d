//! CSV and JSON of a table of numbers, at full precision and in a fixed order.

use crate::math::Real;
use rayon::prelude::*;
use std::io::{self, Write};

/// Something with named columns and rows of numbers.
pub trait Table: Sync {
    fn header(&self) -> Vec<&'static str>;
    fn len(&self) -> usize;
    /// Appends row `i`'s values to `out` (`None`: no value, written empty / null).
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>);
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The shortest text that reads back as the same f64 (ryu), without a redundant `.0`; −0 as 0.
/// `v` must be finite (the writers turn a non-finite value into an empty cell / null).
pub fn format_number(v: Real, out: &mut String) {
    debug_assert!(v.is_finite(), "format_number({v})");
    let mut b = ryu::Buffer::new();
    let s = b.format_finite(v + 0.0);
    out.push_str(s.strip_suffix(".0").unwrap_or(s));
}

const CHUNK: usize = 4096;

/// Formats rows in parallel, a batch of chunks at a time, and writes them in order: memory stays
/// bounded by the batch however large the table.
fn write_chunks(t: &dyn Table, w: &mut dyn Write, line: impl Fn(&[Option<Real>], &mut String, bool) + Sync) -> io::Result<()> {
    let n = t.len();
    let n_chunks = n.div_ceil(CHUNK);
    let batch = 8 * rayon::current_num_threads().max(1);
    for first in (0..n_chunks).step_by(batch) {
        let chunks: Vec<String> = (first..(first + batch).min(n_chunks))
            .into_par_iter()
            .map(|c| {
                let mut s = String::with_capacity(CHUNK * 64);
                let mut row = Vec::new();
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    row.clear();
                    t.row(i, &mut row);
                    line(&row, &mut s, i + 1 == n);
                }
                s
            })
            .collect();
        for s in chunks {
            w.write_all(s.as_bytes())?;
        }
    }
    Ok(())
}

/// CSV: a header line of column names, then one line per row.
pub fn write_csv(t: &dyn Table, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{}", t.header().join(","))?;
    write_chunks(t, w, |row, s, _| {
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            // An undefined value is an empty cell, never a made-up number.
            if let Some(v) = v.filter(|v| v.is_finite()) {
                format_number(v, s);
            }
        }
        s.push('\n');
    })
}

/// JSON: an array of objects, one per row, keys in column order.
pub fn write_json(t: &dyn Table, w: &mut dyn Write) -> io::Result<()> {
    let header = t.header();
    w.write_all(b"[\n")?;
    write_chunks(t, w, |row, s, last| {
        s.push_str("  {");
        for (j, (name, v)) in header.iter().zip(row).enumerate() {
            if j > 0 {
                s.push_str(", ");
            }
            s.push('"');
            s.push_str(name);
            s.push_str("\": ");
            match v.filter(|v| v.is_finite()) {
                Some(v) => format_number(v, s),
                None => s.push_str("null"),
            }
        }
        s.push_str(if last { "}\n" } else { "},\n" });
    })?;
    w.write_all(b"]\n")
}

#[cfg(test)]
mod tests {
    use super::format_number;

    #[test]
    fn numbers_round_trip_shortest() {
        for v in [0.0, -0.0, 1.0, -30.0, 0.1, 1e-20, 123456.789, f64::MAX, 5e-324, -1.5e300] {
            let mut s = String::new();
            format_number(v, &mut s);
            assert_eq!(s.parse::<f64>().unwrap(), v + 0.0, "{s}");
        }
        let mut s = String::new();
        format_number(-0.0, &mut s);
        format_number(30.0, &mut s);
        assert_eq!(s, "030");
    }
}
