//! The constrained solve behind `tune`: a log-barrier interior-point method (Fiacco–McCormick; Boyd
//! & Vandenberghe §11.3, Nocedal & Wright §19.6) on a Gauss–Newton model with Levenberg–Marquardt
//! damping, whose every accepted point is strictly inside every bound.
//!
//! The problem: minimize ½‖r(x)‖² subject to `lo_c < s_c(x) < hi_c` for bounds `c` on signals `s`
//! (a target's value at one pose), and to the box `x₀ − L < x < x₀ + L`. For falling μ it minimizes
//!
//! ```text
//! φ_μ(x) = ½‖r‖² − μ Σ_c [ln((s_c − lo_c)/w_c) + ln((hi_c − s_c)/w_c)] − μ Σ_i [ln((L + d_i)/L) + ln((L − d_i)/L)]
//! ```
//!
//! (d = x − x₀, w_c the target's width) from where the last μ ended. The step solves
//! `(H + λ·D) d = −∇φ` with the Gauss–Newton Hessian `H = JᵣᵀJᵣ + μ Σ_c ∇s_c∇s_cᵀ/slack²` (the
//! barrier's own Gauss–Newton part; box terms on the diagonal) and D its diagonal; λ grows ×8 on a
//! rejected trial and shrinks ×3 on an accepted one. A trial is accepted only where the model
//! evaluates it, every signal is strictly inside its bounds (φ finite), the stage admits it (`tune`:
//! every kept target passes as `check` says) and φ fell by at least 1e-4 of what the model
//! predicted. So feasibility never rests on the model: a step that would leave a band is rejected,
//! and the barrier's growth near the edge turns the next step along it.
//!
//! Why a barrier and not a penalty: a penalty trades a violation for objective, and with a large
//! enough objective it always will (the old `tune` took a scrub radius to 60.03 in [−10, 60]). Why
//! not an active-set SQP: it needs a QP solver for the linearized constraints and still a
//! feasibility restoration after each step, since the constraints are curved; the barrier needs one
//! Cholesky of an n × n matrix and rejects what is infeasible.
//!
//! The Jacobians are forward differences of the signals ([`STEP_MM`]), the n probes in parallel;
//! their order, and so the result, does not depend on the threads.

use crate::math::Real;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// `lo < s[row] < hi`; either side may be infinite (no bound there). `scale` (> 0) makes the
/// barrier's logarithm dimensionless; it does not move the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub row: usize,
    pub lo: Real,
    pub hi: Real,
    pub scale: Real,
}

impl Bound {
    /// The smaller distance of `v` to either side, as a fraction of `scale` (∞ with no sides).
    pub fn slack(&self, v: Real) -> Real {
        ((v - self.lo) / self.scale).min((self.hi - v) / self.scale)
    }
}

/// What the solver evaluates: a point's probe (`None` where it cannot be evaluated, e.g. the linkage
/// does not assemble) and the probe's signals (NaN where a value is undefined).
pub trait Model: Sync {
    type Probe: Send;
    fn probe(&self, x: &[Real]) -> Option<Self::Probe>;
    fn signals<'p>(&self, p: &'p Self::Probe) -> &'p [Real];
}

/// One stage of a solve: its objective, its bounds and which points it admits.
pub trait Stage<P> {
    /// The objective's residuals (the objective is half their squared norm), always as many.
    fn residuals(&self, signals: &[Real]) -> Vec<Real>;
    fn bounds(&self) -> &[Bound];
    /// Whether a point inside every bound may be taken.
    fn admits(&self, probe: &P) -> bool;
    /// Each accepted point; the stage may change its objective and bounds here, as long as the
    /// point stays strictly inside them.
    fn accepted(&mut self, probe: &P);
    /// Nothing left to minimize.
    fn done(&self) -> bool;
}

/// An evaluated point.
pub struct Point<P> {
    pub x: Vec<Real>,
    pub probe: P,
}

/// The box: each x within `limit` of `center` (strictly).
#[derive(Debug, Clone)]
pub struct Limits {
    pub center: Vec<Real>,
    pub limit: Real,
}

/// The finite-difference step, mm: well inside the smooth pieces of every quantity (links of 100 mm
/// and more: a forward difference's truncation is near 1e-4 relative), and far above their rounding
/// (≈1e-12 relative; 1e-9 for the travel derivatives). A Gauss–Newton step needs no more: the
/// derivatives only guide, and every point is evaluated exactly before it is taken.
pub const STEP_MM: Real = 0.01;
/// The duality gap the last μ leaves, relative to the objective at the start: the solution is
/// within this of the constrained minimum's objective (μ times the number of bound sides).
pub const GAP: Real = 1e-7;
/// Newton steps at most per μ.
const NEWTON_STEPS: usize = 40;

