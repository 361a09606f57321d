//! The axle in roll (docs/roll.md): the design's left corner and its mirror in y = 0, in equal and
//! opposite wheel travel (left −s, right +s) with the body fixed.
//!
//! The right wheel at travel t and rack r is the mirror of the left corner at travel t and rack −r,
//! so every right-hand quantity comes from the left corner's closed form posed at (s, −rack) and
//! mirrored. The roll angle φ = atan2(C_z,R − C_z,L, C_y,L − C_y,R) rises with s; a requested φ is
//! solved for s by Brent's method on the closed form, to full precision.
//!
//! Symmetry: (φ, rack) ↦ (−φ, −rack) swaps the two sides (s ↦ −s; atan2 is odd in its first
//! argument, so φ(−s) = −φ(s) bit for bit). A point with φ < 0 is solved at (−φ, −rack) and its
//! sides swapped, so that φ ↦ −φ swaps left and right exactly.
//!
//! The d/dφ coefficients are (dq/ds)/(dφ/ds), exact from the corner's travel rates (by
//! fourth-order central differences in s, one-sided second order at the edge of the reachable
//! range, only where the travel does not drive a side).

use super::corner::{Corner, Pose, PoseError};
use super::metrics::{ground, toe_deg};
use super::reach::RackSlice;
use super::roots::brent;
use crate::format::{bounds_apart, shortest};
use crate::math::{deg, mirror_y, mirror_y_vec, rad, Point3, Real, Vector3};

/// A roll angle the axle cannot take, or a pose the corner cannot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RollError {
    #[error(
        "roll {}° at rack {} mm is outside the reachable roll range {} \
         (left travel −s and right travel +s within the linkage's reach: s from {s_min:.3} to {s_max:.3} mm)",
        shortest(*.roll_deg), shortest(*.rack), bounds_apart(*.roll_deg, *.min_deg, *.max_deg, 4, "°")
    )]
    Roll { roll_deg: Real, rack: Real, min_deg: Real, max_deg: Real, s_min: Real, s_max: Real },
    #[error("roll is not a finite number")]
    NotFinite,
    #[error(transparent)]
    Pose(#[from] PoseError),
}

impl From<super::roots::NotConverged> for RollError {
    fn from(e: super::roots::NotConverged) -> RollError {
        RollError::Pose(e.into())
    }
}

/// The two wheels at one s: the left corner at (−s, rack) and at (s, −rack) (the right, unmirrored).
#[derive(Debug, Clone, Copy)]
struct Sides {
    left: Pose,
    right_unmirrored: Pose,
    contact_left: Point3,
    contact_right: Point3,
    roll: Real,
}

impl Sides {
    fn new(corner: &Corner, left: Pose, right_unmirrored: Pose) -> Sides {
        let contact_left = ground(&left, corner.radius).contact;
        let contact_right = mirror_y(ground(&right_unmirrored, corner.radius).contact);
        let roll = (contact_right.z - contact_left.z).atan2(contact_left.y - contact_right.y);
        Sides { left, right_unmirrored, contact_left, contact_right, roll }
    }

    /// Camber to the ground (left, right) and roll steer, degrees.
    fn angles(&self) -> (Real, Real, Real) {
        let n = Vector3::new(0.0, self.roll.sin(), self.roll.cos());
        let a_left = self.left.spin_axis.into_inner();
        let a_right = mirror_y_vec(self.right_unmirrored.spin_axis.into_inner());
        let ground_camber = |a: Vector3| deg(-a.dot(&n).clamp(-1.0, 1.0).asin());
        let steer = 0.5 * (toe_deg(&self.right_unmirrored.spin_axis) - toe_deg(&self.left.spin_axis));
        (ground_camber(a_left), ground_camber(a_right), steer)
    }
}

/// The axle at one rack position: s bounded so that both wheels are within the linkage's reach.
#[derive(Debug, Clone)]
pub struct RollSlice<'a> {
    corner: &'a Corner,
    pub rack: Real,
    left: RackSlice<'a>,
    right: RackSlice<'a>,
    s_min: Real,
    s_max: Real,
}

