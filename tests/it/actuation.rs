//! The spring and damper (docs/actuation.md) against the independent reference (reference_actuation.rs),
//! its derivative, the link lengths over the reachable range, and the SPEC's sample numbers.

use crate::reference_actuation as refact;
use crate::support::{
    agreement_tolerance, before_actuation, bundled_designs, load, parse, sample_yaml, stderr, stdout, to_ref, wishbone, without_loads,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use wishbone::math::{Point3, Real};
use wishbone::sweep::{linspace, Sweep};
use wishbone::{Corner, Pose};

/// The docs/actuation.md columns: the agreement test of §3 leaves them to this file.
pub const COLUMNS: &[&str] = &[
    "rocker_deg",
    "damper_length_mm",
    "damper_compression_mm",
    "motion_ratio",
    "wheel_rate_n_per_mm",
    "ride_rate_n_per_mm",
    "ride_frequency_hz",
];

/// The worst disagreement of each docs/actuation.md column with the reference, measured over the grids of
/// the two tests below (every bundled design with an actuation, and the four driving parts),
/// rounded up to two figures: mm or degrees, relative (to the value, at least 1e-3) for the motion
/// ratio and the rates from it. The positions agree to rounding; the motion ratio to about 2e-10,
/// the truncation of the reference's Richardson-extrapolated difference of the damper length,
/// where the former 1e-6 relative let a ratio off by 5e-7 pass. Each tolerance is a hundred times
/// its row (`support::agreement_tolerance`).
const MEASURED: &[(&str, f64)] = &[
    ("rocker_deg", 1.3e-13),
    ("damper_length_mm", 1.8e-13),
    ("damper_compression_mm", 1.8e-13),
    ("motion_ratio", 1.8e-10),
    ("wheel_rate_n_per_mm", 3.5e-10),
    ("ride_rate_n_per_mm", 2.8e-10),
    ("ride_frequency_hz", 1.4e-10),
];

/// Every docs/actuation.md column of `design` against the reference over a travel × rack grid, each to its
/// tolerance ([`MEASURED`]). The worst error.
fn agree_with_reference(what: &str, design: &wishbone::Design, corner: &Corner, travels: &[Real], racks: &[Real]) -> (f64, String) {
    let a = refact::to_ref(design).expect("an actuation");
    let r = to_ref(design);
    let sweep = Sweep::run(corner, travels, racks).unwrap();
    let present: Vec<_> = sweep.columns.iter().filter(|c| COLUMNS.contains(&c.name)).collect();
    assert!(present.len() >= 3, "{what}: actuation columns missing from the sweep");
    let mut worst = (0.0_f64, String::new());
    for m in &sweep.rows {
        let q = refact::quantities(&r, &a, m.travel_mm, m.rack_mm)
            .unwrap_or_else(|| panic!("{what}: reference cannot reach travel {} rack {}", m.travel_mm, m.rack_mm));
        for c in &present {
            let ours = c.value(m).unwrap();
            let theirs = *q.get(c.name).unwrap_or_else(|| panic!("reference lacks {}", c.name));
            let err = match c.name {
                "rocker_deg" | "damper_length_mm" | "damper_compression_mm" => (ours - theirs).abs(),
                _ => (ours - theirs).abs() / theirs.abs().max(1e-3),
            };
            let tol = agreement_tolerance(MEASURED, c.name);
            assert!(
                err <= tol,
                "{what}: {} at travel {} rack {}: closed form {ours}, Newton {theirs} (error {err:e}, tolerance {tol:e})",
                c.name,
                m.travel_mm,
                m.rack_mm
            );
            if err > worst.0 {
                worst = (err, c.name.to_string());
            }
        }
    }
    eprintln!("{what}: worst actuation error {:e} ({})", worst.0, worst.1);
    worst
}

#[test]
fn actuation_columns_match_the_newton_reference_on_the_grid() {
    let mut designs = 0;
    let mut kinds = std::collections::BTreeSet::new();
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let Some(a) = refact::to_ref(&design) else { continue };
        designs += 1;
        kinds.insert(a.rocker.is_some());
        let travels = linspace(-design.travel.droop, design.travel.bump, 7);
        let racks = match design.rack {
            Some(rk) => vec![rk.min * 2.0 / 3.0, 0.0, rk.max * 2.0 / 3.0],
            None => vec![0.0],
        };
        agree_with_reference(&path.display().to_string(), &design, &corner, &travels, &racks);
    }
    assert!(designs >= 2, "at least two bundled designs carry an actuation");
    assert_eq!(kinds.len(), 2, "the bundled designs cover both a rocker and a direct damper");
}