fn half_norm2(r: &[Real]) -> Real {
    0.5 * r.iter().map(|v| v * v).sum::<Real>()
}

/// φ_μ at a point; `None` outside a bound or the box (or with an undefined signal under a bound).
fn merit<P>(stage: &dyn Stage<P>, s: &[Real], x: &[Real], b: &Limits, mu: Real) -> Option<Real> {
    let mut barrier = 0.0;
    for c in stage.bounds() {
        let v = s[c.row];
        if c.lo.is_finite() {
            let a = v - c.lo;
            if a.is_nan() || a <= 0.0 {
                return None;
            }
            barrier -= (a / c.scale).ln();
        }
        if c.hi.is_finite() {
            let a = c.hi - v;
            if a.is_nan() || a <= 0.0 {
                return None;
            }
            barrier -= (a / c.scale).ln();
        }
    }
    for (x, c) in x.iter().zip(&b.center) {
        let d = x - c;
        let (a, z) = (b.limit + d, b.limit - d);
        if !(a > 0.0 && z > 0.0) {
            return None;
        }
        barrier -= (a / b.limit).ln() + (z / b.limit).ln();
    }
    Some(half_norm2(&stage.residuals(s)) + mu * barrier)
}

/// The number of barrier terms: each finite side of each bound, and both sides of each box.
fn sides<P>(stage: &dyn Stage<P>, n: usize) -> usize {
    stage.bounds().iter().map(|c| usize::from(c.lo.is_finite()) + usize::from(c.hi.is_finite())).sum::<usize>() + 2 * n
}

/// Forward differences of the signals and of the stage's residuals at `x`: (J_s, J_r), the n probes
/// in parallel. Where x + h e_k cannot be evaluated, the backward difference; a row undefined on
/// both has a zero derivative. (Central differences cost twice the probes and, tried on the
/// bundled designs, end on the same designs to 4 significant digits of the minimized range.)
fn jacobians<M: Model>(
    model: &M,
    stage: &dyn Stage<M::Probe>,
    x: &[Real],
    s: &[Real],
    r: &[Real],
    effort: &mut Effort,
) -> (DMatrix<Real>, DMatrix<Real>) {
    let n = x.len();
    let probe = |k: usize, h: Real| {
        let mut y = x.to_vec();
        y[k] += h;
        model.probe(&y).map(|p| model.signals(&p).to_vec())
    };
    let sides: Vec<(Real, Option<Vec<Real>>, usize)> = (0..n)
        .into_par_iter()
        .map(|k| match probe(k, STEP_MM) {
            Some(v) => (STEP_MM, Some(v), 1),
            None => (-STEP_MM, probe(k, -STEP_MM), 2),
        })
        .collect();
    let mut js = DMatrix::zeros(s.len(), n);
    let mut jr = DMatrix::zeros(r.len(), n);
    let diff = |moved: &[Real], at: &[Real], h: Real, j: &mut DMatrix<Real>, k: usize| {
        for (row, (m, a)) in moved.iter().zip(at).enumerate() {
            let d = (m - a) / h;
            j[(row, k)] = if d.is_finite() { d } else { 0.0 };
        }
    };
    for (k, (h, moved, probes)) in sides.iter().enumerate() {
        effort.probes += probes;
        if let Some(v) = moved {
            diff(v, s, *h, &mut js, k);
            diff(&stage.residuals(v), r, *h, &mut jr, k);
        }
    }
    (js, jr)
}

/// ∇φ_μ and the Gauss–Newton Hessian at a point.
fn model_at<P>(
    stage: &dyn Stage<P>,
    (s, r, x): (&[Real], &[Real], &[Real]),
    b: &Limits,
    mu: Real,
    (js, jr): (&DMatrix<Real>, &DMatrix<Real>),
) -> (DVector<Real>, DMatrix<Real>) {
    let n = x.len();
    let rv = DVector::from_column_slice(r);
    let mut grad = jr.transpose() * &rv;
    let mut h = jr.transpose() * jr;
    for c in stage.bounds() {
        let g = js.row(c.row).transpose();
        let v = s[c.row];
        let (mut first, mut second) = (0.0, 0.0);
        if c.lo.is_finite() {
            first -= 1.0 / (v - c.lo);
            second += 1.0 / (v - c.lo).powi(2);
        }
        if c.hi.is_finite() {
            first += 1.0 / (c.hi - v);
            second += 1.0 / (c.hi - v).powi(2);
        }
        grad += &g * (mu * first);
        h += &g * g.transpose() * (mu * second);
    }
    for i in 0..n {
        let d = x[i] - b.center[i];
        let (a, z) = (b.limit + d, b.limit - d);
        grad[i] += mu * (1.0 / z - 1.0 / a);
        h[(i, i)] += mu * (1.0 / (a * a) + 1.0 / (z * z));
    }
    (grad, h)
}

