//! A picture of the corner as plain geometry: pose → tubes, spheres, plates, the wheel, markers and
//! the camera that frames them. Pure: no wgpu, no files, no environment; `render` draws it.
//!
//! Vehicle axes (SPEC §1): x forward, y left, z up, mm. Colours are display RGB in 0–1 with an alpha
//! (`< 1` draws the part translucent, after every opaque part).

use crate::design::{Axle, Design};
use crate::kinematics::{ground, Corner, Pose, PoseError, RollPoint};
use crate::math::{mirror_y, mirror_y_vec, Point3, Real, UnitVector3, Vector3};
use crate::sweep::Surface;
use nalgebra::Matrix4;

mod actuation;

/// RGBA, display values in 0–1.
pub type Rgba = [f32; 4];

/// The palette: Okabe–Ito hues (distinct under the common colour-vision deficiencies).
pub mod palette {
    use super::Rgba;
    pub const UPPER_ARM: Rgba = [0.0, 0.447, 0.698, 1.0];
    pub const LOWER_ARM: Rgba = [0.835, 0.369, 0.0, 1.0];
    pub const TIE_ROD: Rgba = [0.0, 0.62, 0.451, 1.0];
    pub const KNUCKLE: Rgba = [0.902, 0.624, 0.0, 1.0];
    pub const RACK: Rgba = [0.337, 0.706, 0.914, 1.0];
    pub const RACK_HOUSING: Rgba = [0.55, 0.57, 0.60, 1.0];
    pub const CHASSIS: Rgba = [0.22, 0.22, 0.24, 1.0];
    pub const PIVOT_AXIS: Rgba = [0.45, 0.45, 0.48, 1.0];
    pub const BALL_JOINT: Rgba = [0.16, 0.16, 0.18, 1.0];
    pub const KINGPIN: Rgba = [0.70, 0.05, 0.15, 1.0];
    pub const TYRE: Rgba = [0.16, 0.16, 0.17, 0.24];
    pub const RIM: Rgba = [0.62, 0.64, 0.67, 0.22];
    pub const RIM_FLANGE: Rgba = [0.50, 0.52, 0.55, 1.0];
    pub const CONTACT: Rgba = [0.05, 0.05, 0.05, 1.0];
    pub const ROLL_CENTER: Rgba = [0.80, 0.475, 0.655, 1.0];
    pub const AXIS_X: Rgba = [0.85, 0.15, 0.15, 1.0];
    pub const AXIS_Y: Rgba = [0.15, 0.60, 0.20, 1.0];
    pub const AXIS_Z: Rgba = [0.15, 0.30, 0.85, 1.0];
    pub const ROD: Rgba = [0.42, 0.42, 0.46, 1.0];
    pub const ROCKER: Rgba = [0.55, 0.27, 0.68, 1.0];
    pub const DAMPER_BODY: Rgba = [0.25, 0.27, 0.31, 1.0];
    pub const DAMPER_SHAFT: Rgba = [0.78, 0.80, 0.83, 1.0];
    pub const SPRING: Rgba = [0.93, 0.76, 0.10, 1.0];
}

/// What a part is, for legends, tests and ghosting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PartKind {
    UpperArm,
    LowerArm,
    TieRod,
    Knuckle,
    BallJoint,
    Rack,
    Chassis,
    KingpinAxis,
    Wheel,
    Marker,
    Axes,
    Surface,
    /// The pushrod or pullrod (SPEC §5).
    Rod,
    Rocker,
    Damper,
    Spring,
    /// What carries the rod's or damper's joint on its part.
    Bracket,
}

/// A primitive shape in vehicle coordinates, mm.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A capped cylinder from `a` to `b`.
    Tube {
        a: Point3,
        b: Point3,
        radius: Real,
    },
    /// A cone from a disc of `radius` at `base` to `tip`.
    Cone {
        base: Point3,
        tip: Point3,
        radius: Real,
    },
    Sphere {
        center: Point3,
        radius: Real,
    },
    /// An axis-aligned box.
    Cuboid {
        center: Point3,
        half: Vector3,
    },
    /// A triangular plate of `thickness` centred on the triangle.
    Plate {
        corners: [Point3; 3],
        thickness: Real,
    },
    /// A torus: a tube of `tube_radius` on the circle of `radius` about `axis` through `center`.
    Ring {
        center: Point3,
        axis: UnitVector3,
        radius: Real,
        tube_radius: Real,
    },
    /// An open cylindrical shell (a rim), `width` along `axis`.
    Shell {
        center: Point3,
        axis: UnitVector3,
        radius: Real,
        width: Real,
    },
    /// A tyre: a rounded section from `inner_radius` to `radius`, `width` wide, revolved about `axis`.
    Tyre {
        center: Point3,
        axis: UnitVector3,
        radius: Real,
        inner_radius: Real,
        width: Real,
    },
    /// A triangle mesh with a colour per vertex (the part's colour is ignored).
    Mesh {
        positions: Vec<Point3>,
        colors: Vec<Rgba>,
        triangles: Vec<[u32; 3]>,
    },
}