/// The sample with its `actuation` section replaced by `section`.
fn with_actuation(section: &str) -> String {
    format!("{}actuation:\n{section}", before_actuation(&sample_yaml()))
}

#[test]
fn every_driving_part_matches_the_newton_reference() {
    let cases = [
        (
            "pullrod on the upper arm",
            "  kind: rocker\n  driven_by: upper_arm\n  rod_outer: [-5, 500, 330]\n  rocker_axis: [[40, 230, 140], [-40, 232, 145]]\n  \
             rocker_rod: [0, 205, 179]\n  rocker_damper: [0, 265, 115]\n  damper_chassis: [0, 40, 120]\n  spring_rate_n_per_mm: 30\n",
        ),
        (
            "pushrod on the knuckle",
            "  kind: rocker\n  driven_by: knuckle\n  rod_outer: [10, 530, 160]\n  rocker_axis: [[40, 230, 420], [-40, 230, 425]]\n  \
             rocker_rod: [0, 270, 480]\n  rocker_damper: [0, 185, 490]\n  damper_chassis: [0, 0, 400]\n",
        ),
        (
            "direct damper on the knuckle",
            "  kind: direct\n  driven_by: knuckle\n  damper_outer: [20, 540, 200]\n  damper_chassis: [10, 470, 470]\n  \
             spring_rate_n_per_mm: 40\n  sprung_mass_kg: 70\n",
        ),
        (
            "direct damper on the upper arm",
            "  kind: direct\n  driven_by: upper_arm\n  damper_outer: [0, 480, 330]\n  damper_chassis: [0, 330, 520]\n",
        ),
    ];
    for (what, section) in cases {
        let (design, corner) = parse(&with_actuation(section));
        agree_with_reference(what, &design, &corner, &linspace(-30.0, 30.0, 5), &[-20.0, 0.0, 20.0]);
    }
}

#[test]
fn actuation_targets_are_checked_and_need_an_actuation() {
    let yaml = sample_yaml()
        .replace("  scrub_radius_mm: [0, 40]", "  motion_ratio: { over: travel, range: [0.85, 1.0] }\n  scrub_radius_mm: [0, 40]");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mr-target.yaml");
    std::fs::write(&path, &yaml).unwrap();
    let out = wishbone(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stdout(&out);
    let line = text.lines().find(|l| l.contains("FAIL  motion_ratio")).unwrap_or_else(|| panic!("{text}"));
    assert!(line.contains("first outside at travel -30 mm") || line.contains("first outside at travel -1"), "{line}");
    // Without an actuation section the column does not exist.
    let bare = before_actuation(&yaml);
    std::fs::write(&path, &bare).unwrap();
    let out = wishbone(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("targets.motion_ratio: `motion_ratio` is not defined for this design (front axle, no `actuation`)"),
        "{}",
        stderr(&out)
    );
}

/// Richardson-extrapolated central difference of the closed form's damper length.
fn central_difference(corner: &Corner, travel: Real, rack: Real) -> Real {
    let len = |t: Real| corner.metrics_at(t, rack).unwrap().actuation.unwrap().damper_length_mm;
    let diff = |h: Real| (len(travel + h) - len(travel - h)) / (2.0 * h);
    -(4.0 * diff(0.25) - diff(0.5)) / 3.0
}

#[test]
fn motion_ratio_is_the_derivative_of_the_damper_length() {
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        if design.actuation.is_none() {
            continue;
        }
        for t in linspace(-design.travel.droop, design.travel.bump, 9) {
            let m = corner.metrics_at(t, 0.0).unwrap().actuation.unwrap();
            let fd = central_difference(&corner, t, 0.0);
            let rel = (m.motion_ratio - fd).abs() / fd.abs();
            assert!(rel <= 1e-6, "{}: motion ratio at {t}: {} vs central difference {fd} ({rel:e})", path.display(), m.motion_ratio);
        }
    }
}

