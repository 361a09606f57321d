//! The seed's closed form (chapter 3): the SLA corner as a spatial four-bar.
//!
//! Stage 1 ([`Corner::arms`]): the lower arm angle λ fixes KD (eq. 3.2); the upper ball KU must sit
//! at the knuckle length d from it, which in ΣTU is `A cos τ + B sin τ + C = 0` (eq. 3.5, 3.6),
//! solved for τ(λ) by the half-angle substitution. KU, KD give the kingpin (eq. 3.10).
//! Stage 2 ([`ArmPose::knuckle`]): in ΣTK the tie-rod joint WCT runs on a circle of radius r about
//! the kingpin; the tie rod of length Lt from RAT (moved by the rack, eq. 3.12) gives
//! `AA cos ρ + BB sin ρ + CC = 0` (eq. 3.15, 3.17), solved the same way for ρ(λ, rack).
//! ΣTC then carries the wheel centre W and spin axis (eq. 3.19, 3.20).

use super::actuation::{ActuationPose, Linkage};
use super::frames::{kingpin_axes, knuckle_axes, ArmFrame};
use crate::design::{Axle, Design, DesignError, Vehicle};
use crate::format::{bounds_apart, shortest};
use crate::math::{deg, Matrix3, Point3, Real, Rotation3, UnitVector3, Vector3};
use crate::trig;
use nalgebra::{IsometryMatrix3, Translation3};
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::Arc;

/// The rigid motion of the knuckle from its design position to a pose.
pub type KnuckleMotion = IsometryMatrix3<Real>;

/// A solved corner, ready to be posed: the frames and lengths of the seed, fixed at design.
#[derive(Debug, Clone)]
pub struct Corner {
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
    steer_radius: Real,
    /// RAT at rack 0.
    tie_rod_inner: Point3,
    /// Lt, the tie-rod length.
    tie_rod_length: Real,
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
    /// Whole-vehicle figures, when the design gives them.
    pub vehicle: Option<Vehicle>,
    /// The pose at design (λ₀, rack 0).
    design_pose: Pose,
    /// [`RackSlice`] bounds already found, by rack (they cost a search each).
    slices: SliceCache,
    /// The spring and damper (SPEC §5), when the design has them.
    actuation: Option<Linkage>,
}

/// The λ and W_z bounds of a [`RackSlice`].
#[derive(Debug, Clone, Copy)]
struct SliceBounds {
    lambda_lo: Real,
    lambda_hi: Real,
    wz_lo: Real,
    wz_hi: Real,
    /// W_z at the design λ (NaN where unreachable at this rack).
    wz_design: Real,
    knots: Knots,
}

/// Knot intervals of a [`RackSlice`] each side of the design λ: the travel solver's brackets.
const KNOTS_EACH_SIDE: usize = 16;

/// (λ, W_z) at knots evenly spaced in λ across a slice's monotonic branch, the design λ among them
/// where it lies inside, with dW_z/dλ there: a travel's root is bracketed between two neighbours,
/// and Newton starts from the cubic Hermite interpolant of λ(W_z) between them.
#[derive(Debug, Clone, Copy)]
struct Knots {
    n: usize,
    at: [(Real, Real); 2 * KNOTS_EACH_SIDE + 1],
    slope: [Real; 2 * KNOTS_EACH_SIDE + 1],
}

impl Knots {
    fn new(lo: Real, hi: Real, lambda0: Real, wz: impl Fn(Real) -> Option<(Real, Real)>) -> Knots {
        let mut k = Knots { n: 0, at: [(Real::NAN, Real::NAN); 2 * KNOTS_EACH_SIDE + 1], slope: [Real::NAN; 2 * KNOTS_EACH_SIDE + 1] };
        let mut push = |l: Real| {
            let (z, dz) = wz(l).unwrap_or((Real::NAN, Real::NAN));
            k.at[k.n] = (l, z);
            k.slope[k.n] = dz;
            k.n += 1;
        };
        let m = KNOTS_EACH_SIDE as Real;
        if lo < lambda0 && lambda0 < hi {
            (0..KNOTS_EACH_SIDE).for_each(|i| push(lo + (lambda0 - lo) * (i as Real / m)));
            push(lambda0);
            (1..=KNOTS_EACH_SIDE).for_each(|i| push(if i == KNOTS_EACH_SIDE { hi } else { lambda0 + (hi - lambda0) * (i as Real / m) }));
        } else {
            let n = 2.0 * m;
            (0..=2 * KNOTS_EACH_SIDE).for_each(|i| push(if i == 2 * KNOTS_EACH_SIDE { hi } else { lo + (hi - lo) * (i as Real / n) }));
        }
        k
    }

