//! `wishbone tune` (docs/sensitivity.md): move the named coordinates, each within ±limit of the file's value,
//! so that every target of the design is met and, optionally, one column is as flat as possible
//! over the design's travel sweep; then write the file back with only those numbers changed.
//!
//! A target the file meets is kept: a constraint, never a penalty the objective can outweigh (issue
//! 27: flattening camber took the road corner's scrub radius to 60.03 in [−10, 60]). The solve is
//! [`feasible`]'s log-barrier interior-point method, in two stages:
//! 1. the unmet targets' distances outside their ranges (each aimed [`AIM`] of its width inside,
//!    divided by the width), least squares, with every met target kept; a target that passes at an
//!    accepted point is kept from then on;
//! 2. with `--minimize COLUMN`: COLUMN(travel) − COLUMN(0) at each pose of the default travel sweep,
//!    divided by the column's range over that sweep in the original design, least squares, with
//!    every kept target kept and every unmet one no worse than stage 1 left it.
//!
//! Kept means: at every pose of the target's scope (each pose of a travel or rack sweep is its own
//! constraint), the value stays strictly inside a bound [`MARGIN`] of the width inside the range
//! (less where the file itself is closer to the edge), and every accepted point passes the target
//! by the very function `check` uses. The limit is the barrier's box. A point where the linkage does
//! not assemble, a sweep does not reach or a load case has no answer is never accepted. The tuned
//! file is then evaluated as `check` evaluates it, and a kept target that failed there would be an
//! error with nothing written.

use crate::columns::{self, Column};
use crate::design::edit::{self, Edit};
use crate::design::{Design, DesignError, Measure, Target, TargetScope};
use crate::kinematics::sensitivity::{self, Coordinate};
use crate::kinematics::Corner;
use crate::math::Real;
use crate::sweep::{self, evaluate_targets, targets_over, Sweep, TargetResult};
use feasible::{Bound, Effort, Limits, Model, Point, Stage};
use std::ops::Range;

mod feasible;

/// What to tune.
#[derive(Debug, Clone)]
pub struct TuneJob {
    pub free: Vec<Coordinate>,
    /// Largest move of each coordinate from the file's value, mm (> 0).
    pub limit_mm: Real,
    /// The column to flatten over the travel sweep.
    pub minimize: Option<&'static Column>,
}

/// Why a tune request is refused (bad input, exit 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    #[error("--free {0}: unknown point; the points of this design are: {1}")]
    UnknownPoint(String, String),
    #[error("--free {0}: unknown axis `{1}`: expected POINT.x, POINT.y or POINT.z")]
    UnknownAxis(String, String),
    #[error("--free: {0} is named twice")]
    Twice(String),
    #[error("--free: name at least one coordinate, as POINT.AXIS (e.g. tie_rod_inner.z)")]
    NoneFree,
    #[error("--limit {0}: the limit must be a finite number of mm greater than 0")]
    Limit(Real),
    #[error("--minimize {0}: {1}")]
    Column(String, String),
    #[error(transparent)]
    Design(#[from] DesignError),
    #[error(transparent)]
    Edit(#[from] edit::EditError),
    #[error(
        "{0}: the number could not be located exactly in the file (the rewritten file would not say the design meant){1}; no file written"
    )]
    Locate(String, String),
    #[error("{0}: the file meets this target and the tuned design would not; no file written (tune must keep it: please report this)")]
    Lost(String),
}

/// The YAML constructs in `source` that a rewrite by position cannot follow (anchors, aliases,
/// tags, quoted keys, flow mappings), for the message of a rewrite that failed its check: `` (the
/// file uses an anchor `&`, …)`` or empty.
fn constructs(source: &str) -> String {
    let mut found: Vec<&str> = Vec::new();
    for line in source.lines() {
        let code = line.split(" #").next().unwrap_or(line);
        let t = code.trim_start();
        let mut add = |what: &'static str| {
            if !found.contains(&what) {
                found.push(what);
            }
        };
        if t.starts_with('"') || t.starts_with('\'') {
            add("a quoted key");
        }
        if code.contains(" &") || code.contains("[&") || code.contains(",&") {
            add("an anchor `&`");
        }
        if code.contains(" *") || code.contains("[*") || code.contains(",*") {
            add("an alias `*`");
        }
        if code.contains("!!") || code.contains(" !") {
            add("a tag `!`");
        }
        if t.starts_with('{') {
            add("a flow mapping `{…}` as a whole document");
        }
        if code.contains(": \"") || code.contains(": '") {
            add("a quoted value");
        }
    }
    if found.is_empty() {
        String::new()
    } else {
        format!(" (the file uses {}; write the numbers plainly to tune them)", found.join(", "))
    }
}

