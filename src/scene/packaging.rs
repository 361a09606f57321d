//! The packaging solids in the picture (docs/packaging.md, "Seen"): the wheel solid (the rim's
//! barrel and the tyre as one translucent ring about the spin axis through W, its section the
//! rectangle the clearances use), the links as capsules of the `tubes` diameter and a sphere of the
//! `ball_joints` diameter at every joint, and a clearance's closest pair marked: both parts
//! highlighted, their two closest points joined by a line, the distance written beside it.
//!
//! An option of the views (`wishbone render --packaging`, the report's Packaging section): the
//! plain views keep their drawing of the wheel and the links.

use super::{Label, PartKind, Rgba, Scene, SceneOptions, Shape, Sizes};
use crate::design::Design;
use crate::kinematics::packaging::{closest::WHEEL, ClosestPair, Ring, Solids, CAPSULES};
use crate::kinematics::{Corner, Pose};
use crate::math::{mirror_y, mirror_y_vec, Point3, Real, UnitVector3, Vector3};
use std::f64::consts::TAU;

/// The wheel solid's tyre (its tread and faces): the plain views' tyre, a little denser, since it
/// is the solid the clearance is measured to.
pub const TYRE_SOLID: Rgba = [0.16, 0.16, 0.17, 0.30];
/// The wheel solid's inside: the rim's barrel.
pub const RIM_BARREL: Rgba = [0.62, 0.64, 0.67, 0.35];
/// A highlighted part of a marked pair: a hue no part has (Okabe–Ito's reddish purple, deepened).
pub const HIGHLIGHT: Rgba = [0.80, 0.10, 0.55, 1.0];
/// The line joining the closest points and its end points.
pub const CLOSEST_LINE: Rgba = [0.0, 0.0, 0.0, 1.0];

/// Segments around the wheel solid.
const AROUND: usize = 144;

/// Which clearance's closest pair a picture marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Wheel,
    Link,
}

impl Mark {
    /// How the picture's label names it.
    pub fn title(self) -> &'static str {
        match self {
            Mark::Wheel => "wheel clearance",
            Mark::Link => "link clearance",
        }
    }
}

/// The colour a capsule is drawn in: its part's.
fn capsule_colour(name: &str) -> Rgba {
    match name {
        "upper_front_leg" | "upper_rear_leg" => super::palette::UPPER_ARM,
        "lower_front_leg" | "lower_rear_leg" => super::palette::LOWER_ARM,
        "tie_rod" => super::palette::TIE_ROD,
        "rod" => super::palette::ROD,
        _ => super::palette::DAMPER_BODY,
    }
}

fn capsule_kind(name: &str) -> PartKind {
    match name {
        "upper_front_leg" | "upper_rear_leg" => PartKind::UpperArm,
        "lower_front_leg" | "lower_rear_leg" => PartKind::LowerArm,
        "tie_rod" => PartKind::TieRod,
        "rod" => PartKind::Rod,
        _ => PartKind::Damper,
    }
}