    fn as_slice(&self) -> &[(Real, Real)] {
        &self.at[..self.n]
    }

    /// λ at W_z = `z` between knots i − 1 and i by the cubic Hermite interpolant of the inverse
    /// λ(W_z) (slopes 1/(dW_z/dλ)); `None` where it is not finite or leaves the bracket (near a
    /// turning point of W_z, where dλ/dW_z is unbounded).
    fn guess(&self, i: usize, z: Real) -> Option<Real> {
        let ((l0, z0), (l1, z1)) = (self.at[i - 1], self.at[i]);
        let h = z1 - z0;
        let s = (z - z0) / h;
        let (m0, m1) = (h / self.slope[i - 1], h / self.slope[i]);
        let (s2, s3) = (s * s, s * s * s);
        let l = (2.0 * s3 - 3.0 * s2 + 1.0) * l0 + (s3 - 2.0 * s2 + s) * m0 + (3.0 * s2 - 2.0 * s3) * l1 + (s3 - s2) * m1;
        (l.is_finite() && l > l0.min(l1) && l < l0.max(l1)).then_some(l)
    }
}

/// A memo of slice bounds keyed by the rack's bits; a clone starts empty. A hit hands out the
/// bounds shared (the knots are some 800 bytes).
#[derive(Debug, Default)]
struct SliceCache(std::sync::Mutex<std::collections::HashMap<u64, Arc<SliceBounds>, BuildHasherDefault<BitsHasher>>>);

/// Hashes a rack's bits (a `u64`) with one multiplication, mixing them into the low bits as well
/// as the high ones (the default SipHash is most of the cost of a cache hit).
#[derive(Debug, Default)]
struct BitsHasher(u64);