/// `POINT.AXIS` (POINT as `wishbone sensitivity` names it; a leading `hardpoints.` is allowed).
pub fn parse_free(design: &Design, text: &str) -> Result<Coordinate, TuneError> {
    let t = text.trim();
    let (point, axis) = t.rsplit_once('.').ok_or_else(|| TuneError::UnknownAxis(t.into(), String::new()))?;
    let point = point.strip_prefix("hardpoints.").unwrap_or(point);
    let points = sensitivity::points(design);
    if !points.iter().any(|p| p == point) {
        return Err(TuneError::UnknownPoint(t.into(), points.join(", ")));
    }
    let axis = match axis {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        other => return Err(TuneError::UnknownAxis(t.into(), other.into())),
    };
    Ok(Coordinate { point: point.into(), axis })
}

/// The job from the flags: coordinates checked against the design, the limit and the column.
pub fn job(design: &Design, free: &[String], limit_mm: Real, minimize: Option<&str>) -> Result<TuneJob, TuneError> {
    if !(limit_mm.is_finite() && limit_mm > 0.0) {
        return Err(TuneError::Limit(limit_mm));
    }
    let mut coords: Vec<Coordinate> = Vec::new();
    for f in free.iter().flat_map(|f| f.split(',')).filter(|f| !f.trim().is_empty()) {
        let c = parse_free(design, f)?;
        if coords.contains(&c) {
            return Err(TuneError::Twice(c.label()));
        }
        coords.push(c);
    }
    if coords.is_empty() {
        return Err(TuneError::NoneFree);
    }
    let minimize = match minimize {
        None => None,
        Some(name) => {
            let c = columns::by_name(name).ok_or_else(|| {
                TuneError::Column(
                    name.into(),
                    "no such column; it names a column of `wishbone sweep` (docs/columns.md), e.g. toe_deg".into(),
                )
            })?;
            if !c.applies_to(design.axle, design.features()) {
                return Err(TuneError::Column(name.into(), "that column does not apply to this design".into()));
            }
            Some(c)
        }
    };
    // Every free coordinate must be a number the editor can find.
    for c in &coords {
        edit::point_spans(design.source(), &c.key()).ok_or(edit::EditError { key: c.key(), axis: c.axis })?;
    }
    Ok(TuneJob { free: coords, limit_mm, minimize })
}

/// A design's evaluation: its targets and the minimized column's values over the travel sweep.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub targets: Vec<TargetResult>,
    /// COLUMN at each pose of the default travel sweep (with `--minimize`).
    pub column: Vec<Real>,
}

impl Evaluation {
    pub fn all_met(&self) -> bool {
        self.targets.iter().all(|t| t.pass)
    }

    /// max − min of the minimized column over the travel sweep.
    pub fn column_range(&self) -> Option<Real> {
        let min = self.column.iter().copied().fold(Real::INFINITY, Real::min);
        let max = self.column.iter().copied().fold(Real::NEG_INFINITY, Real::max);
        (!self.column.is_empty()).then_some(max - min)
    }
}

/// A design's targets as `check` evaluates them, and the minimized column over the travel sweep;
/// `None` when the design does not assemble or cannot reach its sweeps.
pub fn evaluate(design: &Design, minimize: Option<&Column>) -> Option<Evaluation> {
    let corner = Corner::new(design).ok()?;
    crate::check_design(design, &corner).ok()?;
    let targets = evaluate_targets(design, &corner).ok()?;
    let column = match minimize {
        Some(c) => {
            Sweep::run(&corner, &design.default_travel(), &[0.0]).ok()?.rows.iter().map(|m| c.value(m)).collect::<Option<Vec<Real>>>()?
        }
        None => Vec::new(),
    };
    Some(Evaluation { targets, column })
}

/// A kept target's margin, as a fraction of its width: the tuned value stays at least this far
/// inside the range wherever the file left room for it (otherwise half its distance to the edge).
pub const MARGIN: Real = 1e-4;
/// How far inside its range an unmet target is aimed, as a fraction of its width, so that it is met
/// with room to spare once it is met.
pub const AIM: Real = 1e-3;
/// How much an unmet target may worsen while the column is flattened, as a fraction of its width:
/// rounding only (the barrier needs a point strictly inside its bounds).
const WORSEN: Real = 1e-9;

