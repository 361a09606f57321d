//! The seed's closed form (chapter 3): the SLA corner as a spatial four-bar.
//!
//! Stage 1 ([`Corner::arms`]): the lower arm angle λ fixes KD (docs/method.md eq. 3.2); the upper ball KU must sit
//! at the knuckle length d from it, which in ΣTU is `A cos τ + B sin τ + C = 0` (docs/method.md eq. 3.5, 3.6),
//! solved for τ(λ) by the half-angle substitution. KU, KD give the kingpin (docs/method.md eq. 3.10).
//! Stage 2 ([`ArmPose::knuckle`]): in ΣTK the tie-rod joint WCT runs on a circle of radius r about
//! the kingpin; the tie rod of length Lt from RAT (moved by the rack, docs/method.md eq. 3.12) gives
//! `AA cos ρ + BB sin ρ + CC = 0` (docs/method.md eq. 3.15, 3.17), solved the same way for ρ(λ, rack).
//! ΣTC then carries the wheel centre W and spin axis (docs/method.md eq. 3.19, 3.20).

use super::actuation::{ActuationPose, Linkage};
use super::frames::{kingpin_axes, knuckle_axes, ArmFrame};
use crate::design::{Axle, Design, DesignError, Vehicle};
use crate::format::{bounds_apart, shortest};
use crate::math::trig;
use crate::math::{Matrix3, Point3, Real, Rotation3, UnitVector3, Vector3};
use nalgebra::{IsometryMatrix3, Translation3};

/// The rigid motion of the knuckle from its design position to a pose.
pub type KnuckleMotion = IsometryMatrix3<Real>;

/// The seed's closed form of one corner: its frames, lengths and branches, fixed at design. Every
/// method answers `None` where the linkage has no pose; [`Corner`] adds the design pose, the reach
/// and errors that say why.
#[derive(Debug, Clone)]
pub struct ClosedForm {
    pub axle: Axle,
    /// ΣTU.
    upper: ArmFrame,
    /// ΣTD.
    lower: ArmFrame,
    /// d, the knuckle length |KU − KD|.
    kingpin_length: Real,
    /// The branch of τ(λ) continuous with the design.
    tau_branch: Real,
    /// KO = KD + s·k: where the tie-rod joint projects on the kingpin.
    ko_offset: Real,
    /// r, the distance of WCT from the kingpin.
    pub(super) steer_radius: Real,
    /// RAT at rack 0.
    tie_rod_inner: Point3,
    /// Lt, the tie-rod length.
    pub(super) tie_rod_length: Real,
    /// The branch of ρ(λ, rack) continuous with the design.
    rho_branch: Real,
    /// KO and ΣTC at design: the knuckle's reference placement.
    ko0: Point3,
    tc0: Matrix3<Real>,
    /// W and the spin axis at design.
    wheel_center0: Point3,
    spin_axis0: UnitVector3,
    /// W − KO and the spin axis in ΣTC (the seed's W_TC), constant on the knuckle.
    w_tc: Vector3,
    a_tc: Vector3,
    /// The loaded radius.
    pub radius: Real,
    /// The spring and damper (docs/actuation.md), when the design has them.
    actuation: Option<Linkage>,
}

/// A solved corner, ready to be posed: the closed form ([`ClosedForm`], whose methods it has) and
/// the design pose it was built from.
#[derive(Debug, Clone)]
pub struct Corner {
    form: ClosedForm,
    /// Whole-vehicle figures, when the design gives them.
    pub vehicle: Option<Vehicle>,
    /// The wheel solid's and the parts' sizes (docs/packaging.md), when the design gives them.
    pub packaging: Option<crate::kinematics::packaging::Solids>,
    /// The pose at design (λ₀, rack 0).
    pub(super) design_pose: Pose,
    /// [`super::RackSlice`] bounds already found, by rack (they cost a search each).
    pub(super) slices: super::reach::SliceCache,
}

impl std::ops::Deref for Corner {
    type Target = ClosedForm;
    fn deref(&self) -> &ClosedForm {
        &self.form
    }
}

