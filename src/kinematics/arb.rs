//! The anti-roll bar (docs/actuation.md) on the closed-form corner.
//!
//! The drop link runs from its joint E on the driving part (the rocker, turned by θ about its axis;
//! the lower arm, by λ − λ₀; the upper arm, by τ − τ₀; or the knuckle, by its rigid motion) to the
//! joint L on the bar's lever. The lever turns about the bar's axis u (`lever_axis[0] → [1]`), so L
//! runs on the circle `L(β) = Oc + a cos β + (u × a) sin β` (Oc: L₀'s projection on the axis,
//! a = L₀ − Oc), and the link's length Ld is constant:
//!
//! `|L(β) − E|² − Ld² = A cos β + B sin β + C = 0`, with q = Oc − E,
//! `A = 2 q·a`, `B = 2 q·(u × a)`, `C = |q|² + |a|² − Ld²`,
//!
//! the rocker's equation, solved by the same half-angle substitution on the root continuous with
//! β = 0 at design. No root (the link in line with the lever's arm and beyond) is outside the
//! reachable range.
//!
//! The rate is exact: differentiating `|L(β) − E|² = Ld²` along the motion,
//! `β' = (L − E)·E' / ((L − E)·(u × (L − Oc)))`, with E' the driving part's velocity at E per mm of
//! travel: `u_r × (E − O_r)·θ'` on the rocker (θ' its own exact rate), `x̂_D × (E − O_D)·λ'` on the
//! lower arm, `x̂_U × (E − O_U)·τ'` on the upper, the knuckle point's velocity on the knuckle.
//!
//! The right-hand bar end is the mirror image: its lever angle, measured in its own mirrored sense,
//! is the left corner's β at the right wheel's (unmirrored) pose, and the bar's twist is
//! ψ = β_left − β_right ([`crate::kinematics::RollPoint::arb_twist`]): zero in heave.

use super::actuation::{Axis, Crank, PartRates};
use super::KnuckleMotion;
use crate::design::{AntiRollBar, BarDrivenBy};
use crate::math::{Point3, Real, Vector3};

/// What moves the drop link's joint on the driving part.
#[derive(Debug, Clone, Copy)]
enum Driver {
    /// The rocker's axis (the rocker's angle comes with the pose).
    Rocker(Axis),
    /// The lower arm's pivot axis and λ₀.
    LowerArm(Axis, Real),
    /// The upper arm's pivot axis and τ₀.
    UpperArm(Axis, Real),
    Knuckle,
}

/// The bar set up on a corner.
#[derive(Debug, Clone, Copy)]
pub struct Bar {
    /// The design's `anti_roll_bar`.
    pub spec: AntiRollBar,
    driver: Driver,
    /// The lever about the bar's axis, tied to the driving part by the drop link.
    lever: Crank,
}

/// The bar at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarPose {
    /// β, the lever's rotation from design, right hand about `lever_axis[0] → [1]`, rad.
    pub lever: Real,
    /// E, the drop link's joint on the driving part.
    pub link_outer: Point3,
    /// L, the drop link's joint on the lever.
    pub lever_end: Point3,
}

/// The bar's quantities at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarMetrics {
    /// β, rad (`arb_lever_deg` in degrees).
    pub lever: Real,
    /// dβ/d travel, rack held, rad/mm (`arb_lever_rate_deg_per_mm` in degrees).
    pub lever_rate: Real,
}

impl Bar {
    /// The bar of `spec` on a corner whose rocker turns about `rocker_axis` (when it has one), whose
    /// lower arm is at λ₀ about `lower.0` and upper arm at τ₀ about `upper.0` at design.
    pub(super) fn new(spec: &AntiRollBar, rocker_axis: Option<Axis>, lower: (Axis, Real), upper: (Axis, Real)) -> Bar {
        let driver = match spec.driven_by {
            // Validation admits `rocker` only where the actuation has one.
            BarDrivenBy::Rocker => Driver::Rocker(rocker_axis.expect("a rocker-driven bar on an actuation with a rocker")),
            BarDrivenBy::LowerArm => Driver::LowerArm(lower.0, lower.1),
            BarDrivenBy::UpperArm => Driver::UpperArm(upper.0, upper.1),
            BarDrivenBy::Knuckle => Driver::Knuckle,
        };
        let lever = Crank::new(Axis::through(spec.lever_axis[0], spec.lever_axis[1]), spec.lever_end, spec.link_outer);
        Bar { spec: *spec, driver, lever }
    }

