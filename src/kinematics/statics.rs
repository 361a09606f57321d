//! Quasi-static loads (docs/loads.md): the force in every link and at every chassis point of the corner,
//! for a load on the wheel at the contact point, at the pose's exact geometry.
//!
//! The bodies: the knuckle (wheel, hub and upright), the upper and lower arm (each turning about
//! its chassis pivot axis, a ball joint to the knuckle), the rocker (turning about its axis); the
//! tie rod, the rod and the damper are two-force members, each one unknown tension along its line.
//! The spring–damper carries the load: its force is what equilibrium needs (no preload).
//!
//! **The system.** An arm with two spherical chassis pivots can only resist, through those pivots,
//! every force and every moment except the moment about its pivot axis; so each of the upper arm,
//! the lower arm and the rocker gives one equation free of its pivot reactions, its moment balance
//! about its own axis (unit u through the first pivot P):
//!
//! `Σ ((X − P) × f_X) · u = 0` over the forces f_X the arm gets at its joints X.
//!
//! With the knuckle's six balance equations (forces, and moments about C, including the case's
//! force F and moment M) that is one linear system `A x = b` in
//! x = (f_U, f_D, T_tie, T_damper, T_rod): the ball joints' forces on the knuckle (3 + 3) and the
//! three members' tensions; 9 × 9 with a rocker, 8 × 8 (a dummy `T_rod = 0` row) for a direct
//! damper. The moment rows are divided by a length of the corner (the loaded radius) so every entry
//! is of the order of one, and the system is solved by LU with full pivoting; its smallest pivot
//! against its largest measures how close the pose is to a dead centre, where the mechanism could
//! move with the spring unloaded (a motion ratio of zero, a rod or damper through its pivot axis) and
//! no finite force balances the load: such a pose is refused ([`StaticsError::Singular`]).
//!
//! **The pivots.** With x known, each arm's (and the rocker's) applied forces sum to F_a with moment
//! M_a about its first pivot P₁. The pivots' reactions p₁ + p₂ = −F_a and (P₂ − P₁) × p₂ = −M_a
//! leave one degree undetermined, the split of the component along the axis d = P₂ − P₁; docs/loads.md
//! shares it equally. Then (M_a · d = 0 by the axis equation above)
//! `p₂ = (d × M_a)/|d|² − u (F_a · u)/2` and `p₁ = −F_a − p₂`.
//!
//! Everything is at the pose's own positions (the closed form's, exact); no derivative is taken.
//! The virtual-work identity `spring · motion_ratio = F · v_C + M · ω` (v_C, ω per mm of travel)
//! is a consequence the tests check against the velocity analysis.

use super::actuation::ActuationPose;
use super::corner::{Corner, Pose, PoseError};
use super::metrics::ground;
use crate::design::{Design, DrivenBy, LoadCase};
use crate::math::{Point3, Real, Vector3};
use nalgebra::{SMatrix, SVector};

/// What an item of the loads table is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ItemKind {
    /// The case's own load on the wheel at C.
    Contact,
    /// The force the suspension puts on the chassis at a chassis point.
    Chassis,
    /// The force on the knuckle (or the driving part) at a joint.
    Joint,
    /// A two-force member: its tension.
    Member,
    /// The spring: its force, positive in compression.
    Spring,
    /// The force along +y that holds the rack still.
    Rack,
}

/// One row of the loads table (docs/loads.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Item {
    /// The item's name: a hardpoint's key, a member or `spring`, `rack`, `contact`.
    pub name: &'static str,
    pub kind: ItemKind,
    /// Where it acts, in the pose (none for members, the spring and the rack).
    pub position: Option<Point3>,
    /// The force, N (none for members, the spring and the rack).
    pub force: Option<Vector3>,
    /// N: a member's tension, the spring's compression, the rack's holding force, or an arm pivot's
    /// component along its leg (tension positive).
    pub axial: Option<Real>,
    /// N: an arm pivot's force less its component along the leg, as a magnitude.
    pub shear: Option<Real>,
}

/// Every item of one load case.
#[derive(Debug, Clone)]
pub struct CaseLoads {
    /// The case's name.
    pub case: String,
    /// The pose it was solved at, and its wheel travel, mm.
    pub pose: Pose,
    pub travel: Real,
    /// C, where the case's force acts.
    pub contact: Point3,
    /// The rows, in the table's order.
    pub items: Vec<Item>,
}

impl CaseLoads {
    /// The item called `name`, if the corner has it.
    pub fn item(&self, name: &str) -> Option<&Item> {
        self.items.iter().find(|i| i.name == name)
    }

