//! The spring and damper (docs/actuation.md) on the closed-form corner.
//!
//! The joint on the driving part E follows its part: the lower arm turns about its pivot axis by
//! λ − λ₀, the upper arm by τ − τ₀, the knuckle by its rigid motion. A direct-acting damper runs
//! from E to its chassis eye. With a rocker, the rod's joint on the rocker runs on the circle
//! `B(θ) = Oc + a cos θ + (u × a) sin θ` about the rocker axis u (Oc: B's projection on the axis,
//! a = B₀ − Oc), and the rod's length Lr is constant:
//!
//! `|B(θ) − E|² − Lr² = A cos θ + B sin θ + C = 0`, with q = Oc − E,
//! `A = 2 q·a`, `B = 2 q·(u × a)`, `C = |q|² + |a|² − Lr²`,
//!
//! solved like τ and ρ by the half-angle substitution on the root continuous with θ = 0 at design.
//! No root (the rod square to the rocker's arc and beyond) is outside the reachable range.
//!
//! The derivative is exact in θ: differentiating F = |B(θ) − E|² − Lr² = 0,
//! `θ' = (B − E)·E' / ((B − E)·(u × (B − Oc)))`, and the damper eye D on the rocker moves at
//! `u × (D − O)·θ'`. E' per mm of travel is the part's own rate (λ' about the lower axis, τ' about
//! the upper, or the knuckle point's velocity), with λ' = 1/(dW_z/dλ) from the corner.

use super::frames::ArmFrame;
use super::KnuckleMotion;
use crate::design::{Actuation, DrivenBy};
use crate::math::trig;
use crate::math::{deg, Point3, Real, UnitVector3, Vector3};

/// A pivot axis: a point on it and its direction.
#[derive(Debug, Clone, Copy)]
struct Axis {
    origin: Point3,
    dir: UnitVector3,
}

impl Axis {
    /// `p` turned about the axis by the angle with cosine `c` and sine `s` (Rodrigues).
    fn turn(&self, p: Point3, c: Real, s: Real) -> Point3 {
        let u = self.dir.into_inner();
        let v = p - self.origin;
        self.origin + v * c + u.cross(&v) * s + u * (u.dot(&v) * (1.0 - c))
    }

    /// The velocity of `p` turning about the axis at unit rate.
    fn tangent(&self, p: Point3) -> Vector3 {
        self.dir.cross(&(p - self.origin))
    }
}

/// The rocker's fixed geometry.
#[derive(Debug, Clone, Copy)]
struct RockerGeometry {
    axis: Axis,
    /// Oc, the rod joint's projection on the axis.
    rod_center: Point3,
    /// a = B₀ − Oc.
    rod_radius: Vector3,
    /// Lr, the rod's length.
    rod_length: Real,
    /// The branch σ of θ continuous with the design.
    branch: Real,
    /// The damper's joint on the rocker at design.
    damper0: Point3,
}

/// The actuation, set up on a corner: what [`Corner`](super::Corner) poses with every pose.
#[derive(Debug, Clone)]
pub struct Linkage {
    /// The design's section.
    pub spec: Actuation,
    /// The driving arm's pivot axis and its design angle (λ₀ or τ₀); `None` for the knuckle.
    arm: Option<(Axis, Real)>,
    rocker: Option<RockerGeometry>,
    /// Eye-to-eye at design.
    damper_length0: Real,
}

/// Where the actuation is at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuationPose {
    /// θ, the rocker's rotation from design about its axis, rad (`None`: direct).
    pub rocker: Option<Real>,
    /// E, the joint on the driving part (the rod's, or the direct damper's).
    pub part_joint: Point3,
    /// The rod's joint on the rocker.
    pub rocker_rod: Option<Point3>,
    /// The damper's moving eye (on the rocker, or E for a direct damper).
    pub damper_end: Point3,
}

/// Rates of the driving parts per mm of wheel travel (rack held).
#[derive(Debug, Clone, Copy, Default)]
pub struct PartRates {
    /// dλ/dtravel, rad/mm.
    pub lambda: Real,
    /// dτ/dtravel, rad/mm.
    pub tau: Real,
    /// The velocity per mm of travel of the knuckle point at the part joint (knuckle-driven).
    pub knuckle_joint: Vector3,
}

/// The docs/actuation.md quantities at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuationMetrics {
    pub pose: ActuationPose,
    pub rocker_deg: Option<Real>,
    pub damper_length_mm: Real,
    pub damper_compression_mm: Real,
    /// d compression / d travel.
    pub motion_ratio: Real,
    pub wheel_rate_n_per_mm: Option<Real>,
    pub ride_rate_n_per_mm: Option<Real>,
    pub ride_frequency_hz: Option<Real>,
}

impl Linkage {
    /// Sets up the actuation on the arm frames of a corner whose design angles are λ₀ and τ₀.
    pub fn new(spec: &Actuation, lower: &ArmFrame, upper: &ArmFrame, lambda0: Real, tau0: Real) -> Linkage {
        let arm_axis = |f: &ArmFrame| Axis { origin: f.origin, dir: UnitVector3::new_normalize(f.axes.column(0).into_owned()) };
        let arm = match spec.driven_by {
            DrivenBy::LowerArm => Some((arm_axis(lower), lambda0)),
            DrivenBy::UpperArm => Some((arm_axis(upper), tau0)),
            DrivenBy::Knuckle => None,
        };
        let rocker = spec.rocker().map(|r| {
            let axis = Axis { origin: r.axis[0], dir: UnitVector3::new_normalize(r.axis[1] - r.axis[0]) };
            let u = axis.dir.into_inner();
            let rod_center = axis.origin + u * (r.rocker_rod - axis.origin).dot(&u);
            let rod_radius = r.rocker_rod - rod_center;
            let rod_length = (r.rocker_rod - r.rod_outer).norm();
            let mut g = RockerGeometry { axis, rod_center, rod_radius, rod_length, branch: 1.0, damper0: r.rocker_damper };
            let (a, b, c) = g.coefficients(r.rod_outer);
            g.branch = trig::branch_of(a, b, c, 0.0);
            g
        });
        Linkage { spec: *spec, arm, rocker, damper_length0: spec.design_damper_length() }
    }

