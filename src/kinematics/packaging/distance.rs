//! Exact signed distances between the packaging solids (docs/packaging.md): the wheel's ring (an
//! annular cylinder), capsules (a segment and a radius) and spheres. Negative by the depth of an
//! overlap. Pure geometry, mm.
//!
//! Capsule–capsule is segment–segment minus the radii, closed form (Ericson, *Real-Time Collision
//! Detection* §5.1.9). parry3d has the query, but its releases on our nalgebra 0.33 are the 0.17 line
//! (current parry is on glam), it is f32 unless one takes the separate parry3d-f64, and it would
//! add a second geometry stack to the build for forty lines; the ring has no primitive there anyway.
//!
//! The ring to a sphere is closed form; the ring to a capsule is a 1D minimum along the segment,
//! found by branch and bound with lower bounds that hold (docs/packaging.md has the argument), so
//! the answer is within [`RING_TOLERANCE`] of the true distance, never a guess.

use crate::math::{Point3, Real, UnitVector3, Vector3};

/// The ring–capsule search stops when no unexplored piece of the segment can be closer than the best
/// point found by more than this, mm.
pub const RING_TOLERANCE: Real = 0.0005;

/// A capsule: the points within `radius` of the segment `a`–`b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    pub a: Point3,
    pub b: Point3,
    pub radius: Real,
}

/// A sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: Point3,
    pub radius: Real,
}

/// The wheel solid: the points at distance `inner ≤ ρ ≤ outer` from the axis through `center`
/// along `axis`, within ±`half_width` of `center` along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    pub center: Point3,
    pub axis: UnitVector3,
    pub inner: Real,
    pub outer: Real,
    pub half_width: Real,
}

impl Ring {
    /// The signed distance from (ρ, z) to the ring's rectangle in its meridian half-plane: ρ the
    /// distance from the axis, z along it from the centre. A solid of revolution's nearest point to
    /// p lies in p's meridian half-plane, so this is the 3D signed distance.
    #[inline]
    fn meridian(&self, rho: Real, z: Real) -> Real {
        let mid = 0.5 * (self.inner + self.outer);
        let half = 0.5 * (self.outer - self.inner);
        let qx = (rho - mid).abs() - half;
        let qy = z.abs() - self.half_width;
        let (ox, oy) = (qx.max(0.0), qy.max(0.0));
        // Not `hypot`: its care for overflow costs more than the whole rest here, and millimetres
        // squared are far from overflowing.
        let outside = (ox * ox + oy * oy).sqrt();
        outside + qx.max(qy).min(0.0)
    }

    /// The signed distance from `p` to the ring (negative inside it).
    pub fn signed_distance(&self, p: &Point3) -> Real {
        let v = p - self.center;
        let z = v.dot(&self.axis);
        let rho = (v - self.axis.into_inner() * z).norm();
        self.meridian(rho, z)
    }

    /// The signed distance from the ring to a sphere.
    pub fn to_sphere(&self, s: &Sphere) -> Real {
        self.signed_distance(&s.center) - s.radius
    }

    /// The signed distance from the ring to a capsule, to [`RING_TOLERANCE`], and the arc length
    /// along the segment from `a` of the point found. `bound`: stop early (returning a value ≥
    /// `bound`) once the capsule is known to be no nearer than it: the caller's best so far.
    pub fn to_capsule(&self, c: &Capsule, bound: Real) -> (Real, Real) {
        let (s, d, _) = RingSegment::new(self, c).min(bound + c.radius);
        (d - c.radius, s)
    }

    /// A proven lower bound of the clearance of each of `out.len()` equal pieces of a capsule
    /// (from `a` to `b`), each within [`RING_TOLERANCE`] of the piece's clearance or, where that is
    /// at least `bounds[k]`, at least `bounds[k] − RING_TOLERANCE` (the search stops there).
    pub fn capsule_piece_lowers(&self, c: &Capsule, bounds: &[Real], out: &mut [Real]) {
        let seg = RingSegment::new(self, c);
        let n = out.len();
        let mut a = seg.at(0.0);
        for (k, o) in out.iter_mut().enumerate() {
            let b = seg.at(seg.len * (k + 1) as Real / n as Real);
            let bound = bounds[k] + c.radius;
            // Most pieces are far: their ends' bound settles them without a search.
            *o = if b.s <= a.s {
                a.f.min(b.f)
            } else {
                let lower = seg.lower_bound(&a, &b);
                if lower >= bound - RING_TOLERANCE {
                    lower
                } else {
                    seg.min_between(a, b, bound).1
                }
            } - c.radius;
            a = b;
        }
    }
}

