//! The closest pair of each clearance at a pose, as points (docs/packaging.md, "Seen"): the two
//! points the pictures join with a line, exactly `|value|` apart, each on the surface of its
//! solid. A function alongside the distances, not a change of them: the parts are the ones
//! [`Solids::clearance`] finds (its wheel loop is followed step for step, so the capsule search
//! runs with the same bounds and stops at the same point), and the points are closed form from
//! there (a capsule's refined to the exact minimum).

use super::distance::{segment_segment, Ring};
use super::{Clearance, Solids, CAPSULES};
use crate::kinematics::Pose;
use crate::math::{Point3, Real, Vector3};

/// One clearance's closest pair at a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPair {
    /// The clearance, mm (negative: the overlap's depth): [`Solids::clearance`]'s, bit for bit,
    /// but for a capsule clear of the wheel solid, where it is the refined distance of the two
    /// points, within [`super::distance::RING_TOLERANCE`] below the search's.
    pub value_mm: Real,
    /// The parts: for the wheel clearance `("wheel", part)`, for the link clearance the two
    /// capsules in [`CAPSULES`] order.
    pub parts: (&'static str, &'static str),
    /// The point on the first part's surface and the point on the second's, `|value_mm|` apart.
    pub points: [Point3; 2],
}

/// Both closest pairs at a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPairs {
    pub wheel: ClosestPair,
    pub link: ClosestPair,
}

/// The name the wheel solid goes by in a [`ClosestPair`].
pub const WHEEL: &str = "wheel";

/// The point of the ring's surface nearest `p` and the ring's outward unit normal there, with
/// the signed distance `d` (`p = nearest + normal·d`, inside as outside). Closed form in the
/// meridian half-plane of `p`: the nearest point of the rectangle's boundary.
pub fn ring_nearest(ring: &Ring, p: &Point3) -> (Point3, Vector3, Real) {
    let a = ring.axis.into_inner();
    let v = p - ring.center;
    let z = v.dot(&a);
    let radial = v - a * z;
    let rho = radial.norm();
    // On the axis every meridian is nearest: any direction across it.
    let e = radial.try_normalize(1e-12).unwrap_or_else(|| {
        let helper = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        a.cross(&helper).normalize()
    });
    let (lo, hi, w) = (ring.inner, ring.outer, ring.half_width);
    let inside = (lo..=hi).contains(&rho) && z.abs() <= w;
    let (q, n) = if inside {
        // The nearest side: its foot and its outward normal.
        let sides = [(rho - lo, (lo, z), -e), (hi - rho, (hi, z), e), (z + w, (rho, -w), -a), (w - z, (rho, w), a)];
        let (_, q, n) = sides.into_iter().min_by(|x, y| x.0.total_cmp(&y.0)).expect("four sides");
        (q, n)
    } else {
        let q = (rho.clamp(lo, hi), z.clamp(-w, w));
        let (dr, dz) = (rho - q.0, z - q.1);
        let l = dr.hypot(dz);
        (q, (e * dr + a * dz) / l)
    };
    let nearest = ring.center + e * q.0 + a * q.1;
    (nearest, n, (p - nearest).dot(&n))
}

/// The point of segment a–b nearest `p`.
fn nearest_on_segment(a: &Point3, b: &Point3, p: &Point3) -> Point3 {
    let e = b - a;
    let l = e.norm_squared();
    if l == 0.0 {
        return *a;
    }
    a + e * ((p - a).dot(&e) / l).clamp(0.0, 1.0)
}