    /// The bar's torsional rate, one lever against the other, N·m/rad.
    pub fn rate_nm_per_rad(&self) -> Real {
        self.spec.rate_nm_per_rad()
    }

    /// The drop link's length, mm (constant).
    pub fn link_length(&self) -> Real {
        self.spec.link_length()
    }

    /// Where the bar's axis meets the lever's plane: the lever's root on the bar.
    pub fn lever_root(&self) -> Point3 {
        let u = self.lever.axis.dir.into_inner();
        let o = self.lever.axis.origin;
        o + u * (self.spec.lever_end - o).dot(&u)
    }

    /// The bar at a pose: the lower arm at λ, the upper at τ, the knuckle moved by `knuckle`, the
    /// rocker (when there is one) turned by the angle of cosine and sine `rocker`; `None` where the
    /// drop link cannot reach the lever.
    pub(super) fn solve(&self, lambda: Real, tau: Real, knuckle: &KnuckleMotion, rocker: Option<(Real, Real)>) -> Option<BarPose> {
        let p0 = self.spec.link_outer;
        let e = match self.driver {
            Driver::Rocker(axis) => {
                let (c, s) = rocker?;
                axis.turn(p0, c, s)
            }
            Driver::LowerArm(axis, a0) => {
                let (s, c) = (lambda - a0).sin_cos();
                axis.turn(p0, c, s)
            }
            Driver::UpperArm(axis, a0) => {
                let (s, c) = (tau - a0).sin_cos();
                axis.turn(p0, c, s)
            }
            Driver::Knuckle => knuckle * p0,
        };
        let l = self.lever.solve(e)?;
        Some(BarPose { lever: l.angle, link_outer: e, lever_end: l.joint })
    }

    /// β and β' at a pose, from the driving parts' rates per mm of travel; `rocker_rate`: θ' of
    /// the rocker (a rocker-driven bar).
    pub(super) fn metrics(&self, at: &BarPose, rates: &PartRates, rocker_rate: Option<Real>) -> BarMetrics {
        let e = at.link_outer;
        let v_link: Vector3 = match self.driver {
            Driver::Rocker(axis) => axis.tangent(e) * rocker_rate.unwrap_or(0.0),
            Driver::LowerArm(axis, _) => axis.tangent(e) * rates.lambda,
            Driver::UpperArm(axis, _) => axis.tangent(e) * rates.tau,
            Driver::Knuckle => rates.knuckle_bar_joint,
        };
        BarMetrics { lever: at.lever, lever_rate: self.lever.rate(at.lever_end, e, v_link) }
    }
}

impl super::Corner {
    /// The anti-roll bar of this corner, when the design has one.
    pub fn bar(&self) -> Option<&Bar> {
        self.actuation().and_then(|l| l.bar())
    }

    /// The bar's lever at a pose of this corner: β (rad) and dβ/d travel (rad/mm, rack held, exact:
    /// the same as the `arb_lever_*` columns); `None` without a bar. Where the travel does not
    /// drive the linkage (no rates at the pose) the rate is 0, as the other rate columns are.
    pub fn bar_lever(&self, pose: &super::Pose) -> Option<BarMetrics> {
        let linkage = self.actuation()?;
        let at = pose.actuation?;
        linkage.bar()?;
        let rates = self.rates(pose).map_or_else(PartRates::default, |r| PartRates::of(&r.travel, &at));
        linkage.metrics(&at, &rates).bar
    }
}
