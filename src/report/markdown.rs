//! `summary.md`: the report as GitHub-flavoured Markdown, for a CI job summary
//! (`cat summary.md >> "$GITHUB_STEP_SUMMARY"`) or a pull-request comment.
//!
//! A title; the design's file, hash and axle; the targets table (failures first, a ✅ or ❌ mark
//! on each, with the worst value and its pose); the key metrics at full droop, design and full bump and
//! at the rack's ends (at design with the baseline and the deltas under `--baseline`); the spring
//! (motion ratio, wheel rate, ride frequency) where the design has an actuation and the axle in
//! roll (roll camber, roll-centre height and migration); and the folder's files by name. A job
//! summary cannot follow a link relative to the folder (it is an artifact, not a web page), so the
//! files are named, not linked, unless `wishbone report --link-base URL` says where the folder is
//! published: then each is a link to `URL/FILE`. Text from the design files (names, paths) is
//! escaped so it cannot break the tables or add markup. The same inputs give the same bytes.

use super::roll::RollSummary;
use super::{display, fixed, junit, Analysis, KEY_METRICS, VERSION};
use crate::columns::Col;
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

/// Which of the folder's files the summary names, and where the folder is published.
#[derive(Debug, Clone, Copy)]
pub struct Links<'a> {
    /// `corner.glb` is in the folder.
    pub glb: bool,
    /// `--link-base`, checked by [`link_base`]: the files are links to `BASE/FILE`; without it
    /// they are named only.
    pub base: Option<&'a str>,
}

/// `--link-base URL`, checked: an absolute `http://` or `https://` URL with a host, no query and no
/// fragment (a file name is appended to it), of URL characters that need no escaping in a Markdown
/// link (no spaces, quotes, brackets or parentheses; percent-escapes are kept). Returns it without
/// its trailing `/`.
pub fn link_base(s: &str) -> Result<String, String> {
    let rest = s.strip_prefix("https://").or_else(|| s.strip_prefix("http://"));
    let Some(rest) = rest else { return Err("the link base must be an absolute http:// or https:// URL".into()) };
    if rest.is_empty() || rest.starts_with('/') {
        return Err("the link base has no host".into());
    }
    if let Some((i, c)) = s.char_indices().find(|&(_, c)| !(c.is_ascii_alphanumeric() || "-._~:/%@!$&*+,;=".contains(c))) {
        let what = match c {
            '?' => "a query".to_string(),
            '#' => "a fragment".to_string(),
            c => format!("{c:?}"),
        };
        return Err(format!("the link base holds {what} at character {}: a file name is appended to it as `BASE/FILE`", i + 1));
    }
    Ok(s.trim_end_matches('/').to_string())
}

/// The Markdown summary of `main` (compared with `base`), with the axle-in-roll coefficients of
/// each (`roll`).
pub fn render(main: &Analysis, base: Option<&Analysis>, roll: (&RollSummary, Option<&RollSummary>), links: Links) -> String {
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

    spring_and_roll(&mut m, main, base, roll);
    steering(&mut m, main, base);
    if let Some(c) = &main.packaging {
        m.push_str("## Packaging\n\n| Clearance | Worst | Parts | Where |\n| --- | ---: | --- | --- |\n");
        for w in super::packaging::WHICH {
            let worst = c.worst(w);
            let _ = writeln!(
                m,
                "| {} (`{}`) | {} mm | `{}` | {} |",
                w.label(),
                w.column(),
                fixed(worst.value_mm, "mm"),
                worst.parts,
                super::packaging::pose_text(worst)
            );
        }
        m.push('\n');
    }

    m.push_str("## Files\n\n");
    m.push_str(if links.base.is_some() {
        "The report folder, published with this run:\n\n"
    } else {
        "In the report folder (this run's artifact):\n\n"
    });
    let mut files = vec![
        ("index.html", "the report page (self-contained HTML)"),
        ("report.png", "the one-page sheet (A4 PNG)"),
        ("report.pdf", "the handout for print (vector PDF)"),
        ("summary.json", "every number at full precision (JSON)"),
        ("sweep.csv", "the travel sweep at rack 0 (CSV)"),
        ("targets.xml", "the targets (JUnit XML)"),
    ];
    if links.glb {
        files.push(("corner.glb", "the linkage in 3D (glTF 2.0, with the bump and steer motions)"));
    }
    for (file, what) in files {
        match links.base {
            Some(b) => {
                let _ = writeln!(m, "- [`{file}`]({b}/{file}): {what}");
            }
            None => {
                let _ = writeln!(m, "- `{file}`: {what}");
            }
        }
    }
    m
}

