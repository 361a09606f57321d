//! docs/sensitivity.md `wishbone tune`: fixes a bump-steer problem moving only the named coordinates, never
//! past the limit, never writing a design that does not assemble, every other byte of the file kept.

use crate::reference;
use crate::support::{load, root, stderr, stdout, to_ref, wishbone};
use std::path::Path;
use wishbone::design::edit::point_spans;
use wishbone::design::Design;
use wishbone::kinematics::sensitivity;
use wishbone::sweep::Sweep;

/// Toe over the design's travel sweep, by the independent Newton solver: (min, max).
fn ref_toe_range(d: &Design) -> (f64, f64) {
    let r = to_ref(d);
    let toe: Vec<f64> = d.default_travel().iter().map(|&t| reference::quantities(&r, t, 0.0).expect("reference pose")["toe_deg"]).collect();
    (toe.iter().copied().fold(f64::INFINITY, f64::min), toe.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// The text with the three numbers of each point in `keys` cut out: what must stay byte for byte.
fn without_numbers(text: &str, keys: &[&str]) -> String {
    let mut spans: Vec<std::ops::Range<usize>> = keys.iter().flat_map(|k| point_spans(text, k).unwrap()).collect();
    spans.sort_by_key(|r| r.start);
    let mut out = String::new();
    let mut at = 0;
    for r in spans {
        out.push_str(&text[at..r.start]);
        out.push('#');
        at = r.end;
    }
    out.push_str(&text[at..]);
    out
}

fn tune(design: &str, args: &[&str], out: &Path) -> std::process::Output {
    let mut a = vec!["tune", design];
    a.extend_from_slice(args);
    a.extend_from_slice(&["-o", out.to_str().unwrap()]);
    wishbone(&a)
}

/// Every coordinate of `before` equals `after`'s except the free ones, which moved at most `limit`.
fn only_free_moved(before: &Design, after: &Design, free: &[&str], limit: f64) -> usize {
    let mut moved = 0;
    for c in sensitivity::coordinates(before) {
        let (a, b) = (sensitivity::get(before, &c).unwrap(), sensitivity::get(after, &c).unwrap());
        if free.contains(&c.label().as_str()) {
            assert!((b - a).abs() <= limit, "{} moved {} > {limit}", c.label(), b - a);
            moved += usize::from(a != b);
        } else {
            assert_eq!(a, b, "{} is not free but moved", c.label());
        }
    }
    moved
}

#[test]
fn tune_fixes_the_bump_steer_of_a_bundled_design_moving_only_the_tie_rod_inner_point() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tuned.yaml");
    let free = ["tie_rod_inner.x", "tie_rod_inner.y", "tie_rod_inner.z"];
    let o = tune("designs/road-front.yaml", &["--free", &free.join(","), "--minimize", "toe_deg"], &out);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let (before, _) = load(&root().join("designs/road-front.yaml"));
    let (after, _) = load(&out);
    assert!(only_free_moved(&before, &after, &free, 10.0) >= 1);
    let (b0, b1) = ref_toe_range(&before);
    let (a0, a1) = ref_toe_range(&after);
    assert!((a1 - a0) * 3.0 <= b1 - b0, "toe range {} → {} (Newton): not 3× smaller", b1 - b0, a1 - a0);
    // Every other byte kept: only the three numbers of tie_rod_inner differ.
    let (src, tuned) = (before.source(), after.source());
    assert_ne!(src, tuned);
    assert_eq!(without_numbers(src, &["hardpoints.tie_rod_inner"]), without_numbers(tuned, &["hardpoints.tie_rod_inner"]));
    // The printed table names the move, the targets and the range.
    let text = stdout(&o);
    for want in ["tie_rod_inner.z", "toe_deg", "Minimized toe_deg over travel", "Every target met."] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    // The same inputs give the same bytes.
    let again = dir.path().join("again.yaml");
    tune("designs/road-front.yaml", &["--free", &free.join(","), "--minimize", "toe_deg"], &again);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
}

#[test]
fn a_tie_rod_six_mm_off_is_found_again_and_its_failing_target_met() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tuned.yaml");
    let input = "tests/data/fsae-front-bumpsteer.yaml";
    let check = wishbone(&["check", input]);
    assert_eq!(check.status.code(), Some(1), "the fixture's toe target should fail: {}", stdout(&check));
    let o = tune(input, &["--free", "tie_rod_inner.z", "--minimize", "toe_deg"], &out);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let (before, _) = load(&root().join(input));
    let (after, corner) = load(&out);
    only_free_moved(&before, &after, &["tie_rod_inner.z"], 10.0);
    // The sample's 140 mm is where its toe is flattest: tune finds it to a fraction of a mm.
    assert!((after.hardpoints.tie_rod_inner.z - 140.0).abs() < 0.5, "{}", after.hardpoints.tie_rod_inner.z);
    let sweep = Sweep::run(&corner, &after.default_travel(), &[0.0]).unwrap();
    assert!(sweep.rows.iter().all(|m| m.toe_deg.abs() <= 0.1));
    let (b0, b1) = ref_toe_range(&before);
    let (a0, a1) = ref_toe_range(&after);
    assert!((a1 - a0) * 3.0 <= b1 - b0, "{} → {}", b1 - b0, a1 - a0);
    // The block sequence and its comments are kept; only the z number changed.
    let (src, tuned) = (before.source(), after.source());
    assert_eq!(without_numbers(src, &["hardpoints.tie_rod_inner"]), without_numbers(tuned, &["hardpoints.tie_rod_inner"]));
    assert!(tuned.contains("    - -60      # x\n    - 210      # y\n    - 140."), "{tuned}");
    assert_eq!(wishbone(&["check", out.to_str().unwrap()]).status.code(), Some(0));
}

