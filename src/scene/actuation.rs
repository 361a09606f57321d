//! The spring and damper in the picture (docs/actuation.md): the rod, the rocker (a plate through its three
//! joints and its pivot axis) and the damper (body, shaft and, with a spring rate, a coil).

use super::{palette, with_alpha, PartKind, Scene, Shape, Sizes};
use crate::design::{Design, DrivenBy};
use crate::kinematics::Pose;
use crate::math::{mirror_y, Point3, Real, UnitVector3, Vector3};

/// Coil turns drawn on a spring, straight segments per turn, and the coil's radius in damper body
/// radii (the glTF export draws the same coil).
pub(crate) const COIL_TURNS: usize = 7;
pub(crate) const COIL_SEGMENTS: usize = 14;
pub(crate) const COIL_RADIUS: Real = 1.9;

impl Scene {
    /// The actuation at `pose` (nothing when the design has none); `alpha < 1` draws a ghost.
    pub(super) fn add_actuation(&mut self, design: &Design, pose: &Pose, alpha: f32, mirrored: bool) {
        let (Some(spec), Some(at)) = (design.actuation.as_ref(), pose.actuation) else { return };
        let sz = Sizes::of(design);
        let m = |p: Point3| if mirrored { mirror_y(p) } else { p };
        let ghost = alpha < 1.0;
        let c = |col| with_alpha(col, alpha);
        let chassis = m(spec.damper_chassis);
        let end = m(at.damper_end);
        // A bracket from the part joint to the nearest member of its part (a leg of the arm, or
        // the knuckle's kingpin line), so that the joint reads as carried by it.
        let joint = m(at.part_joint);
        let hp = &design.hardpoints;
        let (members, color) = match spec.driven_by {
            DrivenBy::LowerArm => (vec![(hp.lower_front, pose.lower_ball), (hp.lower_rear, pose.lower_ball)], palette::LOWER_ARM),
            DrivenBy::UpperArm => (vec![(hp.upper_front, pose.upper_ball), (hp.upper_rear, pose.upper_ball)], palette::UPPER_ARM),
            DrivenBy::Knuckle => (vec![(pose.lower_ball, pose.upper_ball)], palette::KNUCKLE),
        };
        let nearest = members
            .iter()
            .map(|&(a, b)| {
                let (a, b) = (m(a), m(b));
                let d = b - a;
                let t = ((joint - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                a + d * t
            })
            .min_by(|p, q| (p - joint).norm().total_cmp(&(q - joint).norm()));
        if let Some(p) = nearest {
            self.tube(PartKind::Bracket, c(color), p, joint, sz.arm * 0.6);
        }
        if let (Some(r), Some(rod)) = (spec.rocker(), at.rocker_rod) {
            let rod = m(rod);
            let (a0, a1) = (m(r.axis[0]), m(r.axis[1]));
            let u = (a1 - a0).normalize();
            // The pivot: where the middle of the two arm joints projects on the axis.
            let mid = (rod.coords + end.coords) / 2.0;
            let pivot = a0 + u * (Point3::from(mid) - a0).dot(&u);
            let plate = c(palette::ROCKER);
            self.push(PartKind::Rocker, plate, Shape::Plate { corners: [pivot, rod, end], thickness: sz.knuckle });
            for p in [rod, end] {
                self.tube(PartKind::Rocker, plate, pivot, p, sz.knuckle * 0.7);
            }
            // The pivot pin along the axis, between its two points (at least a rocker's thickness).
            let half = ((a1 - a0).norm() / 2.0).max(2.0 * sz.knuckle);
            let centre = a0 + (a1 - a0) / 2.0;
            let pin_c = pivot + u * (centre - pivot).dot(&u);
            self.tube(PartKind::Rocker, c(palette::CHASSIS), pin_c - u * half, pin_c + u * half, sz.knuckle * 0.55);
            if !ghost {
                let reach = u * 25.0;
                self.dashed(PartKind::Chassis, palette::PIVOT_AXIS, a0 - reach, a1 + reach, sz.line, 8.0);
            }
            self.tube(PartKind::Rod, c(palette::ROD), m(at.part_joint), rod, sz.tie_rod * 0.9);
            for p in [m(at.part_joint), rod] {
                self.push(PartKind::BallJoint, c(palette::BALL_JOINT), Shape::Sphere { center: p, radius: sz.ball * 0.75 });
            }
        }
        self.add_damper(design, chassis, end, alpha);
        if !ghost {
            self.push(PartKind::Chassis, palette::CHASSIS, Shape::Cuboid { center: chassis, half: Vector3::repeat(sz.pickup * 0.8) });
        }
    }

    /// A damper from its chassis eye to its moving eye: a body of fixed length at the chassis end,
    /// a shaft of fixed length from the moving eye, and (with a spring rate) a coil between the
    /// body's perch and the shaft's, so that the spring shortens as the damper closes.
    fn add_damper(&mut self, design: &Design, chassis: Point3, end: Point3, alpha: f32) {
        let Some(spec) = design.actuation.as_ref() else { return };
        let sz = Sizes::of(design);
        let c = |col| with_alpha(col, alpha);
        let length0 = spec.design_damper_length();
        let length = (end - chassis).norm();
        let n = UnitVector3::new_normalize(end - chassis);
        let dir = n.into_inner();
        let body_r = sz.arm * 1.5;
        let body_end = chassis + dir * (0.55 * length0).min(length);
        let shaft_start = end - dir * (0.6 * length0).min(length);
        self.tube(PartKind::Damper, c(palette::DAMPER_SHAFT), shaft_start, end, sz.arm * 0.55);
        self.tube(PartKind::Damper, c(palette::DAMPER_BODY), chassis + dir * (body_r * 0.8), body_end, body_r);
        for p in [chassis, end] {
            self.push(PartKind::Damper, c(palette::BALL_JOINT), Shape::Sphere { center: p, radius: body_r * 0.75 });
        }
        if spec.spring_rate_n_per_mm.is_none() {
            return;
        }
        // The perches: one on the body, one near the moving eye.
        let (lo, hi) = (chassis + dir * (0.3 * length0).min(length * 0.5), end - dir * (body_r * 1.4).min(length * 0.3));
        let coil_r = body_r * COIL_RADIUS;
        for p in [lo, hi] {
            self.push(
                PartKind::Damper,
                c(palette::DAMPER_BODY),
                Shape::Ring { center: p, axis: n, radius: coil_r, tube_radius: sz.line * 2.2 },
            );
        }
        let helper = if dir.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() };
        let e1 = dir.cross(&helper).normalize();
        let e2 = dir.cross(&e1);
        let steps = COIL_TURNS * COIL_SEGMENTS;
        let at = |i: usize| {
            let t = i as Real / steps as Real;
            let phi = t * COIL_TURNS as Real * std::f64::consts::TAU;
            lo + (hi - lo) * t + (e1 * phi.cos() + e2 * phi.sin()) * coil_r
        };
        for i in 0..steps {
            self.tube(PartKind::Spring, c(palette::SPRING), at(i), at(i + 1), sz.line * 1.8);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{PartKind, Scene, SceneOptions, Shape};

    fn load(name: &str) -> (crate::Design, crate::Corner) {
        crate::bundled(name)
    }

    fn count(s: &Scene, k: PartKind) -> usize {
        s.parts.iter().filter(|p| p.kind == k).count()
    }

    #[test]
    fn the_rocker_rod_and_damper_are_drawn_in_every_pose_and_ghost() {
        let (design, corner) = load("fsae-front.yaml");
        let plain = Scene::from_pose(&design, &corner, corner.design_pose(), SceneOptions::default());
        assert!(count(&plain, PartKind::Rocker) >= 3 && count(&plain, PartKind::Rod) == 1 && count(&plain, PartKind::Damper) >= 4);
        assert!(count(&plain, PartKind::Spring) > 50, "a spring rate draws a coil");
        // The rod joins the posed joints: its drawn length is the rod's.
        let rod = plain.parts.iter().find(|p| p.kind == PartKind::Rod).unwrap();
        let r = design.actuation.unwrap();
        let r = r.rocker().unwrap();
        let Shape::Tube { a, b, .. } = rod.shape else { panic!() };
        assert!(((b - a).norm() - (r.rocker_rod - r.rod_outer).norm()).abs() < 1e-9);
        // Full bump, full droop and both locks ghost the rocker too.
        let ghosted = Scene::ghosted(&design, &corner, corner.design_pose(), SceneOptions::default()).unwrap();
        let ghost_rods: Vec<_> = ghosted.parts.iter().filter(|p| p.kind == PartKind::Rod && p.translucent()).collect();
        assert_eq!(ghost_rods.len(), 4);
        let mirrored = Scene::from_pose(&design, &corner, corner.design_pose(), SceneOptions { mirror: true, ..Default::default() });
        assert_eq!(count(&mirrored, PartKind::Rod), 2);
        assert!(mirrored.parts.iter().filter(|p| p.kind == PartKind::Rod).any(|p| matches!(p.shape, Shape::Tube { a, .. } if a.y < 0.0)));
    }

    #[test]
    fn a_direct_damper_has_no_rocker_and_its_coil_follows_the_stroke() {
        let (design, corner) = load("road-front.yaml");
        let at = |t: f64| Scene::from_pose(&design, &corner, &corner.pose_at_travel(t, 0.0).unwrap(), SceneOptions::default());
        let (bump, droop) = (at(design.travel.bump), at(-design.travel.droop));
        assert_eq!(count(&bump, PartKind::Rocker) + count(&bump, PartKind::Rod), 0);
        let coil_len = |s: &Scene| {
            let ends: Vec<_> = s
                .parts
                .iter()
                .filter(|p| p.kind == PartKind::Spring)
                .map(|p| match p.shape {
                    Shape::Tube { a, .. } => a,
                    _ => unreachable!(),
                })
                .collect();
            (ends[ends.len() - 1] - ends[0]).norm()
        };
        assert!(coil_len(&bump) < coil_len(&droop) - 50.0, "the spring closes in bump");
    }
}
