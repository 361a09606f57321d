//! The worst of each clearance over the (travel, rack) domain (docs/packaging.md, `wishbone
//! clearance`): a coarse grid, then branch and bound on its cells with a lower bound per part (per
//! pair), first order (Lipschitz, from the parts' rates) and, where the part is clear, second
//! order (the clearance is semiconcave, from the rates and the parts' accelerations), so that no
//! cell can hold a value below the answer by more than [`DOMAIN_TOLERANCE`].

use super::distance::{segment_segment, Capsule, RING_TOLERANCE};
use super::{Clearance, Parts, Solids, CAPSULES, MAX_PAIRS, MAX_SPHERES};
use crate::kinematics::{Corner, KnuckleMotion, Pose, PoseError};
use crate::math::{Point3, Real, Vector3};
use std::collections::{BinaryHeap, HashMap};

/// The answer is within this of the true minimum over the domain, mm (the product promises 0.01).
pub const DOMAIN_TOLERANCE: Real = 0.005;

/// Coarse grid steps per axis.
pub const GRID_STEPS: usize = 16;

/// The rates and accelerations measured on the grid are multiplied by this for the cells' bound:
/// the motion is smooth, and a point's speed and acceleration relative to the knuckle (to the other
/// part) change by far less than half within one cell (docs/packaging.md).
pub const RATE_MARGIN: Real = 1.5;

/// The (travel, rack) rectangle, mm; a rear corner's rack is (0, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    pub travel: (Real, Real),
    pub rack: (Real, Real),
}

impl Domain {
    /// The design's default: −droop … bump, and its rack range (front).
    pub fn of(design: &crate::design::Design) -> Domain {
        Domain { travel: (-design.travel.droop, design.travel.bump), rack: design.rack.map_or((0.0, 0.0), |r| (r.min, r.max)) }
    }
}

/// The worst value of one clearance over the domain and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    pub value_mm: Real,
    /// The part (wheel) or the pair `A+B` (link).
    pub parts: String,
    pub travel: Real,
    pub rack: Real,
    /// The largest value on the coarse grid (for a target's upper bound).
    pub largest_mm: Real,
    /// Poses evaluated to find it (both searches share them).
    pub poses: usize,
}

/// Both worsts: the wheel's and the links'.
#[derive(Debug, Clone, PartialEq)]
pub struct WorstPair {
    pub wheel: Worst,
    pub link: Worst,
}

/// A cell of the search: its corners' (travel, rack) and its lower bound.
#[derive(Debug, Clone, Copy)]
struct Cell {
    t: (Real, Real),
    r: (Real, Real),
    lower: Real,
    /// The coarse cell it lies in.
    coarse: usize,
}

impl PartialEq for Cell {
    fn eq(&self, o: &Cell) -> bool {
        self.lower == o.lower
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Cell) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    // The lowest bound first (a max-heap of the reversed order).
    fn cmp(&self, o: &Cell) -> std::cmp::Ordering {
        o.lower.total_cmp(&self.lower)
    }
}

/// For the cells' bound each capsule is cut into this many equal pieces for its wheel clearance,
/// and into [`LINK_PIECES`] for its pairs: a piece's own motion is what bounds its clearance's
/// change, and the piece nearest the wheel (the other part) moves far less than the capsule's
/// farther end (a leg's chassis pivot swings around the knuckle as it steers).
pub const WHEEL_PIECES: usize = 4;
/// See [`WHEEL_PIECES`].
pub const LINK_PIECES: usize = 3;

/// The wheel clearance's bounded parts: the spheres, then each capsule's pieces.
const WHEEL: usize = MAX_SPHERES + CAPSULES.len() * WHEEL_PIECES;
/// The link clearance's bounded parts: each counted pair's piece pairs.
const LINK: usize = MAX_PAIRS * LINK_PIECES * LINK_PIECES;
/// Both.
const STRIDE: usize = WHEEL + LINK;

/// Where a pose's bounded parts' lower bounds start in [`Memo::lowers`], and its clearances.
#[derive(Debug, Clone, Copy)]
struct Entry {
    at: usize,
    clearance: Clearance,
}

/// The poses evaluated, by (travel, rack) bits: each one's clearances, and a proven lower bound of
/// the clearance of each bounded part ([`WHEEL`] of them, then [`LINK`]; unused ones +∞).
struct Memo<'a> {
    corner: &'a Corner,
    solids: &'a Solids,
    seen: HashMap<(u64, u64), Entry>,
    lowers: Vec<Real>,
    /// How far above a pose's own clearance a part's bound is worth finding (beyond it, the part
    /// cannot keep a cell alive): the most its clearance falls over half a coarse cell, and the
    /// tolerances.
    reach: Box<[Real]>,
    /// The wheel's search is over: new poses get the link clearance alone.
    wheel_done: bool,
}

