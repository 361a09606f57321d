//! Packaging (docs/packaging.md): the wheel solid and the parts as capsules and spheres at a pose,
//! the two clearances (`wheel_clearance_mm`, `link_clearance_mm`) and the worst of each over the
//! (travel, rack) domain ([`domain`]).

pub mod closest;
pub mod distance;
pub mod domain;
pub mod table;

pub use closest::{ClosestPair, ClosestPairs};
pub use distance::{Capsule, Ring, Sphere};
pub use domain::{worst_over, Domain, Worst, WorstPair};

use crate::design::{Design, DrivenBy, Packaging};
use crate::kinematics::Pose;
use crate::math::{Point3, Real};

/// The capsules' names, in the order pairs are written (`A+B`, A first).
pub const CAPSULES: [&str; 7] = ["upper_front_leg", "upper_rear_leg", "lower_front_leg", "lower_rear_leg", "tie_rod", "rod", "damper"];

const TIE_ROD: usize = 4;
const ROD: usize = 5;
const DAMPER: usize = 6;

/// What packaging needs of a design besides the pose: the sizes, the arms' chassis pivots and which
/// part drives the rod.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solids {
    pub sizes: Packaging,
    /// UF, UR, DF, DR.
    pivots: [Point3; 4],
    /// The actuation's kind: `Some(true)` rocker, `Some(false)` direct, `None` none.
    rocker: Option<bool>,
    driven_by: Option<DrivenBy>,
    /// The damper's chassis eye (fixed to the body).
    damper_chassis: Option<Point3>,
    /// The pairs the link clearance counts, (i, j) by [`CAPSULES`] index, i < j, j-major: the
    /// first `n_pairs` used.
    pairs: [(u8, u8); MAX_PAIRS],
    n_pairs: usize,
}

/// At most this many joint spheres.
pub const MAX_SPHERES: usize = 8;
/// At most this many pairs the link clearance counts (the tie rod and 4 legs, the rod and up to 4,
/// the damper and 6).
pub const MAX_PAIRS: usize = 14;

/// The parts at one pose: capsules by [`CAPSULES`] index (absent ones `None`) and the joint spheres.
#[derive(Debug, Clone, Copy)]
pub struct Parts {
    pub capsules: [Option<Capsule>; 7],
    /// (key, sphere), the first `n_spheres` used.
    pub spheres: [(&'static str, Sphere); MAX_SPHERES],
    pub n_spheres: usize,
}

impl Parts {
    /// The joint spheres in use.
    pub fn spheres(&self) -> &[(&'static str, Sphere)] {
        &self.spheres[..self.n_spheres]
    }
}

/// Both clearances at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// The wheel solid to the nearest part, mm (negative: overlap depth).
    pub wheel_mm: Real,
    /// That part: a [`CAPSULES`] name or a joint's key.
    pub wheel_part: &'static str,
    /// The nearest two capsules that share no joint, mm.
    pub link_mm: Real,
    /// Those two, in [`CAPSULES`] order.
    pub link_parts: (&'static str, &'static str),
}

impl Clearance {
    /// `A+B`, as docs/packaging.md writes a pair.
    pub fn link_pair(&self) -> String {
        format!("{}+{}", self.link_parts.0, self.link_parts.1)
    }

    /// [`Clearance::link_pair`] without an allocation (a table's text cell): `""` for no pair.
    pub fn link_pair_str(&self) -> &'static str {
        static NAMES: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
        let names = NAMES.get_or_init(|| CAPSULES.iter().flat_map(|a| CAPSULES.iter().map(move |b| format!("{a}+{b}"))).collect());
        let (i, j) = index_pair(self.link_parts);
        if i < CAPSULES.len() && j < CAPSULES.len() {
            &names[i * CAPSULES.len() + j]
        } else {
            ""
        }
    }
}

impl Solids {
    /// The design's solids, when it has a `packaging` section.
    pub fn new(design: &Design) -> Option<Solids> {
        let h = &design.hardpoints;
        design.packaging.map(|sizes| {
            let mut solids = Solids {
                sizes,
                pivots: [h.upper_front, h.upper_rear, h.lower_front, h.lower_rear],
                rocker: design.actuation.map(|a| a.rocker().is_some()),
                driven_by: design.actuation.map(|a| a.driven_by),
                damper_chassis: design.actuation.map(|a| a.damper_chassis),
                pairs: [(0, 0); MAX_PAIRS],
                n_pairs: 0,
            };
            for j in TIE_ROD..CAPSULES.len() {
                for i in 0..j {
                    if solids.counted(i, j) {
                        solids.pairs[solids.n_pairs] = (i as u8, j as u8);
                        solids.n_pairs += 1;
                    }
                }
            }
            solids
        })
    }

