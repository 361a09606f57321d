//! `wishbone export DESIGN -o corner.glb`: the corner as binary glTF 2.0, with the bump and steer
//! motions as animations of its nodes, for Blender, the three.js editor or any glTF viewer.
//!
//! Written by hand with serde_json (the JSON chunk) and little-endian floats (the BIN chunk): the
//! document is small and fixed in form, and the `gltf-json` crate would add a derive-heavy
//! dependency for what a few `json!` objects say. serde_json's maps are ordered by key, so the same
//! design gives the same bytes.
//!
//! Units and axes: glTF is metres, +Y up, +Z forward, +X left; the design is mm, x forward, y left,
//! z up (docs/conventions.md). A design point (x, y, z) mm is the glTF point (y, z, x) / 1000 — a proper rotation,
//! nothing mirrored.
//!
//! Nodes, each a rigid body with its own mesh and material (named alike, in the report's palette),
//! its geometry at the design position: `chassis` (the pickups), `upper_arm`, `lower_arm`,
//! `knuckle` (with its ball joints), `wheel` (the tyre), `rim` (with five spokes), `tie_rod`, and
//! for a front corner `rack` and `rack_housing`; with an actuation `rod` and `rocker` (a rocker
//! design), `damper_body`, `damper_shaft` and, with a spring rate, `spring` (the coil); with an
//! anti-roll bar `anti_roll_bar` (its half to the centre line and the lever, turning about the
//! bar's axis by the lever angle) and `drop_link` (following its two joints). All are
//! children of `corner` (`axle` with `--mirror`, where the right corner's nodes are named
//! `right_…`). Every moving node's motion is exact at each keyframe: the arms and the rocker turn
//! about their chassis axes, the knuckle, wheel and rim move as the knuckle does, the tie rod and
//! the rod follow their two joints, the damper's body turns about its chassis eye and its shaft
//! follows its moving eye, the rack slides. The coil turns with the damper body and closes with
//! the damper through one morph target (the coil drawn shorter), weighted at each keyframe so that
//! its length changes as the damper's does.
//!
//! Animations, each [`KEYFRAMES`] poses over [`CYCLE_S`] s, interpolated linearly: `bump` (0 →
//! full bump → full droop → 0 travel at rack 0) and, front only, `steer` (0 → rack max → rack min
//! → 0 at design travel), each with a rotation and a translation channel per moving node (and the
//! coil's weight); `spin` (the wheels turn forward once about their spin axes at design, the rest
//! still); with `--mirror`, `roll` (the axle at roll 0 → +span → −span → 0, rack 0, as `wishbone
//! roll` defines it: the body fixed, the wheels in equal and opposite travel; the span is the
//! report's, ±3° or what the linkage reaches).

use crate::design::{Axle, BarDrivenBy, Design};
use crate::kinematics::{Corner, Pose, PoseError, RollError};
use crate::math::there_and_back;
use crate::math::{mirror_y, mirror_y_vec, Point3, Real, UnitVector3, Vector3};
use crate::render::tessellate::{tessellate, Vertex};
use crate::scene::{palette, Part, PartKind, Rgba, Shape, COIL_RADIUS, COIL_SEGMENTS, COIL_TURNS};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use serde_json::{json, Value};

/// Poses sampled per animation (the last equals the first, so the loop is seamless).
pub const KEYFRAMES: usize = 49;
/// Keyframes of the `spin` animation: a turn at a steady rate about a fixed axis through the
/// wheel and rim nodes' origin (the wheel centre) is exact under glTF's spherical interpolation
/// of rotations at any step under half a turn; 45° steps.
pub const SPIN_KEYFRAMES: usize = 9;
/// Seconds per animation cycle.
pub const CYCLE_S: Real = 2.0;

/// Why no glTF could be made.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{file}: {error}")]
    Pose { file: String, error: PoseError },
    #[error("{file}: {error}")]
    Roll { file: String, error: RollError },
}

/// A point of the linkage that a body's motion follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Anchor {
    UpperFront,
    UpperRear,
    LowerFront,
    LowerRear,
    UpperBall,
    LowerBall,
    TieRodOuter,
    TieRodInner,
    PartJoint,
    RockerRod,
    DamperEnd,
    DamperChassis,
    RockerAxis0,
    RockerAxis1,
    /// The anti-roll bar's drop-link joints and axis points.
    BarLinkOuter,
    BarLeverEnd,
    BarAxis0,
    BarAxis1,
}

/// How a body moves from its design position.
#[derive(Debug, Clone, Copy)]
enum Motion {
    Static,
    /// Rigidly with three of its points.
    Frame([Anchor; 3]),
    /// About the first point, keeping the line to the second.
    Link(Anchor, Anchor),
    /// Translated with one point.
    Slide(Anchor),
}

