//! `summary.md`: the report as GitHub-flavoured Markdown, for a CI job summary
//! (`cat summary.md >> "$GITHUB_STEP_SUMMARY"`) or a pull-request comment.
//!
//! A title; the design's file, hash and axle; the targets table (failures first, a ✅ or ❌ mark
//! on each, with the worst value and its pose); the key metrics at full droop, design and full bump and
//! at the rack's ends (at design with the baseline and the deltas under `--baseline`); and
//! relative links to the one-page sheet, the HTML page and the other files of the folder. Text from
//! the design files (names, paths) is escaped so it cannot break the tables or add markup. The same
//! inputs give the same bytes.

use super::{display, fixed, junit, Analysis, KEY_METRICS, VERSION};
use std::fmt::Write as _;

/// Inline text from a design file, with Markdown's punctuation escaped (`|` too, for tables) and
/// line breaks turned into spaces.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' | '`' | '*' | '_' | '{' | '}' | '[' | ']' | '(' | ')' | '#' | '+' | '-' | '.' | '!' | '|' | '<' | '>' | '~' | '&' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' | '\t' => out.push(' '),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out
}

/// Which of the folder's files the links name (those that exist in it).
#[derive(Debug, Clone, Copy)]
pub struct Links {
    /// `corner.glb` is in the folder.
    pub glb: bool,
}

/// The Markdown summary of `main` (compared with `base`).
pub fn render(main: &Analysis, base: Option<&Analysis>, links: Links) -> String {
    let mut m = String::new();
    let id = &main.identity;
    let _ = writeln!(m, "# wishbone report: {}\n", escape(&id.name));
    let _ = writeln!(m, "Design `{}` ({} axle), SHA-256 `{}`, wishbone {VERSION}.", id.file.replace('`', "'"), id.axle.as_str(), id.sha256);
    if let Some(b) = base {
        let _ = writeln!(m, "Compared with the baseline {} (`{}`).", escape(&b.identity.name), b.identity.file.replace('`', "'"));
    }
    m.push('\n');

    let (met, total) = (main.targets_met(), main.targets.len());
    m.push_str("## Targets\n\n");
    if total == 0 {
        m.push_str("The design has no targets.\n\n");
    } else {
        let mark = if met == total { "✅" } else { "❌" };
        let _ = writeln!(m, "{mark} **{met} of {total} targets met**\n");
        m.push_str("| | Quantity | Over | Found | Required | Worst |\n| --- | --- | --- | --- | --- | --- |\n");
        for r in main.targets_failures_first() {
            let _ = writeln!(
                m,
                "| {} | `{}` | {} | {} | {} | {} |",
                if r.pass { "✅ pass" } else { "❌ fail" },
                r.target.quantity,
                r.target.scope.text(),
                escape(&junit::found_text(r)),
                escape(&junit::required_text(r)),
                escape(&junit::worst_text(r).map_or_else(|| "—".to_string(), |w| w.trim_start_matches("worst ").to_string())),
            );
        }
        m.push('\n');
    }

    let pose = |v: f64| if v > 0.0 { format!("+{} mm", display(v)) } else { format!("{} mm", display(v)) };
    let (droop, bump) = main.travel_span;
    let rack = main.rack_span;
    match base {
        None => {
            m.push_str("## Key metrics\n\n");
            let _ = write!(m, "| Quantity | Full droop {} | Design | Full bump {} |", pose(droop), pose(bump));
            if let Some((r0, r1)) = rack {
                let _ = write!(m, " Rack {} | Rack {} |", pose(r0), pose(r1));
            }
            m.push_str(" Unit |\n| --- | ---: | ---: | ---: |");
            if rack.is_some() {
                m.push_str(" ---: | ---: |");
            }
            m.push_str(" --- |\n");
        }
        Some(_) => {
            m.push_str("## Key metrics at design\n\n");
            m.push_str("| Quantity | Design | Baseline | Δ | Unit |\n| --- | ---: | ---: | ---: | --- |\n");
        }
    }
    for q in KEY_METRICS.iter().filter_map(|&k| main.quantity(k)) {
        let unit = q.column.unit;
        let text = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| fixed(v, unit));
        let label = format!("{} (`{}`)", escape(q.column.label), q.column.name);
        match base {
            None => {
                let _ = write!(m, "| {label} | {} | {} | {} |", text(q.droop), text(q.design), text(q.bump));
                if rack.is_some() {
                    let _ = write!(m, " {} | {} |", text(q.rack_min), text(q.rack_max));
                }
                let _ = writeln!(m, " {} |", escape(unit));
            }
            Some(b) => {
                let bv = b.quantity(q.column.id).and_then(|bq| bq.design);
                let delta = match (q.design, bv) {
                    (Some(a), Some(b)) => {
                        let d = fixed(a - b, unit);
                        if d.starts_with('-') || d == fixed(0.0, unit) {
                            d
                        } else {
                            format!("+{d}")
                        }
                    }
                    _ => "—".to_string(),
                };
                let _ = writeln!(m, "| {label} | {} | {} | {delta} | {} |", text(q.design), text(bv), escape(unit));
            }
        }
    }
    m.push('\n');

    m.push_str("## Files\n\n");
    m.push_str("- [The report page](index.html) (self-contained HTML)\n");
    m.push_str("- [The one-page sheet](report.png) (A4 PNG)\n");
    m.push_str("- [The numbers](summary.json) (JSON) and [the travel sweep](sweep.csv) (CSV)\n");
    m.push_str("- [The targets](targets.xml) (JUnit XML)\n");
    if links.glb {
        m.push_str("- [The linkage in 3D](corner.glb) (glTF 2.0, with the bump and steer motions)\n");
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_keeps_tables_whole() {
        assert_eq!(escape("a|b *c* [x](y)\nz"), "a\\|b \\*c\\* \\[x\\]\\(y\\) z");
    }
}
