//! docs/sensitivity.md `wishbone sensitivity`: every derivative against the independent Newton solver's
//! quantities on moved designs (Richardson-extrapolated central differences computed here, on the
//! reference), the O(h²) convergence of plain central differences, and the command's table.

use crate::reference::{self, RefDesign};
use crate::support::{bundled_designs, load, root, stderr, stdout, to_ref, wishbone};
use std::collections::BTreeMap;
use wishbone::design::Design;
use wishbone::kinematics::sensitivity::{self, Coordinate};

/// The reference design's point called `name` (as `sensitivity` names it), or `None` for the
/// actuation points (the reference of docs/columns.md has no rocker).
fn ref_point<'a>(r: &'a mut RefDesign, name: &str) -> Option<&'a mut [f64; 3]> {
    Some(match name {
        "upper_front" => &mut r.upper_front,
        "upper_rear" => &mut r.upper_rear,
        "upper_ball" => &mut r.upper_ball,
        "lower_front" => &mut r.lower_front,
        "lower_rear" => &mut r.lower_rear,
        "lower_ball" => &mut r.lower_ball,
        "tie_rod_inner" => &mut r.tie_rod_inner,
        "tie_rod_outer" => &mut r.tie_rod_outer,
        "wheel.center" => &mut r.wheel_center,
        _ => return None,
    })
}

/// The reference's design-position quantities with one coordinate moved by `dx`.
fn ref_quantities(r: &RefDesign, c: &Coordinate, dx: f64) -> Option<BTreeMap<&'static str, f64>> {
    let mut moved = r.clone();
    ref_point(&mut moved, &c.point)?[c.axis] += dx;
    reference::quantities(&moved, 0.0, 0.0)
}

/// d quantity / d coordinate on the reference: central differences at 1, 1/2, 1/4 mm, Richardson
/// extrapolated (written out here, independent of the library's table).
fn ref_derivative(r: &RefDesign, c: &Coordinate, q: &str) -> Option<f64> {
    // The reference's Ackermann is a second difference along the rack too: a longer step.
    let h0 = if q == "ackermann_pct" { 4.0 } else { 1.0 };
    let d = |h: f64| -> Option<f64> { Some((ref_quantities(r, c, h)?.get(q)? - ref_quantities(r, c, -h)?.get(q)?) / (2.0 * h)) };
    let (d1, d2, d4) = (d(h0)?, d(h0 / 2.0)?, d(h0 / 4.0)?);
    let (r1, r2) = ((4.0 * d2 - d1) / 3.0, (4.0 * d4 - d2) / 3.0);
    Some((16.0 * r2 - r1) / 15.0)
}

#[test]
fn every_sensitivity_matches_the_newton_solution_of_moved_designs() {
    let mut worst_overall = (0.0f64, String::new());
    let mut worst_ackermann = (0.0f64, String::new());
    let mut checked = 0;
    for path in bundled_designs() {
        let (design, _) = load(&path);
        let r = to_ref(&design);
        let rows = sensitivity::sensitivities(&design);
        // Per quantity, the largest sensitivity: a derivative that is zero in theory (caster by a
        // chassis pivot's x) is judged against it.
        let mut scale: BTreeMap<&str, f64> = BTreeMap::new();
        let mut pairs = Vec::new();
        for s in &rows {
            if s.quantity.name == "motion_ratio" || s.coordinate.point.starts_with("actuation.") {
                continue; // checked against re-solved designs in `motion_ratio_sensitivities_…`
            }
            if s.quantity.name == "arb_lever_rate_deg_per_mm" {
                continue; // checked against the bar's own Newton reference in `the_bar_lever_rate_…`
            }
            // The sample in full; the other designs on the knuckle's points (the Newton solves are slow).
            let knuckle = ["upper_ball", "lower_ball", "tie_rod_inner", "tie_rod_outer", "wheel.center"];
            if !path.ends_with("fsae-front.yaml") && !knuckle.contains(&s.coordinate.point.as_str()) {
                continue;
            }
            let theirs = ref_derivative(&r, &s.coordinate, s.quantity.name)
                .unwrap_or_else(|| panic!("{}: the reference cannot move {}", path.display(), s.coordinate.label()));
            let ours = s.per_mm.unwrap_or_else(|| panic!("{}: {} by {} is empty", path.display(), s.quantity.name, s.coordinate.label()));
            let e = scale.entry(s.quantity.name).or_insert(0.0);
            *e = e.max(theirs.abs());
            pairs.push((s, ours, theirs));
        }
        for (s, ours, theirs) in pairs {
            let floor = 1e-2 * scale[s.quantity.name];
            let rel = (ours - theirs).abs() / theirs.abs().max(floor);
            let what = format!("{}: d {} / d {}: ours {ours:e}, Newton {theirs:e}", path.display(), s.quantity.name, s.coordinate.label());
            // Ackermann is a second difference along the rack in both solvers, each with its own
            // truncation and rounding: measured worst 9.1e-8 relative on the bundled designs, so 5e-7.
            // The rest are first derivatives of exact columns: measured worst 4.2e-11, so 1e-9 (this
            // was 1e-6, which let a derivative off by a part in a million pass).
            let tol = if s.quantity.name == "ackermann_pct" { 5e-7 } else { 1e-9 };
            assert!(rel <= tol, "{what}: relative error {rel:e}");
            let slot = if s.quantity.name == "ackermann_pct" { &mut worst_ackermann } else { &mut worst_overall };
            if rel > slot.0 {
                *slot = (rel, what);
            }
            checked += 1;
        }
    }
    assert!(checked > 500, "only {checked} derivatives checked");
    eprintln!("sensitivity vs Newton: {checked} derivatives, worst relative error {:e} ({})", worst_overall.0, worst_overall.1);
    eprintln!("  ackermann_pct: worst {:e} ({})", worst_ackermann.0, worst_ackermann.1);
}