impl Memo<'_> {
    fn key(t: Real, r: Real) -> (u64, u64) {
        ((t + 0.0).to_bits(), (r + 0.0).to_bits())
    }

    /// The pose's entry, evaluated when new.
    fn at(&mut self, t: Real, r: Real) -> Result<Entry, PoseError> {
        if let Some(e) = self.seen.get(&Self::key(t, r)) {
            return Ok(*e);
        }
        let pose = self.corner.pose_at_travel(t, r)?;
        Ok(self.insert(t, r, &pose))
    }

    fn insert(&mut self, t: Real, r: Real, pose: &Pose) -> Entry {
        let solids = self.solids;
        let parts = solids.parts(pose);
        let ring = solids.ring(pose);
        let (link_mm, link_parts) = solids.link_clearance(&parts);
        // Once the wheel's search is done, a new pose needs only the link clearance.
        let (wheel_mm, wheel_part) = if self.wheel_done { (Real::NAN, "") } else { solids.wheel_clearance(&parts, &ring) };
        let clearance = Clearance { wheel_mm, wheel_part, link_mm, link_parts };
        let at = self.lowers.len();
        self.lowers.resize(at + WHEEL + LINK, Real::INFINITY);
        let (wheel, link) = self.lowers[at..].split_at_mut(WHEEL);
        let (wheel_reach, link_reach) = self.reach.split_at(WHEEL);
        for (k, (_, s)) in parts.spheres().iter().enumerate().filter(|_| !self.wheel_done) {
            wheel[k] = ring.to_sphere(s);
        }
        let mut bounds = [0.0; WHEEL_PIECES];
        for (i, c) in parts.capsules.iter().enumerate().filter(|_| !self.wheel_done) {
            if let Some(c) = c {
                let k = MAX_SPHERES + i * WHEEL_PIECES;
                for (b, r) in bounds.iter_mut().zip(&wheel_reach[k..k + WHEEL_PIECES]) {
                    *b = clearance.wheel_mm + r;
                }
                ring.capsule_piece_lowers(c, &bounds, &mut wheel[k..k + WHEEL_PIECES]);
            }
        }
        let pieces = |c: &Capsule| {
            let at = |u: usize| c.a + (c.b - c.a) * (u as Real / LINK_PIECES as Real);
            std::array::from_fn::<_, LINK_PIECES, _>(|u| (at(u), at(u + 1)))
        };
        for (k, &(i, j)) in solids.pairs().iter().enumerate() {
            let (Some(x), Some(y)) = (&parts.capsules[i as usize], &parts.capsules[j as usize]) else { continue };
            let (px, py) = (pieces(x), pieces(y));
            for (u, (a, b)) in px.iter().enumerate() {
                for (v, (c, d)) in py.iter().enumerate() {
                    let n = (k * LINK_PIECES + u) * LINK_PIECES + v;
                    // Far apart by their bounding spheres: that bound is enough.
                    let spheres = (nalgebra::center(a, b) - nalgebra::center(c, d)).norm()
                        - 0.5 * ((b - a).norm() + (d - c).norm())
                        - x.radius
                        - y.radius;
                    link[n] = if spheres >= clearance.link_mm + link_reach[n] {
                        spheres
                    } else {
                        segment_segment(a, b, c, d).2 - x.radius - y.radius
                    };
                }
            }
        }
        let e = Entry { at, clearance };
        self.seen.insert(Self::key(t, r), e);
        e
    }
}

/// The bounded parts' ends at a pose, where the rates are measured, as vectors (a combination of
/// poses' ends is one too): each sphere's centre and each capsule's wheel pieces' ends in the
/// knuckle's frame, which the wheel solid is fixed in, and each capsule's link pieces' ends in the
/// body's (a capsule's pieces share their ends: `n` pieces, `n + 1` points).
#[derive(Clone, Copy)]
struct Ends {
    spheres: [Vector3; MAX_SPHERES],
    wheel: [[Vector3; WHEEL_PIECES + 1]; CAPSULES.len()],
    link: [[Vector3; LINK_PIECES + 1]; CAPSULES.len()],
}

impl Ends {
    fn new(parts: &Parts, knuckle: &KnuckleMotion) -> Ends {
        let to_knuckle = |p: &Point3| knuckle.inverse_transform_point(p).coords;
        let mut ends = Ends {
            spheres: [Vector3::zeros(); MAX_SPHERES],
            wheel: [[Vector3::zeros(); WHEEL_PIECES + 1]; CAPSULES.len()],
            link: [[Vector3::zeros(); LINK_PIECES + 1]; CAPSULES.len()],
        };
        for (k, (_, s)) in parts.spheres().iter().enumerate() {
            ends.spheres[k] = to_knuckle(&s.center);
        }
        for (i, c) in parts.capsules.iter().enumerate() {
            if let Some(c) = c {
                let (a, b) = (to_knuckle(&c.a), to_knuckle(&c.b));
                for (u, e) in ends.wheel[i].iter_mut().enumerate() {
                    *e = a + (b - a) * (u as Real / WHEEL_PIECES as Real);
                }
                for (u, e) in ends.link[i].iter_mut().enumerate() {
                    *e = c.a.coords + (c.b - c.a) * (u as Real / LINK_PIECES as Real);
                }
            }
        }
        ends
    }