/// A target's width for scaling: max − min, 1 where they are equal.
fn width(t: &Target) -> Real {
    if t.max > t.min {
        t.max - t.min
    } else {
        1.0
    }
}

/// Where each quantity lies in a probe's signals: each target's values at the poses of its scope in
/// the order `check` takes them, then COLUMN(travel) − COLUMN(design) at each pose of the travel
/// sweep (with `--minimize`), then the linkage's reach beyond what the file needs of it.
struct Layout {
    targets: Vec<Range<usize>>,
    column: Range<usize>,
    reach: Range<usize>,
}

/// Reach the file needs of the linkage (every command refuses a file whose travel, rack or load
/// cases are beyond it), kept like a met target so that the solve does not end against the wall
/// where a pose stops solving (without it, a tuned file's load case at 77.2 mm of bump solved while
/// its reach read 77.1999999990 mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reach {
    /// The bump reach at `rack` must be at least `needed` (the design's bump travel, a load case).
    Bump { rack: Real, needed: Real },
    /// The droop reach at `rack` must be at most `needed`.
    Droop { rack: Real, needed: Real },
    /// At travel 0, the rack must reach `needed`, an end of the file's rack range: towards +y
    /// (`max`) or −y.
    Rack { max: bool, needed: Real },
}

impl Reach {
    /// What the file needs of the linkage: at rack 0 the design's travel and the load cases there,
    /// at each other rack of a load case those cases' travels; at travel 0 the file's rack range.
    fn of(design: &Design) -> Vec<Reach> {
        let mut racks: Vec<Real> = vec![0.0];
        for c in &design.loads {
            if !racks.contains(&(c.rack + 0.0)) {
                racks.push(c.rack + 0.0);
            }
        }
        let mut out = Vec::new();
        for &rack in &racks {
            let mut travels: Vec<Real> = design.loads.iter().filter(|c| c.rack + 0.0 == rack).map(|c| c.travel).collect();
            if rack == 0.0 {
                travels.extend([design.travel.bump, -design.travel.droop]);
            }
            out.push(Reach::Bump { rack, needed: travels.iter().copied().fold(Real::NEG_INFINITY, Real::max) });
            out.push(Reach::Droop { rack, needed: travels.iter().copied().fold(Real::INFINITY, Real::min) });
        }
        if let (Some(r), crate::design::Axle::Front) = (design.rack, design.axle) {
            out.extend([Reach::Rack { max: false, needed: r.min }, Reach::Rack { max: true, needed: r.max }]);
        }
        out
    }

    /// How far the linkage reaches beyond the need (NaN where it cannot tell).
    fn spare(&self, corner: &Corner) -> Real {
        match *self {
            Reach::Bump { rack, needed } => corner.at_rack(rack).map_or(Real::NAN, |s| s.travel_range().1 - needed),
            Reach::Droop { rack, needed } => corner.at_rack(rack).map_or(Real::NAN, |s| needed - s.travel_range().0),
            // At the rack's end, solved to travel 0 (where check_design walks it), how much farther the
            // rack reaches at that λ: a smooth measure that is zero where the walk would stop there.
            Reach::Rack { max, needed } => lambda_at_design_height(corner, needed)
                .and_then(|lambda| corner.rack_range_at(lambda))
                .map_or(Real::NAN, |(lo, hi)| if max { hi - needed } else { needed - lo }),
        }
    }

    /// The scale of its margin: the design's travel or rack span, mm.
    fn span(&self, design: &Design) -> Real {
        match self {
            Reach::Rack { .. } => design.rack.map_or(1.0, |r| r.max - r.min),
            _ => design.travel.bump + design.travel.droop,
        }
        .max(1.0)
    }
}

/// A design evaluated at one point of the free coordinates.
struct Probe {
    signals: Vec<Real>,
    /// Every target as `check` finds it.
    results: Vec<TargetResult>,
}

/// The designs `tune` tries: the input with the free coordinates at x.
struct Tuning<'a> {
    design: &'a Design,
    job: &'a TuneJob,
    layout: Layout,
    reach: Vec<Reach>,
    needs_travel: bool,
    needs_rack: bool,
}