    /// The two-force members and the four arm legs with their axial force (tension positive),
    /// the members a designer sizes.
    pub fn members(&self) -> impl Iterator<Item = (&'static str, Real)> + '_ {
        self.items.iter().filter_map(|i| match i.kind {
            ItemKind::Member => Some((i.name, i.axial?)),
            ItemKind::Chassis if LEGS.contains(&i.name) => Some((i.name, i.axial?)),
            _ => None,
        })
    }

    /// The member or leg with the largest axial force, and that force (tension positive).
    pub fn largest_member(&self) -> Option<(&'static str, Real)> {
        self.members().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    }

    /// The chassis point with the largest force, and that force's magnitude, N.
    pub fn largest_pickup(&self) -> Option<(&'static str, Real)> {
        self.items
            .iter()
            .filter(|i| i.kind == ItemKind::Chassis)
            .filter_map(|i| Some((i.name, i.force?.norm())))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The largest axial force in any member or leg, N (a magnitude).
    pub fn max_member_force(&self) -> Real {
        self.largest_member().map_or(0.0, |(_, f)| f.abs())
    }

    /// The largest force at any chassis point, N (a magnitude).
    pub fn max_pickup_force(&self) -> Real {
        self.largest_pickup().map_or(0.0, |(_, f)| f)
    }
}

/// The arm pivots, whose `axial` is along their leg.
pub const LEGS: [&str; 4] = ["upper_front", "upper_rear", "lower_front", "lower_rear"];

/// Why a load case has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StaticsError {
    #[error("the corner has no `actuation` section: nothing holds the wheel up")]
    NoActuation,
    #[error(transparent)]
    Pose(#[from] PoseError),
    #[error(
        "the pose at travel {travel} mm, rack {rack} mm is a dead centre for loads: the mechanism can move there without loading the spring (smallest pivot {ratio:.1e} of the largest), so no finite force holds the load"
    )]
    Singular { travel: Real, rack: Real, ratio: Real },
}

/// Below this the system's smallest pivot against its largest is taken as singular: the forces
/// would be beyond 10¹⁰ times the load, a toggle position rather than a design.
pub const SINGULAR_RATIO: Real = 1e-10;

/// Solves one load case of `design` at its own pose.
pub fn solve(design: &Design, corner: &Corner, case: &LoadCase) -> Result<CaseLoads, StaticsError> {
    if corner.actuation().is_none() {
        return Err(StaticsError::NoActuation);
    }
    let pose = corner.pose_at_travel(case.travel, case.rack)?;
    solve_at(design, corner, &pose, &case.name, case.force, case.moment_nm * 1000.0, case.travel)
}

/// Solves every load case of the design, in file order.
pub fn solve_all(design: &Design, corner: &Corner) -> Result<Vec<CaseLoads>, (usize, StaticsError)> {
    design.loads.iter().enumerate().map(|(i, c)| solve(design, corner, c).map_err(|e| (i, e))).collect()
}

type Matrix9 = SMatrix<Real, 9, 9>;

/// Which body a force acts on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Body {
    Knuckle,
    Upper,
    Lower,
    Rocker,
}

/// The system's assembly: each unknown's unit force, where it acts and on which body.
struct System {
    a: Matrix9,
    contact: Point3,
    /// 1 / the reference length that scales the moment rows.
    inv_len: Real,
    upper: (Point3, Vector3),
    lower: (Point3, Vector3),
    rocker: Option<(Point3, Vector3)>,
}

impl System {
    /// Unknown `col` puts `dir` (per N of it) on `body` at `at`.
    fn add(&mut self, col: usize, body: Body, at: Point3, dir: Vector3) {
        let axis_row = |row: usize, (p, u): (Point3, Vector3), a: &mut Matrix9, s: Real| {
            a[(row, col)] += (at - p).cross(&dir).dot(&u) * s;
        };
        match body {
            Body::Knuckle => {
                let m = (at - self.contact).cross(&dir) * self.inv_len;
                for k in 0..3 {
                    self.a[(k, col)] += dir[k];
                    self.a[(3 + k, col)] += m[k];
                }
            }
            Body::Upper => axis_row(6, self.upper, &mut self.a, self.inv_len),
            Body::Lower => axis_row(7, self.lower, &mut self.a, self.inv_len),
            Body::Rocker => {
                if let Some(r) = self.rocker {
                    axis_row(8, r, &mut self.a, self.inv_len)
                }
            }
        }
    }
}

