//! `wishbone car` (docs/car.md): every quantity against the independent reference, a symmetric
//! car, the targets, the formats, and every kind of bad car file.

use crate::reference_car::{car_quantities, read_car};
use crate::support::{root, stderr, stdout, wishbone};
use std::collections::BTreeMap;
use std::path::Path;
use wishbone::car::{self, Car, CarRow};

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-car-").tempdir().unwrap()
}

/// The product's table of a car file, keyed as the reference's.
fn product(path: &Path) -> BTreeMap<(String, String, String), Option<f64>> {
    let car = Car::load(path).unwrap_or_else(|e| panic!("{e}"));
    let values = car::solve(&car, &car.lateral_g).unwrap_or_else(|e| panic!("{e}"));
    car::rows(&values)
        .into_iter()
        .map(|r: CarRow| {
            ((r.quantity.name().to_string(), r.axle.to_string(), r.lateral_g.map_or(String::new(), |g| format!("{g}"))), r.value)
        })
        .collect()
}

/// Every row of the product's table of `path` agrees with the reference to 1e-6 relative (of the
/// value, or of 1e-3 of its unit for a value near zero such as roll steer).
fn agrees(path: &Path) -> f64 {
    let ours = product(path);
    let theirs = car_quantities(&read_car(path));
    let mut worst: f64 = 0.0;
    let mut bad = Vec::new();
    for (key, v) in &ours {
        let Some(r) = theirs.get(key) else {
            assert!(v.is_none(), "{key:?}: the product has {v:?}, the reference nothing");
            continue;
        };
        let v = v.unwrap_or_else(|| panic!("{key:?}: the product has no value, the reference {r}"));
        let rel = (v - r).abs() / r.abs().max(1e-3);
        worst = worst.max(rel);
        if rel > 1e-6 {
            bad.push(format!("{key:?}: product {v}, reference {r} ({rel:.2e} relative)"));
        }
    }
    assert!(bad.is_empty(), "{}: disagreements:\n{}", path.display(), bad.join("\n"));
    let missing: Vec<_> = theirs.keys().filter(|k| !ours.contains_key(*k)).collect();
    assert!(missing.is_empty(), "rows the reference has and the product not: {missing:?}");
    worst
}

#[test]
fn the_bundled_car_agrees_with_the_reference() {
    let worst = agrees(&root().join("designs/fsae-car.yaml"));
    eprintln!("fsae-car: worst relative disagreement {worst:.2e}");
}

/// The bundled car is a car a Formula Student team would run (issue 22): ride near 3 Hz, a roll
/// gradient in 0.3–0.6 deg/g and a little more of the load transfer at the front (50–55 %); and
/// its front bar is laid out sanely: the drop link never within 60° of in line with the lever
/// (a dead centre) over the travel, and the lever turning less than 20° either way.
#[test]
fn the_bundled_car_is_in_the_asked_range_with_a_sane_front_bar() {
    let ours = product(&root().join("designs/fsae-car.yaml"));
    let v = |q: &str, axle: &str| ours[&(q.to_string(), axle.to_string(), String::new())].unwrap();
    let gradient = v("roll_gradient_deg_per_g", "car");
    assert!((0.3..=0.6).contains(&gradient), "roll gradient {gradient} deg/g");
    let lltd = v("lltd_front_pct", "car");
    assert!((50.0..=55.0).contains(&lltd), "LLTD {lltd} %");
    for axle in ["front", "rear"] {
        let f = v("ride_frequency_hz", axle);
        assert!((2.5..=3.5).contains(&f), "{axle} ride {f} Hz");
        assert!(v("roll_stiffness_bar_nm_per_deg", axle) > 0.0, "{axle} has a bar");
    }
    let (design, corner) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let bar = corner.bar().expect("fsae-front has a bar");
    let axis = design.actuation.unwrap().anti_roll_bar.unwrap().lever_axis;
    let u = (axis[1] - axis[0]).normalize();
    let root_point = bar.lever_root();
    let mut worst_square = 0.0_f64;
    for travel in wishbone::math::linspace(-design.travel.droop, design.travel.bump, 25) {
        let pose = corner.pose_at_travel(travel, 0.0).unwrap();
        let b = pose.actuation.unwrap().bar.unwrap();
        // The lever's arm and the drop link: 90° is square, 0° or 180° a dead centre.
        let arm = b.lever_end - root_point;
        let tangent = u.cross(&arm).normalize();
        let link = (b.link_outer - b.lever_end).normalize();
        let off_square = link.dot(&tangent).abs().acos().to_degrees();
        assert!(off_square < 30.0, "travel {travel}: the drop link is {off_square}° off the lever's tangent");
        worst_square = worst_square.max(off_square);
        assert!(b.lever.to_degrees().abs() < 20.0, "travel {travel}: the lever turns {}°", b.lever.to_degrees());
    }
    eprintln!("fsae-car: {gradient} deg/g, LLTD {lltd} %; the front drop link within {worst_square:.1}° of the lever's tangent");
}