/// One drawable part.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub kind: PartKind,
    pub shape: Shape,
    pub color: Rgba,
}

impl Part {
    /// Whether it is drawn translucent (after the opaque parts, back to front).
    pub fn translucent(&self) -> bool {
        self.color[3] < 1.0
    }

    /// A box that contains the part.
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::empty();
        match &self.shape {
            Shape::Tube { a, b: e, radius } | Shape::Cone { base: a, tip: e, radius } => {
                b.add_sphere(a, *radius);
                b.add_sphere(e, *radius);
            }
            Shape::Sphere { center, radius } => b.add_sphere(center, *radius),
            Shape::Cuboid { center, half } => {
                b.add(&(center - half));
                b.add(&(center + half));
            }
            Shape::Plate { corners, thickness } => {
                // A triangle extruded along its normal: its corners on both faces (tight, unlike a
                // sphere about each corner, which is loose in the plate's plane).
                let n = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
                let half = if n.norm() > 0.0 { n.normalize() * (thickness / 2.0) } else { Vector3::zeros() };
                for c in corners {
                    b.add(&(c + half));
                    b.add(&(c - half));
                }
            }
            Shape::Ring { center, axis, radius, tube_radius } => {
                b.add_disc(center, axis, radius + tube_radius, *tube_radius);
            }
            Shape::Shell { center, axis, radius, width } => b.add_disc(center, axis, *radius, width / 2.0),
            Shape::Tyre { center, axis, radius, width, .. } => b.add_disc(center, axis, *radius, width / 2.0),
            Shape::Mesh { positions, .. } => positions.iter().for_each(|p| b.add(p)),
        }
        b
    }

    /// A point to sort translucent parts by.
    pub fn centroid(&self) -> Point3 {
        let b = self.bounds();
        nalgebra::center(&b.min, &b.max)
    }
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Point3,
    pub max: Point3,
}

impl Aabb {
    /// Contains nothing; `add` grows it.
    pub fn empty() -> Aabb {
        Aabb {
            min: Point3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY),
            max: Point3::new(Real::NEG_INFINITY, Real::NEG_INFINITY, Real::NEG_INFINITY),
        }
    }

    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    pub fn add(&mut self, p: &Point3) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    pub fn add_sphere(&mut self, c: &Point3, r: Real) {
        let d = Vector3::repeat(r);
        self.add(&(c - d));
        self.add(&(c + d));
    }

    /// A disc of `radius` about `axis`, thickened by `half_width` either side along it.
    pub fn add_disc(&mut self, c: &Point3, axis: &UnitVector3, radius: Real, half_width: Real) {
        // The extent of a circle of radius r about unit a along axis i is r·sqrt(1 − a_i²).
        let a = axis.into_inner();
        let e = Vector3::new(
            radius * (1.0 - a.x * a.x).max(0.0).sqrt() + half_width * a.x.abs(),
            radius * (1.0 - a.y * a.y).max(0.0).sqrt() + half_width * a.y.abs(),
            radius * (1.0 - a.z * a.z).max(0.0).sqrt() + half_width * a.z.abs(),
        );
        self.add(&(c - e));
        self.add(&(c + e));
    }

    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.inf(&o.min), max: self.max.sup(&o.max) }
    }

    pub fn center(&self) -> Point3 {
        nalgebra::center(&self.min, &self.max)
    }

    /// The length of the diagonal.
    pub fn diagonal(&self) -> Real {
        (self.max - self.min).norm()
    }

    pub fn contains(&self, o: &Aabb, tol: Real) -> bool {
        (0..3).all(|i| o.min[i] >= self.min[i] - tol && o.max[i] <= self.max[i] + tol)
    }

    pub fn corners(&self) -> [Point3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Point3::new(a.x, a.y, a.z),
            Point3::new(b.x, a.y, a.z),
            Point3::new(a.x, b.y, a.z),
            Point3::new(b.x, b.y, a.z),
            Point3::new(a.x, a.y, b.z),
            Point3::new(b.x, a.y, b.z),
            Point3::new(a.x, b.y, b.z),
            Point3::new(b.x, b.y, b.z),
        ]
    }
}

