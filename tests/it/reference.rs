//! Independent numerical reference solver for the SLA double-wishbone corner.
//!
//! This module deliberately shares nothing with the product's closed form: it uses only `std`,
//! its own `[f64; 3]` vector maths, and solves the linkage by Newton's method on the link-length
//! constraints, continuing from the design pose so that it stays on the assembled branch.
//!
//! Formulation. The knuckle (with the wheel) is one rigid body; its pose is `X = R·X0 + t` for
//! every knuckle point `X0` at design (upper ball KU, lower ball KD, tie-rod outer WCT, wheel
//! centre W, and the spin axis `a = R·a0`).  Six unknowns (the rotation and the translation), six
//! equations:
//!   |KU−UF| = L1, |KU−UR| = L2, |KD−DF| = L3, |KD−DR| = L4, |WCT−RAT(rack)| = L5,
//!   W_z − W_z(design) = travel.
//! The three knuckle distances |KU−KD|, |WCT−KU|, |WCT−KD| are then constant by construction
//! (R is kept orthonormal to round-off), and `link_lengths` checks all eight.
//! Newton steps are small rotations (Rodrigues) plus translations, with an analytic Jacobian.
//!
//! Derivatives with respect to travel and rack (gains, roll centre, anti-dive/squat, steer ratio)
//! come from the implicit-function theorem on the same Jacobian: the knuckle's twist per unit
//! travel (or rack) solves `J·ẋ = −∂F/∂parameter`; the velocity of a knuckle-fixed point P is then
//! `ω × (P − o) + u`.  The tests below check these against Richardson-extrapolated central
//! differences of the solver's poses.
#![allow(dead_code)]

use std::collections::BTreeMap;

pub type V3 = [f64; 3];
pub type M3 = [[f64; 3]; 3];

// ----------------------------------------------------------------------------------------------
// Vector maths
// ----------------------------------------------------------------------------------------------

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
pub(crate) fn unit(a: V3) -> V3 {
    scale(a, 1.0 / norm(a))
}
fn dist(a: V3, b: V3) -> f64 {
    norm(sub(a, b))
}
pub(crate) fn mat_vec(m: &M3, v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
fn transpose(m: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = m[j][i];
        }
    }
    r
}
fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}
const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
const ZHAT: V3 = [0.0, 0.0, 1.0];
const XHAT: V3 = [1.0, 0.0, 0.0];
const YHAT: V3 = [0.0, 1.0, 0.0];

/// Rotation matrix exp([w]×) (Rodrigues), exact for any |w|.
fn rodrigues(w: V3) -> M3 {
    let th = norm(w);
    let (s, c1) = if th < 1e-8 {
        // sin(th)/th and (1−cos th)/th² by their series
        (1.0 - th * th / 6.0, 0.5 - th * th / 24.0)
    } else {
        (th.sin() / th, (1.0 - th.cos()) / (th * th))
    };
    let k: M3 = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let k2 = mat_mul(&k, &k);
    let mut r = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] += s * k[i][j] + c1 * k2[i][j];
        }
    }
    r
}

/// Re-orthonormalise a rotation matrix (rows), Gram–Schmidt.
fn orthonormalise(m: &M3) -> M3 {
    let r0 = unit(m[0]);
    let r1 = unit(sub(m[1], scale(r0, dot(r0, m[1]))));
    let r2 = cross(r0, r1);
    [r0, r1, r2]
}