    /// The pairs the link clearance counts, (i, j) by [`CAPSULES`] index.
    pub fn pairs(&self) -> &[(u8, u8)] {
        &self.pairs[..self.n_pairs]
    }

    /// The wheel solid at a pose: about the spin axis through W.
    pub fn ring(&self, pose: &Pose) -> Ring {
        Ring {
            center: pose.wheel_center,
            axis: pose.spin_axis,
            inner: self.sizes.rim_radius(),
            outer: self.sizes.tyre_radius(),
            half_width: self.sizes.tyre_width / 2.0,
        }
    }

    /// The capsules and spheres at a pose.
    pub fn parts(&self, pose: &Pose) -> Parts {
        let tube = self.sizes.tubes / 2.0;
        let ball = self.sizes.ball_joints / 2.0;
        let cap = |a: Point3, b: Point3| Some(Capsule { a, b, radius: tube });
        let [uf, ur, df, dr] = self.pivots;
        let mut capsules = [
            cap(uf, pose.upper_ball),
            cap(ur, pose.upper_ball),
            cap(df, pose.lower_ball),
            cap(dr, pose.lower_ball),
            cap(pose.tie_rod_outer, pose.tie_rod_inner),
            None,
            None,
        ];
        let sphere = |center: Point3| Sphere { center, radius: ball };
        let mut spheres = [("", sphere(Point3::origin())); MAX_SPHERES];
        let mut n = 0;
        let mut push = |key: &'static str, p: Point3| {
            spheres[n] = (key, sphere(p));
            n += 1;
        };
        push("upper_ball", pose.upper_ball);
        push("lower_ball", pose.lower_ball);
        push("tie_rod_outer", pose.tie_rod_outer);
        push("tie_rod_inner", pose.tie_rod_inner);
        if let (Some(a), Some(rocker), Some(chassis)) = (&pose.actuation, self.rocker, self.damper_chassis) {
            if rocker {
                let rr = a.rocker_rod.unwrap_or(a.part_joint);
                capsules[ROD] = cap(a.part_joint, rr);
                push("rod_outer", a.part_joint);
                push("rocker_rod", rr);
                push("rocker_damper", a.damper_end);
            } else {
                push("damper_outer", a.part_joint);
            }
            capsules[DAMPER] = cap(a.damper_end, chassis);
            push("damper_chassis", chassis);
        }
        Parts { capsules, spheres, n_spheres: n }
    }

    /// Whether capsules `i` < `j` (by [`CAPSULES`] index) are a pair the link clearance counts:
    /// the tie rod and the legs, the rod and the legs it does not ride on, the damper and everything.
    fn counted(&self, i: usize, j: usize) -> bool {
        match j {
            TIE_ROD => i < TIE_ROD,
            ROD => match self.driven_by {
                Some(DrivenBy::LowerArm) => i < 2,
                Some(DrivenBy::UpperArm) => (2..4).contains(&i),
                _ => i < TIE_ROD,
            },
            DAMPER => true,
            _ => false,
        }
    }

    /// Both clearances at a pose (docs/packaging.md). Ties go to the part (pair) first in order:
    /// spheres before capsules, then [`CAPSULES`] order.
    pub fn clearance(&self, pose: &Pose) -> Clearance {
        let parts = self.parts(pose);
        let (wheel_mm, wheel_part) = self.wheel_clearance(&parts, &self.ring(pose));
        let (link_mm, link_parts) = self.link_clearance(&parts);
        Clearance { wheel_mm, wheel_part, link_mm, link_parts }
    }