/// The seed's first stage at one λ: both ball joints and the kingpin.
#[derive(Debug, Clone, Copy)]
pub struct ArmPose {
    /// λ, the lower arm angle, rad.
    pub lambda: Real,
    /// τ(λ), the upper arm angle, rad.
    pub tau: Real,
    /// KD.
    pub lower_ball: Point3,
    /// KU.
    pub upper_ball: Point3,
    /// k = unit(KU − KD).
    pub kingpin: UnitVector3,
    /// ΣTK.
    tk: Matrix3<Real>,
    /// KO, the origin of ΣTK.
    ko: Point3,
}

impl ArmPose {
    /// ΣTK and its origin KO.
    pub(crate) fn kingpin_frame(&self) -> (&Matrix3<Real>, Point3) {
        (&self.tk, self.ko)
    }
}

/// The constants of [`Corner::wheel`]: RAT at rack 0, r, Lt, ρ's branch, W_TC and a_TC.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SteeringConstants {
    pub tie_rod_inner: Point3,
    pub steer_radius: Real,
    pub tie_rod_length: Real,
    pub rho_branch: Real,
    pub w_tc: Vector3,
    pub a_tc: Vector3,
}

/// A complete pose of the corner at (λ, rack).
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    /// λ, rad.
    pub lambda: Real,
    /// τ, rad.
    pub tau: Real,
    /// ρ, rad.
    pub rho: Real,
    /// Rack displacement along +y, mm (0 for rear).
    pub rack: Real,
    /// KD.
    pub lower_ball: Point3,
    /// KU.
    pub upper_ball: Point3,
    /// RAT, moved by the rack.
    pub tie_rod_inner: Point3,
    /// WCT.
    pub tie_rod_outer: Point3,
    /// k = unit(KU − KD).
    pub kingpin: UnitVector3,
    /// W.
    pub wheel_center: Point3,
    /// a, the spin axis, outboard.
    pub spin_axis: UnitVector3,
    /// Design → pose, for any point fixed to the knuckle (and the wheel).
    pub knuckle: KnuckleMotion,
    /// The rod, rocker and damper, when the design has an actuation.
    pub actuation: Option<ActuationPose>,
}

impl Pose {
    /// Where a point fixed to the knuckle, given at its design position, is in this pose.
    pub fn knuckle_point(&self, design_point: Point3) -> Point3 {
        self.knuckle * design_point
    }
}

/// The wheel alone at (λ, rack): what the seed's surface needs.
#[derive(Debug, Clone, Copy)]
pub struct WheelPose {
    /// ρ, rad.
    pub rho: Real,
    /// W.
    pub wheel_center: Point3,
    /// a, the spin axis.
    pub spin_axis: UnitVector3,
}

/// A pose the linkage cannot take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PoseError {
    #[error("travel {} mm at rack {} mm is outside the reachable range {} mm", shortest(*.travel), shortest(*.rack), bounds_apart(*.travel, *.min, *.max, 3, ""))]
    Travel { travel: Real, rack: Real, min: Real, max: Real },
    #[error("λ = {}° at rack {} mm is outside the reachable range {}", shortest(*.lambda_deg), shortest(*.rack), bounds_apart(*.lambda_deg, *.min_deg, *.max_deg, 4, "°"))]
    Lambda { lambda_deg: Real, rack: Real, min_deg: Real, max_deg: Real },
    #[error("rack {} mm is outside the reachable range {} mm at travel {} mm", shortest(*.rack), bounds_apart(*.rack, *.min, *.max, 3, ""), shortest(*.travel))]
    Rack { rack: Real, travel: Real, min: Real, max: Real },
    #[error("a rear corner has no rack: rack must be 0 (got {} mm)", shortest(*.rack))]
    RackOnRear { rack: Real },
    #[error("{what} is not a finite number")]
    NotFinite { what: &'static str },
    #[error("the pose could not be solved to full precision (the root search stopped between {} and {})", shortest(*.lo), shortest(*.hi))]
    NotConverged { lo: Real, hi: Real },
}

impl From<super::roots::NotConverged> for PoseError {
    fn from(e: super::roots::NotConverged) -> PoseError {
        PoseError::NotConverged { lo: e.lo, hi: e.hi }
    }
}

/// How far either side of the design λ we look for the edge of the reachable range: beyond ±90° an
/// arm would have swung through its pivot's vertical.
pub const LAMBDA_SEARCH: Real = std::f64::consts::FRAC_PI_2;

