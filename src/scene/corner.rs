//! The corner at a pose: chassis pickups, arms, knuckle, rack, kingpin axis, wheel and markers; its
//! ghosts at the travel and rack limits; the whole axle in roll.

use super::{palette, with_alpha, PartKind, Rgba, Scene, SceneOptions, Shape, Sizes};
use crate::design::{Axle, Design};
use crate::kinematics::{ground, Corner, Pose, PoseError, RollPoint};
use crate::math::{mirror_y, mirror_y_vec, Point3, Real, UnitVector3, Vector3};

/// The kinematic roll centre's height above the contact point C, mm: the SPEC's `roll_center_z_mm`
/// from the velocity v of the knuckle point at C (the line from C normal to v meets y = 0 at
/// C_y·v_y/v_z above C), without the other metrics (Ackermann's root solves among them). Where the
/// travel does not drive the linkage, v is taken as vertical, as the metrics do.
fn roll_center_height(corner: &Corner, pose: &Pose, contact: &Point3) -> Real {
    let v = corner.contact_velocity(pose).unwrap_or_else(Vector3::z);
    contact.y * v.y / v.z
}

/// Which extreme a ghost is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ghost {
    Bump,
    Droop,
    Lock,
}

/// The names of [`Scene::ghosted`]'s ghosts, in its order: full bump, full droop and (front, with a
/// rack) the full locks at the rack's ends, each with its travel or rack as the caption gives it.
fn ghost_names(design: &Design) -> Vec<(Ghost, String)> {
    let mm = crate::format::display;
    let mut names = vec![
        (Ghost::Bump, format!("full bump +{} mm", mm(design.travel.bump))),
        (Ghost::Droop, format!("full droop −{} mm", mm(design.travel.droop))),
    ];
    if let (Axle::Front, Some(r)) = (design.axle, design.rack) {
        let signed = |v: Real| if v < 0.0 { format!("−{}", mm(-v)) } else { format!("+{}", mm(v)) };
        names.push((Ghost::Lock, format!("full lock, rack {} mm", signed(r.min))));
        names.push((Ghost::Lock, format!("full lock, rack {} mm", signed(r.max))));
    }
    names
}

impl Scene {
    /// The corner at `pose`: chassis pickups, arms, ball joints, knuckle, tie rod, rack, kingpin
    /// axis, wheel, and (with `options`) markers, axes and the mirrored right corner.
    pub fn from_pose(design: &Design, corner: &Corner, pose: &Pose, options: SceneOptions) -> Scene {
        let g = ground(pose, corner.radius);
        let mut scene = Scene::new(g.contact.z);
        scene.add_corner(design, corner, pose, 1.0, false);
        if options.mirror {
            // The right corner at the same travel: the mirror image of the left at −rack.
            let travel = pose.wheel_center.z - corner.design_wheel_z();
            if let Ok(right) = corner.pose_at_travel(travel, -pose.rack) {
                scene.add_corner(design, corner, &right, 1.0, true);
            }
        } else {
            // A single corner's bar ends at the centre line: mark it.
            scene.add_bar_centre_end(design);
        }
        if options.markers {
            scene.add_markers(design, corner, pose);
        }
        if options.axes {
            scene.add_axes(Sizes::of(design).arm * 1.1);
        }
        scene
    }

