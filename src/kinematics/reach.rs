//! The reach of a corner: where the closed form has a pose, and poses by wheel travel.
//!
//! The reachable λ at a rack and the reachable rack at a λ are found by stepping out from the
//! design and bisecting the edge ([`roots::edge`]). A [`RackSlice`] is the corner at one rack with
//! the λ interval on which W_z(λ) is monotonic around the design (its ends pinned down by
//! [`roots::bisect`] and, at a turning point of W_z, [`roots::golden_max`]), so that a travel has
//! one pose; [`check_design_ranges`] holds a design's own travel and rack ranges to it.

use super::corner::{Corner, Pose, PoseError, LAMBDA_SEARCH};
use super::roots;
use crate::design::{Axle, Design, DesignError};
use crate::math::{deg, Real, Vector3};
use rustc_hash::FxHashMap;
use std::sync::Arc;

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

/// The λ spacing (deg) at which [`Corner::lambda_range`] looks for reach away from the design λ,
/// at a rack where the design λ has none: a reachable interval narrower than this can be missed.
pub const REACH_SCAN_DEG: Real = 0.25;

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
pub(super) struct SliceCache(std::sync::Mutex<FxHashMap<u64, Arc<SliceBounds>>>);

impl Clone for SliceCache {
    fn clone(&self) -> Self {
        SliceCache::default()
    }
}

/// The design's default sweeps must be reachable: its travel (−droop … bump at rack 0) and its
/// rack range (at travel 0). The error names the key and gives the reachable range.
pub fn check_design_ranges(design: &Design, corner: &Corner) -> Result<(), DesignError> {
    let slice = corner.at_rack(0.0).map_err(|e| design.error_at("hardpoints", e.to_string()))?;
    let (min, max) = slice.travel_range();
    let fmt = |v: Real| format!("{v:.3}");
    for (key, t, ok) in [
        ("travel.bump", design.travel.bump, design.travel.bump <= max),
        ("travel.droop", -design.travel.droop, -design.travel.droop >= min),
    ] {
        if !ok || slice.pose_at_travel(t).is_err() {
            return Err(design
                .error_at(key, format!("travel {} mm is beyond the reachable travel {} … {} mm (at rack 0)", fmt(t), fmt(min), fmt(max))));
        }
    }
    if let Some(r) = design.rack {
        if let Some(rack) = corner.first_rack_without_travel(0.0, &design.default_rack()) {
            {
                let reach = corner.rack_range_at_travel(0.0).unwrap_or((0.0, 0.0));
                return Err(design.error_at(
                    "rack.travel",
                    format!(
                        "rack [{}, {}] mm goes beyond reach: at travel 0 the rack cannot reach {} mm (reachable at travel 0: {} … {} mm)",
                        fmt(r.min),
                        fmt(r.max),
                        fmt(rack),
                        fmt(reach.0),
                        fmt(reach.1)
                    ),
                ));
            }
        }
    }
    Ok(())
}

impl Corner {
    /// Whether the closed form has a pose at (λ, rack) on the design's branches.
    pub fn reachable(&self, lambda: Real, rack: Real) -> bool {
        self.try_pose(lambda, rack).is_some()
    }

    /// The reachable interval of λ (rad) at `rack` containing the design λ₀, found by stepping out
    /// from λ₀ and bisecting the edge to full precision. Where λ₀ itself is unreachable at `rack`
    /// (a rack the tie rod reaches only in bump or droop), the reachable interval nearest λ₀
    /// (within [`LAMBDA_SEARCH`], sampled every [`REACH_SCAN_DEG`]); `None` where there is none.
    pub fn lambda_range(&self, rack: Real) -> Option<(Real, Real)> {
        let lambda0 = self.design_pose.lambda;
        let anchor = if self.reachable(lambda0, rack) { lambda0 } else { self.nearest_reachable_lambda(rack)? };
        let step = 1.0_f64.to_radians();
        let edge = |dir: Real| roots::edge(anchor, dir, step, LAMBDA_SEARCH, |x| self.reachable(x, rack));
        Some((edge(-1.0), edge(1.0)))
    }