impl<'a> Tuning<'a> {
    fn new(design: &'a Design, job: &'a TuneJob) -> Self {
        let needs = |s: TargetScope| design.targets.iter().any(|t| t.scope == s);
        let (travel, rack) = (design.default_travel().len(), design.default_rack().len());
        let mut at = 0;
        let mut rows = |n: usize| {
            at += n;
            at - n..at
        };
        let targets = design
            .targets
            .iter()
            .map(|t| {
                rows(match t.scope {
                    TargetScope::Design | TargetScope::Loads => 1,
                    TargetScope::Travel => travel,
                    TargetScope::Rack => rack,
                    // The smallest and the largest over travel × rack (a clearance's by its search).
                    TargetScope::Surface => 2,
                })
            })
            .collect();
        let column = rows(if job.minimize.is_some() { travel } else { 0 });
        let reach_needs = Reach::of(design);
        let reach = rows(reach_needs.len());
        let layout = Layout { targets, column, reach };
        Tuning {
            design,
            job,
            layout,
            reach: reach_needs,
            needs_travel: needs(TargetScope::Travel) || job.minimize.is_some(),
            needs_rack: needs(TargetScope::Rack),
        }
    }

    fn design_at(&self, x: &[Real]) -> Design {
        let mut d = self.design.clone();
        for (c, &x) in self.job.free.iter().zip(x) {
            if let Some(p) = sensitivity::point_mut(&mut d, &c.point) {
                p[c.axis] = x;
            }
        }
        d
    }
}

impl Model for Tuning<'_> {
    type Probe = Probe;

    /// The design at x held to what every command needs of a file (`check_design`), and its targets
    /// by the sweeps and the function `check` uses.
    fn probe(&self, x: &[Real]) -> Option<Probe> {
        let d = self.design_at(x);
        let corner = Corner::new(&d).ok()?;
        crate::check_design(&d, &corner).ok()?;
        let at_design = corner.metrics_at(0.0, 0.0).ok()?;
        let travel = if self.needs_travel { Sweep::run(&corner, &d.default_travel(), &[0.0]).ok()?.rows } else { Vec::new() };
        let rack = if self.needs_rack { Sweep::run(&corner, &[0.0], &d.default_rack()).ok()?.rows } else { Vec::new() };
        let loads = sweep::loads_for_targets(&d, &corner);
        let mut results = targets_over(&d, &at_design, &travel, &rack, &loads);
        sweep::over_surface(&d, &corner, &mut results).ok()?;
        let mut signals = Vec::with_capacity(self.layout.column.end);
        for (t, r) in d.targets.iter().zip(&results) {
            match t.measure {
                Measure::Column(_) if t.scope == TargetScope::Surface => {
                    let defined = r.min.is_finite();
                    signals.push(if defined { r.min } else { Real::NAN });
                    signals.push(if defined { r.max } else { Real::NAN });
                }
                Measure::Column(c) => {
                    let rows = match t.scope {
                        TargetScope::Design => std::slice::from_ref(&at_design),
                        TargetScope::Travel => &travel[..],
                        TargetScope::Rack => &rack[..],
                        TargetScope::Loads | TargetScope::Surface => &[],
                    };
                    signals.extend(rows.iter().map(|m| c.value(m).unwrap_or(Real::NAN)));
                }
                Measure::Load(m) => signals.push(sweep::load_value(m, &loads).unwrap_or(Real::NAN)),
            }
        }
        if let Some(c) = self.job.minimize {
            let zero = c.value(&at_design).unwrap_or(Real::NAN);
            signals.extend(travel.iter().map(|m| c.value(m).map_or(Real::NAN, |v| v - zero)));
        }
        signals.extend(self.reach.iter().map(|r| r.spare(&corner)));
        (signals.len() == self.layout.reach.end).then_some(Probe { signals, results })
    }

    fn signals<'p>(&self, p: &'p Probe) -> &'p [Real] {
        &p.signals
    }
}