struct Body {
    name: &'static str,
    color: Rgba,
    double_sided: bool,
    parts: Vec<Shape>,
    motion: Motion,
    /// Turns about the wheel's spin axis in the `spin` animation (the wheel and the rim).
    spins: bool,
    /// The spring's coil: its shape at a shorter length, a morph target (below).
    coil: Option<Coil>,
    /// The node's origin (its mesh is drawn about it), where not the design origin.
    pivot: Option<Point3>,
}

/// A coil that closes and opens with the damper: the same parts drawn `squeeze_mm` shorter (the
/// chassis-end perch in place, the moving perch and every turn moved along the damper). Every
/// point of a coil lies at a fixed fraction of its length, so the morph target (shorter minus
/// design) at weight (L₀ − L) / `squeeze_mm` puts the coil's line exactly where a coil of the
/// damper's length L at that pose has it; the body's rigid motion turns it with the damper.
struct Coil {
    shorter: Vec<Shape>,
    squeeze_mm: Real,
}

impl Body {
    fn new(name: &'static str, color: Rgba, parts: Vec<Shape>, motion: Motion) -> Body {
        Body { name, color, double_sided: false, parts, motion, spins: false, coil: None, pivot: None }
    }
}

/// Sides round the coil's wire (its turns, segments and radius are the renders').
const WIRE_SIDES: usize = 6;
/// Spokes drawn in the rim.
const SPOKES: usize = 5;

/// The spring's coil as the renders draw it, for a damper from `chassis` along `dir` whose length
/// at design is `length0`, at length `length`: one swept wire from the body's perch (0.3 `length0`
/// from the chassis eye) to the shaft's (`1.4 body_r` short of the moving eye). Every point of the
/// wire is a fixed combination of the perches and of directions that do not change with the
/// length, so it moves linearly with `length`.
fn coil_parts(chassis: Point3, dir: UnitVector3, length0: Real, length: Real, body_r: Real, line: Real) -> Vec<Shape> {
    let d = dir.into_inner();
    let (lo, hi) = perches(chassis, d, length0, length, body_r);
    let coil_r = body_r * COIL_RADIUS;
    let helper = if d.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() };
    let e1 = d.cross(&helper).normalize();
    let e2 = d.cross(&e1);
    let (steps, wire) = (COIL_TURNS * COIL_SEGMENTS, line * 1.8);
    let mut positions = Vec::with_capacity((steps + 1) * WIRE_SIDES);
    for i in 0..=steps {
        let t = i as Real / steps as Real;
        let phi = t * COIL_TURNS as Real * std::f64::consts::TAU;
        let radial = e1 * phi.cos() + e2 * phi.sin();
        let centre = lo + (hi - lo) * t + radial * coil_r;
        // The wire's section in the plane of the radial and the damper's axis (the coil's pitch
        // is small, so that plane is nearly square to the wire).
        positions.extend((0..WIRE_SIDES).map(|k| {
            let psi = std::f64::consts::TAU * k as Real / WIRE_SIDES as Real;
            centre + (radial * psi.cos() + d * psi.sin()) * wire
        }));
    }
    let at = |i: usize, k: usize| (i * WIRE_SIDES + k % WIRE_SIDES) as u32;
    let triangles = (0..steps)
        .flat_map(|i| {
            (0..WIRE_SIDES).flat_map(move |k| [[at(i, k), at(i + 1, k), at(i + 1, k + 1)], [at(i, k), at(i + 1, k + 1), at(i, k + 1)]])
        })
        .collect();
    let colors = vec![palette::SPRING; positions.len()];
    vec![Shape::Mesh { positions, colors, triangles }]
}

/// The spring's perches for a damper of design length `length0` at length `length`: one on the
/// body (carried by `damper_body`), one on the shaft (carried by `damper_shaft`).
fn perches(chassis: Point3, dir: Vector3, length0: Real, length: Real, body_r: Real) -> (Point3, Point3) {
    (chassis + dir * (0.3 * length0), chassis + dir * (length - body_r * 1.4))
}

