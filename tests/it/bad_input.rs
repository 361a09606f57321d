//! Every kind of bad input gets one clear message naming the file, the key and (where known) the
//! line and column, with exit status 2 and no panic. One fixture per kind in `tests/data/bad/`.

use crate::support::{stderr, stdout, wishbone};

/// (fixture, the start of the message after `wishbone: `, a phrase the message must contain).
const CASES: &[(&str, &str, &str)] = &[
    ("yaml-syntax", "tests/data/bad/yaml-syntax.yaml:6:33: ", "YAML syntax"),
    ("unknown-key", "tests/data/bad/unknown-key.yaml:4:3: hardpoints: ", "unknown field `upper_frnt`"),
    ("unknown-top-key", "tests/data/bad/unknown-top-key.yaml:28:1: ", "unknown field `suspension_type`"),
    ("missing-key", "tests/data/bad/missing-key.yaml:4:3: hardpoints: ", "missing field `lower_ball`"),
    ("wrong-type", "tests/data/bad/wrong-type.yaml:14:11: wheel.radius: ", "wrong type: expected a number, found string \"big\""),
    ("wrong-length", "tests/data/bad/wrong-length.yaml:11:18: hardpoints.tie_rod_outer: ", "wrong number of values: 2"),
    ("bad-axle", "tests/data/bad/bad-axle.yaml:2:7: axle: ", "unknown variant `middle`"),
    ("not-finite", "tests/data/bad/not-finite.yaml:7:3: hardpoints.lower_front[1]: ", "not a finite number"),
    ("infinite", "tests/data/bad/infinite.yaml:15:3: wheel.width: ", "not a finite number"),
    ("negative-radius", "tests/data/bad/negative-radius.yaml:14:3: wheel.radius: ", "greater than 0"),
    ("coincident-pivots", "tests/data/bad/coincident-pivots.yaml:5:3: hardpoints.upper_rear: ", "pivot axis has zero length"),
    ("zero-length-arm", "tests/data/bad/zero-length-arm.yaml:9:3: hardpoints.lower_ball: ", "the arm has zero length"),
    ("zero-length-kingpin", "tests/data/bad/zero-length-kingpin.yaml:9:3: hardpoints.lower_ball: ", "kingpin has zero length"),
    ("zero-length-tie-rod", "tests/data/bad/zero-length-tie-rod.yaml:11:3: hardpoints.tie_rod_outer: ", "tie rod has zero length"),
    ("tie-rod-on-kingpin", "tests/data/bad/tie-rod-on-kingpin.yaml:11:3: hardpoints.tie_rod_outer: ", "lies on the kingpin axis"),
    ("rear-with-rack", "tests/data/bad/rear-with-rack.yaml:19:1: rack: ", "a rear corner has no rack"),
    ("front-without-rack", "tests/data/bad/front-without-rack.yaml: ", "missing field `rack`"),
    ("bad-rack-range", "tests/data/bad/bad-rack-range.yaml:19:11: rack.travel: ", "min ≤ 0 ≤ max"),
    ("unknown-target", "tests/data/bad/unknown-target.yaml:26:3: targets.scrub_radius: ", "unknown quantity `scrub_radius`"),
    ("empty-target-range", "tests/data/bad/empty-target-range.yaml:26:3: targets.scrub_radius_mm: ", "is empty"),
    ("bad-target-scope", "tests/data/bad/bad-target-scope.yaml:27:14: targets.toe_deg.over: ", "unknown scope `roll`"),
    ("brake-fraction", "tests/data/bad/brake-fraction.yaml:23:3: vehicle.brake_front_fraction: ", "must lie in [0, 1]"),
    ("cannot-assemble", "tests/data/bad/cannot-assemble.yaml:3:1: hardpoints: ", "cannot assemble at the design position"),
    ("empty", "tests/data/bad/empty.yaml: ", "the design file is empty"),
    ("not-a-mapping", "tests/data/bad/not-a-mapping.yaml:1:1: ", "expected a mapping"),
    ("name-too-long", "tests/data/bad/name-too-long.yaml:2:1: name: ", "239 characters: a design's name is at most 200"),
    // The `actuation` section (docs/actuation.md).
    ("actuation-missing-key", "tests/data/bad/actuation-missing-key.yaml:29:1: actuation: ", "missing field `rocker_rod`"),
    ("actuation-unknown-key", "tests/data/bad/actuation-unknown-key.yaml:34:3: actuation: ", "unknown field `rocker_pivot`"),
    ("actuation-bad-kind", "tests/data/bad/actuation-bad-kind.yaml:30:9: actuation.kind: ", "unknown variant `torsion_bar`"),
    ("actuation-bad-driven-by", "tests/data/bad/actuation-bad-driven-by.yaml:31:14: actuation.driven_by: ", "unknown variant `chassis`"),
    (
        "actuation-wrong-kind-key",
        "tests/data/bad/actuation-wrong-kind-key.yaml:32:3: actuation.rod_outer: ",
        "does not belong to `kind: direct`",
    ),
    (
        "actuation-on-rocker-axis",
        "tests/data/bad/actuation-on-rocker-axis.yaml:35:3: actuation.rocker_damper: ",
        "lies on the rocker's pivot axis",
    ),
    ("actuation-zero-length-rod", "tests/data/bad/actuation-zero-length-rod.yaml:34:3: actuation.rocker_rod: ", "the rod has zero length"),
    (
        "actuation-zero-length-damper",
        "tests/data/bad/actuation-zero-length-damper.yaml:36:3: actuation.damper_chassis: ",
        "the damper has zero length",
    ),
    (
        "actuation-zero-length-rocker-axis",
        "tests/data/bad/actuation-zero-length-rocker-axis.yaml:33:3: actuation.rocker_axis: ",
        "pivot axis has zero length",
    ),
    ("actuation-dead-centre", "tests/data/bad/actuation-dead-centre.yaml:34:3: actuation.rocker_rod: ", "cannot close at design"),
    (
        "actuation-mass-without-spring",
        "tests/data/bad/actuation-mass-without-spring.yaml:37:3: actuation.sprung_mass_kg: ",
        "needs `spring_rate_n_per_mm`",
    ),
    ("actuation-damper-limits", "tests/data/bad/actuation-damper-limits.yaml:38:3: actuation.damper_length: ", "min < max"),
    ("actuation-not-finite", "tests/data/bad/actuation-not-finite.yaml:34:3: actuation.rocker_rod[1]: ", "not a finite number"),
    // The `loads` section and the load targets (docs/loads.md).
    ("loads-without-actuation", "tests/data/bad/loads-without-actuation.yaml:29:1: loads: ", "cannot carry a load"),
    ("loads-unknown-key", "tests/data/bad/loads-unknown-key.yaml:39:32: loads.bump: ", "unknown field `torque`"),
    ("loads-not-finite", "tests/data/bad/loads-not-finite.yaml:39:11: loads.bump.force[2]: ", "not a finite number"),
    ("loads-missing-force", "tests/data/bad/loads-missing-force.yaml:39:9: loads.bump: ", "missing field `force`"),
    ("loads-unreachable", "tests/data/bad/loads-unreachable.yaml:40:3: loads.big_bump: ", "outside the reachable range"),
    ("loads-bad-name", "tests/data/bad/loads-bad-name.yaml:38:1: loads: ", "case name `big bump`"),
    ("loads-no-load", "tests/data/bad/loads-no-load.yaml:39:11: loads.bump.force: ", "carries no load"),
    ("loads-huge-force", "tests/data/bad/loads-huge-force.yaml:39:11: loads.bump.force[2]: ", "not a load a corner carries"),
    ("loads-duplicate-case", "tests/data/bad/loads-duplicate-case.yaml:39:3: loads: ", "`bump` is given twice"),
    ("loads-empty", "tests/data/bad/loads-empty.yaml:38:1: loads: ", "no load cases"),
    ("loads-same-name-but-case", "tests/data/bad/loads-same-name-but-case.yaml:40:3: loads.Bump: ", "differ only in case"),
    ("loads-rack-on-rear", "tests/data/bad/loads-rack-on-rear.yaml:38:32: loads.bump.rack: ", "a rear corner has no rack"),
    (
        "load-target-without-loads",
        "tests/data/bad/load-target-without-loads.yaml:26:3: targets.max_member_force_n: ",
        "has no `loads` section",
    ),
    ("column-target-one-number", "tests/data/bad/column-target-one-number.yaml:26:3: targets.kpi_deg: ", "needs a range [min, max]"),
];