    /// The reachable λ nearest the design λ₀ at `rack`, scanning out from λ₀ on both sides at once.
    fn nearest_reachable_lambda(&self, rack: Real) -> Option<Real> {
        let lambda0 = self.design_pose.lambda;
        let step = REACH_SCAN_DEG.to_radians();
        let steps = (LAMBDA_SEARCH / step).ceil() as usize;
        (1..=steps)
            .flat_map(|i| [-1.0, 1.0].map(|dir| lambda0 + dir * (i as Real * step).min(LAMBDA_SEARCH)))
            .find(|&l| self.reachable(l, rack))
    }

    /// The reachable rack interval at lower arm angle `lambda`, by stepping out from rack 0 and
    /// bisecting; `None` when rack 0 itself is unreachable there.
    pub fn rack_range_at(&self, lambda: Real) -> Option<(Real, Real)> {
        let arms = self.try_arms(lambda)?;
        if self.axle == Axle::Rear {
            return self.knuckle(&arms, 0.0).map(|_| (0.0, 0.0));
        }
        self.rack_interval(|r| self.knuckle(&arms, r).is_some())
    }

    /// The interval around rack 0 where `ok` holds, by stepping out from rack 0 and bisecting each
    /// edge; `None` when it fails at rack 0.
    fn rack_interval(&self, ok: impl Fn(Real) -> bool) -> Option<(Real, Real)> {
        if !ok(0.0) {
            return None;
        }
        let limit = 4.0 * self.tie_rod_length + 4.0 * self.steer_radius;
        // A twentieth of the steering arm, but never more than 400 steps to the limit.
        let step = (self.steer_radius / 20.0).max(limit / 400.0);
        let edge = |dir: Real| roots::edge(0.0, dir, step, limit, &ok);
        Some((edge(-1.0), edge(1.0)))
    }

    /// `rack` is beyond reach at travel 0: the error gives the rack range there.
    pub fn rack_error(&self, rack: Real) -> PoseError {
        let (min, max) = self.rack_range_at_travel(0.0).unwrap_or((0.0, 0.0));
        PoseError::Rack { rack, travel: 0.0, min, max }
    }

    /// The reachable rack interval at wheel travel `travel` (mm), the one containing rack 0, by
    /// stepping out from rack 0 and bisecting the edge: the racks at which
    /// [`Corner::pose_at_travel`] has a pose. `None` when rack 0 has none.
    pub fn rack_range_at_travel(&self, travel: Real) -> Option<(Real, Real)> {
        let ok = |r: Real| {
            self.check_rack(r).is_ok()
                && self.bounds(r).is_some_and(|bounds| RackSlice { corner: self, rack: r, bounds }.pose_at_travel(travel).is_ok())
        };
        if self.axle == Axle::Rear {
            return ok(0.0).then_some((0.0, 0.0));
        }
        self.rack_interval(ok)
    }

    pub(super) fn lambda_error(&self, lambda: Real, rack: Real) -> PoseError {
        match self.lambda_range(rack) {
            Some((lo, hi)) => PoseError::Lambda { lambda_deg: deg(lambda), rack, min_deg: deg(lo), max_deg: deg(hi) },
            None => self.rack_error(rack),
        }
    }