impl ClosedForm {
    /// The spring and damper, when the design has them.
    pub fn actuation(&self) -> Option<&Linkage> {
        self.actuation.as_ref()
    }

    /// ΣTU and ΣTD (upper, lower).
    pub fn arm_frames(&self) -> (&ArmFrame, &ArmFrame) {
        (&self.upper, &self.lower)
    }

    /// W and the spin axis at design.
    pub fn design_wheel(&self) -> (Point3, UnitVector3) {
        (self.wheel_center0, self.spin_axis0)
    }

    /// A, B, C of docs/method.md eq. 3.6 for the lower ball at `kd`: |KU(τ) − KD|² = d² in ΣTU.
    fn tau_coefficients(&self, kd: Point3) -> (Real, Real, Real) {
        let p = self.upper.axes.transpose() * (kd - self.upper.origin);
        let lu = self.upper.length;
        let d = self.kingpin_length;
        (-2.0 * lu * p.y, -2.0 * lu * p.z, lu * lu + p.norm_squared() - d * d)
    }

    /// AA, BB, CC of docs/method.md eq. 3.17: |WCT(ρ) − RAT|² = Lt² in ΣTK.
    fn rho_coefficients(&self, arms: &ArmPose, rack: Real) -> (Real, Real, Real) {
        let rat = self.tie_rod_inner + Vector3::new(0.0, rack, 0.0);
        let q = arms.tk.transpose() * (rat - arms.ko);
        let r = self.steer_radius;
        let lt = self.tie_rod_length;
        (-2.0 * r * q.x, -2.0 * r * q.y, r * r + q.norm_squared() - lt * lt)
    }

    /// Stage 1 without the error report (which searches the reachable range, through this).
    pub(super) fn try_arms(&self, lambda: Real) -> Option<ArmPose> {
        let (t, arms) = self.try_joints(lambda)?;
        Some(ArmPose { tau: 2.0 * t.atan(), ..arms })
    }

    /// Stage 1 but τ itself: t = tan(τ/2) and the arm pose with `tau` NaN. KU and the kingpin need
    /// only cos τ and sin τ, so the W_z searches (and the spin axis) skip τ's inverse tangent.
    fn try_joints(&self, lambda: Real) -> Option<(Real, ArmPose)> {
        let kd = self.lower.ball_at(lambda);
        let (a, b, c) = self.tau_coefficients(kd);
        // KU from cos τ, sin τ of the half angle (docs/method.md eq. 3.7), without a trigonometric call.
        let t = trig::solve_half_angle(a, b, c, self.tau_branch)?;
        let (ct, st) = trig::cos_sin_of_half_angle(t);
        let lu = self.upper.length;
        let ku = self.upper.origin + self.upper.axes * Vector3::new(0.0, lu * ct, lu * st);
        let k = UnitVector3::new_normalize(ku - kd);
        let tk = kingpin_axes(&k);
        let ko = kd + k.into_inner() * self.ko_offset;
        Some((t, ArmPose { lambda, tau: Real::NAN, lower_ball: kd, upper_ball: ku, kingpin: k, tk, ko }))
    }

    /// Stage 2: the knuckle at `rack` for the arms `arms`; `None` where the tie rod cannot reach.
    pub fn knuckle(&self, arms: &ArmPose, rack: Real) -> Option<Pose> {
        let (t, radial, knuckle) = self.knuckle_motion(arms, rack)?;
        let rotation = knuckle.rotation;
        let rho = 2.0 * t.atan();
        let wct = arms.ko + radial * self.steer_radius;
        // A pose where the rod cannot reach the rocker is outside the reachable range.
        let actuation = match &self.actuation {
            Some(l) => Some(l.solve(arms.lambda, arms.tau, &knuckle)?),
            None => None,
        };
        Some(Pose {
            lambda: arms.lambda,
            tau: arms.tau,
            rho,
            rack,
            lower_ball: arms.lower_ball,
            upper_ball: arms.upper_ball,
            tie_rod_inner: self.tie_rod_inner + Vector3::new(0.0, rack, 0.0),
            tie_rod_outer: wct,
            kingpin: arms.kingpin,
            wheel_center: knuckle * self.wheel_center0,
            spin_axis: UnitVector3::new_unchecked(rotation * self.spin_axis0.into_inner()),
            knuckle,
            actuation,
        })
    }

