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
//!
//! The anti-roll bar's lever and drop link (`super::arb`) are the same crank and link, on a joint of
//! the rocker, an arm or the knuckle.

use super::arb::{Bar, BarMetrics, BarPose};
use super::frames::ArmFrame;
use super::KnuckleMotion;
use crate::design::{Actuation, DrivenBy};
use crate::math::trig;
use crate::math::{deg, Point3, Real, UnitVector3, Vector3};

/// A pivot axis: a point on it and its direction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    pub(super) origin: Point3,
    pub(super) dir: UnitVector3,
}

impl Axis {
    /// The axis from `a` towards `b`.
    pub(super) fn through(a: Point3, b: Point3) -> Axis {
        Axis { origin: a, dir: UnitVector3::new_normalize(b - a) }
    }

    /// `p` turned about the axis by the angle with cosine `c` and sine `s` (Rodrigues).
    pub(super) fn turn(&self, p: Point3, c: Real, s: Real) -> Point3 {
        let u = self.dir.into_inner();
        let v = p - self.origin;
        self.origin + v * c + u.cross(&v) * s + u * (u.dot(&v) * (1.0 - c))
    }

    /// The velocity of `p` turning about the axis at unit rate.
    pub(super) fn tangent(&self, p: Point3) -> Vector3 {
        self.dir.cross(&(p - self.origin))
    }
}

/// A crank turning about a chassis axis, its joint B tied by a two-force link of constant length
/// to a point E that moves with the suspension: the rocker and its rod, the bar's lever and its
/// drop link (module docs).
#[derive(Debug, Clone, Copy)]
pub(super) struct Crank {
    pub(super) axis: Axis,
    /// Oc, the crank joint's projection on the axis.
    center: Point3,
    /// a = B₀ − Oc.
    radius: Vector3,
    /// The link's length.
    link_length: Real,
    /// The branch σ of the angle continuous with the design.
    branch: Real,
}

/// A crank at one pose.
#[derive(Debug, Clone, Copy)]
pub(super) struct CrankPose {
    /// The angle from design about the axis, rad.
    pub(super) angle: Real,
    /// Its cosine and sine.
    pub(super) cos: Real,
    pub(super) sin: Real,
    /// B, the crank's joint with the link.
    pub(super) joint: Point3,
}

impl Crank {
    /// The crank whose joint is at `joint` at design, turning about `axis`, linked to `other`
    /// (at design) by a link of their distance: the angle is 0 at design, on its branch.
    pub(super) fn new(axis: Axis, joint: Point3, other: Point3) -> Crank {
        let u = axis.dir.into_inner();
        let center = axis.origin + u * (joint - axis.origin).dot(&u);
        let radius = joint - center;
        let link_length = (joint - other).norm();
        let mut c = Crank { axis, center, radius, link_length, branch: 1.0 };
        let (a, b, cc) = c.coefficients(other);
        c.branch = trig::branch_of(a, b, cc, 0.0);
        c
    }

    /// A, B, C of `A cos θ + B sin θ + C = 0` for the link's other end at `e`.
    pub(super) fn coefficients(&self, e: Point3) -> (Real, Real, Real) {
        let q = self.center - e;
        let a = self.radius;
        let b = self.axis.dir.cross(&a);
        (2.0 * q.dot(&a), 2.0 * q.dot(&b), q.norm_squared() + a.norm_squared() - self.link_length * self.link_length)
    }

    /// The crank with the link's other end at `e`; `None` where the link cannot reach.
    pub(super) fn solve(&self, e: Point3) -> Option<CrankPose> {
        let (a, b, c) = self.coefficients(e);
        let t = trig::solve_half_angle(a, b, c, self.branch)?;
        let (cos, sin) = trig::cos_sin_of_half_angle(t);
        let u = self.axis.dir.into_inner();
        let joint = self.center + self.radius * cos + u.cross(&self.radius) * sin;
        Some(CrankPose { angle: 2.0 * t.atan(), cos, sin, joint })
    }

    /// dθ per unit input, exact (the implicit-function derivative of the module docs): the crank's
    /// joint at `joint`, the link's other end at `e` moving at `v_e`.
    pub(super) fn rate(&self, joint: Point3, e: Point3, v_e: Vector3) -> Real {
        let w = joint - e;
        w.dot(&v_e) / w.dot(&self.axis.tangent(joint))
    }
}