impl Hasher for BitsHasher {
    fn write(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|&b| self.write_u64(self.0 ^ u64::from(b)));
    }
    fn write_u64(&mut self, x: u64) {
        let m = u128::from(x ^ self.0) * 0x9e37_79b9_7f4a_7c15;
        self.0 = (m >> 64) as u64 ^ m as u64;
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

impl Clone for SliceCache {
    fn clone(&self) -> Self {
        SliceCache::default()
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

        let mut corner = Corner {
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
            vehicle: design.vehicle,
            design_pose: placeholder_pose(design),
            slices: SliceCache::default(),
            actuation: None,
        };

        let lambda0 = lower.angle_of(h.lower_ball);
        let tau0 = upper.angle_of(h.upper_ball);
        corner.design_pose.lambda = lambda0;
        let (a, b, c) = corner.tau_coefficients(lower.ball_at(lambda0));
        let assemble_err =
            |what: String| design.error_at("hardpoints", format!("the linkage cannot assemble at the design position: {what}"));
        if trig::margin(a, b, c) < 1e-12 {
            return Err(assemble_err(
                "the upper arm and the kingpin are in line (a dead centre of the four-bar), so τ(λ) has no unique branch".into(),
            ));
        }
        corner.tau_branch = trig::branch_of(a, b, c, tau0);
        corner.actuation = design.actuation.as_ref().map(|a| Linkage::new(a, &lower, &upper, lambda0, tau0));
        let arms = corner.arms(lambda0).map_err(|e| assemble_err(e.to_string()))?;
        let rho0 = {
            let v = h.tie_rod_outer - arms.ko;
            v.dot(&arms.tk.column(1)).atan2(v.dot(&arms.tk.column(0)))
        };
        let (aa, bb, cc) = corner.rho_coefficients(&arms, 0.0);
        if trig::margin(aa, bb, cc) < 1e-12 {
            return Err(assemble_err("the tie rod is in line with the steering arm (a dead centre of the steering)".into()));
        }
        corner.rho_branch = trig::branch_of(aa, bb, cc, rho0);
        let pose = corner.knuckle(&arms, 0.0).ok_or_else(|| assemble_err("the tie rod cannot reach the knuckle".into()))?;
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
        }
        corner.design_pose = pose;
        Ok(corner)
    }

    /// The pose at design (λ₀, rack 0).
    pub fn design_pose(&self) -> &Pose {
        &self.design_pose
    }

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

    /// A, B, C of eq. 3.6 for the lower ball at `kd`: |KU(τ) − KD|² = d² in ΣTU.
    fn tau_coefficients(&self, kd: Point3) -> (Real, Real, Real) {
        let p = self.upper.axes.transpose() * (kd - self.upper.origin);
        let lu = self.upper.length;
        let d = self.kingpin_length;
        (-2.0 * lu * p.y, -2.0 * lu * p.z, lu * lu + p.norm_squared() - d * d)
    }

    /// AA, BB, CC of eq. 3.17: |WCT(ρ) − RAT|² = Lt² in ΣTK.
    fn rho_coefficients(&self, arms: &ArmPose, rack: Real) -> (Real, Real, Real) {
        let rat = self.tie_rod_inner + Vector3::new(0.0, rack, 0.0);
        let q = arms.tk.transpose() * (rat - arms.ko);
        let r = self.steer_radius;
        let lt = self.tie_rod_length;
        (-2.0 * r * q.x, -2.0 * r * q.y, r * r + q.norm_squared() - lt * lt)
    }

    /// Stage 1 at lower arm angle `lambda` (rad): τ(λ), KU, KD and the kingpin.
    pub fn arms(&self, lambda: Real) -> Result<ArmPose, PoseError> {
        if !lambda.is_finite() {
            return Err(PoseError::NotFinite { what: "λ" });
        }
        self.try_arms(lambda).ok_or_else(|| self.lambda_error(lambda, 0.0))
    }

    /// Stage 1 without the error report (which searches the reachable range, through this).
    fn try_arms(&self, lambda: Real) -> Option<ArmPose> {
        let (t, arms) = self.try_joints(lambda)?;
        Some(ArmPose { tau: 2.0 * t.atan(), ..arms })
    }

    /// Stage 1 but τ itself: t = tan(τ/2) and the arm pose with `tau` NaN. KU and the kingpin need
    /// only cos τ and sin τ, so the W_z searches (and the spin axis) skip τ's inverse tangent.
    fn try_joints(&self, lambda: Real) -> Option<(Real, ArmPose)> {
        let kd = self.lower.ball_at(lambda);
        let (a, b, c) = self.tau_coefficients(kd);
        // KU from cos τ, sin τ of the half angle (eq. 3.7), without a trigonometric call.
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
    fn wheel_z(&self, lambda: Real, rack: Real) -> Real {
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
    fn wheel_z_slope(&self, lambda: Real, rack: Real) -> Option<(Real, Real)> {
        self.wheel_z_slope_seen(lambda, rack, |_, _| ())
    }

    /// [`Corner::wheel_z_slope`], showing `seen` the kingpin and the unit steering radius it found
    /// on the way (what the spin axis needs, [`Corner::knuckle_rotation`]).
    fn wheel_z_slope_seen(&self, lambda: Real, rack: Real, seen: impl FnOnce(&Vector3, &Vector3)) -> Option<(Real, Real)> {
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
    fn spin_of(&self, k: &Vector3, radial: &Vector3) -> Vector3 {
        self.knuckle_rotation(k, radial) * self.spin_axis0.into_inner()
    }

    /// ρ(λ, rack) as t = tan(ρ/2), and the unit steering radius (WCT − KO)/r in the vehicle frame.
    fn steering_radial(&self, arms: &ArmPose, rack: Real) -> Option<(Real, Vector3)> {
        let (aa, bb, cc) = self.rho_coefficients(arms, rack);
        let t = trig::solve_half_angle(aa, bb, cc, self.rho_branch)?;
        let (c, s) = trig::cos_sin_of_half_angle(t);
        Some((t, arms.tk * Vector3::new(c, s, 0.0)))
    }

    /// Only the wheel at (arms, rack): ρ, W and the spin axis, by ΣTC (eq. 3.19, 3.20), without the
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

    /// The pose at (λ, rack): the seed's W(λ, rack) surface.
    pub fn pose(&self, lambda: Real, rack: Real) -> Result<Pose, PoseError> {
        self.check_rack(rack)?;
        if !lambda.is_finite() {
            return Err(PoseError::NotFinite { what: "λ" });
        }
        self.try_pose(lambda, rack).ok_or_else(|| self.lambda_error(lambda, rack))
    }

    fn try_pose(&self, lambda: Real, rack: Real) -> Option<Pose> {
        self.try_arms(lambda).and_then(|a| self.knuckle(&a, rack))
    }

    fn check_rack(&self, rack: Real) -> Result<(), PoseError> {
        if !rack.is_finite() {
            return Err(PoseError::NotFinite { what: "rack" });
        }
        if self.axle == Axle::Rear && rack != 0.0 {
            return Err(PoseError::RackOnRear { rack });
        }
        Ok(())
    }

    /// Whether the closed form has a pose at (λ, rack) on the design's branches.
    pub fn reachable(&self, lambda: Real, rack: Real) -> bool {
        self.try_pose(lambda, rack).is_some()
    }

    /// The reachable interval of λ (rad) at `rack` containing the design λ₀, found by stepping out
    /// from λ₀ and bisecting the edge to full precision; `None` where λ₀ itself is unreachable.
    pub fn lambda_range(&self, rack: Real) -> Option<(Real, Real)> {
        let lambda0 = self.design_pose.lambda;
        if !self.reachable(lambda0, rack) {
            return None;
        }
        let step = 1.0_f64.to_radians();
        let edge = |dir: Real| super::roots::edge(lambda0, dir, step, LAMBDA_SEARCH, |x| self.reachable(x, rack));
        Some((edge(-1.0), edge(1.0)))
    }

    /// The reachable rack interval at lower arm angle `lambda`, by stepping out from rack 0 and
    /// bisecting; `None` when rack 0 itself is unreachable there.
    pub fn rack_range_at(&self, lambda: Real) -> Option<(Real, Real)> {
        let arms = self.try_arms(lambda)?;
        if self.axle == Axle::Rear {
            return self.knuckle(&arms, 0.0).map(|_| (0.0, 0.0));
        }
        let ok = |r: Real| self.knuckle(&arms, r).is_some();
        if !ok(0.0) {
            return None;
        }
        let limit = 4.0 * self.tie_rod_length + 4.0 * self.steer_radius;
        // A twentieth of the steering arm, but never more than 400 steps to the limit.
        let step = (self.steer_radius / 20.0).max(limit / 400.0);
        let edge = |dir: Real| super::roots::edge(0.0, dir, step, limit, ok);
        Some((edge(-1.0), edge(1.0)))
    }

    /// `rack` is beyond reach even at the design λ: the error gives the rack range there.
    pub fn rack_error(&self, rack: Real) -> PoseError {
        let (min, max) = self.rack_range_at(self.design_pose.lambda).unwrap_or((0.0, 0.0));
        PoseError::Rack { rack, travel: 0.0, min, max }
    }

    fn lambda_error(&self, lambda: Real, rack: Real) -> PoseError {
        match self.lambda_range(rack) {
            Some((lo, hi)) => PoseError::Lambda { lambda_deg: deg(lambda), rack, min_deg: deg(lo), max_deg: deg(hi) },
            None => self.rack_error(rack),
        }
    }

    /// Poses by wheel travel at one rack position: see [`RackSlice`].
    pub fn at_rack(&self, rack: Real) -> Result<RackSlice<'_>, PoseError> {
        self.check_rack(rack)?;
        let key = (rack + 0.0).to_bits();
        let cached = self.slices.0.lock().ok().and_then(|m| m.get(&key).cloned());
        let bounds = match cached {
            Some(b) => b,
            None => {
                let b = Arc::new(self.slice_bounds(rack)?);
                if let Ok(mut m) = self.slices.0.lock() {
                    if m.len() > 4096 {
                        m.clear();
                    }
                    m.insert(key, b.clone());
                }
                b
            }
        };
        Ok(RackSlice { corner: self, rack, bounds })
    }

    fn slice_bounds(&self, rack: Real) -> Result<SliceBounds, PoseError> {
        let Some((lo, hi)) = self.lambda_range(rack) else { return Err(self.rack_error(rack)) };
        let wz = |l: Real| self.try_pose(l, rack).map_or(Real::NAN, |p| p.wheel_center.z);
        let lambda0 = self.design_pose.lambda.clamp(lo, hi);
        // The branch of W_z(λ) through λ₀ on which W_z is monotonic: walk out to each edge, then
        // pin the end down to full precision — the reachable edge by bisection, and a turning point
        // of W_z (which may lie just short of that edge) by golden-section search.
        let walk = |to: Real| {
            let n = 128;
            let at = |i: usize| if i == n { to } else { lambda0 + (to - lambda0) * (i as Real / n as Real) };
            let mut prev = (lambda0, wz(lambda0));
            let mut before = prev;
            let mut dir = 0.0;
            let mut end = None;
            for i in 1..=n {
                let l = at(i);
                let z = wz(l);
                if !z.is_finite() {
                    end = Some((l, false));
                    break;
                }
                let s = (z - prev.1).signum();
                if dir == 0.0 {
                    dir = s;
                } else if s != dir {
                    end = Some((l, true));
                    break;
                }
                before = prev;
                prev = (l, z);
            }
            let dir = if dir == 0.0 { 1.0 } else { dir };
            // Where the end lies: between the last two good steps even when the walk reached `to`
            // (a turning point may hide in the last step).
            let (mut a, mut b) = match end {
                None => (before.0, prev.0),
                // Beyond reach at `l`: the edge lies in (prev, l).
                Some((l, false)) => {
                    let (mut good, mut bad) = (prev.0, l);
                    for _ in 0..200 {
                        let mid = 0.5 * (good + bad);
                        if mid == good || mid == bad {
                            break;
                        }
                        if wz(mid).is_finite() {
                            good = mid;
                        } else {
                            bad = mid;
                        }
                    }
                    (before.0, good)
                }
                // W_z turned between `before` and `l`.
                Some((l, true)) => (before.0, l),
            };
            // The extremum of dir·W_z on [a, b] (W_z is smooth and has one turning point there, or
            // none and the extremum is at b, the edge).
            let g = |l: Real| {
                let z = wz(l);
                if z.is_finite() {
                    dir * z
                } else {
                    Real::NEG_INFINITY
                }
            };
            let phi = (5.0_f64.sqrt() - 1.0) / 2.0;
            let (mut x1, mut x2) = (b - phi * (b - a), a + phi * (b - a));
            let (mut g1, mut g2) = (g(x1), g(x2));
            for _ in 0..200 {
                if g1 < g2 {
                    a = x1;
                    x1 = x2;
                    g1 = g2;
                    x2 = a + phi * (b - a);
                    g2 = g(x2);
                } else {
                    b = x2;
                    x2 = x1;
                    g2 = g1;
                    x1 = b - phi * (b - a);
                    g1 = g(x1);
                }
                if (b - a).abs() <= 4.0 * Real::EPSILON * b.abs().max(1.0) {
                    break;
                }
            }
            // The best point seen, never one beyond reach.
            [a, b, x1, x2, prev.0].into_iter().filter(|&l| wz(l).is_finite()).fold(prev.0, |best, l| if g(l) > g(best) { l } else { best })
        };
        let (a, b) = (walk(lo), walk(hi));
        let wz_design = self.wheel_z(self.design_pose.lambda, rack);
        let knots = Knots::new(a, b, self.design_pose.lambda, |l| self.wheel_z_slope(l, rack));
        Ok(SliceBounds { lambda_lo: a, lambda_hi: b, wz_lo: wz(a), wz_hi: wz(b), wz_design, knots })
    }

    /// The pose at wheel travel `travel` (W_z − W_z at design, mm) and `rack`.
    pub fn pose_at_travel(&self, travel: Real, rack: Real) -> Result<Pose, PoseError> {
        self.at_rack(rack)?.pose_at_travel(travel)
    }

    /// The first of `racks` at which [`Corner::pose_at_travel`] finds no pose at `travel`, or
    /// `None` when it finds one at every rack. The racks are walked out from 0 in both directions
    /// and each solved by Newton's method on W_z from the previous rack's λ (continuation, a few
    /// W_z evaluations a rack) while dW_z/dλ keeps the sign it has at the design, i.e. on the
    /// design's monotonic branch, the way from λ₀ to the root sampled for reach and that sign (as a
    /// rack slice spans the branch around λ₀); where that fails to settle, the rack gets the full search of
    /// [`Corner::pose_at_travel`] (a rack slice: its reach and both turning points of W_z, some
    /// hundreds of evaluations), as does every later rack of that walk.
    pub fn first_rack_without_travel(&self, travel: Real, racks: &[Real]) -> Option<Real> {
        let target = self.design_wheel_z() + travel;
        let lambda0 = self.design_pose.lambda;
        let sign0 = self.wheel_z_slope(lambda0, 0.0).map_or(0.0, |(_, s)| s.signum());
        let quick = |guess: Real, rack: Real| -> Option<Real> {
            if sign0 == 0.0 || self.check_rack(rack).is_err() {
                return None;
            }
            let mut l = guess;
            for _ in 0..30 {
                let (z, slope) = self.wheel_z_slope(l, rack)?;
                if slope.signum() != sign0 || !z.is_finite() {
                    return None;
                }
                let f = z - target;
                if f.abs() <= 1e-9 {
                    // On the slice's branch: λ₀ → root reachable and W_z monotonic on the way
                    // (sampled; a slice is the interval around λ₀).
                    let on_branch = (0..=16).all(|i| {
                        let x = lambda0 + (l - lambda0) * (i as Real / 16.0);
                        self.wheel_z_slope(x, rack).is_some_and(|(_, s)| s.signum() == sign0)
                    });
                    return (on_branch && self.reachable(l, rack)).then_some(l);
                }
                l -= f / slope;
            }
            None
        };
        let mut up: Vec<Real> = racks.iter().copied().filter(|r| *r >= 0.0).collect();
        let mut down: Vec<Real> = racks.iter().copied().filter(|r| *r < 0.0).collect();
        up.sort_by(|a, b| a.total_cmp(b));
        down.sort_by(|a, b| b.total_cmp(a));
        let mut bad = Vec::new();
        for walk in [up, down] {
            let mut guess = Some(lambda0);
            for rack in walk {
                guess = guess.and_then(|g| quick(g, rack));
                if guess.is_none() && self.pose_at_travel(travel, rack).is_err() {
                    bad.push(rack);
                }
            }
        }
        // The first in the caller's order, as a loop over `racks` would have met it.
        racks.iter().copied().find(|r| bad.iter().any(|b| b.to_bits() == r.to_bits()))
    }

    /// W_z at design.
    pub fn design_wheel_z(&self) -> Real {
        self.design_pose.wheel_center.z
    }
}

/// The corner at a fixed rack, with the λ interval on which W_z(λ) is monotonic, so that a wheel
/// travel has exactly one pose.
#[derive(Debug, Clone)]
pub struct RackSlice<'a> {
    corner: &'a Corner,
    pub rack: Real,
    bounds: Arc<SliceBounds>,
}

impl RackSlice<'_> {
    /// The reachable travel at this rack (min, max), mm.
    pub fn travel_range(&self) -> (Real, Real) {
        let z0 = self.corner.design_wheel_z();
        let (a, b) = (self.bounds.wz_lo - z0, self.bounds.wz_hi - z0);
        (a.min(b), a.max(b))
    }

    /// The pose at `travel`: λ solved on the closed form to full precision (Newton's method with the
    /// exact dW_z/dλ between the slice's knots; Brent's method as the fallback).
    pub fn pose_at_travel(&self, travel: Real) -> Result<Pose, PoseError> {
        let lambda = self.lambda_at_travel(travel)?;
        self.corner.pose(lambda, self.rack)
    }

    /// λ at `travel`, as [`RackSlice::pose_at_travel`] finds it.
    pub fn lambda_at_travel(&self, travel: Real) -> Result<Real, PoseError> {
        self.solve_travel(travel, |_, _, _| ())
    }

    /// λ at `travel` as [`RackSlice::lambda_at_travel`] finds it, and the spin axis there as
    /// [`Corner::pose`] gives it, to the bit: from the solver's own evaluation at that λ where
    /// there was one (Newton's method ends on a point it evaluated), else from one more; `None`
    /// where there is no pose.
    pub(crate) fn wheel_at_travel(&self, travel: Real) -> Option<(Real, Vector3)> {
        // The last two points Newton's method evaluated: λ, the kingpin and the steering radius.
        let last = std::cell::Cell::new([None::<(Real, Vector3, Vector3)>; 2]);
        let lambda = self
            .solve_travel(travel, |l, k, radial| {
                let [_, newer] = last.get();
                last.set([newer, Some((l, *k, *radial))]);
            })
            .ok()?;
        let at = last.get().into_iter().flatten().find(|(l, ..)| l.to_bits() == lambda.to_bits());
        match at {
            Some((_, k, radial)) => Some((lambda, self.corner.spin_of(&k, &radial))),
            None => Some((lambda, self.corner.spin_axis_at(lambda, self.rack)?)),
        }
    }

    /// [`RackSlice::lambda_at_travel`], showing `seen` each point Newton's method evaluates (λ, the
    /// kingpin and the unit steering radius there).
    fn solve_travel(&self, travel: Real, seen: impl Fn(Real, &Vector3, &Vector3)) -> Result<Real, PoseError> {
        if !travel.is_finite() {
            return Err(PoseError::NotFinite { what: "travel" });
        }
        let (min, max) = self.travel_range();
        // The edges come from bisection to full precision, so a request at the edge itself passes.
        let slack = 1e-9;
        if travel < min - slack || travel > max + slack {
            return Err(PoseError::Travel { travel, rack: self.rack, min, max });
        }
        let target = self.corner.design_wheel_z() + travel;
        // W_z alone (bit for bit the pose's) while searching; the whole pose only at the end. λ
        // inside the slice is reachable, so a failure there is the pose's own error.
        let f = |l: Real| {
            let z = self.corner.wheel_z(l, self.rack);
            if z.is_nan() {
                self.corner.pose(l, self.rack).map(|p| p.wheel_center.z - target)
            } else {
                Ok(z - target)
            }
        };
        // The knots bracket the root (the design λ is one, which gives the design pose exactly at
        // travel 0, rack 0); Newton's method with the exact dW_z/dλ, kept inside the bracket (a
        // bisection step wherever Newton's would leave it), finishes in two or three steps, and
        // Brent's method on what is left of the bracket should anything be non-finite on the way.
        let newton = |l: Real| self.corner.wheel_z_slope_seen(l, self.rack, |k, radial| seen(l, k, radial)).map(|(z, dz)| (z - target, dz));
        let knots = self.bounds.knots.as_slice();
        if knots.len() >= 2 && knots.iter().all(|(_, z)| z.is_finite()) {
            let at = |i: usize| (knots[i].0, knots[i].1 - target);
            // A knot within rounding of the target is the root (so the travel range's own ends,
            // W_z − W_z(design) + W_z(design) a rounding off W_z, give the edges themselves).
            if let Some(&(l, _)) = knots.iter().find(|(_, z)| (*z - target).abs() <= 2.0 * Real::EPSILON * target.abs()) {
                return Ok(l);
            }
            // W_z is monotonic on the slice: the first knot past the target ends the bracket.
            let s0 = at(0).1.signum();
            let Some(i) = (1..knots.len()).find(|&i| at(i).1.signum() != s0) else {
                // Within `slack` of an edge: the nearer end.
                let (first, last) = (at(0), at(knots.len() - 1));
                return Ok(if first.1.abs() <= last.1.abs() { first.0 } else { last.0 });
            };
            let ((a, fa), (b, fb)) = (at(i - 1), at(i));
            return super::roots::newton_bracketed(a, b, fa, fb, self.bounds.knots.guess(i, target), newton)
                .map_or_else(|(a, b, fa, fb)| super::roots::brent(a, b, fa, fb, f), Ok);
        }
        // The design λ splits the bracket (and gives the design pose exactly at travel 0, rack 0).
        // W_z at the ends and at λ₀ is the slice's, found once.
        let lambda0 = self.corner.design_pose.lambda;
        let (lo, hi) = (self.bounds.lambda_lo, self.bounds.lambda_hi);
        let known = |l: Real, z: Real| if z.is_nan() { f(l) } else { Ok(z - target) };
        let mut ends = vec![(lo, known(lo, self.bounds.wz_lo)?), (hi, known(hi, self.bounds.wz_hi)?)];
        if lo < lambda0 && lambda0 < hi {
            ends.insert(1, (lambda0, known(lambda0, self.bounds.wz_design)?));
        }
        if let Some((l, _)) = ends.iter().find(|(_, v)| *v == 0.0) {
            return Ok(*l);
        }
        // The sub-bracket where W_z − target changes sign; none only within `slack` of an edge,
        // where the nearest of the points is the pose.
        let Some(w) = ends.windows(2).find(|w| w[0].1.signum() != w[1].1.signum()) else {
            let best = ends.iter().min_by(|x, y| x.1.abs().total_cmp(&y.1.abs())).expect("two ends");
            return Ok(best.0);
        };
        let (a, b) = (w[0].0, w[1].0);
        let (fa, fb) = (w[0].1, w[1].1);
        super::roots::newton_bracketed(a, b, fa, fb, None, newton).map_or_else(|(a, b, fa, fb)| super::roots::brent(a, b, fa, fb, f), Ok)
    }
}

