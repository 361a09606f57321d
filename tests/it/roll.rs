//! The axle in roll (docs/roll.md) against the independent reference (tests/it/reference_roll.rs), the
//! symmetries, and the `roll` command's contract.

use crate::reference_roll::{roll_center, roll_quantities, solve_roll};
use crate::support::{agreement_tolerance, bundled_designs, load, root, stderr, stdout, to_ref, wishbone};
use wishbone::kinematics::{Pose, RollPoint};
use wishbone::sweep::{RollSweep, ROLL_COLUMNS};

/// docs/roll.md's columns, in order.
const SPEC_COLUMNS: [&str; 15] = [
    "roll_deg",
    "rack_mm",
    "travel_left_mm",
    "travel_right_mm",
    "camber_ground_left_deg",
    "camber_ground_right_deg",
    "toe_left_deg",
    "toe_right_deg",
    "roll_steer_deg",
    "roll_center_y_mm",
    "roll_center_height_mm",
    "track_mm",
    "roll_camber_left_deg_per_deg",
    "roll_camber_right_deg_per_deg",
    "roll_steer_deg_per_deg",
];

/// The worst disagreement of each column with the reference, measured over every grid the tests
/// below compare on (the sweeps of every bundled design and the `roll` command's table), rounded
/// up to two figures: mm or degrees, relative (to the value, at least 1e-3) for the d/dφ
/// coefficients. The positions and angles agree to rounding; the coefficients to 1e-9–1e-8, the
/// truncation of the reference's Richardson-extrapolated differences in φ (steps 0.2° and 0.1°),
/// where docs/columns.md's 1e-4 let a coefficient off by 5e-5 pass. Each tolerance is a hundred times its
/// row (`support::agreement_tolerance`).
const MEASURED: &[(&str, f64)] = &[
    ("roll_deg", 8.1e-15),
    ("rack_mm", 0.0),
    ("travel_left_mm", 2.1e-13),
    ("travel_right_mm", 1.5e-13),
    ("camber_ground_left_deg", 8.2e-14),
    ("camber_ground_right_deg", 8.2e-14),
    ("toe_left_deg", 2.1e-13),
    ("toe_right_deg", 2.1e-13),
    ("roll_steer_deg", 1.2e-13),
    ("roll_center_y_mm", 5.2e-12),
    ("roll_center_height_mm", 5.4e-13),
    ("track_mm", 6.9e-13),
    ("roll_camber_left_deg_per_deg", 7.6e-10),
    ("roll_camber_right_deg_per_deg", 7.6e-10),
    ("roll_steer_deg_per_deg", 1.6e-8),
];

/// The error of `ours` against `theirs` (in the units of [`MEASURED`]) and whether it is within
/// the column's tolerance.
fn agreement(name: &str, ours: f64, theirs: f64) -> (f64, bool) {
    let e = if name.ends_with("_per_deg") { (ours - theirs).abs() / theirs.abs().max(1e-3) } else { (ours - theirs).abs() };
    (e, e <= agreement_tolerance(MEASURED, name))
}