    /// The combination Σ kᵢ·eᵢ, end by end.
    fn combine<const N: usize>(terms: [(Real, &Ends); N]) -> Ends {
        let mut out = *terms[0].1;
        let each = |out: &mut [Vector3], at: &dyn Fn(&Ends) -> &[Vector3]| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = terms.iter().map(|(w, e)| at(e)[k] * *w).sum();
            }
        };
        each(&mut out.spheres, &|e| &e.spheres);
        for i in 0..CAPSULES.len() {
            each(&mut out.wheel[i], &|e| &e.wheel[i]);
            each(&mut out.link[i], &|e| &e.link[i]);
        }
        out
    }
}

/// The largest length, for each bounded part, of a combination `d` of poses' ends
/// ([`Ends::combine`]) over the part's ends: [`WHEEL`] of them, then [`LINK`]. With `d` the change
/// between two poses, how far each part moves relative to the wheel solid (each piece pair's pieces
/// relative to each other); with `d` a second difference, its acceleration's bound times the step
/// squared.
///
/// The wheel: the solid is fixed to the knuckle, so a part's clearance to it is the distance from
/// the fixed solid to the part seen from the knuckle; each point of a capsule's piece or a sphere
/// is a fixed combination of its ends with weights in [0, 1], so its change (in the knuckle's
/// frame) is the same combination of theirs, no longer than the longest. A pair: the distance
/// between points x = (1−s)a + s·b and y = (1−t)c + t·d depends on x − y, a fixed combination with
/// weights in [0, 1] of a − c, a − d, b − c and b − d, so its change is no longer than the
/// longest of theirs.
fn part_lengths(solids: &Solids, d: &Ends, out: &mut [Real]) {
    let (wheel, link) = out.split_at_mut(WHEEL);
    for (k, s) in d.spheres.iter().enumerate() {
        wheel[k] = s.norm();
    }
    for (i, ends) in d.wheel.iter().enumerate() {
        let lengths = ends.map(|e| e.norm());
        for u in 0..WHEEL_PIECES {
            wheel[MAX_SPHERES + i * WHEEL_PIECES + u] = lengths[u].max(lengths[u + 1]);
        }
    }
    for (k, &(i, j)) in solids.pairs().iter().enumerate() {
        let (x, y) = (&d.link[i as usize], &d.link[j as usize]);
        // Each point pair's difference once (pieces share their ends), squared.
        let squared: [[Real; LINK_PIECES + 1]; LINK_PIECES + 1] =
            std::array::from_fn(|p| std::array::from_fn(|q| (x[p] - y[q]).norm_squared()));
        for u in 0..LINK_PIECES {
            for v in 0..LINK_PIECES {
                let most = squared[u][v].max(squared[u][v + 1]).max(squared[u + 1][v]).max(squared[u + 1][v + 1]);
                link[(k * LINK_PIECES + u) * LINK_PIECES + v] = most.sqrt();
            }
        }
    }
}

/// The smallest of each clearance over `domain`, to [`DOMAIN_TOLERANCE`], with its part(s) and pose.
pub fn worst_over(corner: &Corner, solids: &Solids, domain: &Domain) -> Result<WorstPair, PoseError> {
    let Prepared { mut memo, cells, curvature, largest } = prepare(corner, solids, domain)?;
    let wheel = search(&mut memo, &cells, &curvature, 0..WHEEL, |c| (c.wheel_mm, (c.wheel_part, "")))?;
    memo.wheel_done = true;
    let link = search(&mut memo, &cells, &curvature, WHEEL..STRIDE, |c| (c.link_mm, c.link_parts))?;
    let poses = memo.seen.len();
    Ok(WorstPair { wheel: Worst { poses, largest_mm: largest.0, ..wheel }, link: Worst { poses, largest_mm: largest.1, ..link } })
}

/// What the searches start from: the coarse grid's poses evaluated, its cells, their parts' rates
/// and accelerations, and the largest value of each clearance on the grid.
struct Prepared<'a> {
    memo: Memo<'a>,
    cells: Vec<Spans>,
    curvature: Curvature,
    largest: (Real, Real),
}