/// The rear corner as a front one (a rack that stays at 0, every point moved forward by `dx`), so
/// that both axles are the same corner.
fn as_front(rear_yaml: &str, dx: f64) -> String {
    let mut v: serde_yaml::Value = serde_yaml::from_str(rear_yaml).unwrap();
    let shift = |p: &mut serde_yaml::Value| {
        let x = p[0].as_f64().unwrap();
        p[0] = serde_yaml::Value::from(x + dx);
    };
    v["axle"] = "front".into();
    v["rack"] = serde_yaml::from_str("{ travel: [-1, 1] }").unwrap();
    v.as_mapping_mut().unwrap().remove("targets");
    v.as_mapping_mut().unwrap().remove("vehicle");
    for (_, p) in v["hardpoints"].as_mapping_mut().unwrap().iter_mut() {
        shift(p);
    }
    shift(&mut v["wheel"]["center"]);
    let act = v["actuation"].as_mapping_mut().unwrap();
    for key in ["rod_outer", "rocker_rod", "rocker_damper", "damper_chassis"] {
        shift(act.get_mut(key).unwrap());
    }
    for p in act.get_mut("rocker_axis").unwrap().as_sequence_mut().unwrap() {
        shift(p);
    }
    serde_yaml::to_string(&v).unwrap()
}

const SYMMETRIC_MASS: &str = "mass:\n  total_kg: 290\n  cg: [-775, 0, 290]\n  unsprung_front_kg: 10\n  unsprung_rear_kg: 10\n";

/// A car whose front and rear axles are one corner (the bundled rear, with its mass centred)
/// gives each per-axle quantity once twice: equal front and rear, and an LLTD of 50 %.
#[test]
fn a_car_of_one_corner_twice_is_symmetric() {
    let t = tmp();
    let rear = std::fs::read_to_string(root().join("designs/fsae-rear.yaml")).unwrap();
    std::fs::write(t.path().join("rear.yaml"), &rear).unwrap();
    std::fs::write(t.path().join("front.yaml"), as_front(&rear, 1550.0)).unwrap();
    let path = t.path().join("car.yaml");
    std::fs::write(&path, format!("name: twins\nfront: front.yaml\nrear: rear.yaml\n{SYMMETRIC_MASS}lateral_g: [1.2]\n")).unwrap();
    let rows = product(&path);
    let mut compared = 0;
    for ((q, axle, g), v) in &rows {
        if axle != "front" {
            continue;
        }
        let r = rows[&(q.clone(), "rear".to_string(), g.clone())];
        let (v, r) = (v.unwrap(), r.unwrap());
        assert!((v - r).abs() <= 1e-9 * v.abs().max(1.0), "{q} at {g:?}: front {v}, rear {r}");
        compared += 1;
    }
    assert!(compared > 20, "{compared} per-axle values compared");
    let lltd = rows[&("lltd_front_pct".to_string(), "car".to_string(), String::new())].unwrap();
    assert!((lltd - 50.0).abs() < 1e-9, "LLTD {lltd}");
    agrees(&path);
}

