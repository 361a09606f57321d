//! Travel and rack sweeps, the seed's (λ, rack) surface, and the design targets.

mod loads;
mod parquet;
mod roll;
mod sensitivity;
mod surface;
mod table;
mod targets;

pub use self::parquet::{unit_of, write_parquet};
pub use crate::format::csv_field;
pub use crate::format::format_number;
pub use crate::math::linspace;
pub use loads::{LoadsTable, LOADS_COLUMNS};
pub use roll::{default_roll, report_roll, roll_span_deg, RollSweep, DEFAULT_SPAN_DEG, ROLL_COLUMNS};
pub use sensitivity::{SensitivityTable, SENSITIVITY_COLUMNS};
pub use surface::{Surface, SurfacePoint, SURFACE_COLUMNS};
pub use table::{write_csv, write_json, Table};

pub use targets::{evaluate_targets, load_value, loads_for_targets, over_surface, targets_over, TargetResult, WorstAt};

use crate::columns::{self, Col, Column};
use crate::design::{Axle, Design};
use crate::kinematics::packaging::Clearance;
use crate::kinematics::{Corner, Metrics, PartnerWheel, Partners, PoseError, RackSlice};
use crate::math::Real;
use rayon::prelude::*;

pub use crate::design::DEFAULT_POINTS;

/// The λ interval (rad, ascending) the default travel sweep covers at rack 0: from full droop to
/// full bump. The surfaces of the renders and charts span it.
pub fn travel_lambda_span(design: &Design, corner: &Corner) -> Result<(Real, Real), PoseError> {
    let droop = corner.pose_at_travel(-design.travel.droop, 0.0)?.lambda;
    let bump = corner.pose_at_travel(design.travel.bump, 0.0)?.lambda;
    Ok((droop.min(bump), droop.max(bump)))
}

/// Rows of metrics at (rack, travel) poses, ordered by rack then travel.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub columns: Vec<&'static Column>,
    pub rows: Vec<Metrics>,
}

/// The most poses one sweep may have (`--travel` × `--rack`): beyond it a request is a slip (and
/// would run for hours). Sweeps are computed as they are written, so memory does not grow with it.
pub const MAX_SWEEP_POSES: usize = 10_000_000;

/// The most poses one roll sweep may have (`--roll` × `--rack`; its rows are held in memory).
pub const MAX_ROLL_POSES: usize = 1_000_000;

/// The most points one surface may have (`--lambda` × `--rack`; it is held in memory, 72 bytes a point).
pub const MAX_SURFACE_POINTS: usize = 10_000_000;

/// A grid of `a × b` values that is larger than `max`, as a message; `None` when it fits.
pub fn grid_too_large(what: &str, a: usize, b: usize, max: usize) -> Option<String> {
    let n = a.saturating_mul(b);
    (n > max).then(|| format!("{what} would have {a} × {b} = {n} points; at most {max} in one run (split the range)"))
}

/// The columns of a sweep over `racks`: `ackermann_pct` only where the sweep steers (some rack ≠ 0),
/// as docs/columns.md has it.
fn sweep_columns(corner: &Corner, racks: &[Real]) -> Vec<&'static Column> {
    let steers = racks.iter().any(|&r| r != 0.0);
    columns::for_features(corner.axle, corner.features()).into_iter().filter(|c| c.id != Col::Ackermann || steers).collect()
}

/// The most entries (rack × travel) of a sweep's [`PartnerTable`] (16 bytes each): a larger sweep
/// solves each pose's partners where it needs them, which gives the same numbers.
const MAX_PARTNER_ENTRIES: usize = 1 << 21;

/// Ackermann's partner wheels of a whole sweep (front with a vehicle, some rack ≠ 0), solved once:
/// rack 0 and each −rack at every travel of the sweep, in parallel. Where the rack grid is
/// symmetric, the −rack wheels are the sweep's own poses, so every row also takes its own λ from
/// here: the travel is solved once per pose, not three times.
struct PartnerTable {
    /// The racks solved (bits of `rack + 0.0`, so −0 is 0), in the order of `wheels`.
    racks: Vec<u64>,
    /// λ and heading per (rack, travel), rack-major; NaN λ where there is no pose.
    wheels: Vec<(Real, Real)>,
    travels: usize,
}

