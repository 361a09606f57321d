//! The anti-roll bar (docs/actuation.md) against an independent reference.
//!
//! The reference shares nothing with the product's closed form: the corner's pose is the Newton
//! solution of `reference.rs`, the driving part's motion is read off it as `reference_actuation.rs`
//! does (an arm's turn from where its ball joint went, the knuckle's rigid motion, the rocker's θ by
//! Newton on the rod's length), and the lever angle β is found by Newton's method on the drop link's
//! own length constraint `|R(u, β)(L₀ − O) + O − E|² = Ld²`, R a rotation matrix by Rodrigues'
//! formula (no half-angle substitution, no A cos + B sin + C). dβ/d travel is a Richardson-extrapolated
//! central difference of Newton-solved β (h = 0.5 and 0.25 mm: the h² term cancels, the h⁴ term is
//! below 1e-9 relative here, and β's solve to 1e-15 rad gives a rounding error of about 1e-13 rad/mm).
//! The right-hand bar end is solved in the mirrored geometry itself: the right lever turns about the
//! mirror image of the axis, its right-handed angle there is γ, and its angle "in its own mirrored
//! sense" is −γ (a reflection turns right-handed rotations into left-handed ones).

use crate::reference::{self, add, cross, dot, mat_vec, norm, sub, unit, RefDesign, RefPose, V3};
use crate::reference_actuation::{self as refact, rotation, RefActuation, RefPart};
use crate::support::{parse, root, stderr, to_ref, wishbone};
use wishbone::design::{BarDrivenBy, Design};
use wishbone::Corner;

/// The car's example front corner (the contract's worked example of the car): the bundled fsae-front.yaml with a bar on its rocker.
pub const CAR_FRONT: &str = "tests/data/car-front-arb.yaml";

fn car_front_text() -> String {
    std::fs::read_to_string(root().join(CAR_FRONT)).unwrap()
}

/// The example corner with its `anti_roll_bar:` block replaced by `bar` (indented two spaces).
pub fn with_bar(bar: &str) -> String {
    let text = car_front_text();
    let head = text.split("  anti_roll_bar:").next().unwrap();
    format!("{head}{bar}")
}

/// A bar for each driving part (the rocker's is the SPEC example's own): each drop link nearly
/// square to its lever, as a real one is.
pub fn bar_on(part: &str) -> String {
    let (link, axis, end) = match part {
        "rocker" => return car_front_text().split("  anti_roll_bar:").nth(1).map(|b| format!("  anti_roll_bar:{b}")).unwrap(),
        "lower_arm" => ("[20, 300, 125]", "[[-100, 300, 230], [-100, 0, 230]]", "[20, 300, 230]"),
        "upper_arm" => ("[-20, 320, 318]", "[[-140, 320, 220], [-140, 0, 220]]", "[-20, 320, 220]"),
        "knuckle" => ("[20, 540, 240]", "[[-100, 500, 400], [-100, 0, 400]]", "[20, 500, 400]"),
        other => panic!("{other}"),
    };
    format!(
        "  anti_roll_bar:\n    driven_by: {part}\n    link_outer: {link}\n    lever_axis: {axis}\n    lever_end: {end}\n    shaft: {{ outer_diameter: 16, inner_diameter: 12, length: 400, shear_modulus_gpa: 79.3 }}\n"
    )
}

/// The bar as plain numbers.
#[derive(Debug, Clone, Copy)]
pub struct RefBar {
    /// `None`: on the rocker.
    pub part: Option<RefPart>,
    pub link_outer: V3,
    pub axis: [V3; 2],
    pub lever_end: V3,
}

pub fn to_ref_bar(d: &Design) -> Option<RefBar> {
    let b = d.actuation.as_ref()?.anti_roll_bar.as_ref()?;
    let p = |p: wishbone::math::Point3| [p.x, p.y, p.z];
    Some(RefBar {
        part: match b.driven_by {
            BarDrivenBy::Rocker => None,
            BarDrivenBy::LowerArm => Some(RefPart::Lower),
            BarDrivenBy::UpperArm => Some(RefPart::Upper),
            BarDrivenBy::Knuckle => Some(RefPart::Knuckle),
        },
        link_outer: p(b.link_outer),
        axis: [p(b.lever_axis[0]), p(b.lever_axis[1])],
        lever_end: p(b.lever_end),
    })
}

