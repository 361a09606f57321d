//! The worst of each clearance over the (travel, rack) domain (docs/packaging.md, `wishbone
//! clearance`): a coarse grid, then branch and bound on its cells with a Lipschitz lower bound, so
//! that no cell can hold a value below the answer by more than [`DOMAIN_TOLERANCE`].

use super::{Clearance, Solids};
use crate::kinematics::{Corner, Pose, PoseError};
use crate::math::Real;
use std::collections::{BinaryHeap, HashMap};

/// The answer is within this of the true minimum over the domain, mm (the product promises 0.01).
pub const DOMAIN_TOLERANCE: Real = 0.005;

/// Coarse grid steps per axis.
pub const GRID_STEPS: usize = 24;

/// The rates measured on the grid's edges are multiplied by this for the cells' bound: the motion
/// is smooth, and a point's speed changes by far less than half within one cell (docs/packaging.md).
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

/// The poses evaluated, by (travel, rack) bits.
struct Memo<'a> {
    corner: &'a Corner,
    solids: &'a Solids,
    seen: HashMap<(u64, u64), (Clearance, Pose)>,
}

impl Memo<'_> {
    fn at(&mut self, t: Real, r: Real) -> Result<(Clearance, Pose), PoseError> {
        let key = (t.to_bits(), (r + 0.0).to_bits());
        if let Some(v) = self.seen.get(&key) {
            return Ok(*v);
        }
        let pose = self.corner.pose_at_travel(t, r)?;
        let v = (self.solids.clearance(&pose), pose);
        self.seen.insert(key, v);
        Ok(v)
    }
}

/// How far any point of the wheel solid, and of any part, moves between two poses, mm (bounds).
fn displacements(solids: &Solids, a: &Pose, b: &Pose) -> (Real, Real) {
    // The ring: |ΔW| plus the rotation's chord at the ring's farthest point from W.
    let s = &solids.sizes;
    let reach = s.tyre_radius().hypot(s.tyre_width / 2.0);
    let rotation = (b.knuckle.rotation * a.knuckle.rotation.inverse()).angle();
    let ring = (b.wheel_center - a.wheel_center).norm() + 2.0 * (rotation / 2.0).sin() * reach;
    // Parts: every capsule and sphere point is an affine combination of moving joints with
    // weights in [0, 1], so it moves no more than the farthest-moving joint.
    let mut parts: Real = (b.upper_ball - a.upper_ball).norm();
    parts = parts.max((b.lower_ball - a.lower_ball).norm());
    parts = parts.max((b.tie_rod_outer - a.tie_rod_outer).norm());
    parts = parts.max((b.tie_rod_inner - a.tie_rod_inner).norm());
    if let (Some(x), Some(y)) = (&a.actuation, &b.actuation) {
        parts = parts.max((y.part_joint - x.part_joint).norm());
        parts = parts.max((y.damper_end - x.damper_end).norm());
        if let (Some(p), Some(q)) = (x.rocker_rod, y.rocker_rod) {
            parts = parts.max((q - p).norm());
        }
    }
    (ring, parts)
}

/// Lipschitz rates of both clearances per mm of travel and of rack, measured on the grid's edges.
struct Rates {
    wheel: (Real, Real),
    link: (Real, Real),
}