    /// ρ(λ, rack) as t = tan(ρ/2), the unit steering radius and the knuckle's motion from design.
    fn knuckle_motion(&self, arms: &ArmPose, rack: Real) -> Option<(Real, Vector3, KnuckleMotion)> {
        let (t, radial) = self.steering_radial(arms, rack)?;
        // Design → pose: p ↦ KO + TC·TC0ᵀ (p − KO0).
        let rotation = self.knuckle_rotation(&arms.kingpin.into_inner(), &radial);
        let translation = arms.ko.coords - rotation * self.ko0.coords;
        Some((t, radial, KnuckleMotion::from_parts(Translation3::from(translation), rotation)))
    }

    /// The knuckle's rotation from design, ΣTC·ΣTC0ᵀ, for kingpin `k` and unit steering radius
    /// `radial`.
    fn knuckle_rotation(&self, k: &Vector3, radial: &Vector3) -> Rotation3<Real> {
        Rotation3::from_matrix_unchecked(knuckle_axes(k, radial) * self.tc0.transpose())
    }

    /// W_z at (λ, rack), to the bit what [`Corner::pose`] gives, without the rest of the pose (ρ, the
    /// spin axis, the actuation): the travel solver's objective. NaN where the closed form has no
    /// root.
    pub(super) fn wheel_z(&self, lambda: Real, rack: Real) -> Real {
        self.try_joints(lambda).and_then(|(_, a)| Some(self.wheel_z_of(&a, &self.steering_radial(&a, rack)?.1))).unwrap_or(Real::NAN)
    }

    /// `(knuckle * W0).z` of [`Corner::knuckle_motion`]'s motion, to the bit, from its third row
    /// alone: the rotation ΣTC·ΣTC0ᵀ and `translation = KO − R·KO0` summed in nalgebra's order (a
    /// product's column j is column 0 of the left factor times the right's element (0, j), plus
    /// column 1 times (1, j), plus column 2 times (2, j)).
    fn wheel_z_of(&self, arms: &ArmPose, radial: &Vector3) -> Real {
        let k = arms.kingpin.into_inner();
        // Row 2 of ΣTC = [radial, k × radial, k].
        let tc2 = [radial.z, k.cross(radial).z, k.z];
        let t0 = &self.tc0;
        let r2: [Real; 3] = std::array::from_fn(|j| tc2[0] * t0[(j, 0)] + tc2[1] * t0[(j, 1)] + tc2[2] * t0[(j, 2)]);
        let apply = |p: &Point3| r2[0] * p.x + r2[1] * p.y + r2[2] * p.z;
        apply(&self.wheel_center0) + (arms.ko.z - apply(&self.ko0))
    }

    /// W_z at (λ, rack) as [`Corner::wheel_z`] gives it (to the bit), and dW_z/dλ with the rack
    /// held, exact: the closed form differentiated along λ (the implicit-function theorem on its
    /// two constraints). With t_D = x̂_D × (KD − O_D) = dKD/dλ and t_U = x̂_U × (KU − O_U):
    /// |KU − KD| = d gives τ′ = (u·t_D)/(u·t_U), u = KU − KD; the kingpin k turns at
    /// k′ = (u′ − k (k·u′))/|u|, u′ = t_U τ′ − t_D, carrying ΣTK (y = unit(k × x̂), x = y × k) and
    /// KO′ = t_D + s k′; |WCT − RAT| = Lt gives ρ′ = −(w·g)/(r w·e), w = WCT − RAT, with g the
    /// rate of WCT at ρ held and e = k × radial its rate per unit ρ; then W = KO + ΣTC·W_TC.
    /// `None` where the closed form has no root.
    pub(super) fn wheel_z_slope(&self, lambda: Real, rack: Real) -> Option<(Real, Real)> {
        self.wheel_z_slope_seen(lambda, rack, |_, _| ())
    }