impl PartnerTable {
    /// The table for `travels × racks`, or `None` where no pose needs partners or it would be
    /// larger than [`MAX_PARTNER_ENTRIES`].
    fn new(corner: &Corner, travels: &[Real], racks: &[Real]) -> Option<PartnerTable> {
        let mut wanted: Vec<u64> = racks.iter().filter(|&&r| corner.needs_partners(r)).flat_map(|&r| [0.0, -r]).map(key).collect();
        wanted.sort_unstable();
        wanted.dedup();
        if wanted.is_empty() || wanted.len().saturating_mul(travels.len()) > MAX_PARTNER_ENTRIES {
            return None;
        }
        let slices: Vec<Option<RackSlice<'_>>> = wanted.par_iter().map(|&r| corner.at_rack(Real::from_bits(r)).ok()).collect();
        let wheels = (0..wanted.len() * travels.len())
            .into_par_iter()
            .map(|i| {
                let wheel = slices[i / travels.len()].as_ref().and_then(|s| s.partner_wheel(travels[i % travels.len()]));
                wheel.map_or((Real::NAN, Real::NAN), |w| (w.lambda, w.heading))
            })
            .collect();
        Some(PartnerTable { racks: wanted, wheels, travels: travels.len() })
    }

    /// The wheel at (rack, travel index), `None` where there is no pose; `Err` where the table
    /// does not hold that rack.
    fn wheel(&self, rack: Real, t: usize) -> Result<Option<PartnerWheel>, ()> {
        let i = self.racks.binary_search(&key(rack)).map_err(|_| ())?;
        let (lambda, heading) = self.wheels[i * self.travels + t];
        Ok((!lambda.is_nan()).then_some(PartnerWheel { lambda, heading }))
    }

    /// The partners of the pose at (rack, travel index), where the pose needs them.
    fn partners(&self, rack: Real, t: usize) -> Option<Partners> {
        Some(Partners { straight: self.wheel(0.0, t).ok()?, opposite: self.wheel(-rack, t).ok()? })
    }
}

/// The bits of a rack value, −0 as 0.
fn key(rack: Real) -> u64 {
    (rack + 0.0).to_bits()
}

/// The metrics of the pose at (`slice`'s rack, `travels[t]`), its own λ and its partners taken from
/// `table` where it holds them: the numbers [`Corner::metrics_at`] gives, to the bit.
fn metrics_in_sweep(
    corner: &Corner,
    slice: &RackSlice<'_>,
    table: Option<&PartnerTable>,
    travels: &[Real],
    t: usize,
) -> Result<Metrics, PoseError> {
    let (rack, travel) = (slice.rack, travels[t]);
    let known = table.and_then(|tab| tab.wheel(rack, t).ok().flatten());
    let pose = match known {
        Some(w) => corner.pose(w.lambda, rack)?,
        None => slice.pose_at_travel(travel)?,
    };
    let partners = corner
        .needs_partners(rack)
        .then(|| table.and_then(|tab| tab.partners(rack, t)).unwrap_or_else(|| corner.partners_at(travel, rack)));
    Ok(corner.metrics_with(&pose, partners.as_ref()).at_travel(travel))
}

/// A sweep solved as it is written: each row is computed when the writer asks for it, so a sweep of
/// millions of poses needs no more memory than a batch of rows. Every pose is checked reachable
/// before the first row is written.
pub struct SweepStream<'a> {
    corner: &'a Corner,
    columns: Vec<&'static Column>,
    slices: Vec<RackSlice<'a>>,
    /// Ackermann's partner wheels and the rows' own λ, where the sweep steers.
    table: Option<PartnerTable>,
    travels: Vec<Real>,
}

impl<'a> SweepStream<'a> {
    /// The poses `travels × racks`, rows ordered by rack then travel, each checked reachable.
    pub fn new(corner: &'a Corner, travels: &[Real], racks: &[Real]) -> Result<SweepStream<'a>, PoseError> {
        let slices = racks.par_iter().map(|&r| corner.at_rack(r)).collect::<Result<Vec<_>, _>>()?;
        let lo = travels.iter().copied().fold(Real::INFINITY, Real::min);
        let hi = travels.iter().copied().fold(Real::NEG_INFINITY, Real::max);
        // The reachable travel is an interval at each rack: its extremes decide for all.
        if !travels.is_empty() {
            slices.par_iter().try_for_each(|s| s.pose_at_travel(lo).and(s.pose_at_travel(hi)).map(|_| ()))?;
        }
        Ok(SweepStream {
            corner,
            columns: sweep_columns(corner, racks),
            slices,
            table: PartnerTable::new(corner, travels, racks),
            travels: travels.to_vec(),
        })
    }
}

impl Table for SweepStream<'_> {
    fn header(&self) -> Vec<&'static str> {
        header(&self.columns)
    }
    fn len(&self) -> usize {
        self.slices.len() * self.travels.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let (rack, t) = (i / self.travels.len(), i % self.travels.len());
        // Checked reachable in `new`; a pose that still fails writes empty cells, never a guess.
        match metrics_in_sweep(self.corner, &self.slices[rack], self.table.as_ref(), &self.travels, t) {
            Ok(m) => out.extend(self.columns.iter().map(|c| c.value(&m))),
            Err(_) => out.extend(self.columns.iter().map(|_| None)),
        }
    }
    fn text_columns(&self) -> usize {
        text_columns(&self.columns).len()
    }
    fn is_text(&self, j: usize) -> bool {
        is_text(&self.columns, j)
    }
    /// The pose's clearances alone (the Parquet writer asks a column at a time).
    fn text(&self, i: usize, j: usize) -> &str {
        let (rack, t) = (i / self.travels.len(), i % self.travels.len());
        let clearance = self.slices[rack].pose_at_travel(self.travels[t]).ok().and_then(|p| Some(self.corner.packaging?.clearance(&p)));
        text_of(text_columns(&self.columns)[j], clearance.as_ref())
    }
    fn row_and_text<'s>(&'s self, i: usize, out: &mut Vec<Option<Real>>, texts: &mut Vec<&'s str>) {
        let (rack, t) = (i / self.travels.len(), i % self.travels.len());
        let m = metrics_in_sweep(self.corner, &self.slices[rack], self.table.as_ref(), &self.travels, t).ok();
        match &m {
            Some(m) => out.extend(self.columns.iter().map(|c| c.value(m))),
            None => out.extend(self.columns.iter().map(|_| None)),
        }
        let clearance = m.and_then(|m| m.clearance);
        texts.extend(text_columns(&self.columns).into_iter().map(|k| text_of(k, clearance.as_ref())));
    }
}