/// The bundled car through the binary: exit 0, the header, every quantity, the same bytes twice,
/// JSON that parses to the same values, and `--lateral` overriding the file.
#[test]
fn the_command_writes_the_table() {
    let o = wishbone(&["car", "designs/fsae-car.yaml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = stdout(&o);
    assert!(csv.starts_with("quantity,axle,lateral_g,value,unit\n"), "{csv}");
    for q in car::Quantity::ALL {
        assert!(csv.contains(&format!("\n{},", q.name())), "{} is not in the table", q.name());
    }
    assert!(csv.contains("\nroll_gradient_deg_per_g,car,,"), "{csv}");
    assert!(csv.contains("\nbody_roll_deg,car,1.5,"), "{csv}");
    assert_eq!(wishbone(&["car", "designs/fsae-car.yaml"]).stdout, o.stdout, "the same inputs give the same bytes");
    let j = wishbone(&["car", "designs/fsae-car.yaml", "--format", "json"]);
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&j.stdout).unwrap();
    assert_eq!(rows.len(), csv.lines().count() - 1);
    assert_eq!(rows[0]["quantity"], "wheelbase_mm");
    assert_eq!(rows[0]["lateral_g"], serde_json::Value::Null);
    let l = stdout(&wishbone(&["car", "designs/fsae-car.yaml", "--lateral", "0.25,2"]));
    assert!(
        l.contains("\nbody_roll_deg,car,0.25,") && l.contains("\nbody_roll_deg,car,2,") && !l.contains("\nbody_roll_deg,car,1.5,"),
        "{l}"
    );
    let bad = wishbone(&["car", "designs/fsae-car.yaml", "--lateral", "9"]);
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
    assert!(stderr(&bad).contains("--lateral"), "{}", stderr(&bad));
    let t = tmp();
    let out = t.path().join("car.parquet");
    let p = wishbone(&["car", "designs/fsae-car.yaml", "--format", "parquet", "-o", out.to_str().unwrap()]);
    assert_eq!(p.status.code(), Some(0), "{}", stderr(&p));
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes)).unwrap();
    assert_eq!(reader.metadata().file_metadata().num_rows() as usize, rows.len());
}

fn car_with(t: &tempfile::TempDir, text: &str) -> std::process::Output {
    for f in ["fsae-front.yaml", "fsae-rear.yaml"] {
        std::fs::copy(root().join("designs").join(f), t.path().join(f)).unwrap();
    }
    let path = t.path().join("car.yaml");
    std::fs::write(&path, text).unwrap();
    wishbone(&["car", path.to_str().unwrap()])
}

/// A car target out of range fails the run (exit 1) and still writes the table; in range it passes.
#[test]
fn car_targets_gate_ci() {
    let t = tmp();
    let base = std::fs::read_to_string(root().join("designs/fsae-car.yaml")).unwrap();
    // The bundled car's own LLTD target, narrowed to miss, then widened.
    assert!(base.contains("\n  lltd_front_pct: [50, 55]"), "the bundled car has an LLTD target");
    let failing = base.replace("\n  lltd_front_pct: [50, 55]", "\n  lltd_front_pct: [10, 20]");
    let o = car_with(&t, &failing);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stdout(&o).contains("\nlltd_front_pct,car,,"), "the table is still written");
    assert!(stderr(&o).contains("lltd_front_pct (car)") && stderr(&o).contains("FAILED"), "{}", stderr(&o));
    let passing = base.replace("\n  lltd_front_pct: [50, 55]", "\n  lltd_front_pct: [10, 90]");
    let o = car_with(&t, &passing);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("ride_frequency_hz (rear)"), "an axle target is checked on each axle: {}", stderr(&o));
}