    /// [`Corner::wheel_z_slope`], showing `seen` the kingpin and the unit steering radius it found
    /// on the way (what the spin axis needs, [`Corner::knuckle_rotation`]).
    pub(super) fn wheel_z_slope_seen(&self, lambda: Real, rack: Real, seen: impl FnOnce(&Vector3, &Vector3)) -> Option<(Real, Real)> {
        let (_, arms) = self.try_joints(lambda)?;
        let (_, radial) = self.steering_radial(&arms, rack)?;
        seen(&arms.kingpin.into_inner(), &radial);
        let z = self.wheel_z_of(&arms, &radial);
        let (kd, ku) = (arms.lower_ball, arms.upper_ball);
        let t_d = self.lower.axes.column(0).cross(&(kd - self.lower.origin));
        let t_u = self.upper.axes.column(0).cross(&(ku - self.upper.origin));
        let u = ku - kd;
        let dtau = u.dot(&t_d) / u.dot(&t_u);
        let du = t_u * dtau - t_d;
        let k = arms.kingpin.into_inner();
        let dk = (du - k * k.dot(&du)) / u.norm();
        let (xk, yk): (Vector3, Vector3) = (arms.tk.column(0).into_owned(), arms.tk.column(1).into_owned());
        let m = k.cross(&Vector3::x());
        let dm = dk.cross(&Vector3::x());
        let dy = (dm - yk * yk.dot(&dm)) / m.norm();
        let dx = dy.cross(&k) + yk.cross(&dk);
        let dko = t_d + dk * self.ko_offset;
        let (c, s) = (radial.dot(&xk), radial.dot(&yk));
        let e = k.cross(&radial);
        let r = self.steer_radius;
        let w = arms.ko + radial * r - (self.tie_rod_inner + Vector3::new(0.0, rack, 0.0));
        let turn = dx * c + dy * s;
        let drho = -w.dot(&(dko + turn * r)) / (r * w.dot(&e));
        let dradial = turn + e * drho;
        let wtc = &self.w_tc;
        let dwz = dko.z + dradial.z * wtc.x + (dk.cross(&radial) + k.cross(&dradial)).z * wtc.y + dk.z * wtc.z;
        Some((z, dwz))
    }

    /// The spin axis at (λ, rack), to the bit what [`Corner::pose`] gives, without the rest of the
    /// pose; `None` where the closed form has no root.
    pub(crate) fn spin_axis_at(&self, lambda: Real, rack: Real) -> Option<Vector3> {
        let (_, arms) = self.try_joints(lambda)?;
        let (_, radial) = self.steering_radial(&arms, rack)?;
        Some(self.spin_of(&arms.kingpin.into_inner(), &radial))
    }

    /// The spin axis of the knuckle with kingpin `k` and unit steering radius `radial`: the
    /// design's turned by [`Corner::knuckle_rotation`], as [`Corner::knuckle`] turns it.
    pub(super) fn spin_of(&self, k: &Vector3, radial: &Vector3) -> Vector3 {
        self.knuckle_rotation(k, radial) * self.spin_axis0.into_inner()
    }

    /// ρ(λ, rack) as t = tan(ρ/2), and the unit steering radius (WCT − KO)/r in the vehicle frame.
    fn steering_radial(&self, arms: &ArmPose, rack: Real) -> Option<(Real, Vector3)> {
        let (aa, bb, cc) = self.rho_coefficients(arms, rack);
        let t = trig::solve_half_angle(aa, bb, cc, self.rho_branch)?;
        let (c, s) = trig::cos_sin_of_half_angle(t);
        Some((t, arms.tk * Vector3::new(c, s, 0.0)))
    }

    /// Only the wheel at (arms, rack): ρ, W and the spin axis, by ΣTC (docs/method.md eq. 3.19, 3.20), without the
    /// knuckle's full motion — the seed's surface at the least cost per point.
    pub fn wheel(&self, arms: &ArmPose, rack: Real) -> Option<WheelPose> {
        let (t, x) = self.steering_radial(arms, rack)?;
        let z = arms.kingpin.into_inner();
        let y = z.cross(&x);
        let in_tc = |v: &Vector3| x * v.x + y * v.y + z * v.z;
        Some(WheelPose {
            rho: 2.0 * t.atan(),
            wheel_center: arms.ko + in_tc(&self.w_tc),
            spin_axis: UnitVector3::new_unchecked(in_tc(&self.a_tc)),
        })
    }