/// λ where the wheel centre is at its design height at `rack` (travel 0), by the secant method from
/// the design's λ (steering moves it little); `None` where the poses on the way do not solve. A
/// pose at a rack end solved this way is what `check_design` walks to, at a few poses' cost
/// instead of a rack slice's hundreds.
fn lambda_at_design_height(corner: &Corner, rack: Real) -> Option<Real> {
    let z0 = corner.design_wheel_z();
    let dz = |l: Real| corner.pose(l, rack).ok().map(|p| p.wheel_center.z - z0);
    let (mut a, mut b) = (corner.design_pose().lambda, corner.design_pose().lambda + 1e-4);
    let (mut fa, mut fb) = (dz(a)?, dz(b)?);
    for _ in 0..30 {
        if fb.abs() <= 1e-9 {
            return Some(b);
        }
        if fb == fa {
            return None;
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = dz(b)?;
    }
    None
}

/// The barrier's edge inside a range's edge, as an inward offset, for a value `gap` inside it:
/// `margin` where there is room for twice that, half the gap where there is less, and `delta`
/// outside for a value on the edge itself (the stage's pass check then holds the edge).
fn inward(gap: Real, margin: Real, delta: Real) -> Real {
    if gap > 0.0 && gap >= 2.0 * margin {
        margin
    } else if gap > 0.0 {
        gap / 2.0
    } else {
        -delta
    }
}

/// The two stages of a tune and what they share.
///
/// Every target met at the start is *kept*: at each of its poses a bound just inside its range, and
/// each accepted point must pass it as `check` does. The unmet targets are *open*: first the
/// violations of the open targets are minimized (each aimed [`AIM`] inside its range); an open
/// target that passes at an accepted point is kept from then on. Then, with `--minimize`, the
/// column's flatness, with every open target bounded by how far out it is there (it may get better,
/// not worse).
struct Stages<'a> {
    tuning: &'a Tuning<'a>,
    flat_scale: Real,
    flatten: bool,
    /// Per target: its bounds while kept.
    kept: Vec<Option<Vec<Bound>>>,
    /// Per open target while flattening: its bounds where it stood when flattening began.
    open: Vec<Vec<Bound>>,
    /// The reach the file has to spare, kept as a met target is.
    reach: Vec<Bound>,
    bounds: Vec<Bound>,
    /// The signals the input defines: they must stay defined.
    defined: Vec<bool>,
}

impl<'a> Stages<'a> {
    fn new(tuning: &'a Tuning<'a>, start: &Probe, flat_scale: Real) -> Self {
        let n = tuning.design.targets.len();
        let mut s = Stages {
            tuning,
            flat_scale,
            flatten: false,
            kept: vec![None; n],
            open: vec![Vec::new(); n],
            reach: Vec::new(),
            bounds: Vec::new(),
            defined: start.signals.iter().map(|v| v.is_finite()).collect(),
        };
        for (i, r) in start.results.iter().enumerate() {
            if r.pass {
                s.kept[i] = Some(s.kept_bounds(i, &start.signals));
            }
        }
        // A reach the input lacks or cannot tell is left to check_design alone.
        let rows = tuning.layout.reach.clone();
        s.reach = rows
            .zip(&tuning.reach)
            .filter(|(row, _)| start.signals[*row] >= 0.0)
            .map(|(row, r)| {
                let w = r.span(tuning.design);
                Bound { row, lo: inward(start.signals[row], MARGIN * w, WORSEN * w), hi: Real::INFINITY, scale: w }
            })
            .collect();
        s.collect();
        s
    }

    /// Bounds just inside target i's range at each of its poses, for signals that meet it.
    fn kept_bounds(&self, i: usize, s: &[Real]) -> Vec<Bound> {
        let t = &self.tuning.design.targets[i];
        let w = width(t);
        let margin = if t.max > t.min { MARGIN * w } else { 0.0 };
        self.tuning.layout.targets[i]
            .clone()
            .filter(|&row| s[row].is_finite())
            .map(|row| {
                let v = s[row];
                let lo = t.min + inward(v - t.min, margin, WORSEN * w);
                let hi = t.max - inward(t.max - v, margin, WORSEN * w);
                Bound { row, lo, hi, scale: w }
            })
            .collect()
    }

    /// Bounds on target i's values no wider than its range, nor than where they are now.
    fn open_bounds(&self, i: usize, s: &[Real]) -> Vec<Bound> {
        let t = &self.tuning.design.targets[i];
        let rows = self.tuning.layout.targets[i].clone();
        let values = || rows.clone().map(|r| s[r]).filter(|v| v.is_finite());
        let lo = values().fold(t.min, Real::min);
        let hi = values().fold(t.max, Real::max);
        let delta = WORSEN * width(t);
        rows.filter(|&row| s[row].is_finite()).map(|row| Bound { row, lo: lo - delta, hi: hi + delta, scale: width(t) }).collect()
    }

    fn collect(&mut self) {
        let open = self.open.iter().enumerate().filter(|(i, _)| self.flatten && self.kept[*i].is_none()).flat_map(|(_, b)| b);
        self.bounds = self.kept.iter().flatten().flatten().chain(open).chain(&self.reach).copied().collect();
    }

