//! The spring and damper in the picture (docs/actuation.md): the rod, the rocker (a plate through its three
//! joints and its pivot axis) and the damper (body, shaft and, with a spring rate, a coil); and the
//! anti-roll bar: its half from the lever to the car's centre line (the mirrored side draws the
//! other half, so in an axle's picture the bar crosses y = 0), the lever and the drop link. A single
//! corner's picture ends the bar at the centre line with a collar ([`Scene::add_bar_centre_end`]),
//! so that the bar's end reads as the car's middle, not a stub ending in the air.

use super::{palette, with_alpha, PartKind, Scene, Shape, Sizes};
use crate::design::{AntiRollBar, BarDrivenBy, Design, DrivenBy};
use crate::kinematics::arb::BarPose;
use crate::kinematics::Pose;
use crate::math::{mirror_y, Point3, Real, UnitVector3, Vector3};

/// Coil turns drawn on a spring, straight segments per turn, and the coil's radius in damper body
/// radii (the glTF export draws the same coil).
pub(crate) const COIL_TURNS: usize = 7;
pub(crate) const COIL_SEGMENTS: usize = 14;
pub(crate) const COIL_RADIUS: Real = 1.9;

/// The bar's lever root (where its axis meets the lever's plane) and where the axis meets the
/// centre line y = 0 (an axis that runs fore and aft: the point square across from the root).
fn bar_span(bar: &AntiRollBar) -> (Point3, Point3) {
    let (a0, a1) = (bar.lever_axis[0], bar.lever_axis[1]);
    let u = (a1 - a0).normalize();
    let root = a0 + u * (bar.lever_end - a0).dot(&u);
    let centre = if u.y.abs() > 1e-3 { root - u * (root.y / u.y) } else { Point3::new(root.x, 0.0, root.z) };
    (root, centre)
}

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
        self.bracket(&members, m, joint, c(color), sz.arm * 0.6);
        let mut rocker_pivot = None;
        if let (Some(r), Some(rod)) = (spec.rocker(), at.rocker_rod) {
            let rod = m(rod);
            let (a0, a1) = (m(r.axis[0]), m(r.axis[1]));
            let u = (a1 - a0).normalize();
            // The pivot: where the middle of the two arm joints projects on the axis.
            let mid = (rod.coords + end.coords) / 2.0;
            let pivot = a0 + u * (Point3::from(mid) - a0).dot(&u);
            rocker_pivot = Some(pivot);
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
        if let (Some(bar), Some(b)) = (spec.anti_roll_bar.as_ref(), at.bar) {
            self.add_bar(design, pose, bar, &b, rocker_pivot, alpha, mirrored);
        }
        self.add_damper(design, chassis, end, alpha);
        if !ghost {
            self.push(PartKind::Chassis, palette::CHASSIS, Shape::Cuboid { center: chassis, half: Vector3::repeat(sz.pickup * 0.8) });
        }
    }

    /// A bracket from `joint` (drawn) to the nearest point of the nearest of `members` (design-frame
    /// segments, drawn through `m`), so that the joint reads as carried by its part.
    fn bracket(&mut self, members: &[(Point3, Point3)], m: impl Fn(Point3) -> Point3, joint: Point3, color: super::Rgba, radius: Real) {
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
            self.tube(PartKind::Bracket, color, p, joint, radius);
        }
    }

    /// The anti-roll bar at `b`: its half along the axis from the lever to the centre line, the
    /// lever, the drop link with its two joints and the bracket that carries the link's joint on
    /// its part (`rocker_pivot`: where the rocker is drawn turning, a rocker-driven bar).
    #[allow(clippy::too_many_arguments)]
    fn add_bar(
        &mut self,
        design: &Design,
        pose: &Pose,
        bar: &AntiRollBar,
        b: &BarPose,
        rocker_pivot: Option<Point3>,
        alpha: f32,
        mirrored: bool,
    ) {
        let sz = Sizes::of(design);
        let m = |p: Point3| if mirrored { mirror_y(p) } else { p };
        let c = |col| with_alpha(col, alpha);
        let (root, centre) = bar_span(bar);
        let (link, end) = (m(b.link_outer), m(b.lever_end));
        if alpha >= 1.0 {
            // The bar along its axis to where the axis meets y = 0 (both halves meet there); an
            // axis that runs fore and aft stops square across from the root instead.
            self.tube(PartKind::AntiRollBar, palette::ANTI_ROLL_BAR, m(root), m(centre), sz.arm * 0.75);
            // A bearing on the chassis beside the lever.
            let bearing = root + (centre - root).normalize() * (2.5 * sz.knuckle).min((centre - root).norm());
            self.push(PartKind::Chassis, palette::CHASSIS, Shape::Cuboid { center: m(bearing), half: Vector3::repeat(sz.pickup * 0.7) });
        }
        self.tube(PartKind::AntiRollBar, c(palette::ANTI_ROLL_BAR), m(root), end, sz.knuckle * 0.6);
        self.push(PartKind::AntiRollBar, c(palette::ANTI_ROLL_BAR), Shape::Sphere { center: m(root), radius: sz.knuckle * 0.9 });
        self.tube(PartKind::DropLink, c(palette::DROP_LINK), link, end, sz.tie_rod * 0.75);
        for p in [link, end] {
            self.push(PartKind::BallJoint, c(palette::BALL_JOINT), Shape::Sphere { center: p, radius: sz.ball * 0.6 });
        }
        let hp = &design.hardpoints;
        let bracket_r = sz.arm * 0.5;
        match bar.driven_by {
            BarDrivenBy::Rocker => {
                if let Some(pivot) = rocker_pivot {
                    // The link's joint is on the rocker: an arm of the rocker out to it.
                    self.tube(PartKind::Rocker, c(palette::ROCKER), pivot, link, sz.knuckle * 0.6);
                }
            }
            BarDrivenBy::LowerArm => {
                let legs = [(hp.lower_front, pose.lower_ball), (hp.lower_rear, pose.lower_ball)];
                self.bracket(&legs, m, link, c(palette::LOWER_ARM), bracket_r);
            }
            BarDrivenBy::UpperArm => {
                let legs = [(hp.upper_front, pose.upper_ball), (hp.upper_rear, pose.upper_ball)];
                self.bracket(&legs, m, link, c(palette::UPPER_ARM), bracket_r);
            }
            BarDrivenBy::Knuckle => self.bracket(&[(pose.lower_ball, pose.upper_ball)], m, link, c(palette::KNUCKLE), bracket_r),
        }
    }

    /// In a single corner's picture, where the bar meets the centre line: a collar about the bar
    /// (twice its radius), so that the bar ends there plainly. (Drawing the other half faded was
    /// tried and looked at: in the front and top views it ran under the key and widened the
    /// framing, shrinking the corner; the collar stays inside the corner's own bounds.) The axle's
    /// picture needs none: the two halves meet there.
    pub(super) fn add_bar_centre_end(&mut self, design: &Design) {
        let Some(bar) = design.actuation.as_ref().and_then(|a| a.anti_roll_bar.as_ref()) else { return };
        let sz = Sizes::of(design);
        let (root, centre) = bar_span(bar);
        if (centre - root).norm() < 1e-9 {
            return; // a lever on the centre line: no half to end
        }
        let along = UnitVector3::new_normalize(centre - root);
        let bar_r = sz.arm * 0.75;
        self.push(
            PartKind::AntiRollBar,
            palette::ANTI_ROLL_BAR,
            Shape::Ring { center: centre, axis: along, radius: 2.0 * bar_r, tube_radius: 0.6 * bar_r },
        );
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

    /// The car's example front corner (tests/data/car-front-arb.yaml): the bundled fsae-front.yaml with a bar on its rocker.
    fn with_bar() -> (crate::Design, crate::Corner) {
        let d = crate::Design::parse(include_str!("../../tests/data/car-front-arb.yaml"), "car-front-arb.yaml").unwrap();
        let c = crate::Corner::new(&d).unwrap();
        (d, c)
    }

    fn tubes(s: &Scene, k: PartKind) -> Vec<(crate::math::Point3, crate::math::Point3)> {
        s.parts
            .iter()
            .filter(|p| p.kind == k)
            .filter_map(|p| match p.shape {
                Shape::Tube { a, b, .. } => Some((a, b)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn the_bar_its_levers_and_drop_links_are_drawn_posed_on_both_sides() {
        let (design, corner) = with_bar();
        let bar = design.actuation.unwrap().anti_roll_bar.unwrap();
        let pose = corner.pose_at_travel(25.0, 0.0).unwrap();
        let b = pose.actuation.unwrap().bar.unwrap();
        let plain = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
        // The drop link joins the posed joints, at its own length.
        let links = tubes(&plain, PartKind::DropLink);
        assert_eq!(links, vec![(b.link_outer, b.lever_end)]);
        assert!(((b.lever_end - b.link_outer).norm() - bar.link_length()).abs() < 1e-9);
        // The bar runs from the lever to the centre line, and the lever out to the posed lever end.
        let bars = tubes(&plain, PartKind::AntiRollBar);
        assert!(bars.iter().any(|(_, e)| e.y == 0.0), "the bar reaches y = 0: {bars:?}");
        assert!(bars.iter().any(|(_, e)| *e == b.lever_end), "the lever ends at the drop link: {bars:?}");
        // The rocker carries the link's joint.
        assert!(tubes(&plain, PartKind::Rocker).iter().any(|(_, e)| *e == b.link_outer));
        // Mirrored: a second link on the right side, and the two bar halves meet at the centre line.
        let both = Scene::from_pose(&design, &corner, &pose, SceneOptions { mirror: true, ..Default::default() });
        let links = tubes(&both, PartKind::DropLink);
        assert_eq!(links.len(), 2);
        assert!(links.iter().any(|(a, _)| a.y < 0.0) && links.iter().any(|(a, _)| a.y > 0.0));
        let ends: Vec<_> = tubes(&both, PartKind::AntiRollBar).into_iter().map(|(_, e)| e).filter(|e| e.y == 0.0).collect();
        assert_eq!(ends.len(), 2);
        assert!((ends[0] - ends[1]).norm() < 1e-9, "the halves meet: {ends:?}");
        // Ghosts (full bump, droop, both locks) ghost the drop link.
        let ghosted = Scene::ghosted(&design, &corner, corner.design_pose(), SceneOptions::default()).unwrap();
        assert_eq!(ghosted.parts.iter().filter(|p| p.kind == PartKind::DropLink && p.translucent()).count(), 4);
        // A design without a bar draws none.
        let (plain_design, plain_corner) = load("road-front.yaml");
        let none = Scene::from_pose(&plain_design, &plain_corner, plain_corner.design_pose(), SceneOptions::default());
        assert_eq!(count(&none, PartKind::AntiRollBar) + count(&none, PartKind::DropLink), 0);
    }

    /// Issue 22: a single corner's picture ends the bar at the centre line with a collar about
    /// the bar's axis, centred where the bar ends; the axle's picture (the halves meet) has none,
    /// and a design without a bar none either.
    #[test]
    fn a_single_corner_ends_the_bar_at_the_centre_line() {
        let (design, corner) = with_bar();
        let pose = corner.pose_at_travel(20.0, 10.0).unwrap();
        let rings = |s: &Scene| {
            s.parts
                .iter()
                .filter(|p| p.kind == PartKind::AntiRollBar)
                .filter_map(|p| match p.shape {
                    Shape::Ring { center, axis, radius, .. } => Some((center, axis, radius)),
                    _ => None,
                })
                .collect::<Vec<_>>()
        };
        let plain = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
        let collars = rings(&plain);
        assert_eq!(collars.len(), 1, "{collars:?}");
        let (centre, axis, radius) = collars[0];
        let bar_end = tubes(&plain, PartKind::AntiRollBar).into_iter().find(|(_, e)| e.y == 0.0).unwrap();
        assert!((centre - bar_end.1).norm() < 1e-9 && centre.y == 0.0, "the collar sits where the bar meets y = 0");
        let along = (bar_end.1 - bar_end.0).normalize();
        assert!((axis.into_inner().dot(&along) - 1.0).abs() < 1e-12, "about the bar's axis");
        assert!(radius > 0.0);
        let axle = Scene::from_pose(&design, &corner, &pose, SceneOptions { mirror: true, ..Default::default() });
        assert!(rings(&axle).is_empty(), "the axle's halves meet: no collar");
        let (road, road_corner) = load("road-front.yaml");
        assert!(rings(&Scene::from_pose(&road, &road_corner, road_corner.design_pose(), SceneOptions::default())).is_empty());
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
