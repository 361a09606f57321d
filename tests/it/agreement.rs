//! Every docs/columns.md column against the independent Newton solver (tests/it/reference.rs), over a
//! travel × rack grid for every bundled design, each column to a tolerance of its own: a hundred
//! times the worst disagreement measured on that grid ([`MEASURED`]).

use crate::reference;
use crate::support::{agreement_tolerance, bundled_designs, load, to_ref};
use std::collections::BTreeMap;
use wishbone::columns::Kind;
use wishbone::sweep::{linspace, Sweep};

/// The worst disagreement of each column with the reference, measured over the grid of
/// `every_column_matches_the_newton_solution_on_a_grid` (every bundled design and
/// [`parallel_arms`]; the test prints them: `cargo test --release --test it --
/// every_column_matches --nocapture`), rounded up to two figures: mm or degrees for positions and
/// angles, the component for directions, relative (see [`disagreement`]) for derivative columns.
/// The reference's derivatives are exact (the implicit-function theorem on its Newton Jacobian),
/// so the derivative columns agree as well as the positions do, to rounding: 1e-13 to 1e-15,
/// where docs/columns.md's 1e-4 relative let a gain off by 2e-5 pass. The one exception is Ackermann at
/// rack 0, a limit the reference takes by Richardson extrapolation of differences of its exact δ′
/// (steps 1 and 0.5 mm), good to about 1e-7; it is its own row. Columns measured as exact (the
/// inputs, the rack-shifted inner tie-rod point) get an ulp-sized floor.
const MEASURED: &[(&str, f64)] = &[
    ("travel_mm", 1.2e-13),
    ("rack_mm", 0.0),
    ("lambda_deg", 2.9e-14),
    ("tau_deg", 6.3e-14),
    ("rho_deg", 2.3e-13),
    ("wheel_center_x_mm", 4.6e-13),
    ("wheel_center_y_mm", 4.6e-13),
    ("wheel_center_z_mm", 1.2e-13),
    ("camber_deg", 6.8e-14),
    ("toe_deg", 2.3e-13),
    ("steer_deg", 2.3e-13),
    ("caster_deg", 1.2e-13),
    ("kpi_deg", 6.3e-14),
    ("scrub_radius_mm", 3.3e-13),
    ("trail_mm", 8.5e-13),
    ("trail_normal_mm", 8.5e-13),
    ("contact_x_mm", 4.6e-13),
    ("contact_y_mm", 4.6e-13),
    ("contact_z_mm", 1.5e-13),
    ("kingpin_offset_wc_mm", 2.5e-13),
    ("half_track_change_mm", 4.6e-13),
    ("wheelbase_change_mm", 6.9e-13),
    ("camber_gain_deg_per_mm", 1.6e-13),
    ("bump_steer_deg_per_mm", 2.0e-13),
    ("roll_center_z_mm", 2.2e-13),
    ("roll_center_geometric_z_mm", 3.7e-13),
    ("anti_dive_pct", 4.8e-14),
    ("anti_squat_pct", 6.4e-15),
    ("ackermann_pct", 2.9e-12),
    ("ackermann_pct at rack 0", 5.5e-8),
    ("steer_ratio_deg_per_mm", 1.7e-15),
    ("fv_ic_y_mm", 3.6e-14),
    ("fv_ic_z_mm", 4.4e-14),
    ("fvsa_mm", 3.7e-14),
    ("sv_ic_x_mm", 1.3e-13),
    ("sv_ic_z_mm", 1.4e-13),
    ("svsa_mm", 1.3e-13),
    ("toe_mm", 1.8e-12),
    ("anti_lift_pct", 6.2e-15),
    ("spin_axis_x", 3.8e-15),
    ("spin_axis_y", 8.9e-16),
    ("spin_axis_z", 1.2e-15),
    ("upper_ball_x_mm", 2.3e-13),
    ("upper_ball_y_mm", 2.3e-13),
    ("upper_ball_z_mm", 2.9e-13),
    ("lower_ball_x_mm", 2.3e-13),
    ("lower_ball_y_mm", 2.3e-13),
    ("lower_ball_z_mm", 1.5e-13),
    ("tie_rod_outer_x_mm", 4.6e-13),
    ("tie_rod_outer_y_mm", 2.3e-13),
    ("tie_rod_outer_z_mm", 2.3e-13),
    ("tie_rod_inner_x_mm", 0.0),
    ("tie_rod_inner_y_mm", 0.0),
    ("tie_rod_inner_z_mm", 0.0),
];