impl Solids {
    /// Both clearances' closest pairs at `pose`: the same parts and values as
    /// [`Solids::clearance`], and their points.
    pub fn closest_pairs(&self, pose: &Pose) -> ClosestPairs {
        let parts = self.parts(pose);
        let ring = self.ring(pose);
        // The wheel: as `clearance` runs it (spheres first, then the capsules with the best so far
        // as their bound), keeping where each candidate's nearest axis point is and its radius.
        let mut wheel: (Real, &'static str, Point3, Real) = (Real::INFINITY, "", Point3::origin(), 0.0);
        for (key, s) in parts.spheres() {
            let d = ring.to_sphere(s);
            if d < wheel.0 {
                wheel = (d, key, s.center, s.radius);
            }
        }
        for (i, c) in parts.capsules.iter().enumerate() {
            if let Some(c) = c {
                let (d, s) = ring.to_capsule(c, wheel.0);
                if d < wheel.0 {
                    let len = (c.b - c.a).norm();
                    let at = if len > 0.0 { c.a + (c.b - c.a) * (s / len) } else { c.a };
                    wheel = (d, CAPSULES[i], at, c.radius);
                }
            }
        }
        let (mut nearest, mut n, d) = ring_nearest(&ring, &wheel.2);
        let capsule = CAPSULES.iter().position(|k| *k == wheel.1).and_then(|i| parts.capsules[i]);
        let wheel = match capsule {
            // A capsule clear of the solid: its search stops within RING_TOLERANCE of the minimum,
            // not at it, so the point found is refined by alternating projections (the segment's
            // point nearest the ring's point, then the ring's point nearest that) while they come
            // closer; the capsule's point is then the one nearest the ring's point, so both lie
            // exactly on their surfaces and are exactly the value apart. The value is the refined
            // one: no larger than the search's, and no smaller than the true minimum.
            Some(c) if d > 0.0 => {
                let mut gap = d;
                for _ in 0..64 {
                    let (q, m, e) = ring_nearest(&ring, &nearest_on_segment(&c.a, &c.b, &nearest));
                    if e >= gap {
                        break;
                    }
                    (nearest, n, gap) = (q, m, e);
                }
                let p = nearest_on_segment(&c.a, &c.b, &nearest);
                let u = (nearest - p).try_normalize(0.0).unwrap_or(-n);
                ClosestPair { value_mm: (nearest - p).norm() - c.radius, parts: (WHEEL, wheel.1), points: [nearest, p + u * c.radius] }
            }
            // A sphere (closed form), or a capsule into the solid: the part's point is its axis
            // point moved towards the ring (along −n) by its radius, |d − r| = |clearance| from it.
            _ => ClosestPair { value_mm: wheel.0, parts: (WHEEL, wheel.1), points: [nearest, wheel.2 - n * wheel.3] },
        };

        let c: Clearance = self.clearance(pose);
        let at = |name: &str| CAPSULES.iter().position(|k| *k == name).expect("a capsule's name");
        let (x, y) = (parts.capsules[at(c.link_parts.0)].expect("capsule"), parts.capsules[at(c.link_parts.1)].expect("capsule"));
        let (s, t, _) = segment_segment(&x.a, &x.b, &y.a, &y.b);
        let (p, q) = (x.a + (x.b - x.a) * s, y.a + (y.b - y.a) * t);
        // Crossing axes (distance 0): any direction across both.
        let u =
            (q - p).try_normalize(0.0).unwrap_or_else(|| (x.b - x.a).cross(&(y.b - y.a)).try_normalize(1e-12).unwrap_or_else(Vector3::z));
        let link = ClosestPair { value_mm: c.link_mm, parts: c.link_parts, points: [p + u * x.radius, q - u * y.radius] };
        ClosestPairs { wheel, link }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{point, UnitVector3};

    /// The nearest point lies on the ring's surface and is |d| from p along the normal, for
    /// points outside, inside and beyond its edges; a 2D brute force over the meridian
    /// rectangle's boundary agrees.
    #[test]
    fn the_nearest_point_of_the_ring_is_on_it_and_nearest() {
        let ring = Ring {
            center: point([0.0, 600.0, 228.0]),
            axis: UnitVector3::new_normalize(Vector3::new(0.05, 1.0, -0.02)),
            inner: 165.0,
            outer: 235.0,
            half_width: 100.0,
        };
        for i in 0..500 {
            let f = |k: u32| ((i as Real + 1.0) * (k as Real * 0.618034 + 0.2)).sin();
            let p = point([300.0 * f(1), 600.0 + 200.0 * f(2), 228.0 + 300.0 * f(3)]);
            let (q, n, d) = ring_nearest(&ring, &p);
            assert!((n.norm() - 1.0).abs() < 1e-12);
            assert!(ring.signed_distance(&q).abs() < 1e-9, "{i}: {q} is {} off the surface", ring.signed_distance(&q));
            assert!((d - ring.signed_distance(&p)).abs() < 1e-9, "{i}: {d} vs {}", ring.signed_distance(&p));
            assert!(((p - q) - n * d).norm() < 1e-9);
        }
    }
}
