//! The car report's text files: `summary.json` (every quantity at full precision, the baseline's
//! and the delta), `summary.md` (for a job summary) and `targets.xml` (the car's targets and each
//! corner's, JUnit).

use super::{value_rows, CarAnalysis, TABLE_AXLES};
use crate::format::{fixed, unit_cell};
use crate::report::junit::escape;
use crate::report::markdown::escape as md;
use crate::report::{Report, VERSION};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Text for inside a Markdown code span (which shows backslashes as they are): no backticks.
fn code(s: &str) -> String {
    s.replace('`', "'").replace(['\n', '\r'], " ")
}

fn num(v: Option<f64>) -> Value {
    v.filter(|v| v.is_finite()).map_or(Value::Null, Value::from)
}

fn ident(a: &CarAnalysis) -> Value {
    json!({
        "name": a.car.name,
        "file": a.car.file,
        "sha256": a.sha256,
        "front": a.car.front.path.display().to_string(),
        "rear": a.car.rear.path.display().to_string(),
    })
}

/// `summary.json`: the car, its rows as `wishbone car` writes them (with the baseline's value and
/// value − baseline on each static row, with `--baseline`), its targets and each axle's report.
pub fn summary_json(main: &CarAnalysis, baseline: Option<&CarAnalysis>, (front, rear): (&Report, &Report)) -> String {
    let rows: Vec<Value> = main
        .rows
        .iter()
        .map(|r| {
            let mut o = json!({
                "quantity": r.quantity.name(),
                "axle": r.axle,
                "lateral_g": num(r.lateral_g),
                "value": num(r.value),
                "unit": r.quantity.unit(),
            });
            if let (Some(b), None) = (baseline, r.lateral_g) {
                let bv = b.value(r.quantity, r.axle);
                o["baseline"] = num(bv);
                o["delta"] = num(r.value.zip(bv).map(|(v, b)| v - b));
            }
            o
        })
        .collect();
    let targets: Vec<Value> = main
        .targets
        .iter()
        .map(|t| {
            json!({
                "quantity": t.target.quantity.name(),
                "axle": t.axle,
                "min": num(Some(t.target.min)),
                "max": num(Some(t.target.max)),
                "value": num(t.value),
                "pass": t.met(),
            })
        })
        .collect();
    let axle = |name: &str, r: &Report| {
        json!({
            "design": r.main.identity.name,
            "file": r.main.identity.file,
            "report": format!("{name}/index.html"),
            "summary": format!("{name}/summary.json"),
            "targets": r.main.targets.len(),
            "targets_met": r.main.targets_met(),
        })
    };
    let doc = json!({
        "wishbone": VERSION,
        "report": "car",
        "car": ident(main),
        "baseline": baseline.map_or(Value::Null, ident),
        "quantities": rows,
        "targets": targets,
        "axles": { "front": axle("front", front), "rear": axle("rear", rear) },
    });
    let mut s = serde_json::to_string_pretty(&doc).expect("JSON of plain values");
    s.push('\n');
    s
}