/// A sweep's header: its columns' names, each text column (docs/columns.md) right after the
/// number it names the part(s) of.
fn header(columns: &[&'static Column]) -> Vec<&'static str> {
    let mut h = Vec::with_capacity(columns.len() + 2);
    for c in columns {
        h.push(c.name);
        h.extend(columns::SWEEP_TEXT_COLUMNS.iter().filter(|t| t.2 == c.id).map(|t| t.0));
    }
    h
}

/// The sweep's text columns, by their index in [`columns::SWEEP_TEXT_COLUMNS`], in header order.
fn text_columns(columns: &[&'static Column]) -> Vec<usize> {
    columns.iter().flat_map(|c| (0..columns::SWEEP_TEXT_COLUMNS.len()).filter(move |&k| columns::SWEEP_TEXT_COLUMNS[k].2 == c.id)).collect()
}

/// Whether header column `j` is a text column.
fn is_text(columns: &[&'static Column], j: usize) -> bool {
    let names = columns::SWEEP_TEXT_COLUMNS.map(|t| t.0);
    header(columns).get(j).is_some_and(|n| names.contains(n))
}

/// Text column `k`'s cell ([`columns::SWEEP_TEXT_COLUMNS`]) from a pose's clearances: empty without.
fn text_of(k: usize, clearance: Option<&Clearance>) -> &'static str {
    match (k, clearance) {
        (0, Some(c)) => c.wheel_part,
        (1, Some(c)) => c.link_pair_str(),
        _ => "",
    }
}

impl Sweep {
    /// Every pose of `travels × racks`, rows ordered by rack then travel. `ackermann_pct` is
    /// included only where the sweep steers (some rack ≠ 0), as docs/columns.md has it.
    pub fn run(corner: &Corner, travels: &[Real], racks: &[Real]) -> Result<Sweep, PoseError> {
        let columns = sweep_columns(corner, racks);
        let slices = racks.par_iter().map(|&r| corner.at_rack(r)).collect::<Result<Vec<_>, _>>()?;
        let table = PartnerTable::new(corner, travels, racks);
        let table = table.as_ref();
        let rows = slices
            .par_iter()
            .flat_map_iter(|slice| (0..travels.len()).map(move |t| metrics_in_sweep(corner, slice, table, travels, t)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Sweep { columns, rows })
    }

    /// The design's default travel sweep at rack 0.
    pub fn travel(corner: &Corner, design: &Design) -> Result<Sweep, PoseError> {
        Sweep::run(corner, &design.default_travel(), &[0.0])
    }

    /// The design's default rack sweep at travel 0 (front only).
    pub fn rack(corner: &Corner, design: &Design) -> Option<Result<Sweep, PoseError>> {
        (design.axle == Axle::Front).then(|| Sweep::run(corner, &[0.0], &design.default_rack()))
    }

    /// The values of column `col`, one per row (`None` where it does not apply).
    pub fn values(&self, col: Col) -> Option<Vec<Real>> {
        self.rows.iter().map(|m| m.get(col)).collect()
    }
}

impl Table for Sweep {
    fn header(&self) -> Vec<&'static str> {
        header(&self.columns)
    }
    fn len(&self) -> usize {
        self.rows.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        out.extend(self.columns.iter().map(|c| c.value(&self.rows[i])));
    }
    fn text_columns(&self) -> usize {
        text_columns(&self.columns).len()
    }
    fn is_text(&self, j: usize) -> bool {
        is_text(&self.columns, j)
    }
    fn text(&self, i: usize, j: usize) -> &str {
        text_of(text_columns(&self.columns)[j], self.rows[i].clearance.as_ref())
    }
}