fn at(design: &Design, pose: &Pose, a: Anchor) -> Point3 {
    let hp = &design.hardpoints;
    let act = design.actuation.as_ref();
    let ap = pose.actuation.as_ref();
    let rocker = act.and_then(|s| s.rocker());
    let bar = act.and_then(|s| s.anti_roll_bar.as_ref());
    match a {
        Anchor::UpperFront => hp.upper_front,
        Anchor::UpperRear => hp.upper_rear,
        Anchor::LowerFront => hp.lower_front,
        Anchor::LowerRear => hp.lower_rear,
        Anchor::UpperBall => pose.upper_ball,
        Anchor::LowerBall => pose.lower_ball,
        Anchor::TieRodOuter => pose.tie_rod_outer,
        Anchor::TieRodInner => pose.tie_rod_inner,
        Anchor::PartJoint => ap.map_or(Point3::origin(), |p| p.part_joint),
        Anchor::RockerRod => ap.and_then(|p| p.rocker_rod).unwrap_or(Point3::origin()),
        Anchor::DamperEnd => ap.map_or(Point3::origin(), |p| p.damper_end),
        Anchor::DamperChassis => act.map_or(Point3::origin(), |s| s.damper_chassis),
        Anchor::RockerAxis0 => rocker.map_or(Point3::origin(), |r| r.axis[0]),
        Anchor::RockerAxis1 => rocker.map_or(Point3::origin(), |r| r.axis[1]),
        Anchor::BarLinkOuter => ap.and_then(|p| p.bar).map_or(Point3::origin(), |b| b.link_outer),
        Anchor::BarLeverEnd => ap.and_then(|p| p.bar).map_or(Point3::origin(), |b| b.lever_end),
        Anchor::BarAxis0 => bar.map_or(Point3::origin(), |b| b.lever_axis[0]),
        Anchor::BarAxis1 => bar.map_or(Point3::origin(), |b| b.lever_axis[1]),
    }
}

/// Drawn sizes, mm, scaled with the wheel as the renders scale them.
fn scale(design: &Design) -> Real {
    (design.wheel.radius / 228.0).clamp(0.5, 3.0)
}