/// The rocker's fixed geometry.
#[derive(Debug, Clone, Copy)]
struct RockerGeometry {
    crank: Crank,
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
    /// The anti-roll bar's drop link and lever, when the section has a bar.
    bar: Option<Bar>,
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
    /// The anti-roll bar's drop link and lever, when the design has a bar.
    pub bar: Option<BarPose>,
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
    /// The same at the bar's drop-link joint (a knuckle-driven bar).
    pub knuckle_bar_joint: Vector3,
}

impl PartRates {
    /// The driving parts' rates at the actuation pose `at`, from the corner's travel rates.
    pub(super) fn of(travel: &super::velocity::Rates, at: &ActuationPose) -> PartRates {
        PartRates {
            lambda: travel.lambda,
            tau: travel.tau,
            knuckle_joint: travel.point(at.part_joint),
            knuckle_bar_joint: at.bar.map_or(Vector3::zeros(), |b| travel.point(b.link_outer)),
        }
    }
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
    /// The anti-roll bar's lever angle and rate, when the design has a bar.
    pub bar: Option<BarMetrics>,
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
        let rocker = spec.rocker().map(|r| RockerGeometry {
            crank: Crank::new(Axis::through(r.axis[0], r.axis[1]), r.rocker_rod, r.rod_outer),
            damper0: r.rocker_damper,
        });
        let bar = spec.anti_roll_bar.as_ref().map(|b| {
            let rocker_axis = spec.rocker().map(|r| Axis::through(r.axis[0], r.axis[1]));
            Bar::new(b, rocker_axis, (arm_axis(lower), lambda0), (arm_axis(upper), tau0))
        });
        Linkage { spec: *spec, arm, rocker, damper_length0: spec.design_damper_length(), bar }
    }

    /// The anti-roll bar on this corner, when the design has one.
    pub fn bar(&self) -> Option<&Bar> {
        self.bar.as_ref()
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

    /// The actuation at a pose of the corner; `None` where the rod cannot reach the rocker or the
    /// drop link the bar's lever.
    pub fn solve(&self, lambda: Real, tau: Real, knuckle: &KnuckleMotion) -> Option<ActuationPose> {
        let e = self.part_point(lambda, tau, knuckle);
        let (pose, rocker) = match &self.rocker {
            None => (ActuationPose { rocker: None, part_joint: e, rocker_rod: None, damper_end: e, bar: None }, None),
            Some(r) => {
                let c = r.crank.solve(e)?;
                let pose = ActuationPose {
                    rocker: Some(c.angle),
                    part_joint: e,
                    rocker_rod: Some(c.joint),
                    damper_end: r.crank.axis.turn(r.damper0, c.cos, c.sin),
                    bar: None,
                };
                (pose, Some((c.cos, c.sin)))
            }
        };
        let bar = match &self.bar {
            Some(b) => Some(b.solve(lambda, tau, knuckle, rocker)?),
            None => None,
        };
        Some(ActuationPose { bar, ..pose })
    }

    /// A, B, C of the rocker equation at a pose (the margin of reach is `trig::margin` of them).
    pub fn rocker_coefficients(&self, pose: &ActuationPose) -> Option<(Real, Real, Real)> {
        self.rocker.as_ref().map(|r| r.crank.coefficients(pose.part_joint))
    }

    /// The docs/actuation.md quantities at a pose, with the driving parts' rates per mm of travel.
    pub fn metrics(&self, pose: &ActuationPose, rates: &PartRates) -> ActuationMetrics {
        let e = pose.part_joint;
        let v_part = match (self.spec.driven_by, &self.arm) {
            (DrivenBy::LowerArm, Some((axis, _))) => axis.tangent(e) * rates.lambda,
            (DrivenBy::UpperArm, Some((axis, _))) => axis.tangent(e) * rates.tau,
            _ => rates.knuckle_joint,
        };
        // θ', the implicit-function derivative of θ (see the module docs).
        let theta_rate = match (&self.rocker, pose.rocker_rod) {
            (Some(r), Some(rod)) => Some(r.crank.rate(rod, e, v_part)),
            _ => None,
        };
        let v_damper = match (&self.rocker, theta_rate) {
            (Some(r), Some(rate)) => r.crank.axis.tangent(pose.damper_end) * rate,
            _ => v_part,
        };
        let bar = self.bar.as_ref().zip(pose.bar).map(|(b, at)| b.metrics(&at, rates, theta_rate));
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
            bar,
        }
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