#[test]
fn a_target_out_of_reach_of_the_limit_is_exit_1_and_the_file_is_still_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tuned.yaml");
    let o = tune("tests/data/fsae-front-bumpsteer.yaml", &["--free", "tie_rod_inner.z", "--limit", "1"], &out);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("FAIL"), "{}", stdout(&o));
    let (before, _) = load(&root().join("tests/data/fsae-front-bumpsteer.yaml"));
    let (after, _) = load(&out);
    only_free_moved(&before, &after, &["tie_rod_inner.z"], 1.0);
    // Pushed as far as the limit lets it go, towards the sample's 140.
    assert!(after.hardpoints.tie_rod_inner.z < 145.5, "{}", after.hardpoints.tie_rod_inner.z);
}

#[test]
fn tune_never_moves_past_the_limit_nor_writes_a_design_that_does_not_assemble() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&str, &[&str], &str)] = &[
        ("designs/fsae-front.yaml", &["upper_ball.z", "lower_ball.y"], "0.3"),
        ("designs/fsae-rear.yaml", &["tie_rod_inner.x", "tie_rod_inner.y", "tie_rod_inner.z"], "2.5"),
        ("designs/road-front.yaml", &["upper_front.z", "upper_rear.z", "tie_rod_outer.z"], "4"),
        ("designs/fsae-front.yaml", &["actuation.rocker_damper.y", "wheel.center.z"], "0.75"),
    ];
    for (i, (design, free, limit)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("t{i}.yaml"));
        let o = tune(design, &["--free", &free.join(","), "--limit", limit, "--minimize", "toe_deg"], &out);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{design}: {}", stderr(&o));
        let (before, _) = load(&root().join(design));
        let after = wishbone::load(&out).unwrap_or_else(|e| panic!("{design}: the tuned file does not load: {e}"));
        only_free_moved(&before, &after.0, free, limit.parse().unwrap());
    }
}

/// A load case near the edge of reach (docs/loads.md: every case must solve for the design to load):
/// the tuned file still loads (issue 23's review: `tune` wrote a file that every other command
/// refused). A KPI target out of reach pulls the upper ball down to the limit, which takes the
/// bump reach from 77.28 to 76.96 mm, past the case at 77.2 mm; without a load target nothing
/// else in the tuner looked at the cases.
#[test]
fn tune_never_writes_a_design_whose_load_case_no_longer_solves() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("designs/fsae-front.yaml")).unwrap();
    let text: String = text.lines().filter(|l| !l.contains("max_member_force_n")).map(|l| format!("{l}\n")).collect();
    let text = text.replace("  scrub_radius_mm: [0, 40]", "  kpi_deg: [5.6, 6.0]\n  scrub_radius_mm: [0, 40]")
        + "  edge: { force: [0, 0, 1000], travel: 77.2 }\n";
    let path = dir.path().join("edge.yaml");
    std::fs::write(&path, &text).unwrap();
    let (before, _) = wishbone::load(&path).unwrap_or_else(|e| panic!("the case near the edge loads: {e}"));
    let out = dir.path().join("t.yaml");
    let o = tune(path.to_str().unwrap(), &["--free", "upper_ball.z"], &out);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let after = wishbone::load(&out).unwrap_or_else(|e| panic!("the tuned file does not load: {e}\n{}", stdout(&o)));
    assert_eq!(only_free_moved(&before, &after.0, &["upper_ball.z"], 10.0), 1, "it moved");
    let (_, bump) = after.1.at_rack(0.0).unwrap().travel_range();
    assert!(bump >= 77.2, "the case's travel is still in reach: {bump}");
}