/// The wheel solid as a mesh: the tread (outer cylinder), the barrel (inner cylinder) and the two
/// faces, each its own vertices so that the edges stay sharp; the barrel in `barrel`'s colour,
/// the rest in `tyre`'s.
pub fn ring_mesh(ring: &Ring, tyre: Rgba, barrel: Rgba) -> Shape {
    let a = ring.axis.into_inner();
    let helper = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let u = a.cross(&helper).normalize();
    let v = a.cross(&u);
    let radial = |k: usize| {
        let (s, c) = (TAU * k as Real / AROUND as Real).sin_cos();
        u * c + v * s
    };
    let (mut positions, mut colors, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
    // A band: AROUND + 1 pairs of points (the seam doubled), (radius, along) at both edges.
    let mut band = |(r0, z0): (Real, Real), (r1, z1): (Real, Real), colour: Rgba| {
        let base = positions.len() as u32;
        for k in 0..=AROUND {
            let e = radial(k);
            positions.push(ring.center + e * r0 + a * z0);
            positions.push(ring.center + e * r1 + a * z1);
            colors.push(colour);
            colors.push(colour);
        }
        for k in 0..AROUND as u32 {
            let (p, q) = (base + 2 * k, base + 2 * k + 2);
            triangles.push([p, q, p + 1]);
            triangles.push([q, q + 1, p + 1]);
        }
    };
    let (ri, ro, w) = (ring.inner, ring.outer, ring.half_width);
    band((ro, -w), (ro, w), tyre);
    band((ri, -w), (ri, w), barrel);
    band((ri, w), (ro, w), tyre);
    band((ri, -w), (ro, -w), tyre);
    Shape::Mesh { positions, colors, triangles }
}

impl Scene {
    /// The corner at `pose` as [`Scene::from_pose`] draws it, with its packaging solids in place
    /// of the wheel (and over the links) and, for each of `marks`, that clearance's closest pair
    /// marked; the plain scene when the design has no `packaging` section.
    pub fn packaged(design: &Design, corner: &Corner, pose: &Pose, options: SceneOptions, marks: &[Mark]) -> Scene {
        let mut scene = Scene::from_pose(design, corner, pose, options);
        let Some(solids) = corner.packaging else { return scene };
        let pairs = solids.closest_pairs(pose);
        let marked: Vec<(Mark, ClosestPair)> = marks
            .iter()
            .map(|&m| {
                (
                    m,
                    match m {
                        Mark::Wheel => pairs.wheel,
                        Mark::Link => pairs.link,
                    },
                )
            })
            .collect();
        let highlighted = |name: &str| marked.iter().any(|(_, p)| p.parts.0 == name || p.parts.1 == name);
        // The wheel solid replaces the wheel's drawing (tyre, rim and flanges).
        scene.parts.retain(|p| p.kind != PartKind::Wheel);
        scene.add_solids(design, &solids, pose, &highlighted, false);
        if options.mirror {
            let travel = pose.wheel_center.z - corner.design_wheel_z();
            if let Ok(right) = corner.pose_at_travel(travel, -pose.rack) {
                scene.add_solids(design, &solids, &right, &|_| false, true);
            }
        }
        let sz = Sizes::of(design);
        for (m, pair) in &marked {
            let [p, q] = pair.points;
            scene.tube(PartKind::Marker, CLOSEST_LINE, p, q, sz.line);
            for x in [p, q] {
                scene.push(PartKind::Marker, CLOSEST_LINE, Shape::Sphere { center: x, radius: sz.line * 2.2 });
            }
            let mid = Point3::from((p.coords + q.coords) / 2.0);
            // Written away from the wheel centre, where the picture has room.
            let toward = (mid - pose.wheel_center).try_normalize(1e-9).unwrap_or_else(Vector3::z);
            scene.labels.push(Label { text: format!("{} {} mm", m.title(), crate::format::fixed(pair.value_mm, "mm")), at: mid, toward });
        }
        scene
    }

    /// One corner's packaging solids at `pose` (mirrored in y = 0 for the right corner), the parts
    /// `highlighted` names (a capsule or a joint's key) in the highlight's colour, and the wheel solid's
    /// edges in it when it names the wheel.
    fn add_solids(&mut self, design: &Design, solids: &Solids, pose: &Pose, highlighted: &dyn Fn(&str) -> bool, mirrored: bool) {
        let m = |p: Point3| if mirrored { mirror_y(p) } else { p };
        let edge = Sizes::of(design).line * 1.5;
        let mut ring = solids.ring(pose);
        ring.center = m(ring.center);
        ring.axis = UnitVector3::new_normalize(if mirrored { mirror_y_vec(ring.axis.into_inner()) } else { ring.axis.into_inner() });
        self.push(PartKind::Wheel, TYRE_SOLID, ring_mesh(&ring, TYRE_SOLID, RIM_BARREL));
        if highlighted(WHEEL) {
            // Highlighted by its four edges, so that the solid stays as light as the others' are.
            let a = ring.axis.into_inner();
            for (radius, side) in [(ring.inner, -1.0), (ring.inner, 1.0), (ring.outer, -1.0), (ring.outer, 1.0)] {
                let center = ring.center + a * (side * ring.half_width);
                self.push(PartKind::Wheel, HIGHLIGHT, Shape::Ring { center, axis: ring.axis, radius, tube_radius: edge });
            }
        }
        let parts = solids.parts(pose);
        for (name, c) in CAPSULES.iter().zip(parts.capsules.iter()) {
            let Some(c) = c else { continue };
            let colour = if highlighted(name) { HIGHLIGHT } else { capsule_colour(name) };
            let kind = capsule_kind(name);
            let (a, b) = (m(c.a), m(c.b));
            self.tube(kind, colour, a, b, c.radius);
            for e in [a, b] {
                self.push(kind, colour, Shape::Sphere { center: e, radius: c.radius });
            }
        }
        for (key, s) in parts.spheres() {
            let colour = if highlighted(key) { HIGHLIGHT } else { super::palette::BALL_JOINT };
            self.push(PartKind::BallJoint, colour, Shape::Sphere { center: m(s.center), radius: s.radius });
        }
    }
}