/// The spring at design (with an actuation) and the axle in roll: a table of each, the baseline's
/// values beside under `--baseline`. Digits as everywhere ([`fixed`] of the unit).
fn spring_and_roll(m: &mut String, main: &Analysis, base: Option<&Analysis>, roll: (&RollSummary, Option<&RollSummary>)) {
    let head = |m: &mut String, title: &str| {
        let _ = writeln!(m, "## {title}\n");
        if base.is_some() {
            m.push_str("| Quantity | Design | Baseline | Unit |\n| --- | ---: | ---: | --- |\n");
        } else {
            m.push_str("| Quantity | Design | Unit |\n| --- | ---: | --- |\n");
        }
    };
    let row = |m: &mut String, label: &str, unit: &str, v: Option<f64>, b: Option<Option<f64>>| {
        let text = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| fixed(v, unit));
        let _ = write!(m, "| {label} | {} |", text(v));
        if let Some(b) = b {
            let _ = write!(m, " {} |", text(b));
        }
        let _ = writeln!(m, " {} |", escape(crate::format::unit_cell(unit)));
    };
    if let Some(s) = &main.spring {
        let bs = base.map(|b| b.spring.as_ref());
        head(m, "Spring at design");
        row(m, "Motion ratio (damper / wheel)", "", Some(s.motion_ratio[1]), bs.map(|b| b.map(|b| b.motion_ratio[1])));
        row(m, "Wheel rate", "N/mm", s.wheel_rate, bs.map(|b| b.and_then(|b| b.wheel_rate)));
        row(m, "Ride frequency", "Hz", s.ride_frequency, bs.map(|b| b.and_then(|b| b.ride_frequency)));
        m.push('\n');
    }
    head(m, "Axle in roll");
    let at_design = |a: &Analysis| a.quantity(Col::RollCenterZ).and_then(|q| q.design);
    let (r, br) = roll;
    let bv = |f: &dyn Fn(&RollSummary) -> Option<f64>| base.map(|_| br.and_then(f));
    row(m, "Roll-centre height at design (kinematic)", "mm", at_design(main), base.map(at_design));
    for (i, (label, unit, v, _)) in r.rows().into_iter().enumerate() {
        row(m, label, unit, v, bv(&|b: &RollSummary| b.rows()[i].2));
    }
    m.push('\n');
}

/// The page's steering table (full lock, Ackermann, the turning circle), where the design has it.
fn steering(m: &mut String, main: &Analysis, base: Option<&Analysis>) {
    let Some(s) = main.steering else { return };
    let _ = writeln!(m, "## Steering at full lock\n");
    let brows = base.map(|b| b.steering.map(|b| b.rows()));
    if brows.is_some() {
        m.push_str("| Quantity | Design | Baseline | Unit |\n| --- | ---: | ---: | --- |\n");
    } else {
        m.push_str("| Quantity | Design | Unit |\n| --- | ---: | --- |\n");
    }
    let text = |v: Option<f64>, unit: &str| v.map_or_else(|| "—".to_string(), |v| fixed(v, unit));
    for (i, (label, unit, v, _)) in s.rows().into_iter().enumerate() {
        let _ = write!(m, "| {label} | {} |", text(v, unit));
        if let Some(b) = &brows {
            let _ = write!(m, " {} |", b.as_ref().map_or_else(|| "—".to_string(), |rows| text(rows[i].2, unit)));
        }
        let _ = writeln!(m, " {} |", escape(unit));
    }
    m.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_base_is_an_absolute_url_that_takes_a_file_name() {
        assert_eq!(link_base("https://example.org/run/42/").unwrap(), "https://example.org/run/42");
        assert_eq!(link_base("http://h:8080/a%20b").unwrap(), "http://h:8080/a%20b");
        for bad in [
            "",
            "report",
            "./report",
            "ftp://h/x",
            "https://",
            "https:///x",
            "https://h/a b",
            "https://h/x?y=1",
            "https://h/#x",
            "https://h/(x)",
            "javascript:alert(1)",
        ] {
            assert!(link_base(bad).is_err(), "{bad:?} was taken");
        }
    }

    #[test]
    fn escape_keeps_tables_whole() {
        assert_eq!(escape("a|b *c* [x](y)\nz"), "a\\|b \\*c\\* \\[x\\]\\(y\\) z");
    }
}