/// The coarse grid over `domain`, evaluated, with each coarse cell's rates and accelerations.
fn prepare<'a>(corner: &'a Corner, solids: &'a Solids, domain: &Domain) -> Result<Prepared<'a>, PoseError> {
    let (t0, t1) = domain.travel;
    let (r0, r1) = domain.rack;
    let nt = if t1 > t0 { GRID_STEPS } else { 1 };
    let nr = if r1 > r0 { GRID_STEPS } else { 1 };
    let tv = |i: usize| if nt == 1 { t0 } else { t0 + (t1 - t0) * i as Real / nt as Real };
    let rv = |j: usize| if nr == 1 { r0 } else { r0 + (r1 - r0) * j as Real / nr as Real };
    let (ti, rj) = (if nt == 1 { 0 } else { nt }, if nr == 1 { 0 } else { nr });
    // The coarse grid's poses, rack-major, and their parts' ends.
    let mut grid = Vec::with_capacity((ti + 1) * (rj + 1));
    for j in 0..=rj {
        for i in 0..=ti {
            let pose = corner.pose_at_travel(tv(i), rv(j))?;
            let ends = Ends::new(&solids.parts(&pose), &pose.knuckle);
            grid.push((pose, ends));
        }
    }
    let node = |i: usize, j: usize| &grid[j * (ti + 1) + i];
    let ht = if ti == 0 { 0.0 } else { (t1 - t0) / ti as Real };
    let hr = if rj == 0 { 0.0 } else { (r1 - r0) / rj as Real };
    // Each coarse cell's rates per mm of travel and of rack, from its own four edges, with the
    // margin (a sub-cell is bounded with the rates of the coarse cell it lies in).
    let edge = |a: &Ends, b: &Ends| {
        let mut moved = vec![0.0; WHEEL + LINK];
        part_lengths(solids, &Ends::combine([(1.0, b), (-1.0, a)]), &mut moved);
        moved
    };
    let along_travel: Vec<Vec<Real>> =
        (0..=rj).flat_map(|j| (0..ti).map(move |i| (i, j))).map(|(i, j)| edge(&node(i, j).1, &node(i + 1, j).1)).collect();
    let along_rack: Vec<Vec<Real>> =
        (0..rj).flat_map(|j| (0..=ti).map(move |i| (i, j))).map(|(i, j)| edge(&node(i, j).1, &node(i, j + 1).1)).collect();
    let (ci, cj) = (ti.max(1), rj.max(1));
    let mut rates = vec![(0.0, 0.0); ci * cj * STRIDE];
    for j in 0..cj {
        for i in 0..ci {
            let cell = &mut rates[(j * ci + i) * STRIDE..][..STRIDE];
            if i < ti {
                for jj in [j, j + 1].into_iter().filter(|&jj| jj <= rj) {
                    for (rate, d) in cell.iter_mut().zip(&along_travel[jj * ti + i]) {
                        rate.0 = Real::max(rate.0, d / ht * RATE_MARGIN);
                    }
                }
            }
            if j < rj {
                for ii in [i, i + 1].into_iter().filter(|&ii| ii <= ti) {
                    for (rate, d) in cell.iter_mut().zip(&along_rack[j * (ti + 1) + ii]) {
                        rate.1 = Real::max(rate.1, d / hr * RATE_MARGIN);
                    }
                }
            }
        }
    }
    // Each coarse cell's bound on its parts' accelerations per mm² of travel and of rack: the
    // second differences centred on its two nodes along each of its edges (at the domain's edges,
    // the nearest centred three nodes), with the same margin. A rear corner has one rack: no rack
    // terms. Each node's second differences are found once (centred on nodes 1 … n − 1).
    let second = |a: &Ends, b: &Ends, c: &Ends, h: Real| {
        let mut d = vec![0.0; STRIDE];
        part_lengths(solids, &Ends::combine([(1.0, a), (-2.0, b), (1.0, c)]), &mut d);
        d.iter_mut().for_each(|d| *d *= RATE_MARGIN / (h * h));
        d
    };
    let travel_second: Vec<Vec<Real>> = (0..=rj)
        .flat_map(|j| (1..ti).map(move |m| (m, j)))
        .map(|(m, j)| second(&node(m - 1, j).1, &node(m, j).1, &node(m + 1, j).1, ht))
        .collect();
    let rack_second: Vec<Vec<Real>> = (1..rj)
        .flat_map(|m| (0..=ti).map(move |i| (i, m)))
        .map(|(i, m)| second(&node(i, m - 1).1, &node(i, m).1, &node(i, m + 1).1, hr))
        .collect();
    let mut accels = vec![(0.0, 0.0); ci * cj * STRIDE];
    for j in 0..cj {
        for i in 0..ci {
            let cell = &mut accels[(j * ci + i) * STRIDE..][..STRIDE];
            if ti >= 2 {
                for jj in [j, j + 1].into_iter().filter(|&jj| jj <= rj) {
                    for m in [i, i + 1].map(|m| m.clamp(1, ti - 1)) {
                        for (a, d) in cell.iter_mut().zip(&travel_second[jj * (ti - 1) + m - 1]) {
                            a.0 = Real::max(a.0, *d);
                        }
                    }
                }
            }
            if rj >= 2 {
                for ii in [i, i + 1].into_iter().filter(|&ii| ii <= ti) {
                    for m in [j, j + 1].map(|m| m.clamp(1, rj - 1)) {
                        for (a, d) in cell.iter_mut().zip(&rack_second[(m - 1) * (ti + 1) + ii]) {
                            a.1 = Real::max(a.1, *d);
                        }
                    }
                }
            }
        }
    }
    // The rates measured are chords (a mean speed along an edge): inside the cell a part's speed
    // along travel is within A_t·Δt/2 of its edge's mean and changes by at most the mixed
    // derivative's bound M times the distance to the nearer travel edge, Δr/2 (the same across).
    // M: the mixed second differences of the cell's and its neighbours' corners, with the margin.
    if ti > 0 && rj > 0 {
        let mixed: Vec<Vec<Real>> = (0..cj)
            .flat_map(|j| (0..ci).map(move |i| (i, j)))
            .map(|(i, j)| {
                let mut d = vec![0.0; STRIDE];
                let corners = [(1.0, &node(i + 1, j + 1).1), (-1.0, &node(i + 1, j).1), (-1.0, &node(i, j + 1).1), (1.0, &node(i, j).1)];
                part_lengths(solids, &Ends::combine(corners), &mut d);
                d.iter_mut().for_each(|d| *d *= RATE_MARGIN / (ht * hr));
                d
            })
            .collect();
        let mut m = vec![0.0; STRIDE];
        for j in 0..cj {
            for i in 0..ci {
                m.fill(0.0);
                for jj in j.saturating_sub(1)..=(j + 1).min(cj - 1) {
                    for ii in i.saturating_sub(1)..=(i + 1).min(ci - 1) {
                        for (m, d) in m.iter_mut().zip(&mixed[jj * ci + ii]) {
                            *m = Real::max(*m, *d);
                        }
                    }
                }
                let at = (j * ci + i) * STRIDE;
                for ((rate, a), m) in rates[at..at + STRIDE].iter_mut().zip(&accels[at..at + STRIDE]).zip(&m) {
                    rate.0 += 0.5 * (a.0 * ht + m * hr);
                    rate.1 += 0.5 * (a.1 * hr + m * ht);
                }
            }
        }
    } else {
        for (rate, a) in rates.iter_mut().zip(&accels) {
            rate.0 += 0.5 * a.0 * ht;
            rate.1 += 0.5 * a.1 * hr;
        }
    }
    // What the points of each bounded part lie within of the core the distance is taken to: a
    // sphere's or a capsule's radius for the wheel, both capsules' for a pair.
    let (ball, tube) = (solids.sizes.ball_joints / 2.0, solids.sizes.tubes / 2.0);
    let radii: Vec<Real> = (0..STRIDE)
        .map(|p| {
            if p < MAX_SPHERES {
                ball
            } else if p < WHEEL {
                tube
            } else {
                2.0 * tube
            }
        })
        .collect();
    let mut most = vec![(0.0, 0.0); STRIDE];
    for cell in rates.chunks(STRIDE) {
        for (m, r) in most.iter_mut().zip(cell) {
            *m = (Real::max(m.0, r.0), Real::max(m.1, r.1));
        }
    }
    let reach = most.iter().map(|(lt, lr)| 0.5 * (lt * ht + lr * hr) + DOMAIN_TOLERANCE + RING_TOLERANCE).collect();
    let mut memo = Memo { corner, solids, seen: HashMap::new(), lowers: Vec::new(), reach, wheel_done: false };
    let mut largest = (Real::NEG_INFINITY, Real::NEG_INFINITY);
    for j in 0..=rj {
        for i in 0..=ti {
            let c = memo.insert(tv(i), rv(j), &node(i, j).0).clearance;
            largest = (largest.0.max(c.wheel_mm), largest.1.max(c.link_mm));
        }
    }
    drop(grid);
    let cells: Vec<Spans> = (0..cj)
        .flat_map(|j| (0..ci).map(move |i| (i, j)))
        .map(|(i, j)| ((tv(i), if ti == 0 { tv(0) } else { tv(i + 1) }), (rv(j), if rj == 0 { rv(0) } else { rv(j + 1) })))
        .collect();
    Ok(Prepared { memo, cells, curvature: Curvature { rates, accels, radii }, largest })
}

