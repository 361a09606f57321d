//! Every SPEC §3 column against the independent Newton solver (tests/it/reference.rs), over a
//! travel × rack grid for every bundled design: positions and angles to 1e-6 mm / 1e-6 deg,
//! derivative columns to 1e-4 relative.

use crate::reference;
use crate::support::{bundled_designs, load, to_ref};
use wishbone::columns::Kind;
use wishbone::sweep::{linspace, Sweep};

#[test]
fn every_column_matches_the_newton_solution_on_a_grid() {
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let r = to_ref(&design);
        let travels = linspace(-design.travel.droop, design.travel.bump, 7);
        let racks = match design.rack {
            Some(rk) => vec![rk.min * 2.0 / 3.0, rk.min / 3.0, 0.0, rk.max / 3.0, rk.max * 2.0 / 3.0],
            None => vec![0.0],
        };
        let sweep = Sweep::run(&corner, &travels, &racks).unwrap();
        assert_eq!(sweep.rows.len(), travels.len() * racks.len());
        let mut worst: Vec<(f64, String)> = Vec::new();
        for m in &sweep.rows {
            let q = reference::quantities(&r, m.travel_mm, m.rack_mm)
                .unwrap_or_else(|| panic!("{}: reference cannot reach travel {} rack {}", path.display(), m.travel_mm, m.rack_mm));
            for c in &sweep.columns {
                if crate::actuation::COLUMNS.contains(&c.name) {
                    continue; // SPEC §5: checked against its own reference in actuation.rs
                }
                let ours = c.value(m).unwrap_or_else(|| panic!("{} has no value", c.name));
                let theirs = *q.get(c.name).unwrap_or_else(|| panic!("reference lacks column {}", c.name));
                let (err, ok) = match c.kind {
                    Kind::Derivative => {
                        let e = (ours - theirs).abs() / theirs.abs().max(1e-3);
                        (e, e <= 1e-4)
                    }
                    Kind::Direction => {
                        let e = (ours - theirs).abs();
                        (e, e <= 1e-9)
                    }
                    _ if c.name == "rho_deg" => {
                        let e = ((ours - theirs + 180.0).rem_euclid(360.0) - 180.0).abs();
                        (e, e <= 1e-6)
                    }
                    _ => {
                        let e = (ours - theirs).abs();
                        (e, e <= 1e-6)
                    }
                };
                assert!(
                    ok,
                    "{}: {} at travel {} rack {}: closed form {ours}, Newton {theirs} (error {err:e})",
                    path.display(),
                    c.name,
                    m.travel_mm,
                    m.rack_mm
                );
                worst.push((err, c.name.to_string()));
            }
        }
        worst.sort_by(|a, b| b.0.total_cmp(&a.0));
        eprintln!("{}: worst errors {:?}", path.display(), &worst[..3.min(worst.len())]);
    }
}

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
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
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
            if crate::actuation::COLUMNS.contains(name) {
                continue; // SPEC §5: checked in actuation.rs
            }
            let want = q[name];
            let tol = if name.contains("per_mm") || name.contains("pct") || *name == "roll_center_z_mm" {
                1e-4 * want.abs().max(1e-3)
            } else {
                1e-6
            };
            let diff = if *name == "rho_deg" { ((v - want + 180.0).rem_euclid(360.0) - 180.0).abs() } else { (v - want).abs() };
            assert!(diff <= tol, "{name} at travel {} rack {}: {v} vs {want}", row[ti], row[ri]);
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
                    assert!(
                        e <= 1e-7,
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
                assert!(e <= 1e-7, "{}: δ″ at travel {travel} rack {rack}: {ours} vs {want} (rel {e:e})", path.display());
                if e > worst.0 {
                    worst = (e, format!("{} δ″ at travel {travel} rack {rack}", path.display()));
                }
                // Ackermann's rack-0 limit is built from them: against the reference's own limit
                // (Richardson on steps of 1 and 0.5 mm, good to about 1e-6 relative).
                if rack == 0.0 && design.vehicle.is_some() {
                    let ours = corner.metrics(&pose).ackermann_pct.unwrap();
                    let theirs = reference::ackermann_pct(&r, travel, 0.0).unwrap();
                    let e = (ours - theirs).abs() / theirs.abs().max(1e-3);
                    assert!(e <= 1e-5, "{}: ackermann_pct at travel {travel} rack 0: {ours} vs {theirs} (rel {e:e})", path.display());
                }
            }
        }
    }
    eprintln!("worst δ″ error {:e} ({})", worst.0, worst.1);
}
