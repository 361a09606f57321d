//! `wishbone tune` (SPEC §7): move the named coordinates, each within ±limit of the file's value,
//! so that every target of the design is met and, optionally, one column is as flat as possible
//! over the design's travel sweep; then write the file back with only those numbers changed.
//!
//! The solve is a bounded least squares by Levenberg–Marquardt (the `levenberg-marquardt` crate, a
//! port of MINPACK's `lmder` on nalgebra, which this crate already uses: a trust-region LM with
//! scaling, the reference method for small dense problems like this one — a handful of
//! coordinates, a few hundred residuals). Bounds by a change of variables, x = x₀ + limit·tanh(u):
//! every x the solver can try is strictly inside the box, so the limit holds by construction.
//! Residuals:
//! - each target, at each pose of its scope: the distance outside `[min, max]` divided by the
//!   target's width (1 where min = max), times [`TARGET_WEIGHT`], so targets come first;
//! - with `--minimize COLUMN`: COLUMN(travel) − COLUMN(0) at each pose of the default travel sweep,
//!   divided by the column's range over that sweep in the original design (flatness relative to
//!   where it started).
//!
//! The Jacobian is by central differences in u (each residual re-solves a moved design, which
//! takes microseconds). A trial step where the linkage does not assemble gets a large residual,
//! so the trust region shrinks away from it.

use crate::columns::{self, Column};
use crate::design::edit::{self, Edit};
use crate::design::{Design, DesignError, Measure, TargetScope};
use crate::kinematics::sensitivity::{self, Coordinate};
use crate::kinematics::Corner;
use crate::math::Real;
use crate::sweep::{self, default_rack, default_travel, targets_over, Sweep, TargetResult};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// Weight of a target's violation (per target width) against flatness (per original range).
pub const TARGET_WEIGHT: Real = 100.0;
/// The residual of a pose that cannot be solved.
const BROKEN: Real = 1e6;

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
                TuneError::Column(name.into(), "no such column; it names a column of `wishbone sweep` (SPEC §3), e.g. toe_deg".into())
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

/// The travel and rack sweeps a design's targets and the minimized column need; `None` when the
/// design does not assemble or cannot reach its sweeps.
pub fn evaluate(design: &Design, minimize: Option<&Column>) -> Option<Evaluation> {
    let corner = Corner::new(design).ok()?;
    crate::check_design(design, &corner).ok()?;
    let needs = |s: TargetScope| design.targets.iter().any(|t| t.scope == s);
    let at_design = corner.metrics_at(0.0, 0.0).ok()?;
    let travel = if needs(TargetScope::Travel) || minimize.is_some() {
        Sweep::run(&corner, &default_travel(design), &[0.0]).ok()?.rows
    } else {
        Vec::new()
    };
    let rack = if needs(TargetScope::Rack) { Sweep::run(&corner, &[0.0], &default_rack(design)).ok()?.rows } else { Vec::new() };
    let loads = sweep::loads_for_targets(design, &corner);
    let targets = targets_over(design, &at_design, &travel, &rack, &loads);
    let column = match minimize {
        Some(c) => travel.iter().map(|m| c.value(m)).collect::<Option<Vec<Real>>>()?,
        None => Vec::new(),
    };
    Some(Evaluation { targets, column })
}

/// The residual vector of a design (see the module docs); `None` when it does not assemble.
fn residuals(design: &Design, job: &TuneJob, flat_scale: Real) -> Option<Vec<Real>> {
    let corner = Corner::new(design).ok()?;
    crate::check_design(design, &corner).ok()?;
    let at_design = corner.metrics_at(0.0, 0.0).ok()?;
    let needs_travel = job.minimize.is_some() || design.targets.iter().any(|t| t.scope == TargetScope::Travel);
    let travel = if needs_travel { Sweep::run(&corner, &default_travel(design), &[0.0]).ok()?.rows } else { Vec::new() };
    let needs_rack = design.targets.iter().any(|t| t.scope == TargetScope::Rack);
    let rack = if needs_rack { Sweep::run(&corner, &[0.0], &default_rack(design)).ok()?.rows } else { Vec::new() };
    let loads = sweep::loads_for_targets(design, &corner);
    let mut r = Vec::new();
    for t in &design.targets {
        let rows = match t.scope {
            TargetScope::Design => std::slice::from_ref(&at_design),
            TargetScope::Travel => &travel[..],
            TargetScope::Rack => &rack[..],
            TargetScope::Loads => &[],
        };
        let width = if t.max > t.min { t.max - t.min } else { 1.0 };
        let values: Vec<Real> = match t.measure {
            Measure::Column(column) => rows.iter().map(|m| column.value(m)).collect::<Option<_>>()?,
            Measure::Load(m) => vec![sweep::load_value(m, &loads)?],
        };
        for v in values {
            let outside = (v - t.max).max(0.0) + (t.min - v).max(0.0);
            r.push(TARGET_WEIGHT * outside / width);
        }
    }
    if let Some(c) = job.minimize {
        let zero = c.value(&at_design)?;
        for m in &travel {
            r.push((c.value(m)? - zero) / flat_scale);
        }
    }
    Some(r)
}

