//! The whole car at design (docs/car.md): each axle as [`Scene::rolled`] draws it at zero roll
//! (the corner and its mirror in y = 0, in the corners' one frame), with the roll axis through both
//! roll centres, the roll centres and the sprung mass's centre marked, and the ground line along
//! the car. What the car report's front and side views show.

use super::{palette, PartKind, Rgba, Scene, SceneOptions, Shape, Sizes};
use crate::design::Design;
use crate::kinematics::{Corner, RollError};
use crate::math::{Point3, Real};

/// The sprung mass's centre: a colour of its own among the markers.
pub const SPRUNG_CG: Rgba = [0.95, 0.85, 0.10, 1.0];

/// What the car's picture marks, in the corners' frame (mm): the car's solution's points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarMarks {
    /// Each axle's roll centre at design: (x of the axle, 0, z_g + roll_center_height).
    pub roll_centre_front: Point3,
    pub roll_centre_rear: Point3,
    /// The sprung mass's centre (x_s, 0, z_s).
    pub sprung_cg: Point3,
    /// z_g: the ground the car stands on.
    pub ground_z: Real,
}

impl Scene {
    /// The car at design: both axles (each corner and its mirror), their ground lines, the ground
    /// line along the car on each side, the roll axis (a fifth of the wheelbase past each roll
    /// centre), both roll centres and the sprung mass's centre.
    pub fn car(front: (&Design, &Corner), rear: (&Design, &Corner), marks: &CarMarks) -> Result<Scene, RollError> {
        let options = SceneOptions { mirror: true, markers: false, axes: false };
        let mut scene = Scene::new(marks.ground_z);
        let mut contacts = Vec::new();
        for (design, corner) in [front, rear] {
            let point = corner.roll_point(0.0, 0.0)?;
            let axle = Scene::rolled(design, corner, &point, options);
            scene.parts.extend(axle.parts);
            contacts.push((point.contact_left, point.contact_right));
        }
        let sz = Sizes::of(front.0);
        let (f, r) = (marks.roll_centre_front, marks.roll_centre_rear);
        let wheelbase = (f.x - r.x).abs().max(1.0);
        // The ground along each side, from behind the rear contact point to ahead of the front one.
        let radius = front.0.wheel.radius.max(rear.0.wheel.radius);
        for side in [0, 1] {
            let pick = |c: &(Point3, Point3)| if side == 0 { c.0 } else { c.1 };
            let (cf, cr) = (pick(&contacts[0]), pick(&contacts[1]));
            let ahead = (cf - cr) / (cf - cr).norm().max(1e-9) * (1.3 * radius);
            scene.tube(PartKind::Marker, palette::CONTACT, cr - ahead, cf + ahead, sz.line * 1.6);
        }
        for (cl, cr) in &contacts {
            for c in [cl, cr] {
                scene.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: *c, radius: sz.marker });
            }
        }
        // The roll axis, past both roll centres.
        let along = (f - r) / (f - r).norm().max(1e-9) * (0.2 * wheelbase);
        scene.tube(PartKind::Marker, palette::ROLL_CENTER, r - along, f + along, sz.line * 1.4);
        for rc in [f, r] {
            scene.push(PartKind::Marker, palette::ROLL_CENTER, Shape::Sphere { center: rc, radius: sz.marker * 1.6 });
        }
        scene.push(PartKind::Marker, SPRUNG_CG, Shape::Sphere { center: marks.sprung_cg, radius: sz.marker * 1.6 });
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both axles are in the picture (parts ahead of and behind the car's middle) and the markers
    /// are where the marks put them.
    #[test]
    fn both_axles_and_the_marks_are_drawn() {
        let (fd, fc) = crate::bundled("fsae-front.yaml");
        let (rd, rc) = crate::bundled("fsae-rear.yaml");
        let marks = CarMarks {
            roll_centre_front: Point3::new(fc.design_pose().wheel_center.x, 0.0, 40.0),
            roll_centre_rear: Point3::new(rc.design_pose().wheel_center.x, 0.0, 60.0),
            sprung_cg: Point3::new(-760.0, 0.0, 280.0),
            ground_z: 0.0,
        };
        let s = Scene::car((&fd, &fc), (&rd, &rc), &marks).unwrap();
        let b = s.bounds();
        assert!(b.min.x < rc.design_pose().wheel_center.x - 100.0 && b.max.x > fc.design_pose().wheel_center.x + 100.0, "{b:?}");
        assert!(b.min.y < -500.0 && b.max.y > 500.0, "both sides: {b:?}");
        let spheres = |color: Rgba| -> Vec<Point3> {
            s.parts
                .iter()
                .filter(|p| p.color == color)
                .filter_map(|p| match p.shape {
                    Shape::Sphere { center, .. } => Some(center),
                    _ => None,
                })
                .collect()
        };
        assert_eq!(spheres(palette::ROLL_CENTER), vec![marks.roll_centre_front, marks.roll_centre_rear]);
        assert_eq!(spheres(SPRUNG_CG), vec![marks.sprung_cg]);
        assert_eq!(spheres(palette::CONTACT).len(), 4);
    }
}
