//! The dimensions the front and side views' captions promise: camber, KPI and scrub radius from
//! ahead; caster and trail from the side. Each is built from the pose's own points (docs/columns.md) and
//! labelled with the value the tables print (`crate::format::fixed`, the same closed form).

use super::{Dimension, DimensionShape, View};
use crate::design::Design;
use crate::format::fixed;
use crate::kinematics::{camber_deg, caster_deg, ground, kpi_deg, Corner, Pose};
use crate::math::{Real, Vector3};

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

    // KPI, from ahead.
    let k_front = in_view(k, x);
    let len = kp_len(&k_front);
    let bisector = (z + k_front).normalize();
    out.push(Dimension {
        view: View::Front,
        shape: DimensionShape::Angle { vertex: kg, from: z, to: k_front, length: len, radius: 0.55 * len },
        label: format!("KPI {}", deg(kpi_deg(&pose.kingpin))),
        label_at: kg + bisector * (0.55 * len),
        label_dir: in_view(bisector - z * 0.9, x),
    });

    // Scrub radius: G to the foot of C on G's lateral line.
    let scrub = (c - kg).dot(&g.lateral);
    out.push(Dimension {
        view: View::Front,
        shape: DimensionShape::Distance { a: kg, b: kg + g.lateral * scrub, offset: below },
        label: format!("scrub radius {}", mm(scrub)),
        label_at: kg + g.lateral * (0.5 * scrub) + below,
        label_dir: -z,
    });

    // Caster, from the side.
    let k_side = in_view(k, y);
    let len = kp_len(&k_side);
    let bisector = (z + k_side).normalize();
    out.push(Dimension {
        view: View::Side,
        shape: DimensionShape::Angle { vertex: kg, from: z, to: k_side, length: len, radius: 0.55 * len },
        label: format!("caster {}", deg(caster_deg(&pose.kingpin))),
        label_at: kg + bisector * (0.55 * len),
        label_dir: in_view(bisector - z * 0.9, y),
    });

    // Trail: C to the foot of G on C's heading line.
    let trail = (kg - c).dot(&g.heading);
    out.push(Dimension {
        view: View::Side,
        shape: DimensionShape::Distance { a: c, b: c + g.heading * trail, offset: below },
        label: format!("trail {}", mm(trail)),
        label_at: c + g.heading * (0.5 * trail) + below,
        label_dir: -z,
    });
    out
}