#[test]
fn the_richardson_error_estimates_are_below_1e_6_relative() {
    for path in bundled_designs() {
        let (design, _) = load(&path);
        let rows = sensitivity::sensitivities(&design);
        let mut scale: BTreeMap<&str, f64> = BTreeMap::new();
        for s in &rows {
            let e = scale.entry(s.quantity.name).or_insert(0.0);
            *e = e.max(s.per_mm.unwrap().abs());
        }
        for s in &rows {
            let v = s.per_mm.unwrap();
            let err = s.error_estimate.unwrap();
            assert!(
                err <= 1e-6 * v.abs().max(1e-2 * scale[s.quantity.name]),
                "{}: d {} / d {} = {v:e} has an error estimate {err:e}",
                path.display(),
                s.quantity.name,
                s.coordinate.label()
            );
        }
    }
}

/// The motion ratio (docs/actuation.md) and the actuation points: against plain central differences of
/// re-solved designs at a small step, which carry their own O(h²) error (bounded here by h²·scale).
#[test]
fn motion_ratio_sensitivities_match_small_step_differences() {
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let rows = sensitivity::sensitivities(&design);
    let qs = sensitivity::quantities(&design);
    let mr = qs.iter().position(|q| q.name == "motion_ratio").expect("fsae-front has an actuation");
    let mut n = 0;
    for s in rows.iter().filter(|s| s.quantity.name == "motion_ratio" || s.coordinate.point.starts_with("actuation.")) {
        let j = qs.iter().position(|q| q.name == s.quantity.name).unwrap();
        let d = |h: f64| sensitivity::central_difference(&design, &s.coordinate, h, &qs)[j].unwrap();
        // Two plain differences, extrapolated once by hand: O(h⁴) at h = 0.2 mm is ≈1e-10 relative.
        let plain = (4.0 * d(0.1) - d(0.2)) / 3.0;
        let ours = s.per_mm.unwrap();
        let scale = rows.iter().filter(|r| r.quantity.name == s.quantity.name).map(|r| r.per_mm.unwrap().abs()).fold(0.0, f64::max);
        assert!(
            (ours - plain).abs() <= 1e-6 * plain.abs().max(1e-2 * scale),
            "d {} / d {}: {ours:e} vs {plain:e}",
            s.quantity.name,
            s.coordinate.label()
        );
        n += 1;
        let _ = mr;
    }
    assert!(n > 50, "{n}");
}