/// The bodies of the corner at `pose` (the design pose), in node order.
fn bodies(design: &Design, corner: &Corner, pose: &Pose) -> Vec<Body> {
    use Anchor::*;
    let s = scale(design);
    let (arm, tie, ball, pickup, knuckle) = (7.0 * s, 5.5 * s, 12.0 * s, 9.0 * s, 9.0 * s);
    let hp = &design.hardpoints;
    let (kd, ku, wct, rat, w) = (pose.lower_ball, pose.upper_ball, pose.tie_rod_outer, pose.tie_rod_inner, pose.wheel_center);
    let a = pose.spin_axis;
    let tube = |a: Point3, b: Point3, radius: Real| Shape::Tube { a, b, radius };
    let sphere = |center: Point3, radius: Real| Shape::Sphere { center, radius };
    let mut chassis: Vec<Shape> = [hp.upper_front, hp.upper_rear, hp.lower_front, hp.lower_rear]
        .into_iter()
        .map(|p| Shape::Cuboid { center: p, half: Vector3::repeat(pickup) })
        .collect();
    let root = w - a.into_inner() * (design.wheel.width * 0.28);
    let flange = w - a.into_inner() * (design.wheel.width * 0.08);
    let arm_root = kd + (ku - kd) * 0.25;
    let knuckle_parts = vec![
        Shape::Plate { corners: [kd, ku, root], thickness: knuckle * 1.2 },
        tube(kd, ku, knuckle),
        tube(kd, root, knuckle),
        tube(ku, root, knuckle),
        tube(arm_root, wct, knuckle * 0.8),
        tube(root, flange, knuckle * 1.4),
        tube(flange - a.into_inner() * 5.0, flange + a.into_inner() * 5.0, design.wheel.radius * 0.16),
        sphere(kd, ball),
        sphere(ku, ball),
        sphere(wct, ball),
    ];
    let (r, wd) = (design.wheel.radius, design.wheel.width);
    let rim_r = r * 0.70;
    let knuckle_frame = Motion::Frame([LowerBall, UpperBall, TieRodOuter]);
    // Five spokes in the rim's mid plane, so that the `spin` animation shows the wheel turning.
    let (e1, e2) = {
        let ax = a.into_inner();
        let helper = if ax.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() };
        let e1 = ax.cross(&helper).normalize();
        (e1, ax.cross(&e1))
    };
    let hub_r = design.wheel.radius * 0.16;
    let spokes = (0..SPOKES).map(|i| {
        let phi = std::f64::consts::TAU * i as Real / SPOKES as Real;
        let radial = e1 * phi.cos() + e2 * phi.sin();
        tube(w + radial * hub_r, w + radial * (rim_r * 0.97), arm * 0.9)
    });
    let rim_parts = [-0.46, 0.46]
        .into_iter()
        .map(|k| Shape::Ring { center: w + a.into_inner() * (wd * k), axis: a, radius: rim_r, tube_radius: 1.8 * 1.6 * s })
        .chain(std::iter::once(Shape::Shell { center: w, axis: a, radius: rim_r, width: wd * 0.92 }))
        .chain(spokes)
        .collect();
    let tyre = Shape::Tyre { center: w, axis: a, radius: r, inner_radius: rim_r, width: wd };
    let mut out = vec![
        Body::new(
            "upper_arm",
            palette::UPPER_ARM,
            vec![tube(hp.upper_front, ku, arm), tube(hp.upper_rear, ku, arm)],
            Motion::Frame([UpperFront, UpperRear, UpperBall]),
        ),
        Body::new(
            "lower_arm",
            palette::LOWER_ARM,
            vec![tube(hp.lower_front, kd, arm), tube(hp.lower_rear, kd, arm)],
            Motion::Frame([LowerFront, LowerRear, LowerBall]),
        ),
        Body::new("knuckle", palette::KNUCKLE, knuckle_parts, knuckle_frame),
        Body { spins: true, pivot: Some(w), ..Body::new("wheel", palette::TYRE, vec![tyre], knuckle_frame) },
        Body { spins: true, pivot: Some(w), double_sided: true, ..Body::new("rim", palette::RIM_FLANGE, rim_parts, knuckle_frame) },
        Body::new("tie_rod", palette::TIE_ROD, vec![tube(rat, wct, tie), sphere(rat, ball)], Motion::Link(TieRodInner, TieRodOuter)),
    ];
    match design.axle {
        Axle::Front => {
            let at0 = corner.design_pose().tie_rod_inner;
            let max = design.rack.map_or(0.0, |r| r.max.max(0.0));
            let end = Point3::new(at0.x, (at0.y - max - 2.0 * ball).max(0.0), at0.z);
            let centre = Point3::new(at0.x, 0.0, at0.z);
            out.push(Body::new("rack", palette::RACK, vec![tube(centre, rat, arm * 0.9)], Motion::Slide(TieRodInner)));
            out.push(Body::new("rack_housing", palette::RACK_HOUSING, vec![tube(centre, end, arm * 2.0)], Motion::Static));
        }
        Axle::Rear => chassis.push(Shape::Cuboid { center: rat, half: Vector3::repeat(pickup) }),
    }
    if let (Some(spec), Some(ap)) = (design.actuation.as_ref(), pose.actuation.as_ref()) {
        let (chassis_eye, end) = (spec.damper_chassis, ap.damper_end);
        if let (Some(rk), Some(rod)) = (spec.rocker(), ap.rocker_rod) {
            let u = (rk.axis[1] - rk.axis[0]).normalize();
            let mid = Point3::from((rod.coords + end.coords) / 2.0);
            let pivot = rk.axis[0] + u * (mid - rk.axis[0]).dot(&u);
            let rod_parts = vec![tube(ap.part_joint, rod, tie * 0.9), sphere(ap.part_joint, ball * 0.75), sphere(rod, ball * 0.75)];
            out.push(Body::new("rod", palette::ROD, rod_parts, Motion::Link(PartJoint, RockerRod)));
            let mut rocker_parts = vec![
                Shape::Plate { corners: [pivot, rod, end], thickness: knuckle },
                tube(pivot, rod, knuckle * 0.7),
                tube(pivot, end, knuckle * 0.7),
            ];
            // A bar's drop link on the rocker: an arm of the rocker out to its joint, as the renders draw it.
            if let (Some(bar), Some(b)) = (spec.anti_roll_bar.as_ref(), ap.bar) {
                if bar.driven_by == BarDrivenBy::Rocker {
                    rocker_parts.push(tube(pivot, b.link_outer, knuckle * 0.6));
                }
            }
            out.push(Body::new("rocker", palette::ROCKER, rocker_parts, Motion::Frame([RockerAxis0, RockerAxis1, RockerRod])));
        }
        if let (Some(bar), Some(b)) = (spec.anti_roll_bar.as_ref(), ap.bar) {
            // The bar's half to the centre line and its lever, as the renders draw them: one body
            // turning about the bar's axis by β; the drop link follows its two joints.
            let (a0, a1) = (bar.lever_axis[0], bar.lever_axis[1]);
            let u = (a1 - a0).normalize();
            let root = a0 + u * (bar.lever_end - a0).dot(&u);
            let centre = if u.y.abs() > 1e-3 { root - u * (root.y / u.y) } else { Point3::new(root.x, 0.0, root.z) };
            let lever_parts = vec![tube(root, centre, arm * 0.75), tube(root, b.lever_end, knuckle * 0.6), sphere(root, knuckle * 0.9)];
            out.push(Body::new("anti_roll_bar", palette::ANTI_ROLL_BAR, lever_parts, Motion::Frame([BarAxis0, BarAxis1, BarLeverEnd])));
            let link_parts =
                vec![tube(b.link_outer, b.lever_end, tie * 0.75), sphere(b.link_outer, ball * 0.6), sphere(b.lever_end, ball * 0.6)];
            out.push(Body::new("drop_link", palette::DROP_LINK, link_parts, Motion::Link(BarLinkOuter, BarLeverEnd)));
            let bearing = root + (centre - root).normalize() * (2.5 * knuckle).min((centre - root).norm());
            chassis.push(Shape::Cuboid { center: bearing, half: Vector3::repeat(pickup * 0.7) });
        }
        let length0 = spec.design_damper_length();
        let dir = (end - chassis_eye) / length0.max(1e-9);
        let body_r = arm * 1.5;
        let mut body_parts = vec![
            tube(chassis_eye + dir * (body_r * 0.8), chassis_eye + dir * (0.55 * length0), body_r),
            sphere(chassis_eye, body_r * 0.75),
        ];
        let mut shaft_parts = vec![tube(end - dir * (0.6 * length0), end, arm * 0.55), sphere(end, body_r * 0.75)];
        let unit = UnitVector3::new_normalize(end - chassis_eye);
        let line = 1.6 * s;
        // With a spring rate, the coil between two seats (flat discs as wide as the coil), one on
        // the body and one on the shaft; the coil its own body, pushed after the damper's.
        let spring = spec.spring_rate_n_per_mm.map(|_| {
            let (lo, hi) = perches(chassis_eye, dir, length0, length0, body_r);
            let seat = line * 2.2;
            let perch = |p: Point3| tube(p - dir * seat, p + dir * seat, body_r * COIL_RADIUS + line * 1.8);
            body_parts.push(perch(lo));
            shaft_parts.push(perch(hi));
            let coil = |length: Real| coil_parts(chassis_eye, unit, length0, length, body_r, line);
            // A quarter of the coil's design length shorter: the morph target's reference.
            let squeeze_mm = 0.25 * (hi - lo).norm();
            Body {
                coil: Some(Coil { shorter: coil(length0 - squeeze_mm), squeeze_mm }),
                double_sided: true,
                ..Body::new("spring", palette::SPRING, coil(length0), Motion::Link(DamperChassis, DamperEnd))
            }
        });
        out.push(Body::new("damper_body", palette::DAMPER_BODY, body_parts, Motion::Link(DamperChassis, DamperEnd)));
        out.push(Body::new("damper_shaft", palette::DAMPER_SHAFT, shaft_parts, Motion::Link(DamperEnd, DamperChassis)));
        out.extend(spring);
        chassis.push(Shape::Cuboid { center: chassis_eye, half: Vector3::repeat(pickup * 0.8) });
    }
    out.insert(0, Body::new("chassis", palette::CHASSIS, chassis, Motion::Static));
    out
}