/// The chassis pivots' reactions (on the body) at `p1` and `p2` for the forces `applied` on it,
/// the component along the axis shared equally (module docs).
fn pivot_reactions(p1: Point3, p2: Point3, applied: &[(Point3, Vector3)]) -> (Vector3, Vector3) {
    let d = p2 - p1;
    let u = d.normalize();
    let f: Vector3 = applied.iter().map(|(_, f)| f).sum();
    let m: Vector3 = applied.iter().map(|(x, f)| (x - p1).cross(f)).sum();
    let r2 = d.cross(&m) / d.norm_squared() - u * (f.dot(&u) / 2.0);
    (-f - r2, r2)
}

/// Solves the statics at `pose` for `force` (N) and `moment` (N·mm about C); `name` and `travel`
/// label the result and its errors.
pub fn solve_at(
    design: &Design,
    corner: &Corner,
    pose: &Pose,
    name: &str,
    force: Vector3,
    moment_nmm: Vector3,
    travel: Real,
) -> Result<CaseLoads, StaticsError> {
    let (Some(linkage), Some(act)) = (corner.actuation(), pose.actuation) else {
        return Err(StaticsError::NoActuation);
    };
    let spec = &linkage.spec;
    let h = &design.hardpoints;
    let contact = ground(pose, corner.radius).contact;
    let axis = |a: Point3, b: Point3| (a, (b - a).normalize());
    let rocker_axis = spec.rocker().map(|r| (r.axis[0], r.axis[1]));
    let mut sys = System {
        a: Matrix9::zeros(),
        contact,
        inv_len: 1.0 / corner.radius,
        upper: axis(h.upper_front, h.upper_rear),
        lower: axis(h.lower_front, h.lower_rear),
        rocker: rocker_axis.map(|(a, b)| axis(a, b)),
    };
    let (ku, kd, wct, rat) = (pose.upper_ball, pose.lower_ball, pose.tie_rod_outer, pose.tie_rod_inner);
    let ActuationPose { part_joint: e, rocker_rod, damper_end: d, .. } = act;
    let chassis_d = spec.damper_chassis;
    let part = match spec.driven_by {
        DrivenBy::LowerArm => Body::Lower,
        DrivenBy::UpperArm => Body::Upper,
        DrivenBy::Knuckle => Body::Knuckle,
    };
    // x = (f_U, f_D, T_tie, T_damper, T_rod).
    for k in 0..3 {
        let unit = Vector3::ith(k, 1.0);
        sys.add(k, Body::Knuckle, ku, unit);
        sys.add(k, Body::Upper, ku, -unit);
        sys.add(3 + k, Body::Knuckle, kd, unit);
        sys.add(3 + k, Body::Lower, kd, -unit);
    }
    let tie_dir = (rat - wct).normalize();
    sys.add(6, Body::Knuckle, wct, tie_dir);
    let damper_dir = (chassis_d - d).normalize();
    let rod = rocker_rod.map(|b| (b, (b - e).normalize()));
    match rod {
        Some((b, rod_dir)) => {
            sys.add(7, Body::Rocker, d, damper_dir);
            sys.add(8, part, e, rod_dir);
            sys.add(8, Body::Rocker, b, -rod_dir);
        }
        None => {
            sys.add(7, part, d, damper_dir);
            sys.a[(8, 8)] = 1.0;
        }
    }
    let mut b = SVector::<Real, 9>::zeros();
    for k in 0..3 {
        b[k] = -force[k];
        b[3 + k] = -moment_nmm[k] * sys.inv_len;
    }
    let lu = sys.a.full_piv_lu();
    let diag = lu.u().diagonal().map(Real::abs);
    let ratio = diag.min() / diag.max();
    let singular = || StaticsError::Singular { travel, rack: pose.rack, ratio };
    if ratio.is_nan() || ratio <= SINGULAR_RATIO {
        return Err(singular());
    }
    let x = lu.solve(&b).ok_or_else(singular)?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(singular());
    }
    let f_u = Vector3::new(x[0], x[1], x[2]);
    let f_d = Vector3::new(x[3], x[4], x[5]);
    let (t_tie, t_damper, t_rod) = (x[6], x[7], x[8]);

    // What each arm and the rocker get at their joints, for their pivots.
    let on_part = |e_force: Vector3| (e, e_force);
    let actuation_on_part = match rod {
        Some((_, rod_dir)) => on_part(rod_dir * t_rod),
        None => on_part(damper_dir * t_damper),
    };
    let mut upper_applied = vec![(ku, -f_u)];
    let mut lower_applied = vec![(kd, -f_d)];
    match spec.driven_by {
        DrivenBy::UpperArm => upper_applied.push(actuation_on_part),
        DrivenBy::LowerArm => lower_applied.push(actuation_on_part),
        DrivenBy::Knuckle => {}
    }
    let (r_uf, r_ur) = pivot_reactions(h.upper_front, h.upper_rear, &upper_applied);
    let (r_df, r_dr) = pivot_reactions(h.lower_front, h.lower_rear, &lower_applied);

    let mut items = Vec::with_capacity(18);
    items.push(Item { name: "contact", kind: ItemKind::Contact, position: Some(contact), force: Some(force), axial: None, shear: None });
    for (name, at, ball, reaction) in [
        ("upper_front", h.upper_front, ku, r_uf),
        ("upper_rear", h.upper_rear, ku, r_ur),
        ("lower_front", h.lower_front, kd, r_df),
        ("lower_rear", h.lower_rear, kd, r_dr),
    ] {
        let on_chassis = -reaction;
        let leg = (ball - at).normalize();
        let axial = on_chassis.dot(&leg);
        let shear = (on_chassis - leg * axial).norm();
        items.push(Item {
            name,
            kind: ItemKind::Chassis,
            position: Some(at),
            force: Some(on_chassis),
            axial: Some(axial),
            shear: Some(shear),
        });
    }
    let chassis = |name, at, f| Item { name, kind: ItemKind::Chassis, position: Some(at), force: Some(f), axial: None, shear: None };
    let joint = |name, at, f| Item { name, kind: ItemKind::Joint, position: Some(at), force: Some(f), axial: None, shear: None };
    let scalar = |name, kind, v| Item { name, kind, position: None, force: None, axial: Some(v), shear: None };
    let tie_on_rack = -tie_dir * t_tie;
    items.push(chassis("tie_rod_inner", rat, tie_on_rack));
    if let (Some((b, rod_dir)), Some((a0, a1))) = (rod, rocker_axis) {
        let (r0, r1) = pivot_reactions(a0, a1, &[(b, -rod_dir * t_rod), (d, damper_dir * t_damper)]);
        items.push(chassis("rocker_axis_0", a0, -r0));
        items.push(chassis("rocker_axis_1", a1, -r1));
    }
    items.push(chassis("damper_chassis", chassis_d, -damper_dir * t_damper));
    items.push(joint("upper_ball", ku, f_u));
    items.push(joint("lower_ball", kd, f_d));
    items.push(joint("tie_rod_outer", wct, tie_dir * t_tie));
    match rod {
        Some((_, rod_dir)) => items.push(joint("rod_outer", e, rod_dir * t_rod)),
        None => items.push(joint("damper_outer", e, damper_dir * t_damper)),
    }
    items.push(scalar("tie_rod", ItemKind::Member, t_tie));
    if rod.is_some() {
        items.push(scalar("rod", ItemKind::Member, t_rod));
    }
    items.push(scalar("damper", ItemKind::Member, t_damper));
    items.push(scalar("spring", ItemKind::Spring, -t_damper));
    if design.rack.is_some() {
        items.push(scalar("rack", ItemKind::Rack, -tie_on_rack.y));
    }
    Ok(CaseLoads { case: name.to_string(), pose: *pose, travel, contact, items })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pivots_share_the_axial_component_and_balance_the_body() {
        let (p1, p2) = (Point3::new(100.0, 0.0, 0.0), Point3::new(-100.0, 10.0, 5.0));
        // A force at a ball joint whose moment about the axis is zero: a force through the axis.
        let ball = Point3::new(0.0, 300.0, 20.0);
        let u = (p2 - p1).normalize();
        let towards = (ball - p1).normalize();
        let f = towards * 1000.0 + u * 250.0;
        let (r1, r2) = pivot_reactions(p1, p2, &[(ball, f)]);
        assert!((r1 + r2 + f).norm() < 1e-9);
        let m = (ball - p1).cross(&f) + (p2 - p1).cross(&r2);
        assert!(m.norm() < 1e-7, "{m}");
        assert!((r1.dot(&u) - r2.dot(&u)).abs() < 1e-9);
    }

    #[test]
    fn bundled_cases_balance_the_knuckle() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        for case in &design.loads {
            let l = solve(&design, &corner, case).unwrap();
            let c = l.contact;
            let mut f = case.force;
            let mut m = case.moment_nm * 1000.0;
            for name in ["upper_ball", "lower_ball", "tie_rod_outer"] {
                let i = l.item(name).unwrap();
                f += i.force.unwrap();
                m += (i.position.unwrap() - c).cross(&i.force.unwrap());
            }
            let scale = l.items.iter().filter_map(|i| i.force.map(|f| f.norm()).or(i.axial.map(Real::abs))).fold(0.0, Real::max);
            assert!(f.norm() < 1e-9 * scale && m.norm() < 1e-9 * scale * corner.radius, "{}: {f} {m}", case.name);
        }
    }
}
