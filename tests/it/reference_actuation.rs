//! Independent numerical reference for the spring and damper (docs/actuation.md).
//!
//! Shares nothing with the product's closed form: the corner's pose comes from the Newton solver
//! of `reference.rs`; the driving part's motion is read off that solution (an arm's rotation from
//! where its ball joint went, the knuckle's rigid motion as solved); the rocker angle θ is found by
//! Newton's method on the rod-length constraint `|R(u, θ)(B₀ − O) + O − E|² = Lr²`, with R a
//! rotation matrix built by Rodrigues' formula (no half-angle substitution, no A cos + B sin + C).
//! The motion ratio is a Richardson-extrapolated central difference of the damper length over
//! travel.

use crate::reference::{self, RefDesign, RefPose};
use std::collections::BTreeMap;
use wishbone::design::{Design, Drive, DrivenBy};

use crate::reference::{add, cross, dot, mat_vec, norm, scale, sub, unit, M3, V3};

/// The rotation matrix (rows) of angle `angle` about the unit axis `u`: I + sin·[u]× + (1 − cos)·[u]×²
/// (the bar's reference, tests/it/reference_arb.rs, turns its lever with it too).
pub(crate) fn rotation(u: V3, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    let k = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let k2: f64 = (0..3).map(|l| k[i][l] * k[l][j]).sum();
            m[i][j] = if i == j { 1.0 } else { 0.0 } + s * k[i][j] + (1.0 - c) * k2;
        }
    }
    m
}

/// Which part drives the rod or damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefPart {
    Lower,
    Upper,
    Knuckle,
}

/// The rocker's points at design.
#[derive(Debug, Clone, Copy)]
pub struct RefRocker {
    pub axis: [V3; 2],
    pub rod: V3,
    pub damper: V3,
}

/// The actuation as plain numbers.
#[derive(Debug, Clone, Copy)]
pub struct RefActuation {
    pub part: RefPart,
    /// The joint on the part (rod outer, or direct damper outer), at design.
    pub joint: V3,
    pub rocker: Option<RefRocker>,
    pub damper_chassis: V3,
    pub spring: Option<f64>,
    pub mass: Option<f64>,
    pub tyre: Option<f64>,
}

/// The design's actuation for the reference, if it has one.
pub fn to_ref(d: &Design) -> Option<RefActuation> {
    let a = d.actuation.as_ref()?;
    let p = |p: wishbone::math::Point3| [p.x, p.y, p.z];
    let (joint, rocker) = match a.drive {
        Drive::Rocker(r) => {
            (p(r.rod_outer), Some(RefRocker { axis: [p(r.axis[0]), p(r.axis[1])], rod: p(r.rocker_rod), damper: p(r.rocker_damper) }))
        }
        Drive::Direct { damper_outer } => (p(damper_outer), None),
    };
    Some(RefActuation {
        part: match a.driven_by {
            DrivenBy::LowerArm => RefPart::Lower,
            DrivenBy::UpperArm => RefPart::Upper,
            DrivenBy::Knuckle => RefPart::Knuckle,
        },
        joint,
        rocker,
        damper_chassis: p(a.damper_chassis),
        spring: a.spring_rate_n_per_mm,
        mass: a.sprung_mass_kg,
        tyre: a.tyre_rate_n_per_mm,
    })
}

/// The rotation (about the axis through `rear` along `front − rear`) that takes `ball0` to `ball`.
fn arm_turn(front: V3, rear: V3, ball0: V3, ball: V3) -> (V3, f64) {
    let e = unit(sub(front, rear));
    let flat = |p: V3| {
        let v = sub(p, rear);
        sub(v, scale(e, dot(v, e)))
    };
    let (v0, v) = (flat(ball0), flat(ball));
    (e, dot(e, cross(v0, v)).atan2(dot(v0, v)))
}

/// Where the joint on the part sits in the reference pose `p`.
pub fn part_joint(d: &RefDesign, a: &RefActuation, p: &RefPose) -> V3 {
    let turn = |front: V3, rear: V3, ball0: V3, ball: V3| {
        let (e, angle) = arm_turn(front, rear, ball0, ball);
        add(rear, mat_vec(&rotation(e, angle), sub(a.joint, rear)))
    };
    match a.part {
        RefPart::Lower => turn(d.lower_front, d.lower_rear, d.lower_ball, p.lower_ball),
        RefPart::Upper => turn(d.upper_front, d.upper_rear, d.upper_ball, p.upper_ball),
        RefPart::Knuckle => p.map_design_point(a.joint),
    }
}

