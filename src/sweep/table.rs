//! CSV and JSON of a table of numbers, at full precision and in a fixed order.

use crate::format::{csv_field, format_number};
use crate::math::Real;
use rayon::prelude::*;
use std::io::{self, Write};

/// Something with named columns and rows of numbers.
pub trait Table: Sync {
    fn header(&self) -> Vec<&'static str>;
    fn len(&self) -> usize;
    /// Appends row `i`'s values to `out` (`None`: no value, written empty / null): one for each
    /// column after the text columns.
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>);
    /// How many of the first columns hold text (names, not numbers): 0 for a table of numbers.
    fn text_columns(&self) -> usize {
        0
    }
    /// Row `i`'s text in text column `j` (`j < text_columns()`).
    fn text(&self, _i: usize, _j: usize) -> &str {
        ""
    }
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Rows a task formats at a time (about a megabyte of CSV for a sweep).
const CHUNK: usize = 1024;

/// Formats rows in parallel, a batch of chunks at a time, and writes them in order: memory stays
/// bounded by a few batches however large the table. The calling thread only writes: a producer
/// thread has the pool format the next batch meanwhile, so that neither waits for the other, and the
/// written chunks' buffers go back to it to be filled again (no fresh pages to fault in).
fn write_chunks(t: &dyn Table, w: &mut dyn Write, line: impl Fn(usize, &[Option<Real>], &mut String, bool) + Sync) -> io::Result<()> {
    let n = t.len();
    let n_chunks = n.div_ceil(CHUNK);
    let batch = 8 * rayon::current_num_threads().max(1);
    let fill = |c: usize, mut s: String| {
        let mut row = Vec::new();
        for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
            row.clear();
            t.row(i, &mut row);
            line(i, &row, &mut s, i + 1 == n);
        }
        s
    };
    // One batch formatted ahead of the one being written.
    let (full_tx, full_rx) = std::sync::mpsc::sync_channel::<Vec<String>>(1);
    let (empty_tx, empty_rx) = std::sync::mpsc::channel::<String>();
    std::thread::scope(|scope| {
        scope.spawn(move || {
            for first in (0..n_chunks).step_by(batch) {
                let end = (first + batch).min(n_chunks);
                let mut spare: Vec<String> = empty_rx.try_iter().take(end - first).collect();
                spare.resize_with(end - first, String::new);
                let chunks: Vec<String> = spare.into_par_iter().zip(first..end).map(|(s, c)| fill(c, s)).collect();
                // The writer stopped (an error): so do we.
                if full_tx.send(chunks).is_err() {
                    return;
                }
            }
        });
        for chunks in full_rx {
            for mut s in chunks {
                w.write_all(s.as_bytes())?;
                s.clear();
                // The producer may be done; the buffer is then simply dropped.
                let _ = empty_tx.send(s);
            }
        }
        Ok(())
    })
}

/// CSV: a header line of column names, then one line per row.
pub fn write_csv(t: &dyn Table, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{}", t.header().join(","))?;
    let texts = t.text_columns();
    write_chunks(t, w, |i, row, s, _| {
        for j in 0..texts {
            if j > 0 {
                s.push(',');
            }
            csv_field(t.text(i, j), s);
        }
        for (j, v) in row.iter().enumerate() {
            if j + texts > 0 {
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
    let texts = t.text_columns();
    w.write_all(b"[\n")?;
    write_chunks(t, w, |i, row, s, last| {
        s.push_str("  {");
        for (j, name) in header.iter().take(texts).enumerate() {
            if j > 0 {
                s.push_str(", ");
            }
            s.push('"');
            s.push_str(name);
            s.push_str("\": ");
            s.push_str(&serde_json::Value::from(t.text(i, j)).to_string());
        }
        for (j, (name, v)) in header.iter().skip(texts).zip(row).enumerate() {
            if j + texts > 0 {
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