#[test]
fn the_spec_sample_gives_the_spec_numbers() {
    let (_, corner) = load(&crate::support::root().join("designs/fsae-front.yaml"));
    let at = |t: Real| corner.metrics_at(t, 0.0).unwrap().actuation.unwrap();
    let round2 = |v: Real| (v * 100.0).round() / 100.0;
    assert_eq!([round2(at(-30.0).motion_ratio), round2(at(0.0).motion_ratio), round2(at(30.0).motion_ratio)], [0.82, 0.89, 0.91]);
    assert_eq!((at(0.0).damper_length_mm * 10.0).round() / 10.0, 205.7);
    for t in [-30.0, 30.0] {
        let r = at(t).rocker_deg.unwrap().abs();
        assert!((15.0..25.0).contains(&r), "rocker at {t}: {r}°, SPEC says about 20°");
    }
    // Droop opens the damper: the rocker turns the other way and compression is negative.
    assert!(at(-30.0).damper_compression_mm < 0.0 && at(30.0).damper_compression_mm > 0.0);
    let m = at(0.0);
    let wheel = 35.0 * m.motion_ratio * m.motion_ratio;
    assert!((m.wheel_rate_n_per_mm.unwrap() - wheel).abs() < 1e-12);
    assert!((m.ride_rate_n_per_mm.unwrap() - wheel * 110.0 / (wheel + 110.0)).abs() < 1e-12);
}

