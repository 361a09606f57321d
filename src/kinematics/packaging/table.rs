//! The table of `wishbone clearance` (docs/packaging.md): one row per clearance,
//! `quantity, value_mm, parts, travel_mm, rack_mm`, CSV or JSON at full precision.

use super::{Worst, WorstPair};
use crate::format::{csv_field, format_number};
use std::io::{self, Write};

/// The columns, in order.
pub const COLUMNS: [&str; 5] = ["quantity", "value_mm", "parts", "travel_mm", "rack_mm"];

fn rows(w: &WorstPair) -> [(&'static str, &Worst); 2] {
    [("wheel_clearance_mm", &w.wheel), ("link_clearance_mm", &w.link)]
}

fn number(v: f64) -> String {
    let mut s = String::new();
    format_number(v, &mut s);
    s
}

/// CSV: a header line, then the wheel's row and the links'.
pub fn write_csv(w: &WorstPair, out: &mut dyn Write) -> io::Result<()> {
    let mut s = COLUMNS.join(",");
    s.push('\n');
    for (q, r) in rows(w) {
        s.push_str(q);
        s.push(',');
        s.push_str(&number(r.value_mm));
        s.push(',');
        csv_field(&r.parts, &mut s);
        s.push(',');
        s.push_str(&number(r.travel));
        s.push(',');
        s.push_str(&number(r.rack));
        s.push('\n');
    }
    out.write_all(s.as_bytes())
}

/// JSON: an array of two objects, keys in column order.
pub fn write_json(w: &WorstPair, out: &mut dyn Write) -> io::Result<()> {
    let mut s = String::from("[\n");
    for (i, (q, r)) in rows(w).into_iter().enumerate() {
        s.push_str(&format!(
            "  {{\"quantity\": {}, \"value_mm\": {}, \"parts\": {}, \"travel_mm\": {}, \"rack_mm\": {}}}{}\n",
            serde_json::Value::from(q),
            number(r.value_mm),
            serde_json::Value::from(r.parts.as_str()),
            number(r.travel),
            number(r.rack),
            if i == 0 { "," } else { "" }
        ));
    }
    s.push_str("]\n");
    out.write_all(s.as_bytes())
}