/// The row of [`MEASURED`] a value of column `name` at `rack` is held to.
fn row_of(name: &str, rack: f64) -> String {
    if name == "ackermann_pct" && rack == 0.0 {
        format!("{name} at rack 0")
    } else {
        name.to_string()
    }
}

/// The tolerance of `row`: a hundred times its measured worst (see `support::agreement_tolerance`).
fn tolerance(row: &str) -> f64 {
    agreement_tolerance(MEASURED, row)
}

/// How far `ours` is from the reference's `theirs` for the column `name`, in the units of
/// [`MEASURED`].
fn disagreement(name: &str, ours: f64, theirs: f64) -> f64 {
    let column = wishbone::columns::by_name(name).unwrap_or_else(|| panic!("{name} is not a column"));
    match column.kind {
        // Relative, to at least a small value of the column: 1 mm of roll-centre height or 1 % (a
        // height that crosses zero, as the parallel arms' does, is held to 1e-13 mm, not 1e-13 of
        // itself), 1e-3 deg/mm of a gain.
        Kind::Derivative => (ours - theirs).abs() / theirs.abs().max(if matches!(column.unit, "mm" | "%") { 1.0 } else { 1e-3 }),
        _ if name == "rho_deg" => ((ours - theirs + 180.0).rem_euclid(360.0) - 180.0).abs(),
        _ => (ours - theirs).abs(),
    }
}

/// The sample's linkage with equal and parallel arms (the upper arm is the lower one 220 mm
/// higher): a parallelogram in every view, so the arms stay parallel in front view at every pose
/// and the geometric roll centre is the line through the contact point along them (the instant
/// centre at infinity), a branch no bundled design reaches.
pub fn parallel_arms() -> (std::path::PathBuf, wishbone::Design, wishbone::Corner) {
    let text = crate::support::without_actuation(&crate::support::sample_yaml())
        .replace("upper_front:   [130, 250, 300]", "upper_front:   [150, 200, 330]")
        .replace("upper_rear:    [-130, 250, 310]", "upper_rear:    [-150, 200, 330]")
        .replace("upper_ball:    [-10, 545, 340]", "upper_ball:    [0, 565, 340]")
        .replace("lower_rear:    [-150, 200, 120]", "lower_rear:    [-150, 200, 110]");
    assert!(text.contains("lower_front:   [150, 200, 110]") && text.contains("lower_ball:    [0, 565, 120]"), "the sample changed");
    let (design, corner) = crate::support::parse(&text);
    ("parallel arms (the sample's, edited)".into(), design, corner)
}

#[test]
fn every_column_matches_the_newton_solution_on_a_grid() {
    // Per row of MEASURED: the worst disagreement, and where.
    let mut worst: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut empty = std::collections::BTreeSet::new();
    let designs = bundled_designs().into_iter().map(|p| {
        let (d, c) = load(&p);
        (p, d, c)
    });
    for (path, design, corner) in designs.chain([parallel_arms()]) {
        let r = to_ref(&design);
        let travels = linspace(-design.travel.droop, design.travel.bump, 7);
        let racks = match design.rack {
            Some(rk) => vec![rk.min * 2.0 / 3.0, rk.min / 3.0, 0.0, rk.max / 3.0, rk.max * 2.0 / 3.0],
            None => vec![0.0],
        };
        let sweep = Sweep::run(&corner, &travels, &racks).unwrap();
        assert_eq!(sweep.rows.len(), travels.len() * racks.len());
        for m in &sweep.rows {
            let q = reference::quantities(&r, m.travel_mm, m.rack_mm)
                .unwrap_or_else(|| panic!("{}: reference cannot reach travel {} rack {}", path.display(), m.travel_mm, m.rack_mm));
            for c in &sweep.columns {
                if crate::actuation::COLUMNS.contains(&c.name) || crate::packaging::COLUMNS.contains(&c.name) || c.name.starts_with("arb_")
                {
                    continue; // docs/actuation.md (the bar: arb_columns.rs), docs/packaging.md: checked against their own references
                }
                let at = format!("{} travel {} rack {}", path.display(), m.travel_mm, m.rack_mm);
                // Empty (an instant centre at infinity) exactly where the reference's is.
                let (ours, theirs) = match (c.value(m), q.get(c.name)) {
                    (Some(ours), Some(theirs)) => (ours, *theirs),
                    (None, None) if EMPTY_AT_INFINITY.contains(&c.name) => {
                        empty.insert(c.name);
                        continue;
                    }
                    (ours, theirs) => panic!("{at}: {}: closed form {ours:?}, reference {theirs:?}", c.name),
                };
                let (row, err) = (row_of(c.name, m.rack_mm), disagreement(c.name, ours, theirs));
                let tol = tolerance(&row);
                assert!(err <= tol, "{at}: {}: closed form {ours}, Newton {theirs} (error {err:e}, tolerance {tol:e})", c.name);
                let w = worst.entry(row).or_default();
                if err > w.0 || w.1.is_empty() {
                    *w = (err, at);
                }
            }
        }
    }
    // The numbers MEASURED holds, to re-measure after a change to either solver.
    for (row, (err, at)) in &worst {
        eprintln!("{row:<28} worst {err:.2e} (tolerance {:.0e}) at {at}", tolerance(row));
    }
    let missing: Vec<_> = MEASURED.iter().filter(|m| !worst.contains_key(m.0)).map(|m| m.0).collect();
    assert!(missing.is_empty(), "MEASURED has rows no design reaches: {missing:?}");
    // The parallel arms turn in neither view: their instant centres are at infinity.
    assert_eq!(empty.into_iter().collect::<Vec<_>>(), EMPTY_AT_INFINITY, "the empty branch of the instant centres");
}