fn check_row(label: &str, design: &wishbone::Design, p: &RollPoint, worst: &mut Vec<(f64, &'static str)>) {
    let r = to_ref(design);
    let q = roll_quantities(&r, p.roll_deg, p.rack_mm)
        .unwrap_or_else(|| panic!("{label}: the reference cannot reach roll {} rack {}", p.roll_deg, p.rack_mm));
    let ours = RollSweep { rows: vec![*p] };
    for name in ROLL_COLUMNS {
        let mine = ours.values(name).unwrap()[0];
        let theirs = q[name];
        match (mine, theirs) {
            (Some(a), Some(b)) => {
                let (e, ok) = agreement(name, a, b);
                assert!(ok, "{label}: {name} at roll {} rack {}: closed form {a}, reference {b} (error {e:e})", p.roll_deg, p.rack_mm);
                worst.push((e, name));
            }
            (None, None) => {}
            _ => panic!("{label}: {name} at roll {} rack {}: closed form {mine:?}, reference {theirs:?}", p.roll_deg, p.rack_mm),
        }
    }
}

/// |link − link at design| over the five links of both poses, mm.
fn link_error(design: &wishbone::Design, poses: [&Pose; 2]) -> f64 {
    let h = &design.hardpoints;
    let mut worst: f64 = 0.0;
    for p in poses {
        for (a, b, a0, b0) in [
            (h.upper_front, p.upper_ball, h.upper_front, h.upper_ball),
            (h.upper_rear, p.upper_ball, h.upper_rear, h.upper_ball),
            (h.lower_front, p.lower_ball, h.lower_front, h.lower_ball),
            (h.lower_rear, p.lower_ball, h.lower_rear, h.lower_ball),
            (p.tie_rod_inner, p.tie_rod_outer, h.tie_rod_inner, h.tie_rod_outer),
            (p.upper_ball, p.lower_ball, h.upper_ball, h.lower_ball),
        ] {
            worst = worst.max(((a - b).norm() - (a0 - b0).norm()).abs());
        }
    }
    worst
}

#[test]
fn every_roll_column_matches_the_reference_for_every_design() {
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let racks = match design.rack {
            Some(rk) => vec![rk.min / 2.0, 0.0, rk.max / 3.0],
            None => vec![0.0],
        };
        let rolls = [-3.0, -1.7, 0.0, 0.4, 2.5, 3.0];
        let sweep = RollSweep::run(&corner, &rolls, &racks).unwrap();
        assert_eq!(sweep.rows.len(), rolls.len() * racks.len());
        let mut worst = Vec::new();
        for p in &sweep.rows {
            check_row(&path.display().to_string(), &design, p, &mut worst);
            let e = link_error(&design, [&p.left, &p.right_unmirrored]);
            assert!(e <= 1e-9, "{}: link lengths drift {e:e} mm at roll {} rack {}", path.display(), p.roll_deg, p.rack_mm);
        }
        worst.sort_by(|a, b| b.0.total_cmp(&a.0));
        eprintln!("{}: worst roll errors {:?}", path.display(), &worst[..3]);
    }
}

#[test]
fn at_zero_roll_the_roll_centre_is_on_the_centreline_at_the_corners_height() {
    for path in bundled_designs() {
        let (_, corner) = load(&path);
        let p = corner.roll_point(0.0, 0.0).unwrap();
        let m = corner.metrics_at(0.0, 0.0).unwrap();
        assert_eq!(p.travel_left_mm, 0.0);
        assert_eq!(p.roll_center_y_mm(), Some(0.0), "{}", path.display());
        let h = p.roll_center_height_mm.unwrap();
        assert!(
            (h - m.roll_center_z_mm).abs() <= 1e-9 * m.roll_center_z_mm.abs().max(1.0),
            "{}: {h} vs {}",
            path.display(),
            m.roll_center_z_mm
        );
        // Flat ground: camber to the ground is the corner's camber; no roll steer.
        assert_eq!(p.camber_ground_left_deg, m.camber_deg);
        assert_eq!(p.camber_ground_right_deg, m.camber_deg);
        assert_eq!(p.roll_steer_deg, 0.0);
        assert!((p.track_mm - 2.0 * m.contact.y).abs() <= 1e-9);
    }
}

#[test]
fn negating_roll_and_rack_swaps_left_and_right_exactly() {
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let racks: Vec<f64> = if design.rack.is_some() { vec![0.0, 7.5, -12.0] } else { vec![0.0] };
        for &rack in &racks {
            for phi in [0.0, 0.3, 1.0, 2.9] {
                let a = corner.roll_point(phi, rack).unwrap();
                let b = corner.roll_point(-phi, -rack).unwrap();
                let (ra, rb) = (RollSweep { rows: vec![a] }, RollSweep { rows: vec![b] });
                let v = |t: &RollSweep, n: &str| t.values(n).unwrap()[0];
                let neg = |x: Option<f64>| x.map(|x| -x);
                let lbl = format!("{} roll {phi} rack {rack}", path.display());
                assert_eq!(v(&ra, "roll_deg"), neg(v(&rb, "roll_deg")), "{lbl}");
                for (l, r) in [
                    ("travel_left_mm", "travel_right_mm"),
                    ("camber_ground_left_deg", "camber_ground_right_deg"),
                    ("toe_left_deg", "toe_right_deg"),
                ] {
                    assert_eq!(v(&ra, l), v(&rb, r), "{lbl}: {l}");
                    assert_eq!(v(&ra, r), v(&rb, l), "{lbl}: {r}");
                }
                assert_eq!(v(&ra, "roll_camber_left_deg_per_deg"), neg(v(&rb, "roll_camber_right_deg_per_deg")), "{lbl}");
                assert_eq!(v(&ra, "roll_camber_right_deg_per_deg"), neg(v(&rb, "roll_camber_left_deg_per_deg")), "{lbl}");
                for n in ["roll_steer_deg", "roll_center_y_mm"] {
                    assert_eq!(v(&ra, n), neg(v(&rb, n)), "{lbl}: {n}");
                }
                for n in ["roll_center_height_mm", "track_mm", "roll_steer_deg_per_deg"] {
                    assert_eq!(v(&ra, n), v(&rb, n), "{lbl}: {n}");
                }
            }
        }
        // And the reference agrees that the sides swap (to its own precision), so the symmetry is
        // the linkage's and not only the code's.
        let r = to_ref(&design);
        let rack = if design.rack.is_some() { 7.5 } else { 0.0 };
        let (a, b) = (roll_quantities(&r, 1.3, rack).unwrap(), roll_quantities(&r, -1.3, -rack).unwrap());
        for (l, rt) in [("camber_ground_left_deg", "camber_ground_right_deg"), ("toe_left_deg", "toe_right_deg")] {
            assert!((a[l].unwrap() - b[rt].unwrap()).abs() < 1e-9, "{}: {l}", path.display());
        }
    }
}

