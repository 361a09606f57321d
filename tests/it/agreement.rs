//! Every SPEC §3 column against the independent Newton solver (tests/it/reference.rs), over a
//! travel × rack grid for every bundled design: positions and angles to 1e-6 mm / 1e-6 deg,
//! derivative columns to 1e-4 relative.

use crate::reference;
use crate::support::{bundled_designs, load, to_ref};
use wishbone::kinematics::columns::Kind;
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