/// The columns that are empty where the knuckle does not turn in their view (docs/columns.md): the
/// grid reaches that branch with [`parallel_arms`], a parallelogram in front and side view.
const EMPTY_AT_INFINITY: [&str; 6] = ["fv_ic_y_mm", "fv_ic_z_mm", "fvsa_mm", "sv_ic_x_mm", "sv_ic_z_mm", "svsa_mm"];

/// The acceptance command: 21 poses, every column, matching the Newton solution.
#[test]
fn sweep_command_prints_every_column_for_21_poses() {
    let out = crate::support::wishbone(&["sweep", "designs/fsae-front.yaml", "--travel", "-30:30:7", "--rack", "-20,0,20"]);
    assert_eq!(out.status.code(), Some(0), "{}", crate::support::stderr(&out));
    let text = crate::support::stdout(&out);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for name in [
        "travel_mm",
        "rack_mm",
        "lambda_deg",
        "tau_deg",
        "rho_deg",
        "wheel_center_x_mm",
        "wheel_center_y_mm",
        "wheel_center_z_mm",
        "camber_deg",
        "toe_deg",
        "steer_deg",
        "caster_deg",
        "kpi_deg",
        "scrub_radius_mm",
        "trail_mm",
        "contact_x_mm",
        "contact_y_mm",
        "contact_z_mm",
        "kingpin_offset_wc_mm",
        "camber_gain_deg_per_mm",
        "bump_steer_deg_per_mm",
        "roll_center_z_mm",
        "roll_center_geometric_z_mm",
        "anti_dive_pct",
        "ackermann_pct",
    ] {
        assert!(header.contains(&name), "missing column {name}");
    }
    // The part names (docs/columns.md) are text: NaN here, and not compared below.
    let text = |j: usize| crate::packaging::TEXT_COLUMNS.contains(&header[j]);
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').enumerate().map(|(j, v)| if text(j) { f64::NAN } else { v.parse().unwrap() }).collect()).collect();
    assert_eq!(rows.len(), 21);
    // Ordered by rack, then travel.
    let (ti, ri) = (0, 1);
    for w in rows.windows(2) {
        assert!(w[0][ri] < w[1][ri] || (w[0][ri] == w[1][ri] && w[0][ti] < w[1][ti]));
    }
    let (design, _) = load(&crate::support::root().join("designs/fsae-front.yaml"));
    let r = to_ref(&design);
    for row in &rows {
        let q = reference::quantities(&r, row[ti], row[ri]).unwrap();
        for (name, v) in header.iter().zip(row) {
            if crate::actuation::COLUMNS.contains(name)
                || crate::packaging::COLUMNS.contains(name)
                || crate::packaging::TEXT_COLUMNS.contains(name)
                || name.starts_with("arb_")
            {
                continue; // docs/actuation.md, docs/packaging.md: checked in actuation.rs, packaging.rs
            }
            // The CSV's numbers are the shortest that read back to the same f64: the library's.
            let want = q[name];
            let (err, tol) = (disagreement(name, *v, want), tolerance(&row_of(name, row[ri])));
            assert!(err <= tol, "{name} at travel {} rack {}: {v} vs {want} (error {err:e}, tolerance {tol:e})", row[ti], row[ri]);
        }
    }
}

