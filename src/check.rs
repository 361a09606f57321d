//! `wishbone check` (docs/commands.md): the design's reach, its design-position table and its targets, as
//! the text the command prints and the JUnit XML of `--junit`. The command line only loads the
//! design, writes what this returns and sets the exit status.

use crate::columns;
use crate::design::Design;
use crate::format::{display, fixed, span};
use crate::kinematics::{Corner, PoseError};
use crate::math::Real;
use crate::report::junit;
use crate::sweep::{evaluate_targets, TargetResult};
use std::fmt::Write as _;

/// What `check` found.
#[derive(Debug, Clone)]
pub struct Check {
    /// The report for people, as printed.
    pub text: String,
    /// Every target's outcome, in file order.
    pub results: Vec<TargetResult>,
    /// The JUnit XML of the targets (one test case each).
    pub junit: String,
}

impl Check {
    /// How many targets failed (the command exits 1 when any did).
    pub fn failed(&self) -> usize {
        self.results.iter().filter(|r| !r.pass).count()
    }
}

/// Checks a loaded design: its design position and its targets.
pub fn check(design: &Design, corner: &Corner) -> Result<Check, PoseError> {
    let m = corner.metrics_at(0.0, 0.0)?;
    let mut out = String::new();
    let _ = writeln!(out, "{} — {} ({} axle)", design.name, design.file, design.axle.as_str());
    let sha256 = design.content_hash();
    let _ = writeln!(out, "sha256 {sha256}");
    let slice = corner.at_rack(0.0)?;
    let (tmin, tmax) = slice.travel_range();
    let _ = write!(out, "reachable travel at rack 0: {} … {} mm", display(tmin), display(tmax));
    if let Some((rmin, rmax)) = corner.rack_range_at(corner.design_pose().lambda).filter(|_| design.rack.is_some()) {
        let _ = write!(out, "; reachable rack at design: {} … {} mm", display(rmin), display(rmax));
    }
    let _ = writeln!(out, "\n\nDesign position");
    for c in columns::for_features(design.axle, design.features()) {
        // A quantity undefined at this pose (e.g. a derivative at a turning point) says so.
        // At the unit's digits, as the report and the JUnit messages show it (CSV and JSON keep
        // every digit); a value past any design's size in powers of ten, not hundreds of digits.
        let text = |v: Real| if v.abs() < 1e12 { fixed(v, c.unit) } else { display(v) };
        let v = c.value(&m).map_or_else(|| "undefined".to_string(), text);
        let _ = writeln!(out, "  {:<30} {:>14} {:<7} {}", c.name, v, c.unit, c.label);
    }
    let results = evaluate_targets(design, corner)?;
    let junit = junit::to_xml(&junit::Suite { name: &design.name, file: &design.file, sha256: &sha256 }, &results);
    let failed = results.iter().filter(|r| !r.pass).count();
    if results.is_empty() {
        let _ = writeln!(out, "\nNo targets.");
    } else {
        let _ = writeln!(out, "\nTargets: {} of {} met", results.len() - failed, results.len());
        let mut sorted: Vec<_> = results.iter().collect();
        sorted.sort_by_key(|r| r.pass);
        for r in sorted {
            let t = &r.target;
            let _ = write!(
                out,
                "  {}  {:<28} {:>22}  in [{}, {}] over {}",
                if r.pass { "PASS" } else { "FAIL" },
                t.quantity,
                span(r.min, r.max, display),
                display(t.min),
                display(t.max),
                t.scope.as_str()
            );
            match r.first_out_at_travel {
                Some(at) => {
                    let _ = writeln!(out, "; {} {} mm", junit::first_out_words(t), display(at));
                }
                None => {
                    let _ = writeln!(out);
                }
            }
        }
    }
    if !design.loads.is_empty() {
        write_loads(&mut out, design, corner)?;
    }
    Ok(Check { text: out, results, junit })
}

/// The load cases (docs/loads.md) in brief: each member's force, the spring, the rack, and the largest
/// member and chassis-point forces; `wishbone loads` gives every row.
fn write_loads(out: &mut String, design: &Design, corner: &Corner) -> Result<(), PoseError> {
    use crate::kinematics::statics::{self, ItemKind, StaticsError};
    let n = |v: Real| fixed(v, "N");
    let _ = writeln!(out, "\nLoads (N; members and legs tension +, spring compression +; every row: wishbone loads)");
    for case in &design.loads {
        let l = match statics::solve(design, corner, case) {
            Ok(l) => l,
            Err(StaticsError::Pose(e)) => return Err(e),
            Err(e) => {
                let _ = writeln!(out, "  {}: {e}", case.name);
                continue;
            }
        };
        let f = case.force;
        let _ = writeln!(
            out,
            "  {} at travel {} mm, rack {} mm: force [{}, {}, {}] N",
            case.name,
            display(case.travel),
            display(case.rack),
            display(f.x),
            display(f.y),
            display(f.z)
        );
        let scalars: Vec<String> = l
            .items
            .iter()
            .filter(|i| matches!(i.kind, ItemKind::Member | ItemKind::Spring | ItemKind::Rack))
            .filter_map(|i| Some(format!("{} {}", i.name, n(i.axial?))))
            .collect();
        let _ = writeln!(out, "    {}", scalars.join(", "));
        if let (Some((m, mf)), Some((p, pf))) = (l.largest_member(), l.largest_pickup()) {
            let _ = writeln!(out, "    largest member force: {m} {}; largest chassis-point force: {p} {}", n(mf), n(pf));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_has_every_column_at_design_and_every_target() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let c = check(&design, &corner).unwrap();
        let m = corner.metrics_at(0.0, 0.0).unwrap();
        for col in columns::for_features(design.axle, design.features()) {
            let v = col.value(&m).map_or_else(|| "undefined".to_string(), |v| fixed(v, col.unit));
            assert!(c.text.lines().any(|l| l.split_whitespace().take(2).eq([col.name, v.as_str()])), "{} {v}\n{}", col.name, c.text);
        }
        // Every target once in the text and in the XML; the failures counted as the text shows them.
        assert_eq!(c.results.len(), design.targets.len());
        for t in &design.targets {
            assert_eq!(c.text.lines().filter(|l| l.split_whitespace().nth(1) == Some(t.quantity)).count(), 1, "{}", t.quantity);
        }
        assert_eq!(c.junit.matches("<testcase ").count(), design.targets.len());
        assert_eq!(c.text.lines().filter(|l| l.trim_start().starts_with("FAIL ")).count(), c.failed());
        assert!(c.text.contains(&format!("Targets: {} of {} met", c.results.len() - c.failed(), c.results.len())));
    }
}
