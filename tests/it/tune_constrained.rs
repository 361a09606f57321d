//! docs/sensitivity.md `wishbone tune` keeps what was met (issue 27, item 6): a target met by the input is met by
//! the tuned file, at every pose it is checked at, however hard `--minimize` pulls; a target that
//! cannot be met without losing one is reported (exit 1), never traded for it. The two reported
//! cases (road-front with every coordinate free at `--limit 50`, which ended with a scrub radius of
//! 60.03 in [−10, 60]; fsae-rear `--free upper_ball.z --minimize roll_center_z_mm`, which took the
//! toe below 0 in [0, 0.4]) are checked by `check`'s own evaluation and by the independent Newton
//! solver.

use crate::reference;
use crate::support::{load, root, stderr, stdout, to_ref, wishbone};
use std::path::Path;
use wishbone::design::Design;
use wishbone::kinematics::sensitivity;
use wishbone::sweep::{evaluate_targets, TargetResult};

fn tune(design: &str, args: &[&str], out: &Path) -> std::process::Output {
    let mut a = vec!["tune", design];
    a.extend_from_slice(args);
    a.extend_from_slice(&["-o", out.to_str().unwrap()]);
    wishbone(&a)
}

/// Every target of a design file as `check` evaluates it.
fn targets_of(path: &Path) -> Vec<TargetResult> {
    let (d, c) = load(path);
    evaluate_targets(&d, &c).unwrap()
}

/// Every target the input meets, the output meets (by `check`'s evaluation and by `wishbone check`
/// when the input meets them all).
fn kept(input: &Path, output: &Path, o: &std::process::Output) {
    let (before, after) = (targets_of(input), targets_of(output));
    assert_eq!(before.len(), after.len());
    for (b, a) in before.iter().zip(&after) {
        assert!(
            !b.pass || a.pass,
            "{} was met ({} … {}) and now fails ({} … {}) in [{}, {}]\n{}{}",
            b.target.quantity,
            b.min,
            b.max,
            a.min,
            a.max,
            a.target.min,
            a.target.max,
            stdout(o),
            stderr(o)
        );
    }
    if before.iter().all(|r| r.pass) {
        let check = wishbone(&["check", output.to_str().unwrap()]);
        assert_eq!(check.status.code(), Some(0), "{}", stdout(&check));
    }
}

/// Every coordinate of the design, as `--free` takes them.
fn every_coordinate(d: &Design) -> String {
    sensitivity::coordinates(d).iter().map(|c| c.label()).collect::<Vec<_>>().join(",")
}

/// A quantity at each pose of the design's travel sweep, by the independent Newton solver.
fn ref_over_travel(d: &Design, quantity: &str) -> Vec<f64> {
    let r = to_ref(d);
    d.default_travel().iter().map(|&t| reference::quantities(&r, t, 0.0).expect("reference pose")[quantity]).collect()
}

/// The reported case: road-front, every coordinate free within 50 mm. Flattening camber pushed the
/// scrub radius to 60.0275 in [−10, 60], flattening camber gain also took the toe past 0.5.
#[test]
fn tune_road_front_with_every_coordinate_free_keeps_the_scrub_radius_and_toe_in_range() {
    let dir = tempfile::tempdir().unwrap();
    let input = root().join("designs/road-front.yaml");
    let (design, _) = load(&input);
    let free = every_coordinate(&design);
    for column in ["camber_deg", "camber_gain_deg_per_mm"] {
        let out = dir.path().join(format!("{column}.yaml"));
        let o = tune("designs/road-front.yaml", &["--free", &free, "--limit", "50", "--minimize", column], &out);
        assert_eq!(o.status.code(), Some(0), "{column}: {}{}", stdout(&o), stderr(&o));
        assert!(stdout(&o).contains("Every target met."), "{}", stdout(&o));
        kept(&input, &out, &o);
        let (after, _) = load(&out);
        let scrub = reference::quantities(&to_ref(&after), 0.0, 0.0).unwrap()["scrub_radius_mm"];
        assert!((-10.0..60.0).contains(&scrub), "{column}: scrub radius {scrub} (Newton)");
        let toe = ref_over_travel(&after, "toe_deg");
        assert!(toe.iter().all(|t| (-0.5..=0.5).contains(t)), "{column}: toe {toe:?} (Newton)");
        // It did flatten the column, as far as the targets let it.
        let text = stdout(&o);
        let line = text.lines().find(|l| l.starts_with("Minimized")).unwrap_or_else(|| panic!("{text}"));
        assert!(line.contains("smaller"), "{line}");
    }
}

