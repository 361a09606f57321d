//! Packaging (docs/packaging.md): the clearances at a pose against an independent brute force, the
//! worked example of docs/packaging.md, the worst over the domain against a dense grid, a designed
//! interference, the `surface` target scope gating `check`, and the section's validation.

use crate::support::{load, parse, root, wishbone};
use wishbone::kinematics::packaging::{worst_over, Domain};
use wishbone::math::{Point3, Real, Vector3};
use wishbone::Pose;

/// The sweep columns of docs/packaging.md: held to brute force here, not to the Newton reference.
pub const COLUMNS: [&str; 2] = ["wheel_clearance_mm", "link_clearance_mm"];

/// The sweep's text columns (docs/columns.md): names, not numbers.
pub const TEXT_COLUMNS: [&str; 2] = ["wheel_clearance_part", "link_clearance_parts"];

fn fixture() -> std::path::PathBuf {
    root().join("tests/data/packaging-front.yaml")
}

/// The wheel solid's signed distance from a point, written independently of the product: the
/// point's cylindrical coordinates by a cross product, then the nearest point of the meridian
/// rectangle by clamping (inside: the nearest side).
fn ring_distance(w: Point3, axis: Vector3, inner: Real, outer: Real, half: Real, p: Point3) -> Real {
    let v = p - w;
    let z = v.dot(&axis);
    let rho = axis.cross(&v).norm();
    let (cr, cz) = (rho.clamp(inner, outer), z.clamp(-half, half));
    if cr == rho && cz == z {
        -[rho - inner, outer - rho, z + half, half - z].into_iter().fold(Real::INFINITY, Real::min)
    } else {
        ((rho - cr).powi(2) + (z - cz).powi(2)).sqrt()
    }
}