/// A colour scale drawn beside the picture: what the surface's colours mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// e.g. `camber, deg`.
    pub title: String,
    pub min: Real,
    pub max: Real,
}

/// What to draw besides the corner itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOptions {
    /// Add the right corner, mirrored in y = 0 (posed at −rack, as the rack moves both ends alike).
    pub mirror: bool,
    /// Contact point, roll centre and kingpin ground point.
    pub markers: bool,
    /// The x-y-z triad.
    pub axes: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions { mirror: false, markers: true, axes: true }
    }
}

/// Which quantity colours the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceMetric {
    Camber,
    Toe,
    Travel,
}

impl SurfaceMetric {
    pub fn name(self) -> &'static str {
        match self {
            SurfaceMetric::Camber => "camber",
            SurfaceMetric::Toe => "toe",
            SurfaceMetric::Travel => "travel",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            SurfaceMetric::Travel => "mm",
            _ => "deg",
        }
    }

    fn value(self, p: &crate::sweep::SurfacePoint) -> Real {
        match self {
            SurfaceMetric::Camber => p.camber_deg,
            SurfaceMetric::Toe => p.toe_deg,
            SurfaceMetric::Travel => p.travel_mm,
        }
    }
}

/// Everything to draw, in vehicle coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub parts: Vec<Part>,
    /// The ground: the horizontal plane through the contact point at the drawn pose, z in mm.
    pub ground_z: Real,
    /// A colour scale, for the surface mode.
    pub legend: Option<Legend>,
    /// Grid spacing, mm: minor and major lines.
    pub grid: (Real, Real),
    /// The height a backdrop grid counts z from, and what it is (for the note under the picture).
    pub z_datum: (Real, &'static str),
}

/// Sizes of the drawn parts, mm, scaled with the wheel (an FSAE 13" wheel is 1).
#[derive(Debug, Clone, Copy)]
struct Sizes {
    arm: Real,
    tie_rod: Real,
    ball: Real,
    pickup: Real,
    knuckle: Real,
    line: Real,
    marker: Real,
}

impl Sizes {
    fn of(design: &Design) -> Sizes {
        let s = (design.wheel.radius / 228.0).clamp(0.5, 3.0);
        Sizes { arm: 7.0 * s, tie_rod: 5.5 * s, ball: 12.0 * s, pickup: 9.0 * s, knuckle: 9.0 * s, line: 1.6 * s, marker: 8.0 * s }
    }
}

fn with_alpha(c: Rgba, a: f32) -> Rgba {
    [c[0], c[1], c[2], c[3] * a]
}

impl Scene {
    /// An empty scene with its ground at `ground_z`.
    pub fn new(ground_z: Real) -> Scene {
        Scene { parts: Vec::new(), ground_z, legend: None, grid: (10.0, 100.0), z_datum: (ground_z, "the ground") }
    }

    pub fn push(&mut self, kind: PartKind, color: Rgba, shape: Shape) {
        self.parts.push(Part { kind, shape, color });
    }

    fn tube(&mut self, kind: PartKind, color: Rgba, a: Point3, b: Point3, radius: Real) {
        if (b - a).norm() > 1e-9 {
            self.push(kind, color, Shape::Tube { a, b, radius });
        }
    }

