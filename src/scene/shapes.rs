//! What a part is: its kind, its shape in vehicle coordinates and the box that contains it.

use super::Rgba;
use crate::math::{Point3, Real, UnitVector3, Vector3};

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
    /// The pushrod or pullrod (docs/actuation.md).
    Rod,
    Rocker,
    Damper,
    Spring,
    /// What carries the rod's or damper's joint on its part.
    Bracket,
    /// The anti-roll bar and its lever (docs/actuation.md).
    AntiRollBar,
    /// The anti-roll bar's drop link.
    DropLink,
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