/// A point of the segment: its arc length s, its signed distance f, and its (ρ, z).
#[derive(Debug, Clone, Copy)]
struct Knot {
    s: Real,
    f: Real,
    rho: Real,
    z: Real,
}

/// A piece of the segment between two evaluated points.
type Piece = (Knot, Knot);

/// The deepest the halving goes: a piece narrower than [`RING_TOLERANCE`] is never halved, so the
/// depth is at most log2(length / tolerance) + 1, below 64 for any segment shorter than 10¹⁵ mm.
const MAX_DEPTH: usize = 64;

/// A search's state: the best point so far, the evaluations, the bound of the pieces the caps left.
struct Search {
    best: Knot,
    bound: Real,
    evaluations: usize,
    capped: Real,
}

/// A segment in the ring's frame: z(s) = z0 + s·dz, the radial vector r0 + s·dr (s in mm).
struct RingSegment<'a> {
    ring: &'a Ring,
    len: Real,
    z0: Real,
    dz: Real,
    r0: Vector3,
    dr: Vector3,
}

impl<'a> RingSegment<'a> {
    fn new(ring: &'a Ring, c: &Capsule) -> RingSegment<'a> {
        let ax = ring.axis.into_inner();
        let d = c.b - c.a;
        let len = d.norm();
        let u = if len > 0.0 { d / len } else { Vector3::zeros() };
        let v = c.a - ring.center;
        let z0 = v.dot(&ax);
        let dz = u.dot(&ax);
        RingSegment { ring, len, z0, dz, r0: v - ax * z0, dr: u - ax * dz }
    }

    #[inline]
    fn rho(&self, s: Real) -> Real {
        (self.r0 + self.dr * s).norm()
    }

    #[inline]
    fn at(&self, s: Real) -> Knot {
        let (rho, z) = (self.rho(s), self.z0 + self.dz * s);
        Knot { s, f: self.ring.meridian(rho, z), rho, z }
    }

    /// The smallest ρ on [s0, s1] (ρ(s) is the norm of an affine function: convex, closed form).
    fn min_rho(&self, a: &Knot, b: &Knot) -> Real {
        let dd = self.dr.norm_squared();
        if dd == 0.0 {
            return a.rho;
        }
        let s = -self.r0.dot(&self.dr) / dd;
        if s <= a.s {
            a.rho
        } else if s >= b.s {
            b.rho
        } else {
            self.rho(s)
        }
    }

    /// A lower bound of the signed distance on the piece between knots `a` and `b`. Three kinds,
    /// each valid on its own, and their largest is taken (docs/packaging.md):
    /// - the sides: the signed distance is never below any side's signed distance (ρ − outer,
    ///   inner − ρ, |z| − half_width), and each side's minimum on the piece is exact (ρ is convex,
    ///   inner − ρ concave, z affine);
    /// - Lipschitz: a signed distance changes by at most the distance moved;
    /// - semiconcavity: where the distance is ≥ δ > 0 on the whole piece (δ the larger of the two
    ///   bounds above), f'' ≤ 1/δ along it, so f lies above its chord less (s − s0)(s1 − s)/(2δ).
    fn lower_bound(&self, a: &Knot, b: &Knot) -> Real {
        let delta = self.sides_and_lipschitz(a, b);
        if delta > 0.0 {
            return delta.max(self.semiconcave(a, b, delta));
        }
        delta
    }

    /// Whether [`RingSegment::lower_bound`] of the piece is at least `cut`, without its
    /// semiconcave part where the others already are.
    fn prunes(&self, a: &Knot, b: &Knot, cut: Real) -> bool {
        let delta = self.sides_and_lipschitz(a, b);
        delta >= cut || (delta > 0.0 && self.semiconcave(a, b, delta) >= cut)
    }

    /// The largest of the sides' and the Lipschitz bounds of [`RingSegment::lower_bound`].
    #[inline]
    fn sides_and_lipschitz(&self, a: &Knot, b: &Knot) -> Real {
        let r = self.ring;
        let w = b.s - a.s;
        let lipschitz = 0.5 * (a.f + b.f - w);
        let inner = r.inner - a.rho.max(b.rho);
        // |z| on the piece: its minimum is 0 where z changes sign, else the smaller end.
        let faces = if a.z * b.z <= 0.0 { -r.half_width } else { a.z.abs().min(b.z.abs()) - r.half_width };
        let mut delta = lipschitz.max(inner).max(faces);
        // ρ − outer needs the piece's smallest ρ: only worth it where the piece reaches past the tyre.
        if a.rho.min(b.rho) > r.outer {
            delta = delta.max(self.min_rho(a, b) - r.outer);
        }
        delta
    }

    /// The semiconcave bound of [`RingSegment::lower_bound`] where the distance is at least
    /// `delta` > 0 on the piece.
    #[inline]
    fn semiconcave(&self, a: &Knot, b: &Knot, delta: Real) -> Real {
        let w = b.s - a.s;
        let k = 1.0 / (2.0 * delta);
        // min over [0, w] of f0 + (f1 − f0)·x/w − k·x·(w − x): a convex quadratic in x.
        let slope = (b.f - a.f) / w;
        let x = ((k * w - slope) / (2.0 * k)).clamp(0.0, w);
        a.f + slope * x - k * x * (w - x)
    }

    /// The smallest signed distance on the segment, where (s, value), and a proven lower bound of
    /// it, to [`RING_TOLERANCE`]; stops early with a value ≥ `bound` once no point can be below it
    /// (the lower bound is then at least `bound − RING_TOLERANCE`).
    fn min(&self, bound: Real) -> (Real, Real, Real) {
        let k0 = self.at(0.0);
        if self.len == 0.0 {
            return (0.0, k0.f, k0.f);
        }
        let (best, lower) = self.min_between(k0, self.at(self.len), bound);
        (best.s, best.f, lower)
    }

    /// As [`RingSegment::min`] on the piece between two knots: the best point and the lower bound.
    fn min_between(&self, k0: Knot, k1: Knot, bound: Real) -> (Knot, Real) {
        let best = if k0.f <= k1.f { k0 } else { k1 };
        if k1.s <= k0.s {
            return (best, best.f);
        }
        // Depth first, the nearer half first; a few dozen pieces at most in practice. By recursion
        // rather than a stack array: nothing to set up for a capsule settled by its first bound.
        let mut search = Search { best, bound, evaluations: 2, capped: Real::INFINITY };
        self.descend(k0, k1, 0, &mut search);
        let Search { best, capped, .. } = search;
        (best, (best.f.min(bound) - RING_TOLERANCE).min(capped))
    }

    /// [`RingSegment::min_between`]'s search of the piece between knots `a` and `b`, `depth`
    /// halvings down.
    fn descend(&self, a: Knot, b: Knot, depth: usize, search: &mut Search) {
        let cut = search.best.f.min(search.bound) - RING_TOLERANCE;
        if self.prunes(&a, &b, cut) {
            return;
        }
        let m = self.at(0.5 * (a.s + b.s));
        search.evaluations += 1;
        if m.f < search.best.f {
            search.best = m;
        }
        // A piece below the tolerance's width cannot hide a lower point (Lipschitz: its halves
        // are within a quarter of it of their ends).
        if b.s - a.s <= RING_TOLERANCE {
            return;
        }
        // The evaluation cap guards against a pathological input looping, the depth's against a
        // segment longer than 10¹⁵ mm: a piece left there keeps its own bound.
        if search.evaluations > 1 << 16 || depth >= MAX_DEPTH {
            search.capped = search.capped.min(self.lower_bound(&a, &m)).min(self.lower_bound(&m, &b));
            return;
        }
        let (near, far): (Piece, Piece) = if a.f < b.f { ((a, m), (m, b)) } else { ((m, b), (a, m)) };
        self.descend(near.0, near.1, depth + 1, search);
        self.descend(far.0, far.1, depth + 1, search);
    }
}

/// The closest points of segments p1–q1 and p2–q2: parameters (s, t) in [0, 1] and the distance.
pub fn segment_segment(p1: &Point3, q1: &Point3, p2: &Point3, q2: &Point3) -> (Real, Real, Real) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t) = if a <= Real::EPSILON && e <= Real::EPSILON {
        (0.0, 0.0)
    } else if a <= Real::EPSILON {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= Real::EPSILON {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            // Parallel segments (denom 0): any s, take 0.
            let mut s = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let c1 = p1 + d1 * s;
    let c2 = p2 + d2 * t;
    (s, t, (c1 - c2).norm())
}

/// The signed distance between two capsules (negative by the depth of their overlap).
pub fn capsule_capsule(x: &Capsule, y: &Capsule) -> Real {
    segment_segment(&x.a, &x.b, &y.a, &y.b).2 - x.radius - y.radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;

    fn ring() -> Ring {
        Ring {
            center: point([0.0, 600.0, 228.0]),
            axis: UnitVector3::new_normalize(Vector3::new(0.05, 1.0, -0.02)),
            inner: 165.0,
            outer: 235.0,
            half_width: 100.0,
        }
    }

    /// The segment search against dense sampling of the same exact point distance: never above
    /// the sampled minimum by more than the tolerance, never below the truth (it returns a
    /// point's value).
    #[test]
    fn the_capsule_search_finds_the_sampled_minimum() {
        let r = ring();
        let mut worst: Real = 0.0;
        for i in 0..400 {
            let f = |k: u32| ((i as Real + 1.0) * (k as Real * 0.618034 + 0.1)).sin();
            let a = point([300.0 * f(1), 600.0 + 300.0 * f(2), 228.0 + 300.0 * f(3)]);
            let b = point([300.0 * f(4), 600.0 + 300.0 * f(5), 228.0 + 300.0 * f(6)]);
            let c = Capsule { a, b, radius: 8.0 };
            let (d, s) = r.to_capsule(&c, Real::INFINITY);
            let n = 20_000;
            let sampled =
                (0..=n).map(|k| r.signed_distance(&(a + (b - a) * (k as Real / n as Real)))).fold(Real::INFINITY, Real::min) - 8.0;
            // The sampling's own error: at most half a step (Lipschitz).
            let step = (b - a).norm() / n as Real;
            assert!(d <= sampled + RING_TOLERANCE + 1e-12, "{i}: search {d} > sampled {sampled}");
            assert!(d >= sampled - step / 2.0 - 1e-12, "{i}: search {d} below sampled {sampled}");
            let at = r.signed_distance(&(a + (b - a).normalize() * s)) - 8.0;
            assert!((at - d).abs() < 1e-9);
            worst = worst.max(d - sampled);
        }
        assert!(worst < RING_TOLERANCE, "{worst}");
    }

    /// Each piece's lower bound (the domain search's per-piece bound) against dense sampling of
    /// the piece: never above its sampled minimum, within the tolerance of it when searched to the
    /// end, and at least the bound less the tolerance where the search stopped there. Meant to
    /// catch a lower bound returned without the tolerance (above the sampled minimum on some piece);
    /// that mutation has not been run yet.
    #[test]
    fn the_piece_lower_bounds_hold() {
        let r = ring();
        for i in 0..200 {
            let f = |k: u32| ((i as Real + 2.0) * (k as Real * 0.618034 + 0.2)).sin();
            let a = point([250.0 * f(1), 600.0 + 250.0 * f(2), 228.0 + 250.0 * f(3)]);
            let b = point([250.0 * f(4), 600.0 + 250.0 * f(5), 228.0 + 250.0 * f(6)]);
            let c = Capsule { a, b, radius: 8.0 };
            let sampled = |u: usize| {
                let n = 4000;
                let (s0, s1) = (u as Real / 4.0, (u + 1) as Real / 4.0);
                (0..=n)
                    .map(|k| r.signed_distance(&(a + (b - a) * (s0 + (s1 - s0) * k as Real / n as Real))))
                    .fold(Real::INFINITY, Real::min)
                    - 8.0
            };
            let (mut full, mut stopped) = ([0.0; 4], [0.0; 4]);
            r.capsule_piece_lowers(&c, &[Real::INFINITY; 4], &mut full);
            let bounds = [0.0, 20.0, 40.0, 60.0];
            r.capsule_piece_lowers(&c, &bounds, &mut stopped);
            // The sampling's own error: at most half a step (Lipschitz).
            let step = (b - a).norm() / 4.0 / 4000.0;
            for u in 0..4 {
                let m = sampled(u);
                assert!(full[u] <= m + 1e-9 && full[u] >= m - step / 2.0 - RING_TOLERANCE - 1e-9, "{i}/{u}: {} vs sampled {m}", full[u]);
                assert!(stopped[u] <= m + 1e-9, "{i}/{u}: {} above sampled {m}", stopped[u]);
                assert!(
                    stopped[u] >= m.min(bounds[u]) - step / 2.0 - RING_TOLERANCE - 1e-9,
                    "{i}/{u}: {} vs {m}, bound {}",
                    stopped[u],
                    bounds[u]
                );
            }
        }
    }

    #[test]
    fn segment_segment_against_sampling() {
        for i in 0..200 {
            let f = |k: u32| ((i as Real + 3.0) * (k as Real * 0.754877 + 0.3)).sin() * 100.0;
            let (p1, q1, p2, q2) =
                (point([f(1), f(2), f(3)]), point([f(4), f(5), f(6)]), point([f(7), f(8), f(9)]), point([f(10), f(11), f(12)]));
            let (_, _, d) = segment_segment(&p1, &q1, &p2, &q2);
            let n = 400;
            let mut best = Real::INFINITY;
            for j in 0..=n {
                let x = p1 + (q1 - p1) * (j as Real / n as Real);
                // Point to segment, exact.
                let e = q2 - p2;
                let t = ((x - p2).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                best = best.min((x - (p2 + e * t)).norm());
            }
            assert!(d <= best + 1e-9 && d >= best - (q1 - p1).norm() / n as Real, "{i}: {d} vs {best}");
        }
    }
}