/// The reference's point called `name` (as `sensitivity` names it) in the corner, its actuation or
/// its bar, moved by `dx` along `axis`: written out here, apart from the library's `point_mut`.
fn move_ref(
    r: &mut RefDesign,
    a: &mut crate::reference_actuation::RefActuation,
    b: &mut crate::reference_arb::RefBar,
    name: &str,
    axis: usize,
    dx: f64,
) {
    let rocker = a.rocker.as_mut();
    let p: &mut [f64; 3] = match name {
        "actuation.rod_outer" => &mut a.joint,
        "actuation.rocker_axis[0]" => &mut rocker.unwrap().axis[0],
        "actuation.rocker_axis[1]" => &mut rocker.unwrap().axis[1],
        "actuation.rocker_rod" => &mut rocker.unwrap().rod,
        "actuation.rocker_damper" => &mut rocker.unwrap().damper,
        "actuation.damper_chassis" => &mut a.damper_chassis,
        "actuation.anti_roll_bar.link_outer" => &mut b.link_outer,
        "actuation.anti_roll_bar.lever_axis[0]" => &mut b.axis[0],
        "actuation.anti_roll_bar.lever_axis[1]" => &mut b.axis[1],
        "actuation.anti_roll_bar.lever_end" => &mut b.lever_end,
        other => ref_point(r, other).unwrap_or_else(|| panic!("the reference has no point {other}")),
    };
    p[axis] += dx;
}