/// `summary.md`: the verdict, the car's targets, its quantities (with the baseline and the deltas)
/// and a line per axle linking its own summary.
pub fn summary_md(
    main: &CarAnalysis,
    baseline: Option<&CarAnalysis>,
    (front, rear): (&Report, &Report),
    link_base: Option<&str>,
) -> String {
    let mut s = String::new();
    let (met, total) = (main.targets_met(), main.targets.len());
    let _ = writeln!(s, "## {} — wishbone car report\n", md(&main.car.name));
    let _ = writeln!(s, "`{}` · sha256 `{}`", code(&main.car.file), &main.sha256);
    if let Some(b) = baseline {
        let _ = writeln!(s, "\nBaseline: {} (`{}`)", md(&b.car.name), code(&b.car.file));
    }
    let verdict = if total == 0 { "no car targets".to_string() } else { format!("{met} of {total} car targets met") };
    let mark = if main.targets.iter().all(|t| t.met()) { "✅" } else { "❌" };
    let _ = writeln!(s, "\n**{mark} {verdict}**\n");
    if total > 0 {
        s.push_str("| | Target | Axle | Value | Required |\n|---|---|---|---:|---|\n");
        for t in &main.targets {
            let unit = t.target.quantity.unit();
            let _ = writeln!(
                s,
                "| {} | `{}` | {} | {} | {} |",
                if t.met() { "PASS" } else { "FAIL" },
                t.target.quantity.name(),
                t.axle,
                t.value.map_or("undefined".into(), |v| format!("{} {unit}", fixed(v, unit)).trim_end().to_string()),
                md(&crate::format::bounds(t.target.min, t.target.max, unit, t.value))
            );
        }
        s.push('\n');
    }
    s.push_str("| Quantity | Unit |");
    for a in TABLE_AXLES {
        let _ = write!(s, " {a} |");
        if baseline.is_some() {
            let _ = write!(s, " {a} baseline | {a} Δ |");
        }
    }
    s.push_str("\n|---|---|");
    for _ in TABLE_AXLES {
        s.push_str(if baseline.is_some() { "---:|---:|---:|" } else { "---:|" });
    }
    s.push('\n');
    for row in value_rows(main, baseline) {
        let unit = row.quantity.unit();
        let f = |v: Option<f64>| v.map_or(String::new(), |v| fixed(v, unit));
        let _ = write!(s, "| `{}` | {} |", row.quantity.name(), unit_cell(unit));
        for k in 0..TABLE_AXLES.len() {
            let _ = write!(s, " {} |", f(row.values[k]));
            if let Some(b) = row.baseline {
                let _ = write!(s, " {} | {} |", f(b[k]), f(row.delta(k)));
            }
        }
        s.push('\n');
    }
    s.push_str("\n### Axles\n\n");
    for (axle, r) in [("front", front), ("rear", rear)] {
        let (m, t) = (r.main.targets_met(), r.main.targets.len());
        let link = match link_base {
            Some(b) => format!("[{axle}/summary.md]({}/{axle}/summary.md)", b.trim_end_matches('/')),
            None => format!("`{axle}/summary.md`"),
        };
        let _ =
            writeln!(s, "- **{axle}**: {} (`{}`), {m} of {t} targets met; {link}", md(&r.main.identity.name), code(&r.main.identity.file));
    }
    let _ = writeln!(s, "\n<sub>wishbone {VERSION}</sub>");
    s
}

/// The `<testsuite>` elements of a [`crate::report::junit::to_xml`] document.
fn suites(xml: &str) -> &str {
    let start = xml.find("  <testsuite ").unwrap_or(xml.len());
    let end = xml.rfind("</testsuites>").unwrap_or(xml.len()).max(start);
    &xml[start..end]
}

/// `targets.xml`: the car's targets as one suite, then each corner's suite as its own report
/// writes it; one `testsuites` root counting them all.
pub fn targets_xml(main: &CarAnalysis, (front, rear): (&Report, &Report)) -> String {
    let corner_xml = |r: &Report| {
        let id = &r.main.identity;
        crate::report::junit::to_xml(&crate::report::junit::Suite { name: &id.name, file: &id.file, sha256: &id.sha256 }, &r.main.targets)
    };
    let (fx, rx) = (corner_xml(front), corner_xml(rear));
    let failures = |r: &Report| r.main.targets.iter().filter(|t| !t.pass).count();
    let car_fail = main.targets.iter().filter(|t| !t.met()).count();
    let tests = main.targets.len() + front.main.targets.len() + rear.main.targets.len();
    let all_fail = car_fail + failures(front) + failures(rear);
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(x, "<testsuites name=\"wishbone targets\" tests=\"{tests}\" failures=\"{all_fail}\" errors=\"0\" skipped=\"0\">");
    let n = main.targets.len();
    let _ = writeln!(
        x,
        "  <testsuite name=\"{}\" tests=\"{n}\" failures=\"{car_fail}\" errors=\"0\" skipped=\"0\">",
        escape(&format!("{} car targets", main.car.name))
    );
    x.push_str("    <properties>\n");
    for (k, v) in
        [("car", main.car.name.as_str()), ("file", main.car.file.as_str()), ("sha256", main.sha256.as_str()), ("wishbone_version", VERSION)]
    {
        let _ = writeln!(x, "      <property name=\"{k}\" value=\"{}\"/>", escape(v));
    }
    x.push_str("    </properties>\n");
    for t in &main.targets {
        let line = t.line();
        let _ = writeln!(
            x,
            "    <testcase name=\"{}\" classname=\"wishbone.car.{}\">",
            escape(&format!("{} ({})", t.target.quantity.name(), t.axle)),
            t.axle
        );
        if !t.met() {
            let _ = writeln!(x, "      <failure message=\"{0}\" type=\"target\">{0}</failure>", escape(&line));
        }
        let _ = writeln!(x, "      <system-out>{}</system-out>", escape(&line));
        x.push_str("    </testcase>\n");
    }
    x.push_str("  </testsuite>\n");
    x.push_str(suites(&fx));
    x.push_str(suites(&rx));
    x.push_str("</testsuites>\n");
    x
}