/// `p` turned by `angle` about the axis through `axis[0]` towards `axis[1]`.
fn turn(axis: [V3; 2], p: V3, angle: f64) -> V3 {
    let u = unit(sub(axis[1], axis[0]));
    add(axis[0], mat_vec(&rotation(u, angle), sub(p, axis[0])))
}

/// The lever's right-handed angle about `axis` that puts its joint (at `end0` at angle 0) at
/// `length` from `e`, by Newton's method from `start`; `None` where it does not converge (the link
/// cannot reach).
pub fn solve_lever(axis: [V3; 2], end0: V3, length: f64, e: V3, start: f64) -> Option<f64> {
    let u = unit(sub(axis[1], axis[0]));
    let mut beta = start;
    for _ in 0..100 {
        let l = turn(axis, end0, beta);
        let w = sub(l, e);
        let f = dot(w, w) - length * length;
        // d/dβ R(β)v = u × R(β)v.
        let df = 2.0 * dot(w, cross(u, sub(l, axis[0])));
        if df.abs() < 1e-12 {
            return None;
        }
        let step = (f / df).clamp(-0.2, 0.2);
        beta -= step;
        if step.abs() < 1e-16 {
            break;
        }
    }
    let w = sub(turn(axis, end0, beta), e);
    ((dot(w, w) - length * length).abs() < 1e-9).then_some(beta)
}

/// The drop link's joint on its part at a reference pose, the rocker (if it drives it) at θ.
fn link_joint(d: &RefDesign, a: &RefActuation, bar: &RefBar, p: &RefPose, theta: Option<f64>) -> V3 {
    match bar.part {
        None => turn(a.rocker.expect("a rocker").axis, bar.link_outer, theta.expect("θ")),
        Some(part) => refact::part_joint(d, &RefActuation { part, joint: bar.link_outer, ..*a }, p),
    }
}

/// One side's bar at a reference pose: β (rad), the drop link's two joints.
#[derive(Debug, Clone, Copy)]
pub struct RefLever {
    pub beta: f64,
    pub link_outer: V3,
    pub lever_end: V3,
}

/// The lever at the reference pose `p`, continuing θ and β from `theta0` and `beta0`.
fn lever_at(d: &RefDesign, a: &RefActuation, bar: &RefBar, p: &RefPose, theta0: f64, beta0: f64) -> Option<(f64, RefLever)> {
    let rocker = refact::solve_rocker(a, refact::part_joint(d, a, p), theta0)?;
    let e = link_joint(d, a, bar, p, rocker.theta);
    let length = norm(sub(bar.lever_end, bar.link_outer));
    let beta = solve_lever(bar.axis, bar.lever_end, length, e, beta0)?;
    Some((rocker.theta.unwrap_or(0.0), RefLever { beta, link_outer: e, lever_end: turn(bar.axis, bar.lever_end, beta) }))
}

/// The left lever at (travel, rack), continued from the design in steps of at most 2 mm.
pub fn lever(d: &RefDesign, a: &RefActuation, bar: &RefBar, travel: f64, rack: f64) -> Option<RefLever> {
    let steps = (travel.abs() / 2.0).ceil().max(1.0) as usize;
    let (mut theta, mut beta, mut last) = (0.0, 0.0, None);
    for i in 1..=steps {
        let p = reference::solve_pose(d, travel * i as f64 / steps as f64, rack)?;
        let (t, l) = lever_at(d, a, bar, &p, theta, beta)?;
        (theta, beta, last) = (t, l.beta, Some(l));
    }
    last
}

/// dβ/d travel (rad/mm), Richardson-extrapolated central differences of Newton-solved β.
pub fn lever_rate(d: &RefDesign, a: &RefActuation, bar: &RefBar, travel: f64, rack: f64) -> Option<f64> {
    let b = |t: f64| lever(d, a, bar, t, rack).map(|l| l.beta);
    let diff = |h: f64| Some((b(travel + h)? - b(travel - h)?) / (2.0 * h));
    let (d1, d2) = (diff(0.5)?, diff(0.25)?);
    Some((4.0 * d2 - d1) / 3.0)
}

fn mirror(p: V3) -> V3 {
    [p[0], -p[1], p[2]]
}