#[test]
fn sweep_prints_the_actuation_columns() {
    let out = wishbone(&["sweep", "designs/fsae-front.yaml", "--travel", "-30,0,30"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for c in COLUMNS {
        assert!(header.contains(c), "sweep lacks {c}");
    }
    let check = wishbone(&["check", "designs/fsae-front.yaml"]);
    let text = stdout(&check);
    assert!(text.contains("motion_ratio") && text.contains("damper_length_mm"), "{text}");
}

/// The sample with its actuation points moved by `d` (mm): rod_outer, both axis points, rocker_rod,
/// rocker_damper, damper_chassis.
fn perturbed_actuation(d: &[Real; 18]) -> String {
    let names = ["rod_outer", "rocker_rod", "rocker_damper", "damper_chassis"];
    let mut yaml = String::new();
    for line in sample_yaml().lines() {
        let t = line.trim_start();
        let fmt = |v: [Real; 3]| format!("[{}, {}, {}]", v[0], v[1], v[2]);
        let parse3 = |s: &str| -> [Real; 3] {
            let v: Vec<Real> = s.split(',').map(|x| x.trim().trim_matches(|c| c == '[' || c == ']').parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        };
        let moved = |v: [Real; 3], k: usize| [v[0] + d[3 * k], v[1] + d[3 * k + 1], v[2] + d[3 * k + 2]];
        if let Some(i) = names.iter().position(|n| t.starts_with(&format!("{n}:"))) {
            let inner = &t[t.find('[').unwrap()..=t.find(']').unwrap()];
            let k = [0, 3, 4, 5][i];
            yaml.push_str(&format!("  {}: {}\n", names[i], fmt(moved(parse3(inner), k))));
        } else if t.starts_with("rocker_axis:") {
            let body = &t[t.find("[[").unwrap() + 1..t.find("]]").unwrap() + 1];
            let (a, b) = body.split_once("], [").unwrap();
            yaml.push_str(&format!("  rocker_axis: [{}, {}]\n", fmt(moved(parse3(a), 1)), fmt(moved(parse3(b), 2))));
        } else {
            yaml.push_str(line);
            yaml.push('\n');
        }
    }
    yaml
}

/// The rigid distances of the actuation at a pose: the rod, the rocker's three joints to each
/// other and to the axis points, and the part joint to its arm's chassis pivots.
fn actuation_lengths(design: &wishbone::Design, p: &Pose) -> Vec<Real> {
    let a = design.actuation.unwrap();
    let r = a.rocker().unwrap();
    let s = p.actuation.unwrap();
    let rod = s.rocker_rod.unwrap();
    let dist = |x: Point3, y: Point3| (x - y).norm();
    let h = &design.hardpoints;
    vec![
        dist(rod, s.part_joint),
        dist(rod, s.damper_end),
        dist(rod, r.axis[0]),
        dist(rod, r.axis[1]),
        dist(s.damper_end, r.axis[0]),
        dist(s.damper_end, r.axis[1]),
        dist(s.part_joint, h.lower_front),
        dist(s.part_joint, h.lower_rear),
        dist(s.part_joint, p.lower_ball),
    ]
}

#[test]
fn rod_and_rocker_lengths_hold_over_the_reachable_range_for_perturbed_geometry() {
    let mut runner = TestRunner::new(Config { cases: 48, failure_persistence: None, ..Config::default() });
    let accepted = std::cell::Cell::new(0usize);
    let rejected = std::cell::Cell::new(0usize);
    let strategy = proptest::array::uniform18(-12.0..12.0f64);
    runner
        .run(&strategy, |d| {
            let yaml = perturbed_actuation(&d);
            let Ok(design) = wishbone::Design::parse(&yaml, "perturbed.yaml") else {
                rejected.set(rejected.get() + 1);
                return Ok(());
            };
            let corner = Corner::new(&design).map_err(|e| TestCaseError::fail(e.to_string()))?;
            accepted.set(accepted.get() + 1);
            let l0 = actuation_lengths(&design, corner.design_pose());
            for rack in [-20.0, 0.0, 20.0] {
                let (lo, hi) = corner.lambda_range(rack).ok_or_else(|| TestCaseError::fail("design unreachable"))?;
                // Across the whole reachable λ range, its edges included.
                for lambda in linspace(lo, hi, 41) {
                    let p = corner.pose(lambda, rack).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    for (i, (a, b)) in l0.iter().zip(actuation_lengths(&design, &p)).enumerate() {
                        prop_assert!((a - b).abs() <= 1e-9, "length {i} changed by {:e} mm at λ {lambda} rack {rack}", a - b);
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!("perturbed rockers: {} accepted, {} rejected", accepted.get(), rejected.get());
    assert!(accepted.get() >= 40 && rejected.get() <= 8, "{} accepted, {} rejected", accepted.get(), rejected.get());
}

/// The sample with a short rocker arm: the rod reaches a dead centre within a few mm of travel.
fn short_rocker() -> String {
    // Its reach (about −19 … 13 mm) leaves out the sample's load cases at −10 and 15 mm.
    without_loads(&sample_yaml()).replace("rocker_rod: [0, 270, 480]", "rocker_rod: [0, 236, 431]")
}

#[test]
fn a_rocker_dead_centre_bounds_the_reachable_travel() {
    let (_, free) = parse(&before_actuation(&sample_yaml()));
    let (design, corner) = parse(&short_rocker());
    let (free_lo, free_hi) = free.at_rack(0.0).unwrap().travel_range();
    let (lo, hi) = corner.at_rack(0.0).unwrap().travel_range();
    assert!(lo > free_lo + 1.0 || hi < free_hi - 1.0, "the rocker does not limit travel: {lo} … {hi} vs {free_lo} … {free_hi}");
    // At the edge that the rocker sets, its equation is at its double root.
    let edge = if hi < free_hi - 1.0 { hi } else { lo };
    let p = corner.pose_at_travel(edge, 0.0).unwrap();
    let (a, b, c) = corner.actuation().unwrap().rocker_coefficients(&p.actuation.unwrap()).unwrap();
    let margin = wishbone::math::trig::margin(a, b, c);
    assert!(margin < 1e-6, "margin {margin} at the edge {edge}");
    // Past it the pose is refused with the reachable range, and the reference agrees there is no rocker root.
    let beyond = edge + if edge == hi { 0.5 } else { -0.5 };
    let err = corner.pose_at_travel(beyond, 0.0).unwrap_err().to_string();
    assert!(err.contains("outside the reachable range"), "{err}");
    let (r, a) = (to_ref(&design), refact::to_ref(&design).unwrap());
    assert!(refact::solve(&r, &a, beyond, 0.0).is_none(), "the reference reaches {beyond}");
    assert!(refact::solve(&r, &a, edge - (beyond - edge), 0.0).is_some());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short-rocker.yaml");
    std::fs::write(&path, short_rocker().replace("travel: { bump: 30, droop: 30 }", "travel: { bump: 2, droop: 2 }")).unwrap();
    let arg = format!("{}:{}:3", beyond.min(0.0), beyond.max(0.0));
    let out = wishbone(&["sweep", path.to_str().unwrap(), "--travel", &arg]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("reachable range"), "{}", stderr(&out));
    let check = stdout(&wishbone(&["check", path.to_str().unwrap()]));
    let shown = format!("reachable travel at rack 0: {} … {} mm", wishbone_display(lo), wishbone_display(hi));
    assert!(check.contains(&shown), "{check}\nexpected {shown}");
}

/// `check`'s number format (six significant figures, trailing zeros dropped).
fn wishbone_display(v: Real) -> String {
    let mag = v.abs().log10().floor() as i32;
    let s = format!("{:.*}", (5 - mag).clamp(0, 9) as usize, v);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[test]
fn check_fails_naming_the_travel_where_the_damper_runs_out_of_stroke() {
    let yaml = sample_yaml().replace("damper_length: [170, 240]", "damper_length: [180, 240]");
    let (design, corner) = parse(&yaml);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short-stroke.yaml");
    std::fs::write(&path, &yaml).unwrap();
    let out = wishbone(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stdout(&out);
    let line = text.lines().find(|l| l.contains("FAIL  damper_length_mm")).unwrap_or_else(|| panic!("{text}"));
    let at: Real = line.split("runs out of stroke at travel ").nth(1).unwrap().trim_end_matches(" mm").parse().unwrap();
    // The first pose of the default sweep (1 mm apart) past the limit, counting from design.
    let len = |t: Real| corner.metrics_at(t, 0.0).unwrap().actuation.unwrap().damper_length_mm;
    assert!(len(at) < 180.0 && len(at - 1.0) >= 180.0, "{line}: {} at {at}, {} a step before", len(at), len(at - 1.0));
    assert!(at > 0.0 && at <= design.travel.bump);
    // The limits that hold pass (the bundled sample).
    let ok = stdout(&wishbone(&["check", "designs/fsae-front.yaml"]));
    assert!(ok.lines().any(|l| l.contains("PASS  damper_length_mm")), "{ok}");
}

#[test]
fn the_samples_reachable_travel_ends_where_the_reference_rocker_does() {
    let (design, corner) = load(&crate::support::root().join("designs/fsae-front.yaml"));
    let (r, a) = (to_ref(&design), refact::to_ref(&design).unwrap());
    let (lo, hi) = corner.at_rack(0.0).unwrap().travel_range();
    let (_, free) = parse(&before_actuation(&sample_yaml()));
    let (_, free_hi) = free.at_rack(0.0).unwrap().travel_range();
    assert!(hi < free_hi - 50.0, "the sample's rocker should bound bump well before the arms ({hi} vs {free_hi})");
    assert!(refact::solve(&r, &a, hi - 0.05, 0.0).is_some(), "reference cannot reach {}", hi - 0.05);
    assert!(refact::solve(&r, &a, hi + 0.05, 0.0).is_none(), "reference reaches {} past the edge {hi}", hi + 0.05);
    assert!(refact::solve(&r, &a, lo + 0.05, 0.0).is_some());
}

#[test]
fn golden_plot_motion_ratio() {
    crate::plot::golden_chart("plot_motion_ratio_fsae_front", "motion-ratio", "fsae-front", None);
}

#[test]
fn golden_plot_damper_length_with_limits() {
    crate::plot::golden_chart("plot_damper_length_road_front", "damper-length", "road-front", None);
}

#[test]
fn golden_plot_wheel_rate_with_baseline() {
    crate::plot::golden_chart("plot_wheel_rate_fsae_front_vs_road_front", "wheel-rate", "fsae-front", Some("road-front"));
}

#[test]
fn actuation_charts_need_an_actuation() {
    // Every bundled design has an actuation now: the rear corner without it.
    let dir = tempfile::tempdir().unwrap();
    let bare = dir.path().join("rear-bare.yaml");
    std::fs::write(
        &bare,
        crate::support::without_actuation(&std::fs::read_to_string(crate::support::root().join("designs/fsae-rear.yaml")).unwrap()),
    )
    .unwrap();
    let out = wishbone(&["plot", bare.to_str().unwrap(), "--chart", "motion-ratio", "-o", "/dev/null/x.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("needs the design's `actuation` section"), "{}", stderr(&out));
    let list = stdout(&wishbone(&["plot", "--list"]));
    for name in ["motion-ratio", "damper-length", "wheel-rate"] {
        assert!(list.contains(name), "{list}");
    }
}

#[test]
fn the_report_has_a_spring_and_damper_section() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("r");
    // --no-3d: the section is charts and a table, no adapter needed.
    let out = wishbone(&["report", "designs/fsae-front.yaml", "--no-3d", "--quiet", "-o", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    let at = html.find("<h2>Spring and damper</h2>").expect("the section");
    let section = &html[at..at + html[at..].find("</section>").unwrap()];
    let (_, corner) = load(&crate::support::root().join("designs/fsae-front.yaml"));
    let mr = |t: Real| corner.metrics_at(t, 0.0).unwrap().actuation.unwrap().motion_ratio;
    for (label, v) in [("at full droop (-30 mm)", mr(-30.0)), ("at design", mr(0.0)), ("at full bump (+30 mm)", mr(30.0))] {
        let row = format!("<td>Motion ratio {label}</td><td class=\"num\">{v:.4}</td>");
        assert!(section.contains(&row), "missing {row}");
    }
    let progression = 100.0 * (mr(30.0) - mr(-30.0)) / mr(0.0);
    assert!(section.contains(&format!("{progression:.1} %")), "progression {progression}");
    assert!(section.contains("of the limits 170 … 240 mm"));
    assert!(section.contains("Ride frequency at design"));
    for chart in ["motion-ratio", "damper-length", "wheel-rate"] {
        // (minijinja escapes the `/` of the path.)
        assert!(section.contains(&format!("charts&#x2f;{chart}.png")), "{chart} not in the section");
        assert!(out_dir.join(format!("charts/{chart}.png")).is_file());
    }
    // summary.json carries the same figures at full precision.
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
    let sd = &j["spring_damper"];
    assert_eq!(sd["motion_ratio"]["droop"].as_f64().unwrap(), mr(-30.0));
    assert_eq!(sd["motion_ratio"]["bump"].as_f64().unwrap(), mr(30.0));
    assert_eq!(sd["damper_length_limits_mm"], serde_json::json!([170.0, 240.0]));
    // A design without an actuation has no such section, and says why its charts are left out.
    let rear_dir = dir.path().join("rear");
    let bare = dir.path().join("rear-bare.yaml");
    std::fs::write(
        &bare,
        crate::support::without_actuation(&std::fs::read_to_string(crate::support::root().join("designs/fsae-rear.yaml")).unwrap()),
    )
    .unwrap();
    let out = wishbone(&["report", bare.to_str().unwrap(), "--no-3d", "--quiet", "-o", rear_dir.to_str().unwrap()]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", stderr(&out));
    let rear = std::fs::read_to_string(rear_dir.join("index.html")).unwrap();
    assert!(!rear.contains("<h2>Spring and damper</h2>"));
    // (The three charts under their one reason, said once.)
    assert!(
        rear.contains("<code>motion-ratio</code>, <code>damper-length</code> and <code>wheel-rate</code>: it needs the design")
            && rear.contains("`actuation` section (docs&#x2f;actuation.md)")
    );
}
