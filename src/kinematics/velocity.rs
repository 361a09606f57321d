//! Exact first-order rates of the corner: the velocity analysis of the closed form's four-bar.
//!
//! Differentiating the constraints the closed form solves (the implicit-function theorem on the
//! same `A cos + B sin + C = 0` equations, written as the linkage's velocity equations) gives the
//! rates without re-solving a single pose. With the lower arm turning at λ' about its pivot axis
//! x̂_D, the upper at τ' about x̂_U and the knuckle at angular velocity ω:
//!
//! - KD moves at `t_D λ'`, `t_D = x̂_D × (KD − O_D)`; KU at `t_U τ'`, `t_U = x̂_U × (KU − O_U)`;
//! - KU is on the knuckle: `t_U τ' = t_D λ' + ω × (KU − KD)` (three equations; their component
//!   along the kingpin is d(|KU − KD|²)/dt = 0, eq. 3.6 differentiated: τ' = −(A'cos τ + B'sin τ
//!   + C')/(−A sin τ + B cos τ) in the seed's terms);
//! - the tie rod keeps its length: `(WCT − RAT)·(v_WCT − v_RAT) = 0`, with
//!   `v_WCT = t_D λ' + ω × (WCT − KD)` and `v_RAT = ŷ·rack'` (eq. 3.17 differentiated, which fixes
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

impl Corner {
    /// The exact rates of `pose` (see the module docs); `None` where the velocity equations are
    /// singular (travel or rack does not drive the linkage there: a turning point of the travel).
    pub fn rates(&self, pose: &Pose) -> Option<PoseRates> {
        let (upper, lower) = self.arm_frames();
        let kd = pose.lower_ball;
        let t_d = lower.axes.column(0).cross(&(kd - lower.origin));
        let t_u = upper.axes.column(0).cross(&(pose.upper_ball - upper.origin));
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
        let lu = m.lu();
        let solve = |b: Vector5<Real>| {
            let x = lu.solve(&b)?;
            x.iter().all(|v| v.is_finite()).then(|| Rates {
                lambda: x[0],
                tau: x[1],
                omega: Vector3::new(x[2], x[3], x[4]),
                lower_ball: t_d * x[0],
                kd,
            })
        };
        let travel = solve(Vector5::new(0.0, 0.0, 0.0, 0.0, 1.0))?;
        let rack = solve(Vector5::new(0.0, 0.0, 0.0, w.y, 0.0))?;
        Some(PoseRates { travel, rack })
    }
}