    /// From driving the open targets in to flattening the column, at signals `s`.
    fn start_flattening(&mut self, s: &[Real]) {
        self.flatten = true;
        for i in 0..self.kept.len() {
            if self.kept[i].is_none() {
                self.open[i] = self.open_bounds(i, s);
            }
        }
        self.collect();
    }

    /// The bounds at their edge (within 1e-3 of the target's width) or the coordinates at their
    /// limit at x: what held the solve back.
    fn held(&self, at: &Point<Probe>, limits: &Limits) -> Vec<Held> {
        let mut held = Vec::new();
        for (i, rows) in self.tuning.layout.targets.iter().enumerate() {
            let near = self.bounds.iter().filter(|b| rows.contains(&b.row)).find(|b| b.slack(at.probe.signals[b.row]) < 1e-3);
            if let Some(b) = near {
                held.push(Held::Target { index: i, value: at.probe.signals[b.row] });
            }
        }
        for b in &self.reach {
            if b.slack(at.probe.signals[b.row]) < 1e-3 {
                let r = self.tuning.reach[b.row - self.tuning.layout.reach.start];
                held.push(Held::Reach { reach: r, spare: at.probe.signals[b.row] });
            }
        }
        for (k, (&x, &c)) in at.x.iter().zip(&limits.center).enumerate() {
            if (x - c).abs() >= limits.limit * (1.0 - 1e-3) {
                held.push(Held::Limit { index: k, change: x - c });
            }
        }
        held
    }
}

impl Stage<Probe> for Stages<'_> {
    fn residuals(&self, s: &[Real]) -> Vec<Real> {
        let layout = &self.tuning.layout;
        if self.flatten {
            return layout.column.clone().map(|row| if self.defined[row] { s[row] / self.flat_scale } else { 0.0 }).collect();
        }
        let mut r = Vec::new();
        for (i, t) in self.tuning.design.targets.iter().enumerate().filter(|(i, _)| self.kept[*i].is_none()) {
            let w = width(t);
            let aim = if t.max > t.min { AIM * w } else { 0.0 };
            for row in layout.targets[i].clone() {
                let v = s[row];
                let outside = (v - (t.max - aim)).max(0.0) + ((t.min + aim) - v).max(0.0);
                r.push(if self.defined[row] { outside / w } else { 0.0 });
            }
        }
        r
    }

    fn bounds(&self) -> &[Bound] {
        &self.bounds
    }

    fn admits(&self, p: &Probe) -> bool {
        let kept = self.kept.iter().zip(&p.results).all(|(k, r)| k.is_none() || r.pass);
        kept && self.defined.iter().zip(&p.signals).all(|(d, v)| !d || v.is_finite())
    }

    fn accepted(&mut self, p: &Probe) {
        let mut changed = false;
        for i in 0..self.kept.len() {
            if self.kept[i].is_none() && p.results[i].pass {
                self.kept[i] = Some(self.kept_bounds(i, &p.signals));
                changed = true;
            }
        }
        if changed {
            self.collect();
        }
    }

    fn done(&self) -> bool {
        !self.flatten && self.kept.iter().all(Option::is_some)
    }
}

/// What held a solve back: a target at the edge of its range, or a coordinate at its limit.
#[derive(Debug, Clone, PartialEq)]
pub enum Held {
    /// Target `index` of the design, at `value` at the pose nearest its edge.
    Target { index: usize, value: Real },
    /// Free coordinate `index` of the job, moved by `change` (±limit).
    Limit { index: usize, change: Real },
    /// The linkage's reach, `spare` mm beyond the need.
    Reach { reach: Reach, spare: Real },
}

/// Why nothing moved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Idle {
    /// Every target met and no column to flatten.
    NothingToDo,
    /// Every target met and the column already constant over travel.
    AlreadyFlat,
    /// No move within the limit improves without a met target leaving its range or the linkage
    /// breaking.
    NoImprovement,
}

/// The largest extent of the design's points along one axis, mm: a `--limit` beyond it bounds
/// nothing.
pub fn span_mm(design: &Design) -> Real {
    let coords = sensitivity::coordinates(design);
    (0..3)
        .map(|axis| {
            let v: Vec<Real> = coords.iter().filter(|c| c.axis == axis).filter_map(|c| sensitivity::get(design, c)).collect();
            v.iter().copied().fold(Real::NEG_INFINITY, Real::max) - v.iter().copied().fold(Real::INFINITY, Real::min)
        })
        .fold(0.0, Real::max)
}

