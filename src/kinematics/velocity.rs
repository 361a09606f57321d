//! Exact first-order rates of the corner: the velocity analysis of the closed form's four-bar.
//!
//! Differentiating the constraints the closed form solves (the implicit-function theorem on the
//! same `A cos + B sin + C = 0` equations, written as the linkage's velocity equations) gives the
//! rates without re-solving a single pose. With the lower arm turning at λ' about its pivot axis
//! x̂_D, the upper at τ' about x̂_U and the knuckle at angular velocity ω:
//!
//! - KD moves at `t_D λ'`, `t_D = x̂_D × (KD − O_D)`; KU at `t_U τ'`, `t_U = x̂_U × (KU − O_U)`;
//! - KU is on the knuckle: `t_U τ' = t_D λ' + ω × (KU − KD)` (three equations; their component
//!   along the kingpin is d(|KU − KD|²)/dt = 0, docs/method.md eq. 3.6 differentiated: τ' = −(A'cos τ + B'sin τ
//!   + C')/(−A sin τ + B cos τ) in the seed's terms);
//! - the tie rod keeps its length: `(WCT − RAT)·(v_WCT − v_RAT) = 0`, with
//!   `v_WCT = t_D λ' + ω × (WCT − KD)` and `v_RAT = ŷ·rack'` (docs/method.md eq. 3.17 differentiated, which fixes
//!   ρ', the knuckle's turn about the kingpin);
//! - and the input: wheel travel `ẑ·v_W = 1` with the rack held, or rack' = 1 with the travel held
//!   (`ẑ·v_W = 0`).
//!
//! Five linear equations in (λ', τ', ω), the same matrix for both inputs. Every point P fixed to the
//! knuckle then moves at `v_KD + ω × (P − KD)` and every knuckle direction a at `ω × a`: exact to
//! round-off, and finite wherever travel and rack drive the linkage (including the τ four-bar's
//! dead centre, where λ' = 0 and dτ/dλ alone would be infinite).

use super::corner::{Corner, Pose};
use crate::math::{Point3, Real, Vector3};
use nalgebra::{Matrix5, Vector5};

/// The rates of a pose per unit of one input (per mm of travel with the rack held, or per mm of
/// rack with the travel held).
#[derive(Debug, Clone, Copy)]
pub struct Rates {
    /// dλ, rad per unit input.
    pub lambda: Real,
    /// dτ, rad per unit input.
    pub tau: Real,
    /// The knuckle's angular velocity, rad per unit input.
    pub omega: Vector3,
    /// KD's velocity, mm per unit input.
    pub lower_ball: Vector3,
    /// KD at the pose (the reference point of [`Rates::point`]).
    kd: Point3,
}

impl Rates {
    /// The velocity of the knuckle point that is at `p` in the pose.
    pub fn point(&self, p: Point3) -> Vector3 {
        self.lower_ball + self.omega.cross(&(p - self.kd))
    }

    /// The rate of a direction fixed to the knuckle that is `a` in the pose.
    pub fn direction(&self, a: &Vector3) -> Vector3 {
        self.omega.cross(a)
    }
}

/// The two rates of a pose: along the travel (rack held) and along the rack (travel held).
#[derive(Debug, Clone, Copy)]
pub struct PoseRates {
    pub travel: Rates,
    pub rack: Rates,
}

/// d/dt of toe = atan2(a_x, a_y), degrees per unit input.
pub fn toe_rate_deg(a: &Vector3, da: &Vector3) -> Real {
    ((a.y * da.x - a.x * da.y) / (a.x * a.x + a.y * a.y)).to_degrees()
}

/// d/dt of camber = −asin(a_z), degrees per unit input.
pub fn camber_rate_deg(a: &Vector3, da: &Vector3) -> Real {
    (-da.z / (1.0 - a.z * a.z).sqrt()).to_degrees()
}

/// u × ω as a matrix acting on ω.
fn cross_matrix_rows(u: &Vector3) -> [[Real; 3]; 3] {
    [[0.0, -u.z, u.y], [u.z, 0.0, -u.x], [-u.y, u.x, 0.0]]
}

/// The second derivatives of a pose along the rack with the travel held: the acceleration
/// analysis, the velocity equations differentiated once more along the motion (see
/// [`Corner::rates_along_rack`]).
#[derive(Debug, Clone, Copy)]
pub struct RackCurvature {
    /// d²λ/drack², rad/mm².
    pub lambda: Real,
    /// d²τ/drack², rad/mm².
    pub tau: Real,
    /// dω/drack, rad/mm²: the knuckle's angular acceleration along the rack.
    pub omega: Vector3,
}

/// d²/dt² of toe = atan2(a_x, a_y), degrees per unit input², from the direction's first and
/// second rates.
pub fn toe_curvature_deg(a: &Vector3, da: &Vector3, dda: &Vector3) -> Real {
    let n = a.y * da.x - a.x * da.y;
    let d = a.x * a.x + a.y * a.y;
    let dn = a.y * dda.x - a.x * dda.y;
    let dd = 2.0 * (a.x * da.x + a.y * da.y);
    ((dn * d - n * dd) / (d * d)).to_degrees()
}

/// The five velocity equations of a pose (module docs), factored once for every input.
struct VelocitySystem {
    lu: nalgebra::LU<Real, nalgebra::U5, nalgebra::U5>,
    kd: Point3,
    /// x̂_D, x̂_U: the pivot axes.
    x_d: Vector3,
    x_u: Vector3,
    t_d: Vector3,
    t_u: Vector3,
    /// WCT − KD, WCT − RAT, W − KD.
    r: Vector3,
    w: Vector3,
    wc: Vector3,
}