/// Everything docs/roll.md gives at one roll angle, with the poses that produced it.
#[derive(Debug, Clone, Copy)]
pub struct RollPoint {
    pub roll_deg: Real,
    pub rack_mm: Real,
    pub travel_left_mm: Real,
    pub travel_right_mm: Real,
    pub camber_ground_left_deg: Real,
    pub camber_ground_right_deg: Real,
    pub toe_left_deg: Real,
    pub toe_right_deg: Real,
    pub roll_steer_deg: Real,
    /// RC in the front view, (y, z) in the vehicle frame; `None` where the two lines are parallel.
    pub roll_center: Option<(Real, Real)>,
    /// (RC − C_L)·n, mm; `None` with the roll centre.
    pub roll_center_height_mm: Option<Real>,
    pub track_mm: Real,
    pub roll_camber_left_deg_per_deg: Real,
    pub roll_camber_right_deg_per_deg: Real,
    pub roll_steer_deg_per_deg: Real,
    /// dψ/dφ, the anti-roll bar's twist per roll angle (rad/rad = deg/deg), when the design has a
    /// bar; `None` without one (see [`RollPoint::arb_twist`]).
    pub arb_twist_per_roll: Option<Real>,
    /// The left corner's pose.
    pub left: Pose,
    /// The right wheel's pose as the left corner's at (travel_right, −rack): mirror it to draw it.
    pub right_unmirrored: Pose,
    /// C_L and C_R.
    pub contact_left: Point3,
    pub contact_right: Point3,
}

impl RollPoint {
    /// `roll_center_y_mm`: RC_y, positive left.
    pub fn roll_center_y_mm(&self) -> Option<Real> {
        self.roll_center.map(|(y, _)| y)
    }

    /// ψ = β_left − β_right, the anti-roll bar's twist, rad: each lever's angle from design in its
    /// own (mirrored) sense, the right one the left corner's β at the right wheel's unmirrored pose,
    /// so heave (both sides at the same travel and rack 0) twists nothing. `None` without a bar.
    pub fn arb_twist(&self) -> Option<Real> {
        let beta = |p: &Pose| p.actuation.and_then(|a| a.bar).map(|b| b.lever);
        Some(beta(&self.left)? - beta(&self.right_unmirrored)?)
    }

    /// The ground normal n = (0, sin φ, cos φ).
    pub fn ground_normal(&self) -> Vector3 {
        let r = rad(self.roll_deg);
        Vector3::new(0.0, r.sin(), r.cos())
    }

    /// The same point seen from the other side: (φ, rack) ↦ (−φ, −rack).
    fn swapped(&self) -> RollPoint {
        let flip = |p: Point3| mirror_y(p);
        RollPoint {
            roll_deg: -self.roll_deg,
            rack_mm: -self.rack_mm,
            travel_left_mm: self.travel_right_mm,
            travel_right_mm: self.travel_left_mm,
            camber_ground_left_deg: self.camber_ground_right_deg,
            camber_ground_right_deg: self.camber_ground_left_deg,
            toe_left_deg: self.toe_right_deg,
            toe_right_deg: self.toe_left_deg,
            roll_steer_deg: -self.roll_steer_deg,
            roll_center: self.roll_center.map(|(y, z)| (-y, z)),
            roll_center_height_mm: self.roll_center_height_mm,
            track_mm: self.track_mm,
            roll_camber_left_deg_per_deg: -self.roll_camber_right_deg_per_deg,
            roll_camber_right_deg_per_deg: -self.roll_camber_left_deg_per_deg,
            roll_steer_deg_per_deg: self.roll_steer_deg_per_deg,
            // ψ changes sign with the sides, and so does φ.
            arb_twist_per_roll: self.arb_twist_per_roll,
            left: self.right_unmirrored,
            right_unmirrored: self.left,
            contact_left: flip(self.contact_right),
            contact_right: flip(self.contact_left),
        }
    }
}

/// Two lines in the front view are parallel when the sine of the angle between them is below this:
/// they would meet some 10¹² mm away, where no number means anything. The velocities come from the
/// closed form to about 1e-12 relative, so a real intersection is never taken for parallel lines.
const PARALLEL: Real = 1e-9;