/// The warning for a `--limit` larger than the whole design (`--limit 1e308` as "no limit"): it is
/// taken as it is, which bounds nothing.
pub fn limit_warning(design: &Design, limit_mm: Real) -> Option<String> {
    let span = span_mm(design);
    (limit_mm > span).then(|| {
        format!(
            "--limit {} mm is more than the design's points span ({} mm along their longest axis): it bounds nothing, and each free coordinate moves as far as the targets and the linkage let it",
            crate::format::shortest(limit_mm),
            crate::format::display(span)
        )
    })
}

/// A tune's outcome.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// Each free coordinate: (coordinate, value before, value after).
    pub moves: Vec<(Coordinate, Real, Real)>,
    pub before: Evaluation,
    /// The tuned file's targets as `check` evaluates them: every target `before` meets, it meets.
    pub after: Evaluation,
    /// The tuned file's text: the input with only the moved numbers rewritten.
    pub text: String,
    /// The tuned design, loaded back from `text`.
    pub design: Design,
    /// What held the solve back where it stopped.
    pub held: Vec<Held>,
    /// Why nothing moved, where nothing did.
    pub idle: Option<Idle>,
    /// Designs evaluated and steps taken.
    pub effort: Effort,
}

/// Solves the job and rewrites the file. Every target the input meets is met at every point the
/// solve accepts, and by the written file as `check` evaluates it (else an error and no file).
/// The written text is loaded back and checked: it assembles, reaches its sweeps, and differs from
/// the input only in the free coordinates, each within the limit.
pub fn tune(design: &Design, job: &TuneJob) -> Result<Tuned, TuneError> {
    let before = evaluate(design, job.minimize).ok_or_else(|| design.error_at("hardpoints", "the design does not assemble"))?;
    let x0: Vec<Real> = job.free.iter().map(|c| sensitivity::get(design, c).unwrap_or(0.0)).collect();
    let flat_scale = before.column_range().filter(|r| *r > 1e-12).unwrap_or(1.0);
    let tuning = Tuning::new(design, job);
    let start = tuning.probe(&x0).ok_or_else(|| design.error_at("hardpoints", "the design does not assemble"))?;
    let limits = Limits { center: x0.clone(), limit: job.limit_mm };
    let mut stages = Stages::new(&tuning, &start, flat_scale);
    let mut effort = Effort::default();
    let mut at = feasible::minimize(&tuning, &mut stages, &limits, Point { x: x0.clone(), probe: start }, &mut effort);
    if job.minimize.is_some() {
        stages.start_flattening(&at.probe.signals);
        at = feasible::minimize(&tuning, &mut stages, &limits, at, &mut effort);
    }
    let xs = at.x.clone();
    let flat = before.column_range().is_some_and(|r| r == 0.0);
    let idle = (xs == x0).then_some(match (before.all_met(), job.minimize) {
        (true, None) => Idle::NothingToDo,
        (true, Some(_)) if flat => Idle::AlreadyFlat,
        _ => Idle::NoImprovement,
    });
    // With nothing to do nothing was held back, however near an edge the file is.
    let held = if matches!(idle, Some(Idle::NothingToDo | Idle::AlreadyFlat)) { Vec::new() } else { stages.held(&at, &limits) };
    let limit = job.limit_mm;
    // Only the numbers that moved are rewritten: the others keep their text.
    let edits: Vec<Edit> = job
        .free
        .iter()
        .zip(&xs)
        .zip(&x0)
        .filter(|((_, x), x0)| x != x0)
        .map(|((c, &value), _)| Edit { key: c.key(), axis: c.axis, value })
        .collect();
    let text = edit::rewrite(design.source(), &edits)?;
    let free_labels = || job.free.iter().map(|c| c.label()).collect::<Vec<_>>().join(", ");
    // A rewrite that breaks the file (an alias whose anchor it overwrote…) is the rewrite's
    // failure, not the input's: said so, and nothing written.
    let tuned = Design::parse(&text, &design.file).map_err(|_| TuneError::Locate(free_labels(), constructs(design.source())))?;
    // The rewritten file must say exactly the design meant: the free coordinates at their new
    // values and everything else as it was (issue 27: numbers in a quoted name that looked like a
    // point were rewritten instead of the point, and the run reported success).
    let mut meant = design.clone();
    for (c, &x) in job.free.iter().zip(&xs) {
        let now = sensitivity::get(&tuned, c).unwrap_or(Real::NAN);
        let located = (now - x).abs() <= 1e-9 * x.abs().max(1.0);
        meant = match sensitivity::with_coordinate(&meant, c, now) {
            Some(m) if located => m,
            _ => return Err(TuneError::Locate(c.label(), constructs(design.source()))),
        };
    }
    if !meant.same_content(&tuned) {
        return Err(TuneError::Locate(free_labels(), constructs(design.source())));
    }
    let corner = Corner::new(&tuned)?;
    crate::check_design(&tuned, &corner)?;
    // Only the free coordinates moved, each within the limit.
    for c in sensitivity::coordinates(design) {
        let (was, now) = (sensitivity::get(design, &c).unwrap_or(0.0), sensitivity::get(&tuned, &c).unwrap_or(0.0));
        let free = job.free.contains(&c);
        let ok = if free { (now - was).abs() <= limit } else { now == was };
        if !ok {
            return Err(TuneError::Design(design.error_at(&c.key(), format!("tuning moved {} from {was} to {now}", c.label()))));
        }
    }
    let after = evaluate(&tuned, job.minimize).ok_or_else(|| tuned.error_at("hardpoints", "the tuned design does not assemble"))?;
    // Every accepted point passed each kept target as check does, and the file says exactly that
    // point (shortest round-trip numbers); this holds the written file to it all the same.
    if let Some((b, _)) = before.targets.iter().zip(&after.targets).find(|(b, a)| b.pass && !a.pass) {
        return Err(TuneError::Lost(b.target.quantity.to_string()));
    }
    let moves = job.free.iter().cloned().zip(x0).zip(xs).map(|((c, a), b)| (c, a, b)).collect();
    Ok(Tuned { moves, before, after, text, design: tuned, held, idle, effort })
}

