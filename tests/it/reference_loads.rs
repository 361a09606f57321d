//! Independent reference for the quasi-static loads of a corner (docs/loads.md).
//!
//! Shares nothing with the product's solver: the pose comes from the Newton solver of
//! `reference.rs` and the actuation (rocker angle, damper end) from `reference_actuation.rs`; the
//! statics are written here from scratch, as one dense linear system of the FULL equilibrium of
//! every body, solved by this file's own Gaussian elimination with partial pivoting.
//!
//! Bodies and unknowns (every force in N, every moment in N·mm):
//! - the knuckle (wheel, hub, upright): the load case acts on it at the contact point C (force F,
//!   moment M about C, given in N·m and converted to N·mm);
//! - the upper and the lower arm: two spherical chassis pivots each (3 unknown components each),
//!   a spherical ball joint to the knuckle (3 unknown components: the force ON THE KNUCKLE);
//! - the tie rod: a two-force member from the knuckle's tie_rod_outer to the rack's (or chassis')
//!   tie_rod_inner, one unknown tension;
//! - rocker actuation: the rod (two-force member, one tension) from rod_outer on the driving part
//!   (lower arm, upper arm or knuckle) to rocker_rod on the rocker; the rocker (two spherical
//!   chassis pivots at rocker_axis[0] and rocker_axis[1], 3 unknowns each); the damper (two-force
//!   member, one tension) from rocker_damper to damper_chassis;
//! - direct actuation: the damper (two-force member, one tension) from damper_outer on the
//!   driving part to damper_chassis.
//!
//! A two-force member of tension t between A and B pushes on the body at A with t·unit(B − A)
//! (positive t pulls A toward B). Equations: six per body (three forces, three moments about a
//! point of that body; each moment row is divided by that body's size so that its coefficients are
//! of the order of the force rows'), plus, for each arm and for the rocker, "the two chassis pivots
//! take equal components along the pivot axis". Rocker corner: 27 unknowns, 27 equations; direct:
//! 20 and 20. The spring acts along the damper: the spring's force is minus the damper's tension
//! (positive in compression), no preload.
//!
//! `virtual_work_spring` gets the spring force a second, independent way: by virtual work on the
//! one-degree-of-freedom mechanism (rack held), (F·v_C + M·ω) / motion ratio, with v_C and ω the
//! knuckle's velocity field per mm of travel (implicit-function theorem in `reference.rs`) and the
//! motion ratio a Richardson-extrapolated central difference of the damper length
//! (`reference_actuation::quantities`).
#![allow(dead_code)]

use crate::reference::{add, contact_point, cross, dot, norm, scale, sub, twist_travel, unit, RefDesign, V3};
use crate::reference_actuation::{self as act, RefActuation, RefPart};
use std::collections::BTreeMap;

/// One load case: `force` (N) and `moment_nm` (N·m, about C) on the wheel at the contact point C
/// of the pose at (`travel`, `rack`) mm, body axes.
#[derive(Debug, Clone, Copy)]
pub struct RefLoadCase {
    pub force: V3,
    pub moment_nm: V3,
    pub travel: f64,
    pub rack: f64,
}

/// One row of docs/loads.md's table: where (pose position), the force vector (N), the axial force (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefItem {
    pub position: Option<V3>,
    pub force: Option<V3>,
    pub axial: Option<f64>,
}

/// Every item of the corner, by docs/loads.md's name, and the contact point C of the pose.
#[derive(Debug, Clone)]
pub struct RefLoads {
    pub items: BTreeMap<&'static str, RefItem>,
    pub contact: V3,
}

// ----------------------------------------------------------------------------------------------
// Linear algebra
// ----------------------------------------------------------------------------------------------