/// Solves `(H + λ·D) d = −g` with D the diagonal of H (floored, so that a coordinate nothing
/// depends on still gets a finite step); `None` where the matrix is not positive definite.
fn damped_step(h: &DMatrix<Real>, g: &DVector<Real>, lambda: Real) -> Option<DVector<Real>> {
    let n = g.len();
    let top = (0..n).map(|i| h[(i, i)]).fold(0.0, Real::max);
    let floor = (top * 1e-12).max(Real::MIN_POSITIVE);
    let mut a = h.clone();
    for i in 0..n {
        a[(i, i)] += lambda * h[(i, i)].max(floor);
    }
    let d = a.cholesky()?.solve(&(-g));
    d.iter().all(|v| v.is_finite()).then_some(d)
}

/// The largest α ≤ 1 that keeps every slack above 1 % of itself along α·d on the linear model.
fn to_boundary<P>(stage: &dyn Stage<P>, (s, x): (&[Real], &[Real]), b: &Limits, js: &DMatrix<Real>, d: &DVector<Real>) -> Real {
    const TAU: Real = 0.99;
    let mut alpha: Real = 1.0;
    let mut hold = |slack: Real, change: Real| {
        if change < 0.0 && slack > 0.0 {
            alpha = alpha.min(TAU * slack / -change);
        }
    };
    for c in stage.bounds() {
        let change = js.row(c.row).dot(&d.transpose());
        hold(s[c.row] - c.lo, change);
        hold(c.hi - s[c.row], -change);
    }
    for (i, (x, center)) in x.iter().zip(&b.center).enumerate() {
        let dx = x - center;
        hold(b.limit + dx, d[i]);
        hold(b.limit - dx, -d[i]);
    }
    alpha
}

/// How a solve went, for the report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Effort {
    /// Points evaluated.
    pub probes: usize,
    /// Steps taken.
    pub steps: usize,
}