impl VelocitySystem {
    /// The rates along the travel (rack held) and along the rack (travel held).
    fn pose_rates(&self) -> Option<PoseRates> {
        let travel = self.solve(Vector5::new(0.0, 0.0, 0.0, 0.0, 1.0))?;
        let rack = self.solve(Vector5::new(0.0, 0.0, 0.0, self.w.y, 0.0))?;
        Some(PoseRates { travel, rack })
    }

    fn solve(&self, b: Vector5<Real>) -> Option<Rates> {
        let x = self.lu.solve(&b)?;
        x.iter().all(|v| v.is_finite()).then(|| Rates {
            lambda: x[0],
            tau: x[1],
            omega: Vector3::new(x[2], x[3], x[4]),
            lower_ball: self.t_d * x[0],
            kd: self.kd,
        })
    }
}

impl Corner {
    fn velocity_system(&self, pose: &Pose) -> VelocitySystem {
        let (upper, lower) = self.arm_frames();
        let kd = pose.lower_ball;
        let x_d: Vector3 = lower.axes.column(0).into_owned();
        let x_u: Vector3 = upper.axes.column(0).into_owned();
        let t_d = x_d.cross(&(kd - lower.origin));
        let t_u = x_u.cross(&(pose.upper_ball - upper.origin));
        let u = pose.upper_ball - kd;
        let r = pose.tie_rod_outer - kd;
        let w = pose.tie_rod_outer - pose.tie_rod_inner;
        let wc = pose.wheel_center - kd;
        let mut m = Matrix5::<Real>::zeros();
        // t_U τ' − t_D λ' + u × ω = 0.
        let ux = cross_matrix_rows(&u);
        for i in 0..3 {
            m[(i, 0)] = -t_d[i];
            m[(i, 1)] = t_u[i];
            for j in 0..3 {
                m[(i, 2 + j)] = ux[i][j];
            }
        }
        // (w·t_D) λ' + (r × w)·ω = w·v_RAT.
        let rw = r.cross(&w);
        m[(3, 0)] = w.dot(&t_d);
        // ẑ·v_W = (t_D)_z λ' + (wc × ẑ)·ω.
        let wz = wc.cross(&Vector3::z());
        m[(4, 0)] = t_d.z;
        for j in 0..3 {
            m[(3, 2 + j)] = rw[j];
            m[(4, 2 + j)] = wz[j];
        }
        VelocitySystem { lu: m.lu(), kd, x_d, x_u, t_d, t_u, r, w, wc }
    }

    /// The exact rates of `pose` (see the module docs); `None` where the velocity equations are
    /// singular (travel or rack does not drive the linkage there: a turning point of the travel).
    pub fn rates(&self, pose: &Pose) -> Option<PoseRates> {
        self.velocity_system(pose).pose_rates()
    }

    /// The rates of `pose` and its second derivatives along the rack (travel held), exact.
    ///
    /// Differentiating the velocity equations once more along the motion (rack'' = 0, and the
    /// travel held, so ẑ·a_W = 0) gives the same matrix acting on (λ'', τ'', ω'), with the terms
    /// quadratic in the rates on the right: with v_KD = t_D λ', v_KU = t_U τ', t_D' = x̂_D × v_KD,
    /// t_U' = x̂_U × v_KU and every knuckle vector e turning as e' = ω × e (plus the rack's ŷ for
    /// WCT − RAT),
    /// - `t_U τ'' − t_D λ'' + u × ω' = −(t_U' τ' − t_D' λ' + (ω × u) × ω)`,
    /// - `(w·t_D) λ'' + (r × w)·ω' = −|w'|² − w·(t_D' λ' + ω × (ω × r))`, w' = v_KD + ω × r − ŷ,
    /// - `(t_D)_z λ'' + (wc × ẑ)·ω' = −ẑ·(t_D' λ' + ω × (ω × wc))`.
    ///
    /// A knuckle direction a then has a'' = ω' × a + ω × (ω × a).
    pub fn rates_along_rack(&self, pose: &Pose) -> Option<(PoseRates, RackCurvature)> {
        let sys = self.velocity_system(pose);
        let rates = sys.pose_rates()?;
        let (dl, dt, om) = (rates.rack.lambda, rates.rack.tau, rates.rack.omega);
        let v_kd = sys.t_d * dl;
        let v_ku = sys.t_u * dt;
        let dt_d = sys.x_d.cross(&v_kd);
        let dt_u = sys.x_u.cross(&v_ku);
        let du = v_ku - v_kd;
        let q = -(dt_u * dt - dt_d * dl + du.cross(&om));
        let dw = v_kd + om.cross(&sys.r) - Vector3::y();
        let q3 = -dw.norm_squared() - sys.w.dot(&(dt_d * dl + om.cross(&om.cross(&sys.r))));
        let q4 = -(dt_d * dl + om.cross(&om.cross(&sys.wc))).z;
        let x = sys.lu.solve(&Vector5::new(q.x, q.y, q.z, q3, q4))?;
        let curvature = RackCurvature { lambda: x[0], tau: x[1], omega: Vector3::new(x[2], x[3], x[4]) };
        (x.iter().all(|v| v.is_finite())).then_some((rates, curvature))
    }
}

impl RackCurvature {
    /// The second derivative along the rack of a knuckle direction that is `a` in the pose, whose
    /// rates along the rack are `rates`.
    pub fn direction(&self, rates: &Rates, a: &Vector3) -> Vector3 {
        self.omega.cross(a) + rates.omega.cross(&rates.omega.cross(a))
    }
}