/// The smallest on an interval of a function that is at least `a` less its rate times the distance
/// from one end and at least `b` less the same from the other, `drop` being the rate times the
/// interval's width: where the two cones cross, or at the far end when one is above the other all
/// along. Never above min(a, b) less half the drop, the bound without the cones' crossing.
fn cones(a: Real, b: Real, drop: Real) -> Real {
    (0.5 * (a + b - drop)).max(a.max(b) - drop)
}

/// The smallest on an interval of width `w` of a function that is `k`-semiconcave (its second
/// derivative at most `k`) and at least `a` and `b` at its ends: it lies above its chord less
/// k·x(w − x)/2, a convex quadratic whose minimum is closed form. Never above min(a, b) less k·w²/8.
fn semiconcave(a: Real, b: Real, k: Real, w: Real) -> Real {
    if w <= 0.0 || k <= 0.0 {
        return a.min(b);
    }
    let (slope, half) = ((b - a) / w, 0.5 * k);
    let x = ((half * w - slope) / (2.0 * half)).clamp(0.0, w);
    a + slope * x - half * x * (w - x)
}

/// What a cell's bound takes of its coarse cell, per bounded part: the rates (per mm of travel,
/// of rack), the accelerations (per mm², the same) and the radius its clearance is less than the
/// distance between cores.
struct Curvature {
    /// [`STRIDE`] a coarse cell.
    rates: Vec<(Real, Real)>,
    /// The same.
    accels: Vec<(Real, Real)>,
    /// [`STRIDE`].
    radii: Vec<Real>,
}