struct Problem<'a> {
    design: &'a Design,
    job: &'a TuneJob,
    x0: Vec<Real>,
    u: DVector<Real>,
    flat_scale: Real,
    len: usize,
}

impl Problem<'_> {
    fn coordinates(&self, u: &DVector<Real>) -> Vec<Real> {
        self.x0.iter().zip(u.iter()).map(|(x0, u)| x0 + self.job.limit_mm * u.tanh()).collect()
    }

    fn design_at(&self, u: &DVector<Real>) -> Design {
        let mut d = self.design.clone();
        for (c, x) in self.job.free.iter().zip(self.coordinates(u)) {
            if let Some(p) = sensitivity::point_mut(&mut d, &c.point) {
                p[c.axis] = x;
            }
        }
        d
    }

    fn residuals_at(&self, u: &DVector<Real>) -> DVector<Real> {
        match residuals(&self.design_at(u), self.job, self.flat_scale) {
            Some(r) if r.len() == self.len && r.iter().all(|v| v.is_finite()) => DVector::from_vec(r),
            _ => DVector::from_element(self.len, BROKEN),
        }
    }
}

impl LeastSquaresProblem<Real, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<Real, Dyn>;
    type JacobianStorage = Owned<Real, Dyn, Dyn>;
    type ParameterStorage = Owned<Real, Dyn>;

    fn set_params(&mut self, u: &DVector<Real>) {
        self.u.copy_from(u);
    }

    fn params(&self) -> DVector<Real> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<Real>> {
        Some(self.residuals_at(&self.u))
    }

    fn jacobian(&self) -> Option<DMatrix<Real>> {
        // u is dimensionless (x moves by limit·du at u = 0): a step of 1e-5 is 1e-4 mm at a 10 mm
        // limit, far above the residuals' rounding and well inside their smooth pieces.
        let h = 1e-5;
        let n = self.u.len();
        let mut j = DMatrix::zeros(self.len, n);
        for k in 0..n {
            let (mut up, mut dn) = (self.u.clone(), self.u.clone());
            up[k] += h;
            dn[k] -= h;
            let col = (self.residuals_at(&up) - self.residuals_at(&dn)) / (2.0 * h);
            j.set_column(k, &col);
        }
        Some(j)
    }
}

/// A tune's outcome.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// Each free coordinate: (coordinate, value before, value after).
    pub moves: Vec<(Coordinate, Real, Real)>,
    pub before: Evaluation,
    pub after: Evaluation,
    /// The tuned file's text: the input with only the moved numbers rewritten.
    pub text: String,
    /// The tuned design, loaded back from `text`.
    pub design: Design,
}

/// Solves the job and rewrites the file. The written text is loaded back and checked: it
/// assembles, reaches its sweeps, and differs from the input only in the free coordinates, each
/// within the limit.
pub fn tune(design: &Design, job: &TuneJob) -> Result<Tuned, TuneError> {
    let before = evaluate(design, job.minimize).ok_or_else(|| design.error_at("hardpoints", "the design does not assemble"))?;
    let x0: Vec<Real> = job.free.iter().map(|c| sensitivity::get(design, c).unwrap_or(0.0)).collect();
    let flat_scale = before.column_range().filter(|r| *r > 1e-12).unwrap_or(1.0);
    let len = residuals(design, job, flat_scale).map_or(0, |r| r.len());
    let n = job.free.len();
    let mut best_u = DVector::zeros(n);
    if len > 0 {
        let problem = Problem { design, job, x0: x0.clone(), u: DVector::zeros(n), flat_scale, len };
        let start = problem.residuals_at(&best_u).norm_squared();
        let (solved, _report) = LevenbergMarquardt::new().with_patience(200).minimize(problem);
        let u = solved.u.clone();
        let end = solved.residuals_at(&u);
        // Keep the solve only where it assembles and is no worse than where it started.
        if end.iter().all(|v| *v < BROKEN) && end.norm_squared() <= start {
            best_u = u;
        }
    }
    let limit = job.limit_mm;
    let xs: Vec<Real> = x0.iter().zip(best_u.iter()).map(|(x0, u)| x0 + limit * u.tanh()).collect();
    let edits: Vec<Edit> = job.free.iter().zip(&xs).map(|(c, &value)| Edit { key: c.key(), axis: c.axis, value }).collect();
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
    let moves = job.free.iter().cloned().zip(x0).zip(xs).map(|((c, a), b)| (c, a, b)).collect();
    Ok(Tuned { moves, before, after, text, design: tuned })
}
