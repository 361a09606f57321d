//! A load case in the picture (docs/loads.md): the corner at the case's pose with every member coloured
//! by its axial force on a diverging scale (compression blue, tension red, the scale shown), the
//! parts that carry no single axial force in neutral grey, and the case's force drawn as an arrow
//! at the contact point.

use super::{palette, ColorScale, Legend, PartKind, Rgba, Scene, SceneOptions, Shape, Sizes};
use crate::design::Design;
use crate::kinematics::statics::CaseLoads;
use crate::kinematics::Corner;
use crate::math::{Point3, Real};

/// The parts without an axial force of their own (knuckle, rocker, wheel, brackets), drawn
/// darker than the scale's zero so a member at zero still reads as a member.
const NEUTRAL: Rgba = [0.60, 0.61, 0.63, 1.0];

impl Scene {
    /// The corner at `loads`' pose, its members coloured by force on ±`scale` N.
    pub fn loaded(design: &Design, corner: &Corner, loads: &CaseLoads, scale: Real) -> Scene {
        let options = SceneOptions { mirror: false, markers: false, axes: true };
        let mut scene = Scene::from_pose(design, corner, &loads.pose, options);
        let scale = if scale > 0.0 { scale } else { 1.0 };
        let color = |f: Option<Real>| f.map(|f| super::diverging((0.5 + 0.5 * f / scale) as f32));
        let axial = |name: &str| loads.item(name).and_then(|i| i.axial);
        let hp = &design.hardpoints;
        let leg = |a: &Point3| {
            [("upper_front", hp.upper_front), ("upper_rear", hp.upper_rear), ("lower_front", hp.lower_front), ("lower_rear", hp.lower_rear)]
                .into_iter()
                .find(|(_, p)| (p - a).norm() < 1e-9)
                .and_then(|(name, _)| axial(name))
        };
        for part in &mut scene.parts {
            let recoloured = match (part.kind, &part.shape) {
                (PartKind::UpperArm | PartKind::LowerArm, Shape::Tube { a, .. }) => color(leg(a)),
                (PartKind::TieRod, _) => color(axial("tie_rod")),
                (PartKind::Rod, _) => color(axial("rod")),
                (PartKind::Damper, Shape::Tube { .. }) | (PartKind::Spring, _) => color(axial("damper")),
                // The bar is not in the corner's statics (docs/loads.md): neutral, as the unloaded parts.
                (PartKind::Knuckle | PartKind::Rocker | PartKind::Bracket | PartKind::AntiRollBar | PartKind::DropLink, _) => Some(NEUTRAL),
                _ => None,
            };
            if let Some(c) = recoloured {
                part.color = [c[0], c[1], c[2], part.color[3]];
            }
        }
        // The case's force on the wheel: an arrow ending at C, as long as the wheel's radius for
        // the largest force of the scale.
        if let Some(f) = loads.item("contact").and_then(|i| i.force).filter(|f| f.norm() > 0.0) {
            let sz = Sizes::of(design);
            let length = design.wheel.radius * (0.35 + 0.65 * (f.norm() / scale).min(1.0));
            let dir = f.normalize();
            let head = (6.0 * sz.arm).min(0.4 * length);
            let base = loads.contact - dir * length;
            let neck = loads.contact - dir * head;
            scene.tube(PartKind::Marker, palette::CONTACT, base, neck, sz.arm * 0.8);
            scene.push(PartKind::Marker, palette::CONTACT, Shape::Cone { base: neck, tip: loads.contact, radius: sz.arm * 2.2 });
        }
        scene.legend = Some(Legend { title: "axial force, N (tension +)".into(), min: -scale, max: scale, scale: ColorScale::Diverging });
        scene
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::statics;

    #[test]
    fn members_take_the_colour_of_their_force() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let loads = statics::solve(&design, &corner, &design.loads[0]).unwrap();
        let scale = loads.max_member_force();
        let s = Scene::loaded(&design, &corner, &loads, scale);
        let expect = |f: Real| super::super::diverging((0.5 + 0.5 * f / scale) as f32);
        let rod = s.parts.iter().find(|p| p.kind == PartKind::Rod).unwrap();
        let rod_force = loads.item("rod").unwrap().axial.unwrap();
        assert_eq!(rod.color[..3], expect(rod_force)[..3]);
        // The rod is in compression here: blue, not red.
        assert!(rod.color[2] > rod.color[0], "{:?}", rod.color);
        let tie = s.parts.iter().find(|p| p.kind == PartKind::TieRod).unwrap();
        assert_eq!(tie.color[..3], expect(loads.item("tie_rod").unwrap().axial.unwrap())[..3]);
        // Each leg by its own pivot's axial force: the lower front leg pulls (red).
        let lf = s
            .parts
            .iter()
            .find(|p| matches!(p.shape, Shape::Tube { a, .. } if p.kind == PartKind::LowerArm && (a - design.hardpoints.lower_front).norm() < 1e-9))
            .unwrap();
        assert_eq!(lf.color[..3], expect(loads.item("lower_front").unwrap().axial.unwrap())[..3]);
        assert!(lf.color[0] > lf.color[2]);
        assert!(s.parts.iter().any(|p| matches!(p.shape, Shape::Cone { tip, .. } if (tip - loads.contact).norm() < 1e-9)));
        let legend = s.legend.unwrap();
        assert_eq!((legend.min, legend.max, legend.scale), (-scale, scale, ColorScale::Diverging));
    }
}
