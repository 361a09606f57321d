//! The vehicle frame and the geometric types every module shares.
//!
//! ISO 8855 body axes, fixed to the chassis: **x forward, y left, z up**. Lengths are millimetres;
//! angles are radians inside the library and degrees at its edges (design files, columns, flags).
//! Points and directions are different types: a [`Point3`] is a position, a [`Vector3`] a displacement
//! and a [`UnitVector3`] a direction.

mod samples;
pub mod trig;

pub use samples::{linspace, there_and_back};

pub use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion};

/// The scalar type of every length and angle.
pub type Real = f64;
/// A position in the vehicle frame, mm.
pub type Point3 = nalgebra::Point3<Real>;
/// A displacement in the vehicle frame, mm.
pub type Vector3 = nalgebra::Vector3<Real>;
/// A direction in the vehicle frame.
pub type UnitVector3 = Unit<Vector3>;

/// ẑ, the vertical.
pub fn up() -> Vector3 {
    Vector3::z()
}

/// Degrees to radians.
pub fn rad(deg: Real) -> Real {
    deg.to_radians()
}

/// Radians to degrees.
pub fn deg(rad: Real) -> Real {
    rad.to_degrees()
}

/// A point from a design file's `[x, y, z]` triple.
pub fn point(p: [Real; 3]) -> Point3 {
    Point3::new(p[0], p[1], p[2])
}

/// The mirror image in the plane y = 0 (the right corner of a left design).
pub fn mirror_y(p: Point3) -> Point3 {
    Point3::new(p.x, -p.y, p.z)
}

/// The mirror image of a direction in the plane y = 0.
pub fn mirror_y_vec(v: Vector3) -> Vector3 {
    Vector3::new(v.x, -v.y, v.z)
}