/// Design mm (x forward, y left, z up) → glTF (X left, Y up, Z forward), without the unit change.
fn axes() -> Matrix3<Real> {
    Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0)
}

/// A design point, mm, as a glTF point, m.
pub fn to_gltf(p: &Point3) -> [f32; 3] {
    let g = axes() * p.coords * 1e-3;
    [g.x as f32, g.y as f32, g.z as f32]
}

/// The rigid motion (rotation, translation), design frame, that takes `body` from `design_pose` to `pose`.
fn motion(design: &Design, body: &Body, design_pose: &Pose, pose: &Pose, mirrored: bool) -> (Rotation3<Real>, Vector3) {
    let p = |pose: &Pose, a: Anchor| {
        let q = at(design, pose, a);
        if mirrored {
            mirror_y(q)
        } else {
            q
        }
    };
    let frame = |a: Point3, b: Point3, c: Point3| {
        let e1 = (b - a).normalize();
        let e2 = ((c - a) - e1 * (c - a).dot(&e1)).normalize();
        Matrix3::from_columns(&[e1, e2, e1.cross(&e2)])
    };
    match body.motion {
        Motion::Static => (Rotation3::identity(), Vector3::zeros()),
        Motion::Frame([a, b, c]) => {
            let f0 = frame(p(design_pose, a), p(design_pose, b), p(design_pose, c));
            let f1 = frame(p(pose, a), p(pose, b), p(pose, c));
            let r = Rotation3::from_matrix_unchecked(f1 * f0.transpose());
            (r, p(pose, a) - r * p(design_pose, a))
        }
        Motion::Link(a, b) => {
            let d0 = p(design_pose, b) - p(design_pose, a);
            let d1 = p(pose, b) - p(pose, a);
            let r = Rotation3::rotation_between(&d0, &d1).unwrap_or_else(Rotation3::identity);
            (r, p(pose, a) - r * p(design_pose, a))
        }
        Motion::Slide(a) => (Rotation3::identity(), p(pose, a) - p(design_pose, a)),
    }
}