    /// Poses by wheel travel at one rack position: see [`RackSlice`].
    pub fn at_rack(&self, rack: Real) -> Result<RackSlice<'_>, PoseError> {
        self.check_rack(rack)?;
        let bounds = self.bounds(rack).ok_or_else(|| self.rack_error(rack))?;
        Ok(RackSlice { corner: self, rack, bounds })
    }

    /// The slice bounds at `rack`, from the memo or found (and kept); `None` where the design λ
    /// has no pose at `rack`.
    fn bounds(&self, rack: Real) -> Option<Arc<SliceBounds>> {
        let key = (rack + 0.0).to_bits();
        if let Some(b) = self.slices.0.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return Some(b);
        }
        let b = Arc::new(self.slice_bounds(rack)?);
        if let Ok(mut m) = self.slices.0.lock() {
            if m.len() > 4096 {
                m.clear();
            }
            m.insert(key, b.clone());
        }
        Some(b)
    }

    fn slice_bounds(&self, rack: Real) -> Option<SliceBounds> {
        let (lo, hi) = self.lambda_range(rack)?;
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
            let (a, b) = match end {
                None => (before.0, prev.0),
                // Beyond reach at `l`: the edge lies in (prev, l).
                Some((l, false)) => (before.0, roots::bisect(prev.0, l, |x| wz(x).is_finite())),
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
            let [a, b, x1, x2] = roots::golden_max(a, b, g);
            // The best point seen, never one beyond reach.
            [a, b, x1, x2, prev.0].into_iter().filter(|&l| wz(l).is_finite()).fold(prev.0, |best, l| if g(l) > g(best) { l } else { best })
        };
        let (a, b) = (walk(lo), walk(hi));
        let wz_design = self.wheel_z(self.design_pose.lambda, rack);
        let knots = Knots::new(a, b, self.design_pose.lambda, |l| self.wheel_z_slope(l, rack));
        Some(SliceBounds { lambda_lo: a, lambda_hi: b, wz_lo: wz(a), wz_hi: wz(b), wz_design, knots })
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
    pub(super) fn solve_travel(&self, travel: Real, seen: impl Fn(Real, &Vector3, &Vector3)) -> Result<Real, PoseError> {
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
            return roots::newton_bracketed(a, b, fa, fb, self.bounds.knots.guess(i, target), newton)
                .map_or_else(|(a, b, fa, fb)| roots::brent(a, b, fa, fb, f), Ok);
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
        roots::newton_bracketed(a, b, fa, fb, None, newton).map_or_else(|(a, b, fa, fb)| roots::brent(a, b, fa, fb, f), Ok)
    }
}

#[cfg(test)]
mod tests {
    /// The rack range at travel 0 is what its name says (issue 27: it was the range at the design
    /// λ, 1.7 mm off on road-front): its ends have a pose at travel 0 and a step beyond has none;
    /// the design's check names it when the rack reaches past it.
    #[test]
    fn the_rack_range_at_travel_0_is_where_travel_0_has_a_pose() {
        for name in ["fsae-front.yaml", "road-front.yaml"] {
            let (design, corner) = crate::bundled(name);
            let (lo, hi) = corner.rack_range_at_travel(0.0).unwrap();
            for (end, out) in [(lo, lo - 1e-6), (hi, hi + 1e-6)] {
                assert!(corner.pose_at_travel(0.0, end).is_ok(), "{name}: {end}");
                assert!(corner.pose_at_travel(0.0, out).is_err(), "{name}: {out}");
            }
            let mut wide = design.clone();
            wide.rack = Some(crate::design::RackTravel { min: lo - 5.0, max: hi + 5.0 });
            let msg = super::check_design_ranges(&wide, &corner).unwrap_err().to_string();
            assert!(msg.contains(&format!("reachable at travel 0: {lo:.3} … {hi:.3} mm")), "{msg}");
        }
        // At a rack the design λ does not reach, the slice is the reachable λ interval nearest it:
        // travel 0 reaches further than the design λ does (it used to be refused there).
        let (_, corner) = crate::bundled("road-front.yaml");
        let at_design = corner.rack_range_at(corner.design_pose().lambda).unwrap();
        let at_travel = corner.rack_range_at_travel(0.0).unwrap();
        assert!(at_travel.1 > at_design.1 + 1.0, "{at_design:?} {at_travel:?}");
    }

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
                    let racks = crate::math::linspace(lo, hi, if rear { 1 } else { 61 });
                    let want = racks.iter().copied().find(|&r| corner.pose_at_travel(travel, r).is_err());
                    let got = corner.first_rack_without_travel(travel, &racks);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{name} travel {travel} racks {lo} … {hi}");
                }
            }
        }
    }
}