    /// A dashed thin line.
    fn dashed(&mut self, kind: PartKind, color: Rgba, a: Point3, b: Point3, radius: Real, dash: Real) {
        let len = (b - a).norm();
        let n = ((len / (2.0 * dash)).round() as usize).max(1);
        let step = (b - a) / (2 * n - 1) as Real;
        for i in 0..n {
            let s = a + step * (2 * i) as Real;
            self.tube(kind, color, s, s + step, radius);
        }
    }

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
        }
        if options.markers {
            scene.add_markers(design, corner, pose);
        }
        if options.axes {
            scene.add_axes(Sizes::of(design).arm * 1.1);
        }
        scene
    }

    /// The whole axle at a roll point (SPEC §6): the left corner and the mirrored right one, the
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
        for g in &ghosts {
            scene.add_corner(design, corner, g, 0.35, false);
        }
        Ok(scene)
    }

    /// The seed's kinematic surface: W over the λ × rack grid as a shaded mesh coloured by
    /// `metric` (a polyline where there is one rack value), with its legend and the design W.
    pub fn surface(design: &Design, corner: &Corner, surface: &Surface, metric: SurfaceMetric) -> Scene {
        let sz = Sizes::of(design);
        let (nl, nr) = (surface.lambdas_deg.len(), surface.racks.len());
        let values: Vec<Real> = surface.points().map(|p| metric.value(&p)).collect();
        let (lo, hi) = values.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let (lo, hi) = if hi - lo < 1e-9 { (lo - 0.5, hi + 0.5) } else { (lo, hi) };
        let color = |v: Real| colormap(((v - lo) / (hi - lo)) as f32);
        let design_w = corner.design_pose().wheel_center;
        let mut lowest = Real::INFINITY;
        surface.points().for_each(|p| lowest = lowest.min(p.wheel_center.z));
        // The grid sits a little below the surface so that it reads as a floor under it.
        let mut scene = Scene::new(lowest - 10.0);
        scene.grid = (1.0, 10.0);
        scene.z_datum = (design_w.z, "the design wheel centre");
        let span = {
            let mut b = Aabb::empty();
            surface.points().for_each(|p| b.add(&p.wheel_center));
            b.diagonal().max(1.0)
        };
        let line_r = span * 0.0025;
        if nl >= 2 && nr >= 2 {
            let positions: Vec<Point3> = surface.points().map(|p| p.wheel_center).collect();
            let colors: Vec<Rgba> = values.iter().map(|&v| color(v)).collect();
            let mut triangles = Vec::with_capacity(2 * (nl - 1) * (nr - 1));
            let idx = |il: usize, ir: usize| (ir * nl + il) as u32;
            for ir in 0..nr - 1 {
                for il in 0..nl - 1 {
                    triangles.push([idx(il, ir), idx(il + 1, ir), idx(il + 1, ir + 1)]);
                    triangles.push([idx(il, ir), idx(il + 1, ir + 1), idx(il, ir + 1)]);
                }
            }
            scene.push(PartKind::Surface, [1.0; 4], Shape::Mesh { positions, colors, triangles });
            // Iso-lines of the grid: about eight each way, plus the edges.
            let every = |n: usize| ((n - 1) / 8).max(1);
            let dark = [0.15, 0.15, 0.15, 1.0];
            for ir in (0..nr).step_by(every(nr)).chain([nr - 1]) {
                for il in 0..nl - 1 {
                    scene.tube(PartKind::Surface, dark, surface.at(il, ir).wheel_center, surface.at(il + 1, ir).wheel_center, line_r);
                }
            }
            for il in (0..nl).step_by(every(nl)).chain([nl - 1]) {
                for ir in 0..nr - 1 {
                    scene.tube(PartKind::Surface, dark, surface.at(il, ir).wheel_center, surface.at(il, ir + 1).wheel_center, line_r);
                }
            }
        } else {
            let line: Vec<_> = (0..nr).flat_map(|ir| (0..nl).map(move |il| (il, ir))).collect();
            for w in line.windows(2) {
                let (p, q) = (surface.at(w[0].0, w[0].1), surface.at(w[1].0, w[1].1));
                let c = color((metric.value(&p) + metric.value(&q)) / 2.0);
                scene.tube(PartKind::Surface, c, p.wheel_center, q.wheel_center, span * 0.012);
                scene.push(PartKind::Surface, c, Shape::Sphere { center: q.wheel_center, radius: span * 0.012 });
            }
        }
        scene.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: design_w, radius: span * 0.015 });
        scene.add_axes(span * 0.01);
        scene.legend = Some(Legend { title: format!("{}, {}", metric.name(), metric.unit()), min: lo, max: hi });
        let _ = sz;
        scene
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
        let metrics = corner.metrics(pose);
        let c = g.contact;
        self.push(PartKind::Marker, palette::CONTACT, Shape::Sphere { center: c, radius: sz.marker });
        let (h, l) = (g.heading * 40.0, g.lateral * 40.0);
        self.tube(PartKind::Marker, palette::CONTACT, c - h, c + h, sz.line * 1.2);
        self.tube(PartKind::Marker, palette::CONTACT, c - l, c + l, sz.line * 1.2);
        self.push(PartKind::Marker, palette::KINGPIN, Shape::Sphere { center: g.kingpin_ground, radius: sz.marker * 0.6 });
        let rc = Point3::new(c.x, 0.0, c.z + metrics.roll_center_z_mm);
        if rc.coords.iter().all(|v| v.is_finite()) && (rc - c).norm() < 20.0 * design.wheel.radius {
            self.push(PartKind::Marker, palette::ROLL_CENTER, Shape::Sphere { center: rc, radius: sz.marker * 1.2 });
            self.dashed(PartKind::Marker, palette::ROLL_CENTER, c, rc, sz.line, 10.0);
        }
    }

    /// An x-y-z triad (x forward red, y left green, z up blue) beside the parts, on the ground.
    fn add_axes(&mut self, radius: Real) {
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

    /// A box containing every part.
    pub fn bounds(&self) -> Aabb {
        self.parts.iter().fold(Aabb::empty(), |b, p| b.union(&p.bounds()))
    }
}

