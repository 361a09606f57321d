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
    /// How many columns hold text (names, not numbers): 0 for a table of numbers.
    fn text_columns(&self) -> usize {
        0
    }
    /// Whether column `j` (in header order) holds text: by default the first `text_columns()`.
    fn is_text(&self, j: usize) -> bool {
        j < self.text_columns()
    }
    /// Row `i`'s text in text column `j` (the `j`th text column, `j < text_columns()`).
    fn text(&self, _i: usize, _j: usize) -> &str {
        ""
    }
    /// Row `i`'s numbers (as [`Table::row`]) and its texts (in text-column order) at once, for a
    /// table that computes a row's both from one solve.
    fn row_and_text<'s>(&'s self, i: usize, out: &mut Vec<Option<Real>>, texts: &mut Vec<&'s str>) {
        self.row(i, out);
        texts.extend((0..self.text_columns()).map(|j| self.text(i, j)));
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
fn write_chunks(t: &dyn Table, w: &mut dyn Write, line: impl Fn(&[Option<Real>], &[&str], &mut String, bool) + Sync) -> io::Result<()> {
    let n = t.len();
    let n_chunks = n.div_ceil(CHUNK);
    let batch = 8 * rayon::current_num_threads().max(1);
    let fill = |c: usize, mut s: String| {
        let (mut row, mut texts) = (Vec::new(), Vec::new());
        for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
            row.clear();
            texts.clear();
            t.row_and_text(i, &mut row, &mut texts);
            line(&row, &texts, &mut s, i + 1 == n);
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

/// Each header column's place: `Ok(k)` the `k`th text column, `Err(k)` the `k`th number.
fn places(t: &dyn Table) -> Vec<Result<usize, usize>> {
    let (mut texts, mut numbers) = (0, 0);
    (0..t.header().len())
        .map(|j| {
            if t.is_text(j) {
                texts += 1;
                Ok(texts - 1)
            } else {
                numbers += 1;
                Err(numbers - 1)
            }
        })
        .collect()
}

/// CSV: a header line of column names, then one line per row.
pub fn write_csv(t: &dyn Table, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{}", t.header().join(","))?;
    let places = places(t);
    write_chunks(t, w, |row, texts, s, _| {
        for (j, place) in places.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            match *place {
                Ok(k) => csv_field(texts.get(k).copied().unwrap_or(""), s),
                // An undefined value is an empty cell, never a made-up number.
                Err(k) => {
                    if let Some(v) = row.get(k).copied().flatten().filter(|v| v.is_finite()) {
                        format_number(v, s);
                    }
                }
            }
        }
        s.push('\n');
    })
}

/// JSON: an array of objects, one per row, keys in column order.
pub fn write_json(t: &dyn Table, w: &mut dyn Write) -> io::Result<()> {
    let header = t.header();
    let places = places(t);
    w.write_all(b"[\n")?;
    write_chunks(t, w, |row, texts, s, last| {
        s.push_str("  {");
        for (j, (name, place)) in header.iter().zip(&places).enumerate() {
            if j > 0 {
                s.push_str(", ");
            }
            s.push('"');
            s.push_str(name);
            s.push_str("\": ");
            match *place {
                Ok(k) => s.push_str(&serde_json::Value::from(texts.get(k).copied().unwrap_or("")).to_string()),
                Err(k) => match row.get(k).copied().flatten().filter(|v| v.is_finite()) {
                    Some(v) => format_number(v, s),
                    None => s.push_str("null"),
                },
            }
        }
        s.push_str(if last { "}\n" } else { "},\n" });
    })?;
    w.write_all(b"]\n")
}