    /// The wheel clearance and its part, of the parts and the ring at one pose.
    pub fn wheel_clearance(&self, parts: &Parts, ring: &Ring) -> (Real, &'static str) {
        let mut wheel = (Real::INFINITY, "");
        // The spheres first: closed form, and a bound that lets most capsules stop at once.
        for (key, s) in parts.spheres() {
            let d = ring.to_sphere(s);
            if d < wheel.0 {
                wheel = (d, key);
            }
        }
        for (i, c) in parts.capsules.iter().enumerate() {
            if let Some(c) = c {
                let (d, _) = ring.to_capsule(c, wheel.0);
                if d < wheel.0 {
                    wheel = (d, CAPSULES[i]);
                }
            }
        }
        wheel
    }

    /// The link clearance and its pair, of the parts at one pose.
    pub fn link_clearance(&self, parts: &Parts) -> (Real, (&'static str, &'static str)) {
        let mut link = (Real::INFINITY, (usize::MAX, usize::MAX));
        for &(i, j) in self.pairs() {
            let (i, j) = (i as usize, j as usize);
            let (Some(x), Some(y)) = (&parts.capsules[i], &parts.capsules[j]) else { continue };
            let d = distance::capsule_capsule(x, y);
            if d < link.0 || (d == link.0 && (i, j) < link.1) {
                link = (d, (i, j));
            }
        }
        let name = |i: usize| CAPSULES.get(i).copied().unwrap_or("");
        (link.0, (name(link.1 .0), name(link.1 .1)))
    }

    /// The closest points of a clearance's pair at a pose (for drawing): on the wheel solid and on
    /// the part, or on the two capsules.
    pub fn closest_points(&self, pose: &Pose, c: &Clearance) -> ([Point3; 2], [Point3; 2]) {
        let parts = self.parts(pose);
        let ring = self.ring(pose);
        let on_part = |p: Point3, r: Real| -> (Point3, Point3) {
            // From the part's nearest point towards the ring: along the ring distance's gradient.
            let g = gradient(&ring, &p);
            let d = ring.signed_distance(&p);
            (p - g * d, p - g * r)
        };
        let wheel = if let Some(i) = CAPSULES.iter().position(|n| *n == c.wheel_part) {
            let cap = parts.capsules[i].expect("the named capsule exists");
            let (_, s) = ring.to_capsule(&cap, Real::INFINITY);
            let len = (cap.b - cap.a).norm();
            let p = if len > 0.0 { cap.a + (cap.b - cap.a) * (s / len) } else { cap.a };
            on_part(p, cap.radius)
        } else {
            let (_, s) = parts.spheres().iter().find(|(k, _)| *k == c.wheel_part).copied().expect("the named sphere exists");
            on_part(s.center, s.radius)
        };
        let (i, j) = index_pair(c.link_parts);
        let (x, y) = (parts.capsules[i].expect("capsule"), parts.capsules[j].expect("capsule"));
        let (s, t, _) = distance::segment_segment(&x.a, &x.b, &y.a, &y.b);
        let (p, q) = (x.a + (x.b - x.a) * s, y.a + (y.b - y.a) * t);
        let u = (q - p).try_normalize(0.0).unwrap_or_else(crate::math::Vector3::z);
        ([wheel.0, wheel.1], [p + u * x.radius, q - u * y.radius])
    }
}

/// The capsule indices of a pair of names (`(usize::MAX, usize::MAX)` for none yet).
fn index_pair(p: (&str, &str)) -> (usize, usize) {
    let at = |n: &str| CAPSULES.iter().position(|c| *c == n).unwrap_or(usize::MAX);
    (at(p.0), at(p.1))
}

/// The unit gradient of the ring's signed distance at `p`, by central differences (drawing only).
fn gradient(ring: &Ring, p: &Point3) -> crate::math::Vector3 {
    let h = 1e-4;
    let d = |v: crate::math::Vector3| ring.signed_distance(&(p + v * h)) - ring.signed_distance(&(p - v * h));
    let g = crate::math::Vector3::new(d(crate::math::Vector3::x()), d(crate::math::Vector3::y()), d(crate::math::Vector3::z()));
    g.try_normalize(0.0).unwrap_or_else(crate::math::Vector3::z)
}
