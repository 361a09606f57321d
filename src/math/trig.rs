//! `A cos θ + B sin θ + C = 0`, solved as the seed does (docs/method.md eq. 3.5–3.7): with t = tan(θ/2),
//! cos θ = (1 − t²)/(1 + t²) and sin θ = 2t/(1 + t²), the equation becomes the quadratic
//! `(C − A) t² + 2B t + (A + C) = 0`, whose roots are
//! `t = (−B + σ√D)/(C − A) = (A + C)/(−B − σ√D)`, with `D = A² + B² − C²` and σ = ±1 the branch.
//! The two forms are the same root; we take whichever has the larger denominator, so neither
//! `C = A` (θ = π on the other branch) nor cancellation costs precision.

use crate::math::Real;

/// The root on branch `sigma` (±1), or `None` where `D < 0` (the linkage cannot reach).
pub fn solve(a: Real, b: Real, c: Real, sigma: Real) -> Option<Real> {
    solve_half_angle(a, b, c, sigma).map(|t| 2.0 * t.atan())
}

/// Where |t| = |tan(θ/2)| is this large, θ is π to the last bit of cos and sin (t² overflows soon
/// after): [`cos_sin_of_half_angle`] and the surface's SIMD kernel both answer (−1, 0) from here.
pub const T_AT_PI: Real = 1e150;

/// How far below zero `A² + B² − C²` may round, relative to `A² + B²`, and still be the dead
/// centre (the double root): [`solve_half_angle`] and the surface's SIMD kernel share it.
pub const DEAD_CENTRE_ROUNDING: Real = 4.0 * Real::EPSILON;

/// cos θ and sin θ from t = tan(θ/2) (docs/method.md eq. 3.7), without a trigonometric call; t = ±∞ is θ = π.
pub fn cos_sin_of_half_angle(t: Real) -> (Real, Real) {
    if t.is_nan() || t.abs() >= T_AT_PI {
        return (-1.0, 0.0);
    }
    let d = 1.0 + t * t;
    ((1.0 - t * t) / d, 2.0 * t / d)
}

/// t = tan(θ/2) of the root on branch `sigma`, or `None` where `D < 0`.
pub fn solve_half_angle(a: Real, b: Real, c: Real, sigma: Real) -> Option<Real> {
    let r2 = a * a + b * b;
    let mut d = r2 - c * c;
    if !d.is_finite() {
        return None;
    }
    if d < 0.0 {
        // Within the rounding of A² + B² − C² (a few ulps of A² + B²) the pose is at its dead centre,
        // the double root: without this, points a few ulps inside the reachable edge would come and
        // go with the rounding, and a root search near the edge would stumble on them.
        if d < -DEAD_CENTRE_ROUNDING * r2 {
            return None;
        }
        d = 0.0;
    }
    let s = sigma * d.sqrt();
    let den1 = c - a;
    let den2 = -b - s;
    // A zero denominator with a non-zero numerator is t = ±∞, i.e. θ = π; 0/0 has no root.
    let t = if den1.abs() >= den2.abs() { (-b + s) / den1 } else { (a + c) / den2 };
    (!t.is_nan()).then_some(t)
}

/// The discriminant `A² + B² − C²` scaled to be dimensionless (≥ 0 where the pose exists).
pub fn margin(a: Real, b: Real, c: Real) -> Real {
    let r2 = a * a + b * b;
    if r2 == 0.0 {
        return -1.0;
    }
    (r2 - c * c) / r2
}

/// The branch σ on which `theta` is a root: the one whose root lies nearer `theta`.
pub fn branch_of(a: Real, b: Real, c: Real, theta: Real) -> Real {
    let dist = |sigma: Real| match solve(a, b, c, sigma) {
        Some(root) => angle_diff(root, theta).abs(),
        None => Real::INFINITY,
    };
    if dist(1.0) <= dist(-1.0) {
        1.0
    } else {
        -1.0
    }
}

/// `x − y` wrapped into (−π, π].
pub fn angle_diff(x: Real, y: Real) -> Real {
    let d = (x - y).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_branches_satisfy_the_equation() {
        for &(a, b, c) in &[(3.0, 4.0, 1.0), (-2.0, 0.5, 1.2), (1.0, 1e-9, -0.5), (0.3, -2.0, 0.3)] {
            for sigma in [1.0, -1.0] {
                let t = solve(a, b, c, sigma).unwrap();
                let r: Real = a * t.cos() + b * t.sin() + c;
                assert!(r.abs() < 1e-12, "{a} {b} {c} {sigma}: residual {r}");
                let (co, si) = cos_sin_of_half_angle(solve_half_angle(a, b, c, sigma).unwrap());
                assert!((co - t.cos()).abs() < 1e-14 && (si - t.sin()).abs() < 1e-14);
                assert_eq!(branch_of(a, b, c, t), sigma);
            }
        }
    }

    #[test]
    fn a_discriminant_within_rounding_of_zero_is_the_double_root() {
        // A tangent case: A² + B² = C² exactly in reals, a few ulps off in floating point.
        let (a, b) = (0.1_f64, 0.7_f64);
        let c = (a * a + b * b).sqrt() * (1.0 + 2.0 * Real::EPSILON);
        assert!(a * a + b * b - c * c < 0.0, "the case must round below zero");
        let t = solve(a, b, c, 1.0).expect("the dead centre is a pose");
        // The double root's residual is the 2-ulp shortfall itself (about 1.6e-16), not 1e-7.
        let r: Real = a * t.cos() + b * t.sin() + c;
        assert!(r.abs() <= 8.0 * Real::EPSILON * c, "residual {r:e}");
        // Clearly beyond reach is still no root.
        assert_eq!(solve(a, b, c * (1.0 + 1e-9), 1.0), None);
    }

    #[test]
    fn no_root_when_discriminant_negative() {
        assert_eq!(solve(1.0, 1.0, 2.0, 1.0), None);
        assert!(margin(1.0, 1.0, 2.0) < 0.0);
    }
}