/// The right-hand lever's angle in its own mirrored sense: the right corner is the mirror of the
/// left at −rack, so its drop-link joint is the mirror of the left corner's at (travel, −rack); the
/// right lever turns about the mirrored axis, solved there by Newton, and its right-handed angle γ
/// there is −β_right.
pub fn right_lever(d: &RefDesign, a: &RefActuation, bar: &RefBar, travel: f64, rack: f64) -> Option<f64> {
    let axis = [mirror(bar.axis[0]), mirror(bar.axis[1])];
    let length = norm(sub(bar.lever_end, bar.link_outer));
    // Continued from the design in 2 mm steps, as the left one.
    let steps = (travel.abs() / 2.0).ceil().max(1.0) as usize;
    let mut gamma = 0.0;
    for i in 1..=steps {
        let t = travel * i as f64 / steps as f64;
        let e_t = mirror(lever(d, a, bar, t, -rack)?.link_outer);
        gamma = solve_lever(axis, mirror(bar.lever_end), length, e_t, gamma)?;
    }
    Some(-gamma)
}

/// A design with the example's actuation and the bar `bar`, and its corner.
fn design_with(bar: &str) -> (Design, Corner) {
    parse(&with_bar(bar))
}

const PARTS: [&str; 4] = ["rocker", "lower_arm", "upper_arm", "knuckle"];