/// Solves `a·x = b` by Gaussian elimination with partial pivoting; None when a pivot is below
/// 1e-12 of the matrix's largest entry (singular to working precision) or the result is not finite.
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
fn gauss(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let big = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(big > 0.0 && big.is_finite()) {
        return None;
    }
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if !(a[p][k].abs() > 1e-12 * big) {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                for j in k..n {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// `p` turned by `theta` (rad, right hand) about the line through `o` along the unit `u`
/// (Rodrigues' formula on the vector).
fn rotate_about(p: V3, o: V3, u: V3, theta: f64) -> V3 {
    let v = sub(p, o);
    let (s, c) = theta.sin_cos();
    add(o, add(add(scale(v, c), scale(cross(u, v), s)), scale(u, dot(u, v) * (1.0 - c))))
}

// ----------------------------------------------------------------------------------------------
// The equilibrium system
// ----------------------------------------------------------------------------------------------

/// One body's six rows: forces at `row..row+3`, moments about `o` at `row+3..row+6`, divided by `len`.
struct Body {
    row: usize,
    o: V3,
    len: f64,
}

impl Body {
    fn new(row: usize, points: &[V3]) -> Body {
        let o = scale(points.iter().fold([0.0; 3], |s, &p| add(s, p)), 1.0 / points.len() as f64);
        let len = points.iter().map(|&p| norm(sub(p, o))).fold(0.0f64, f64::max).max(1.0);
        Body { row, o, len }
    }
}

struct System {
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
}

#[allow(clippy::needless_range_loop)]
impl System {
    fn new(n: usize) -> System {
        System { a: vec![vec![0.0; n]; n], b: vec![0.0; n] }
    }

    /// The body feels `sign` times the unknown vector at columns `col..col+3`, applied at `at`.
    fn vector(&mut self, body: &Body, col: usize, sign: f64, at: V3) {
        let r = sub(at, body.o);
        // r × X = [r]× X.
        let skew = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
        for i in 0..3 {
            self.a[body.row + i][col + i] += sign;
            for j in 0..3 {
                self.a[body.row + 3 + i][col + j] += sign * skew[i][j] / body.len;
            }
        }
    }

    /// The body feels the unknown scalar at column `col` times `dir`, applied at `at`.
    fn scalar(&mut self, body: &Body, col: usize, dir: V3, at: V3) {
        let m = cross(sub(at, body.o), dir);
        for i in 0..3 {
            self.a[body.row + i][col] += dir[i];
            self.a[body.row + 3 + i][col] += m[i] / body.len;
        }
    }

    /// The body feels the known force `f` at `at` and the known moment `moment` (N·mm).
    fn known(&mut self, body: &Body, f: V3, at: V3, moment: V3) {
        let m = add(cross(sub(at, body.o), f), moment);
        for i in 0..3 {
            self.b[body.row + i] -= f[i];
            self.b[body.row + 3 + i] -= m[i] / body.len;
        }
    }

    /// Row `row`: (X_a − X_b)·axis = 0 for the unknown vectors at columns `ca` and `cb`.
    fn equal_axial(&mut self, row: usize, ca: usize, cb: usize, axis: V3) {
        for i in 0..3 {
            self.a[row][ca + i] += axis[i];
            self.a[row][cb + i] -= axis[i];
        }
    }
}

// Columns. Pivot unknowns: the force ON THE ARM (or rocker) FROM THE CHASSIS; ball unknowns: the
// force ON THE KNUCKLE FROM THE ARM; scalars: tensions.
const UF: usize = 0;
const UR: usize = 3;
const LF: usize = 6;
const LR: usize = 9;
const BU: usize = 12;
const BL: usize = 15;
const TIE: usize = 18;
const DAMPER: usize = 19;
const ROD: usize = 20;
const R0: usize = 21;
const R1: usize = 24;

/// The quasi-static loads of one case, or None when the pose cannot be solved or the system is
/// singular (e.g. a pivot axis with the rod's line in it).
pub fn solve(d: &RefDesign, a: &RefActuation, case: &RefLoadCase) -> Option<RefLoads> {
    let (pose, ap) = act::solve(d, a, case.travel, case.rack)?;
    let c = contact_point(pose.wheel_center, pose.spin_axis, d.radius);
    let (uf, ur, ku) = (pose.upper_front, pose.upper_rear, pose.upper_ball);
    let (lf, lr, kd) = (pose.lower_front, pose.lower_rear, pose.lower_ball);
    let (rat, wct) = (pose.tie_rod_inner, pose.tie_rod_outer);
    // The rod's (rocker) or the damper's (direct) joint on the driving part.
    let p = act::part_joint(d, a, &pose);
    let dc = a.damper_chassis;
    // The rocker in this pose: its pivots, its rod joint, its damper joint.
    let rocker = match a.rocker {
        Some(r) => {
            let theta = ap.theta?;
            let u = unit(sub(r.axis[1], r.axis[0]));
            let q = rotate_about(r.rod, r.axis[0], u, theta);
            Some((r.axis[0], r.axis[1], q, ap.damper_end))
        }
        None => None,
    };
    let n = if rocker.is_some() { 27 } else { 20 };
    let mut sys = System::new(n);

    let on_part = |part: RefPart| a.part == part;
    let with_p = |pts: &[V3], part: RefPart| {
        let mut v = pts.to_vec();
        if on_part(part) {
            v.push(p);
        }
        v
    };
    let knuckle = Body::new(0, &with_p(&[c, ku, kd, wct], RefPart::Knuckle));
    let upper = Body::new(6, &with_p(&[uf, ur, ku], RefPart::Upper));
    let lower = Body::new(12, &with_p(&[lf, lr, kd], RefPart::Lower));
    let rocker_body = rocker.map(|(o0, o1, q, dm)| Body::new(18, &[o0, o1, q, dm]));
    let extra = if rocker.is_some() { 24 } else { 18 };

    // Knuckle: the case, the two ball joints, the tie rod.
    sys.known(&knuckle, case.force, c, scale(case.moment_nm, 1000.0));
    sys.vector(&knuckle, BU, 1.0, ku);
    sys.vector(&knuckle, BL, 1.0, kd);
    sys.scalar(&knuckle, TIE, unit(sub(rat, wct)), wct);
    // Arms: the chassis at the pivots, the knuckle at the ball (reaction of the ball unknown).
    sys.vector(&upper, UF, 1.0, uf);
    sys.vector(&upper, UR, 1.0, ur);
    sys.vector(&upper, BU, -1.0, ku);
    sys.vector(&lower, LF, 1.0, lf);
    sys.vector(&lower, LR, 1.0, lr);
    sys.vector(&lower, BL, -1.0, kd);
    sys.equal_axial(extra, UF, UR, unit(sub(uf, ur)));
    sys.equal_axial(extra + 1, LF, LR, unit(sub(lf, lr)));
    // The driving part feels the rod (rocker) or the damper (direct) at p.
    let part = match a.part {
        RefPart::Knuckle => &knuckle,
        RefPart::Upper => &upper,
        RefPart::Lower => &lower,
    };
    match (rocker, &rocker_body) {
        (Some((o0, o1, q, dm)), Some(rb)) => {
            sys.scalar(part, ROD, unit(sub(q, p)), p);
            sys.scalar(rb, ROD, unit(sub(p, q)), q);
            sys.scalar(rb, DAMPER, unit(sub(dc, dm)), dm);
            sys.vector(rb, R0, 1.0, o0);
            sys.vector(rb, R1, 1.0, o1);
            sys.equal_axial(extra + 2, R0, R1, unit(sub(o1, o0)));
        }
        _ => sys.scalar(part, DAMPER, unit(sub(dc, p)), p),
    }

    let x = gauss(sys.a, sys.b)?;
    let v = |col: usize| [x[col], x[col + 1], x[col + 2]];
    let mut items = BTreeMap::new();
    let mut put = |name: &'static str, position: Option<V3>, force: Option<V3>, axial: Option<f64>| {
        items.insert(name, RefItem { position, force, axial });
    };
    // Arm pivots: the force on the chassis, its component along the leg toward the ball.
    for (name, col, pivot, ball) in
        [("upper_front", UF, uf, ku), ("upper_rear", UR, ur, ku), ("lower_front", LF, lf, kd), ("lower_rear", LR, lr, kd)]
    {
        let f = scale(v(col), -1.0);
        put(name, Some(pivot), Some(f), Some(dot(f, unit(sub(ball, pivot)))));
    }
    put("upper_ball", Some(ku), Some(v(BU)), None);
    put("lower_ball", Some(kd), Some(v(BL)), None);
    let tie = x[TIE];
    put("tie_rod_outer", Some(wct), Some(scale(unit(sub(rat, wct)), tie)), None);
    let on_rack = scale(unit(sub(wct, rat)), tie);
    put("tie_rod_inner", Some(rat), Some(on_rack), None);
    put("tie_rod", None, None, Some(tie));
    if d.front {
        put("rack", None, None, Some(-on_rack[1]));
    }
    let damper = x[DAMPER];
    match rocker {
        Some((o0, o1, q, dm)) => {
            let rod = x[ROD];
            put("rod_outer", Some(p), Some(scale(unit(sub(q, p)), rod)), None);
            put("rod", None, None, Some(rod));
            put("rocker_axis_0", Some(o0), Some(scale(v(R0), -1.0)), None);
            put("rocker_axis_1", Some(o1), Some(scale(v(R1), -1.0)), None);
            put("damper_chassis", Some(dc), Some(scale(unit(sub(dm, dc)), damper)), None);
        }
        None => {
            put("damper_outer", Some(p), Some(scale(unit(sub(dc, p)), damper)), None);
            put("damper_chassis", Some(dc), Some(scale(unit(sub(p, dc)), damper)), None);
        }
    }
    put("damper", None, None, Some(damper));
    put("spring", None, None, Some(-damper));
    Some(RefLoads { items, contact: c })
}

/// The spring's force (N, positive in compression) by virtual work alone, rack held:
/// (F·v_C + M·ω) / motion ratio, v_C the velocity per mm of travel of the knuckle point at C, ω the
/// knuckle's angular velocity per mm of travel, M in N·mm.
pub fn virtual_work_spring(d: &RefDesign, a: &RefActuation, case: &RefLoadCase) -> Option<f64> {
    let (pose, _) = act::solve(d, a, case.travel, case.rack)?;
    let c = contact_point(pose.wheel_center, pose.spin_axis, d.radius);
    let tw = twist_travel(d, &pose)?;
    let mr = *act::quantities(d, a, case.travel, case.rack)?.get("motion_ratio")?;
    let power = dot(case.force, tw.velocity(c)) + dot(scale(case.moment_nm, 1000.0), tw.omega);
    Some(power / mr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support;

    fn case(force: V3, moment_nm: V3, travel: f64, rack: f64) -> RefLoadCase {
        RefLoadCase { force, moment_nm, travel, rack }
    }

    fn design(path: &str) -> (RefDesign, RefActuation) {
        let text = std::fs::read_to_string(format!("{}/designs/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        from_text(&text)
    }

    fn from_text(text: &str) -> (RefDesign, RefActuation) {
        let (d, _) = support::parse(text);
        (support::to_ref(&d), act::to_ref(&d).expect("the design has an actuation section"))
    }

    fn fsae_front() -> (RefDesign, RefActuation) {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/fsae-front.yaml")).unwrap();
        from_text(&text)
    }

    /// The worked example's cases (`examples/loads-front.yaml`), plus one with a moment.
    fn cases() -> Vec<(&'static str, RefLoadCase)> {
        vec![
            ("bump", case([0.0, 0.0, 3000.0], [0.0; 3], 0.0, 0.0)),
            ("braking", case([-2000.0, 0.0, 2000.0], [0.0; 3], -10.0, 0.0)),
            ("corner", case([0.0, -2200.0, 2000.0], [0.0; 3], 15.0, 5.0)),
            ("twisted", case([400.0, -1500.0, 2500.0], [30.0, -20.0, 45.0], -5.0, -8.0)),
        ]
    }

    fn item<'a>(l: &'a RefLoads, name: &str) -> &'a RefItem {
        l.items.get(name).unwrap_or_else(|| panic!("no item {name}"))
    }
    fn force(l: &RefLoads, name: &str) -> V3 {
        item(l, name).force.unwrap_or_else(|| panic!("{name} has no force"))
    }
    fn pos(l: &RefLoads, name: &str) -> V3 {
        item(l, name).position.unwrap_or_else(|| panic!("{name} has no position"))
    }
    fn axial(l: &RefLoads, name: &str) -> f64 {
        item(l, name).axial.unwrap_or_else(|| panic!("{name} has no axial"))
    }

    /// Net force and moment of forces `(f, at)` and a pure moment, as max(|ΣF|, |ΣM about o| / len).
    fn imbalance(forces: &[(V3, V3)], moment: V3) -> f64 {
        let o = scale(forces.iter().fold([0.0; 3], |s, &(_, p)| add(s, p)), 1.0 / forces.len() as f64);
        let len = forces.iter().map(|&(_, p)| norm(sub(p, o))).fold(1.0f64, f64::max);
        let sf = forces.iter().fold([0.0; 3], |s, &(f, _)| add(s, f));
        let sm = forces.iter().fold(moment, |s, &(f, p)| add(s, cross(sub(p, o), f)));
        norm(sf).max(norm(sm) / len)
    }

    /// Every body's balance from the items alone, relative to the largest force; panics on any
    /// inconsistency of the items between themselves (signs of the two-force members, the axial
    /// components, the equal axial split).
    fn check_balance(name: &str, d: &RefDesign, a: &RefActuation, c: &RefLoadCase, l: &RefLoads) -> f64 {
        let biggest = l.items.values().filter_map(|i| i.force).map(norm).fold(norm(c.force), f64::max);
        let close = |x: f64, y: f64, what: &str| {
            assert!((x - y).abs() <= 1e-9 * biggest, "{name}: {what}: {x} vs {y}");
        };
        let close_v = |x: V3, y: V3, what: &str| {
            assert!(norm(sub(x, y)) <= 1e-9 * biggest, "{name}: {what}: {x:?} vs {y:?}");
        };
        let neg = |v: V3| scale(v, -1.0);
        let rocker = a.rocker.is_some();
        // The driving part's joint force (rod or damper) on it.
        let drive_name = if rocker { "rod_outer" } else { "damper_outer" };
        let drive = (force(l, drive_name), pos(l, drive_name));
        // Knuckle.
        let mut k = vec![
            (c.force, l.contact),
            (force(l, "upper_ball"), pos(l, "upper_ball")),
            (force(l, "lower_ball"), pos(l, "lower_ball")),
            (force(l, "tie_rod_outer"), pos(l, "tie_rod_outer")),
        ];
        // Arms: the chassis on the arm is minus the force on the chassis; the knuckle on the arm
        // is minus the force on the knuckle.
        let mut u = vec![
            (neg(force(l, "upper_front")), pos(l, "upper_front")),
            (neg(force(l, "upper_rear")), pos(l, "upper_rear")),
            (neg(force(l, "upper_ball")), pos(l, "upper_ball")),
        ];
        let mut lo = vec![
            (neg(force(l, "lower_front")), pos(l, "lower_front")),
            (neg(force(l, "lower_rear")), pos(l, "lower_rear")),
            (neg(force(l, "lower_ball")), pos(l, "lower_ball")),
        ];
        match a.part {
            RefPart::Knuckle => k.push(drive),
            RefPart::Upper => u.push(drive),
            RefPart::Lower => lo.push(drive),
        }
        let mut worst = imbalance(&k, scale(c.moment_nm, 1000.0)).max(imbalance(&u, [0.0; 3])).max(imbalance(&lo, [0.0; 3]));
        if rocker {
            // The rod's force on the rocker acts along the rod (so through rod_outer) and the
            // damper's along the damper (so through damper_chassis): the same moments there.
            let r = [
                (neg(force(l, "rocker_axis_0")), pos(l, "rocker_axis_0")),
                (neg(force(l, "rocker_axis_1")), pos(l, "rocker_axis_1")),
                (neg(force(l, "rod_outer")), pos(l, "rod_outer")),
                (neg(force(l, "damper_chassis")), pos(l, "damper_chassis")),
            ];
            worst = worst.max(imbalance(&r, [0.0; 3]));
            close(norm(force(l, "rod_outer")), axial(l, "rod").abs(), "rod magnitude");
            let e = unit(sub(pos(l, "rocker_axis_1"), pos(l, "rocker_axis_0")));
            close(dot(force(l, "rocker_axis_0"), e), dot(force(l, "rocker_axis_1"), e), "rocker axial split");
            for n in ["rod", "rod_outer", "rocker_axis_0", "rocker_axis_1"] {
                assert!(l.items.contains_key(n), "{name}: no {n}");
            }
            assert!(!l.items.contains_key("damper_outer"));
        } else {
            close_v(force(l, "damper_outer"), neg(force(l, "damper_chassis")), "damper ends");
            // Tension pulls the outer joint toward the chassis end.
            let e = unit(sub(pos(l, "damper_chassis"), pos(l, "damper_outer")));
            close_v(force(l, "damper_outer"), scale(e, axial(l, "damper")), "damper direction");
            for n in ["rod", "rod_outer", "rocker_axis_0", "rocker_axis_1"] {
                assert!(!l.items.contains_key(n), "{name}: {n} on a direct corner");
            }
        }
        // The tie rod: equal and opposite ends, along the rod, tension pulling the ends together.
        close_v(force(l, "tie_rod_outer"), neg(force(l, "tie_rod_inner")), "tie rod ends");
        let e = unit(sub(pos(l, "tie_rod_inner"), pos(l, "tie_rod_outer")));
        close_v(force(l, "tie_rod_outer"), scale(e, axial(l, "tie_rod")), "tie rod direction");
        close(norm(force(l, "damper_chassis")), axial(l, "damper").abs(), "damper magnitude");
        close(axial(l, "spring"), -axial(l, "damper"), "spring = −damper tension");
        if d.front {
            close(axial(l, "rack"), -force(l, "tie_rod_inner")[1], "rack");
        } else {
            assert!(!l.items.contains_key("rack"));
        }
        // Arm pivots: axial along the leg toward the ball; equal split along the pivot axis.
        for (p, ball) in
            [("upper_front", "upper_ball"), ("upper_rear", "upper_ball"), ("lower_front", "lower_ball"), ("lower_rear", "lower_ball")]
        {
            let leg = unit(sub(pos(l, ball), pos(l, p)));
            close(axial(l, p), dot(force(l, p), leg), &format!("{p} axial"));
        }
        for (f, r) in [("upper_front", "upper_rear"), ("lower_front", "lower_rear")] {
            let e = unit(sub(pos(l, f), pos(l, r)));
            close(dot(force(l, f), e), dot(force(l, r), e), &format!("{f}/{r} axial split"));
        }
        worst / biggest
    }

    /// Rounds to the printed digits: |x − printed| within half a unit of the last digit.
    fn matches(x: f64, printed: f64, decimals: i32) -> bool {
        (x - printed).abs() <= 0.5 * 10f64.powi(-decimals) + 1e-12
    }

    #[test]
    fn worked_example_matches_spec() {
        let (d, a) = fsae_front();
        let cs = cases();
        let bump = solve(&d, &a, &cs[0].1).expect("bump solves");
        let braking = solve(&d, &a, &cs[1].1).expect("braking solves");
        for (l, name) in [(&bump, "bump"), (&braking, "braking")] {
            for (k, i) in &l.items {
                eprintln!("{name} {k}: {i:?}");
            }
        }
        let checks = [
            ("bump spring", axial(&bump, "spring"), 3390.50, 2),
            ("bump rod", axial(&bump, "rod"), -4119.81, 2),
            ("bump tie rod", axial(&bump, "tie_rod"), 81.011, 3),
            ("bump rack", axial(&bump, "rack"), -80.943, 3),
            ("bump upper_front axial", axial(&bump, "upper_front"), -240.310, 3),
            ("braking spring", axial(&braking, "spring"), 2245.13, 2),
            ("braking tie rod", axial(&braking, "tie_rod"), -819.651, 3),
            ("braking lower_rear axial", axial(&braking, "lower_rear"), -2901.48, 2),
        ];
        let bad: Vec<String> =
            checks.iter().filter(|&&(_, x, p, dec)| !matches(x, p, dec)).map(|(what, x, p, _)| format!("{what}: {x} (SPEC {p})")).collect();
        assert!(bad.is_empty(), "worked example off: {bad:?}");
    }

    #[test]
    fn every_body_balances() {
        let (d, a) = fsae_front();
        for (name, c) in cases() {
            let l = solve(&d, &a, &c).unwrap_or_else(|| panic!("{name} solves"));
            let worst = check_balance(name, &d, &a, &c, &l);
            assert!(worst < 1e-9, "{name}: imbalance {worst:e} of the largest force");
        }
    }

    #[test]
    fn spring_matches_virtual_work() {
        let (d, a) = fsae_front();
        for (name, c) in cases() {
            let s = axial(&solve(&d, &a, &c).unwrap(), "spring");
            let w = virtual_work_spring(&d, &a, &c).unwrap();
            assert!((s - w).abs() <= 1e-6 * s.abs().max(w.abs()), "{name}: statics {s} vs virtual work {w}");
        }
    }

    #[test]
    fn road_front_direct_damper() {
        let (d, a) = design("road-front.yaml");
        assert!(a.rocker.is_none() && d.front);
        // The FSAE cases and the road car's own (a 1500 kg car: 3 g pothole, 1 g stop, 1 g turn).
        let mut all = cases();
        all.push(("road bump", case([0.0, 0.0, 12000.0], [0.0; 3], 0.0, 0.0)));
        all.push(("road braking", case([-6500.0, 0.0, 6500.0], [0.0; 3], 15.0, 0.0)));
        all.push(("road cornering", case([0.0, -6000.0, 7000.0], [0.0; 3], 20.0, 0.0)));
        for (name, c) in all {
            let l = solve(&d, &a, &c).unwrap_or_else(|| panic!("{name} solves"));
            let worst = check_balance(name, &d, &a, &c, &l);
            assert!(worst < 1e-9, "{name}: imbalance {worst:e}");
            let (s, w) = (axial(&l, "spring"), virtual_work_spring(&d, &a, &c).unwrap());
            assert!((s - w).abs() <= 1e-6 * s.abs().max(w.abs()), "{name}: statics {s} vs virtual work {w}");
            assert!(s > 0.0, "{name}: an upward load compresses the spring ({s})");
        }
    }

    /// The same corner driven from the upper arm and from the knuckle (the rod's joint rigidly on
    /// that part instead): the other branches of the assembly balance and agree with virtual work.
    #[test]
    fn other_driving_parts_balance() {
        let text = support::sample_yaml();
        for part in ["upper_arm", "knuckle"] {
            let (d, a) = from_text(&text.replace("driven_by: lower_arm", &format!("driven_by: {part}")));
            for (name, c) in cases() {
                let l = solve(&d, &a, &c).unwrap_or_else(|| panic!("{part} {name} solves"));
                let worst = check_balance(name, &d, &a, &c, &l);
                assert!(worst < 1e-9, "{part} {name}: imbalance {worst:e}");
                let (s, w) = (axial(&l, "spring"), virtual_work_spring(&d, &a, &c).unwrap());
                assert!((s - w).abs() <= 1e-6 * s.abs().max(w.abs()), "{part} {name}: statics {s} vs virtual work {w}");
            }
        }
    }

    #[test]
    fn gauss_solves_and_refuses_singular() {
        let x = gauss(vec![vec![0.0, 2.0, 1.0], vec![1.0, 1.0, 0.0], vec![3.0, 0.0, 1.0]], vec![5.0, 3.0, 6.0]).unwrap();
        for (xi, ei) in x.iter().zip([1.4, 1.6, 1.8]) {
            assert!((xi - ei).abs() < 1e-12, "{x:?}");
        }
        assert!(gauss(vec![vec![1.0, 2.0], vec![2.0, 4.0]], vec![1.0, 2.0]).is_none());
    }
}