/// The surface a render shows by default: λ from full droop to full bump (41 values) by the
/// design's rack range (21 values; rack 0 alone for a rear corner).
pub fn default_surface(design: &Design, corner: &Corner) -> Result<Surface, PoseError> {
    let (lo, hi) = crate::sweep::travel_lambda_span(design, corner)?;
    let lambdas = crate::sweep::linspace(lo.to_degrees(), hi.to_degrees(), 41);
    let racks = match (design.axle, design.rack) {
        (Axle::Front, Some(r)) => crate::sweep::linspace(r.min, r.max, 21),
        _ => vec![0.0],
    };
    Surface::compute(corner, &lambdas, &racks)
}

/// A perceptually even colour scale (viridis, by its published control points), `t` in 0–1.
pub fn colormap(t: f32) -> Rgba {
    const STOPS: [[f32; 3]; 9] = [
        [0.267, 0.005, 0.329],
        [0.279, 0.175, 0.483],
        [0.230, 0.322, 0.546],
        [0.173, 0.449, 0.558],
        [0.128, 0.567, 0.551],
        [0.153, 0.681, 0.504],
        [0.361, 0.785, 0.388],
        [0.667, 0.862, 0.196],
        [0.993, 0.906, 0.144],
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, 1.0]
}

/// The engineering views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    /// Orthographic, from ahead of the car looking rearward (+y, the left, is on the right).
    Front,
    /// Orthographic, from the left looking inboard (forward is on the left).
    Side,
    /// Orthographic, from above (forward is up, the left is on the left).
    Top,
    /// Perspective, from ahead, inboard and above (the linkage in front of its wheel).
    Iso,
}

impl View {
    pub const ALL: [View; 4] = [View::Front, View::Side, View::Top, View::Iso];

    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
            View::Iso => "iso",
        }
    }

    /// The direction the camera looks along, and the image's up.
    fn basis(self) -> (Vector3, Vector3) {
        match self {
            View::Front => (-Vector3::x(), Vector3::z()),
            View::Side => (-Vector3::y(), Vector3::z()),
            View::Top => (-Vector3::z(), Vector3::x()),
            View::Iso => (Vector3::new(-1.0, 0.85, -0.75).normalize(), Vector3::z()),
        }
    }
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Parallel rays; the view spans ±`half_height` mm vertically (and ±half_height·aspect across).
    Orthographic { half_height: Real },
    /// Vertical field of view, radians.
    Perspective { fov_y: Real },
}

/// A camera, fixed by the view and the scene's bounds (no state, the same every time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub view: View,
    pub eye: Point3,
    /// The unit direction the camera looks along.
    pub forward: Vector3,
    /// The image's up, unit, ⟂ forward.
    pub up: Vector3,
    pub projection: Projection,
    /// Width / height of the image.
    pub aspect: Real,
    pub near: Real,
    pub far: Real,
    /// After projection: NDC scale and offset that centre and fit the framed box.
    pub zoom: Real,
    pub shift: (Real, Real),
}

/// The fraction of the image left free around the framed parts, each side.
const MARGIN: Real = 0.06;

impl Camera {
    /// The camera of `view` that shows all of `bounds` in a `width` × `height` image with a margin.
    pub fn frame(view: View, bounds: &Aabb, width: u32, height: u32) -> Camera {
        Camera::frame_points(view, bounds, &bounds.corners(), width, height)
    }

    /// The camera of `view` for `scene`: framed on the corners of each part's own box (tighter
    /// than the scene's box in perspective, and as safe).
    pub fn for_scene(view: View, scene: &Scene, width: u32, height: u32) -> Camera {
        let points: Vec<Point3> = scene.parts.iter().flat_map(|p| p.bounds().corners()).collect();
        Camera::frame_points(view, &scene.bounds(), &points, width, height)
    }