#[test]
fn bad_requests_are_exit_2_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.yaml");
    let cases: &[(&[&str], &str)] = &[
        (&["--free", "tie_rod_middle.z"], "unknown point"),
        (&["--free", "tie_rod_inner.w"], "unknown axis"),
        (&["--free", "tie_rod_inner"], "unknown axis"),
        (&["--free", "tie_rod_inner.z", "--limit", "0"], "greater than 0"),
        (&["--free", "tie_rod_inner.z", "--limit", "-3"], "greater than 0"),
        (&["--free", "tie_rod_inner.z", "--minimize", "toe_degrees"], "no such column"),
        (&["--free", "tie_rod_inner.z", "--minimize", "anti_squat_pct"], "does not apply"),
        (&["--free", "tie_rod_inner.z,tie_rod_inner.z"], "named twice"),
        (&["--free", "actuation.damper_outer.x"], "unknown point"),
    ];
    for (args, want) in cases {
        let o = tune("designs/fsae-front.yaml", args, &out);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("designs/fsae-front.yaml"), "{args:?}: {}", stderr(&o));
        assert!(!out.exists(), "{args:?} wrote a file");
    }
    // Never over the input.
    let copy = dir.path().join("in.yaml");
    std::fs::copy(root().join("designs/fsae-front.yaml"), &copy).unwrap();
    let o = tune(copy.to_str().unwrap(), &["--free", "tie_rod_inner.z"], &copy);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), std::fs::read_to_string(root().join("designs/fsae-front.yaml")).unwrap());
    // A bad design file: the file and key.
    let o = tune("tests/data/bad/actuation-missing-key.yaml", &["--free", "tie_rod_inner.z"], &out);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("actuation-missing-key.yaml"), "{}", stderr(&o));
}

/// A number that only looks like the point (issue 27: a quoted name holding `tie_rod_inner: [-150,
/// 384, 214]` had its numbers rewritten, the real point kept, and "Every target met") is refused:
/// the rewritten file must parse to exactly the design meant, else exit 2 and no file. A file the
/// rewrite can follow (the same design, plainly written) is tuned as before.
#[test]
fn numbers_that_only_look_like_the_point_are_never_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("designs/road-front.yaml")).unwrap();
    let (line, _) = text.match_indices("name: ").next().map(|(i, _)| (i, ())).unwrap();
    let end = line + text[line..].find('\n').unwrap();
    let tricky = format!("{}name: \"Road car\nhardpoints:\n  tie_rod_inner: [-150, 384, 214]\n  \"{}", &text[..line], &text[end..]);
    let path = dir.path().join("tricky.yaml");
    std::fs::write(&path, &tricky).unwrap();
    assert!(wishbone::load(&path).is_ok(), "a legal design");
    let out = dir.path().join("t.yaml");
    let o = tune(path.to_str().unwrap(), &["--free", "tie_rod_inner.x,tie_rod_inner.y,tie_rod_inner.z", "--minimize", "toe_deg"], &out);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(stderr(&o).contains("could not be located exactly") && stderr(&o).contains("no file written"), "{}", stderr(&o));
    assert!(!out.exists());
    let o = tune("designs/road-front.yaml", &["--free", "tie_rod_inner.x,tie_rod_inner.y,tie_rod_inner.z", "--minimize", "toe_deg"], &out);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let (before, _) = load(&root().join("designs/road-front.yaml"));
    let after = wishbone::load(&out).unwrap().0;
    assert_eq!(after.name, before.name);
    assert!(only_free_moved(&before, &after, &["tie_rod_inner.x", "tie_rod_inner.y", "tie_rod_inner.z"], 10.0) > 0);
}
