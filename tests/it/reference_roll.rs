//! Independent reference for the axle in roll (docs/roll.md), on the Newton solver of `reference.rs`.
//!
//! Nothing here calls the library: each wheel is the Newton solution of its own corner (the right
//! one as the left corner at (s, −rack), mirrored in y = 0), s is found by bisection on the roll
//! angle of the two contact points, the roll centre is where the two lines from the solver's
//! velocities (implicit-function theorem) cross, and the d/dφ coefficients are
//! Richardson-extrapolated central differences in φ of re-solved points.

use crate::reference::{contact_point, solve_pose, solve_pose_from, twist_travel, RefDesign, RefPose};
use std::collections::BTreeMap;

type V3 = [f64; 3];

fn mirror(p: V3) -> V3 {
    [p[0], -p[1], p[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Both wheels at one s: left at travel −s and rack r, right (unmirrored) at travel s and rack −r.
#[derive(Clone, Debug)]
pub struct RefSides {
    pub s: f64,
    pub left: RefPose,
    pub right: RefPose,
    /// C_L and C_R (mirrored into place).
    pub cl: V3,
    pub cr: V3,
    /// φ, rad.
    pub phi: f64,
}

fn sides(d: &RefDesign, rack: f64, s: f64, near: Option<&RefSides>) -> Option<RefSides> {
    let (left, right) = match near {
        Some(n) => (solve_pose_from(d, &n.left, -s, rack)?, solve_pose_from(d, &n.right, s, -rack)?),
        None => (solve_pose(d, -s, rack)?, solve_pose(d, s, -rack)?),
    };
    let cl = contact_point(left.wheel_center, left.spin_axis, d.radius);
    let cr = mirror(contact_point(right.wheel_center, right.spin_axis, d.radius));
    let phi = (cr[2] - cl[2]).atan2(cl[1] - cr[1]);
    Some(RefSides { s, left, right, cl, cr, phi })
}

/// The two wheels at roll angle `phi` (rad): bracket s by 2 mm steps out from 0, then bisect until
/// the interval cannot shrink.
pub fn solve_roll(d: &RefDesign, rack: f64, phi: f64) -> Option<RefSides> {
    let mut a = sides(d, rack, 0.0, None)?;
    let fa0 = a.phi - phi;
    if fa0 == 0.0 {
        return Some(a);
    }
    let dir = if fa0 < 0.0 { 1.0 } else { -1.0 };
    let mut b = None;
    for _ in 0..400 {
        let next = sides(d, rack, a.s + dir * 2.0, Some(&a))?;
        if (next.phi - phi).signum() != fa0.signum() {
            b = Some(next);
            break;
        }
        a = next;
    }
    let mut b = b?;
    loop {
        let mid = 0.5 * (a.s + b.s);
        if mid == a.s || mid == b.s {
            break;
        }
        let m = sides(d, rack, mid, Some(&a))?;
        if (m.phi - phi).signum() == (a.phi - phi).signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Some(if (a.phi - phi).abs() <= (b.phi - phi).abs() { a } else { b })
}

/// Ground cambers (left, right) and roll steer, degrees.
fn angles(x: &RefSides) -> (f64, f64, f64) {
    let n = [0.0, x.phi.sin(), x.phi.cos()];
    let al = x.left.spin_axis;
    let ar = mirror(x.right.spin_axis);
    let toe_l = al[0].atan2(al[1]);
    // A right wheel's spin axis points to −y: its toe-in is atan2(a_x, −a_y).
    let toe_r = ar[0].atan2(-ar[1]);
    (-dot(al, n).asin().to_degrees(), -dot(ar, n).asin().to_degrees(), 0.5 * (toe_r - toe_l).to_degrees())
}

/// The sine of the angle between the two roll-centre lines and, unless they are parallel, RC (y, z).
pub fn roll_center(d: &RefDesign, x: &RefSides) -> Option<(f64, Option<(f64, f64)>)> {
    let vl = twist_travel(d, &x.left)?.velocity(x.cl);
    let vr = mirror(twist_travel(d, &x.right)?.velocity(mirror(x.cr)));
    // Each line runs along (−v_z, v_y) in (y, z); C_L + t·e_L = C_R + u·e_R.
    let (el, er) = ([-vl[2], vl[1]], [-vr[2], vr[1]]);
    let det = el[0] * (-er[1]) - (-er[0]) * el[1];
    let sine = det.abs() / (el[0].hypot(el[1]) * er[0].hypot(er[1]));
    if sine < 1e-9 {
        return Some((sine, None));
    }
    let (ry, rz) = (x.cr[1] - x.cl[1], x.cr[2] - x.cl[2]);
    let t = (ry * (-er[1]) - (-er[0]) * rz) / det;
    Some((sine, Some((x.cl[1] + t * el[0], x.cl[2] + t * el[1]))))
}

/// Every docs/roll.md column at (roll_deg, rack): `None` where the reference cannot reach; a column
/// maps to `None` where the roll centre is undefined.
pub fn roll_quantities(d: &RefDesign, roll_deg: f64, rack: f64) -> Option<BTreeMap<&'static str, Option<f64>>> {
    let x = solve_roll(d, rack, roll_deg.to_radians())?;
    let (cam_l, cam_r, steer) = angles(&x);
    let (_, rc) = roll_center(d, &x)?;
    let n = [0.0, x.phi.sin(), x.phi.cos()];
    let mut m = BTreeMap::new();
    m.insert("roll_deg", Some(x.phi.to_degrees()));
    m.insert("rack_mm", Some(rack));
    m.insert("travel_left_mm", Some(x.left.wheel_center[2] - d.wheel_center[2]));
    m.insert("travel_right_mm", Some(x.right.wheel_center[2] - d.wheel_center[2]));
    m.insert("camber_ground_left_deg", Some(cam_l));
    m.insert("camber_ground_right_deg", Some(cam_r));
    let (al, ar) = (x.left.spin_axis, mirror(x.right.spin_axis));
    m.insert("toe_left_deg", Some(al[0].atan2(al[1]).to_degrees()));
    m.insert("toe_right_deg", Some(ar[0].atan2(-ar[1]).to_degrees()));
    m.insert("roll_steer_deg", Some(steer));
    m.insert("roll_center_y_mm", rc.map(|(y, _)| y));
    m.insert("roll_center_height_mm", rc.map(|(y, z)| (y - x.cl[1]) * n[1] + (z - x.cl[2]) * n[2]));
    let dc = [x.cl[0] - x.cr[0], x.cl[1] - x.cr[1], x.cl[2] - x.cr[2]];
    m.insert("track_mm", Some(dot(dc, dc).sqrt()));

    // d/dφ by Richardson-extrapolated central differences (h = 0.2°, 0.1°).
    let at = |phi_deg: f64| solve_roll(d, rack, phi_deg.to_radians()).map(|x| (x.phi.to_degrees(), angles(&x)));
    let cd = |h: f64| -> Option<[f64; 3]> {
        let (pp, (lp, rp, sp)) = at(roll_deg + h)?;
        let (pm, (lm, rm, sm)) = at(roll_deg - h)?;
        let dphi = pp - pm;
        Some([(lp - lm) / dphi, (rp - rm) / dphi, (sp - sm) / dphi])
    };
    let (big, small) = (cd(0.2)?, cd(0.1)?);
    let rich = |i: usize| Some((4.0 * small[i] - big[i]) / 3.0);
    m.insert("roll_camber_left_deg_per_deg", rich(0));
    m.insert("roll_camber_right_deg_per_deg", rich(1));
    m.insert("roll_steer_deg_per_deg", rich(2));
    Some(m)
}