fn point_segment(p: Point3, a: Point3, b: Point3) -> Real {
    let e = b - a;
    let t = ((p - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
    (p - (a + e * t)).norm()
}

/// Capsules (name, ends) and spheres (name, centre).
type Parts = (Vec<(&'static str, Point3, Point3)>, Vec<(&'static str, Point3)>);

/// The parts at a pose, written out from docs/packaging.md's list (not the product's): capsules by name,
/// spheres by joint key.
fn parts(design: &wishbone::Design, pose: &Pose) -> Parts {
    let h = &design.hardpoints;
    let mut caps = vec![
        ("upper_front_leg", h.upper_front, pose.upper_ball),
        ("upper_rear_leg", h.upper_rear, pose.upper_ball),
        ("lower_front_leg", h.lower_front, pose.lower_ball),
        ("lower_rear_leg", h.lower_rear, pose.lower_ball),
        ("tie_rod", pose.tie_rod_outer, pose.tie_rod_inner),
    ];
    let mut spheres = vec![
        ("upper_ball", pose.upper_ball),
        ("lower_ball", pose.lower_ball),
        ("tie_rod_outer", pose.tie_rod_outer),
        ("tie_rod_inner", pose.tie_rod_inner),
    ];
    if let (Some(a), Some(spec)) = (&pose.actuation, &design.actuation) {
        let rr = a.rocker_rod.expect("the fixture has a rocker");
        caps.push(("rod", a.part_joint, rr));
        caps.push(("damper", a.damper_end, spec.damper_chassis));
        spheres.extend([
            ("rod_outer", a.part_joint),
            ("rocker_rod", rr),
            ("rocker_damper", a.damper_end),
            ("damper_chassis", spec.damper_chassis),
        ]);
    }
    (caps, spheres)
}

/// Brute force: every capsule's axis sampled every `step` mm (the distance moves by at most half a
/// step between samples), every sphere exact; the link pairs of docs/packaging.md by sampling one
/// segment against the other exactly.
fn brute_force(design: &wishbone::Design, pose: &Pose, step: Real) -> ((Real, String), (Real, String)) {
    let p = design.packaging.unwrap();
    let (caps, spheres) = parts(design, pose);
    let (tube, ball) = (p.tubes / 2.0, p.ball_joints / 2.0);
    let ring = |q: Point3| {
        ring_distance(
            pose.wheel_center,
            pose.spin_axis.into_inner(),
            p.rim_inner_diameter / 2.0,
            p.tyre_diameter / 2.0,
            p.tyre_width / 2.0,
            q,
        )
    };
    let mut wheel = (Real::INFINITY, String::new());
    for (name, c) in &spheres {
        let d = ring(*c) - ball;
        if d < wheel.0 {
            wheel = (d, name.to_string());
        }
    }
    for (name, a, b) in &caps {
        let n = ((b - a).norm() / step).ceil() as usize;
        let d = (0..=n).map(|k| ring(a + (b - a) * (k as Real / n as Real))).fold(Real::INFINITY, Real::min) - tube;
        if d < wheel.0 {
            wheel = (d, name.to_string());
        }
    }
    let pairs = [
        ("upper_front_leg", "tie_rod"),
        ("upper_rear_leg", "tie_rod"),
        ("lower_front_leg", "tie_rod"),
        ("lower_rear_leg", "tie_rod"),
        // The rod rides on the lower arm in the fixture.
        ("upper_front_leg", "rod"),
        ("upper_rear_leg", "rod"),
        ("upper_front_leg", "damper"),
        ("upper_rear_leg", "damper"),
        ("lower_front_leg", "damper"),
        ("lower_rear_leg", "damper"),
        ("tie_rod", "damper"),
        ("rod", "damper"),
    ];
    let cap = |n: &str| caps.iter().find(|c| c.0 == n).map(|c| (c.1, c.2)).unwrap();
    let mut link = (Real::INFINITY, String::new());
    for (x, y) in pairs {
        let ((a, b), (c, d)) = (cap(x), cap(y));
        let n = ((b - a).norm() / step).ceil() as usize;
        let dist = (0..=n).map(|k| point_segment(a + (b - a) * (k as Real / n as Real), c, d)).fold(Real::INFINITY, Real::min) - 2.0 * tube;
        if dist < link.0 {
            link = (dist, format!("{x}+{y}"));
        }
    }
    (wheel, link)
}

/// docs/packaging.md's worked example, to the printed digits, from the library and from `wishbone sweep`.
#[test]
fn the_worked_example_is_reproduced() {
    let (_, corner) = load(&fixture());
    let at = |t: Real, r: Real| corner.metrics_at(t, r).unwrap().clearance.unwrap();
    let c = at(0.0, 0.0);
    assert_eq!((format!("{:.3}", c.wheel_mm), c.wheel_part), ("37.159".into(), "upper_ball"));
    assert_eq!((format!("{:.3}", c.link_mm), c.link_pair()), ("9.594".into(), "lower_rear_leg+tie_rod".into()));
    let c = at(-30.0, 30.0);
    assert_eq!((format!("{:.3}", c.wheel_mm), c.wheel_part), ("26.814".into(), "upper_front_leg"));
    assert_eq!(format!("{:.3}", c.link_mm), "12.628");

    let out = wishbone(&["sweep", fixture().to_str().unwrap(), "--travel", "-30,0", "--rack", "0,30"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name}"));
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    // Rows by rack then travel: (−30, 0), (0, 0), (−30, 30), (0, 30).
    let v = |row: usize, name: &str| format!("{:.3}", rows[row][col(name)].parse::<Real>().unwrap());
    assert_eq!((v(1, "wheel_clearance_mm"), v(1, "link_clearance_mm")), ("37.159".into(), "9.594".into()));
    assert_eq!((v(2, "wheel_clearance_mm"), v(2, "link_clearance_mm")), ("26.814".into(), "12.628".into()));
}

/// The clearances at poses across the domain against the brute force, to 0.01 mm, with the same
/// part where the runner-up is not within that. Meant to catch: the ring's inner and outer radius
/// swapped in `Ring::meridian`, a semiconcave bound too tight (it prunes the minimum), a pair left
/// out of the link clearance.
#[test]
fn the_clearances_agree_with_brute_force() {
    let (design, corner) = load(&fixture());
    let mut compared = 0;
    for &(t, r) in &[(0.0, 0.0), (-30.0, 30.0), (30.0, -30.0), (-30.0, -30.0), (30.0, 30.0), (12.5, -7.0), (-18.0, 21.0), (0.0, 30.0)] {
        let pose = corner.pose_at_travel(t, r).unwrap();
        let c = corner.packaging.unwrap().clearance(&pose);
        let ((bw, bwp), (bl, blp)) = brute_force(&design, &pose, 0.01);
        assert!((c.wheel_mm - bw).abs() <= 0.01, "({t}, {r}): wheel {} vs brute force {bw}", c.wheel_mm);
        assert!((c.link_mm - bl).abs() <= 0.01, "({t}, {r}): link {} vs brute force {bl}", c.link_mm);
        assert_eq!(c.wheel_part, bwp, "({t}, {r})");
        assert_eq!(c.link_pair(), blp, "({t}, {r})");
        compared += 1;
    }
    assert_eq!(compared, 8);
}

/// The worst over the domain against a dense reference grid of the same per-pose clearances (held
/// to brute force above): never above the grid's smallest by more than 0.01 mm, and a dense
/// local grid around the pose found finds nothing lower by more than 0.01 mm. Meant to catch:
/// the cell bound without its Lipschitz term (the search then stops at the coarse grid).
#[test]
fn the_worst_over_the_domain_agrees_with_a_dense_grid() {
    let (design, corner) = load(&fixture());
    let solids = corner.packaging.unwrap();
    let domain = Domain::of(&design);
    let w = worst_over(&corner, &solids, &domain).unwrap();
    let n = 60;
    let mut grid_wheel = Real::INFINITY;
    let mut grid_link = Real::INFINITY;
    for j in 0..=n {
        let r = -30.0 + 60.0 * j as Real / n as Real;
        let slice = corner.at_rack(r).unwrap();
        for i in 0..=n {
            let t = -30.0 + 60.0 * i as Real / n as Real;
            let c = solids.clearance(&slice.pose_at_travel(t).unwrap());
            grid_wheel = grid_wheel.min(c.wheel_mm);
            grid_link = grid_link.min(c.link_mm);
        }
    }
    assert!(w.wheel.value_mm <= grid_wheel + 0.01, "{} vs grid {grid_wheel}", w.wheel.value_mm);
    assert!(w.link.value_mm <= grid_link + 0.01, "{} vs grid {grid_link}", w.link.value_mm);
    for (worst, pick) in [(&w.wheel, 0), (&w.link, 1)] {
        let mut local = Real::INFINITY;
        for j in -10..=10 {
            for i in -10..=10 {
                let t = (worst.travel + 0.05 * i as Real).clamp(-30.0, 30.0);
                let r = (worst.rack + 0.05 * j as Real).clamp(-30.0, 30.0);
                let c = solids.clearance(&corner.pose_at_travel(t, r).unwrap());
                local = local.min(if pick == 0 { c.wheel_mm } else { c.link_mm });
            }
        }
        assert!(worst.value_mm <= local + 0.01, "{:?}: local grid {local}", worst);
    }
}

/// A tie rod moved into the lower arm: the link clearance goes negative, found at the pose where a
/// dense grid has its deepest overlap, naming the leg and the tie rod, and agreeing with brute
/// force there.
#[test]
fn a_designed_interference_is_found_with_its_pose() {
    let text = std::fs::read_to_string(fixture()).unwrap().replace("tie_rod_inner: [-60, 210, 140]", "tie_rod_inner: [-60, 210, 118]");
    let (design, corner) = parse(&text);
    let solids = corner.packaging.unwrap();
    let w = worst_over(&corner, &solids, &Domain::of(&design)).unwrap();
    assert!(w.link.value_mm < 0.0, "{:?}", w.link);
    assert!(w.link.parts.ends_with("+tie_rod") && w.link.parts.starts_with("lower_"), "{:?}", w.link);
    let n = 60;
    let mut deepest = (Real::INFINITY, 0.0, 0.0);
    for j in 0..=n {
        let r = -30.0 + 60.0 * j as Real / n as Real;
        for i in 0..=n {
            let t = -30.0 + 60.0 * i as Real / n as Real;
            let c = solids.clearance(&corner.pose_at_travel(t, r).unwrap());
            if c.link_mm < deepest.0 {
                deepest = (c.link_mm, t, r);
            }
        }
    }
    assert!(w.link.value_mm <= deepest.0 + 0.01, "{:?} vs grid {deepest:?}", w.link);
    assert!((w.link.travel - deepest.1).abs() <= 2.0 && (w.link.rack - deepest.2).abs() <= 2.0, "{:?} vs grid {deepest:?}", w.link);
    // And by brute force at that pose.
    let pose = corner.pose_at_travel(w.link.travel, w.link.rack).unwrap();
    let (_, (bl, blp)) = brute_force(&design, &pose, 0.01);
    assert!((w.link.value_mm - bl).abs() <= 0.01 && w.link.parts == blp, "{:?} vs brute force {bl} {blp}", w.link);
}

/// `wishbone clearance` gives both rows; the `surface` scope fails `check` (exit 1) when the worst
/// over travel × rack is outside the range, and passes when it is inside.
#[test]
fn the_clearance_command_and_the_surface_scope_gate_check() {
    let f = fixture();
    let out = wishbone(&["clearance", f.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "quantity,value_mm,parts,travel_mm,rack_mm");
    assert!(lines[1].starts_with("wheel_clearance_mm,") && lines[2].starts_with("link_clearance_mm,"), "{text}");
    let worst: Real = lines[1].split(',').nth(1).unwrap().parse().unwrap();
    assert!(worst <= 26.814 + 0.01, "{text}");

    let dir = tempfile::tempdir().unwrap();
    for (range, code) in [("[40, 1000]", 1), ("[5, 1000]", 0)] {
        let text = std::fs::read_to_string(&f).unwrap().replace(
            "targets:                              # optional; checked by `report` and `check`\n",
            &format!("targets:\n  wheel_clearance_mm: {{ over: surface, range: {range} }}\n"),
        );
        let path = dir.path().join("d.yaml");
        std::fs::write(&path, text).unwrap();
        let out = wishbone(&["check", path.to_str().unwrap()]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(code), "{range}: {stdout}{}", String::from_utf8_lossy(&out.stderr));
        assert!(stdout.lines().any(|l| l.contains("wheel_clearance_mm") && l.contains("over surface")), "{stdout}");
    }
}

/// Bad packaging numbers are exit 2 naming the key.
#[test]
fn a_bad_packaging_section_names_its_key() {
    let base = std::fs::read_to_string(fixture()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key) in [
        ("rim_inner_diameter: 330", "rim_inner_diameter: 480", "packaging.tyre.diameter"),
        ("tubes: 16", "tubes: -16", "packaging.tubes"),
        ("ball_joints: 28", "ball_joints: .nan", "packaging.ball_joints"),
        ("tubes: 16", "tubes: 16\n  fenders: 2", "fenders"),
    ] {
        let path = dir.path().join("bad.yaml");
        std::fs::write(&path, base.replace(from, to)).unwrap();
        let out = wishbone(&["check", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(key), "{to}: {err}");
    }
}

/// `tune` holds a clearance target while it minimizes: flattening the toe curve by raising the tie
/// rod costs wheel clearance (unheld, the worst falls below 18.95 mm); with the target
/// `wheel_clearance_mm: { over: surface, range: [18.95, 1000] }` the tune stops at its edge and the
/// tuned file's worst, by `wishbone clearance`, is still inside. Fails when tune drops the surface
/// target's signals.
#[test]
fn tune_holds_a_clearance_target() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(fixture()).unwrap();
    let worst_of = |path: &std::path::Path| -> Real {
        let out = wishbone(&["clearance", path.to_str().unwrap()]);
        let text = String::from_utf8(out.stdout).unwrap();
        text.lines().nth(1).unwrap().split(',').nth(1).unwrap().parse().unwrap()
    };
    let tune = |text: &str, name: &str| -> (std::process::Output, std::path::PathBuf) {
        let (input, output) = (dir.path().join(format!("{name}.yaml")), dir.path().join(format!("{name}-tuned.yaml")));
        std::fs::write(&input, text).unwrap();
        let out = wishbone(&[
            "tune",
            input.to_str().unwrap(),
            "--free",
            "tie_rod_inner.z,tie_rod_outer.z",
            "--minimize",
            "toe_deg",
            "-o",
            output.to_str().unwrap(),
        ]);
        (out, output)
    };
    let (out, free) = tune(&base, "free");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(worst_of(&free) < 18.95, "unheld, the tune costs clearance: {}", worst_of(&free));
    let held = base.replace(
        "targets:                              # optional; checked by `report` and `check`\n",
        "targets:\n  wheel_clearance_mm: { over: surface, range: [18.95, 1000] }\n",
    );
    let (out, tuned) = tune(&held, "held");
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("wheel_clearance_mm at"), "the clearance holds the solve back:\n{text}");
    let w = worst_of(&tuned);
    assert!(w >= 18.95 - 0.01, "{w}\n{text}");
}

/// The sweep's text columns (docs/columns.md): `wheel_clearance_part` right after `wheel_clearance_mm` and
/// `link_clearance_parts` after `link_clearance_mm`, in CSV and JSON; at design they name the worked
/// example's parts (`upper_ball`, `lower_rear_leg+tie_rod`), and at the worst poses `wishbone
/// clearance` finds, the parts it names there. Seen failing against the binary without the columns
/// ("no wheel_clearance_part"); meant also to catch `text_of` giving one column's name in both.
#[test]
fn the_sweep_names_the_parts_as_clearance_does() {
    let f = fixture();
    let f = f.to_str().unwrap();
    let out = wishbone(&["clearance", f, "--format", "json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let worst: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let row = |k: usize| {
        let r = &worst[k];
        (r["travel_mm"].as_f64().unwrap(), r["rack_mm"].as_f64().unwrap(), r["parts"].as_str().unwrap().to_string())
    };
    let (wheel, link) = (row(0), row(1));
    let list = |a: f64, b: f64| format!("0,{a},{b}");
    let (travels, racks) = (list(wheel.0, link.0), list(wheel.1, link.1));
    let sweep = |format: &str| {
        let out = wishbone(&["sweep", f, "--travel", &travels, "--rack", &racks, "--format", format]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let csv = sweep("csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name}"));
    assert_eq!(col("wheel_clearance_part"), col("wheel_clearance_mm") + 1);
    assert_eq!(col("link_clearance_parts"), col("link_clearance_mm") + 1);
    let json: serde_json::Value = serde_json::from_str(&sweep("json")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 9);
    let find = |t: f64, r: f64| {
        let i = rows
            .iter()
            .position(|row| row[col("travel_mm")].parse::<f64>().unwrap() == t && row[col("rack_mm")].parse::<f64>().unwrap() == r)
            .unwrap_or_else(|| panic!("no row at ({t}, {r})"));
        let j = &json[i];
        assert_eq!(j["wheel_clearance_part"].as_str().unwrap(), rows[i][col("wheel_clearance_part")]);
        assert_eq!(j["link_clearance_parts"].as_str().unwrap(), rows[i][col("link_clearance_parts")]);
        assert!(j["wheel_clearance_mm"].is_f64(), "{j}");
        (rows[i][col("wheel_clearance_part")].to_string(), rows[i][col("link_clearance_parts")].to_string())
    };
    assert_eq!(find(0.0, 0.0), ("upper_ball".to_string(), "lower_rear_leg+tie_rod".to_string()));
    assert_eq!(find(wheel.0, wheel.1).0, wheel.2);
    assert_eq!(find(link.0, link.1).1, link.2);
    // And `wishbone columns` lists them.
    let out = wishbone(&["columns"]);
    let listing = String::from_utf8_lossy(&out.stdout);
    assert!(listing.contains("wheel_clearance_part") && listing.contains("link_clearance_parts"), "{listing}");
}