#[test]
fn each_bad_design_gets_its_message_and_exit_2() {
    let fixtures: Vec<String> = std::fs::read_dir(crate::support::root().join("tests/data/bad"))
        .unwrap()
        .map(|e| e.unwrap().path().file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for f in &fixtures {
        assert!(CASES.iter().any(|c| c.0 == f), "fixture {f} has no expected message");
    }
    for (name, prefix, phrase) in CASES {
        for cmd in ["check", "sweep"] {
            let path = format!("tests/data/bad/{name}.yaml");
            let out = wishbone(&[cmd, &path]);
            let err = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{cmd} {name}: {err}");
            assert!(stdout(&out).is_empty(), "{cmd} {name} wrote to stdout");
            let msg = err.trim_end().strip_prefix("wishbone: ").unwrap_or_else(|| panic!("{name}: {err}"));
            assert!(msg.starts_with(prefix), "{name}: expected `{prefix}…`, got `{msg}`");
            assert!(msg.contains(phrase), "{name}: expected `{phrase}` in `{msg}`");
            assert_eq!(err.lines().count(), 1, "{name}: one line: {err}");
            assert!(!err.contains("panicked"));
        }
    }
}

#[test]
fn a_missing_file_is_exit_2_naming_it() {
    let out = wishbone(&["check", "designs/nope.yaml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("designs/nope.yaml: cannot read the design file"), "{}", stderr(&out));
}

/// The two numbers of "reachable range A … B" in `message` (units stripped).
fn range_in(message: &str) -> (f64, f64) {
    let rest = message.split("reachable range ").nth(1).unwrap_or_else(|| panic!("no range in: {message}"));
    let num = |t: &str| -> f64 {
        t.trim().trim_end_matches(|c: char| !c.is_ascii_digit()).parse().unwrap_or_else(|_| panic!("`{t}` in: {message}"))
    };
    let mut parts = rest.split('…');
    let lo = num(parts.next().unwrap());
    let hi = num(parts.next().unwrap().split_whitespace().next().unwrap());
    (lo, hi)
}

/// The reachable ranges the messages give, against the independent solver's edges.
#[test]
fn unreachable_poses_give_the_reachable_range() {
    use crate::reference;
    // The sample's linkage without its rocker (whose dead centre comes first; tests/it/actuation.rs
    // checks that edge against its own reference): the arms' and the tie rod's edges.
    let t = tempfile::Builder::new().prefix("wishbone-ranges-").tempdir().unwrap();
    let path = t.path().join("fsae-front-no-actuation.yaml");
    std::fs::write(&path, crate::support::without_actuation(&crate::support::sample_yaml())).unwrap();
    let file = path.to_str().unwrap();
    let (design, _) = crate::support::load(&path);
    let r = crate::support::to_ref(&design);
    let (t_lo, p_lo) = reference::travel_edge(&r, 0.0, -1.0, 1e-7).unwrap();
    let (t_hi, p_hi) = reference::travel_edge(&r, 0.0, 1.0, 1e-7).unwrap();

    let out = wishbone(&["sweep", file, "--travel", "0,400"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("travel 400 mm at rack 0 mm is outside the reachable range"), "{e}");
    let (lo, hi) = range_in(&e);
    // Printed to 0.001 mm; the reference's continuation may stop a little short of an edge
    // where the motion folds (0.11 mm at droop, 0.11 at bump here; see edges.rs), never beyond.
    assert!((-1e-3..=0.25).contains(&(t_lo - lo)) && (-1e-3..=0.25).contains(&(hi - t_hi)), "{e}: Newton {t_lo} … {t_hi}");

    // A rack that no travel reaches: the message gives the rack range at travel 0.
    let out = wishbone(&["sweep", file, "--rack", "1000"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("rack 1000 mm is outside the reachable range") && e.ends_with("mm at travel 0 mm\n"), "{e}");
    let (lo, hi) = range_in(&e);
    let (r_lo, _) = reference::rack_edge(&r, 0.0, -1.0, 1e-7).unwrap();
    let (r_hi, _) = reference::rack_edge(&r, 0.0, 1.0, 1e-7).unwrap();
    // The reference's continuation in rack stops short of the fold (0.063 and 0.069 mm here; see
    // edges.rs, where the library's edge itself is solved afresh by the reference), never beyond.
    assert!((-1e-3..=0.1).contains(&(r_lo - lo)) && (-1e-3..=0.1).contains(&(hi - r_hi)), "{e}: Newton at travel 0: {r_lo} … {r_hi}");
    // A rack the design's travel does not reach, but bump does (the wheel far up and steered
    // hard): the travels it has are named, not refused as beyond reach.
    let out = wishbone(&["sweep", file, "--rack", "200"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("travel -30 mm at rack 200 mm is outside the reachable range"), "{e}");
    let (lo, hi) = range_in(&e);
    assert!(lo > 30.0 && hi > lo, "{e}");
    let mid = format!("{}", 0.5 * (lo + hi));
    assert_eq!(wishbone(&["sweep", file, "--rack", "200", "--travel", &mid]).status.code(), Some(0), "travel {mid} at rack 200");

    let out = wishbone(&["surface", file, "--lambda", "0,170"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("λ = 170° at rack 0 mm is outside the reachable range"), "{e}");
    let (lo, hi) = range_in(&e);
    // λ at the reference's travel edges lies inside the printed range. At droop the λ edge is the
    // travel edge (λ turns there: 0.054° apart for the reference's 0.11 mm short stop); at bump
    // the travel peaks at λ ≈ 69° and falls again up to the λ edge, which no solver in travel
    // reaches, so only the droop end is compared.
    let lambda = |p: &reference::RefPose| reference::quantities(&r, p.travel, p.rack).unwrap()["lambda_deg"];
    let (l_lo, l_hi) = (lambda(&p_lo), lambda(&p_hi));
    assert!(lo < l_lo && l_hi < hi, "{e}: Newton λ {l_lo} … {l_hi} at the travel edges");
    assert!(l_lo - lo <= 0.1, "{e}: Newton λ {l_lo} at the droop edge");

    let out = wishbone(&["sweep", "designs/fsae-rear.yaml", "--rack", "5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("a rear corner has no rack"), "{}", stderr(&out));
}

#[test]
fn bad_flags_are_usage_errors() {
    for args in [
        &["sweep", "designs/fsae-front.yaml", "--travel", "1:2"][..],
        &["sweep", "designs/fsae-front.yaml", "--travel", "a,b"],
        &["sweep", "designs/fsae-front.yaml", "--travel", "5:1:3"],
        &["sweep", "designs/fsae-front.yaml", "--travel", "0:1:0"],
        &["sweep", "designs/fsae-front.yaml", "--travel", "nan"],
        &["sweep", "designs/fsae-front.yaml", "--format", "xml"],
        &["surface", "designs/fsae-front.yaml"],
        &["frobnicate"],
    ] {
        let out = wishbone(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

/// An output that cannot be written leaves nothing behind, and an existing file survives.
#[test]
fn outputs_are_whole_or_absent() {
    let dir = tempfile::tempdir().unwrap();
    let missing_dir = dir.path().join("no/such/dir/out.csv");
    let out = wishbone(&["sweep", "designs/fsae-front.yaml", "-o", missing_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!missing_dir.exists());
    let existing = dir.path().join("keep.csv");
    std::fs::write(&existing, "old").unwrap();
    let out = wishbone(&["sweep", "designs/fsae-front.yaml", "--travel", "999", "-o", existing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old");
    let out = wishbone(&["sweep", "designs/fsae-front.yaml", "-o", existing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(std::fs::read_to_string(&existing).unwrap().starts_with("travel_mm,rack_mm,"));
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 1, "temporary files left: {leftovers:?}");
}