/// Issue 22: the bar's points are hardpoints of `arb_lever_rate_deg_per_mm`, as the rocker's are of
/// `motion_ratio`. Every coordinate of the bundled front (hardpoints, rocker, bar) against the bar's
/// independent reference (tests/it/reference_arb.rs: the pose by Newton, the lever by Newton on the
/// drop link's length, β' by differences in travel), moved here and extrapolated by hand on 1, ½, ¼ mm.
#[test]
fn the_bar_lever_rate_sensitivities_match_the_bars_newton_reference() {
    use crate::reference_arb::{lever_rate, to_ref_bar};
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let rows: Vec<_> = sensitivity::sensitivities(&design).into_iter().filter(|s| s.quantity.name == "arb_lever_rate_deg_per_mm").collect();
    assert_eq!(rows.len(), sensitivity::coordinates(&design).len(), "every coordinate moves the lever's rate");
    let (r, a, b) = (to_ref(&design), crate::reference_actuation::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
    let rate = |c: &Coordinate, dx: f64| {
        let (mut r, mut a, mut b) = (r.clone(), a, b);
        move_ref(&mut r, &mut a, &mut b, &c.point, c.axis, dx);
        lever_rate(&r, &a, &b, 0.0, 0.0).unwrap_or_else(|| panic!("the reference cannot move {}", c.label())).to_degrees()
    };
    let scale = rows.iter().map(|s| s.per_mm.unwrap().abs()).fold(0.0, f64::max);
    let (mut worst, mut bar_points, mut moved) = (0.0_f64, 0, 0);
    for s in &rows {
        let c = &s.coordinate;
        let d = |h: f64| (rate(c, h) - rate(c, -h)) / (2.0 * h);
        let (d1, d2, d4) = (d(1.0), d(0.5), d(0.25));
        let (r1, r2) = ((4.0 * d2 - d1) / 3.0, (4.0 * d4 - d2) / 3.0);
        let theirs = (16.0 * r2 - r1) / 15.0;
        let ours = s.per_mm.unwrap_or_else(|| panic!("d arb_lever_rate / d {} is empty", c.label()));
        let rel = (ours - theirs).abs() / theirs.abs().max(1e-2 * scale);
        assert!(rel <= 1e-6, "d arb_lever_rate_deg_per_mm / d {}: ours {ours:e}, Newton {theirs:e} ({rel:e})", c.label());
        worst = worst.max(rel);
        bar_points += usize::from(c.point.starts_with("actuation.anti_roll_bar."));
        moved += usize::from(theirs.abs() > 1e-2 * scale);
    }
    assert_eq!(bar_points, 12, "the bar's four points, three axes each");
    assert!(moved > 15, "only {moved} coordinates move the lever's rate visibly");
    eprintln!(
        "bar lever rate sensitivities vs Newton: {} coordinates ({moved} above 1 % of the largest), worst {worst:e} relative",
        rows.len()
    );
}

/// Plain central differences converge to the extrapolated value at O(h²): halving h quarters the
/// error, wherever the error is well above rounding.
#[test]
fn central_differences_converge_at_second_order() {
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let qs = sensitivity::quantities(&design);
    let rows = sensitivity::sensitivities(&design);
    let mut ratios = Vec::new();
    let mut scale: BTreeMap<&str, f64> = BTreeMap::new();
    for s in &rows {
        let e = scale.entry(s.quantity.name).or_insert(0.0);
        *e = e.max(s.per_mm.unwrap().abs());
    }
    for c in sensitivity::coordinates(&design) {
        let ds: Vec<Vec<Option<f64>>> = [4.0, 2.0, 1.0].iter().map(|h| sensitivity::central_difference(&design, &c, *h, &qs)).collect();
        for (j, q) in qs.iter().enumerate() {
            let best = rows.iter().find(|s| s.coordinate == c && s.quantity.name == q.name).unwrap().per_mm.unwrap();
            let errs: Vec<f64> = ds.iter().map(|d| (d[j].unwrap() - best).abs()).collect();
            // Only where the h = 1 mm error is far above the rounding of the quantities.
            if errs[2] > 1e-6 * best.abs() && errs[2] > 1e-7 * scale[q.name] {
                ratios.push((errs[0] / errs[1], errs[1] / errs[2], format!("d {} / d {}", q.name, c.label())));
            }
        }
    }
    assert!(ratios.len() > 60, "only {} derivatives with a visible truncation error", ratios.len());
    let mut good = 0;
    for (r1, r2, what) in &ratios {
        // The ratio tends to 4 as h → 0; at 4 mm the h⁴ term still shows, so the second is closer.
        assert!((2.5..=6.0).contains(r2), "{what}: error ratio {r2} between h = 2 and 1 mm (expected ≈ 4)");
        if (3.5..=4.5).contains(r2) && (r1 - 4.0).abs() >= (r2 - 4.0).abs() - 0.05 {
            good += 1;
        }
    }
    assert!(good * 10 >= ratios.len() * 9, "{good} of {} converge as h²", ratios.len());
}

/// The design with one coordinate moved, through the library (for the table test below).
fn moved(design: &Design, c: &Coordinate, dx: f64) -> Design {
    let x = sensitivity::get(design, c).unwrap();
    sensitivity::with_coordinate(design, c, x + dx).unwrap()
}

#[test]
fn the_table_lists_every_point_axis_and_quantity_in_file_order() {
    let out = wishbone(&["sensitivity", "designs/fsae-front.yaml"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("point,axis,quantity,unit,per_mm"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let points = [
        "upper_front",
        "upper_rear",
        "upper_ball",
        "lower_front",
        "lower_rear",
        "lower_ball",
        "tie_rod_inner",
        "tie_rod_outer",
        "wheel.center",
        "actuation.rod_outer",
        "actuation.rocker_axis[0]",
        "actuation.rocker_axis[1]",
        "actuation.rocker_rod",
        "actuation.rocker_damper",
        "actuation.damper_chassis",
        "actuation.anti_roll_bar.link_outer",
        "actuation.anti_roll_bar.lever_axis[0]",
        "actuation.anti_roll_bar.lever_axis[1]",
        "actuation.anti_roll_bar.lever_end",
    ];
    let quantities = [
        "camber_gain_deg_per_mm",
        "bump_steer_deg_per_mm",
        "roll_center_z_mm",
        "caster_deg",
        "kpi_deg",
        "scrub_radius_mm",
        "trail_mm",
        "kingpin_offset_wc_mm",
        "anti_dive_pct",
        "ackermann_pct",
        "steer_ratio_deg_per_mm",
        "motion_ratio",
        "arb_lever_rate_deg_per_mm",
    ];
    assert_eq!(rows.len(), points.len() * 3 * quantities.len());
    let mut i = 0;
    for p in points {
        for a in ["x", "y", "z"] {
            for q in quantities {
                assert_eq!((rows[i][0], rows[i][1], rows[i][2]), (p, a, q), "row {i}");
                let v: f64 = rows[i][4].parse().unwrap_or_else(|_| panic!("row {i}: {:?}", rows[i]));
                assert!(v.is_finite());
                i += 1;
            }
        }
    }
    assert_eq!(rows[0][3], "(deg/mm)/mm");
    // A row's number is the derivative: moving that coordinate by 0.01 mm changes the quantity by
    // about 0.01 × per_mm.
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let c = Coordinate { point: "tie_rod_inner".into(), axis: 2 };
    let row = rows.iter().find(|r| r[0] == "tie_rod_inner" && r[1] == "z" && r[2] == "bump_steer_deg_per_mm").unwrap();
    let per_mm: f64 = row[4].parse().unwrap();
    let q = |d: &Design| {
        let corner = wishbone::Corner::new(d).unwrap();
        corner.metrics(corner.design_pose()).bump_steer_deg_per_mm
    };
    let slope = (q(&moved(&design, &c, 0.01)) - q(&moved(&design, &c, -0.01))) / 0.02;
    assert!((slope - per_mm).abs() <= 1e-6 * per_mm.abs(), "{slope} vs {per_mm}");
}

#[test]
fn json_has_the_same_rows_and_a_rear_corner_its_own_quantities() {
    let csv = stdout(&wishbone(&["sensitivity", "designs/fsae-rear.yaml"]));
    let out = wishbone(&["sensitivity", "designs/fsae-rear.yaml", "--format", "json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let arr = json.as_array().unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(arr.len(), rows.len());
    for (o, line) in arr.iter().zip(&rows) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(o["point"], f[0]);
        assert_eq!(o["axis"], f[1]);
        assert_eq!(o["quantity"], f[2]);
        assert_eq!(o["unit"], f[3]);
        // (serde_json's float parsing may be off by an ulp: compare to a few.)
        let (a, b) = (o["per_mm"].as_f64().unwrap(), f[4].parse::<f64>().unwrap());
        assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{a} vs {b}");
    }
    let names: std::collections::BTreeSet<&str> = arr.iter().map(|o| o["quantity"].as_str().unwrap()).collect();
    assert!(names.contains("anti_squat_pct"));
    for absent in ["anti_dive_pct", "ackermann_pct", "steer_ratio_deg_per_mm"] {
        assert!(!names.contains(absent), "a rear corner has no {absent}");
    }
    // The same inputs give the same bytes.
    assert_eq!(stdout(&wishbone(&["sensitivity", "designs/fsae-rear.yaml", "--format", "json"])), stdout(&out));
}

#[test]
fn a_move_that_breaks_the_linkage_is_empty() {
    // The sample with its bump travel 0.2 mm short of the linkage's reach: a 1 mm move of a point
    // that shortens the reach leaves the moved design unable to reach its own sweep.
    let (_, corner) = load(&root().join("designs/fsae-front.yaml"));
    let (_, reach) = corner.at_rack(0.0).unwrap().travel_range();
    let yaml = crate::support::sample_yaml()
        .replace("travel: { bump: 30, droop: 30 }", &format!("travel: {{ bump: {}, droop: 30 }}", reach - 0.2));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edge.yaml");
    std::fs::write(&path, &yaml).unwrap();
    let (design, _) = load(&path);
    let rows = sensitivity::sensitivities(&design);
    let empty: Vec<String> = rows.iter().filter(|r| r.per_mm.is_none()).map(|r| r.coordinate.label()).collect();
    assert!(!empty.is_empty(), "no move reaches past the edge");
    assert!(rows.iter().filter(|r| r.per_mm.is_some()).count() > rows.len() / 3, "{empty:?}");
    // A move that breaks at 1 mm empties every quantity of its coordinate, not only those whose
    // table starts at a longer step (ackermann_pct, 4 mm).
    let every_row_empty = |label: &String| rows.iter().filter(|r| &r.coordinate.label() == label).all(|r| r.per_mm.is_none());
    assert!(empty.iter().any(every_row_empty), "no coordinate is empty in every quantity: {empty:?}");
    // In the table: an empty cell in CSV, null in JSON, on the same rows.
    let csv = stdout(&wishbone(&["sensitivity", path.to_str().unwrap()]));
    let json: serde_json::Value =
        serde_json::from_str(&stdout(&wishbone(&["sensitivity", path.to_str().unwrap(), "--format", "json"]))).unwrap();
    for ((line, o), r) in csv.lines().skip(1).zip(json.as_array().unwrap()).zip(&rows) {
        assert_eq!(line.ends_with(','), r.per_mm.is_none(), "{line}");
        assert_eq!(o["per_mm"].is_null(), r.per_mm.is_none(), "{o}");
    }
}

/// Every step of every table checked for reach, as the table's definition has it: the reference
/// for [`sensitivity::sensitivities`], which checks fewer.
fn every_step_checked(design: &Design) -> Vec<Option<f64>> {
    let qs = sensitivity::quantities(design);
    let mut out = Vec::new();
    for c in sensitivity::coordinates(design) {
        for (j, q) in qs.iter().enumerate() {
            let h0 = sensitivity::step_mm(q);
            let d: Option<Vec<f64>> =
                (0..sensitivity::LEVELS).map(|k| sensitivity::central_difference(design, &c, h0 / (1u32 << k) as f64, &qs)[j]).collect();
            out.push(d.map(|d| sensitivity::richardson(&d).0).filter(|v| v.is_finite()));
        }
    }
    out
}

/// The table checks only its longest moves for reach (the shorter ones lie between), but a design
/// within `EDGE_MM` of its travel reach has every move checked, where the reach's own noise can
/// let a longer move pass and a shorter one fail: the same values as checking every step, near
/// the edge (0.01 mm inside the droop reach, where the shortcut alone gave a dozen values that
/// should be empty) and clear of it. Fails without the edge rule.
#[test]
fn the_table_equals_checking_every_step_near_the_travel_edge() {
    let (_, corner) = load(&root().join("designs/fsae-front.yaml"));
    let (droop_reach, _) = corner.at_rack(0.0).unwrap().travel_range();
    let dir = tempfile::tempdir().unwrap();
    for (name, droop) in [("edge", -droop_reach - 0.01), ("clear", 30.0)] {
        let yaml =
            crate::support::sample_yaml().replace("travel: { bump: 30, droop: 30 }", &format!("travel: {{ bump: 30, droop: {droop} }}"));
        let path = dir.path().join(format!("{name}.yaml"));
        std::fs::write(&path, &yaml).unwrap();
        let (design, _) = load(&path);
        let got: Vec<Option<f64>> = sensitivity::sensitivities(&design).iter().map(|r| r.per_mm).collect();
        let want = every_step_checked(&design);
        let differ: Vec<usize> = (0..want.len()).filter(|&i| got[i].map(f64::to_bits) != want[i].map(f64::to_bits)).collect();
        assert!(
            differ.is_empty(),
            "{name}: {} of {} rows differ, e.g. row {:?}: {:?} vs {:?}",
            differ.len(),
            want.len(),
            differ.first(),
            differ.first().map(|&i| got[i]),
            differ.first().map(|&i| want[i])
        );
    }
}

#[test]
fn a_bad_file_is_exit_2() {
    let out = wishbone(&["sensitivity", "tests/data/bad/actuation-missing-key.yaml"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("actuation-missing-key.yaml"));
}

#[test]
fn the_report_says_what_moves_what() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let o = wishbone(&["report", "designs/fsae-front.yaml", "--no-3d", "--quiet", "-o", out.to_str().unwrap()]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("<h2>What moves what</h2>"));
    let png = image::open(out.join("charts/what-moves-what.png")).unwrap();
    // Drawn at the 520 px the page shows it at, 18 px a coordinate row.
    assert!(png.width() == 520 && png.height() >= 800, "{} × {}", png.width(), png.height());
    // The strongest lever of each quantity is the largest |per_mm| of the table.
    let csv = stdout(&wishbone(&["sensitivity", "designs/fsae-front.yaml"]));
    let mut best: BTreeMap<String, (f64, String, String)> = BTreeMap::new();
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let v: f64 = f[4].parse().unwrap();
        let e = best.entry(f[2].to_string()).or_insert((0.0, String::new(), String::new()));
        if v.abs() > e.0.abs() {
            *e = (v, f[0].to_string(), f[1].to_string());
        }
    }
    let section = &page[page.find("id=\"what-moves-what\"").unwrap()..];
    for (q, (v, point, axis)) in &best {
        let verb = match axis.as_str() {
            "x" => format!("move {point} forward"),
            "y" => format!("move {point} outboard"),
            _ => format!("raise {point}"),
        };
        let row = section.split("<tr>").find(|r| r.contains(&format!("<code>{q}</code>"))).unwrap_or_else(|| panic!("no row for {q}"));
        let first = row.split("<td>").nth(2).unwrap();
        let sign = if *v < 0.0 { "−" } else { "+" };
        assert!(first.starts_with(&format!("{verb} by 1 mm → {sign}")), "{q}: {first}");
    }
    assert!(section.contains("raise tie_rod_inner by 1 mm → +0.00237 °&#x2f;mm per mm"), "bump steer's lever");
}
