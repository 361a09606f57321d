//! The dimensions the front and side views' captions promise: camber, KPI and scrub radius from
//! ahead; caster and trail from the side. Each is built from the pose's own points (docs/columns.md) and
//! labelled with the value the tables print (`crate::format::fixed`, the same closed form).

use super::{Dimension, DimensionShape, View};
use crate::design::Design;
use crate::format::fixed;
use crate::kinematics::{camber_deg, caster_deg, ground, kpi_deg, Corner, Pose};
use crate::math::{Point3, Real, Vector3};

/// `v` with its component along `axis` (x for the front view, y for the side) dropped, unit: the
/// direction as the view sees it.
fn in_view(v: Vector3, axis: Vector3) -> Vector3 {
    (v - axis * v.dot(&axis)).normalize()
}

/// The front and side views' dimensions of `pose` (the left corner, as drawn unmirrored).
///
/// - Camber: at the contact point C, the vertical against the wheel plane's trace (⟂ to the spin
///   axis as seen from ahead), up to the top of the tyre.
/// - KPI and caster: at G (where the kingpin line meets the ground), the vertical against the
///   kingpin axis as each view sees it, up to the upper ball joint's height: the drawn angle is
///   the column's (KPI = atan2(−k_y, k_z) is the angle from ahead, caster = atan2(−k_x, k_z) the
///   angle from the side).
/// - Scrub radius and trail: on the ground, G to C along the lateral l and the heading h, so the
///   drawn length is the column's ((C − G)·l, (G − C)·h), a little below the ground.
pub fn dimensions(design: &Design, corner: &Corner, pose: &Pose) -> Vec<Dimension> {
    let g = ground(pose, corner.radius);
    let (c, kg) = (g.contact, g.kingpin_ground);
    let r = design.wheel.radius;
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let a = pose.spin_axis.into_inner();
    let k = pose.kingpin.into_inner();
    let below = -z * (0.16 * r);
    let deg = |v: Real| format!("{}°", fixed(v, "deg"));
    let mm = |v: Real| format!("{} mm", fixed(v, "mm"));
    // The kingpin's rays run from G up to the upper ball joint's height.
    let kp_len = |dir: &Vector3| ((pose.upper_ball.z - kg.z) / dir.z).max(0.5 * r);
    let mut out = Vec::new();

    // Camber: the wheel plane's trace in the front view, pointing up.
    let a_front = in_view(a, x);
    let plane = Vector3::new(0.0, -a_front.z, a_front.y);
    let plane = if plane.z < 0.0 { -plane } else { plane };
    let length = 2.0 * r * 1.02;
    out.push(Dimension {
        view: View::Front,
        shape: DimensionShape::Angle { vertex: c, from: z, to: plane, length, radius: 0.86 * length },
        label: format!("camber {}", deg(camber_deg(&pose.spin_axis))),
        label_at: c + plane * length,
        label_dir: z,
    });

    // The kingpin's angle from the vertical in a view (KPI from ahead, caster from the side),
    // drawn at its ground point.
    let kingpin_angle = |view: View, axis: Vector3, label: String| {
        let k_view = in_view(k, axis);
        let len = kp_len(&k_view);
        let bisector = (z + k_view).normalize();
        Dimension {
            view,
            shape: DimensionShape::Angle { vertex: kg, from: z, to: k_view, length: len, radius: 0.55 * len },
            label,
            label_at: kg + bisector * (0.55 * len),
            label_dir: in_view(bisector - z * 0.9, axis),
        }
    };
    // A distance along the ground from `from`, drawn below it.
    let along_ground = |view: View, from: Point3, dir: Vector3, length: Real, label: String| Dimension {
        view,
        shape: DimensionShape::Distance { a: from, b: from + dir * length, offset: below },
        label,
        label_at: from + dir * (0.5 * length) + below,
        label_dir: -z,
    };
    out.push(kingpin_angle(View::Front, x, format!("KPI {}", deg(kpi_deg(&pose.kingpin)))));
    // Scrub radius: G to the foot of C on G's lateral line.
    let scrub = (c - kg).dot(&g.lateral);
    out.push(along_ground(View::Front, kg, g.lateral, scrub, format!("scrub radius {}", mm(scrub))));
    out.push(kingpin_angle(View::Side, y, format!("caster {}", deg(caster_deg(&pose.kingpin)))));
    // Trail: C to the foot of G on C's heading line.
    let trail = (kg - c).dot(&g.heading);
    out.push(along_ground(View::Side, c, g.heading, trail, format!("trail {}", mm(trail))));
    out
}
