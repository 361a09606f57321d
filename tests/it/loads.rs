//! Loads (docs/loads.md, issue 23): the product's statics against the independent full-system reference
//! (`reference_loads.rs`), every body's balance from the rows alone, the spring against virtual
//! work on the kinematics, the two-force members along their lines, a corner whose answer is
//! worked out by hand below, dead centres refused, the command's table in every format, and load
//! targets gating CI.

use crate::reference::V3;
use crate::reference_actuation;
use crate::reference_loads::{self, RefLoadCase};
use crate::support::{self, root, skip, stderr, stdout, wishbone};
use std::collections::BTreeMap;
use wishbone::design::{Design, LoadCase};
use wishbone::kinematics::statics::{self, CaseLoads, ItemKind};
use wishbone::math::{Point3, Real, Vector3};
use wishbone::Corner;

fn bundled(name: &str) -> (Design, Corner) {
    wishbone::load(&root().join("designs").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn v3(p: Point3) -> V3 {
    [p.x, p.y, p.z]
}

fn vec3(v: Vector3) -> V3 {
    [v.x, v.y, v.z]
}

fn dist(a: V3, b: V3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The largest force or axial value of a case, N: the scale the tolerances are relative to.
fn largest(l: &CaseLoads) -> Real {
    l.items.iter().map(|i| i.force.map_or(0.0, |f| f.norm()).max(i.axial.map_or(0.0, Real::abs))).fold(0.0, Real::max)
}

/// The bundled cases and a few more (a moment, a rack, droop and bump) on each bundled corner
/// with an actuation: a rocker on the lower arm, and a direct damper.
fn cases(design: &Design) -> Vec<LoadCase> {
    let mut v = design.loads.clone();
    let front = design.rack.is_some();
    let extra = |name: &str, f: [Real; 3], m: [Real; 3], travel: Real, rack: Real| LoadCase {
        name: name.into(),
        force: Vector3::from(f),
        moment_nm: Vector3::from(m),
        travel,
        rack: if front { rack } else { 0.0 },
    };
    v.push(extra("moment", [400.0, -900.0, 2500.0], [30.0, -20.0, 45.0], 7.0, -8.0));
    v.push(extra("droop", [-300.0, 200.0, 900.0], [0.0, 0.0, -15.0], -25.0, 12.0));
    v.push(extra("bump", [0.0, 0.0, 4000.0], [0.0, 0.0, 0.0], 28.0, 0.0));
    v
}

/// The rocker and upper-arm and knuckle drives as well: the bundled FSAE corner's rod moved onto
/// the upper arm and onto the knuckle (its joint where the part puts it at design).
fn variants() -> Vec<(String, Design, Corner)> {
    let mut out = Vec::new();
    for name in ["fsae-front.yaml", "road-front.yaml"] {
        let (d, c) = bundled(name);
        out.push((name.to_string(), d, c));
    }
    let text = std::fs::read_to_string(root().join("designs/fsae-front.yaml")).unwrap();
    for (drive, joint) in [("upper_arm", "[-8, 510, 330]"), ("knuckle", "[-20, 560, 190]")] {
        let t = text
            .replace("driven_by: lower_arm", &format!("driven_by: {drive}"))
            .replace("rod_outer: [-5, 520, 135]", &format!("rod_outer: {joint}"));
        let (d, c) = support::parse(&t);
        out.push((format!("fsae-front driven by {drive}"), d, c));
    }
    out
}

fn ref_case(c: &LoadCase) -> RefLoadCase {
    RefLoadCase { force: vec3(c.force), moment_nm: vec3(c.moment_nm), travel: c.travel, rack: c.rack }
}

/// Every item of the product's answer against the full-system reference: positions to 1e-6 mm,
/// forces and axial values to 1e-9 of the case's largest force (the two solve different systems,
/// 9 × 9 reduced by the arms' axis moments against 27 × 27 with every pivot unknown, and agree to
/// about 1e-12 of it; 1e-9 leaves room for the Newton poses' 1e-12 mm).
#[test]
fn every_item_agrees_with_the_independent_reference() {
    let mut compared = 0;
    for (label, design, corner) in variants() {
        let rd = support::to_ref(&design);
        let ra = reference_actuation::to_ref(&design).unwrap();
        for case in cases(&design) {
            let l = statics::solve(&design, &corner, &case).unwrap_or_else(|e| panic!("{label} {}: {e}", case.name));
            let r = reference_loads::solve(&rd, &ra, &ref_case(&case)).unwrap_or_else(|| panic!("{label} {}: no reference", case.name));
            let scale = largest(&l);
            assert!(dist(v3(l.contact), r.contact) < 1e-6, "{label} {}: contact", case.name);
            let product: Vec<&str> = l.items.iter().map(|i| i.name).filter(|n| *n != "contact").collect();
            let reference: Vec<&str> = r.items.keys().copied().collect();
            let mut sorted = product.clone();
            sorted.sort();
            assert_eq!(sorted, reference, "{label} {}: the same items", case.name);
            for (name, ri) in &r.items {
                let pi = l.item(name).unwrap();
                match (pi.position, ri.position) {
                    (Some(p), Some(q)) => assert!(dist(v3(p), q) < 1e-6, "{label} {} {name}: position {p} vs {q:?}", case.name),
                    (None, None) => {}
                    other => panic!("{label} {} {name}: position {other:?}", case.name),
                }
                match (pi.force, ri.force) {
                    (Some(f), Some(g)) => {
                        assert!(dist(vec3(f), g) < 1e-9 * scale, "{label} {} {name}: force {f} vs {g:?} (scale {scale})", case.name)
                    }
                    (None, None) => {}
                    other => panic!("{label} {} {name}: force {other:?}", case.name),
                }
                match (pi.axial, ri.axial) {
                    (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9 * scale, "{label} {} {name}: axial {a} vs {b}", case.name),
                    (None, None) => {}
                    other => panic!("{label} {} {name}: axial {other:?}", case.name),
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 300, "{compared}");
}

/// The table's rows, by (case, item): position, axial, force, shear.
type Row = (Option<V3>, Option<f64>, Option<V3>, Option<f64>);

fn parse_csv(text: &str) -> Vec<((String, String), Row)> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("case,item,x_mm,y_mm,z_mm,axial_n,force_x_n,force_y_n,force_z_n,shear_n"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            assert_eq!(c.len(), 10, "{l}");
            let num = |i: usize| (!c[i].is_empty()).then(|| c[i].parse::<f64>().unwrap());
            let triple = |i: usize| num(i).map(|x| [x, num(i + 1).unwrap(), num(i + 2).unwrap()]);
            ((c[0].to_string(), c[1].to_string()), (triple(2), num(5), triple(6), num(9)))
        })
        .collect()
}

/// docs/loads.md's worked example (`examples/loads-front.yaml`: the bundled FSAE front corner and its
/// cases; its anti-roll bar carries nothing in one corner's statics), through the command.
#[test]
fn the_command_prints_the_worked_example() {
    let out = wishbone(&["loads", "designs/fsae-front.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let rows: BTreeMap<(String, String), Row> = parse_csv(&stdout(&out)).into_iter().collect();
    let axial = |case: &str, item: &str| rows[&(case.to_string(), item.to_string())].1.unwrap();
    let close = |got: f64, want: f64, digits: f64| (got - want).abs() <= 0.5 * 10f64.powf(-digits);
    for (case, item, want, digits) in [
        ("bump", "spring", 3390.50, 2.0),
        ("bump", "rod", -4119.81, 2.0),
        ("bump", "tie_rod", 81.011, 3.0),
        ("bump", "rack", -80.943, 3.0),
        ("bump", "upper_front", -240.310, 3.0),
        ("braking", "spring", 2245.13, 2.0),
        ("braking", "tie_rod", -819.651, 3.0),
        ("braking", "lower_rear", -2901.48, 2.0),
    ] {
        let got = axial(case, item);
        assert!(close(got, want, digits), "{case} {item}: {got}, SPEC prints {want}");
    }
    // Cases in file order, items as docs/loads.md lists them (a rocker corner: no damper_outer).
    let order: Vec<(String, String)> = parse_csv(&stdout(&out)).into_iter().map(|r| r.0).collect();
    let cases: Vec<&str> = order.iter().map(|(c, _)| c.as_str()).fold(Vec::new(), |mut v, c| {
        if v.last() != Some(&c) {
            v.push(c);
        }
        v
    });
    assert_eq!(cases, ["bump", "braking", "corner"]);
    let items: Vec<&str> = order.iter().filter(|(c, _)| c == "bump").map(|(_, i)| i.as_str()).collect();
    assert_eq!(
        items,
        [
            "contact",
            "upper_front",
            "upper_rear",
            "lower_front",
            "lower_rear",
            "tie_rod_inner",
            "rocker_axis_0",
            "rocker_axis_1",
            "damper_chassis",
            "upper_ball",
            "lower_ball",
            "tie_rod_outer",
            "rod_outer",
            "tie_rod",
            "rod",
            "damper",
            "spring",
            "rack"
        ]
    );
    // A direct damper has no rod or rocker, and its damper_outer instead of rod_outer; --case picks.
    let out = wishbone(&["loads", "designs/road-front.yaml", "--case", "braking"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let rows = parse_csv(&stdout(&out));
    assert!(rows.iter().all(|((c, _), _)| c == "braking"));
    let names: Vec<&str> = rows.iter().map(|((_, i), _)| i.as_str()).collect();
    assert!(names.contains(&"damper_outer") && !names.contains(&"rod") && !names.contains(&"rocker_axis_0"), "{names:?}");
}

/// Each body in equilibrium, from the command's rows alone (the table is all a user has): the
/// knuckle (the case's force and moment at C, the three joints and, when it drives, the rod or
/// damper), each arm (minus its ball joint's force, its pivots' reactions, and the rod or damper
/// where it drives) and the rocker (the rod's and damper's forces, slid along their lines to the
/// joints the table gives, and its pivots), to 1e-9 of the case's largest force. The moment of
/// the case is checked with the file's values.
#[test]
fn every_body_balances_from_the_rows() {
    for (label, design, _) in variants() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.yaml");
        // The design's own cases and the extra ones (moments, rack, droop, bump), written into its
        // `loads` section (the last of each of these files).
        assert!(design.source().trim_end().lines().last().unwrap().starts_with("  "), "{label}: loads is the last section");
        let mut text = design.source().to_string();
        for c in &cases(&design)[design.loads.len()..] {
            let v = |v: Vector3| format!("[{}, {}, {}]", v.x, v.y, v.z);
            text.push_str(&format!(
                "  extra_{}: {{ force: {}, moment: {}, travel: {}, rack: {} }}\n",
                c.name,
                v(c.force),
                v(c.moment_nm),
                c.travel,
                c.rack
            ));
        }
        std::fs::write(&path, &text).unwrap();
        let design = Design::parse(&text, "d.yaml").unwrap();
        assert!(design.loads.iter().any(|c| c.moment_nm.norm() > 0.0), "{label}: a case with a moment");
        let out = wishbone(&["loads", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{label}: {}", stderr(&out));
        let rows: BTreeMap<(String, String), Row> = parse_csv(&stdout(&out)).into_iter().collect();
        let spec = design.actuation.unwrap();
        let driven = spec.driven_by.as_str();
        for case in &design.loads {
            let get = |item: &str| rows.get(&(case.name.clone(), item.to_string())).copied();
            let at = |item: &str| {
                let r = get(item).unwrap_or_else(|| panic!("{label} {}: no {item}", case.name));
                (Point3::from(r.0.unwrap()), Vector3::from(r.2.unwrap()))
            };
            let scale = rows
                .iter()
                .filter(|((c, _), _)| *c == case.name)
                .map(|(_, r)| r.2.map_or(0.0, |f| Vector3::from(f).norm()).max(r.1.map_or(0.0, f64::abs)))
                .fold(0.0, f64::max);
            let (c, f) = at("contact");
            let part_joint = if get("rod_outer").is_some() { "rod_outer" } else { "damper_outer" };
            let check = |body: &str, forces: &[(Point3, Vector3)], moment: Vector3, about: Point3| {
                let f: Vector3 = forces.iter().map(|p| p.1).sum();
                let m: Vector3 = forces.iter().map(|(x, g)| (x - about).cross(g)).sum::<Vector3>() + moment;
                assert!(f.norm() < 1e-9 * scale, "{label} {} {body}: force {f}", case.name);
                assert!(m.norm() < 1e-9 * scale * design.wheel.radius, "{label} {} {body}: moment {m}", case.name);
            };
            let mut knuckle = vec![(c, f), at("upper_ball"), at("lower_ball"), at("tie_rod_outer")];
            if driven == "knuckle" {
                knuckle.push(at(part_joint));
            }
            check("knuckle", &knuckle, case.moment_nm * 1000.0, c);
            for (arm, ball, pivots) in
                [("upper_arm", "upper_ball", ["upper_front", "upper_rear"]), ("lower_arm", "lower_ball", ["lower_front", "lower_rear"])]
            {
                let (kb, fb) = at(ball);
                let mut forces = vec![(kb, -fb)];
                for p in pivots {
                    let (x, on_chassis) = at(p);
                    forces.push((x, -on_chassis));
                }
                if driven == arm {
                    forces.push(at(part_joint));
                }
                check(arm, &forces, Vector3::zeros(), kb);
            }
            if let Some(r) = spec.rocker() {
                let (e, on_part) = at("rod_outer");
                let (h, on_chassis) = at("damper_chassis");
                let mut forces = vec![(e, -on_part), (h, -on_chassis)];
                for p in ["rocker_axis_0", "rocker_axis_1"] {
                    let (x, g) = at(p);
                    forces.push((x, -g));
                }
                check("rocker", &forces, Vector3::zeros(), r.axis[0]);
                // The pivots share the component along the rocker's axis equally (docs/loads.md).
                let u = (r.axis[1] - r.axis[0]).normalize();
                let (a0, a1) = (at("rocker_axis_0").1.dot(&u), at("rocker_axis_1").1.dot(&u));
                assert!((a0 - a1).abs() < 1e-9 * scale, "{label} {}: rocker axial {a0} vs {a1}", case.name);
            }
            // And each arm's two pivots share their axis component.
            let h = &design.hardpoints;
            for (a, b, p, q) in
                [("upper_front", "upper_rear", h.upper_front, h.upper_rear), ("lower_front", "lower_rear", h.lower_front, h.lower_rear)]
            {
                let u = (q - p).normalize();
                assert!((at(a).1.dot(&u) - at(b).1.dot(&u)).abs() < 1e-9 * scale, "{label} {}: {a}/{b} axial share", case.name);
            }
            // The spring carries the damper's force; the rack holds the tie rod's y component.
            let axial = |i: &str| get(i).unwrap().1.unwrap();
            assert!((axial("spring") + axial("damper")).abs() < 1e-12 * scale);
            if design.rack.is_some() {
                assert!((axial("rack") + at("tie_rod_inner").1.y).abs() < 1e-12 * scale);
            }
        }
    }
}

/// The spring force is the virtual-work value from the kinematics alone: the work of the case's
/// force and moment over a millimetre of travel (rack held), divided by the motion ratio,
/// `(F·v_C + M·ω)/MR`: with the product's exact velocity analysis, and with the reference's
/// (Newton poses, Richardson differences) to 1e-6.
#[test]
fn the_spring_carries_the_virtual_work_value() {
    for (label, design, corner) in variants() {
        let rd = support::to_ref(&design);
        let ra = reference_actuation::to_ref(&design).unwrap();
        for case in cases(&design) {
            let l = statics::solve(&design, &corner, &case).unwrap();
            let spring = l.item("spring").unwrap().axial.unwrap();
            let rates = corner.rates(&l.pose).unwrap().travel;
            let m = corner.metrics(&l.pose);
            let mr = m.actuation.unwrap().motion_ratio;
            let work = case.force.dot(&rates.point(l.contact)) + (case.moment_nm * 1000.0).dot(&rates.omega);
            let exact = work / mr;
            assert!((spring - exact).abs() < 1e-9 * spring.abs().max(1.0), "{label} {}: {spring} vs {exact}", case.name);
            let r = reference_loads::virtual_work_spring(&rd, &ra, &ref_case(&case)).unwrap();
            assert!((spring - r).abs() < 1e-6 * spring.abs().max(1.0), "{label} {}: {spring} vs reference {r}", case.name);
        }
    }
}

/// A two-force member's force is along its own line, at both ends: the tie rod's on the knuckle
/// and on the rack, the rod's on its part, the damper's on the chassis; the spring equal and
/// opposite to the damper's tension.
#[test]
fn two_force_members_push_and_pull_along_their_lines() {
    for (label, design, corner) in variants() {
        for case in cases(&design) {
            let l = statics::solve(&design, &corner, &case).unwrap();
            let scale = largest(&l);
            let axial = |n: &str| l.item(n).unwrap().axial.unwrap();
            let force = |n: &str| l.item(n).unwrap().force.unwrap();
            let along = |f: Vector3, from: Point3, to: Point3, t: f64, what: &str| {
                let want = (to - from).normalize() * t;
                assert!((f - want).norm() < 1e-9 * scale, "{label} {} {what}: {f} vs {want}", case.name);
            };
            let (wct, rat) = (l.pose.tie_rod_outer, l.pose.tie_rod_inner);
            along(force("tie_rod_outer"), wct, rat, axial("tie_rod"), "tie rod on the knuckle");
            along(force("tie_rod_inner"), rat, wct, axial("tie_rod"), "tie rod on the rack");
            let act = l.pose.actuation.unwrap();
            let chassis = design.actuation.unwrap().damper_chassis;
            along(force("damper_chassis"), chassis, act.damper_end, axial("damper"), "damper on the chassis");
            match act.rocker_rod {
                Some(b) => along(force("rod_outer"), act.part_joint, b, axial("rod"), "rod on its part"),
                None => along(force("damper_outer"), act.damper_end, chassis, axial("damper"), "damper on its part"),
            }
            assert_eq!(axial("spring"), -axial("damper"));
            assert!(l.items.iter().filter(|i| i.kind == ItemKind::Member).all(|i| i.position.is_none() && i.force.is_none()));
        }
    }
}

/// A corner whose statics a designer checks on paper: both arms horizontal with their pivot axes
/// along x, the kingpin vertical at y = 500 (lower ball z = 100, upper z = 400), the wheel centre
/// at y = 600 (zero camber and toe: the contact point C = (0, 600, 0)), the tie rod horizontal
/// along y, and a vertical damper on the lower arm at y = 400, half way out.
///
/// With F = 3000 N up at C: the upper arm can hold no vertical force at its ball (its moment
/// about its pivot axis), the tie rod no force (the knuckle's moment about z), so the lower ball
/// takes all of F: f_D,z = −F on the knuckle. The knuckle's moment about x at C then gives the ball
/// joints' lateral pair: −400 f_U,y + 100 F − 100 f_D,y = 0 with f_D,y = −f_U,y, so f_U,y = F/3.
/// The lower arm's moment about its axis: 300 F + 200 T = 0, so the damper's tension T = −1.5 F
/// (the spring 4500 N, F over the motion ratio 2/3). The arms' pivots sit symmetric about the
/// load's plane x = 0: each takes half its arm's net force, on the chassis (0, 500, −750) at the
/// lower ones and (0, −500, 0) at the upper ones; along the lower legs (−100, 300, 0)/√100000 that
/// is 500·300/316.23 = 474.34 N of tension, and along the upper legs (−100, 250, 0)/√72500 it is
/// −500·250/269.26 = −464.24 N.
///
/// And a braking force F_x = −1000 N at C (case `brake`): the knuckle's moment about z at C, with
/// the joints' x forces summing to −F_x, leaves the tie rod (along y, 100 mm behind C) to take
/// T_y = −F_x on the knuckle: 1000 N of compression, the rack held by +1000 N. About y, only the
/// ball joints' x forces act (400 f_U,x + 100 f_D,x = 0): f_U,x = F_x/3, f_D,x = −4F_x/3. About x,
/// −400 f_U,y − 100 f_D,y − 250 T_y = 0 with f_U,y + f_D,y = F_x: f_U,y = f_D,y = F_x/2. Neither
/// arm's ball force has a vertical part, so the spring carries nothing. The upper arm's pivots
/// (its net force −f_U = (333.3, 500, 0) at KU, 250 mm out and 100 mm behind UF) take on the
/// chassis (166.7, −166.7, 0) at UF and (166.7, 666.7, 0) at UR; the lower arm's (−f_D =
/// (−1333.3, 500, 0), 300 mm out) (−666.7, 2250, 0) at DF and (−666.7, −1750, 0) at DR: each pair
/// splits its x (axial) force equally and balances the arm's moment about z (p₂ = (d × M)/|d|² −
/// u(F·u)/2 of docs/loads.md; e.g. the upper arm's M_z about UF is −100·500 − 250·333.3 =
/// −133 333 N·mm, and 200 mm of pivot axis turns it into ∓666.7 N of y at UR).
#[test]
fn a_statically_obvious_corner_gives_the_forces_worked_by_hand() {
    let out = wishbone(&["loads", "tests/data/loads-by-hand.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let rows: BTreeMap<(String, String), Row> = parse_csv(&stdout(&out)).into_iter().collect();
    let row = |item: &str| rows[&("bump".to_string(), item.to_string())];
    let f = 3000.0;
    let near = |got: V3, want: V3, what: &str| assert!(dist(got, want) < 1e-9 * f, "{what}: {got:?} vs {want:?}");
    near(row("contact").0.unwrap(), [0.0, 600.0, 0.0], "C");
    near(row("upper_ball").2.unwrap(), [0.0, f / 3.0, 0.0], "upper ball on the knuckle");
    near(row("lower_ball").2.unwrap(), [0.0, -f / 3.0, -f], "lower ball on the knuckle");
    near(row("damper_chassis").2.unwrap(), [0.0, 0.0, 1.5 * f], "damper on the chassis");
    for p in ["lower_front", "lower_rear"] {
        near(row(p).2.unwrap(), [0.0, f / 6.0, -f / 4.0], p);
        let axial = (f / 6.0) * 300.0 / 100_000f64.sqrt();
        assert!((row(p).1.unwrap() - axial).abs() < 1e-9 * f, "{p} axial {:?} vs {axial}", row(p).1);
        let shear = ((f / 6.0).powi(2) + (f / 4.0).powi(2) - axial * axial).sqrt();
        assert!((row(p).3.unwrap() - shear).abs() < 1e-9 * f, "{p} shear {:?} vs {shear}", row(p).3);
    }
    for p in ["upper_front", "upper_rear"] {
        near(row(p).2.unwrap(), [0.0, -f / 6.0, 0.0], p);
        let axial = -(f / 6.0) * 250.0 / 72_500f64.sqrt();
        assert!((row(p).1.unwrap() - axial).abs() < 1e-9 * f, "{p} axial {:?} vs {axial}", row(p).1);
    }
    for (item, want) in [("damper", -1.5 * f), ("spring", 1.5 * f), ("tie_rod", 0.0), ("rack", 0.0)] {
        assert!((row(item).1.unwrap() - want).abs() < 1e-9 * f, "{item}: {:?} vs {want}", row(item).1);
    }
    // The braking case: the tie rod and the rack carry it.
    let row = |item: &str| rows[&("brake".to_string(), item.to_string())];
    let fx = -1000.0;
    for (item, want) in [("tie_rod", fx), ("rack", -fx), ("spring", 0.0), ("damper", 0.0)] {
        assert!((row(item).1.unwrap() - want).abs() < 1e-9 * 1000.0, "brake {item}: {:?} vs {want}", row(item).1);
    }
    near(row("tie_rod_outer").2.unwrap(), [0.0, -fx, 0.0], "brake: tie rod on the knuckle");
    near(row("tie_rod_inner").2.unwrap(), [0.0, fx, 0.0], "brake: tie rod on the rack");
    near(row("upper_ball").2.unwrap(), [fx / 3.0, fx / 2.0, 0.0], "brake: upper ball");
    near(row("lower_ball").2.unwrap(), [-4.0 * fx / 3.0, fx / 2.0, 0.0], "brake: lower ball");
    near(row("upper_front").2.unwrap(), [-fx / 6.0, fx / 6.0, 0.0], "brake: upper front pivot");
    near(row("upper_rear").2.unwrap(), [-fx / 6.0, -2.0 * fx / 3.0, 0.0], "brake: upper rear pivot");
    near(row("lower_front").2.unwrap(), [2.0 * fx / 3.0, -2.25 * fx, 0.0], "brake: lower front pivot");
    near(row("lower_rear").2.unwrap(), [2.0 * fx / 3.0, 1.75 * fx, 0.0], "brake: lower rear pivot");
}

/// A pose where the mechanism moves without loading the spring (the damper's line through the
/// lower arm's pivot axis: the spring has no lever on the arm) is named as a dead centre, exit 2,
/// by every command, not answered with huge numbers.
#[test]
fn a_dead_centre_is_refused_naming_the_case() {
    let text = std::fs::read_to_string(root().join("tests/data/loads-by-hand.yaml")).unwrap();
    // Inboard along the arm's own line: through its pivot axis (y = 200, z = 100).
    let text = text.replace("damper_chassis: [0, 400, 400]", "damper_chassis: [0, 100, 100]");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dead.yaml");
    std::fs::write(&path, &text).unwrap();
    for cmd in ["loads", "check", "sweep"] {
        let out = wishbone(&[cmd, path.to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("loads.bump") && err.contains("dead centre"), "{cmd}: {err}");
        assert!(stdout(&out).is_empty());
    }
    // The library names it too, with the pose.
    let d = Design::parse(&text, "dead.yaml").unwrap();
    let c = Corner::new(&d).unwrap();
    match statics::solve(&d, &c, &d.loads[0]) {
        Err(statics::StaticsError::Singular { travel, rack, ratio }) => {
            assert_eq!((travel, rack), (0.0, 0.0));
            assert!(ratio < statics::SINGULAR_RATIO, "{ratio}");
        }
        other => panic!("{other:?}"),
    }
    // Near it, but not at it, the answer is finite and large: the refusal is for the dead centre.
    let near = text.replace("damper_chassis: [0, 100, 100]", "damper_chassis: [0, 100, 103]");
    let d = Design::parse(&near, "near.yaml").unwrap();
    let c = Corner::new(&d).unwrap();
    let l = statics::solve(&d, &c, &d.loads[0]).unwrap();
    assert!(l.item("spring").unwrap().axial.unwrap().abs() > 10.0 * 3000.0);
}

/// JSON and Parquet hold the CSV's rows: the same text columns, the same numbers bit for bit, nulls
/// where the CSV's cells are empty (Parquet read back by pyarrow, an independent reader).
#[test]
fn the_table_is_the_same_in_every_format() {
    let csv = stdout(&wishbone(&["loads", "designs/fsae-front.yaml"]));
    let rows = parse_csv(&csv);
    let json = wishbone(&["loads", "designs/fsae-front.yaml", "--format", "json"]);
    assert_eq!(json.status.code(), Some(0));
    let text = stdout(&json);
    // Valid JSON of as many objects; the numbers compared as text parsed by Rust's exact
    // `str::parse` (serde_json's own float parsing may be an ulp off).
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v.as_array().unwrap().len(), rows.len());
    let cols = ["x_mm", "y_mm", "z_mm", "axial_n", "force_x_n", "force_y_n", "force_z_n", "shear_n"];
    let flat = |r: &Row| -> Vec<Option<f64>> {
        let t = |v: Option<V3>, i: usize| v.map(|v| v[i]);
        vec![t(r.0, 0), t(r.0, 1), t(r.0, 2), r.1, t(r.2, 0), t(r.2, 1), t(r.2, 2), r.3]
    };
    let objects: Vec<&str> = text.lines().filter(|l| l.trim_start().starts_with('{')).collect();
    assert_eq!(objects.len(), rows.len());
    for (line, ((case, item), r)) in objects.iter().zip(&rows) {
        let body = line.trim().trim_start_matches('{').trim_end_matches(',').trim_end_matches('}');
        let fields: BTreeMap<&str, &str> =
            body.split(", ").map(|kv| kv.split_once(": ").unwrap()).map(|(k, v)| (k.trim_matches('"'), v)).collect();
        assert_eq!(fields["case"], format!("\"{case}\""));
        assert_eq!(fields["item"], format!("\"{item}\""));
        for (k, want) in cols.iter().zip(flat(r)) {
            let got = (fields[k] != "null").then(|| fields[k].parse::<f64>().unwrap());
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{case} {item} {k}");
        }
    }
    if std::process::Command::new("python3").args(["-c", "import pyarrow"]).output().map_or(true, |o| !o.status.success()) {
        return skip("pyarrow is not installed (.ci/run installs it)");
    }
    let dir = tempfile::tempdir().unwrap();
    let pq = dir.path().join("loads.parquet");
    let out = wishbone(&["loads", "designs/fsae-front.yaml", "--format", "parquet", "-o", pq.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // pyarrow prints the schema, the units and each row with Python's repr (the shortest text
    // that reads back as the same double), parsed here by Rust's exact `str::parse`.
    let script = "import sys, pyarrow.parquet as pq\n\
                  t = pq.read_table(sys.argv[1])\n\
                  print(' '.join(str(f.type) for f in t.schema))\n\
                  print(t.schema.metadata[b'wishbone.units'].decode())\n\
                  for r in t.to_pylist(): print(','.join('' if v is None else (v if isinstance(v, str) else repr(v)) for v in r.values()))";
    let out = std::process::Command::new("python3").args(["-c", script, pq.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let types: Vec<&str> = lines.next().unwrap().split(' ').collect();
    assert_eq!(types[..2], ["string", "string"]);
    assert!(types[2..].iter().all(|t| *t == "double"), "{types:?}");
    assert_eq!(types.len(), 10);
    let units = lines.next().unwrap();
    assert!(units.contains("\"axial_n\":\"N\"") && units.contains("\"x_mm\":\"mm\""), "{units}");
    let read: Vec<&str> = lines.collect();
    assert_eq!(read.len(), rows.len());
    for (line, ((case, item), r)) in read.iter().zip(&rows) {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!((c[0], c[1]), (case.as_str(), item.as_str()));
        for (j, want) in flat(r).into_iter().enumerate() {
            let got = (!c[2 + j].is_empty()).then(|| c[2 + j].parse::<f64>().unwrap());
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{case} {item} {}", cols[j]);
        }
    }
}

/// Load targets (`max_member_force_n`, `max_pickup_force_n`, over every case) gate CI: `check`
/// exits 1 and names the failing one in the JUnit; the value is the largest over the cases.
#[test]
fn load_targets_gate_ci() {
    let text = std::fs::read_to_string(root().join("designs/fsae-front.yaml")).unwrap();
    let (design, corner) = bundled("fsae-front.yaml");
    let all = statics::solve_all(&design, &corner).unwrap();
    let member = all.iter().map(CaseLoads::max_member_force).fold(0.0, f64::max);
    let pickup = all.iter().map(CaseLoads::max_pickup_force).fold(0.0, f64::max);
    // The largest member force is the braking case's lower front leg (5314.43 N), larger than
    // any two-force member's: the legs count.
    let braking = &all[1];
    assert_eq!(braking.max_member_force(), member);
    assert_eq!(braking.item("lower_front").unwrap().axial.unwrap(), member);
    let dir = tempfile::tempdir().unwrap();
    let strict =
        text.replace("max_member_force_n: 6000", &format!("max_member_force_n: 5000\n  max_pickup_force_n: {}", (pickup + 1.0).round()));
    let path = dir.path().join("strict.yaml");
    std::fs::write(&path, &strict).unwrap();
    let junit = dir.path().join("t.xml");
    let out = wishbone(&["check", path.to_str().unwrap(), "--junit", junit.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text_out = stdout(&out);
    let line = text_out.lines().find(|l| l.contains("max_member_force_n")).unwrap();
    assert!(line.trim_start().starts_with("FAIL") && line.contains("5314.43") && line.contains("over loads"), "{line}");
    let line = text_out.lines().find(|l| l.contains("max_pickup_force_n")).unwrap();
    assert!(line.trim_start().starts_with("PASS"), "{line}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("max_member_force_n over loads"), "{xml}");
    assert_eq!(xml.matches("<failure").count(), 1, "{xml}");
    // Met as bundled.
    let out = wishbone(&["check", "designs/fsae-front.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
    // And the report exits 1 on the failing one (its targets.xml too), without the 3D views.
    let rep = dir.path().join("rep");
    let out = wishbone(&["report", path.to_str().unwrap(), "--no-3d", "-q", "-o", rep.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(rep.join("targets.xml")).unwrap().matches("<failure").count(), 1);
}

/// The report's Loads section: every case with its members, its points and (with the views) its
/// coloured picture, and the worst-case table; the sheet shows that table in place of two charts.
#[test]
fn the_report_has_a_loads_section() {
    let dir = tempfile::tempdir().unwrap();
    let rep = dir.path().join("rep");
    let out = wishbone(&["report", "designs/fsae-front.yaml", "--no-3d", "-q", "-o", rep.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let html = std::fs::read_to_string(rep.join("index.html")).unwrap();
    let section = &html[html.find("<section id=\"loads\">").expect("a Loads section")..];
    let section = &section[..section.find("</section>").unwrap()];
    assert!(html.contains("<a href=\"#loads\">Loads</a>"));
    let (design, corner) = bundled("fsae-front.yaml");
    for l in statics::solve_all(&design, &corner).unwrap() {
        assert!(section.contains(&format!("Case <code>{}</code>", l.case)), "{}", l.case);
        // Every member's axial force and every point's force as the page prints it (one decimal).
        for (name, f) in l.members() {
            assert!(section.contains(&format!("<code>{name}</code></td><td class=\"num\">{f:.1}</td>")), "{} {name} {f:.1}", l.case);
        }
        for i in l.items.iter().filter(|i| matches!(i.kind, ItemKind::Chassis | ItemKind::Joint)) {
            assert!(section.contains(&format!("<code>{}</code></td><td class=\"unit\">", i.name)), "{} {}", l.case, i.name);
            assert!(section.contains(&format!("{:.1}", i.force.unwrap().norm())), "{} {}", l.case, i.name);
        }
    }
    // The worst table: the rod's largest compression is the bump case's.
    assert!(section.contains("<code>rod</code></td><td class=\"num\">—</td><td class=\"num\">-4119.8 (bump)</td>"), "{section}");
    assert!(section.contains("not rendered"), "--no-3d says the views are missing");
}