/// Parses CSV output (empty cell: None).
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| if v.is_empty() { None } else { Some(v.parse().unwrap()) }).collect()).collect();
    (header, rows)
}

/// The acceptance command: the default ±3° sweep of the FSAE front axle, every column
/// against the reference.
#[test]
fn roll_command_prints_the_spec_columns_over_3_degrees_matching_the_reference() {
    let out = wishbone(&["roll", "designs/fsae-front.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let (mut header, rows) = parse_csv(&stdout(&out));
    // fsae-front has an anti-roll bar: its twist follows the SPEC's columns (checked against the
    // bar's own reference in reference_arb.rs), the rest here.
    assert_eq!(header.pop().as_deref(), Some("arb_twist_deg"));
    assert_eq!(header, SPEC_COLUMNS);
    assert_eq!(rows.len(), 61);
    assert_eq!(rows[0][0], Some(-3.0));
    assert_eq!(rows[30][0], Some(0.0));
    assert_eq!(rows[60][0], Some(3.0));
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let r = to_ref(&design);
    let mut worst: f64 = 0.0;
    for row in &rows {
        let q = roll_quantities(&r, row[0].unwrap(), row[1].unwrap()).unwrap();
        for (name, v) in header.iter().zip(row) {
            let (e, ok) = agreement(name, v.unwrap(), q[name.as_str()].unwrap());
            assert!(ok, "{name} at roll {:?}: {v:?} vs {:?}", row[0], q[name.as_str()]);
            worst = worst.max(e);
        }
    }
    eprintln!("roll command: worst error {worst:e}");
}

#[test]
fn roll_rows_are_ordered_by_rack_then_roll_and_json_matches_csv() {
    let args = ["roll", "designs/road-front.yaml", "--roll", "-2:2:5", "--rack", "-10,0,10"];
    let out = wishbone(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let (_, rows) = parse_csv(&stdout(&out));
    assert_eq!(rows.len(), 15);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[1], Some([-10.0, 0.0, 10.0][i / 5]), "row {i}");
        assert_eq!(row[0], Some([-2.0, -1.0, 0.0, 1.0, 2.0][i % 5]), "row {i}");
    }
    let json = wishbone(&[&args[..], &["--format", "json"]].concat());
    assert_eq!(json.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 15);
    let text = stdout(&json);
    let objects: Vec<&str> = text.lines().filter(|l| l.trim_start().starts_with('{')).collect();
    assert_eq!(objects.len(), 15);
    for line in objects {
        // Keys in column order.
        let at: Vec<usize> = SPEC_COLUMNS.iter().map(|n| line.find(&format!("\"{n}\": ")).unwrap()).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{line}");
    }
    for (obj, row) in arr.iter().zip(&rows) {
        assert_eq!(obj.as_object().unwrap().len(), 15);
        for (name, cell) in SPEC_COLUMNS.iter().zip(row) {
            // serde_json's default parser may round the last bit.
            match (obj[name].as_f64(), cell) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{name}: {a} vs {b}"),
                (a, b) => assert_eq!(a, *b, "{name}"),
            }
        }
    }
    // Same inputs, same bytes.
    assert_eq!(wishbone(&args).stdout, out.stdout);
}