/// The actuation at one reference pose.
#[derive(Debug, Clone, Copy)]
pub struct RefActuationPose {
    /// θ, rad (rocker only).
    pub theta: Option<f64>,
    pub damper_end: V3,
}

/// Solves the rocker for the part joint at `e` by Newton's method from `theta0` (rad).
pub fn solve_rocker(a: &RefActuation, e: V3, theta0: f64) -> Option<RefActuationPose> {
    let Some(r) = a.rocker else {
        return Some(RefActuationPose { theta: None, damper_end: e });
    };
    let o = r.axis[0];
    let u = unit(sub(r.axis[1], r.axis[0]));
    let lr = norm(sub(r.rod, a.joint));
    let at = |theta: f64, p0: V3| add(o, mat_vec(&rotation(u, theta), sub(p0, o)));
    let mut theta = theta0;
    for _ in 0..100 {
        let b = at(theta, r.rod);
        let w = sub(b, e);
        let f = dot(w, w) - lr * lr;
        // d/dθ R(θ)v = u × R(θ)v.
        let df = 2.0 * dot(w, cross(u, sub(b, o)));
        if df.abs() < 1e-12 {
            return None;
        }
        let step = (f / df).clamp(-0.2, 0.2);
        theta -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let b = at(theta, r.rod);
    let w = sub(b, e);
    // |f| at convergence, mm².
    let residual = (dot(w, w) - lr * lr).abs();
    (residual < 1e-9).then(|| RefActuationPose { theta: Some(theta), damper_end: at(theta, r.damper) })
}

/// The reference corner pose and actuation at (travel, rack), continued in θ from the design in
/// steps of at most 5 mm of travel so that Newton stays on the assembled branch.
pub fn solve(d: &RefDesign, a: &RefActuation, travel: f64, rack: f64) -> Option<(RefPose, RefActuationPose)> {
    let steps = (travel.abs() / 5.0).ceil().max(1.0) as usize;
    let mut theta = 0.0;
    let mut last = None;
    for i in 1..=steps {
        let t = travel * i as f64 / steps as f64;
        let p = reference::solve_pose(d, t, rack)?;
        let s = solve_rocker(a, part_joint(d, a, &p), theta)?;
        theta = s.theta.unwrap_or(0.0);
        last = Some((p, s));
    }
    last
}

/// Damper length at (travel, rack).
pub fn damper_length(d: &RefDesign, a: &RefActuation, travel: f64, rack: f64) -> Option<f64> {
    solve(d, a, travel, rack).map(|(_, s)| norm(sub(s.damper_end, a.damper_chassis)))
}

/// The docs/actuation.md columns at (travel, rack).
pub fn quantities(d: &RefDesign, a: &RefActuation, travel: f64, rack: f64) -> Option<BTreeMap<&'static str, f64>> {
    let (_, s) = solve(d, a, travel, rack)?;
    let l0 = norm(sub(a.rocker.map_or(a.joint, |r| r.damper), a.damper_chassis));
    let l = norm(sub(s.damper_end, a.damper_chassis));
    let len = |t: f64| damper_length(d, a, t, rack);
    let diff = |h: f64| Some((len(travel + h)? - len(travel - h)?) / (2.0 * h));
    // Richardson: the h² error term cancels.
    let (d1, d2) = (diff(0.5)?, diff(0.25)?);
    let mr = -(4.0 * d2 - d1) / 3.0;
    let mut q = BTreeMap::new();
    if let Some(theta) = s.theta {
        q.insert("rocker_deg", theta.to_degrees());
    }
    q.insert("damper_length_mm", l);
    q.insert("damper_compression_mm", l0 - l);
    q.insert("motion_ratio", mr);
    if let Some(k) = a.spring {
        let wheel = k * mr * mr;
        let ride = a.tyre.map_or(wheel, |t| 1.0 / (1.0 / wheel + 1.0 / t));
        q.insert("wheel_rate_n_per_mm", wheel);
        q.insert("ride_rate_n_per_mm", ride);
        if let Some(m) = a.mass {
            // f = √(k/m)/2π with k in N/m (×1000) and m in kg.
            q.insert("ride_frequency_hz", (ride * 1000.0 / m).sqrt() / (2.0 * std::f64::consts::PI));
        }
    }
    Some(q)
}