/// The contract's worked example of the car: "The front lever turns −0.105401°/mm of travel" at design.
#[test]
fn the_spec_example_lever_rate_is_reproduced() {
    let (design, corner) = crate::support::load(&root().join(CAR_FRONT));
    let m = corner.bar_lever(corner.design_pose()).expect("a bar");
    assert!(m.lever.abs() < 1e-12, "β is 0 at design: {}", m.lever);
    let rate_deg = m.lever_rate.to_degrees();
    assert_eq!(format!("{rate_deg:.6}"), "-0.105401", "{rate_deg}");
    // And the reference agrees to the printed digits, by its own means.
    let (r, a, b) = (to_ref(&design), refact::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
    let theirs = lever_rate(&r, &a, &b, 0.0, 0.0).unwrap().to_degrees();
    assert_eq!(format!("{theirs:.6}"), "-0.105401", "{theirs}");
    // The bar's rate: 120 N·m/deg is 120·180/π N·m/rad.
    assert_eq!(corner.bar().unwrap().rate_nm_per_rad(), 120.0_f64.to_degrees());
}

/// β and dβ/d travel against the reference over the travel sweep and at rack ±20, for a bar on each
/// of the four parts; the drop link's length along the product's sweep to 1e-9 mm.
#[test]
fn the_lever_agrees_with_newton_on_the_drop_link_for_every_driving_part() {
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    for part in PARTS {
        let (design, corner) = design_with(&bar_on(part));
        let (r, a, b) = (to_ref(&design), refact::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
        let length = corner.bar().unwrap().link_length();
        assert_eq!(length, norm(sub(b.lever_end, b.link_outer)));
        let mut moved = 0.0_f64;
        for rack in [0.0, -20.0, 20.0] {
            let slice = corner.at_rack(rack).unwrap();
            for travel in wishbone::math::linspace(-30.0, 30.0, 13) {
                let pose = slice.pose_at_travel(travel).unwrap();
                let m = corner.bar_lever(&pose).unwrap();
                let bp = pose.actuation.unwrap().bar.unwrap();
                let ours_len = (bp.lever_end - bp.link_outer).norm();
                assert!((ours_len - length).abs() < 1e-9, "{part} travel {travel} rack {rack}: link {ours_len} vs {length}");
                let theirs = lever(&r, &a, &b, travel, rack).unwrap();
                let e = (m.lever - theirs.beta).to_degrees().abs();
                assert!(e < 1e-9, "{part} travel {travel} rack {rack}: β {} vs {}", m.lever.to_degrees(), theirs.beta.to_degrees());
                let p_err = (bp.lever_end - wishbone::math::point(theirs.lever_end)).norm();
                assert!(p_err < 1e-9, "{part}: lever end {p_err} mm off");
                let rate = lever_rate(&r, &a, &b, travel, rack).unwrap();
                let rel = (m.lever_rate - rate).abs() / rate.abs().max(1e-6);
                assert!(rel < 1e-6, "{part} travel {travel} rack {rack}: β' {} vs {} ({rel:e})", m.lever_rate, rate);
                worst = (worst.0.max(e), worst.1.max(rel), worst.2.max((ours_len - length).abs()));
                moved = moved.max(m.lever.abs());
            }
        }
        // Each bar really turns: a lever that stood still would pass the rest trivially.
        assert!(moved > 0.05, "{part}: the lever hardly moves ({moved} rad)");
    }
    eprintln!("bar vs Newton: β to {:e}°, β' to {:e} relative, drop link to {:e} mm", worst.0, worst.1, worst.2);
}

/// ψ = β_L − β_R: nothing in heave (both sides at the same travel), and the product's roll twist
/// equals the reference's, the right lever solved in the mirrored geometry.
#[test]
fn the_twist_is_zero_in_heave_and_agrees_in_roll() {
    for part in ["rocker", "knuckle"] {
        let (design, corner) = design_with(&bar_on(part));
        let (r, a, b) = (to_ref(&design), refact::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
        for travel in [-20.0, 0.0, 15.0] {
            let psi = lever(&r, &a, &b, travel, 0.0).unwrap().beta - right_lever(&r, &a, &b, travel, 0.0).unwrap();
            assert!(psi.abs() < 1e-12, "{part}: heave {travel} mm twists the bar by {psi} rad");
        }
        let flat = corner.roll_point(0.0, 0.0).unwrap();
        assert_eq!(flat.arb_twist(), Some(0.0));
        for roll in [-2.0, 1.0, 2.5] {
            let p = corner.roll_point(roll, 0.0).unwrap();
            let ours = p.arb_twist().unwrap();
            let theirs = lever(&r, &a, &b, p.travel_left_mm, 0.0).unwrap().beta - right_lever(&r, &a, &b, p.travel_right_mm, 0.0).unwrap();
            assert!(ours.abs() > 1e-3, "{part} roll {roll}: the bar hardly twists ({ours} rad)");
            assert!((ours - theirs).abs() < 1e-9, "{part} roll {roll}: ψ {ours} vs {theirs}");
            // dψ/dφ against the reference's Richardson-extrapolated central difference (h = 0.1°,
            // 0.05°: a plain one at 0.05° is off by 1.5e-5 relative, ψ being that curved in φ) over
            // the product's own roll points' travels.
            let at = |phi: f64| {
                let q = corner.roll_point(phi, 0.0).unwrap();
                lever(&r, &a, &b, q.travel_left_mm, 0.0).unwrap().beta - right_lever(&r, &a, &b, q.travel_right_mm, 0.0).unwrap()
            };
            let diff = |h: f64| (at(roll + h) - at(roll - h)) / (2.0 * h).to_radians();
            let fd = (4.0 * diff(0.05) - diff(0.1)) / 3.0;
            let rate = p.arb_twist_per_roll.unwrap();
            assert!((rate - fd).abs() / fd.abs() < 1e-5, "{part} roll {roll}: dψ/dφ {rate} vs {fd}");
        }
    }
}

/// Mirror symmetry: φ ↦ −φ flips the twist, and a design without a bar has none.
#[test]
fn the_twist_flips_with_the_roll_and_is_absent_without_a_bar() {
    let (_, corner) = design_with(&bar_on("rocker"));
    let (p, m) = (corner.roll_point(2.0, 0.0).unwrap(), corner.roll_point(-2.0, 0.0).unwrap());
    assert_eq!(p.arb_twist().unwrap(), -m.arb_twist().unwrap());
    assert_eq!(p.arb_twist_per_roll, m.arb_twist_per_roll);
    let (_, plain) = crate::support::load(&root().join("designs/road-front.yaml"));
    let q = plain.roll_point(2.0, 0.0).unwrap();
    assert_eq!((q.arb_twist(), q.arb_twist_per_roll), (None, None));
    assert!(plain.bar().is_none() && plain.bar_lever(plain.design_pose()).is_none());
}

/// The shaft's rate: G·J/L with J = π(Do⁴ − Di⁴)/32, in N·m/rad, worked by hand here.
#[test]
fn the_shaft_rate_is_g_j_over_l() {
    let (_, corner) = design_with(&bar_on("lower_arm"));
    let j = std::f64::consts::PI * (16.0_f64.powi(4) - 12.0_f64.powi(4)) / 32.0; // mm⁴
    let want = 79.3e9 * (j * 1e-12) / 0.4; // Pa · m⁴ / m
    let got = corner.bar().unwrap().rate_nm_per_rad();
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
}

/// Every bad bar is exit 2 naming the file, the key and its line.
#[test]
fn every_bad_bar_is_exit_2_naming_the_key() {
    let good = bar_on("lower_arm");
    let cases: Vec<(&str, String, &str)> = vec![
        ("unknown key", good.replace("    lever_end:", "    lever_tip: [1, 2, 3]\n    lever_end:"), "unknown field `lever_tip`"),
        ("bad driven_by", good.replace("driven_by: lower_arm", "driven_by: chassis"), "driven_by"),
        ("missing link_outer", good.replace("    link_outer: [20, 300, 125]\n", ""), "link_outer"),
        (
            "non-finite point",
            good.replace("link_outer: [20, 300, 125]", "link_outer: [20, .nan, 125]"),
            "actuation.anti_roll_bar.link_outer[1]",
        ),
        (
            "axis points coincide",
            good.replace("[[-100, 300, 230], [-100, 0, 230]]", "[[-100, 300, 230], [-100, 300, 230]]"),
            "actuation.anti_roll_bar.lever_axis",
        ),
        (
            "lever end on the axis",
            good.replace("lever_end: [20, 300, 230]", "lever_end: [-100, 150, 230]"),
            "actuation.anti_roll_bar.lever_end",
        ),
        ("zero-length link", good.replace("link_outer: [20, 300, 125]", "link_outer: [20, 300, 230]"), "actuation.anti_roll_bar.lever_end"),
        // The link along the lever's arm: the drop link cannot reach (a dead centre).
        ("dead centre", good.replace("link_outer: [20, 300, 125]", "link_outer: [120, 300, 230]"), "dead centre"),
        ("rate and shaft", good.replace("    shaft:", "    rate_nm_per_deg: 60\n    shaft:"), "not both"),
        ("no rate", good.split("    shaft:").next().unwrap().to_string(), "rate_nm_per_deg"),
        (
            "rate not positive",
            good.replace(
                "    shaft: { outer_diameter: 16, inner_diameter: 12, length: 400, shear_modulus_gpa: 79.3 }",
                "    rate_nm_per_deg: -5",
            ),
            "actuation.anti_roll_bar.rate_nm_per_deg",
        ),
        ("inner ≥ outer", good.replace("inner_diameter: 12", "inner_diameter: 16"), "actuation.anti_roll_bar.shaft.inner_diameter"),
        ("inner negative", good.replace("inner_diameter: 12", "inner_diameter: -1"), "actuation.anti_roll_bar.shaft.inner_diameter"),
        ("length zero", good.replace("length: 400", "length: 0"), "actuation.anti_roll_bar.shaft.length"),
        (
            "modulus zero",
            good.replace("shear_modulus_gpa: 79.3", "shear_modulus_gpa: 0"),
            "actuation.anti_roll_bar.shaft.shear_modulus_gpa",
        ),
        ("shaft unknown key", good.replace("length: 400", "length: 400, grade: 4140"), "unknown field `grade`"),
        ("outer not positive", good.replace("outer_diameter: 16", "outer_diameter: 0"), "actuation.anti_roll_bar.shaft.outer_diameter"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (what, bar, needle) in cases {
        let path = dir.path().join("bad-bar.yaml");
        std::fs::write(&path, with_bar(&bar)).unwrap();
        let out = wishbone(&["check", path.to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(needle), "{what}: {err}");
        assert!(err.contains("bad-bar.yaml:"), "{what}: names the file and line: {err}");
        assert!(!err.contains("panicked"), "{what}: {err}");
    }
    // `rocker` on a direct-acting actuation.
    let text = with_bar(&bar_on("rocker"));
    let direct = text
        .replace("  kind: rocker  ", "  kind: direct  ")
        .lines()
        .filter(|l| {
            !["rod_outer:", "rocker_axis:", "rocker_rod:", "rocker_damper:"].contains(&l.trim_start().split(' ').next().unwrap_or(""))
        })
        .collect::<Vec<_>>()
        .join("\n")
        .replace("  damper_chassis:", "  damper_outer: [-5, 520, 135]\n  damper_chassis:");
    let path = dir.path().join("direct.yaml");
    std::fs::write(&path, &direct).unwrap();
    let out = wishbone(&["check", path.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("actuation.anti_roll_bar.driven_by") && err.contains("no rocker"), "{err}");
}