/// The smallest of each clearance over `domain`, to [`DOMAIN_TOLERANCE`], with its part(s) and pose.
pub fn worst_over(corner: &Corner, solids: &Solids, domain: &Domain) -> Result<WorstPair, PoseError> {
    let mut memo = Memo { corner, solids, seen: HashMap::new() };
    let (t0, t1) = domain.travel;
    let (r0, r1) = domain.rack;
    let nt = if t1 > t0 { GRID_STEPS } else { 1 };
    let nr = if r1 > r0 { GRID_STEPS } else { 1 };
    let tv = |i: usize| if nt == 1 { t0 } else { t0 + (t1 - t0) * i as Real / nt as Real };
    let rv = |j: usize| if nr == 1 { r0 } else { r0 + (r1 - r0) * j as Real / nr as Real };
    let (ti, rj) = (if nt == 1 { 0 } else { nt }, if nr == 1 { 0 } else { nr });
    // The coarse grid, rack-major.
    let mut grid = Vec::with_capacity((ti + 1) * (rj + 1));
    for j in 0..=rj {
        for i in 0..=ti {
            grid.push(memo.at(tv(i), rv(j))?);
        }
    }
    let node = |i: usize, j: usize| &grid[j * (ti + 1) + i];
    let ht = if ti == 0 { 0.0 } else { (t1 - t0) / ti as Real };
    let hr = if rj == 0 { 0.0 } else { (r1 - r0) / rj as Real };
    let mut rates = Rates { wheel: (0.0, 0.0), link: (0.0, 0.0) };
    for j in 0..=rj {
        for i in 0..=ti {
            let a = &node(i, j).1;
            if i < ti {
                let (ring, parts) = displacements(solids, a, &node(i + 1, j).1);
                rates.wheel.0 = rates.wheel.0.max((ring + parts) / ht);
                rates.link.0 = rates.link.0.max(2.0 * parts / ht);
            }
            if j < rj {
                let (ring, parts) = displacements(solids, a, &node(i, j + 1).1);
                rates.wheel.1 = rates.wheel.1.max((ring + parts) / hr);
                rates.link.1 = rates.link.1.max(2.0 * parts / hr);
            }
        }
    }
    let scale = |(a, b): (Real, Real)| (a * RATE_MARGIN, b * RATE_MARGIN);
    let wheel_rates = scale(rates.wheel);
    let link_rates = scale(rates.link);
    let cells: Vec<Spans> = (0..rj.max(1))
        .flat_map(|j| (0..ti.max(1)).map(move |i| (i, j)))
        .map(|(i, j)| ((tv(i), if ti == 0 { tv(0) } else { tv(i + 1) }), (rv(j), if rj == 0 { rv(0) } else { rv(j + 1) })))
        .collect();
    let wheel = search(&mut memo, &cells, wheel_rates, |c| (c.wheel_mm, c.wheel_part.to_string()))?;
    let link = search(&mut memo, &cells, link_rates, |c| (c.link_mm, c.link_pair()))?;
    let poses = memo.seen.len();
    let largest = |f: fn(&Clearance) -> Real| grid.iter().map(|(c, _)| f(c)).fold(Real::NEG_INFINITY, Real::max);
    Ok(WorstPair {
        wheel: Worst { poses, largest_mm: largest(|c| c.wheel_mm), ..wheel },
        link: Worst { poses, largest_mm: largest(|c| c.link_mm), ..link },
    })
}

/// A cell of the (travel, rack) grid: its travel span and its rack span.
type Spans = ((Real, Real), (Real, Real));

/// Branch and bound over the cells for one clearance (`pick`): a cell's bound is its smallest
/// corner value less the most the clearance can fall from the nearest corner (Lipschitz in each
/// axis); cells that cannot beat the best by [`DOMAIN_TOLERANCE`] are dropped, the rest quartered.
fn search(
    memo: &mut Memo<'_>,
    cells: &[Spans],
    (lt, lr): (Real, Real),
    pick: impl Fn(&Clearance) -> (Real, String),
) -> Result<Worst, PoseError> {
    let mut best = (Real::INFINITY, String::new(), 0.0, 0.0);
    let value = |memo: &mut Memo<'_>, t: Real, r: Real, best: &mut (Real, String, Real, Real)| -> Result<Real, PoseError> {
        let (c, _) = memo.at(t, r)?;
        let (v, parts) = pick(&c);
        // Ties: the pose first in (rack, travel) order, as a sweep lists rows.
        if v < best.0 || (v == best.0 && (r, t) < (best.3, best.2)) {
            *best = (v, parts, t, r);
        }
        Ok(v)
    };
    let mut heap = BinaryHeap::new();
    let bound = |corner_min: Real, t: (Real, Real), r: (Real, Real)| corner_min - 0.5 * (lt * (t.1 - t.0) + lr * (r.1 - r.0));
    let corners =
        |memo: &mut Memo<'_>, t: (Real, Real), r: (Real, Real), best: &mut (Real, String, Real, Real)| -> Result<Real, PoseError> {
            let mut m = Real::INFINITY;
            for &tt in &[t.0, t.1] {
                for &rr in &[r.0, r.1] {
                    m = m.min(value(memo, tt, rr, best)?);
                }
            }
            Ok(m)
        };
    for &(t, r) in cells {
        let m = corners(memo, t, r, &mut best)?;
        heap.push(Cell { t, r, lower: bound(m, t, r) });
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
        let ts = if cell.t.1 > cell.t.0 { vec![(cell.t.0, tm), (tm, cell.t.1)] } else { vec![cell.t] };
        let rs = if cell.r.1 > cell.r.0 { vec![(cell.r.0, rm), (rm, cell.r.1)] } else { vec![cell.r] };
        for &t in &ts {
            for &r in &rs {
                let m = corners(memo, t, r, &mut best)?;
                let lower = bound(m, t, r);
                if lower < best.0 - DOMAIN_TOLERANCE {
                    heap.push(Cell { t, r, lower });
                }
            }
        }
    }
    Ok(Worst { value_mm: best.0, parts: best.1, travel: best.2, rack: best.3, largest_mm: Real::NEG_INFINITY, poses: 0 })
}
