//! The worst of each clearance over the (travel, rack) domain (docs/packaging.md, `wishbone
//! clearance`): a coarse grid, then branch and bound on its cells with a Lipschitz lower bound per
//! part (per pair), so that no cell can hold a value below the answer by more than
//! [`DOMAIN_TOLERANCE`].

use super::distance::{segment_segment, Capsule, RING_TOLERANCE};
use super::{Clearance, Parts, Solids, CAPSULES, MAX_PAIRS, MAX_SPHERES};
use crate::kinematics::{Corner, KnuckleMotion, Pose, PoseError};
use crate::math::{Point3, Real};
use std::collections::{BinaryHeap, HashMap};

/// The answer is within this of the true minimum over the domain, mm (the product promises 0.01).
pub const DOMAIN_TOLERANCE: Real = 0.005;

/// Coarse grid steps per axis.
pub const GRID_STEPS: usize = 24;

/// The rates measured on the grid's edges are multiplied by this for the cells' bound: the motion
/// is smooth, and a point's speed relative to the knuckle (to the other part) changes by far less
/// than half within one cell (docs/packaging.md).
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

/// The bounded parts' ends at a pose, where the rates are measured: each wheel part's (a sphere's
/// centre twice) in the knuckle's frame, which the wheel solid is fixed in, and each capsule's link
/// pieces' in the body's.
struct Ends {
    wheel: [[Point3; 2]; WHEEL],
    capsules: [[[Point3; 2]; LINK_PIECES]; CAPSULES.len()],
}

impl Ends {
    fn new(parts: &Parts, knuckle: &KnuckleMotion) -> Ends {
        let to_knuckle = |p: &Point3| knuckle.inverse_transform_point(p);
        let mut wheel = [[Point3::origin(); 2]; WHEEL];
        let mut capsules = [[[Point3::origin(); 2]; LINK_PIECES]; CAPSULES.len()];
        for (k, (_, s)) in parts.spheres().iter().enumerate() {
            let c = to_knuckle(&s.center);
            wheel[k] = [c, c];
        }
        for (i, c) in parts.capsules.iter().enumerate() {
            if let Some(c) = c {
                let (a, b) = (to_knuckle(&c.a), to_knuckle(&c.b));
                for u in 0..WHEEL_PIECES {
                    let at = |u: usize| a + (b - a) * (u as Real / WHEEL_PIECES as Real);
                    wheel[MAX_SPHERES + i * WHEEL_PIECES + u] = [at(u), at(u + 1)];
                }
                for (u, piece) in capsules[i].iter_mut().enumerate() {
                    let at = |u: usize| c.a + (c.b - c.a) * (u as Real / LINK_PIECES as Real);
                    *piece = [at(u), at(u + 1)];
                }
            }
        }
        Ends { wheel, capsules }
    }
}

/// How far each bounded part moves relative to the wheel solid, and each piece pair's pieces
/// relative to each other, between two poses, mm (bounds): [`WHEEL`] of them, then [`LINK`].
///
/// The wheel: the solid is fixed to the knuckle, so a part's clearance to it is the distance from
/// the fixed solid to the part seen from the knuckle; each point of a capsule's piece or a sphere
/// is a combination of its ends with weights in [0, 1], so it moves (in the knuckle's frame) no
/// more than its farther-moving end. A pair: the distance between points x = (1−s)a + s·b and
/// y = (1−t)c + t·d changes by at most |Δ(x − y)|, and x − y is a combination with weights in
/// [0, 1] of a − c, a − d, b − c and b − d, so no more than the largest of their changes.
fn displacements(solids: &Solids, a: &Ends, b: &Ends, out: &mut [Real]) {
    let (wheel, link) = out.split_at_mut(WHEEL);
    for (k, w) in wheel.iter_mut().enumerate() {
        let [p, q] = a.wheel[k];
        let [x, y] = b.wheel[k];
        *w = (x - p).norm().max((y - q).norm());
    }
    for (k, &(i, j)) in solids.pairs().iter().enumerate() {
        let (i, j) = (i as usize, j as usize);
        for u in 0..LINK_PIECES {
            for v in 0..LINK_PIECES {
                let (ea, eb) = ((a.capsules[i][u], a.capsules[j][v]), (b.capsules[i][u], b.capsules[j][v]));
                let mut most: Real = 0.0;
                for p in 0..2 {
                    for q in 0..2 {
                        most = most.max(((eb.0[p] - eb.1[q]) - (ea.0[p] - ea.1[q])).norm());
                    }
                }
                link[(k * LINK_PIECES + u) * LINK_PIECES + v] = most;
            }
        }
    }
}

/// The smallest of each clearance over `domain`, to [`DOMAIN_TOLERANCE`], with its part(s) and pose.
pub fn worst_over(corner: &Corner, solids: &Solids, domain: &Domain) -> Result<WorstPair, PoseError> {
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
        displacements(solids, a, b, &mut moved);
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
    let wheel = search(&mut memo, &cells, &rates, 0..WHEEL, |c| (c.wheel_mm, (c.wheel_part, "")))?;
    memo.wheel_done = true;
    let link = search(&mut memo, &cells, &rates, WHEEL..STRIDE, |c| (c.link_mm, c.link_parts))?;
    let poses = memo.seen.len();
    Ok(WorstPair { wheel: Worst { poses, largest_mm: largest.0, ..wheel }, link: Worst { poses, largest_mm: largest.1, ..link } })
}

/// The smallest on an interval of a function that is at least `a` less its rate times the distance
/// from one end and at least `b` less the same from the other, `drop` being the rate times the
/// interval's width: where the two cones cross, or at the far end when one is above the other all
/// along. Never above min(a, b) less half the drop, the bound without the cones' crossing.
fn cones(a: Real, b: Real, drop: Real) -> Real {
    (0.5 * (a + b - drop)).max(a.max(b) - drop)
}

/// A cell of the (travel, rack) grid: its travel span and its rack span.
type Spans = ((Real, Real), (Real, Real));

/// The best value seen, its names and its pose (travel, rack).
type Best = (Real, (&'static str, &'static str), Real, Real);

/// Branch and bound over the cells for one clearance (`pick` its value and names at a pose; its
/// bounded parts' lower bounds from `offset` in a pose's, with their `rates`): a cell's bound is,
/// over the parts, the smallest of each part's lowest corner value less the most that part's
/// clearance can fall from the nearest corner (Lipschitz in each axis); cells that cannot beat the
/// best by [`DOMAIN_TOLERANCE`] are dropped, the rest quartered.
fn search(
    memo: &mut Memo<'_>,
    cells: &[Spans],
    rates: &[(Real, Real)],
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
        let (dt, dr) = (0.5 * (t.1 - t.0), 0.5 * (r.1 - r.0));
        let l = &memo.lowers;
        let cell_rates = &rates[coarse * STRIDE..][..STRIDE];
        let mut lower = Real::INFINITY;
        for p in parts.clone() {
            let (lt, lr) = cell_rates[p];
            // Along each travel edge the part's clearance is above both corners' cones, and
            // across the cell above both edges' bounds, each less its rate times the distance.
            let e0 = cones(l[at[0] + p], l[at[1] + p], 2.0 * lt * dt);
            let e1 = cones(l[at[2] + p], l[at[3] + p], 2.0 * lt * dt);
            lower = lower.min(cones(e0, e1, 2.0 * lr * dr));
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