    /// What [`Corner::wheel`] holds fixed, for the surface's vectorised copy of it
    /// (`sweep::surface`), which repeats its arithmetic over many λ at once.
    pub(crate) fn steering_constants(&self) -> SteeringConstants {
        SteeringConstants {
            tie_rod_inner: self.tie_rod_inner,
            steer_radius: self.steer_radius,
            tie_rod_length: self.tie_rod_length,
            rho_branch: self.rho_branch,
            w_tc: self.w_tc,
            a_tc: self.a_tc,
        }
    }

    pub(super) fn try_pose(&self, lambda: Real, rack: Real) -> Option<Pose> {
        self.try_arms(lambda).and_then(|a| self.knuckle(&a, rack))
    }

    pub(super) fn check_rack(&self, rack: Real) -> Result<(), PoseError> {
        if !rack.is_finite() {
            return Err(PoseError::NotFinite { what: "rack" });
        }
        if self.axle == Axle::Rear && rack != 0.0 {
            return Err(PoseError::RackOnRear { rack });
        }
        Ok(())
    }
}

impl Corner {
    /// Sets up the seed's frames and lengths from a validated design and checks that the closed form
    /// reassembles the linkage at design.
    pub fn new(design: &Design) -> Result<Corner, DesignError> {
        let h = &design.hardpoints;
        let upper = ArmFrame::new(h.upper_front, h.upper_rear, h.upper_ball);
        let lower = ArmFrame::new(h.lower_front, h.lower_rear, h.lower_ball);
        let kingpin_length = (h.upper_ball - h.lower_ball).norm();
        let k = UnitVector3::new_normalize(h.upper_ball - h.lower_ball);
        let ko_offset = (h.tie_rod_outer - h.lower_ball).dot(&k);
        let ko0 = h.lower_ball + k.into_inner() * ko_offset;
        let radial = h.tie_rod_outer - ko0;
        let steer_radius = radial.norm();
        let tc0 = knuckle_axes(&k, &(radial / steer_radius));
        let (camber, toe) = (design.wheel.camber_deg.to_radians(), design.wheel.toe_deg.to_radians());
        let spin_axis0 = UnitVector3::new_normalize(Vector3::new(camber.cos() * toe.sin(), camber.cos() * toe.cos(), -camber.sin()));

        let mut form = ClosedForm {
            axle: design.axle,
            upper,
            lower,
            kingpin_length,
            tau_branch: 1.0,
            ko_offset,
            steer_radius,
            tie_rod_inner: h.tie_rod_inner,
            tie_rod_length: (h.tie_rod_outer - h.tie_rod_inner).norm(),
            rho_branch: 1.0,
            ko0,
            tc0,
            wheel_center0: design.wheel.center,
            spin_axis0,
            w_tc: tc0.transpose() * (design.wheel.center - ko0),
            a_tc: tc0.transpose() * spin_axis0.into_inner(),
            radius: design.wheel.radius,
            actuation: None,
        };

        let lambda0 = lower.angle_of(h.lower_ball);
        let tau0 = upper.angle_of(h.upper_ball);
        let (a, b, c) = form.tau_coefficients(lower.ball_at(lambda0));
        let assemble_err =
            |what: String| design.error_at("hardpoints", format!("the linkage cannot assemble at the design position: {what}"));
        if trig::margin(a, b, c) < 1e-12 {
            return Err(assemble_err(
                "the upper arm and the kingpin are in line (a dead centre of the four-bar), so τ(λ) has no unique branch".into(),
            ));
        }
        form.tau_branch = trig::branch_of(a, b, c, tau0);
        form.actuation = design.actuation.as_ref().map(|a| Linkage::new(a, &lower, &upper, lambda0, tau0));
        let arms = form.try_arms(lambda0).ok_or_else(|| assemble_err("the upper arm cannot reach the upper ball joint".into()))?;
        let rho0 = {
            let v = h.tie_rod_outer - arms.ko;
            v.dot(&arms.tk.column(1)).atan2(v.dot(&arms.tk.column(0)))
        };
        let (aa, bb, cc) = form.rho_coefficients(&arms, 0.0);
        if trig::margin(aa, bb, cc) < 1e-12 {
            return Err(assemble_err("the tie rod is in line with the steering arm (a dead centre of the steering)".into()));
        }
        form.rho_branch = trig::branch_of(aa, bb, cc, rho0);
        let pose = match form.knuckle(&arms, 0.0) {
            Some(p) => p,
            None if form.knuckle_motion(&arms, 0.0).is_none() => return Err(assemble_err("the tie rod cannot reach the knuckle".into())),
            // The knuckle closes but the actuation does not: the rod or the bar's drop link.
            None => {
                let (key, what) = match design.actuation.as_ref().and_then(|a| a.anti_roll_bar.as_ref()) {
                    Some(_) => ("actuation.anti_roll_bar", "the rod cannot reach the rocker or the drop link the bar's lever"),
                    None => ("actuation", "the rod cannot reach the rocker"),
                };
                return Err(design.error_at(key, format!("the actuation cannot close at the design position: {what}")));
            }
        };
        // The closed form must give back the hardpoints it was built from.
        for (name, solved, given) in [
            ("upper_ball", pose.upper_ball, h.upper_ball),
            ("lower_ball", pose.lower_ball, h.lower_ball),
            ("tie_rod_outer", pose.tie_rod_outer, h.tie_rod_outer),
            ("wheel.center", pose.wheel_center, design.wheel.center),
        ] {
            let err = (solved - given).norm();
            if err.is_nan() || err >= 1e-6 {
                return Err(assemble_err(format!("{name} solves to {err:.3e} mm from its given position")));
            }
        }
        if let Some(a) = &pose.actuation {
            let err = (a.damper_end - design.actuation.map_or(a.damper_end, |s| s.damper_end())).norm();
            if err.is_nan() || err >= 1e-6 || a.rocker.is_some_and(|t| t.abs() >= 1e-9) {
                return Err(design.error_at("actuation", "the actuation cannot close at the design position"));
            }
            if let Some((b, spec)) = a.bar.zip(design.actuation.and_then(|s| s.anti_roll_bar)) {
                let err = (b.lever_end - spec.lever_end).norm();
                if err.is_nan() || err >= 1e-6 || b.lever.abs() >= 1e-9 {
                    return Err(design.error_at(
                        "actuation.anti_roll_bar",
                        format!(
                            "the drop link cannot reach the lever at the design position (the lever solves {err:.3e} mm from lever_end)"
                        ),
                    ));
                }
            }
        }
        Ok(Corner {
            form,
            vehicle: design.vehicle,
            packaging: crate::kinematics::packaging::Solids::new(design),
            design_pose: pose,
            slices: Default::default(),
        })
    }

