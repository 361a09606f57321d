//! Issue 25, item 5: the instant centres and swing arms, toe at the rim and anti-lift
//! (docs/columns.md). Their values are held to the Newton reference in agreement.rs; here:
//! how they hang together with the columns beside them, and the new key `vehicle.drive_front_fraction`.

use crate::support::{load, parse, root, sample_yaml, stderr, stdout, wishbone};
use wishbone::columns::Col;
use wishbone::sweep::{linspace, Sweep};

/// The sample with `drive_front_fraction: VALUE` in its vehicle section.
fn with_drive(value: &str) -> String {
    let sample = sample_yaml();
    let text =
        sample.replace("  brake_front_fraction: 0.65\n", &format!("  brake_front_fraction: 0.65\n  drive_front_fraction: {value}\n"));
    assert_ne!(text, sample, "the sample changed");
    text
}

/// The front-view instant centre lies on the line through C that gives the kinematic roll centre
/// (⟂ the contact point's velocity), and the swing arms are the instant centres' distances from C:
/// at every pose of every bundled design's travel × rack sweep.
#[test]
fn the_instant_centres_agree_with_the_roll_centre_and_the_swing_arms() {
    for path in crate::support::bundled_designs() {
        let (design, corner) = load(&path);
        let racks = design.rack.map_or(vec![0.0], |r| vec![r.min / 2.0, 0.0, r.max / 2.0]);
        let sweep = Sweep::run(&corner, &linspace(-design.travel.droop, design.travel.bump, 9), &racks).unwrap();
        for m in &sweep.rows {
            let get = |c: Col| m.get(c).unwrap_or_else(|| panic!("{}: {} empty", path.display(), c.name()));
            let (cy, cz, cx) = (get(Col::ContactY), get(Col::ContactZ), get(Col::ContactX));
            let (y, z) = (get(Col::FvIcY), get(Col::FvIcZ));
            // The line C → IC meets y = 0 at the roll centre's height above C_z.
            let rc = (z - cz) * (-cy) / (y - cy);
            let want = get(Col::RollCenterZ);
            assert!((rc - want).abs() <= 1e-9 * want.abs().max(1.0), "{}: {rc} vs roll_center_z_mm {want}", path.display());
            assert_eq!(get(Col::Fvsa), (y - cy).abs());
            assert_eq!(get(Col::Svsa), (get(Col::SvIcX) - cx).abs());
            // A swing arm is a real length here: the bundled designs turn in both views.
            assert!(get(Col::Fvsa) > 100.0 && get(Col::Svsa) > 100.0, "{}: {} {}", path.display(), get(Col::Fvsa), get(Col::Svsa));
        }
    }
}

/// toe_mm is toe_deg at the rim, D = packaging.rim_inner_diameter (docs/columns.md), or 2·radius for a
/// design without a packaging section: sign and size by hand on the sample. Fails with D = 2·radius
/// on the packaged design (the column before issue 24's fix).
#[test]
fn toe_at_the_rim_is_the_angle_across_the_wheel() {
    let (design, corner) = load(&root().join("designs/fsae-front.yaml"));
    let rim = design.packaging.expect("the bundled front design has a packaging section").rim_inner_diameter;
    assert!((rim - 2.0 * design.wheel.radius).abs() > 10.0, "the two diameters must differ for the test to tell them apart");
    for rack in [-20.0, 0.0, 20.0] {
        let m = corner.metrics_at(0.0, rack).unwrap();
        let toe = m.get(Col::Toe).unwrap();
        let mm = m.get(Col::ToeMm).unwrap();
        assert!((mm - rim * toe.to_radians().sin()).abs() < 1e-12, "rack {rack}: {mm} vs {toe} deg");
        assert_eq!(mm > 0.0, toe > 0.0, "rack {rack}: toe-in positive in both");
    }
    // Without a packaging section (the road design): the wheel's diameter.
    let (plain_design, plain) = load(&root().join("designs/road-front.yaml"));
    assert!(plain_design.packaging.is_none());
    let m = plain.metrics_at(0.0, 20.0).unwrap();
    let (toe, mm) = (m.get(Col::Toe).unwrap(), m.get(Col::ToeMm).unwrap());
    assert!((mm - 2.0 * plain_design.wheel.radius * toe.to_radians().sin()).abs() < 1e-12, "{mm} vs {toe} deg");
    // Steered either way, the rim moves by millimetres, opposite ways (the sample's toe at design is 0).
    let at = |rack: f64| corner.metrics_at(0.0, rack).unwrap().get(Col::ToeMm).unwrap();
    assert!(at(20.0) * at(-20.0) < 0.0 && at(20.0).abs() > 1.0 && at(-20.0).abs() > 1.0, "{} {}", at(20.0), at(-20.0));
}

/// anti_lift_pct is there only with `vehicle.drive_front_fraction`, on a front corner, and scales
/// with it; a target on it without the key is refused, naming the key.
#[test]
fn anti_lift_needs_the_drive_share_and_scales_with_it() {
    let (_, plain) = parse(&sample_yaml());
    assert_eq!(plain.metrics_at(10.0, 0.0).unwrap().get(Col::AntiLift), None);
    let (_, half) = parse(&with_drive("0.5"));
    let (_, all) = parse(&with_drive("1"));
    let h = half.metrics_at(10.0, 0.0).unwrap().get(Col::AntiLift).unwrap();
    let a = all.metrics_at(10.0, 0.0).unwrap().get(Col::AntiLift).unwrap();
    assert!(a.abs() > 1.0, "{a}");
    assert!((2.0 * h - a).abs() <= 1e-12 * a.abs(), "{h} {a}");

    let t = tempfile::Builder::new().prefix("wishbone-columns-").tempdir().unwrap();
    let file = t.path().join("d.yaml");
    let target = sample_yaml().replace("\n  camber_gain_deg_per_mm:", "\n  anti_lift_pct: [0, 50]\n  camber_gain_deg_per_mm:");
    assert_ne!(target, sample_yaml(), "the sample changed");
    std::fs::write(&file, target).unwrap();
    let o = wishbone(&["check", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stderr(&o).contains("no `vehicle.drive_front_fraction`"), "{}", stderr(&o));
    // With the key, the sweep writes the column.
    std::fs::write(&file, with_drive("0.3")).unwrap();
    let o = wishbone(&["sweep", file.to_str().unwrap(), "--travel", "-5,0,5"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).lines().next().unwrap().split(',').any(|c| c == "anti_lift_pct"));
}

/// A bad `vehicle.drive_front_fraction` is refused with exit 2, naming the file, line, column and
/// key, as `brake_front_fraction` is.
#[test]
fn a_bad_drive_share_is_refused_with_its_line() {
    let t = tempfile::Builder::new().prefix("wishbone-columns-").tempdir().unwrap();
    let file = t.path().join("d.yaml");
    let line = with_drive("0").lines().position(|l| l.contains("drive_front_fraction")).unwrap() + 1;
    for (value, phrase) in
        [("1.5", "must lie in [0, 1] (got 1.5)"), ("-0.1", "must lie in [0, 1] (got -0.1)"), (".nan", "not a finite number"), ("lots", "")]
    {
        std::fs::write(&file, with_drive(value)).unwrap();
        let o = wishbone(&["check", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{value}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(&format!("d.yaml:{line}:")), "{value}: {err}");
        assert!(err.contains("drive_front_fraction") && err.contains(phrase), "{value}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    for value in ["0", "1", "0.25"] {
        std::fs::write(&file, with_drive(value)).unwrap();
        let o = wishbone(&["check", file.to_str().unwrap()]);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{value}: {}", stderr(&o));
    }
}