/// The exact second derivatives along the rack (the acceleration analysis, which gives Ackermann's
/// rack-0 limit) against the Newton solution: the spin axis's a″ and the steer's δ″ by
/// Richardson-extrapolated central differences of the reference's poses and of its exact δ′, at
/// steps small enough that their truncation (O(h⁴)) is far below the tolerance.
#[test]
fn second_derivatives_along_the_rack_match_the_newton_solution() {
    use wishbone::kinematics::velocity::toe_curvature_deg;
    let mut worst = (0.0f64, String::new());
    let mut worst_a = 0.0f64;
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let Some(rk) = design.rack else { continue };
        let r = to_ref(&design);
        for travel in linspace(-design.travel.droop, design.travel.bump, 5) {
            for rack in [0.0, rk.max / 2.0, rk.min / 3.0] {
                let pose = corner.pose_at_travel(travel, rack).unwrap();
                let (rates, curvature) = corner.rates_along_rack(&pose).unwrap();
                let a = pose.spin_axis.into_inner();
                let da = rates.rack.direction(&a);
                let dda = curvature.direction(&rates.rack, &a);
                let p0 = reference::solve_pose(&r, travel, rack).unwrap();
                let at = |h: f64| reference::solve_pose_from(&r, &p0, travel, rack + h).unwrap();
                // a″ by the second central difference, extrapolated.
                let second = |h: f64| {
                    let (p, m) = (at(h), at(-h));
                    [0, 1, 2].map(|i| (p.spin_axis[i] - 2.0 * p0.spin_axis[i] + m.spin_axis[i]) / (h * h))
                };
                let (s1, s2) = (second(0.5), second(0.25));
                let want_dda = [0, 1, 2].map(|i| (4.0 * s2[i] - s1[i]) / 3.0);
                let scale = dda.norm().max(1e-9);
                for i in 0..3 {
                    let e = (dda[i] - want_dda[i]).abs() / scale;
                    worst_a = worst_a.max(e);
                    // Measured worst 8.3e-10 (the differences' O(h⁴) truncation): 5e-9, not the 1e-7 it was.
                    assert!(
                        e <= 5e-9,
                        "{}: a″[{i}] at travel {travel} rack {rack}: {} vs {} (rel {e:e})",
                        path.display(),
                        dda[i],
                        want_dda[i]
                    );
                }
                // δ″ = −toe″ by central differences of the reference's exact δ′, extrapolated.
                let d1 = |h: f64| {
                    let (p, m) = (at(h), at(-h));
                    (reference::steer_rate_rack(&r, &p).unwrap() - reference::steer_rate_rack(&r, &m).unwrap()) / (2.0 * h)
                };
                let want = (4.0 * d1(0.25) - d1(0.5)) / 3.0;
                let ours = -toe_curvature_deg(&a, &da, &dda).to_radians();
                let e = (ours - want).abs() / want.abs().max(1e-9);
                // Measured worst 3.4e-9 (fsae-front at travel −30): 2e-8, not the 1e-7 it was.
                assert!(e <= 2e-8, "{}: δ″ at travel {travel} rack {rack}: {ours} vs {want} (rel {e:e})", path.display());
                if e > worst.0 {
                    worst = (e, format!("{} δ″ at travel {travel} rack {rack}", path.display()));
                }
                // Ackermann's rack-0 limit is built from them: against the reference's own limit
                // (Richardson on steps of 1 and 0.5 mm), to the tolerance MEASURED gives it.
                if rack == 0.0 && design.vehicle.is_some() {
                    let ours = corner.metrics(&pose).ackermann_pct.unwrap();
                    let theirs = reference::ackermann_pct(&r, travel, 0.0).unwrap();
                    let (e, tol) = (disagreement("ackermann_pct", ours, theirs), tolerance("ackermann_pct at rack 0"));
                    assert!(e <= tol, "{}: ackermann_pct at travel {travel} rack 0: {ours} vs {theirs} (rel {e:e})", path.display());
                }
            }
        }
    }
    eprintln!("worst δ″ error {:e} ({}), worst a″ error {worst_a:e}", worst.0, worst.1);
}