    /// The camera of `view` that shows every one of `points` (all inside `bounds`).
    pub fn frame_points(view: View, bounds: &Aabb, points: &[Point3], width: u32, height: u32) -> Camera {
        let aspect = width.max(1) as Real / height.max(1) as Real;
        let (forward, up) = view.basis();
        let up = (up - forward * forward.dot(&up)).normalize();
        let right = forward.cross(&up);
        let b = if bounds.is_empty() { Aabb { min: Point3::origin(), max: Point3::new(1.0, 1.0, 1.0) } } else { *bounds };
        let center = b.center();
        let radius = (b.diagonal() / 2.0).max(1.0);
        let corners = if points.is_empty() { b.corners().to_vec() } else { points.to_vec() };
        let fit = 1.0 - 2.0 * MARGIN;
        match view {
            View::Iso => {
                let fov_y: Real = 30f64.to_radians();
                let ty = (fov_y / 2.0).tan();
                let tx = ty * aspect;
                // Far enough back that every corner lies inside the frustum.
                let dist = corners
                    .iter()
                    .map(|p| {
                        let v = p - center;
                        let depth_toward = -v.dot(&forward);
                        (v.dot(&right).abs() / tx).max(v.dot(&up).abs() / ty) + depth_toward
                    })
                    .fold(radius, Real::max)
                    * 1.02;
                let eye = center - forward * dist;
                let mut cam = Camera {
                    view,
                    eye,
                    forward,
                    up,
                    projection: Projection::Perspective { fov_y },
                    aspect,
                    near: (dist - radius * 1.05).max(dist * 0.05),
                    far: dist + radius * 3.0,
                    zoom: 1.0,
                    shift: (0.0, 0.0),
                };
                cam.fit_ndc(&corners, fit);
                cam
            }
            _ => {
                let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
                for p in &corners {
                    let v = p - center;
                    x0 = x0.min(v.dot(&right));
                    x1 = x1.max(v.dot(&right));
                    y0 = y0.min(v.dot(&up));
                    y1 = y1.max(v.dot(&up));
                }
                let half_height = (((x1 - x0) / 2.0) / aspect).max((y1 - y0) / 2.0).max(1.0) / fit;
                let target = center + right * ((x0 + x1) / 2.0) + up * ((y0 + y1) / 2.0);
                // Back off well beyond the parts: the backdrop grid sits behind them.
                let eye = target - forward * (radius * 2.0);
                Camera {
                    view,
                    eye,
                    forward,
                    up,
                    projection: Projection::Orthographic { half_height },
                    aspect,
                    near: radius * 0.5,
                    far: radius * 4.5,
                    zoom: 1.0,
                    shift: (0.0, 0.0),
                }
            }
        }
    }

    /// The image's right, unit.
    pub fn right(&self) -> Vector3 {
        self.forward.cross(&self.up)
    }

    /// World → camera (right-handed, looking down −z).
    pub fn view_matrix(&self) -> Matrix4<Real> {
        let target = self.eye + self.forward;
        Matrix4::look_at_rh(&self.eye, &target, &self.up)
    }

