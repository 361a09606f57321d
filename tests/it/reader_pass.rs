//! Small defects of issue 25's reader pass: the sheet's key metrics cut under its charts, the
//! per-unit digits (`mm/deg`, `wishbone check`'s table) and the unit cell of a dimensionless ratio.

use crate::steer_charts::{row_cells, section};
use crate::support::{load, root, stdout, wishbone};
use std::path::Path;

/// The sheet's key metrics end above its charts, every one of them shown, on every bundled design
/// and with a baseline (issue 25: road-front's last rows were drawn under the charts). Seen failing
/// with the targets table at its old seven lines.
#[test]
fn the_sheet_shows_every_key_metric_above_its_charts() {
    let analysis = |path: &Path| {
        let (design, corner) = load(path);
        let travel = wishbone::sweep::Sweep::travel(&corner, &design).unwrap();
        let rack = wishbone::sweep::Sweep::rack(&corner, &design).transpose().unwrap();
        wishbone::report::analyse(&design, &corner, &travel, rack.as_ref()).unwrap()
    };
    let base = analysis(&root().join("designs/fsae-front.yaml"));
    for path in crate::support::bundled_designs() {
        let a = analysis(&path);
        let want = wishbone::report::KEY_METRICS.iter().filter(|&&k| a.quantity(k).is_some()).count();
        for b in [None, Some(&base)] {
            let (_, layout) = wishbone::report::sheet::compose_laid_out(&a, b, None, &[]).unwrap();
            assert_eq!(layout.metrics_shown, want, "{}: {layout:?}", path.display());
            assert!(layout.metrics_bottom <= layout.charts_top, "{}: {layout:?}", path.display());
        }
    }
}

/// Per-unit digits everywhere: `mm/deg` (the roll-centre migration) at four decimals on the page
/// and in summary.md alike; the motion ratio's unit cell says `–`, not nothing; `wishbone check`'s
/// table at the unit's digits, not six significant figures. Seen failing with `check` back on six
/// figures (there the unit test `check::tests` failed too) and with the unit cell empty.
#[test]
fn rates_ratios_and_check_use_the_unit_digits() {
    let t = tempfile::Builder::new().prefix("wishbone-digits-").tempdir().unwrap();
    let dir = t.path().join("r");
    let o = wishbone(&["report", "designs/fsae-front.yaml", "--no-3d", "--quiet", "-o", dir.to_str().unwrap()]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", crate::support::stderr(&o));
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    let roll = section(&html, "charts-axle-roll");
    for label in ["Roll-centre migration, lateral", "Roll-centre migration, vertical"] {
        let row = row_cells(roll, label);
        assert_eq!(row[1], "mm/deg");
        assert_eq!(row[2].split_once('.').map(|(_, d)| d.len()), Some(4), "{label}: {}", row[2]);
        let md_row = md.lines().find(|l| l.starts_with(&format!("| {label} |"))).unwrap();
        assert!(
            md_row.contains(&format!("| {} |", row[2].replace('-', "\\-").replace('.', "\\.")))
                || md_row.contains(&format!("| {} |", row[2])),
            "{md_row} vs {}",
            row[2]
        );
    }
    // The appendix's motion-ratio row and summary.md's spring table: a dimensionless unit reads `–`.
    let mr = row_cells(&html, "Motion ratio (damper &#x2f; wheel)");
    assert_eq!(mr[2], "–", "{mr:?}");
    let md_mr = md.lines().find(|l| l.starts_with("| Motion ratio (damper / wheel) |")).unwrap();
    assert!(md_mr.ends_with(" – |"), "{md_mr}");

    let check = stdout(&wishbone(&["check", "designs/fsae-front.yaml"]));
    let value = |name: &str| {
        let line = check.lines().find(|l| l.split_whitespace().next() == Some(name)).unwrap_or_else(|| panic!("{name}\n{check}"));
        line.split_whitespace().nth(1).unwrap().to_string()
    };
    for (name, decimals) in [("camber_deg", 3), ("toe_mm", 2), ("camber_gain_deg_per_mm", 4), ("motion_ratio", 4), ("anti_dive_pct", 1)] {
        let v = value(name);
        assert_eq!(v.split_once('.').map(|(_, d)| d.len()), Some(decimals), "{name}: {v}");
    }
    assert_eq!(value("camber_deg"), "-1.500");
}