    /// The pose at design (λ₀, rack 0).
    pub fn design_pose(&self) -> &Pose {
        &self.design_pose
    }

    /// Stage 1 at lower arm angle `lambda` (rad): τ(λ), KU, KD and the kingpin.
    pub fn arms(&self, lambda: Real) -> Result<ArmPose, PoseError> {
        if !lambda.is_finite() {
            return Err(PoseError::NotFinite { what: "λ" });
        }
        self.try_arms(lambda).ok_or_else(|| self.lambda_error(lambda, 0.0))
    }

    /// The pose at (λ, rack): the seed's W(λ, rack) surface.
    pub fn pose(&self, lambda: Real, rack: Real) -> Result<Pose, PoseError> {
        self.check_rack(rack)?;
        if !lambda.is_finite() {
            return Err(PoseError::NotFinite { what: "λ" });
        }
        self.try_pose(lambda, rack).ok_or_else(|| self.lambda_error(lambda, rack))
    }

    /// W_z at design.
    pub fn design_wheel_z(&self) -> Real {
        self.design_pose.wheel_center.z
    }
}

#[cfg(test)]
mod tests {
    /// The travel solver's W_z (its own arithmetic, from the motion's third row) is the pose's W_z
    /// to the bit, and the partner wheels' spin axis the pose's, across and beyond the reachable λ
    /// at several racks.
    #[test]
    fn the_solver_wheel_z_is_the_pose_wheel_z_to_the_bit() {
        let mut compared = 0;
        for name in ["fsae-front.yaml", "road-front.yaml", "fsae-rear.yaml"] {
            let (_, corner) = crate::bundled(name);
            let racks: &[f64] = if corner.axle == crate::design::Axle::Rear { &[0.0] } else { &[-31.0, -15.0, -0.7, 0.0, 3.3, 12.0, 29.5] };
            for &rack in racks {
                let (lo, hi) = corner.lambda_range(rack).unwrap();
                for i in 0..=400 {
                    let lambda = lo - 0.01 + (hi - lo + 0.02) * i as f64 / 400.0;
                    let z = corner.wheel_z(lambda, rack);
                    match corner.try_pose(lambda, rack) {
                        Some(p) => {
                            assert_eq!(z.to_bits(), p.wheel_center.z.to_bits(), "{name} rack {rack} λ {lambda}");
                            let a = corner.spin_axis_at(lambda, rack).unwrap();
                            assert_eq!(a.map(f64::to_bits), p.spin_axis.into_inner().map(f64::to_bits));
                            compared += 1;
                        }
                        // Beyond reach: no W_z, or the actuation alone cannot close.
                        None => assert!(z.is_nan() || corner.actuation().is_some(), "{name} rack {rack} λ {lambda}: {z}"),
                    }
                }
            }
        }
        assert!(compared > 5000, "{compared}");
    }