/// Minimizes the stage's objective from `at`, strictly inside its bounds and the box at every
/// accepted point; returns the last accepted point (`at` itself where no step was taken).
pub fn minimize<M: Model>(
    model: &M,
    stage: &mut dyn Stage<M::Probe>,
    b: &Limits,
    mut at: Point<M::Probe>,
    effort: &mut Effort,
) -> Point<M::Probe> {
    let n = at.x.len();
    let f0 = half_norm2(&stage.residuals(model.signals(&at.probe)));
    if stage.done() || f0.is_nan() || f0 <= 0.0 || n == 0 {
        return at;
    }
    let mut mu = 0.1 * f0 / sides(stage, n) as Real;
    let mut lambda = 1e-3;
    loop {
        // A μ is done when its Newton step predicts less than a hundredth of the gap it leaves
        // (μ per barrier term): the early μ need no more, the last one no less.
        let tol = 0.01 * mu * sides(stage, n) as Real;
        for _ in 0..NEWTON_STEPS {
            if stage.done() {
                return at;
            }
            let s = model.signals(&at.probe).to_vec();
            let Some(phi) = merit(stage, &s, &at.x, b, mu) else { return at };
            let r = stage.residuals(&s);
            let (js, jr) = jacobians(model, stage, &at.x, &s, &r, effort);
            let (grad, h) = model_at(stage, (&s, &r, &at.x), b, mu, (&js, &jr));
            // Converged for this μ: the (barely damped) Newton step predicts almost nothing.
            match damped_step(&h, &grad, 1e-9) {
                Some(d) if -grad.dot(&d) * 0.5 > tol => {}
                _ => break,
            }
            let mut taken = None;
            while lambda < 1e12 {
                let Some(mut d) = damped_step(&h, &grad, lambda) else {
                    lambda *= 8.0;
                    continue;
                };
                // Fraction to the boundary: no farther than 99 % of the way to where the linear
                // model puts a bound (so fewer trials are spent outside).
                d *= to_boundary(stage, (&s, &at.x), b, &js, &d);
                let predicted = -(grad.dot(&d) + 0.5 * (d.transpose() * &h * &d)[(0, 0)]);
                let x: Vec<Real> = at.x.iter().zip(d.iter()).map(|(x, d)| x + d).collect();
                effort.probes += 1;
                let trial = model.probe(&x).filter(|p| stage.admits(p));
                let fell = trial.as_ref().and_then(|p| merit(stage, model.signals(p), &x, b, mu)).map(|t| phi - t);
                match (trial, fell) {
                    (Some(p), Some(fell)) if predicted > 0.0 && fell >= 1e-4 * predicted => {
                        lambda = (lambda / 3.0).max(1e-12);
                        taken = Some(Point { x, probe: p });
                        break;
                    }
                    _ => lambda *= 8.0,
                }
            }
            match taken {
                Some(p) => {
                    at = p;
                    effort.steps += 1;
                    stage.accepted(&at.probe);
                }
                // No acceptable step however short: this μ is done.
                None => {
                    lambda = 1e-3;
                    break;
                }
            }
        }
        if mu * sides(stage, n) as Real <= GAP * f0 {
            return at;
        }
        mu *= 0.1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x ↦ signals [x₀, x₁, x₀² + x₁²]; `None` where x₀ > 5 (the linkage "breaks").
    struct Toy;
    impl Model for Toy {
        type Probe = Vec<Real>;
        fn probe(&self, x: &[Real]) -> Option<Vec<Real>> {
            (x[0] <= 5.0).then(|| vec![x[0], x[1], x[0] * x[0] + x[1] * x[1]])
        }
        fn signals<'p>(&self, p: &'p Vec<Real>) -> &'p [Real] {
            p
        }
    }

    /// Minimize (x₀ − 3)² + (x₁ − 3)² inside the disc x₀² + x₁² < 8 (the minimum on its edge at
    /// (2, 2)), recording every accepted point.
    struct Disc {
        bounds: Vec<Bound>,
        seen: Vec<Vec<Real>>,
    }
    impl Stage<Vec<Real>> for Disc {
        fn residuals(&self, s: &[Real]) -> Vec<Real> {
            vec![s[0] - 3.0, s[1] - 3.0]
        }
        fn bounds(&self) -> &[Bound] {
            &self.bounds
        }
        fn admits(&self, p: &Vec<Real>) -> bool {
            p[2] <= 8.0
        }
        fn accepted(&mut self, p: &Vec<Real>) {
            self.seen.push(p.clone());
        }
        fn done(&self) -> bool {
            false
        }
    }

    #[test]
    fn the_minimum_on_a_curved_edge_is_reached_from_inside_and_never_left() {
        let mut stage = Disc { bounds: vec![Bound { row: 2, lo: Real::NEG_INFINITY, hi: 8.0, scale: 8.0 }], seen: Vec::new() };
        let b = Limits { center: vec![0.0, 0.0], limit: 100.0 };
        let start = Point { x: vec![0.0, 0.0], probe: Toy.probe(&[0.0, 0.0]).unwrap() };
        let mut effort = Effort::default();
        let end = minimize(&Toy, &mut stage, &b, start, &mut effort);
        assert!((end.x[0] - 2.0).abs() < 1e-5 && (end.x[1] - 2.0).abs() < 1e-5, "{:?}", end.x);
        assert!(!stage.seen.is_empty() && stage.seen.iter().all(|p| p[2] < 8.0));
    }

    #[test]
    fn a_box_edge_holds_and_a_start_at_the_minimum_moves_nothing() {
        let mut stage = Disc { bounds: Vec::new(), seen: Vec::new() };
        let b = Limits { center: vec![0.0, 0.0], limit: 1.0 };
        let start = Point { x: vec![0.0, 0.0], probe: Toy.probe(&[0.0, 0.0]).unwrap() };
        let end = minimize(&Toy, &mut stage, &b, start, &mut Effort::default());
        assert!(end.x.iter().all(|x| *x < 1.0 && *x > 1.0 - 1e-5), "{:?}", end.x);
        let mut stage = Disc { bounds: Vec::new(), seen: Vec::new() };
        let start = Point { x: vec![3.0, 3.0], probe: Toy.probe(&[3.0, 3.0]).unwrap() };
        let b = Limits { center: vec![3.0, 3.0], limit: 1.0 };
        let end = minimize(&Toy, &mut stage, &b, start, &mut Effort::default());
        assert_eq!(end.x, vec![3.0, 3.0]);
        assert!(stage.seen.is_empty());
    }

    #[test]
    fn a_region_where_the_model_breaks_is_stepped_around() {
        // The minimum (7, 0) lies where nothing evaluates (x₀ > 5): the solve stops short of it.
        struct Far(Vec<Bound>);
        impl Stage<Vec<Real>> for Far {
            fn residuals(&self, s: &[Real]) -> Vec<Real> {
                vec![s[0] - 7.0, s[1]]
            }
            fn bounds(&self) -> &[Bound] {
                &self.0
            }
            fn admits(&self, _: &Vec<Real>) -> bool {
                true
            }
            fn accepted(&mut self, _: &Vec<Real>) {}
            fn done(&self) -> bool {
                false
            }
        }
        let b = Limits { center: vec![0.0, 0.0], limit: 1e308 };
        let start = Point { x: vec![0.0, 0.0], probe: Toy.probe(&[0.0, 0.0]).unwrap() };
        let end = minimize(&Toy, &mut Far(Vec::new()), &b, start, &mut Effort::default());
        assert!(end.x[0] <= 5.0 && end.x[0] > 4.9, "{:?}", end.x);
    }
}