impl Curvature {
    /// A proven lower bound of part `p`'s clearance over a cell of coarse cell `coarse`, `w` by `h`
    /// mm, from lower bounds `c` of it at its corners ((t0, r0), (t1, r0), (t0, r1), (t1, r1)).
    /// Where the first-order bound is already at least `enough` (the caller's smallest so far),
    /// that bound (the second order could only raise it).
    fn part_lower(&self, coarse: usize, p: usize, c: [Real; 4], w: Real, h: Real, enough: Real) -> Real {
        let (lt, lr) = self.rates[coarse * STRIDE + p];
        // First order: along each travel edge the part's clearance is above both corners' cones,
        // and across the cell above both edges' bounds, each less its rate times the distance.
        let e0 = cones(c[0], c[1], lt * w);
        let e1 = cones(c[2], c[3], lt * w);
        let first = cones(e0, e1, lr * h);
        // Second order: where the cores are at least ρ > 0 apart all over the cell, the clearance
        // is semiconcave along each axis with K = V²/ρ + A (docs/packaging.md): above the chords
        // of its corners less K·x(w − x)/2 along one axis, then the same across.
        let rho = first + self.radii[p];
        if rho <= 0.0 || first >= enough {
            return first;
        }
        let (at, ar) = self.accels[coarse * STRIDE + p];
        let (kt, kr) = (lt * lt / rho + at, lr * lr / rho + ar);
        let travel_first = semiconcave(semiconcave(c[0], c[1], kt, w), semiconcave(c[2], c[3], kt, w), kr, h);
        let rack_first = semiconcave(semiconcave(c[0], c[2], kr, h), semiconcave(c[1], c[3], kr, h), kt, w);
        first.max(travel_first).max(rack_first)
    }
}

/// A cell of the (travel, rack) grid: its travel span and its rack span.
type Spans = ((Real, Real), (Real, Real));

/// The best value seen, its names and its pose (travel, rack).
type Best = (Real, (&'static str, &'static str), Real, Real);