/// d/dφ of the two ground cambers and of roll steer (deg/deg), and of the bar's twist (rad/rad =
/// deg/deg) where the axle has a bar.
type RollRates = ((Real, Real, Real), Option<Real>);

/// The s step (mm) of the d/dφ differences: the fourth-order truncation (h/L)⁴ with L ~ 100 mm and
/// the rounding (1e-14 / h) are both far below 1e-9 relative.
const H_S: Real = 0.05;

impl Corner {
    /// The axle in roll at `rack` (the right wheel at −rack): see [`RollSlice`].
    pub fn roll_at_rack(&self, rack: Real) -> Result<RollSlice<'_>, PoseError> {
        let left = self.at_rack(rack)?;
        let right = self.at_rack(-rack)?;
        let (lmin, lmax) = left.travel_range();
        let (rmin, rmax) = right.travel_range();
        Ok(RollSlice { corner: self, rack, left, right, s_min: (-lmax).max(rmin), s_max: (-lmin).min(rmax) })
    }

    /// Every docs/roll.md quantity at roll angle `roll_deg` and `rack`.
    pub fn roll_point(&self, roll_deg: Real, rack: Real) -> Result<RollPoint, RollError> {
        if !roll_deg.is_finite() {
            return Err(RollError::NotFinite);
        }
        let slice = self.roll_at_rack(rack)?;
        if roll_deg < 0.0 || (roll_deg == 0.0 && rack < 0.0) {
            // Solve the mirror image and swap the sides: φ ↦ −φ then swaps them exactly. The error,
            // though, is reported for the request as given.
            return match self.roll_at_rack(-rack)?.point(-roll_deg) {
                Ok(p) => Ok(p.swapped()),
                Err(RollError::Roll { .. }) => Err(slice.range_error(roll_deg)),
                Err(e) => Err(e),
            };
        }
        slice.point(roll_deg + 0.0)
    }
}