/// sRGB display value → linear (glTF's baseColorFactor is linear).
fn linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The binary buffer and the JSON arrays that describe it, built together.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Adds `data` (floats, `components` to an element) as a buffer view and an accessor; returns the accessor.
    fn floats(&mut self, data: &[f32], components: usize, kind: &str, target: Option<u32>, bounds: bool) -> usize {
        let offset = self.bin.len();
        for v in data {
            self.bin.extend_from_slice(&v.to_le_bytes());
        }
        let mut view = json!({ "buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4 });
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.views.push(view);
        let count = data.len() / components;
        let mut acc = json!({ "bufferView": self.views.len() - 1, "componentType": 5126, "count": count, "type": kind });
        if bounds {
            let (mut lo, mut hi) = (vec![f32::INFINITY; components], vec![f32::NEG_INFINITY; components]);
            for e in data.chunks(components) {
                for (i, v) in e.iter().enumerate() {
                    lo[i] = lo[i].min(*v);
                    hi[i] = hi[i].max(*v);
                }
            }
            acc["min"] = json!(lo);
            acc["max"] = json!(hi);
        }
        self.accessors.push(acc);
        self.accessors.len() - 1
    }
}

impl Builder {
    /// Adds triangle indices (u16 where they fit, else u32) as an element-array view and an accessor.
    fn indices(&mut self, index: &[u32]) -> usize {
        let offset = self.bin.len();
        let small = index.iter().all(|&i| i <= u16::MAX as u32);
        for &i in index {
            if small {
                self.bin.extend_from_slice(&(i as u16).to_le_bytes());
            } else {
                self.bin.extend_from_slice(&i.to_le_bytes());
            }
        }
        let length = self.bin.len() - offset;
        self.bin.resize(self.bin.len() + (4 - self.bin.len() % 4) % 4, 0);
        self.views.push(json!({ "buffer": 0, "byteOffset": offset, "byteLength": length, "target": 34963 }));
        let component = if small { 5123 } else { 5125 };
        self.accessors
            .push(json!({ "bufferView": self.views.len() - 1, "componentType": component, "count": index.len(), "type": "SCALAR" }));
        self.accessors.len() - 1
    }
}

/// A node's origin, design frame: the design wheel centre for the bodies that spin (so that a turn
/// about their spin axis is a rotation of the node alone), else the design origin.
fn pivot(body: &Body, mirrored: bool) -> Point3 {
    match body.pivot {
        Some(p) if mirrored => mirror_y(p),
        Some(p) => p,
        None => Point3::origin(),
    }
}

/// One animation: its name and its keyframes.
struct Clip {
    name: &'static str,
    frames: Vec<Frame>,
    /// Only the wheel and the rim move (turning about the spin axis).
    spin_only: bool,
}

/// One keyframe: the left corner's pose, the pose the left corner takes for the right wheel
/// (unmirrored: mirror it to place it), and the wheels' spin angle, rad.
struct Frame {
    left: Pose,
    right: Pose,
    spin: Real,
}

/// The .glb bytes of the corner (`mirror`: the whole axle).
pub fn export(design: &Design, corner: &Corner, mirror: bool) -> Result<Vec<u8>, ExportError> {
    let err = |source: PoseError| ExportError::Pose { file: design.file.clone(), error: source };
    let design_pose = *corner.design_pose();
    let bodies = bodies(design, corner, &design_pose);
    let posed = |values: Vec<Real>, at: &dyn Fn(Real) -> (Real, Real)| -> Result<Vec<Frame>, ExportError> {
        values
            .into_iter()
            .map(|v| {
                let (t, x) = at(v);
                Ok(Frame { left: corner.pose_at_travel(t, x)?, right: corner.pose_at_travel(t, -x)?, spin: 0.0 })
            })
            .collect::<Result<_, PoseError>>()
            .map_err(err)
    };
    let mut clips = vec![Clip {
        name: "bump",
        frames: posed(there_and_back(-design.travel.droop, design.travel.bump, KEYFRAMES), &|t| (t, 0.0))?,
        spin_only: false,
    }];
    if let (Axle::Front, Some(r)) = (design.axle, design.rack) {
        clips.push(Clip { name: "steer", frames: posed(there_and_back(r.min, r.max, KEYFRAMES), &|x| (0.0, x))?, spin_only: false });
    }
    // One forward turn of the wheels at design, a turn a cycle.
    let turn = (0..SPIN_KEYFRAMES).map(|k| Frame {
        left: design_pose,
        right: design_pose,
        spin: std::f64::consts::TAU * k as Real / (SPIN_KEYFRAMES - 1) as Real,
    });
    clips.push(Clip { name: "spin", frames: turn.collect(), spin_only: true });
    if mirror {
        // The axle in roll as `wishbone roll` defines it (the body fixed, the wheels in equal and
        // opposite travel): 0 → +span → −span → 0 at rack 0, the report's roll span.
        let roll_err = |source: RollError| ExportError::Roll { file: design.file.clone(), error: source };
        let span = crate::sweep::roll_span_deg(corner).map_err(roll_err)?;
        let frames = there_and_back(-span, span, KEYFRAMES)
            .into_iter()
            .map(|phi| corner.roll_point(phi, 0.0).map(|p| Frame { left: p.left, right: p.right_unmirrored, spin: 0.0 }))
            .collect::<Result<_, RollError>>()
            .map_err(roll_err)?;
        clips.push(Clip { name: "roll", frames, spin_only: false });
    }
    let sides: &[bool] = if mirror { &[false, true] } else { &[false] };

    let mut b = Builder::default();
    let (mut meshes, mut materials, mut nodes) = (Vec::new(), Vec::new(), Vec::new());
    let c = axes();
    for body in &bodies {
        let [r, g, bl, _] = body.color;
        materials.push(json!({
            "name": body.name,
            "doubleSided": body.double_sided,
            "pbrMetallicRoughness": { "baseColorFactor": [linear(r), linear(g), linear(bl), 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6 }
        }));
    }
    // Meshes: one per body and side, at design, in glTF coordinates.
    let mut mesh_of = Vec::new();
    for &mirrored in sides {
        for (i, body) in bodies.iter().enumerate() {
            let pivot = pivot(body, mirrored);
            let glverts = |parts: &[Shape]| -> Vec<([f32; 3], [f32; 3])> {
                let mut verts: Vec<Vertex> = Vec::new();
                for shape in parts {
                    tessellate(&Part { kind: PartKind::Chassis, shape: shape.clone(), color: body.color }, &mut verts);
                }
                if mirrored {
                    // Mirrored in y: flip each triangle's winding with its points.
                    for t in verts.chunks_mut(3) {
                        t.swap(1, 2);
                    }
                }
                let m = if mirrored { -1.0 } else { 1.0 };
                verts
                    .iter()
                    .map(|v| {
                        let p = Point3::new(v.position[0] as Real, m * v.position[1] as Real, v.position[2] as Real) - pivot.coords;
                        let n = (c * Vector3::new(v.normal[0] as Real, m * v.normal[1] as Real, v.normal[2] as Real)).normalize();
                        (to_gltf(&p), [n.x as f32, n.y as f32, n.z as f32])
                    })
                    .collect()
            };
            let verts = glverts(&body.parts);
            // The coil's shorter drawing: the same shapes, so the same vertices in the same order.
            let shorter = body.coil.as_ref().map(|coil| glverts(&coil.shorter));
            debug_assert!(shorter.as_ref().is_none_or(|s| s.len() == verts.len()));
            // Shared vertices once (the tessellation repeats each at every triangle that meets there).
            let (mut upos, mut unrm, mut udelta, mut index) = (Vec::new(), Vec::new(), Vec::new(), Vec::with_capacity(verts.len()));
            let mut seen: std::collections::HashMap<[u32; 9], u32> = std::collections::HashMap::new();
            for (k, (p, n)) in verts.iter().enumerate() {
                let q = shorter.as_ref().map_or(*p, |s| s[k].0);
                let bits = |v: &[f32; 3]| v.map(f32::to_bits);
                let [a, b, cc] = [bits(p), bits(n), bits(&q)];
                let key = [a[0], a[1], a[2], b[0], b[1], b[2], cc[0], cc[1], cc[2]];
                let k = *seen.entry(key).or_insert_with(|| {
                    upos.extend_from_slice(p);
                    unrm.extend_from_slice(n);
                    udelta.extend([q[0] - p[0], q[1] - p[1], q[2] - p[2]]);
                    (upos.len() / 3 - 1) as u32
                });
                index.push(k);
            }
            let pa = b.floats(&upos, 3, "VEC3", Some(34962), true);
            let na = b.floats(&unrm, 3, "VEC3", Some(34962), false);
            let ia = b.indices(&index);
            let name = if mirrored { format!("right_{}", body.name) } else { body.name.to_string() };
            let mut primitive = json!({ "attributes": { "POSITION": pa, "NORMAL": na }, "indices": ia, "material": i, "mode": 4 });
            let mut mesh = json!({ "name": name });
            if shorter.is_some() {
                let ta = b.floats(&udelta, 3, "VEC3", Some(34962), true);
                primitive["targets"] = json!([{ "POSITION": ta }]);
                mesh["weights"] = json!([0.0]);
                mesh["extras"] = json!({ "targetNames": ["shorter"] });
            }
            mesh["primitives"] = json!([primitive]);
            meshes.push(mesh);
            mesh_of.push((name, mirrored, i));
        }
    }
    for (k, (name, mirrored, i)) in mesh_of.iter().enumerate() {
        let mut node = json!({ "name": name, "mesh": k });
        let origin = pivot(&bodies[*i], *mirrored);
        if origin != Point3::origin() {
            node["translation"] = json!(to_gltf(&origin));
        }
        nodes.push(node);
    }
    let root = nodes.len();
    nodes.push(json!({ "name": if mirror { "axle" } else { "corner" }, "children": (0..root).collect::<Vec<_>>() }));

    // Animations: every pose solved once, then each moving node's rotation and translation (and
    // the coil's weight).
    let mut animations = Vec::new();
    for clip in &clips {
        let times: Vec<f32> = (0..clip.frames.len()).map(|k| (CYCLE_S * k as Real / (clip.frames.len() - 1) as Real) as f32).collect();
        let input = b.floats(&times, 1, "SCALAR", None, true);
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for (node, (_, mirrored, i)) in mesh_of.iter().enumerate() {
            let body = &bodies[*i];
            if if clip.spin_only { !body.spins } else { matches!(body.motion, Motion::Static) } {
                continue;
            }
            let (mut rot, mut tr, mut weights): (Vec<f32>, Vec<f32>, Vec<f32>) = (Vec::new(), Vec::new(), Vec::new());
            let mut last: Option<UnitQuaternion<Real>> = None;
            for frame in &clip.frames {
                let pose = if *mirrored { &frame.right } else { &frame.left };
                let (mut r, mut t) = motion(design, body, &design_pose, pose, *mirrored);
                if body.spins && frame.spin != 0.0 {
                    // About the posed spin axis through the posed wheel centre, forward: a turn
                    // about +y-ish on either side (the right wheel's axis, mirrored, points −y).
                    let axis = if *mirrored { -mirror_y_vec(pose.spin_axis.into_inner()) } else { pose.spin_axis.into_inner() };
                    let centre = if *mirrored { mirror_y(pose.wheel_center) } else { pose.wheel_center };
                    let s = Rotation3::from_axis_angle(&UnitVector3::new_normalize(axis), frame.spin);
                    (r, t) = (s * r, s * (t - centre.coords) + centre.coords);
                }
                let rg = Rotation3::from_matrix_unchecked(c * r.matrix() * c.transpose());
                let mut q = UnitQuaternion::from_rotation_matrix(&rg);
                // Successive quaternions in one hemisphere, so the interpolation takes the short way.
                if last.is_some_and(|l| l.coords.dot(&q.coords) < 0.0) {
                    q = UnitQuaternion::new_unchecked(-q.into_inner());
                }
                last = Some(q);
                rot.extend(q.coords.iter().map(|v| *v as f32));
                // The node's translation takes its origin (the pivot) where the motion puts it.
                let origin = pivot(body, *mirrored);
                let tg = c * (r * origin.coords + t) * 1e-3;
                tr.extend([tg.x as f32, tg.y as f32, tg.z as f32]);
                if let (Some(coil), Some(spec), Some(ap)) = (&body.coil, design.actuation.as_ref(), pose.actuation.as_ref()) {
                    let length = (ap.damper_end - spec.damper_chassis).norm();
                    weights.push(((spec.design_damper_length() - length) / coil.squeeze_mm) as f32);
                }
            }
            let mut tracks = vec![("rotation", rot, "VEC4", 4), ("translation", tr, "VEC3", 3)];
            if body.coil.is_some() {
                tracks.push(("weights", weights, "SCALAR", 1));
            }
            for (path, data, kind, components) in tracks {
                let output = b.floats(&data, components, kind, None, false);
                samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
                channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": node, "path": path } }));
            }
        }
        animations.push(json!({ "name": clip.name, "samplers": samplers, "channels": channels }));
    }

    let doc = json!({
        "asset": {
            "version": "2.0",
            "generator": format!("wishbone {}", crate::VERSION),
            "extras": { "design": design.name, "file": design.file, "sha256": design.content_hash(), "units": "metres; glTF X = design y (left), Y = z (up), Z = x (forward)" }
        },
        "scene": 0,
        "scenes": [{ "name": design.name, "nodes": [root] }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{ "byteLength": b.bin.len() }],
        "animations": animations,
    });
    Ok(glb(&serde_json::to_vec(&doc).expect("JSON of plain values"), &b.bin))
}

/// A GLB container: the 12-byte header, the JSON chunk padded with spaces and the BIN chunk padded
/// with zeros, each to 4 bytes.
pub fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| (4 - n % 4) % 4;
    let (jl, bl) = (json.len() + pad(json.len()), bin.len() + pad(bin.len()));
    let total = 12 + 8 + jl + 8 + bl;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(jl as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(out.len() + pad(json.len()), b' ');
    out.extend_from_slice(&(bl as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out.resize(out.len() + pad(bin.len()), 0);
    out
}