    /// The joint on the driving part at design.
    pub fn part_joint0(&self) -> Point3 {
        self.spec.part_joint()
    }

    /// Eye-to-eye damper length at design, mm.
    pub fn design_damper_length(&self) -> Real {
        self.damper_length0
    }

    /// Where the part joint is with the lower arm at λ, the upper at τ and the knuckle moved by
    /// `knuckle`.
    fn part_point(&self, lambda: Real, tau: Real, knuckle: &KnuckleMotion) -> Point3 {
        let p0 = self.part_joint0();
        match (self.spec.driven_by, &self.arm) {
            (DrivenBy::LowerArm, Some((axis, a0))) => {
                let (s, c) = (lambda - a0).sin_cos();
                axis.turn(p0, c, s)
            }
            (DrivenBy::UpperArm, Some((axis, a0))) => {
                let (s, c) = (tau - a0).sin_cos();
                axis.turn(p0, c, s)
            }
            _ => knuckle * p0,
        }
    }

    /// The actuation at a pose of the corner; `None` where the rod cannot reach the rocker.
    pub fn solve(&self, lambda: Real, tau: Real, knuckle: &KnuckleMotion) -> Option<ActuationPose> {
        let e = self.part_point(lambda, tau, knuckle);
        let Some(r) = &self.rocker else {
            return Some(ActuationPose { rocker: None, part_joint: e, rocker_rod: None, damper_end: e });
        };
        let (a, b, c) = r.coefficients(e);
        let t = trig::solve_half_angle(a, b, c, r.branch)?;
        let (cos, sin) = trig::cos_sin_of_half_angle(t);
        let u = r.axis.dir.into_inner();
        let rod = r.rod_center + r.rod_radius * cos + u.cross(&r.rod_radius) * sin;
        Some(ActuationPose {
            rocker: Some(2.0 * t.atan()),
            part_joint: e,
            rocker_rod: Some(rod),
            damper_end: r.axis.turn(r.damper0, cos, sin),
        })
    }

    /// A, B, C of the rocker equation at a pose (the margin of reach is `trig::margin` of them).
    pub fn rocker_coefficients(&self, pose: &ActuationPose) -> Option<(Real, Real, Real)> {
        self.rocker.as_ref().map(|r| r.coefficients(pose.part_joint))
    }

    /// The docs/actuation.md quantities at a pose, with the driving parts' rates per mm of travel.
    pub fn metrics(&self, pose: &ActuationPose, rates: &PartRates) -> ActuationMetrics {
        let e = pose.part_joint;
        let v_part = match (self.spec.driven_by, &self.arm) {
            (DrivenBy::LowerArm, Some((axis, _))) => axis.tangent(e) * rates.lambda,
            (DrivenBy::UpperArm, Some((axis, _))) => axis.tangent(e) * rates.tau,
            _ => rates.knuckle_joint,
        };
        let v_damper = match (&self.rocker, pose.rocker_rod) {
            (Some(r), Some(rod)) => {
                // The implicit-function derivative of θ (see the module docs).
                let w = rod - e;
                let theta_rate = w.dot(&v_part) / w.dot(&r.axis.tangent(rod));
                r.axis.tangent(pose.damper_end) * theta_rate
            }
            _ => v_part,
        };
        let along = pose.damper_end - self.spec.damper_chassis;
        let length = along.norm();
        let motion_ratio = -(along / length).dot(&v_damper);
        let wheel_rate = self.spec.spring_rate_n_per_mm.map(|k| k * motion_ratio * motion_ratio);
        let ride_rate = wheel_rate.map(|w| match self.spec.tyre_rate_n_per_mm {
            Some(t) => w * t / (w + t),
            None => w,
        });
        let ride_frequency = match (ride_rate, self.spec.sprung_mass_kg) {
            (Some(r), Some(m)) => Some((1000.0 * r / m).sqrt() / std::f64::consts::TAU),
            _ => None,
        };
        ActuationMetrics {
            pose: *pose,
            rocker_deg: pose.rocker.map(deg),
            damper_length_mm: length,
            damper_compression_mm: self.damper_length0 - length,
            motion_ratio,
            wheel_rate_n_per_mm: wheel_rate,
            ride_rate_n_per_mm: ride_rate,
            ride_frequency_hz: ride_frequency,
        }
    }
}

impl RockerGeometry {
    /// A, B, C of `A cos θ + B sin θ + C = 0` for the rod's part joint at `e`.
    fn coefficients(&self, e: Point3) -> (Real, Real, Real) {
        let q = self.rod_center - e;
        let a = self.rod_radius;
        let b = self.axis.dir.cross(&a);
        (2.0 * q.dot(&a), 2.0 * q.dot(&b), q.norm_squared() + a.norm_squared() - self.rod_length * self.rod_length)
    }
}

impl super::Corner {
    /// What this corner has beyond its axle (for which columns apply).
    pub fn features(&self) -> crate::columns::Features {
        crate::columns::Features {
            packaging: self.packaging.is_some(),
            ..crate::columns::Features::new(self.vehicle.as_ref(), self.actuation().map(|l| &l.spec))
        }
    }
}