/// Stands in for the design pose while [`Corner::new`] is still computing it.
fn placeholder_pose(design: &Design) -> Pose {
    let h = &design.hardpoints;
    Pose {
        lambda: 0.0,
        tau: 0.0,
        rho: 0.0,
        rack: 0.0,
        lower_ball: h.lower_ball,
        upper_ball: h.upper_ball,
        tie_rod_inner: h.tie_rod_inner,
        tie_rod_outer: h.tie_rod_outer,
        kingpin: UnitVector3::new_normalize(h.upper_ball - h.lower_ball),
        wheel_center: design.wheel.center,
        spin_axis: UnitVector3::new_unchecked(Vector3::y()),
        knuckle: KnuckleMotion::identity(),
        actuation: None,
    }
}

#[cfg(test)]
mod tests {
    /// The continuation check of the rack range says what a full search at every rack says: the
    /// first rack without a pose at the travel, in the caller's order, across and beyond reach.
    #[test]
    fn the_rack_continuation_agrees_with_the_full_search() {
        for name in ["fsae-front.yaml", "road-front.yaml", "fsae-rear.yaml"] {
            let (_, corner) = crate::bundled(name);
            let rear = corner.axle == crate::design::Axle::Rear;
            let spans: &[(f64, f64)] = if rear { &[(0.0, 0.0)] } else { &[(-20.0, 20.0), (-90.0, 40.0), (-30.0, 120.0), (-200.0, 200.0)] };
            for &travel in &[0.0, 25.0, -40.0] {
                for &(lo, hi) in spans {
                    let racks = crate::sweep::linspace(lo, hi, if rear { 1 } else { 61 });
                    let want = racks.iter().copied().find(|&r| corner.pose_at_travel(travel, r).is_err());
                    let got = corner.first_rack_without_travel(travel, &racks);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{name} travel {travel} racks {lo} … {hi}");
                }
            }
        }
    }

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
