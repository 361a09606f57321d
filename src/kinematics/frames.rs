//! The seed's local frames: ΣTU/ΣTD about each arm's pivot axis, ΣTK about the kingpin, ΣTC on
//! the knuckle. Each is a rotation whose columns are its x, y, z axes in the vehicle frame, plus an
//! origin.

use crate::math::{up, Matrix3, Point3, Real, Vector3};

/// ΣTU or ΣTD: an arm turning about its chassis pivot axis.
///
/// x lies along the pivot axis, y is horizontal ⟂ x pointing outboard (+y), z ⟂ both pointing up
/// (the frame is kept right-handed by choosing x's sense). Origin O (the seed's OU/OD) is the ball
/// joint's projection on the axis, so the ball joint runs on the circle
/// `O + L (cos θ y + sin θ z)` (docs/method.md eq. 3.1, 3.2), θ positive with the arm up.
#[derive(Debug, Clone, Copy)]
pub struct ArmFrame {
    /// O, the arm's inner pivot on the axis.
    pub origin: Point3,
    /// Columns x, y, z (TU or TD).
    pub axes: Matrix3<Real>,
    /// L, the distance of the ball joint from the axis (Lu or Ld).
    pub length: Real,
}

impl ArmFrame {
    /// The frame of the arm with chassis pivots `front`, `rear` and ball joint `ball` (at design).
    pub fn new(front: Point3, rear: Point3, ball: Point3) -> ArmFrame {
        let e = (front - rear).normalize();
        let mut y = up().cross(&e).normalize();
        if y.y < 0.0 {
            y = -y;
        }
        let mut z = e.cross(&y);
        if z.z < 0.0 {
            z = -z;
        }
        let x = y.cross(&z);
        let origin = rear + e * (ball - rear).dot(&e);
        ArmFrame { origin, axes: Matrix3::from_columns(&[x, y, z]), length: (ball - origin).norm() }
    }

    /// The arm angle of a point (λ or τ): atan2(v·z, v·y), v = p − O.
    pub fn angle_of(&self, p: Point3) -> Real {
        let v = p - self.origin;
        v.dot(&self.axes.column(2)).atan2(v.dot(&self.axes.column(1)))
    }

    /// The ball joint at arm angle `theta` (docs/method.md eq. 3.8, 3.9).
    pub fn ball_at(&self, theta: Real) -> Point3 {
        let (s, c) = theta.sin_cos();
        self.origin + self.axes * Vector3::new(0.0, self.length * c, self.length * s)
    }
}

/// ΣTK: z along the kingpin k, y = unit(k × x̂) (no x component), x = y × z.
pub fn kingpin_axes(k: &Vector3) -> Matrix3<Real> {
    let y = k.cross(&Vector3::x()).normalize();
    let x = y.cross(k);
    Matrix3::from_columns(&[x, y, *k])
}

/// ΣTC: z along the kingpin k, x along the steering radius `r_dir` (WCT − KO, ⟂ k), y = z × x.
pub fn knuckle_axes(k: &Vector3, r_dir: &Vector3) -> Matrix3<Real> {
    Matrix3::from_columns(&[*r_dir, k.cross(r_dir), *k])
}
