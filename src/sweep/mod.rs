//! Travel and rack sweeps, the seed's (λ, rack) surface, and the design targets.

mod surface;
mod table;
mod targets;

pub use surface::{Surface, SurfacePoint, SURFACE_COLUMNS};
pub use table::{format_number, write_csv, write_json, Table};
pub use targets::{evaluate_targets, targets_over, TargetResult};

use crate::design::{Axle, Design};
use crate::kinematics::columns::{self, Column};
use crate::kinematics::{Corner, Metrics, PoseError};
use crate::math::Real;
use rayon::prelude::*;

/// Points in a default sweep (travel from −droop to +bump, or the rack's range).
pub const DEFAULT_POINTS: usize = 61;

/// `n` evenly spaced values from `min` to `max`, both included (the `MIN:MAX:N` of SPEC §4).
pub fn linspace(min: Real, max: Real, n: usize) -> Vec<Real> {
    match n {
        0 => Vec::new(),
        1 => vec![min],
        _ => (0..n).map(|i| if i == n - 1 { max } else { min + (max - min) * (i as Real) / ((n - 1) as Real) }).collect(),
    }
}

/// The default travel values of a design: −droop … +bump.
pub fn default_travel(design: &Design) -> Vec<Real> {
    linspace(-design.travel.droop, design.travel.bump, DEFAULT_POINTS)
}

/// The default rack values of a design: its rack range (just 0 for a rear corner).
pub fn default_rack(design: &Design) -> Vec<Real> {
    match design.rack {
        Some(r) => linspace(r.min, r.max, DEFAULT_POINTS),
        None => vec![0.0],
    }
}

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

impl Sweep {
    /// Every pose of `travels × racks`, rows ordered by rack then travel. `ackermann_pct` is
    /// included only where the sweep steers (some rack ≠ 0), as SPEC §3 has it.
    pub fn run(corner: &Corner, travels: &[Real], racks: &[Real]) -> Result<Sweep, PoseError> {
        let steers = racks.iter().any(|&r| r != 0.0);
        let columns =
            columns::for_features(corner.axle, corner.features()).into_iter().filter(|c| c.name != "ackermann_pct" || steers).collect();
        let slices = racks.par_iter().map(|&r| corner.at_rack(r)).collect::<Result<Vec<_>, _>>()?;
        let rows = slices
            .par_iter()
            .flat_map_iter(|slice| travels.iter().map(move |&t| slice.pose_at_travel(t).map(|p| corner.metrics(&p))))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Sweep { columns, rows })
    }

    /// The design's default travel sweep at rack 0.
    pub fn travel(corner: &Corner, design: &Design) -> Result<Sweep, PoseError> {
        Sweep::run(corner, &default_travel(design), &[0.0])
    }

    /// The design's default rack sweep at travel 0 (front only).
    pub fn rack(corner: &Corner, design: &Design) -> Option<Result<Sweep, PoseError>> {
        (design.axle == Axle::Front).then(|| Sweep::run(corner, &[0.0], &default_rack(design)))
    }

    /// The values of column `name`, one per row (`None` where it does not apply).
    pub fn values(&self, name: &str) -> Option<Vec<Real>> {
        let c = columns::by_name(name)?;
        self.rows.iter().map(|m| c.value(m)).collect()
    }
}

impl Table for Sweep {
    fn header(&self) -> Vec<&'static str> {
        self.columns.iter().map(|c| c.name).collect()
    }
    fn len(&self) -> usize {
        self.rows.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        out.extend(self.columns.iter().map(|c| c.value(&self.rows[i])));
    }
}
