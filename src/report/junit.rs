//! `targets.xml`: the design's targets as JUnit XML, for the test reporters CI systems already have
//! (GitLab's `artifacts:reports:junit`, Jenkins' `junit`, GitHub test-report actions).
//!
//! One `testsuite` (the design) in a `testsuites` root; one `testcase` per target, in file order:
//! `name` is `QUANTITY over SCOPE` (`camber_deg over travel`), `classname` is
//! `wishbone.FILE-STEM.SCOPE`; `system-out` gives the value (design) or the range (travel, rack) found,
//! the required range and the worst value with its pose (or load case); a failing target has a `failure` element whose `message` says the same and
//! what is outside. The suite's `properties` name the file and its SHA-256. No times, no host names:
//! the same inputs give the same bytes.
//!
//! Written by `wishbone report` (in the folder) and `wishbone check --junit FILE`.

use super::{fixed, VERSION};
use crate::columns::Col;
use crate::design::{Measure, Target};
use crate::sweep::TargetResult;
use std::fmt::Write as _;

/// What the suite is about: the design's name, its file (as given) and the SHA-256 of its bytes.
#[derive(Debug, Clone, Copy)]
pub struct Suite<'a> {
    pub name: &'a str,
    pub file: &'a str,
    pub sha256: &'a str,
}

/// Text safe inside an XML attribute or element: the five predefined entities escaped, and the
/// characters XML 1.0 does not allow (control characters other than tab, newline and return) left out.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// The test case's name: `QUANTITY over SCOPE`.
pub fn case_name(r: &TargetResult) -> String {
    format!("{} over {}", r.target.quantity, r.target.scope.as_str())
}

/// What was found over the target's scope: the design value, or `min … max` over a sweep, at the
/// report's digits ([`super::found_text`]); `no value` where the quantity has none over the scope.
pub fn found_text(r: &TargetResult) -> String {
    super::found_text(r)
}

/// The required range, `min … max unit`, at the report's digits ([`super::range_text`]).
pub fn required_text(r: &TargetResult) -> String {
    super::range_text(r)
}

/// What the travel nearest design at which a target is outside its range means, before the number.
pub fn first_out_words(t: &Target) -> &'static str {
    if t.measure == Measure::Column(Col::DamperLength) {
        "the damper runs out of stroke at travel"
    } else {
        "first outside at travel"
    }
}

/// The worst value and where it lies: `worst -0.024 deg at travel -30.00 mm, rack 0.00 mm`.
pub fn worst_text(r: &TargetResult) -> Option<String> {
    let unit = r.target.measure.unit();
    r.min.is_finite().then(|| format!("worst {} {unit} {}", fixed(r.worst(), unit), super::worst_at_text(r)).trim_end().to_string())
}

/// One line on a failing target: what is outside, by how much and where.
pub fn failure_text(r: &TargetResult) -> String {
    let t = &r.target;
    let unit = t.measure.unit();
    let mut s = format!("{}: found {}, required {}", case_name(r), found_text(r), required_text(r));
    if r.min.is_finite() && r.max.is_finite() {
        if r.min < t.min {
            let _ = write!(s, "; {} {unit} below the minimum", fixed(t.min - r.min, unit));
        }
        if r.max > t.max {
            let _ = write!(s, "; {} {unit} above the maximum", fixed(r.max - t.max, unit));
        }
    }
    if let Some(w) = worst_text(r) {
        let _ = write!(s, "; {w}");
    }
    if let Some(at) = r.first_out_at_travel {
        let _ = write!(s, "; {} {} mm", first_out_words(t), fixed(at, "mm"));
    }
    s
}

/// The file stem of `file` (`designs/fsae-front.yaml` → `fsae-front`), for class names.
fn stem(file: &str) -> &str {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.rsplit_once('.').map_or(base, |(s, _)| if s.is_empty() { base } else { s })
}

/// The JUnit XML document for `targets` (file order).
pub fn to_xml(suite: &Suite, targets: &[TargetResult]) -> String {
    let failures = targets.iter().filter(|t| !t.pass).count();
    let tests = targets.len();
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(x, "<testsuites name=\"wishbone targets\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">");
    let _ = writeln!(
        x,
        "  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">",
        escape(&format!("{} targets", suite.name))
    );
    x.push_str("    <properties>\n");
    for (k, v) in [("design", suite.name), ("file", suite.file), ("sha256", suite.sha256), ("wishbone_version", VERSION)] {
        let _ = writeln!(x, "      <property name=\"{k}\" value=\"{}\"/>", escape(v));
    }
    x.push_str("    </properties>\n");
    let class = escape(&format!("wishbone.{}", stem(suite.file)));
    for r in targets {
        let _ = writeln!(x, "    <testcase name=\"{}\" classname=\"{class}.{}\">", escape(&case_name(r)), r.target.scope.as_str());
        if !r.pass {
            let msg = escape(&failure_text(r));
            let _ = writeln!(x, "      <failure message=\"{msg}\" type=\"target\">{msg}</failure>");
        }
        let _ = writeln!(
            x,
            "      <system-out>{}</system-out>",
            escape(&{
                let mut out = format!("{}: found {}; required {}", if r.pass { "PASS" } else { "FAIL" }, found_text(r), required_text(r));
                if let Some(w) = worst_text(r) {
                    let _ = write!(out, "; {w}");
                }
                out
            })
        );
        x.push_str("    </testcase>\n");
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_and_drops_what_xml_forbids() {
        assert_eq!(escape("a<b>&\"c'\u{1}"), "a&lt;b&gt;&amp;&quot;c&apos;");
        assert_eq!(stem("designs/fsae-front.yaml"), "fsae-front");
        assert_eq!(stem("d"), "d");
        assert_eq!(stem(".hidden"), ".hidden");
    }
}
