//! One-dimensional root finding on the closed form.

use crate::math::Real;

/// Brent's method ran out of iterations: the bracket it had narrowed to (issue 27: it returned
/// `Ok` with whatever it had, NaN where `f` gave one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NotConverged {
    pub lo: Real,
    pub hi: Real,
}

/// A root of `f` in [a, b] with f(a) = fa and f(b) = fb of opposite signs, by Brent's method
/// (Brent 1973, as in Numerical Recipes' zbrent) to full precision; [`NotConverged`] (in the
/// caller's error) where 200 iterations do not settle it or `f` gives a NaN.
pub(crate) fn brent<E: From<NotConverged>>(
    mut a: Real,
    mut b: Real,
    mut fa: Real,
    mut fb: Real,
    f: impl Fn(Real) -> Result<Real, E>,
) -> Result<Real, E> {
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        // A value that is not a number gives no sign to bracket by: no root can be claimed.
        if fb.is_nan() || fa.is_nan() {
            return Err(NotConverged { lo: a.min(b), hi: a.max(b) }.into());
        }
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * Real::EPSILON * b.abs() + 1e-16;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Err(NotConverged { lo: b.min(c), hi: b.max(c) }.into())
}

/// A root of `f` in [a, b] with f(a) = fa and f(b) = fb of opposite signs, by Newton's method
/// safeguarded by bisection (Numerical Recipes' rtsafe), `f` giving the value and the derivative.
/// Starts from `start` (or the secant point of the bracket); stops when a step no longer moves the iterate (to
/// a few ulps) and returns whichever of the last two has the smaller |f|. `Err` gives back the
/// bracket reached when `f` stops being finite (or fails to converge), for another method to
/// finish.
pub(crate) fn newton_bracketed(
    mut a: Real,
    mut b: Real,
    mut fa: Real,
    fb: Real,
    start: Option<Real>,
    f: impl Fn(Real) -> Option<(Real, Real)>,
) -> Result<Real, (Real, Real, Real, Real)> {
    let mut fb = fb;
    let mut x = start.unwrap_or_else(|| a - fa * (b - a) / (fb - fa));
    if !(x > a.min(b) && x < a.max(b)) {
        x = 0.5 * (a + b);
    }
    let Some((mut fx, mut dfx)) = f(x).filter(|(v, d)| v.is_finite() && d.is_finite()) else { return Err((a, b, fa, fb)) };
    for _ in 0..100 {
        if fx == 0.0 {
            return Ok(x);
        }
        if fx.signum() == fa.signum() {
            (a, fa) = (x, fx);
        } else {
            (b, fb) = (x, fx);
        }
        let mut next = x - fx / dfx;
        if !(next > a.min(b) && next < a.max(b)) {
            next = 0.5 * (a + b);
        }
        if next == x || next == a || next == b {
            return Ok(x);
        }
        let Some((fn_, dfn)) = f(next).filter(|(v, d)| v.is_finite() && d.is_finite()) else { return Err((a, b, fa, fb)) };
        if (next - x).abs() <= 4.0 * Real::EPSILON * x.abs().max(1.0) {
            return Ok(if fn_.abs() <= fx.abs() { next } else { x });
        }
        (x, fx, dfx) = (next, fn_, dfn);
    }
    Err((a, b, fa, fb))
}

/// The edge of the interval where `ok` holds, going from `start` (where it holds) in direction
/// `dir` (±1): stepping by `step` at most `limit` far, then bisecting the first failing step to
/// full precision. Returns the last point where `ok` holds (`start + dir·limit` if it never fails).
pub(crate) fn edge(start: Real, dir: Real, step: Real, limit: Real, ok: impl Fn(Real) -> bool) -> Real {
    let mut good = start;
    let mut bad = None;
    let steps = (limit / step).ceil() as usize;
    for i in 1..=steps {
        let x = start + dir * (i as Real * step).min(limit);
        if ok(x) {
            good = x;
        } else {
            bad = Some(x);
            break;
        }
    }
    let Some(bad) = bad else { return good };
    bisect(good, bad, ok)
}