    /// The travel solve's spin axis, taken from the solver's own evaluation at the λ it returns, is
    /// the pose's to the bit, at the λ the plain solve gives; and Newton's method does end on a
    /// point it evaluated in nearly every solve (the evaluation that saves). Fails when the spin
    /// axis comes from the wrong point or from the wrong vectors.
    #[test]
    fn the_travel_solve_gives_the_pose_spin_axis_to_the_bit() {
        let (mut solves, mut ended_on_a_seen_point) = (0, 0);
        for name in ["fsae-front.yaml", "road-front.yaml", "fsae-rear.yaml"] {
            let (_, corner) = crate::bundled(name);
            let racks: &[f64] = if corner.axle == crate::design::Axle::Rear { &[0.0] } else { &[-31.0, -12.5, 0.0, 4.0, 29.5] };
            for &rack in racks {
                let slice = corner.at_rack(rack).unwrap();
                let (lo, hi) = slice.travel_range();
                for i in 0..=200 {
                    let t = lo + (hi - lo) * i as f64 / 200.0;
                    let (lambda, a) = slice.wheel_at_travel(t).unwrap();
                    assert_eq!(lambda.to_bits(), slice.lambda_at_travel(t).unwrap().to_bits(), "{name} rack {rack} travel {t}");
                    let p = corner.pose(lambda, rack).unwrap();
                    assert_eq!(a.map(f64::to_bits), p.spin_axis.into_inner().map(f64::to_bits), "{name} rack {rack} travel {t}");
                    let seen = std::cell::RefCell::new(Vec::new());
                    let l = slice.solve_travel(t, |l, _, _| seen.borrow_mut().push(l)).unwrap();
                    solves += 1;
                    ended_on_a_seen_point += seen.borrow().iter().any(|s| s.to_bits() == l.to_bits()) as usize;
                }
            }
        }
        assert!(ended_on_a_seen_point * 10 >= solves * 9, "{ended_on_a_seen_point} of {solves}");
    }

    /// dW_z/dλ (rack held) against the velocity analysis, which solves the linkage's five velocity
    /// equations together instead of chaining the closed form (dλ/dW_z is its travel rate).
    #[test]
    fn the_wheel_centre_slope_is_the_velocity_analysis() {
        for name in ["fsae-front.yaml", "road-front.yaml", "fsae-rear.yaml"] {
            let (_, corner) = crate::bundled(name);
            let racks: &[f64] = if corner.axle == crate::design::Axle::Rear { &[0.0] } else { &[-15.0, 0.0, 12.0] };
            for &rack in racks {
                let (lo, hi) = corner.lambda_range(rack).unwrap();
                for i in 1..10 {
                    let lambda = lo + (hi - lo) * i as f64 / 10.0;
                    let pose = corner.pose(lambda, rack).unwrap();
                    let (z, dz) = corner.wheel_z_slope(lambda, rack).unwrap();
                    assert_eq!(z.to_bits(), pose.wheel_center.z.to_bits(), "{name}: W_z to the bit");
                    let Some(rates) = corner.rates(&pose) else { continue };
                    let want = 1.0 / rates.travel.lambda;
                    let e = (dz - want).abs() / want.abs();
                    assert!(e <= 1e-9, "{name} rack {rack} λ {lambda}: dW_z/dλ {dz} vs {want} (rel {e:e})");
                }
            }
        }
    }
}