/// A lateral acceleration that unloads the inner wheel is still reported, and the lift named.
#[test]
fn wheel_lift_is_named() {
    let o = wishbone(&["car", "designs/fsae-car.yaml", "--lateral", "1,3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = stdout(&o);
    assert!(csv.contains("\nwheel_lift,front,1,0,\n"), "{csv}");
    let lifted = csv.lines().filter(|l| l.starts_with("wheel_lift,") && l.contains(",3,1,")).count();
    assert!(lifted >= 1, "at 3 g an inner wheel lifts: {csv}");
    assert!(stderr(&o).contains("wheel lift: at 3 g"), "{}", stderr(&o));
    let inner: f64 = csv.lines().find(|l| l.starts_with("load_inner_n,front,3,")).unwrap().split(',').nth(3).unwrap().parse().unwrap();
    let lift_front = csv.contains("\nwheel_lift,front,3,1,");
    assert_eq!(inner <= 0.0, lift_front, "wheel_lift follows the inner load {inner}");
}

/// Each kind of bad car file: exit 2, the car file, the key and (where it has one) the line.
#[test]
fn bad_car_files_name_the_key() {
    let base = std::fs::read_to_string(root().join("designs/fsae-car.yaml")).unwrap();
    let t = tmp();
    let no_tyre = std::fs::read_to_string(root().join("designs/fsae-rear.yaml"))
        .unwrap()
        .lines()
        .filter(|l| !l.contains("tyre_rate_n_per_mm"))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::create_dir(t.path().join("x")).unwrap();
    std::fs::write(t.path().join("x/no-tyre.yaml"), no_tyre).unwrap();
    let road = root().join("designs/road-front.yaml");
    // Without its spring (and what needs one: the sprung mass and the tyre rate).
    let needs_spring = ["spring_rate_n_per_mm", "sprung_mass_kg", "tyre_rate_n_per_mm"];
    let no_spring = std::fs::read_to_string(&road)
        .unwrap()
        .lines()
        .filter(|l| !needs_spring.iter().any(|k| l.contains(k)))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(t.path().join("x/no-spring.yaml"), no_spring).unwrap();
    let cases: Vec<(&str, String, &str, &str)> = vec![
        ("an unknown key", base.replace("\nname:", "\ncolour: red\nname:"), "", "unknown field `colour`"),
        ("an unknown mass key", base.replace("total_kg:", "fuel_kg: 5\n  total_kg:"), "mass", "unknown field"),
        ("a missing mass", base.replace("\nmass:", "\nmass_:"), "", "mass"),
        ("a wrong axle (front)", base.replace("front: fsae-front.yaml", "front: fsae-rear.yaml"), "front", "axle: front"),
        ("a wrong axle (rear)", base.replace("rear: fsae-rear.yaml", "rear: fsae-front.yaml"), "rear", "axle: rear"),
        ("a corner without a tyre rate", base.replace("rear: fsae-rear.yaml", "rear: x/no-tyre.yaml"), "rear", "tyre_rate_n_per_mm"),
        ("a corner without a spring", base.replace("front: fsae-front.yaml", "front: x/no-spring.yaml"), "front", "spring_rate_n_per_mm"),
        ("a missing corner file", base.replace("rear: fsae-rear.yaml", "rear: nowhere.yaml"), "rear", "cannot read"),
        ("a CG off the centre line", base.replace("cg: [-760, 0, 280]", "cg: [-760, 12, 280]"), "mass.cg[1]", "centre line"),
        ("a CG ahead of the axles", base.replace("cg: [-760, 0, 280]", "cg: [200, 0, 280]"), "mass.cg[0]", "between the axles"),
        ("a CG under the ground", base.replace("cg: [-760, 0, 280]", "cg: [-760, 0, -5]"), "mass.cg[2]", "above the ground"),
        ("a negative mass", base.replace("total_kg: 290", "total_kg: -290"), "mass.total_kg", "greater than 0"),
        ("all mass unsprung", base.replace("total_kg: 290", "total_kg: 30"), "mass.total_kg", "unsprung"),
        ("a bad lateral acceleration", base.replace("lateral_g: [0.5, 1.0, 1.5]", "lateral_g: [0.5, 12]"), "lateral_g[1]", "±5 g"),
        ("no lateral acceleration", base.replace("lateral_g: [0.5, 1.0, 1.5]", "lateral_g: []"), "lateral_g", "at least one"),
        ("an unknown target", base.replace("targets:\n", "targets:\n  grip_pct: [1, 2]\n"), "targets.grip_pct", "unknown car quantity"),
        (
            "an empty target range",
            base.replace("\n  lltd_front_pct: [50, 55]", "\n  lltd_front_pct: [60, 40]"),
            "targets.lltd_front_pct",
            "empty",
        ),
        (
            "a state as a target",
            base.replace("targets:\n", "targets:\n  body_roll_deg: [0, 1]\n"),
            "targets.body_roll_deg",
            "unknown car quantity",
        ),
        ("YAML syntax", base.replace("\nname: Sample FSAE car", "\nname: 'unterminated"), "", "YAML"),
        ("a wrong type", base.replace("total_kg: 290", "total_kg: heavy"), "mass.total_kg", "wrong type"),
    ];
    let mut bad_frame = base.replace("rear: fsae-rear.yaml", "rear: x/ahead.yaml");
    // The rear corner 2000 mm ahead of the front one: not one frame.
    let ahead = std::fs::read_to_string(root().join("designs/fsae-rear.yaml")).unwrap();
    let mut v: serde_yaml::Value = serde_yaml::from_str(&ahead).unwrap();
    let shift = |p: &mut serde_yaml::Value| {
        let x = p[0].as_f64().unwrap();
        p[0] = serde_yaml::Value::from(x + 2000.0);
    };
    for (_, p) in v["hardpoints"].as_mapping_mut().unwrap().iter_mut() {
        shift(p);
    }
    shift(&mut v["wheel"]["center"]);
    let act = v["actuation"].as_mapping_mut().unwrap();
    for key in ["rod_outer", "rocker_rod", "rocker_damper", "damper_chassis"] {
        shift(act.get_mut(key).unwrap());
    }
    for p in act.get_mut("rocker_axis").unwrap().as_sequence_mut().unwrap() {
        shift(p);
    }
    std::fs::write(t.path().join("x/ahead.yaml"), serde_yaml::to_string(&v).unwrap()).unwrap();
    bad_frame.push('\n');
    let mut cases = cases;
    cases.push(("corners not in one frame", bad_frame, "rear", "one frame"));
    for (what, text, key, says) in cases {
        let o = car_with(&t, &text);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {e}");
        assert!(e.contains("car.yaml"), "{what}: the car file is named: {e}");
        if !key.is_empty() {
            assert!(e.contains(&format!(": {key}: ")), "{what}: the key `{key}` is named: {e}");
            assert!(e.contains("car.yaml:"), "{what}: a line is given: {e}");
        }
        assert!(e.contains(says), "{what}: says `{says}`: {e}");
        assert!(!e.contains("panicked"), "{what}: {e}");
    }
}

/// docs/car.md's worked example, the contract's (tests/data/car-example: the bundled corners with rockers, springs and
/// bars), to the digits the SPEC prints.
#[test]
fn the_worked_example() {
    let path = root().join("tests/data/car-example/car.yaml");
    let rows = product(&path);
    let at = |q: &str, axle: &str, g: &str| rows[&(q.to_string(), axle.to_string(), g.to_string())].unwrap();
    // `printed` has the SPEC's significant digits: the value must round to it.
    let check = |what: &str, v: f64, printed: &str| {
        let p: f64 = printed.parse().unwrap();
        let digits = printed.trim_start_matches('-').replace('.', "").trim_start_matches('0').len() as i32;
        let ulp = 10f64.powi(p.abs().log10().floor() as i32 - digits + 1);
        assert!((v - p).abs() <= 0.5 * ulp + 1e-12, "{what}: {v} does not print as {printed}");
    };
    check("front springs", at("roll_stiffness_springs_nm_per_deg", "front", ""), "351.228");
    check("front bar", at("roll_stiffness_bar_nm_per_deg", "front", ""), "593.212");
    check("front tyres", at("roll_stiffness_tyres_nm_per_deg", "front", ""), "1409.94");
    check("front axle", at("roll_stiffness_nm_per_deg", "front", ""), "565.585");
    check("rear axle", at("roll_stiffness_nm_per_deg", "rear", ""), "502.355");
    check("front roll centre", at("roll_center_height_mm", "front", ""), "25.1121");
    check("rear roll centre", at("roll_center_height_mm", "rear", ""), "34.744");
    check("roll axis", at("roll_axis_height_mm", "car", ""), "30.0704");
    check("moment arm", at("roll_moment_arm_mm", "car", ""), "270.814");
    check("roll gradient", at("roll_gradient_deg_per_g", "car", ""), "0.598042");
    check("LLTD", at("lltd_front_pct", "car", ""), "51.1659");
    check("front ride", at("ride_frequency_hz", "front", ""), "3.10896");
    check("rear ride", at("ride_frequency_hz", "rear", ""), "3.31287");
    check("front roll at 1.5 g", at("roll_deg", "front", "1.5"), "0.537214");
    check("front outer camber at 1.5 g", at("camber_ground_outer_deg", "front", "1.5"), "-1.11416");
    check("front inner camber at 1.5 g", at("camber_ground_inner_deg", "front", "1.5"), "-1.89079");
    check("front inner load at 1.5 g", at("load_inner_n", "front", "1.5"), "155.134");
    agrees(&path);
}

/// A stiffer bar on one axle moves the load transfer towards that axle, and the bar's share of
/// the roll stiffness grows with its rate.
#[test]
fn a_stiff_bar_moves_lltd_towards_its_axle() {
    let t = tmp();
    let dir = root().join("tests/data/car-example");
    for f in ["car.yaml", "front.yaml", "rear.yaml"] {
        std::fs::copy(dir.join(f), t.path().join(f)).unwrap();
    }
    let lltd = |front_rate: &str, rear_rate: &str| {
        for (f, rate, was) in [("front.yaml", front_rate, "rate_nm_per_deg: 120"), ("rear.yaml", rear_rate, "rate_nm_per_deg: 70")] {
            let text = std::fs::read_to_string(dir.join(f)).unwrap().replace(was, &format!("rate_nm_per_deg: {rate}"));
            std::fs::write(t.path().join(f), text).unwrap();
        }
        let rows = product(&t.path().join("car.yaml"));
        let get = |q: &str, a: &str| rows[&(q.to_string(), a.to_string(), String::new())].unwrap();
        (get("lltd_front_pct", "car"), get("roll_stiffness_bar_nm_per_deg", "front"), get("roll_gradient_deg_per_g", "car"))
    };
    let (base, bar, gradient) = lltd("120", "70");
    let (stiff_front, stiff_bar, stiff_gradient) = lltd("600", "70");
    let (stiff_rear, ..) = lltd("120", "600");
    assert!(stiff_front > base + 1.0, "a stiff front bar: LLTD {stiff_front} % against {base} %");
    assert!(stiff_rear < base - 1.0, "a stiff rear bar: LLTD {stiff_rear} % against {base} %");
    assert!((stiff_bar / bar - 5.0).abs() < 1e-9, "K_b is proportional to the bar's rate: {stiff_bar} / {bar}");
    assert!(stiff_gradient < gradient, "a stiffer bar rolls less: {stiff_gradient} against {gradient}");
    agrees(&t.path().join("car.yaml"));
}
