//! The anti-roll bar's columns (docs/columns.md): `arb_lever_deg` and `arb_lever_rate_deg_per_mm` in
//! `sweep` and `check`, `arb_twist_deg` in `roll`, against the independent reference of
//! `reference_arb.rs`, and absent for a design without a bar.

use crate::reference_actuation as refact;
use crate::reference_arb::{lever, lever_rate, right_lever, to_ref_bar, CAR_FRONT};
use crate::support::{load, root, stderr, stdout, to_ref, wishbone};

/// The CSV that `wishbone args…` writes: header and rows of numbers (empty cells `None`).
fn csv(args: &[&str]) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let o = wishbone(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().ok()).collect()).collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn the_sweep_and_roll_columns_are_the_reference_lever_and_twist() {
    let (design, _) = load(&root().join(CAR_FRONT));
    let (r, a, b) = (to_ref(&design), refact::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
    let (h, rows) = csv(&["sweep", CAR_FRONT, "--travel", "-25,0,10,30", "--rack", "0,12"]);
    let (t, rk, beta, rate) = (col(&h, "travel_mm"), col(&h, "rack_mm"), col(&h, "arb_lever_deg"), col(&h, "arb_lever_rate_deg_per_mm"));
    assert_eq!(rows.len(), 8);
    for row in &rows {
        let (travel, rack) = (row[t].unwrap(), row[rk].unwrap());
        let want = lever(&r, &a, &b, travel, rack).unwrap().beta.to_degrees();
        assert!((row[beta].unwrap() - want).abs() < 1e-9, "travel {travel} rack {rack}: β {:?} vs {want}", row[beta]);
        let want = lever_rate(&r, &a, &b, travel, rack).unwrap().to_degrees();
        assert!((row[rate].unwrap() - want).abs() < 1e-6 * want.abs(), "travel {travel} rack {rack}: β' {:?} vs {want}", row[rate]);
    }
    let (h, rows) = csv(&["roll", CAR_FRONT, "--roll", "-2,0,1.5"]);
    assert_eq!(h.last().map(String::as_str), Some("arb_twist_deg"), "after the roll columns");
    let (tl, tr, psi) = (col(&h, "travel_left_mm"), col(&h, "travel_right_mm"), col(&h, "arb_twist_deg"));
    for row in &rows {
        let want =
            (lever(&r, &a, &b, row[tl].unwrap(), 0.0).unwrap().beta - right_lever(&r, &a, &b, row[tr].unwrap(), 0.0).unwrap()).to_degrees();
        assert!((row[psi].unwrap() - want).abs() < 1e-9, "ψ {:?} vs {want}", row[psi]);
    }
    assert_eq!(rows[1][psi], Some(0.0), "no twist at roll 0");
    // `check` prints both at design, to the unit's digits (the sweep's CSV above has them in full).
    let check = stdout(&wishbone(&["check", CAR_FRONT]));
    assert!(check.lines().any(|l| l.trim_start().starts_with("arb_lever_rate_deg_per_mm") && l.contains("-0.1054 deg/mm")), "{check}");
}

#[test]
fn a_design_without_a_bar_has_none_of_its_columns() {
    let (h, _) = csv(&["sweep", "designs/road-front.yaml", "--travel", "0"]);
    assert!(!h.iter().any(|c| c.starts_with("arb_")), "{h:?}");
    let (h, _) = csv(&["roll", "designs/road-front.yaml", "--roll", "1"]);
    assert!(!h.iter().any(|c| c.starts_with("arb_")), "{h:?}");
    // And a target on one names what is missing.
    let text =
        std::fs::read_to_string(root().join("designs/road-front.yaml")).unwrap().replace("targets:", "targets:\n  arb_lever_deg: [-1, 1]");
    let t = tempfile::tempdir().unwrap();
    let path = t.path().join("no-bar.yaml");
    std::fs::write(&path, text).unwrap();
    let o = wishbone(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("anti_roll_bar"), "{}", stderr(&o));
}