#[test]
fn parallel_instant_centre_lines_leave_the_roll_centre_empty() {
    let path = "tests/data/parallel-arms.yaml";
    let out = wishbone(&["roll", path, "--roll", "-2:2:9"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let (header, rows) = parse_csv(&stdout(&out));
    let (yi, hi) =
        (header.iter().position(|h| h == "roll_center_y_mm").unwrap(), header.iter().position(|h| h == "roll_center_height_mm").unwrap());
    assert_eq!(rows.len(), 9);
    for row in &rows {
        assert_eq!((row[yi], row[hi]), (None, None), "roll {:?}", row[0]);
        assert!(row.iter().enumerate().all(|(j, c)| j == yi || j == hi || c.is_some()));
    }
    let json = wishbone(&["roll", path, "--roll", "1.5", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert!(v[0]["roll_center_y_mm"].is_null() && v[0]["roll_center_height_mm"].is_null(), "{v}");
    // The reference agrees that the lines are parallel there, and the fixture is not degenerate
    // elsewhere: the bundled designs' lines cross.
    let (design, _) = load(&root().join(path));
    let x = solve_roll(&to_ref(&design), 0.0, 1.5f64.to_radians()).unwrap();
    let (sine, rc) = roll_center(&to_ref(&design), &x).unwrap();
    assert!(rc.is_none() && sine < 1e-12, "sine {sine:e}");
    for p in bundled_designs() {
        let (d, _) = load(&p);
        let x = solve_roll(&to_ref(&d), 0.0, 1.5f64.to_radians()).unwrap();
        assert!(roll_center(&to_ref(&d), &x).unwrap().0 > 1e-3, "{}", p.display());
    }
}

#[test]
fn an_unreachable_roll_or_a_rack_on_a_rear_axle_is_exit_2() {
    let out = wishbone(&["roll", "designs/fsae-front.yaml", "--roll", "0,40"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stdout(&out).is_empty());
    let err = stderr(&out);
    assert!(err.starts_with("wishbone: designs/fsae-front.yaml: roll 40° at rack 0 mm is outside the reachable roll range "), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // The range it names is the one the closed form reaches: just inside it works, just outside not.
    let (_, corner) = load(&root().join("designs/fsae-front.yaml"));
    let (lo, hi) = corner.roll_at_rack(0.0).unwrap().roll_range_deg().unwrap();
    assert!(err.contains(&format!("{lo:.4}° … {hi:.4}°")), "{err}");
    assert!(corner.roll_point(hi - 1e-6, 0.0).is_ok() && corner.roll_point(lo + 1e-6, 0.0).is_ok());
    assert!(corner.roll_point(hi + 1e-3, 0.0).is_err() && corner.roll_point(lo - 1e-3, 0.0).is_err());
    // Negative roll is refused with the range of the request as given.
    let out = wishbone(&["roll", "designs/fsae-front.yaml", "--roll", "-40", "--rack", "5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("roll -40° at rack 5 mm is outside the reachable roll range"), "{}", stderr(&out));

    let out = wishbone(&["roll", "designs/fsae-rear.yaml", "--rack", "5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("designs/fsae-rear.yaml: a rear corner has no rack: rack must be 0 (got 5 mm)"), "{}", stderr(&out));
    for bad in [
        &["roll", "designs/fsae-front.yaml", "--roll", "3:1:5"][..],
        &["roll", "designs/fsae-front.yaml", "--roll", "x"][..],
        &["roll", "tests/data/bad/missing-key.yaml"][..],
    ] {
        let out = wishbone(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn roll_output_file_is_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("roll.csv");
    let f = file.to_str().unwrap();
    let out = wishbone(&["roll", "designs/fsae-rear.yaml", "--roll", "-1,1", "-o", f]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).is_empty());
    assert_eq!(std::fs::read_to_string(&file).unwrap().lines().count(), 3);
    let failed = dir.path().join("failed.csv");
    let out = wishbone(&["roll", "designs/fsae-rear.yaml", "--roll", "1,90", "-o", failed.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!failed.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temp file left behind");
}

#[test]
fn render_roll_needs_mirror_and_a_reachable_angle() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("roll.png");
    let p = png.to_str().unwrap();
    let out = wishbone(&["render", "designs/fsae-front.yaml", "--roll", "2", "-o", p]);
    assert_eq!(out.status.code(), Some(2), "--roll without --mirror: {}", stderr(&out));
    let out = wishbone(&["render", "designs/fsae-front.yaml", "--mirror", "--roll", "2", "--travel", "5", "-o", p]);
    assert_eq!(out.status.code(), Some(2), "--roll with --travel: {}", stderr(&out));
    let out = wishbone(&["render", "designs/fsae-front.yaml", "--mirror", "--roll", "-45", "-o", p]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("roll -45° at rack 0 mm is outside the reachable roll range"), "{}", stderr(&out));
    assert!(!png.exists());
}

#[test]
fn roll_charts_plot_the_roll_sweep_one_point_per_angle() {
    use wishbone::plot::{figure, Chart, Figure, PlotInput, Subject};
    let subject = Subject::load(&root().join("designs/fsae-front.yaml")).unwrap();
    let m = subject.corner.metrics_at(0.0, 0.0).unwrap();
    let input = PlotInput::new(subject, None::<Subject>);
    let Figure::Lines(path) = figure(Chart::RollCentrePath, &input).unwrap() else { panic!("a line chart") };
    assert_eq!(path.series.len(), 1);
    let s = &path.series[0];
    assert_eq!(s.points.len(), 61, "one point per roll angle of -3:3:61");
    let (y0, h0) = s.design_point.unwrap();
    assert_eq!(y0, 0.0);
    assert!((h0 - m.roll_center_z_mm).abs() < 1e-9);
    // The path is the roll sweep's roll centre, point for point.
    let sweep = RollSweep::run(&input.main.corner, &wishbone::sweep::default_roll(), &[0.0]).unwrap();
    for (p, row) in s.points.iter().zip(&sweep.rows) {
        assert_eq!(*p, (row.roll_center_y_mm().unwrap(), row.roll_center_height_mm.unwrap()));
    }
    let Figure::Lines(camber) = figure(Chart::RollCamber, &input).unwrap() else { panic!("a line chart") };
    assert_eq!(camber.series.len(), 2, "left and right wheel");
    for (s, get) in camber.series.iter().zip([|p: &RollPoint| p.camber_ground_left_deg, |p: &RollPoint| p.camber_ground_right_deg]) {
        assert_eq!(s.points.len(), 61);
        for (pt, row) in s.points.iter().zip(&sweep.rows) {
            assert_eq!(*pt, (row.roll_deg, get(row)));
        }
    }
}

/// Issue 25 item 5: the roll centre's lateral position against the outer (right) wheel's travel in
/// roll is the reference's (roll_center_y_mm against travel_right_mm) at each angle of the default
/// sweep, for every bundled design, through the design point (0, 0); in heave the roll centre stays on
/// the centre line, which the chart's subtitle says. Seen failing with the x column the left wheel's
/// travel and with the sign of RC_y flipped.
#[test]
fn roll_centre_lateral_chart_is_the_reference_against_the_outer_wheels_travel() {
    use wishbone::plot::{figure, Chart, Figure, PlotInput, Subject};
    for path in bundled_designs() {
        let subject = Subject::load(&path).unwrap();
        let (design, _) = load(&path);
        let rd = to_ref(&design);
        let input = PlotInput::new(subject, None::<Subject>);
        let Figure::Lines(c) = figure(Chart::RollCentreLateral, &input).unwrap() else { panic!("a line chart") };
        assert_eq!(c.series.len(), 1);
        let s = &c.series[0];
        let sweep = RollSweep::run(&input.main.corner, &wishbone::sweep::default_roll(), &[0.0]).unwrap();
        let defined: Vec<&RollPoint> = sweep.rows.iter().filter(|r| r.roll_center_y_mm().is_some()).collect();
        assert_eq!(s.points.len(), defined.len(), "{}: one point per roll angle with a roll centre", path.display());
        assert!(s.points.len() > 50, "{}", path.display());
        for (p, row) in s.points.iter().zip(defined) {
            let r = roll_quantities(&rd, row.roll_deg, 0.0).expect("the reference reaches the default roll");
            let (t, y) = (r["travel_right_mm"].unwrap(), r["roll_center_y_mm"].unwrap());
            assert!(
                (p.0 - t).abs() < 1e-7 && (p.1 - y).abs() < 1e-6,
                "{}: roll {}°: {p:?} vs the reference ({t}, {y})",
                path.display(),
                row.roll_deg
            );
        }
        let (t0, y0) = s.design_point.unwrap();
        assert!(t0.abs() < 1e-9 && y0.abs() < 1e-9, "{}: the design point is (0, 0): {t0}, {y0}", path.display());
        assert!(c.subtitle.contains("in heave RC_y = 0"), "{}", c.subtitle);
    }
}

/// Every committed report has the Roll section: the three roll charts and the coefficients,
/// which are the library's roll points at 0° and ±3°.
#[test]
fn every_committed_report_has_the_roll_section() {
    use wishbone::report::{fixed, roll::RollSummary};
    for path in bundled_designs() {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let dir = root().join("reports").join(&stem);
        let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
        let start = html.find("<section id=\"charts-axle-roll\">").unwrap_or_else(|| panic!("reports/{stem}: no Roll section"));
        let section = &html[start..start + html[start..].find("</section>").unwrap()];
        assert!(section.contains("<h2>Axle in roll</h2>"), "reports/{stem}");
        for chart in ["roll-camber", "roll-steer", "roll-centre-path", "roll-centre-lateral"] {
            assert!(dir.join(format!("charts/{chart}.png")).is_file(), "reports/{stem}: charts/{chart}.png");
            assert!(section.contains(&format!("charts&#x2f;{chart}.png")), "reports/{stem}: {chart} not in the Roll section");
        }
        let (_, corner) = load(&path);
        let s = RollSummary::of(&corner).unwrap();
        let p0 = corner.roll_point(0.0, 0.0).unwrap();
        let (up, down) = (corner.roll_point(3.0, 0.0).unwrap(), corner.roll_point(-3.0, 0.0).unwrap());
        assert_eq!(s.camber_outer, p0.roll_camber_right_deg_per_deg);
        assert_eq!(s.camber_inner, p0.roll_camber_left_deg_per_deg);
        assert_eq!(s.rc_lateral, Some((up.roll_center_y_mm().unwrap() - down.roll_center_y_mm().unwrap()) / 6.0));
        assert_eq!(s.rc_vertical, Some((up.roll_center_height_mm.unwrap() - p0.roll_center_height_mm.unwrap()) / 3.0));
        for (label, unit, v, _) in s.rows() {
            let cell = format!("<td>{label}</td><td class=\"unit\">");
            let at = section.find(&cell).unwrap_or_else(|| panic!("reports/{stem}: no row `{label}`"));
            let want = format!("<td class=\"num\">{}</td>", fixed(v.unwrap(), unit));
            assert!(section[at..].split("</tr>").next().unwrap().contains(&want), "reports/{stem}: {label} should read {want}");
        }
    }
}

/// The d/dφ coefficients are exact (the corners' travel rates): against the reference's
/// Richardson-extrapolated differences in φ they agree far inside docs/columns.md's 1e-4, to 1e-7 relative.
#[test]
fn roll_coefficients_are_exact() {
    let mut worst = (0.0f64, String::new());
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let r = to_ref(&design);
        let racks = if design.rack.is_some() { vec![0.0, 7.0] } else { vec![0.0] };
        for rack in racks {
            for roll in [-2.0, 0.0, 0.7, 2.6] {
                let p = corner.roll_point(roll, rack).unwrap();
                let q = roll_quantities(&r, roll, rack).unwrap();
                let ours = RollSweep { rows: vec![p] };
                for name in ["roll_camber_left_deg_per_deg", "roll_camber_right_deg_per_deg", "roll_steer_deg_per_deg"] {
                    let (a, b) = (ours.values(name).unwrap()[0].unwrap(), q[name].unwrap());
                    let e = (a - b).abs() / b.abs().max(1e-3);
                    assert!(e <= 1e-7, "{}: {name} at roll {roll} rack {rack}: {a} vs reference {b} (rel {e:e})", path.display());
                    if e > worst.0 {
                        worst = (e, format!("{} {name} at roll {roll} rack {rack}", path.display()));
                    }
                }
            }
        }
    }
    eprintln!("worst d/dφ error {:e} ({})", worst.0, worst.1);
}