/// Dense solve with partial pivoting; None when (numerically) singular.
// Gaussian elimination reads row `col` while it writes row `r`: indices say that plainly; and
// `!(amax > 0.0)` is meant to catch a NaN pivot too.
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
fn solve_n<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    let mut amax = 0.0f64;
    for row in a.iter() {
        for v in row.iter() {
            amax = amax.max(v.abs());
        }
    }
    if !(amax > 0.0) || !amax.is_finite() {
        return None;
    }
    for col in 0..N {
        let mut p = col;
        for r in col + 1..N {
            if a[r][col].abs() > a[p][col].abs() {
                p = r;
            }
        }
        if a[p][col].abs() <= 1e-13 * amax {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        for r in col + 1..N {
            let f = a[r][col] / a[col][col];
            if f != 0.0 {
                for c in col..N {
                    a[r][c] -= f * a[col][c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        let mut s = b[i];
        for j in i + 1..N {
            s -= a[i][j] * x[j];
        }
        x[i] = s / a[i][i];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

// ----------------------------------------------------------------------------------------------
// Public data
// ----------------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
pub struct RefVehicle {
    pub wheelbase: f64,
    pub cg_height: f64,
    pub brake_front_fraction: f64,
    /// The front axle's share of the drive force, where the design gives it (anti-lift).
    pub drive_front_fraction: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct RefDesign {
    pub front: bool,
    pub upper_front: [f64; 3],
    pub upper_rear: [f64; 3],
    pub upper_ball: [f64; 3],
    pub lower_front: [f64; 3],
    pub lower_rear: [f64; 3],
    pub lower_ball: [f64; 3],
    pub tie_rod_inner: [f64; 3],
    pub tie_rod_outer: [f64; 3],
    pub wheel_center: [f64; 3],
    pub radius: f64,
    /// `packaging.rim_inner_diameter`, when the design has one: toe_mm's D.
    pub rim_diameter: Option<f64>,
    pub camber_deg: f64,
    pub toe_deg: f64,
    pub vehicle: Option<RefVehicle>,
}

/// One solved pose.  Knuckle points: `X = rotation · X(design) + translation`.
#[derive(Clone, Debug)]
pub struct RefPose {
    pub travel: f64,
    pub rack: f64,
    pub upper_ball: [f64; 3],
    pub lower_ball: [f64; 3],
    pub tie_rod_inner: [f64; 3],
    pub tie_rod_outer: [f64; 3],
    pub wheel_center: [f64; 3],
    pub spin_axis: [f64; 3],
    /// Knuckle rotation from design (rows of the matrix).
    pub rotation: [[f64; 3]; 3],
    /// Knuckle translation from design.
    pub translation: [f64; 3],
    /// Chassis points (copied so that `link_lengths` needs only the pose).
    pub upper_front: [f64; 3],
    pub upper_rear: [f64; 3],
    pub lower_front: [f64; 3],
    pub lower_rear: [f64; 3],
    /// Max |residual| of the six equations at convergence (mm).
    pub residual: f64,
}

impl RefPose {
    /// Where the knuckle point that is at `p_design` at design sits in this pose.
    pub fn map_design_point(&self, p_design: [f64; 3]) -> [f64; 3] {
        add(mat_vec(&self.rotation, p_design), self.translation)
    }
    /// The design position of the knuckle-fixed point that sits at `p` in this pose.
    pub fn to_design_point(&self, p: [f64; 3]) -> [f64; 3] {
        mat_vec(&transpose(&self.rotation), sub(p, self.translation))
    }
}

/// The sample design of docs/design-file.md (front left, with vehicle).
pub fn sample_design() -> RefDesign {
    RefDesign {
        front: true,
        upper_front: [130.0, 250.0, 300.0],
        upper_rear: [-130.0, 250.0, 310.0],
        upper_ball: [-10.0, 545.0, 340.0],
        lower_front: [150.0, 200.0, 110.0],
        lower_rear: [-150.0, 200.0, 120.0],
        lower_ball: [0.0, 565.0, 120.0],
        tie_rod_inner: [-60.0, 210.0, 140.0],
        tie_rod_outer: [-70.0, 555.0, 150.0],
        wheel_center: [0.0, 600.0, 228.0],
        radius: 228.0,
        rim_diameter: None,
        camber_deg: -1.5,
        toe_deg: 0.0,
        vehicle: Some(RefVehicle { wheelbase: 1550.0, cg_height: 280.0, brake_front_fraction: 0.65, drive_front_fraction: None }),
    }
}

/// Design spin axis from the static camber and toe.
pub fn design_spin_axis(d: &RefDesign) -> [f64; 3] {
    let c = d.camber_deg.to_radians();
    let t = d.toe_deg.to_radians();
    [c.cos() * t.sin(), c.cos() * t.cos(), -c.sin()]
}

/// The design pose (identity motion).
pub fn design_pose(d: &RefDesign) -> RefPose {
    make_pose(d, &IDENTITY, [0.0; 3], 0.0, 0.0, 0.0)
}

fn rat(d: &RefDesign, rack: f64) -> V3 {
    add(d.tie_rod_inner, scale(YHAT, rack))
}

fn make_pose(d: &RefDesign, r: &M3, t: V3, travel: f64, rack: f64, residual: f64) -> RefPose {
    let m = |p: V3| add(mat_vec(r, p), t);
    RefPose {
        travel,
        rack,
        upper_ball: m(d.upper_ball),
        lower_ball: m(d.lower_ball),
        tie_rod_inner: rat(d, rack),
        tie_rod_outer: m(d.tie_rod_outer),
        wheel_center: m(d.wheel_center),
        spin_axis: mat_vec(r, design_spin_axis(d)),
        rotation: *r,
        translation: t,
        upper_front: d.upper_front,
        upper_rear: d.upper_rear,
        lower_front: d.lower_front,
        lower_rear: d.lower_rear,
        residual,
    }
}

/// Link lengths of a pose, in this order:
/// [UF–KU, UR–KU, DF–KD, DR–KD, RAT–WCT, KU–KD, WCT–KU, WCT–KD].
pub fn link_lengths(p: &RefPose) -> [f64; 8] {
    [
        dist(p.upper_front, p.upper_ball),
        dist(p.upper_rear, p.upper_ball),
        dist(p.lower_front, p.lower_ball),
        dist(p.lower_rear, p.lower_ball),
        dist(p.tie_rod_inner, p.tie_rod_outer),
        dist(p.upper_ball, p.lower_ball),
        dist(p.tie_rod_outer, p.upper_ball),
        dist(p.tie_rod_outer, p.lower_ball),
    ]
}

// ----------------------------------------------------------------------------------------------
// Constraints, Jacobian, Newton
// ----------------------------------------------------------------------------------------------

/// (chassis point, knuckle design point) for the five links; the tie rod's chassis end moves with rack.
fn links(d: &RefDesign, rack: f64) -> [(V3, V3); 5] {
    [
        (d.upper_front, d.upper_ball),
        (d.upper_rear, d.upper_ball),
        (d.lower_front, d.lower_ball),
        (d.lower_rear, d.lower_ball),
        (rat(d, rack), d.tie_rod_outer),
    ]
}

fn design_lengths(d: &RefDesign) -> [f64; 5] {
    let l = links(d, 0.0);
    let mut out = [0.0; 5];
    for i in 0..5 {
        out[i] = dist(l[i].0, l[i].1);
    }
    out
}

fn residual6(d: &RefDesign, r: &M3, t: V3, travel: f64, rack: f64) -> [f64; 6] {
    let l = links(d, rack);
    let len0 = design_lengths(d);
    let mut f = [0.0; 6];
    for i in 0..5 {
        let x = add(mat_vec(r, l[i].1), t);
        f[i] = dist(x, l[i].0) - len0[i];
    }
    let w = add(mat_vec(r, d.wheel_center), t);
    f[5] = w[2] - d.wheel_center[2] - travel;
    f
}

/// Jacobian of `residual6` with respect to the twist (ω, u) about the reference point `o`:
/// a knuckle point X moves by ω × (X − o) + u.
fn jacobian6(d: &RefDesign, r: &M3, t: V3, rack: f64, o: V3) -> [[f64; 6]; 6] {
    let l = links(d, rack);
    let mut j = [[0.0; 6]; 6];
    for i in 0..5 {
        let x = add(mat_vec(r, l[i].1), t);
        let e = unit(sub(x, l[i].0));
        let m = cross(sub(x, o), e);
        j[i] = [m[0], m[1], m[2], e[0], e[1], e[2]];
    }
    let w = add(mat_vec(r, d.wheel_center), t);
    let m = cross(sub(w, o), ZHAT);
    j[5] = [m[0], m[1], m[2], 0.0, 0.0, 1.0];
    j
}

fn inf_norm6(f: &[f64; 6]) -> f64 {
    f.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Newton from (r, t) to the pose at (travel, rack).  Returns (R, t, max |residual|).
// `!(fn_new < fn_)`: a NaN residual counts as no better.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn newton(d: &RefDesign, r0: &M3, t0: V3, travel: f64, rack: f64) -> Option<(M3, V3, f64)> {
    let mut r = *r0;
    let mut t = t0;
    let mut f = residual6(d, &r, t, travel, rack);
    let mut fn_ = inf_norm6(&f);
    for _ in 0..60 {
        if !fn_.is_finite() {
            return None;
        }
        if fn_ < 1e-13 {
            return Some((r, t, fn_));
        }
        let o = add(mat_vec(&r, d.wheel_center), t);
        let j = jacobian6(d, &r, t, rack, o);
        let rhs = [-f[0], -f[1], -f[2], -f[3], -f[4], -f[5]];
        let s = solve_n(j, rhs)?;
        let w = [s[0], s[1], s[2]];
        let u = [s[3], s[4], s[5]];
        if norm(w) > 0.35 || norm(u) > 150.0 {
            return None; // diverging: not a small correction any more
        }
        let e = rodrigues(w);
        let r_new = orthonormalise(&mat_mul(&e, &r));
        let t_new = add(add(mat_vec(&e, sub(t, o)), o), u);
        let f_new = residual6(d, &r_new, t_new, travel, rack);
        let fn_new = inf_norm6(&f_new);
        if fn_ < 1e-10 && !(fn_new < fn_) {
            // at the round-off floor: keep the better one
            return Some((r, t, fn_));
        }
        r = r_new;
        t = t_new;
        f = f_new;
        fn_ = fn_new;
    }
    if fn_ < 1e-10 {
        Some((r, t, fn_))
    } else {
        None
    }
}

/// One continuation step from `p` to (travel, rack), halving the step on failure.
fn step_to(d: &RefDesign, p: &RefPose, travel: f64, rack: f64, depth: u32) -> Option<RefPose> {
    let dt = travel - p.travel;
    let dr = rack - p.rack;
    let step = dt.abs().max(dr.abs());
    if let Some((r, t, res)) = newton(d, &p.rotation, p.translation, travel, rack) {
        let q = make_pose(d, &r, t, travel, rack, res);
        // branch guard: knuckle points must move by an amount commensurate with the step
        let moved = dist(q.upper_ball, p.upper_ball)
            .max(dist(q.lower_ball, p.lower_ball))
            .max(dist(q.tie_rod_outer, p.tie_rod_outer))
            .max(dist(q.wheel_center, p.wheel_center));
        if moved <= 20.0 * step + 1e-6 {
            return Some(q);
        }
    }
    if depth >= 10 {
        return None;
    }
    let mid = step_to(d, p, p.travel + 0.5 * dt, p.rack + 0.5 * dr, depth + 1)?;
    step_to(d, &mid, travel, rack, depth + 1)
}

/// Continue from an already solved pose `p` to (travel, rack) in steps of at most `max_step` mm.
pub fn solve_pose_from(d: &RefDesign, p: &RefPose, travel: f64, rack: f64) -> Option<RefPose> {
    if !travel.is_finite() || !rack.is_finite() || (!d.front && rack != 0.0) {
        return None;
    }
    const MAX_STEP: f64 = 2.5;
    let dt = travel - p.travel;
    let dr = rack - p.rack;
    let n = ((dt.abs().max(dr.abs()) / MAX_STEP).ceil() as usize).max(1);
    let mut cur = p.clone();
    for i in 1..=n {
        let f = i as f64 / n as f64;
        let (tt, rr) = if i == n { (travel, rack) } else { (p.travel + f * dt, p.rack + f * dr) };
        cur = step_to(d, &cur, tt, rr, 0)?;
    }
    Some(cur)
}

/// Newton on the link-length constraints: the pose with W_z − W_z(design) = travel_mm at the given
/// rack, on the branch continuous with the design (continuation from the design along the straight
/// path in (travel, rack), steps ≤ 2.5 mm, halved on failure).  None when it does not converge /
/// is unreachable (or rack ≠ 0 on a rear axle).
pub fn solve_pose(d: &RefDesign, travel_mm: f64, rack_mm: f64) -> Option<RefPose> {
    solve_pose_from(d, &design_pose(d), travel_mm, rack_mm)
}

/// Max |residual| (mm) of the six equations at a pose.
pub fn pose_residual(d: &RefDesign, p: &RefPose) -> f64 {
    inf_norm6(&residual6(d, &p.rotation, p.translation, p.travel, p.rack))
}

// ----------------------------------------------------------------------------------------------
// Rates (implicit-function theorem on the Jacobian)
// ----------------------------------------------------------------------------------------------

/// The knuckle's twist per unit of a parameter: a knuckle point X moves at ω × (X − o) + u.
#[derive(Clone, Copy, Debug)]
pub struct Twist {
    pub omega: [f64; 3],
    pub u: [f64; 3],
    pub o: [f64; 3],
}

impl Twist {
    pub fn velocity(&self, x: [f64; 3]) -> [f64; 3] {
        add(cross(self.omega, sub(x, self.o)), self.u)
    }
    pub fn axis_rate(&self, a: [f64; 3]) -> [f64; 3] {
        cross(self.omega, a)
    }
}

/// d(pose)/d(travel) at rack held.
pub fn twist_travel(d: &RefDesign, p: &RefPose) -> Option<Twist> {
    let o = p.wheel_center;
    let j = jacobian6(d, &p.rotation, p.translation, p.rack, o);
    let s = solve_n(j, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0])?;
    Some(Twist { omega: [s[0], s[1], s[2]], u: [s[3], s[4], s[5]], o })
}

/// d(pose)/d(rack) at travel held (front only).
pub fn twist_rack(d: &RefDesign, p: &RefPose) -> Option<Twist> {
    if !d.front {
        return None;
    }
    let o = p.wheel_center;
    let j = jacobian6(d, &p.rotation, p.translation, p.rack, o);
    // f4 = |WCT − RAT0 − rack·ŷ| − L  ⇒  ∂f4/∂rack = −e_y ; J·ẋ = −∂F/∂rack
    let e = unit(sub(p.tie_rod_outer, p.tie_rod_inner));
    let s = solve_n(j, [0.0, 0.0, 0.0, 0.0, e[1], 0.0])?;
    Some(Twist { omega: [s[0], s[1], s[2]], u: [s[3], s[4], s[5]], o })
}

fn camber_rad(a: V3) -> f64 {
    -a[2].asin()
}
fn toe_rad(a: V3) -> f64 {
    a[0].atan2(a[1])
}
fn camber_rate(a: V3, ad: V3) -> f64 {
    -ad[2] / (1.0 - a[2] * a[2]).sqrt()
}
fn toe_rate(a: V3, ad: V3) -> f64 {
    (a[1] * ad[0] - a[0] * ad[1]) / (a[0] * a[0] + a[1] * a[1])
}

/// Steer angle (rad): toe at design − toe.
fn steer_rad(d: &RefDesign, p: &RefPose) -> f64 {
    toe_rad(design_spin_axis(d)) - toe_rad(p.spin_axis)
}

/// d steer / d rack (rad/mm) at a pose.
pub fn steer_rate_rack(d: &RefDesign, p: &RefPose) -> Option<f64> {
    let tw = twist_rack(d, p)?;
    Some(-toe_rate(p.spin_axis, tw.axis_rate(p.spin_axis)))
}

// ----------------------------------------------------------------------------------------------
// Geometry of a pose
// ----------------------------------------------------------------------------------------------

/// Contact point: lowest point of the wheel circle (radius about W, in the plane ⟂ a).
pub fn contact_point(w: [f64; 3], a: [f64; 3], radius: f64) -> [f64; 3] {
    let down = scale(sub(ZHAT, scale(a, a[2])), -1.0);
    add(w, scale(unit(down), radius))
}

/// Arm angle (deg) per docs/columns.md: x along the pivot axis, y horizontal ⟂ x outboard, z ⟂ both up.
fn arm_angle_deg(front: V3, rear: V3, ball: V3) -> f64 {
    let x = unit(sub(front, rear));
    let mut y = unit(cross(ZHAT, x));
    if y[1] < 0.0 {
        y = scale(y, -1.0);
    }
    let mut z = cross(x, y);
    if z[2] < 0.0 {
        z = scale(z, -1.0);
    }
    let v = sub(ball, front); // component along x does not matter (y, z ⟂ x)
    dot(v, z).atan2(dot(v, y)).to_degrees()
}

/// ρ (deg) per docs/columns.md: ΣTK with z = k, y = unit(k × x̂), x = y × z.
fn rho_deg(ku: V3, kd: V3, wct: V3) -> f64 {
    let k = unit(sub(ku, kd));
    let y = unit(cross(k, XHAT));
    let x = cross(y, k);
    let v = sub(wct, kd); // component along k does not matter
    dot(v, y).atan2(dot(v, x)).to_degrees()
}

/// Geometric roll-centre height above C_z from the arm planes.
fn geometric_roll_center(p: &RefPose, c: V3) -> f64 {
    let nu = cross(sub(p.upper_rear, p.upper_front), sub(p.upper_ball, p.upper_front));
    let nl = cross(sub(p.lower_rear, p.lower_front), sub(p.lower_ball, p.lower_front));
    let det = cross(nu, nl)[0]; // det of [nu; nl; x̂]
    if det.abs() <= 1e-12 * norm(nu) * norm(nl) {
        // parallel in front view: the line through C along the traces (0, n_z, −n_y)
        let mut a = unit([0.0, nu[1], nu[2]]);
        let mut b = unit([0.0, nl[1], nl[2]]);
        if a[2] < 0.0 {
            a = scale(a, -1.0);
        }
        if b[2] < 0.0 {
            b = scale(b, -1.0);
        }
        let n = add(a, b);
        return c[1] * n[1] / n[2];
    }
    let m = [nu, nl, XHAT];
    let ic = match solve_n(m, [dot(nu, p.upper_front), dot(nl, p.lower_front), c[0]]) {
        Some(v) => v,
        None => return f64::NAN,
    };
    // line C → IC (both in the plane x = C_x) meets y = 0
    (ic[2] - c[2]) * (0.0 - c[1]) / (ic[1] - c[1])
}

fn ins(m: &mut BTreeMap<&'static str, f64>, k: &'static str, v: f64) {
    if v.is_finite() {
        m.insert(k, v);
    }
}

/// Ackermann % at (travel, rack) for a front design with a vehicle.
///
/// Steer angles are measured from the rack-0 pose at the same travel (at travel 0 that is exactly
/// `steer_deg`).  Right wheel steer = −(left steer at −rack).  The vehicle turns left when
/// δ_L + δ_R > 0; the inner wheel is then the left one.  Both angles are taken as magnitudes.
/// At rack = 0: the limit 100·δ''/(δ'²·track/wheelbase) (even in rack, so it needs no sign choice).
pub fn ackermann_pct(d: &RefDesign, travel: f64, rack: f64) -> Option<f64> {
    let v = d.vehicle.as_ref()?;
    if !d.front {
        return None;
    }
    let dp = design_pose(d);
    let track = 2.0 * contact_point(dp.wheel_center, dp.spin_axis, d.radius)[1];
    let tl = track / v.wheelbase;
    let p0 = solve_pose(d, travel, 0.0)?;
    let s0 = steer_rad(d, &p0);
    if rack == 0.0 {
        let d1 = steer_rate_rack(d, &p0)?;
        // δ'' by Richardson-extrapolated central differences of the analytic δ'
        let dd = |h: f64| -> Option<f64> {
            let pp = solve_pose_from(d, &p0, travel, h)?;
            let pm = solve_pose_from(d, &p0, travel, -h)?;
            Some((steer_rate_rack(d, &pp)? - steer_rate_rack(d, &pm)?) / (2.0 * h))
        };
        let d2 = match (dd(1.0), dd(0.5)) {
            (Some(a), Some(b)) => (4.0 * b - a) / 3.0,
            _ => dd(1e-2)?,
        };
        return Some(100.0 * d2 / (d1 * d1 * tl));
    }
    let pl = solve_pose_from(d, &p0, travel, rack)?;
    let pr = solve_pose_from(d, &p0, travel, -rack)?;
    let dl = steer_rad(d, &pl) - s0;
    let dr = -(steer_rad(d, &pr) - s0);
    Some(ackermann_from_angles(dl, dr, tl))
}

/// Ackermann % from the left and right steer angles (rad, positive = turning left) and track/wheelbase.
pub fn ackermann_from_angles(dl: f64, dr: f64, track_over_wheelbase: f64) -> f64 {
    let left_turn = dl + dr > 0.0;
    let (inner, outer) = if left_turn { (dl.abs(), dr.abs()) } else { (dr.abs(), dl.abs()) };
    let cot_o = outer.cos() / outer.sin();
    let ideal = 1.0f64.atan2(cot_o - track_over_wheelbase);
    100.0 * (inner - outer) / (ideal - outer)
}

/// A point in one view's plane: (y, z) in front view, (x, z) in side view.
type ViewPoint = (f64, f64);

/// The knuckle's instant centres in front view (the plane x = C_x: its point whose velocity has
/// no y and z component, as (y, z)) and in side view (the plane y = C_y: no x and z component, as
/// (x, z)), each solved from the twist directly. None where the view's rotation (ω_x, ω_y) is
/// zero to rounding: |ω| · 1e9 mm ≤ |v_C| (docs/columns.md), a swing arm over 1e9 mm.
fn instant_centres(tw: &Twist, c: V3) -> (Option<ViewPoint>, Option<ViewPoint>) {
    let (w, u, o) = (tw.omega, tw.u, tw.o);
    let speed = norm(tw.velocity(c));
    let turns = |wi: f64| wi.abs() * 1e9 > speed;
    // v_y = ω_z (x − o_x) − ω_x (z − o_z) + u_y = 0 and v_z = ω_x (y − o_y) − ω_y (x − o_x) + u_z = 0 at x = C_x.
    let front = turns(w[0]).then(|| {
        let dx = c[0] - o[0];
        (o[1] + (w[1] * dx - u[2]) / w[0], o[2] + (w[2] * dx + u[1]) / w[0])
    });
    // v_x = ω_y (z − o_z) − ω_z (y − o_y) + u_x = 0 and v_z = 0 at y = C_y.
    let side = turns(w[1]).then(|| {
        let dy = c[1] - o[1];
        (o[0] + (w[0] * dy + u[2]) / w[1], o[2] + (w[2] * dy - u[0]) / w[1])
    });
    (front, side)
}

/// Every column, by name, at the pose (travel, rack).  None if unreachable.
///
/// Columns: travel_mm, rack_mm, lambda_deg, tau_deg, rho_deg, wheel_center_{x,y,z}_mm, camber_deg,
/// toe_deg, steer_deg, caster_deg, kpi_deg, scrub_radius_mm, trail_mm, trail_normal_mm,
/// contact_{x,y,z}_mm, kingpin_offset_wc_mm, camber_gain_deg_per_mm, bump_steer_deg_per_mm,
/// roll_center_z_mm, roll_center_geometric_z_mm, half_track_change_mm, wheelbase_change_mm,
/// spin_axis_{x,y,z}, {upper_ball,lower_ball,tie_rod_outer,tie_rod_inner}_{x,y,z}_mm;
/// fv_ic_{y,z}_mm, fvsa_mm, sv_ic_{x,z}_mm, svsa_mm (where the view turns), toe_mm;
/// front: steer_ratio_deg_per_mm; with vehicle: anti_dive_pct (front) / anti_squat_pct (rear);
/// front with vehicle.drive_front_fraction: anti_lift_pct;
/// front with vehicle: ackermann_pct, and ackermann_literal_pct (angles = steer_deg itself,
/// only where rack ≠ 0).
pub fn quantities(d: &RefDesign, travel_mm: f64, rack_mm: f64) -> Option<BTreeMap<&'static str, f64>> {
    let p = solve_pose(d, travel_mm, rack_mm)?;
    let dp = design_pose(d);
    let mut m = BTreeMap::new();

    let a = p.spin_axis;
    let w = p.wheel_center;
    let k = unit(sub(p.upper_ball, p.lower_ball));
    let c = contact_point(w, a, d.radius);
    let c0 = contact_point(dp.wheel_center, dp.spin_axis, d.radius);
    let h = unit(cross(a, ZHAT));
    let l = cross(ZHAT, h);
    let kingpin_at_z = |z: f64| add(p.lower_ball, scale(k, (z - p.lower_ball[2]) / k[2]));
    let g = kingpin_at_z(c[2]);
    let kw = kingpin_at_z(w[2]);

    ins(&mut m, "travel_mm", w[2] - d.wheel_center[2]);
    ins(&mut m, "rack_mm", if d.front { rack_mm } else { 0.0 });
    ins(&mut m, "lambda_deg", arm_angle_deg(d.lower_front, d.lower_rear, p.lower_ball));
    ins(&mut m, "tau_deg", arm_angle_deg(d.upper_front, d.upper_rear, p.upper_ball));
    ins(&mut m, "rho_deg", rho_deg(p.upper_ball, p.lower_ball, p.tie_rod_outer));
    ins(&mut m, "wheel_center_x_mm", w[0]);
    ins(&mut m, "wheel_center_y_mm", w[1]);
    ins(&mut m, "wheel_center_z_mm", w[2]);
    ins(&mut m, "camber_deg", camber_rad(a).to_degrees());
    ins(&mut m, "toe_deg", toe_rad(a).to_degrees());
    // Toe at the rim: the rim's horizontal diameter (D along the heading h, about W; D the rim's
    // diameter, else 2·radius) has its rear end this far outboard of its front end.
    let half = d.rim_diameter.map_or(d.radius, |dia| dia / 2.0);
    let (front_rim, rear_rim) = (add(w, scale(h, half)), sub(w, scale(h, half)));
    ins(&mut m, "toe_mm", rear_rim[1] - front_rim[1]);
    ins(&mut m, "steer_deg", steer_rad(d, &p).to_degrees());
    let caster = (-k[0]).atan2(k[2]);
    ins(&mut m, "caster_deg", caster.to_degrees());
    ins(&mut m, "kpi_deg", (-k[1]).atan2(k[2]).to_degrees());
    ins(&mut m, "scrub_radius_mm", dot(sub(c, g), l));
    let trail = dot(sub(g, c), h);
    ins(&mut m, "trail_mm", trail);
    ins(&mut m, "trail_normal_mm", trail * caster.cos());
    ins(&mut m, "contact_x_mm", c[0]);
    ins(&mut m, "contact_y_mm", c[1]);
    ins(&mut m, "contact_z_mm", c[2]);
    ins(&mut m, "kingpin_offset_wc_mm", dot(sub(w, kw), l));
    ins(&mut m, "half_track_change_mm", c[1] - c0[1]);
    ins(&mut m, "wheelbase_change_mm", c[0] - c0[0]);
    ins(&mut m, "spin_axis_x", a[0]);
    ins(&mut m, "spin_axis_y", a[1]);
    ins(&mut m, "spin_axis_z", a[2]);
    let pts: [(V3, [&'static str; 3]); 4] = [
        (p.upper_ball, ["upper_ball_x_mm", "upper_ball_y_mm", "upper_ball_z_mm"]),
        (p.lower_ball, ["lower_ball_x_mm", "lower_ball_y_mm", "lower_ball_z_mm"]),
        (p.tie_rod_outer, ["tie_rod_outer_x_mm", "tie_rod_outer_y_mm", "tie_rod_outer_z_mm"]),
        (p.tie_rod_inner, ["tie_rod_inner_x_mm", "tie_rod_inner_y_mm", "tie_rod_inner_z_mm"]),
    ];
    for (v, names) in pts.iter() {
        for i in 0..3 {
            ins(&mut m, names[i], v[i]);
        }
    }
    ins(&mut m, "roll_center_geometric_z_mm", geometric_roll_center(&p, c));

    if let Some(tw) = twist_travel(d, &p) {
        let ad = tw.axis_rate(a);
        ins(&mut m, "camber_gain_deg_per_mm", camber_rate(a, ad).to_degrees());
        ins(&mut m, "bump_steer_deg_per_mm", toe_rate(a, ad).to_degrees());
        let vc = tw.velocity(c);
        ins(&mut m, "roll_center_z_mm", c[1] * vc[1] / vc[2]);
        let (fv, sv) = instant_centres(&tw, c);
        if let Some((y, z)) = fv {
            ins(&mut m, "fv_ic_y_mm", y);
            ins(&mut m, "fv_ic_z_mm", z);
            ins(&mut m, "fvsa_mm", (y - c[1]).abs());
        }
        if let Some((x, z)) = sv {
            ins(&mut m, "sv_ic_x_mm", x);
            ins(&mut m, "sv_ic_z_mm", z);
            ins(&mut m, "svsa_mm", (x - c[0]).abs());
        }
        if let (true, Some(v)) = (d.front, d.vehicle.as_ref()) {
            if let Some(drive) = v.drive_front_fraction {
                let vw = tw.velocity(w);
                ins(&mut m, "anti_lift_pct", 100.0 * (vw[0] / vw[2]) * v.wheelbase / v.cg_height * drive);
            }
        }
        if let Some(v) = d.vehicle.as_ref() {
            if d.front {
                ins(&mut m, "anti_dive_pct", 100.0 * (vc[0] / vc[2]) * v.wheelbase / v.cg_height * v.brake_front_fraction);
            } else {
                let vw = tw.velocity(w);
                ins(&mut m, "anti_squat_pct", 100.0 * (-vw[0] / vw[2]) * v.wheelbase / v.cg_height);
            }
        }
    }
    if d.front {
        if let Some(s) = steer_rate_rack(d, &p) {
            ins(&mut m, "steer_ratio_deg_per_mm", s.to_degrees());
        }
        if let Some(v) = d.vehicle.as_ref() {
            if let Some(ack) = ackermann_pct(d, travel_mm, rack_mm) {
                ins(&mut m, "ackermann_pct", ack);
            }
            if rack_mm != 0.0 {
                let track = 2.0 * c0[1];
                if let Some(pr) = solve_pose(d, travel_mm, -rack_mm) {
                    let dl = steer_rad(d, &p);
                    let dr = -steer_rad(d, &pr);
                    ins(&mut m, "ackermann_literal_pct", ackermann_from_angles(dl, dr, track / v.wheelbase));
                }
            }
        }
    }
    Some(m)
}

// ----------------------------------------------------------------------------------------------
// The edges of the reachable range, and one-sided differences there
// ----------------------------------------------------------------------------------------------

/// Marches from `start` along travel or rack (the other held) in steps of 5 mm towards `dir`
/// (±1) until the next pose is not on the design's branch, then bisects to `tol`: the last value
/// on it and its pose. A pose is off the branch where the solver does not reach it, or, for
/// travel, where the lower arm angle λ has turned back: there the upper arm's two assemblies
/// meet (the seed's `A cos + B sin + C = 0` loses its roots as λ goes on), and a continuation in
/// travel slides onto the other assembly with λ retreating. None if the start is unreachable or
/// no edge lies within 5 m.
fn edge(d: &RefDesign, start: RefPose, dir: f64, tol: f64, along_rack: bool) -> Option<(f64, RefPose)> {
    let value = |p: &RefPose| if along_rack { p.rack } else { p.travel };
    let go = |p: &RefPose, v: f64| if along_rack { solve_pose_from(d, p, p.travel, v) } else { solve_pose_from(d, p, v, p.rack) };
    let lambda = |p: &RefPose| arm_angle_deg(d.lower_front, d.lower_rear, p.lower_ball);
    // The sign of dλ/d(value) towards `dir`, from a step of 1e-6 back towards the start.
    let slope = |p: &RefPose| -> Option<f64> { Some((lambda(p) - lambda(&go(p, value(p) - dir * 1e-6)?)).signum()) };
    let s0 = slope(&go(&start, value(&start) + dir * 1e-3)?)?;
    let on_branch = |p: &RefPose| along_rack || slope(p) == Some(s0);
    let reach = |from: &RefPose, v: f64| go(from, v).filter(|p| on_branch(p));
    let (mut good, step) = (start, 5.0);
    let mut bad = loop {
        let next = value(&good) + dir * step;
        if next.abs() > 5000.0 {
            return None;
        }
        match reach(&good, next) {
            Some(p) => good = p,
            None => break next,
        }
    };
    while (bad - value(&good)).abs() > tol {
        let mid = 0.5 * (value(&good) + bad);
        match reach(&good, mid) {
            Some(p) => good = p,
            None => bad = mid,
        }
    }
    Some((value(&good), good))
}

/// The reachable edge in travel at `rack`, towards bump (`dir` = 1) or droop (−1), to `tol` mm.
pub fn travel_edge(d: &RefDesign, rack: f64, dir: f64, tol: f64) -> Option<(f64, RefPose)> {
    edge(d, solve_pose(d, 0.0, rack)?, dir, tol, false)
}

/// The reachable edge in rack at `travel`, towards positive (`dir` = 1) or negative rack, to `tol` mm.
pub fn rack_edge(d: &RefDesign, travel: f64, dir: f64, tol: f64) -> Option<(f64, RefPose)> {
    if !d.front {
        return None;
    }
    edge(d, solve_pose(d, travel, 0.0)?, dir, tol, true)
}

/// Richardson-extrapolated one-sided difference of `f(pose)` in travel (rack held), from `p`
/// towards `dir` (±1) only: for poses at an edge of the reachable range, where a central
/// difference would step outside it. Second order, `(−3f₀ + 4f₁ − f₂)/(2h)`, extrapolated.
pub fn fd_travel_one_sided<F: Fn(&RefPose) -> f64>(d: &RefDesign, p: &RefPose, h: f64, dir: f64, f: F) -> Option<f64> {
    let os = |h: f64| -> Option<f64> {
        let p1 = solve_pose_from(d, p, p.travel + dir * h, p.rack)?;
        let p2 = solve_pose_from(d, p, p.travel + 2.0 * dir * h, p.rack)?;
        Some((-3.0 * f(p) + 4.0 * f(&p1) - f(&p2)) / (2.0 * dir * h))
    };
    let (a, b) = (os(h)?, os(0.5 * h)?);
    Some((4.0 * b - a) / 3.0)
}

/// As [`fd_travel_one_sided`], in rack (travel held).
pub fn fd_rack_one_sided<F: Fn(&RefPose) -> f64>(d: &RefDesign, p: &RefPose, h: f64, dir: f64, f: F) -> Option<f64> {
    let os = |h: f64| -> Option<f64> {
        let p1 = solve_pose_from(d, p, p.travel, p.rack + dir * h)?;
        let p2 = solve_pose_from(d, p, p.travel, p.rack + 2.0 * dir * h)?;
        Some((-3.0 * f(p) + 4.0 * f(&p1) - f(&p2)) / (2.0 * dir * h))
    };
    let (a, b) = (os(h)?, os(0.5 * h)?);
    Some((4.0 * b - a) / 3.0)
}

/// Camber (deg) of a pose, from its spin axis alone.
pub fn pose_camber_deg(p: &RefPose) -> f64 {
    camber_rad(p.spin_axis).to_degrees()
}

/// Toe (deg) of a pose, from its spin axis alone.
pub fn pose_toe_deg(p: &RefPose) -> f64 {
    toe_rad(p.spin_axis).to_degrees()
}

// ----------------------------------------------------------------------------------------------
// Finite-difference helpers (used by the self-tests to check the analytic rates)
// ----------------------------------------------------------------------------------------------

/// Richardson-extrapolated central difference of `f(pose)` in travel (rack held).
pub fn fd_travel<F: Fn(&RefPose, &RefPose) -> f64>(d: &RefDesign, p: &RefPose, h: f64, f: F) -> Option<f64> {
    let cd = |h: f64| -> Option<f64> {
        let pp = solve_pose_from(d, p, p.travel + h, p.rack)?;
        let pm = solve_pose_from(d, p, p.travel - h, p.rack)?;
        Some((f(p, &pp) - f(p, &pm)) / (2.0 * h))
    };
    let a = cd(h)?;
    let b = cd(0.5 * h)?;
    Some((4.0 * b - a) / 3.0)
}

/// Richardson-extrapolated central difference of `f(pose)` in rack (travel held).
pub fn fd_rack<F: Fn(&RefPose, &RefPose) -> f64>(d: &RefDesign, p: &RefPose, h: f64, f: F) -> Option<f64> {
    let cd = |h: f64| -> Option<f64> {
        let pp = solve_pose_from(d, p, p.travel, p.rack + h)?;
        let pm = solve_pose_from(d, p, p.travel, p.rack - h)?;
        Some((f(p, &pp) - f(p, &pm)) / (2.0 * h))
    };
    let a = cd(h)?;
    let b = cd(0.5 * h)?;
    Some((4.0 * b - a) / 3.0)
}

// ----------------------------------------------------------------------------------------------
// Self-tests of the reference solver
// ----------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RefDesign {
        // docs/design-file.md, hard-coded
        RefDesign {
            front: true,
            upper_front: [130.0, 250.0, 300.0],
            upper_rear: [-130.0, 250.0, 310.0],
            upper_ball: [-10.0, 545.0, 340.0],
            lower_front: [150.0, 200.0, 110.0],
            lower_rear: [-150.0, 200.0, 120.0],
            lower_ball: [0.0, 565.0, 120.0],
            tie_rod_inner: [-60.0, 210.0, 140.0],
            tie_rod_outer: [-70.0, 555.0, 150.0],
            wheel_center: [0.0, 600.0, 228.0],
            radius: 228.0,
            rim_diameter: None,
            camber_deg: -1.5,
            toe_deg: 0.0,
            vehicle: Some(RefVehicle { wheelbase: 1550.0, cg_height: 280.0, brake_front_fraction: 0.65, drive_front_fraction: None }),
        }
    }

    /// Equal-length parallel horizontal arms (300 mm), vertical kingpin, tie rod parallel and equal.
    fn parallelogram() -> RefDesign {
        RefDesign {
            front: true,
            upper_front: [100.0, 200.0, 400.0],
            upper_rear: [-100.0, 200.0, 400.0],
            upper_ball: [0.0, 500.0, 400.0],
            lower_front: [100.0, 200.0, 100.0],
            lower_rear: [-100.0, 200.0, 100.0],
            lower_ball: [0.0, 500.0, 100.0],
            tie_rod_inner: [-100.0, 200.0, 250.0],
            tie_rod_outer: [-100.0, 500.0, 250.0],
            wheel_center: [0.0, 550.0, 250.0],
            radius: 250.0,
            rim_diameter: None,
            camber_deg: 0.0,
            toe_deg: 0.0,
            vehicle: None,
        }
    }

    fn design_lengths8(d: &RefDesign) -> [f64; 8] {
        link_lengths(&design_pose(d))
    }

    #[test]
    fn ref_link_lengths_constant_over_grid() {
        let d = sample();
        let l0 = design_lengths8(&d);
        let mut worst_len = 0.0f64;
        let mut worst_res = 0.0f64;
        let mut n = 0;
        for ir in -4..=4 {
            let rack = ir as f64 * 5.0;
            for it in -6..=6 {
                let travel = it as f64 * 5.0;
                let p = solve_pose(&d, travel, rack).expect("sample design must reach the grid");
                let l = link_lengths(&p);
                for i in 0..8 {
                    worst_len = worst_len.max((l[i] - l0[i]).abs());
                }
                worst_res = worst_res.max(pose_residual(&d, &p));
                assert!((p.wheel_center[2] - d.wheel_center[2] - travel).abs() < 1e-10);
                assert!((p.tie_rod_inner[1] - d.tie_rod_inner[1] - rack).abs() < 1e-12);
                n += 1;
            }
        }
        println!("reference: {n} poses, max |link length − design| = {worst_len:e} mm, max |residual| = {worst_res:e} mm");
        assert!(worst_len < 1e-9, "link length drift {worst_len:e}");
        assert!(worst_res < 1e-10);
    }

    #[test]
    fn ref_design_pose_reproduces_hardpoints() {
        let d = sample();
        let p = solve_pose(&d, 0.0, 0.0).unwrap();
        let pairs = [
            (p.upper_ball, d.upper_ball),
            (p.lower_ball, d.lower_ball),
            (p.tie_rod_inner, d.tie_rod_inner),
            (p.tie_rod_outer, d.tie_rod_outer),
            (p.wheel_center, d.wheel_center),
            (p.spin_axis, design_spin_axis(&d)),
        ];
        for (a, b) in pairs.iter() {
            assert!(dist(*a, *b) < 1e-12, "{a:?} vs {b:?}");
        }
        let q = quantities(&d, 0.0, 0.0).unwrap();
        assert!((q["camber_deg"] - (-1.5)).abs() < 1e-12);
        assert!(q["toe_deg"].abs() < 1e-12);
        assert!(q["steer_deg"].abs() < 1e-12);
        assert!(q["travel_mm"].abs() < 1e-12);
        assert!(q["half_track_change_mm"].abs() < 1e-12);
        // contact point at toe 0: negative camber puts the bottom of the wheel outboard
        let c = d.camber_deg.to_radians();
        assert!((q["contact_z_mm"] - (228.0 - 228.0 * c.cos())).abs() < 1e-9);
        assert!((q["contact_y_mm"] - (600.0 - 228.0 * c.sin())).abs() < 1e-9);
        assert!(q["contact_x_mm"].abs() < 1e-12);
        // a return trip comes back to the design
        let far = solve_pose(&d, 27.0, -13.0).unwrap();
        let back = solve_pose_from(&d, &far, 0.0, 0.0).unwrap();
        assert!(dist(back.upper_ball, d.upper_ball) < 1e-10);
        assert!(dist(back.tie_rod_outer, d.tie_rod_outer) < 1e-10);
    }

    #[test]
    fn ref_parallelogram_hand_case() {
        let d = parallelogram();
        for it in -8..=8 {
            let t = it as f64 * 10.0;
            let q = quantities(&d, t, 0.0).unwrap();
            assert!(q["camber_deg"].abs() < 1e-10, "camber {t}: {}", q["camber_deg"]);
            assert!(q["toe_deg"].abs() < 1e-10);
            assert!(q["caster_deg"].abs() < 1e-10);
            assert!(q["kpi_deg"].abs() < 1e-10);
            assert!(q["camber_gain_deg_per_mm"].abs() < 1e-10);
            assert!(q["bump_steer_deg_per_mm"].abs() < 1e-10);
            // the knuckle translates on a 300 mm circle
            let wy = 550.0 - (300.0 - (300.0f64 * 300.0 - t * t).sqrt());
            assert!((q["wheel_center_y_mm"] - wy).abs() < 1e-9);
            assert!(q["wheel_center_x_mm"].abs() < 1e-10);
            // both arms at λ = τ = asin(t/300)
            let lam = (t / 300.0).asin().to_degrees();
            assert!((q["lambda_deg"] - lam).abs() < 1e-9);
            assert!((q["tau_deg"] - lam).abs() < 1e-9);
            // parallel arms: kinematic = geometric roll centre = −C_y·tan λ
            let rc = -q["contact_y_mm"] * (t / 300.0).asin().tan();
            assert!((q["roll_center_z_mm"] - rc).abs() < 1e-8, "{} vs {rc}", q["roll_center_z_mm"]);
            assert!((q["roll_center_geometric_z_mm"] - rc).abs() < 1e-8);
            // vertical kingpin through x = 0, y = 500; C at y = 550
            assert!((q["scrub_radius_mm"] - (q["contact_y_mm"] - (500.0 - (300.0 - (90000.0 - t * t).sqrt())))).abs() < 1e-9);
            assert!(q["trail_mm"].abs() < 1e-10);
        }
    }

    #[test]
    fn ref_analytic_rates_match_finite_differences() {
        for front in [true, false] {
            let mut d = sample();
            d.front = front;
            let racks: &[f64] = if front { &[-15.0, 0.0, 12.0] } else { &[0.0] };
            for &rack in racks {
                for &travel in &[-25.0, 0.0, 17.0] {
                    let p = solve_pose(&d, travel, rack).unwrap();
                    let q = quantities(&d, travel, rack).unwrap();
                    let h = 0.5;
                    let cg = fd_travel(&d, &p, h, |_, x| camber_rad(x.spin_axis).to_degrees()).unwrap();
                    let bs = fd_travel(&d, &p, h, |_, x| toe_rad(x.spin_axis).to_degrees()).unwrap();
                    assert!((cg - q["camber_gain_deg_per_mm"]).abs() < 1e-8 * (1.0 + cg.abs()), "{cg} {}", q["camber_gain_deg_per_mm"]);
                    assert!((bs - q["bump_steer_deg_per_mm"]).abs() < 1e-8 * (1.0 + bs.abs()));
                    // knuckle-fixed point at C
                    let c = [q["contact_x_mm"], q["contact_y_mm"], q["contact_z_mm"]];
                    let cd = p.to_design_point(c);
                    let vx = fd_travel(&d, &p, h, |_, x| x.map_design_point(cd)[0]).unwrap();
                    let vy = fd_travel(&d, &p, h, |_, x| x.map_design_point(cd)[1]).unwrap();
                    let vz = fd_travel(&d, &p, h, |_, x| x.map_design_point(cd)[2]).unwrap();
                    let rc = c[1] * vy / vz;
                    assert!((rc - q["roll_center_z_mm"]).abs() < 1e-7 * (1.0 + rc.abs()), "{rc} {}", q["roll_center_z_mm"]);
                    let v = d.vehicle.as_ref().unwrap();
                    if front {
                        let ad = 100.0 * vx / vz * v.wheelbase / v.cg_height * v.brake_front_fraction;
                        assert!((ad - q["anti_dive_pct"]).abs() < 1e-7 * (1.0 + ad.abs()));
                        let sr = fd_rack(&d, &p, h, |_, x| steer_rad(&d, x).to_degrees()).unwrap();
                        assert!((sr - q["steer_ratio_deg_per_mm"]).abs() < 1e-8 * (1.0 + sr.abs()));
                    } else {
                        let wx = fd_travel(&d, &p, h, |_, x| x.wheel_center[0]).unwrap();
                        let asq = 100.0 * (-wx) * v.wheelbase / v.cg_height;
                        assert!((asq - q["anti_squat_pct"]).abs() < 1e-7 * (1.0 + asq.abs()));
                        assert!(!q.contains_key("steer_ratio_deg_per_mm"));
                        assert!(!q.contains_key("ackermann_pct"));
                    }
                }
            }
        }
    }

    #[test]
    fn ref_ackermann_limit_and_symmetry() {
        let d = sample();
        let a0 = quantities(&d, 0.0, 0.0).unwrap()["ackermann_pct"];
        // even in rack, and continuous at 0
        for &r in &[0.5, 2.0, 10.0] {
            let ap = ackermann_pct(&d, 0.0, r).unwrap();
            let am = ackermann_pct(&d, 0.0, -r).unwrap();
            assert!((ap - am).abs() < 1e-9 * (1.0 + ap.abs()), "{ap} {am}");
        }
        // the ratio approaches its limit linearly in |rack| (the ideal angle's δ³ term):
        // a(r) ≈ a0 + c·|r|, so 2·a(r/2) − a(r) → a0 at O(r²)
        let a1 = ackermann_pct(&d, 0.0, 0.02).unwrap();
        let a2 = ackermann_pct(&d, 0.0, 0.01).unwrap();
        let extrap = 2.0 * a2 - a1;
        println!(
            "reference: ackermann limit at rack 0 = {a0}; at 0.02 = {a1}, 0.01 = {a2}, extrapolated = {extrap}; at 10 = {}",
            ackermann_pct(&d, 0.0, 10.0).unwrap()
        );
        assert!((extrap - a0).abs() < 1e-5 * (1.0 + a0.abs()), "{extrap} vs {a0}");
        // at travel 0 the relative and literal definitions coincide
        let q = quantities(&d, 0.0, 8.0).unwrap();
        assert!((q["ackermann_pct"] - q["ackermann_literal_pct"]).abs() < 1e-9);
    }

    #[test]
    fn ref_rear_rejects_rack_and_unreachable_is_none() {
        let mut d = sample();
        d.front = false;
        assert!(solve_pose(&d, 0.0, 1.0).is_none());
        assert!(solve_pose(&d, 10.0, 0.0).is_some());
        // far beyond the arms' reach
        assert!(solve_pose(&d, 800.0, 0.0).is_none());
        assert!(quantities(&d, -800.0, 0.0).is_none());
    }
}