/// The reported case: fsae-rear, the upper ball's height free, the roll centre flattened. The toe
/// over travel (target [0, 0.4], 0.099 … 0.212 in the file) went to −0.0000026 at one pose.
#[test]
fn tune_fsae_rear_flattening_the_roll_centre_keeps_the_toe_in_range_at_every_pose() {
    let dir = tempfile::tempdir().unwrap();
    let input = root().join("designs/fsae-rear.yaml");
    let out = dir.path().join("t.yaml");
    let o = tune("designs/fsae-rear.yaml", &["--free", "upper_ball.z", "--minimize", "roll_center_z_mm"], &out);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    kept(&input, &out, &o);
    let (before, _) = load(&input);
    let (after, _) = load(&out);
    assert_ne!(before.hardpoints.upper_ball.z, after.hardpoints.upper_ball.z, "it moved");
    let toe = ref_over_travel(&after, "toe_deg");
    assert!(toe.iter().all(|t| (0.0..=0.4).contains(t)), "toe {toe:?} (Newton)");
    let range = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - v.iter().copied().fold(f64::INFINITY, f64::min);
    let (b, a) = (range(&ref_over_travel(&before, "roll_center_z_mm")), range(&ref_over_travel(&after, "roll_center_z_mm")));
    assert!(a < b, "the roll centre's range {b} → {a}");
}

/// Staying within every target and meeting the failing one is impossible: with only the upper
/// ball's y free, KPI and scrub radius move together (−0.164 °/mm and +0.391 mm/mm), and a KPI in
/// [2, 3] needs a scrub radius near 47 mm, outside [−10, 45]. The scrub radius is kept, the KPI is
/// taken as close as that allows, and the run is reported as failed (exit 1), naming the target
/// that fails and the one that held it back.
#[test]
fn tune_that_cannot_meet_a_target_without_losing_another_reports_it_and_keeps_the_met_one() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("designs/road-front.yaml")).unwrap();
    let conflicting =
        text.replace("  scrub_radius_mm: [-10, 60]\n  kpi_deg: [5, 15]\n", "  scrub_radius_mm: [-10, 45]\n  kpi_deg: [2, 3]\n");
    assert_ne!(conflicting, text);
    let input = dir.path().join("conflict.yaml");
    std::fs::write(&input, &conflicting).unwrap();
    let before = targets_of(&input);
    let pass = |r: &[TargetResult], q: &str| r.iter().find(|t| t.target.quantity == q).unwrap().pass;
    assert!(pass(&before, "scrub_radius_mm") && !pass(&before, "kpi_deg"));
    let out = dir.path().join("t.yaml");
    let o = tune(input.to_str().unwrap(), &["--free", "upper_ball.y", "--limit", "20"], &out);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    kept(&input, &out, &o);
    let after = targets_of(&out);
    assert!(!pass(&after, "kpi_deg"));
    // The KPI went as far as the scrub radius allowed: to within a hair of 45 mm.
    let kpi = |r: &[TargetResult]| r.iter().find(|t| t.target.quantity == "kpi_deg").unwrap().min;
    let scrub = after.iter().find(|t| t.target.quantity == "scrub_radius_mm").unwrap().max;
    assert!(kpi(&after) < kpi(&before) - 1.0, "KPI {} → {}", kpi(&before), kpi(&after));
    assert!(scrub > 44.9 && scrub < 45.0, "scrub radius {scrub}");
    let text = stdout(&o);
    for want in ["1 target(s) still fail: kpi_deg", "every target met before is still met", "scrub_radius_mm"] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    // The scrub radius is named as what held the KPI back (the limit of 20 mm did not).
    let held = text.split("held back by").nth(1).and_then(|t| t.split("\n\n").next()).unwrap_or_else(|| panic!("{text}"));
    assert!(held.contains("scrub_radius_mm") && !held.contains("upper_ball.y"), "{held}");
}

/// `--limit 1e308` (issue 27: nothing moved and nothing was said — the old change of variables took
/// its finite-difference steps of 1e-5 × limit, every one of which broke the linkage, so the
/// gradient was zero): the limit bounds nothing, which is said, and the tune works as unbounded.
#[test]
fn tune_with_a_huge_limit_moves_and_says_the_limit_bounds_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.yaml");
    let free = "tie_rod_inner.x,tie_rod_inner.y,tie_rod_inner.z";
    let o = tune("designs/road-front.yaml", &["--free", free, "--minimize", "toe_deg", "--limit", "1e308"], &out);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stderr(&o).contains("warning: --limit 1e308 mm"), "{}", stderr(&o));
    kept(&root().join("designs/road-front.yaml"), &out, &o);
    let (before, _) = load(&root().join("designs/road-front.yaml"));
    let (after, _) = load(&out);
    assert_ne!(before.hardpoints.tie_rod_inner, after.hardpoints.tie_rod_inner, "it moved");
    let range = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - v.iter().copied().fold(f64::INFINITY, f64::min);
    let (b, a) = (range(&ref_over_travel(&before, "toe_deg")), range(&ref_over_travel(&after, "toe_deg")));
    assert!(a * 3.0 < b, "toe range {b} → {a}");
}

/// Nothing to do is said: every target met and no `--minimize`.
#[test]
fn tune_with_nothing_to_improve_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.yaml");
    let (design, _) = load(&root().join("designs/road-front.yaml"));
    let o = tune("designs/road-front.yaml", &["--free", &every_coordinate(&design), "--limit", "50"], &out);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("Nothing moved: every target is met already and there is no --minimize column"), "{}", stdout(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), design.source());
}