impl RollSlice<'_> {
    /// The reachable s interval (mm): left travel −s and right travel +s both within reach.
    pub fn s_range(&self) -> (Real, Real) {
        (self.s_min, self.s_max)
    }

    /// The reachable roll range (min, max), degrees.
    pub fn roll_range_deg(&self) -> Result<(Real, Real), PoseError> {
        let a = deg(self.sides(self.s_min)?.roll);
        let b = deg(self.sides(self.s_max)?.roll);
        Ok((a.min(b), a.max(b)))
    }

    fn range_error(&self, roll_deg: Real) -> RollError {
        match self.roll_range_deg() {
            Ok((min_deg, max_deg)) => RollError::Roll { roll_deg, rack: self.rack, min_deg, max_deg, s_min: self.s_min, s_max: self.s_max },
            Err(e) => e.into(),
        }
    }

    fn sides(&self, s: Real) -> Result<Sides, PoseError> {
        let left = self.left.pose_at_travel(-s)?;
        let right = self.right.pose_at_travel(s)?;
        Ok(Sides::new(self.corner, left, right))
    }

    /// s (mm) at roll angle `roll_deg`, by Brent's method on φ(s) − φ, to full precision.
    pub fn solve_s(&self, roll_deg: Real) -> Result<Real, RollError> {
        let target = rad(roll_deg);
        let f = |s: Real| self.sides(s).map(|x| x.roll - target);
        if self.s_min <= 0.0 && 0.0 <= self.s_max {
            let f0 = f(0.0)?;
            if f0 == 0.0 {
                return Ok(0.0);
            }
        }
        let (fa, fb) = (f(self.s_min)?, f(self.s_max)?);
        if fa == 0.0 {
            return Ok(self.s_min);
        }
        if fb == 0.0 {
            return Ok(self.s_max);
        }
        if fa.signum() == fb.signum() {
            return Err(self.range_error(roll_deg));
        }
        Ok(brent(self.s_min, self.s_max, fa, fb, f)?)
    }

    /// Every docs/roll.md quantity at roll angle `roll_deg`.
    pub fn point(&self, roll_deg: Real) -> Result<RollPoint, RollError> {
        let s = self.solve_s(roll_deg)?;
        let x = self.sides(s)?;
        let (camber_l, camber_r, steer) = x.angles();
        let n = Vector3::new(0.0, x.roll.sin(), x.roll.cos());
        let roll_center = self.roll_center(&x);
        let ((dl, dr, ds), twist) = match self.exact_coefficients(&x) {
            Some(c) => c,
            None => self.coefficients(s)?,
        };
        Ok(RollPoint {
            roll_deg,
            rack_mm: self.rack,
            travel_left_mm: -s + 0.0,
            travel_right_mm: s,
            camber_ground_left_deg: camber_l,
            camber_ground_right_deg: camber_r,
            toe_left_deg: toe_deg(&x.left.spin_axis),
            toe_right_deg: toe_deg(&x.right_unmirrored.spin_axis),
            roll_steer_deg: steer,
            roll_center,
            roll_center_height_mm: roll_center.map(|(y, z)| (y - x.contact_left.y) * n.y + (z - x.contact_left.z) * n.z),
            track_mm: (x.contact_left - x.contact_right).norm(),
            roll_camber_left_deg_per_deg: dl,
            roll_camber_right_deg_per_deg: dr,
            roll_steer_deg_per_deg: ds,
            arb_twist_per_roll: twist,
            left: x.left,
            right_unmirrored: x.right_unmirrored,
            contact_left: x.contact_left,
            contact_right: x.contact_right,
        })
    }

    /// The two sides' front-view lines through C ⟂ (v_y, v_z) meet at RC; `None` when parallel.
    fn roll_center(&self, x: &Sides) -> Option<(Real, Real)> {
        let vl = self.corner.contact_velocity(&x.left)?;
        let vr = mirror_y_vec(self.corner.contact_velocity(&x.right_unmirrored)?);
        let (cl, cr) = (x.contact_left, x.contact_right);
        // vL·(X − CL) = 0 and vR·(X − CR) = 0 in (y, z), by Cramer's rule.
        let det = vl.y * vr.z - vl.z * vr.y;
        let scale = vl.y.hypot(vl.z) * vr.y.hypot(vr.z);
        if !det.is_finite() || det.abs() <= PARALLEL * scale {
            return None;
        }
        let bl = vl.y * cl.y + vl.z * cl.z;
        let br = vr.y * cr.y + vr.z * cr.z;
        Some(((bl * vr.z - vl.z * br) / det, (vl.y * br - vr.y * bl) / det))
    }

    /// d/dφ of the two ground cambers and of roll steer (deg/deg) at the two sides `x`, exact: the
    /// ratio of their rates along s to φ's, from the corner's exact travel rates
    /// (src/kinematics/velocity.rs) — the left corner moves at −1 mm of travel per mm of s, the
    /// right at +1. The contact point C = W − R·unit(ẑ − a a_z) moves at v_W − R·(g′ − ĝ(ĝ·g′))/|g|,
    /// g = ẑ − a a_z, g′ = −(a′ a_z + a a′_z); φ = atan2(Δz, Δy) then turns at
    /// (Δy Δz′ − Δz Δy′)/(Δy² + Δz²); a ground camber −asin(a·n), n = (0, sin φ, cos φ), at
    /// −(a′·n + a·n′)/√(1 − (a·n)²). `None` where the travel does not drive a side (a turning point
    /// of its travel: the differences of [`RollSlice::coefficients`] are used there).
    ///
    /// With a bar, dψ/dφ too: ψ = β_L − β_R moves at (−β'_L − β'_R)/(dφ/ds), β' the lever's exact
    /// rate per mm of travel (`super::arb`).
    fn exact_coefficients(&self, x: &Sides) -> Option<RollRates> {
        let radius = self.corner.radius;
        // (C, dC/ds, a, da/ds) of one wheel, unmirrored, for travel moving at `dir` per unit s.
        let side = |p: &Pose, dir: Real| {
            let r = self.corner.rates(p)?.travel;
            let a = p.spin_axis.into_inner();
            let da = r.direction(&a) * dir;
            let g = Vector3::z() - a * a.z;
            let gn = g.norm();
            let gu = g / gn;
            let dg = -(da * a.z + a * da.z);
            let dc = r.point(p.wheel_center) * dir - (dg - gu * gu.dot(&dg)) * (radius / gn);
            Some((dc, a, da))
        };
        let (dcl, al, dal) = side(&x.left, -1.0)?;
        let (dcr_u, ar_u, dar_u) = side(&x.right_unmirrored, 1.0)?;
        let dcr = mirror_y_vec(dcr_u);
        let (ar, dar) = (mirror_y_vec(ar_u), mirror_y_vec(dar_u));
        let (cl, cr) = (x.contact_left, x.contact_right);
        let (dz, dy) = (cr.z - cl.z, cl.y - cr.y);
        let (ddz, ddy) = (dcr.z - dcl.z, dcl.y - dcr.y);
        let dphi = (dy * ddz - dz * ddy) / (dy * dy + dz * dz);
        let n = Vector3::new(0.0, x.roll.sin(), x.roll.cos());
        let dn = Vector3::new(0.0, x.roll.cos(), -x.roll.sin()) * dphi;
        let camber_rate = |a: &Vector3, da: &Vector3| {
            let an = a.dot(&n);
            -(da.dot(&n) + a.dot(&dn)) / (1.0 - an * an).sqrt()
        };
        let toe_rate = |a: &Vector3, da: &Vector3| (a.y * da.x - a.x * da.y) / (a.x * a.x + a.y * a.y);
        let steer = 0.5 * (toe_rate(&ar_u, &dar_u) - toe_rate(&al, &dal));
        let c = (camber_rate(&al, &dal) / dphi, camber_rate(&ar, &dar) / dphi, steer / dphi);
        let twist = match (self.corner.bar_lever(&x.left), self.corner.bar_lever(&x.right_unmirrored)) {
            (Some(l), Some(r)) => Some((-l.lever_rate - r.lever_rate) / dphi),
            _ => None,
        };
        let finite = c.0.is_finite() && c.1.is_finite() && c.2.is_finite() && twist.is_none_or(Real::is_finite);
        finite.then_some((c, twist))
    }

    /// d/dφ of the two ground cambers and of roll steer (deg/deg) at s, and of the bar's twist
    /// (with a bar), by differences in s.
    ///
    /// The central stencil sums differences q(s + oh) − q(s − oh): at the self-mirrored point
    /// (s = 0, rack 0) the left coefficient is then exactly minus the right one.
    fn coefficients(&self, s: Real) -> Result<RollRates, PoseError> {
        const CENTRAL: [(Real, Real); 2] = [(1.0, 8.0 / 12.0), (2.0, -1.0 / 12.0)];
        const FORWARD: [(Real, Real); 3] = [(0.0, -1.5), (1.0, 2.0), (2.0, -0.5)];
        const BACKWARD: [(Real, Real); 3] = [(0.0, 1.5), (-1.0, -2.0), (-2.0, 0.5)];
        let inside = |o: Real| (self.s_min..=self.s_max).contains(&(s + o * H_S));
        let q = |o: Real| {
            self.sides(s + o * H_S).map(|x| {
                let (l, r, st) = x.angles();
                let beta = |p: &Pose| p.actuation.and_then(|a| a.bar).map_or(0.0, |b| deg(b.lever));
                [deg(x.roll), l, r, st, beta(&x.left) - beta(&x.right_unmirrored)]
            })
        };
        let mut d = [0.0; 5];
        if inside(-2.0) && inside(2.0) {
            for (o, w) in CENTRAL {
                let (p, m) = (q(o)?, q(-o)?);
                for i in 0..5 {
                    d[i] += w * (p[i] - m[i]);
                }
            }
        } else {
            let scheme = if inside(2.0) { &FORWARD } else { &BACKWARD };
            for &(o, w) in scheme {
                let v = q(o)?;
                for i in 0..5 {
                    d[i] += w * v[i];
                }
            }
        }
        let twist = self.corner.bar().is_some().then(|| d[4] / d[0]);
        Ok(((d[1] / d[0], d[2] / d[0], d[3] / d[0]), twist))
    }
}