/// The boundary between `good` (where `ok` holds) and `bad` (where it does not), by bisection to
/// full precision (until the midpoint is one of the ends): the last point found where `ok` holds.
pub(crate) fn bisect(mut good: Real, mut bad: Real, ok: impl Fn(Real) -> bool) -> Real {
    for _ in 0..200 {
        let mid = 0.5 * (good + bad);
        if mid == good || mid == bad {
            break;
        }
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// The maximum of `g` on [a, b] (one turning point there, or none and the maximum at an end), by
/// golden-section search to a few ulps. Returns the four points it ended on: the final bracket and
/// its two inner points (the caller picks the best of them, and of any it knows).
pub(crate) fn golden_max(mut a: Real, mut b: Real, g: impl Fn(Real) -> Real) -> [Real; 4] {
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
    [a, b, x1, x2]
}

#[cfg(test)]
mod tests {
    use super::{bisect, brent, golden_max, NotConverged};

    #[test]
    fn bisection_finds_the_boundary_to_the_ulp() {
        let x = bisect(0.0, 2.0, |x| x * x <= 2.0);
        assert!(x * x <= 2.0 && f64::from_bits(x.to_bits() + 1).powi(2) > 2.0, "{x}");
    }

    #[test]
    fn golden_section_finds_the_maximum_and_an_end_when_there_is_no_turning_point() {
        let p = golden_max(0.0, 3.0, |x| -(x - 1.25_f64).powi(2));
        assert!(p.iter().all(|x| (x - 1.25).abs() < 1e-7), "{p:?}");
        let p = golden_max(0.0, 3.0, |x| x);
        assert!(p.iter().any(|&x| (x - 3.0).abs() < 1e-12), "{p:?}");
    }

    #[test]
    fn edge_is_found_to_full_precision() {
        let e = super::edge(0.0, 1.0, 0.3, 10.0, |x| x <= 2.0_f64.sqrt());
        assert_eq!(e, 2.0_f64.sqrt());
        let e = super::edge(1.0, -1.0, 0.25, 5.0, |x| x >= -0.7);
        assert_eq!(e, -0.7);
        assert_eq!(super::edge(0.0, 1.0, 0.3, 1.0, |_| true), 1.0, "never fails: the limit");
    }

    #[test]
    fn newton_finds_a_root_to_full_precision() {
        let f = |x: f64| Some((x * x - 2.0, 2.0 * x));
        let r = super::newton_bracketed(0.0, 2.0, -2.0, 2.0, None, f).unwrap();
        assert!((r - 2f64.sqrt()).abs() <= 2.0 * f64::EPSILON, "{r}");
        // A Newton step out of the bracket (a flat start) bisects instead.
        let g = |x: f64| Some((x.powi(3) - 0.001, 3.0 * x * x));
        let r = super::newton_bracketed(-1.0, 1.0, -1.001, 0.999, Some(0.9), g).unwrap();
        assert!((r - 0.1).abs() <= 4.0 * f64::EPSILON, "{r}");
        // Non-finite on the way: the bracket comes back.
        assert!(super::newton_bracketed(0.0, 2.0, -2.0, 2.0, None, |_| None).is_err());
    }

    #[test]
    fn brent_finds_a_root_to_full_precision() {
        let r = brent(0.0, 2.0, -2.0, 2.0, |x: f64| Ok::<_, NotConverged>(x * x - 2.0)).unwrap();
        assert!((r - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON, "{r}");
        // A step function converges to its jump, by bisection.
        let r = brent(0.0, 1.0, -1.0, 1.0, |x: f64| Ok::<_, NotConverged>(if x < 0.3 { -1.0 } else { 1.0 })).unwrap();
        assert!((r - 0.3).abs() < 1e-15, "{r}");
    }

    /// A NaN of `f` leaves Brent's bracket unsettled: an error, not `Ok` with a made-up root.
    #[test]
    fn brent_that_does_not_converge_is_an_error() {
        let r = brent(0.0, 1.0, -1.0, 1.0, |x: f64| Ok::<_, NotConverged>(if x > 0.3 { f64::NAN } else { -1.0 }));
        assert!(r.is_err(), "{r:?}");
    }
}