/// The end of `tune`'s table: what held the solve back, why nothing moved, and whether every target
/// is met (naming those that fail).
pub fn outcome_text(design: &Design, job: &TuneJob, t: &Tuned) -> String {
    use crate::format::{display, shortest};
    let mut out = String::new();
    if !t.held.is_empty() {
        let what: Vec<String> = t
            .held
            .iter()
            .map(|h| match *h {
                Held::Target { index, value } => {
                    let tg = &design.targets[index];
                    format!("{} at {} (range [{}, {}])", tg.quantity, display(value), display(tg.min), display(tg.max))
                }
                Held::Limit { index, change } => {
                    format!(
                        "{} at its limit ({}{} mm)",
                        job.free[index].label(),
                        if change > 0.0 { "+" } else { "−" },
                        shortest(job.limit_mm)
                    )
                }
                Held::Reach { reach, spare } => match reach {
                    Reach::Bump { rack, needed } => {
                        format!("the reach in bump at rack {} ({} mm, {} needed)", display(rack), display(needed + spare), display(needed))
                    }
                    Reach::Droop { rack, needed } => {
                        format!("the reach in droop at rack {} ({} mm, {} needed)", display(rack), display(needed - spare), display(needed))
                    }
                    Reach::Rack { max, needed } => {
                        let at = if max { needed + spare } else { needed - spare };
                        format!("the rack's reach at travel 0 ({} mm, {} needed)", display(at), display(needed))
                    }
                },
            })
            .collect();
        out.push_str("\nThe solve was held back by (each at the edge of its range, or at its limit):\n");
        for w in what {
            out.push_str(&format!("  {w}\n"));
        }
    }
    match t.idle {
        Some(Idle::NothingToDo) => out.push_str("\nNothing moved: every target is met already and there is no --minimize column.\n"),
        Some(Idle::AlreadyFlat) => out.push_str(&format!(
            "\nNothing moved: every target is met already and {} does not change over travel.\n",
            job.minimize.map_or("", |c| c.name)
        )),
        Some(Idle::NoImprovement) => out.push_str(&format!(
            "\nNothing moved: no move of the free coordinates within ±{} mm improves on the file without a met target leaving its range or the linkage breaking.\n",
            shortest(job.limit_mm)
        )),
        None => {}
    }
    let failing: Vec<&str> = t.after.targets.iter().filter(|r| !r.pass).map(|r| r.target.quantity).collect();
    if failing.is_empty() {
        out.push_str("\nEvery target met.\n");
    } else {
        let kept = if t.before.targets.iter().any(|r| r.pass) { "; every target met before is still met" } else { "" };
        out.push_str(&format!("\n{} target(s) still fail: {}{kept}.\n", failing.len(), failing.join(", ")));
    }
    out
}