    /// The whole axle at a roll point (docs/roll.md): the left corner and the mirrored right one, the
    /// ground line through both contact points (tilted by the roll angle), and (with markers) each
    /// side's instant-centre line dashed from its contact point to the roll centre.
    pub fn rolled(design: &Design, corner: &Corner, point: &RollPoint, options: SceneOptions) -> Scene {
        let sz = Sizes::of(design);
        let (cl, cr) = (point.contact_left, point.contact_right);
        let mut scene = Scene::new(cl.z.min(cr.z));
        scene.add_corner(design, corner, &point.left, 1.0, false);
        scene.add_corner(design, corner, &point.right_unmirrored, 1.0, true);
        // The ground line, a fifth of the track past each contact point.
        let along = (cl - cr) / point.track_mm.max(1e-9);
        let past = along * (0.2 * point.track_mm);
        scene.tube(PartKind::Marker, palette::CONTACT, cr - past, cl + past, sz.line * 1.6);
        if options.markers {
            for c in [cl, cr] {
                scene.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: c, radius: sz.marker });
            }
            if let Some((y, z)) = point.roll_center {
                let rc = Point3::new(0.5 * (cl.x + cr.x), y, z);
                if (rc - cl).norm().max((rc - cr).norm()) < 20.0 * design.wheel.radius {
                    scene.push(PartKind::Marker, palette::ROLL_CENTER, Shape::Sphere { center: rc, radius: sz.marker * 1.2 });
                    scene.dashed(PartKind::Marker, palette::ROLL_CENTER, cl, rc, sz.line, 10.0);
                    scene.dashed(PartKind::Marker, palette::ROLL_CENTER, cr, rc, sz.line, 10.0);
                }
            }
        }
        if options.axes {
            scene.add_axes(sz.arm * 1.1);
        }
        scene
    }

    /// The corner at design with full bump, full droop and (front) both full locks drawn
    /// translucent over it.
    pub fn ghosted(design: &Design, corner: &Corner, pose: &Pose, options: SceneOptions) -> Result<Scene, PoseError> {
        let mut scene = Scene::from_pose(design, corner, pose, options);
        let mut ghosts =
            vec![corner.pose_at_travel(design.travel.bump, pose.rack)?, corner.pose_at_travel(-design.travel.droop, pose.rack)?];
        if let (Axle::Front, Some(r)) = (design.axle, design.rack) {
            let travel = pose.wheel_center.z - corner.design_wheel_z();
            ghosts.push(corner.pose_at_travel(travel, r.min)?);
            ghosts.push(corner.pose_at_travel(travel, r.max)?);
        }
        let r = design.wheel.radius;
        let names = ghost_names(design);
        for (g, name) in ghosts.iter().zip(names) {
            scene.add_corner(design, corner, g, 0.35, false);
            // Each ghost named at its tyre: bump at the top, droop at the bottom, a lock at the
            // tyre's leading edge (heading h), which the lock swings furthest.
            let h = crate::kinematics::ground(g, corner.radius).heading;
            let (at, toward) = match name.0 {
                Ghost::Bump => (g.wheel_center + Vector3::z() * r, Vector3::z()),
                Ghost::Droop => (g.wheel_center - Vector3::z() * r, -Vector3::z()),
                Ghost::Lock => (g.wheel_center + h * r, h),
            };
            scene.labels.push(super::Label { text: name.1, at, toward });
        }
        Ok(scene)
    }

    /// One corner's parts; `alpha < 1` draws the moving parts only, translucent (a ghost).
    fn add_corner(&mut self, design: &Design, corner: &Corner, pose: &Pose, alpha: f32, mirrored: bool) {
        let sz = Sizes::of(design);
        let m = |p: Point3| if mirrored { mirror_y(p) } else { p };
        let mv = |v: Vector3| if mirrored { mirror_y_vec(v) } else { v };
        let ghost = alpha < 1.0;
        let c = |col: Rgba| with_alpha(col, alpha);
        let hp = &design.hardpoints;
        let (kd, ku, wct, rat, w) =
            (m(pose.lower_ball), m(pose.upper_ball), m(pose.tie_rod_outer), m(pose.tie_rod_inner), m(pose.wheel_center));
        let a = UnitVector3::new_normalize(mv(pose.spin_axis.into_inner()));
        if !ghost {
            for p in [hp.upper_front, hp.upper_rear, hp.lower_front, hp.lower_rear] {
                self.push(PartKind::Chassis, palette::CHASSIS, Shape::Cuboid { center: m(p), half: Vector3::repeat(sz.pickup) });
            }
            // The arms' pivot axes, extended a little past the pickups.
            for (f, r) in [(hp.upper_front, hp.upper_rear), (hp.lower_front, hp.lower_rear)] {
                let d = (f - r).normalize() * 25.0;
                self.dashed(PartKind::Chassis, palette::PIVOT_AXIS, m(f + d), m(r - d), sz.line, 8.0);
            }
        }
        // Wishbones: both legs, then the ball joints on top.
        self.tube(PartKind::UpperArm, c(palette::UPPER_ARM), m(hp.upper_front), ku, sz.arm);
        self.tube(PartKind::UpperArm, c(palette::UPPER_ARM), m(hp.upper_rear), ku, sz.arm);
        self.tube(PartKind::LowerArm, c(palette::LOWER_ARM), m(hp.lower_front), kd, sz.arm);
        self.tube(PartKind::LowerArm, c(palette::LOWER_ARM), m(hp.lower_rear), kd, sz.arm);
        self.tube(PartKind::TieRod, c(palette::TIE_ROD), rat, wct, sz.tie_rod);
        for p in [kd, ku, wct, rat] {
            self.push(PartKind::BallJoint, c(palette::BALL_JOINT), Shape::Sphere { center: p, radius: sz.ball });
        }
        // The knuckle: a plate joining the ball joints and the spindle root, the steering arm, the
        // spindle and the hub flange.
        let root = w - a.into_inner() * (design.wheel.width * 0.28);
        let k = c(palette::KNUCKLE);
        self.push(PartKind::Knuckle, k, Shape::Plate { corners: [kd, ku, root], thickness: sz.knuckle * 1.2 });
        self.tube(PartKind::Knuckle, k, kd, ku, sz.knuckle);
        self.tube(PartKind::Knuckle, k, kd, root, sz.knuckle);
        self.tube(PartKind::Knuckle, k, ku, root, sz.knuckle);
        let arm_root = kd + (ku - kd) * 0.25;
        self.tube(PartKind::Knuckle, k, arm_root, wct, sz.knuckle * 0.8);
        // The spindle ends inside the hub flange, so its cap never pokes through the flange face.
        let flange = w - a.into_inner() * (design.wheel.width * 0.08);
        self.tube(PartKind::Knuckle, k, root, flange, sz.knuckle * 1.4);
        if !ghost {
            self.tube(PartKind::Knuckle, k, flange - a.into_inner() * 5.0, flange + a.into_inner() * 5.0, design.wheel.radius * 0.16);
        }
        // The rack (front) or the tie rod's chassis point (rear).
        if !ghost {
            match design.axle {
                Axle::Front => {
                    let at0 = corner.design_pose().tie_rod_inner;
                    let max = design.rack.map_or(0.0, |r| r.max.max(0.0));
                    let end = m(Point3::new(at0.x, (at0.y - max - 2.0 * sz.ball).max(0.0), at0.z));
                    let centre = Point3::new(at0.x, 0.0, at0.z);
                    self.tube(PartKind::Rack, palette::RACK_HOUSING, centre, end, sz.arm * 2.0);
                    self.tube(PartKind::Rack, palette::RACK, centre, rat, sz.arm * 0.9);
                }
                Axle::Rear => {
                    self.push(PartKind::Chassis, palette::CHASSIS, Shape::Cuboid { center: rat, half: Vector3::repeat(sz.pickup) });
                }
            }
        }
        // The kingpin axis, from above KU down to the ground.
        let g = ground(pose, corner.radius);
        let kp = UnitVector3::new_normalize(mv(pose.kingpin.into_inner()));
        let top = ku + kp.into_inner() * (4.0 * sz.ball);
        self.tube(PartKind::KingpinAxis, c(palette::KINGPIN), m(g.kingpin_ground), top, sz.line);
        // The wheel: tyre, rim shell and its flanges.
        let r = design.wheel.radius;
        let wd = design.wheel.width;
        let rim_r = r * 0.70;
        if ghost {
            // A ghost wheel is its outline only: the tread's centre line and the rim flanges.
            self.push(
                PartKind::Wheel,
                with_alpha(palette::TYRE, alpha * 2.0),
                Shape::Ring { center: w, axis: a, radius: r - sz.line * 2.0, tube_radius: sz.line * 2.0 },
            );
        } else {
            self.push(PartKind::Wheel, palette::TYRE, Shape::Tyre { center: w, axis: a, radius: r, inner_radius: rim_r, width: wd });
            self.push(PartKind::Wheel, palette::RIM, Shape::Shell { center: w, axis: a, radius: rim_r, width: wd * 0.92 });
        }
        // The rim flanges (a ghost has its tread line only: fewer, clearer lines).
        for s in if ghost { &[][..] } else { &[-0.46, 0.46][..] } {
            self.push(
                PartKind::Wheel,
                c(palette::RIM_FLANGE),
                Shape::Ring { center: w + a.into_inner() * (wd * s), axis: a, radius: rim_r, tube_radius: sz.line * 1.8 },
            );
        }
        self.add_actuation(design, pose, alpha, mirrored);
    }

    /// Contact point, kingpin ground point and the kinematic roll centre (y = 0, at
    /// `roll_center_z_mm` above the contact), joined to the contact by a dashed line.
    fn add_markers(&mut self, design: &Design, corner: &Corner, pose: &Pose) {
        let sz = Sizes::of(design);
        let g = ground(pose, corner.radius);
        let c = g.contact;
        self.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: c, radius: sz.marker });
        let (h, l) = (g.heading * 40.0, g.lateral * 40.0);
        self.tube(PartKind::Marker, palette::CONTACT, c - h, c + h, sz.line * 1.2);
        self.tube(PartKind::Marker, palette::CONTACT, c - l, c + l, sz.line * 1.2);
        self.push(PartKind::Marker, palette::KINGPIN, Shape::Sphere { center: g.kingpin_ground, radius: sz.marker * 0.6 });
        let rc = Point3::new(c.x, 0.0, c.z + roll_center_height(corner, pose, &c));
        if rc.coords.iter().all(|v| v.is_finite()) && (rc - c).norm() < 20.0 * design.wheel.radius {
            self.push(PartKind::Marker, palette::ROLL_CENTER, Shape::Sphere { center: rc, radius: sz.marker * 1.2 });
            self.dashed(PartKind::Marker, palette::ROLL_CENTER, c, rc, sz.line, 10.0);
        }
        self.dimensions.extend(super::dimensions(design, corner, pose));
    }

    /// An x-y-z triad (x forward red, y left green, z up blue) beside the parts, on the ground.
    pub(super) fn add_axes(&mut self, radius: Real) {
        let b = self.bounds();
        if b.is_empty() {
            return;
        }
        let len = 11.0 * radius;
        let origin = Point3::new(b.max.x + len * 0.4, b.min.y - len, self.ground_z);
        for (dir, col) in [(Vector3::x(), palette::AXIS_X), (Vector3::y(), palette::AXIS_Y), (Vector3::z(), palette::AXIS_Z)] {
            let shaft = origin + dir * (len * 0.72);
            self.tube(PartKind::Axes, col, origin, shaft, radius);
            self.push(PartKind::Axes, col, Shape::Cone { base: shaft, tip: origin + dir * len, radius: radius * 2.4 });
        }
        self.push(PartKind::Axes, palette::CHASSIS, Shape::Sphere { center: origin, radius: radius * 1.6 });
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use crate::math::{Point3, Real, Vector3};

    #[test]
    fn bounds_contain_every_part() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let pose = corner.pose_at_travel(0.0, 0.0).unwrap();
        let scene = Scene::from_pose(&design, &corner, &pose, SceneOptions { mirror: true, ..Default::default() });
        // Not `scene.bounds()` against each part's own box (the union holds them by construction):
        // every vertex the renderer draws must lie in its part's box and the scene's, and each
        // box must be tight (within 2 % of its diagonal plus 1 mm of the vertices it holds, and a
        // tube's radius: its box takes in a sphere at each end, its drawing stops at flat caps).
        let b = scene.bounds();
        let point_box = |p: &Point3| {
            let mut a = Aabb::empty();
            a.add(p);
            a
        };
        for p in &scene.parts {
            let mut v = Vec::new();
            crate::render::tessellate::tessellate(p, &mut v);
            assert!(!v.is_empty(), "{:?} draws nothing", p.kind);
            let (pb, mut drawn) = (p.bounds(), Aabb::empty());
            for q in &v {
                let x = Point3::new(q.position[0] as Real, q.position[1] as Real, q.position[2] as Real);
                assert!(pb.contains(&point_box(&x), 1e-3), "{:?}: vertex {x} outside its box {pb:?}", p.kind);
                assert!(b.contains(&point_box(&x), 1e-3), "{:?}: vertex {x} outside the scene bounds", p.kind);
                drawn.add(&x);
            }
            let caps = match &p.shape {
                Shape::Tube { radius, .. } | Shape::Cone { radius, .. } => *radius,
                _ => 0.0,
            };
            let slack = caps + 0.02 * pb.diagonal() + 1.0;
            assert!(drawn.contains(&pb, slack), "{:?}: box {pb:?} is loose about what is drawn {drawn:?}", p.kind);
        }
        // And the design's own points, which no part's box was made from.
        let h = &design.hardpoints;
        for x in [h.upper_front, h.upper_rear, h.upper_ball, h.lower_front, h.lower_rear, h.lower_ball, h.tie_rod_inner, h.tie_rod_outer] {
            assert!(b.contains(&point_box(&x), 1e-9), "hardpoint {x} outside the scene bounds");
        }
        let w = design.wheel.center;
        for x in [w + Vector3::z() * design.wheel.radius, w - Vector3::z() * design.wheel.radius] {
            assert!(b.contains(&point_box(&x), 1.0), "the tyre at {x} is outside the scene bounds");
        }
        // The wheel reaches the ground and the mirror reaches the right side.
        assert!((b.min.z - scene.ground_z).abs() < 20.0);
        assert!(b.min.y < -500.0 && b.max.y > 500.0);
        for kind in [
            PartKind::UpperArm,
            PartKind::LowerArm,
            PartKind::TieRod,
            PartKind::Knuckle,
            PartKind::BallJoint,
            PartKind::Rack,
            PartKind::Chassis,
            PartKind::KingpinAxis,
            PartKind::Wheel,
            PartKind::Marker,
            PartKind::Axes,
        ] {
            assert!(scene.parts.iter().any(|p| p.kind == kind), "no {kind:?}");
        }
    }

    #[test]
    fn ghosts_are_translucent_and_complete() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let pose = *corner.design_pose();
        let plain = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
        let ghosted = Scene::ghosted(&design, &corner, &pose, SceneOptions::default()).unwrap();
        let count = |s: &Scene, kind| s.parts.iter().filter(|p| p.kind == kind && p.translucent()).count();
        // Bump, droop and both locks: four more of each arm leg, all translucent.
        assert_eq!(count(&ghosted, PartKind::UpperArm) - count(&plain, PartKind::UpperArm), 8);
        assert!(ghosted.parts.len() > plain.parts.len());
        // The design pose itself stays opaque.
        assert!(plain.parts.iter().filter(|p| p.kind == PartKind::UpperArm).all(|p| !p.translucent()));
        let (rd, rc) = crate::bundled("fsae-rear.yaml");
        let rear = Scene::ghosted(&rd, &rc, rc.design_pose(), SceneOptions::default()).unwrap();
        assert_eq!(count(&rear, PartKind::LowerArm), 4, "a rear corner ghosts bump and droop only");
    }

    /// The marker's roll centre is the metrics' (to the last bit) over travel and rack, found
    /// without running them; and on both axles.
    #[test]
    fn markers_place_the_roll_centre_where_the_metrics_do() {
        let mut checked = 0;
        for file in ["fsae-front.yaml", "fsae-rear.yaml", "road-front.yaml"] {
            let (design, corner) = crate::bundled(file);
            let racks: &[Real] = if design.rack.is_some() { &[-15.0, 0.0, 15.0] } else { &[0.0] };
            for travel in [-design.travel.droop, -10.0, 0.0, 10.0, design.travel.bump] {
                for &rack in racks {
                    let pose = corner.pose_at_travel(travel, rack).unwrap();
                    let c = crate::kinematics::ground(&pose, corner.radius).contact;
                    let want = Point3::new(c.x, 0.0, c.z + corner.metrics(&pose).roll_center_z_mm);
                    let scene = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
                    let got: Vec<Point3> = scene
                        .parts
                        .iter()
                        .filter_map(|p| match (&p.shape, p.color == palette::ROLL_CENTER) {
                            (Shape::Sphere { center, .. }, true) => Some(*center),
                            _ => None,
                        })
                        .collect();
                    assert_eq!(got, vec![want], "{file} at travel {travel}, rack {rack}");
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 35);
    }
}