    /// Camera → clip space, depth 0 (near) to 1 (far), with the framing zoom and shift.
    pub fn projection_matrix(&self) -> Matrix4<Real> {
        let (n, f) = (self.near, self.far);
        let base = match self.projection {
            Projection::Orthographic { half_height } => {
                let (h, w) = (half_height, half_height * self.aspect);
                Matrix4::new(1.0 / w, 0.0, 0.0, 0.0, 0.0, 1.0 / h, 0.0, 0.0, 0.0, 0.0, -1.0 / (f - n), -n / (f - n), 0.0, 0.0, 0.0, 1.0)
            }
            Projection::Perspective { fov_y } => {
                let t = 1.0 / (fov_y / 2.0).tan();
                Matrix4::new(t / self.aspect, 0.0, 0.0, 0.0, 0.0, t, 0.0, 0.0, 0.0, 0.0, f / (n - f), n * f / (n - f), 0.0, 0.0, -1.0, 0.0)
            }
        };
        // x' = zoom·x + shift·w: a crop of the image plane, still linear in clip space.
        let crop =
            Matrix4::new(self.zoom, 0.0, 0.0, self.shift.0, 0.0, self.zoom, 0.0, self.shift.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        crop * base
    }

    pub fn view_projection(&self) -> Matrix4<Real> {
        self.projection_matrix() * self.view_matrix()
    }

    /// A point's normalised device coordinates: x, y in −1…1 when in the image, depth 0…1.
    pub fn project(&self, p: &Point3) -> Point3 {
        let c = self.view_projection() * p.to_homogeneous();
        Point3::new(c.x / c.w, c.y / c.w, c.z / c.w)
    }

    /// Zooms and shifts so that `points` span `fit` of the image, centred.
    fn fit_ndc(&mut self, points: &[Point3], fit: Real) {
        let (mut x0, mut x1, mut y0, mut y1) = (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
        for p in points {
            let q = self.project(p);
            x0 = x0.min(q.x);
            x1 = x1.max(q.x);
            y0 = y0.min(q.y);
            y1 = y1.max(q.y);
        }
        let zoom = (2.0 * fit / (x1 - x0)).min(2.0 * fit / (y1 - y0));
        self.zoom = zoom;
        self.shift = (-zoom * (x0 + x1) / 2.0, -zoom * (y0 + y1) / 2.0);
    }

    /// The half extents of the orthographic view, mm (right, up); `None` in perspective.
    pub fn ortho_extent(&self) -> Option<(Real, Real)> {
        match self.projection {
            Projection::Orthographic { half_height } => Some((half_height * self.aspect, half_height)),
            Projection::Perspective { .. } => None,
        }
    }
}

/// A plane with a millimetre grid: every point of it is `origin + s·u + t·v`, s in `s_range`,
/// t in `t_range`, and the grid lines fall where the coordinates `p·u`, `(p − ground)·v` are
/// multiples of the spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPlane {
    pub origin: Point3,
    pub u: Vector3,
    pub v: Vector3,
    pub s_range: (Real, Real),
    pub t_range: (Real, Real),
    /// The grid coordinates (mm) of `origin`.
    pub origin_uv: (Real, Real),
    /// Minor and major spacing, mm.
    pub spacing: (Real, Real),
}

/// The grid behind or under the parts in this camera: the ground plane (top, iso) at the contact
/// height, or a backdrop behind the parts (front, side) with z counted from the ground.
pub fn grid_for(scene: &Scene, camera: &Camera) -> GridPlane {
    let b = scene.bounds();
    let b = if b.is_empty() { Aabb { min: Point3::origin(), max: Point3::new(1.0, 1.0, 1.0) } } else { b };
    let pad = b.diagonal() * 0.04;
    let gz = scene.ground_z;
    let snap = scene.grid.1;
    let down = |v: Real| (v / snap).floor() * snap;
    let upr = |v: Real| (v / snap).ceil() * snap;
    match camera.view {
        View::Front | View::Side => {
            let (w, h) = camera.ortho_extent().unwrap_or((b.diagonal(), b.diagonal()));
            let target = camera.eye + camera.forward * (camera.far - camera.near).max(0.0) * 0.5;
            let right = camera.right();
            // Behind the parts: beyond their far side along the view direction.
            let depth = b.corners().iter().map(|p| (p - camera.eye).dot(&camera.forward)).fold(Real::NEG_INFINITY, Real::max) + pad;
            let center = camera.eye
                + camera.forward * depth
                + right * (target - camera.eye).dot(&right)
                + camera.up * (target - camera.eye).dot(&camera.up);
            let (u, v) = (right, Vector3::z());
            let origin = center - u * (w * 1.01) - v * (h * 1.01);
            GridPlane {
                origin,
                u,
                v,
                s_range: (0.0, 2.02 * w),
                t_range: (0.0, 2.02 * h),
                origin_uv: (origin.coords.dot(&u), origin.z - scene.z_datum.0),
                spacing: scene.grid,
            }
        }
        View::Top | View::Iso => {
            let (x0, x1, y0, y1) = match (camera.view, camera.ortho_extent()) {
                (View::Top, Some((w, h))) => {
                    let c = camera.eye;
                    // Top: up is +x and right is −y.
                    (c.x - h * 1.01, c.x + h * 1.01, c.y - w * 1.01, c.y + w * 1.01)
                }
                _ => (down(b.min.x - pad), upr(b.max.x + pad), down(b.min.y - pad), upr(b.max.y + pad)),
            };
            let origin = Point3::new(x0, y0, gz);
            GridPlane {
                origin,
                u: Vector3::x(),
                v: Vector3::y(),
                s_range: (0.0, x1 - x0),
                t_range: (0.0, y1 - y0),
                origin_uv: (x0, y0),
                spacing: scene.grid,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Point3;

    fn fsae() -> (Design, Corner) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-front.yaml");
        crate::load(&path).unwrap()
    }

    #[test]
    fn bounds_contain_every_part() {
        let (design, corner) = fsae();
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
    fn every_camera_frames_every_part() {
        let (design, corner) = fsae();
        let pose = corner.pose_at_travel(0.0, 0.0).unwrap();
        let scene = Scene::ghosted(&design, &corner, &pose, SceneOptions::default()).unwrap();
        for view in View::ALL {
            for (w, h) in [(640, 480), (480, 640), (1600, 1200)] {
                let cam = Camera::for_scene(view, &scene, w, h);
                for c in scene.parts.iter().flat_map(|p| p.bounds().corners()) {
                    let q = cam.project(&c);
                    assert!(q.x.abs() <= 1.0 - MARGIN * 0.9 && q.y.abs() <= 1.0 - MARGIN * 0.9, "{view:?} {w}x{h}: {c} at {q}");
                    assert!((0.0..=1.0).contains(&q.z), "{view:?}: {c} depth {}", q.z);
                }
                // The grid lies within the depth range too.
                let g = grid_for(&scene, &cam);
                for (s, t) in [(g.s_range.0, g.t_range.0), (g.s_range.1, g.t_range.1)] {
                    let p = g.origin + g.u * s + g.v * t;
                    let q = cam.project(&p);
                    assert!(view == View::Iso || (0.0..=1.0).contains(&q.z), "{view:?} grid depth {}", q.z);
                }
            }
        }
    }

    #[test]
    fn ghosts_are_translucent_and_complete() {
        let (design, corner) = fsae();
        let pose = *corner.design_pose();
        let plain = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
        let ghosted = Scene::ghosted(&design, &corner, &pose, SceneOptions::default()).unwrap();
        let count = |s: &Scene, kind| s.parts.iter().filter(|p| p.kind == kind && p.translucent()).count();
        // Bump, droop and both locks: four more of each arm leg, all translucent.
        assert_eq!(count(&ghosted, PartKind::UpperArm) - count(&plain, PartKind::UpperArm), 8);
        assert!(ghosted.parts.len() > plain.parts.len());
        // The design pose itself stays opaque.
        assert!(plain.parts.iter().filter(|p| p.kind == PartKind::UpperArm).all(|p| !p.translucent()));
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-rear.yaml");
        let (rd, rc) = crate::load(&path).unwrap();
        let rear = Scene::ghosted(&rd, &rc, rc.design_pose(), SceneOptions::default()).unwrap();
        assert_eq!(count(&rear, PartKind::LowerArm), 4, "a rear corner ghosts bump and droop only");
    }

    #[test]
    fn views_face_the_expected_way() {
        let b = Aabb { min: Point3::new(-100.0, 0.0, 0.0), max: Point3::new(100.0, 600.0, 400.0) };
        let left = Point3::new(0.0, 600.0, 200.0);
        let fore = Point3::new(100.0, 300.0, 200.0);
        // Front: the left (+y) is on the image's right. Side: forward on the image's left. Top: forward up.
        assert!(Camera::frame(View::Front, &b, 640, 480).project(&left).x > 0.5);
        assert!(Camera::frame(View::Side, &b, 640, 480).project(&fore).x < -0.1);
        assert!(Camera::frame(View::Top, &b, 640, 480).project(&fore).y > 0.1);
        assert!(Camera::frame(View::Top, &b, 640, 480).project(&left).x < -0.1);
    }

    #[test]
    fn surface_scene_is_a_coloured_mesh_with_a_legend() {
        let (design, corner) = fsae();
        let (l0, l1) = corner.lambda_range(0.0).unwrap();
        let lambdas: Vec<Real> = (0..9).map(|i| crate::math::deg(l0 + (l1 - l0) * (0.2 + 0.6 * i as Real / 8.0))).collect();
        let racks = vec![-20.0, -10.0, 0.0, 10.0, 20.0];
        let s = Surface::compute(&corner, &lambdas, &racks).unwrap();
        let scene = Scene::surface(&design, &corner, &s, SurfaceMetric::Camber);
        let legend = scene.legend.clone().unwrap();
        assert!(legend.min < legend.max);
        assert!(scene.parts.iter().any(|p| matches!(&p.shape, Shape::Mesh { triangles, .. } if triangles.len() == 2 * 8 * 4)));
    }

    #[test]
    fn colormap_runs_dark_to_light() {
        let lum = |c: Rgba| 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
        assert!(lum(colormap(0.0)) < lum(colormap(0.5)) && lum(colormap(0.5)) < lum(colormap(1.0)));
        assert_eq!(colormap(f32::NAN), colormap(0.0));
    }
}