/// Branch and bound over the cells for one clearance (`pick` its value and names at a pose; its
/// bounded parts `parts`): a cell's bound is, over the parts, the smallest of each part's bound
/// ([`Curvature::part_lower`]); cells that cannot beat the best by [`DOMAIN_TOLERANCE`] are
/// dropped, the rest quartered.
fn search(
    memo: &mut Memo<'_>,
    cells: &[Spans],
    curvature: &Curvature,
    parts: std::ops::Range<usize>,
    pick: impl Fn(&Clearance) -> (Real, (&'static str, &'static str)),
) -> Result<Worst, PoseError> {
    let mut best: Best = (Real::INFINITY, ("", ""), 0.0, 0.0);
    let mut heap = BinaryHeap::new();
    // The cell's corners evaluated (the best updated on the way), then its bound.
    let bound = |memo: &mut Memo<'_>, t: (Real, Real), r: (Real, Real), coarse: usize, best: &mut Best| -> Result<Real, PoseError> {
        let mut at = [0usize; 4];
        for (k, (tt, rr)) in [(t.0, r.0), (t.1, r.0), (t.0, r.1), (t.1, r.1)].into_iter().enumerate() {
            let e = memo.at(tt, rr)?;
            let (value, names) = pick(&e.clearance);
            // Ties: the pose first in (rack, travel) order, as a sweep lists rows.
            if value < best.0 || (value == best.0 && (rr, tt) < (best.3, best.2)) {
                *best = (value, names, tt, rr);
            }
            at[k] = e.at;
        }
        let (w, h) = (t.1 - t.0, r.1 - r.0);
        let l = &memo.lowers;
        let mut lower = Real::INFINITY;
        for p in parts.clone() {
            lower = lower.min(curvature.part_lower(coarse, p, at.map(|a| l[a + p]), w, h, lower));
        }
        Ok(lower)
    };
    for (coarse, &(t, r)) in cells.iter().enumerate() {
        let lower = bound(memo, t, r, coarse, &mut best)?;
        heap.push(Cell { t, r, lower, coarse });
    }
    // A cap on the work, far beyond what smooth clearances need: it only stops a pathological
    // input from running away (the answer is then still a value the domain has).
    let mut budget = 200_000usize;
    while let Some(cell) = heap.pop() {
        if cell.lower >= best.0 - DOMAIN_TOLERANCE || budget == 0 {
            break;
        }
        budget -= 1;
        let tm = 0.5 * (cell.t.0 + cell.t.1);
        let rm = 0.5 * (cell.r.0 + cell.r.1);
        let halves = |(a, b): (Real, Real), m: Real| if b > a { [Some((a, m)), Some((m, b))] } else { [Some((a, b)), None] };
        for t in halves(cell.t, tm).into_iter().flatten() {
            for r in halves(cell.r, rm).into_iter().flatten() {
                let lower = bound(memo, t, r, cell.coarse, &mut best)?;
                if lower < best.0 - DOMAIN_TOLERANCE {
                    heap.push(Cell { t, r, lower, coarse: cell.coarse });
                }
            }
        }
    }
    let parts = if best.1 .1.is_empty() { best.1 .0.to_string() } else { format!("{}+{}", best.1 .0, best.1 .1) };
    Ok(Worst { value_mm: best.0, parts, travel: best.2, rack: best.3, largest_mm: Real::NEG_INFINITY, poses: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [0, 1) by xorshift64 from `seed`: the same sequence every run.
    fn uniform(mut state: u64) -> impl FnMut() -> Real {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as Real / (1u64 << 53) as Real
        }
    }

    /// Each bounded part's cell bound ([`Curvature::part_lower`], first and second order) against
    /// a fine sample of that part's clearance in the cell, on random sub-cells (1 to 1/8 of a
    /// coarse cell a side, anywhere in it) of the bundled designs' domains: never above the
    /// sample's smallest (each part found to the end at every pose, so within [`RING_TOLERANCE`] of
    /// its true value).
    #[test]
    fn the_cell_bound_holds_on_random_sub_cells() {
        // The largest dip of a part's sample below its lowest corner, as a share of its bound's.
        let mut ratio: Real = 0.0;
        for file in ["designs/fsae-front.yaml", "tests/data/packaging-front.yaml"] {
            let (design, corner) = crate::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
            let solids = corner.packaging.unwrap();
            let Prepared { cells, curvature, .. } = prepare(&corner, &solids, &Domain::of(&design)).unwrap();
            // Every part searched to the end, none settled as far.
            let reach = vec![Real::INFINITY; STRIDE].into_boxed_slice();
            let mut memo = Memo { corner: &corner, solids: &solids, seen: HashMap::new(), lowers: Vec::new(), reach, wheel_done: false };
            let mut uniform = uniform(0x2545_f491_4f6c_dd1d);
            for _ in 0..64 {
                let coarse = ((uniform() * cells.len() as Real) as usize).min(cells.len() - 1);
                let ((t0, t1), (r0, r1)) = cells[coarse];
                let mut sub = |a: Real, b: Real| {
                    let w = (b - a) / (1 << (uniform() * 4.0) as u32) as Real;
                    let s = a + (b - a - w) * uniform();
                    (s, s + w)
                };
                let (t, r) = (sub(t0, t1), sub(r0, r1));
                let at: Vec<usize> =
                    [(t.0, r.0), (t.1, r.0), (t.0, r.1), (t.1, r.1)].iter().map(|&(tt, rr)| memo.at(tt, rr).unwrap().at).collect();
                let bounds: Vec<Real> = (0..STRIDE)
                    .map(|p| {
                        curvature.part_lower(coarse, p, [0, 1, 2, 3].map(|k| memo.lowers[at[k] + p]), t.1 - t.0, r.1 - r.0, Real::INFINITY)
                    })
                    .collect();
                let n = 8;
                let mut sampled = vec![Real::INFINITY; STRIDE];
                for j in 0..=n {
                    for i in 0..=n {
                        let (tt, rr) = (t.0 + (t.1 - t.0) * i as Real / n as Real, r.0 + (r.1 - r.0) * j as Real / n as Real);
                        let e = memo.at(tt, rr).unwrap();
                        for (s, l) in sampled.iter_mut().zip(&memo.lowers[e.at..][..STRIDE]) {
                            *s = s.min(*l);
                        }
                    }
                }
                for p in 0..STRIDE {
                    if sampled[p].is_finite() {
                        // The sample's values are within the ring's tolerance below the truth.
                        let slack = sampled[p] + RING_TOLERANCE - bounds[p];
                        assert!(slack >= -1e-9, "{file}: part {p} on ({t:?}, {r:?}): bound {} above the sampled {}", bounds[p], sampled[p]);
                        let lowest = [0, 1, 2, 3].map(|k| memo.lowers[at[k] + p]).into_iter().fold(Real::INFINITY, Real::min);
                        if lowest - bounds[p] > 1e-6 {
                            ratio = ratio.max((lowest - sampled[p]) / (lowest - bounds[p]));
                        }
                    }
                }
            }
        }
        // The samples do dip below their cell's corners (the second order is what the bound rests
        // on there): the largest dip is a fair part of the bound's own drop below the corners.
        assert!(ratio > 0.05, "no sub-cell tested the second-order bound: {ratio}");
    }

    /// The assumption the cell bound rests on (docs/packaging.md): each coarse cell's rates and
    /// accelerations, measured on the coarse grid with the margin, are at least the parts' speeds
    /// and accelerations sampled finely inside the cell (first and second differences over an
    /// eighth of the cell), on random coarse cells of the bundled designs' domains.
    #[test]
    fn the_rates_and_accelerations_bound_a_fine_sample() {
        let mut worst: (Real, Real) = (0.0, 0.0);
        for file in ["designs/fsae-front.yaml", "tests/data/packaging-front.yaml"] {
            let (design, corner) = crate::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
            let solids = corner.packaging.unwrap();
            let Prepared { cells, curvature, .. } = prepare(&corner, &solids, &Domain::of(&design)).unwrap();
            let mut uniform = uniform(0x9e37_79b9_7f4a_7c15);
            for _ in 0..48 {
                let coarse = ((uniform() * cells.len() as Real) as usize).min(cells.len() - 1);
                let ((t0, t1), (r0, r1)) = cells[coarse];
                let n = 8;
                let (dt, dr) = ((t1 - t0) / n as Real, (r1 - r0) / n as Real);
                let ends: Vec<Vec<Ends>> = (0..=n)
                    .map(|j| {
                        (0..=n)
                            .map(|i| {
                                let pose = corner.pose_at_travel(t0 + dt * i as Real, r0 + dr * j as Real).unwrap();
                                Ends::new(&solids.parts(&pose), &pose.knuckle)
                            })
                            .collect()
                    })
                    .collect();
                let mut d = vec![0.0; STRIDE];
                let mut check = |d: &[Real], scale: Real, pick: &dyn Fn(usize) -> Real, kind: usize| {
                    for (p, d) in d.iter().enumerate() {
                        let (measured, estimate) = (d / scale, pick(p));
                        assert!(measured <= estimate + 1e-9, "{file}: cell {coarse}, part {p}: {measured} above {estimate} ({kind})");
                        if estimate > 1e-6 {
                            let w = if kind < 2 { &mut worst.0 } else { &mut worst.1 };
                            *w = w.max(measured / estimate);
                        }
                    }
                };
                // A (travel, rack) pair's member along `axis` (0 travel, 1 rack).
                let along = |v: (Real, Real), axis: usize| if axis == 0 { v.0 } else { v.1 };
                let rate = |p: usize, axis: usize| along(curvature.rates[coarse * STRIDE + p], axis);
                let accel = |p: usize, axis: usize| along(curvature.accels[coarse * STRIDE + p], axis);
                for j in 0..=n {
                    for i in 0..=n {
                        let e = &ends[j][i];
                        if i < n && dt > 0.0 {
                            part_lengths(&solids, &Ends::combine([(1.0, &ends[j][i + 1]), (-1.0, e)]), &mut d);
                            check(&d, dt, &|p| rate(p, 0), 0);
                        }
                        if j < n && dr > 0.0 {
                            part_lengths(&solids, &Ends::combine([(1.0, &ends[j + 1][i]), (-1.0, e)]), &mut d);
                            check(&d, dr, &|p| rate(p, 1), 1);
                        }
                        if i > 0 && i < n && dt > 0.0 {
                            part_lengths(&solids, &Ends::combine([(1.0, &ends[j][i - 1]), (-2.0, e), (1.0, &ends[j][i + 1])]), &mut d);
                            check(&d, dt * dt, &|p| accel(p, 0), 2);
                        }
                        if j > 0 && j < n && dr > 0.0 {
                            part_lengths(&solids, &Ends::combine([(1.0, &ends[j - 1][i]), (-2.0, e), (1.0, &ends[j + 1][i])]), &mut d);
                            check(&d, dr * dr, &|p| accel(p, 1), 3);
                        }
                    }
                }
            }
        }
        // What the margin leaves: at most about 2/3 of each estimate is used (1.5 is the margin).
        assert!(worst.0 < 0.9 && worst.1 < 0.9, "the sample comes near the estimates: {worst:?}");
    }
}
