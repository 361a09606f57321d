//! The roll sweep (docs/roll.md): one row per (rack, roll angle), rows ordered by rack then roll.

use super::{linspace, Table};
pub use crate::columns::{RollCol, ROLL_BAR_COLUMN, ROLL_COLUMNS};
use crate::kinematics::{Corner, RollError, RollPoint};
use crate::math::{deg, Real};
use rayon::prelude::*;

/// The default roll angles: −3° … 3° in 61 steps.
pub fn default_roll() -> Vec<Real> {
    linspace(-DEFAULT_SPAN_DEG, DEFAULT_SPAN_DEG, 61)
}

/// The default roll sweep's end, degrees.
pub const DEFAULT_SPAN_DEG: Real = 3.0;

/// The roll span the report's charts and coefficients use: ±3°, or, for an axle whose linkage
/// cannot roll that far at rack 0, 98 % of what it can (the report still has a Roll section).
pub fn roll_span_deg(corner: &Corner) -> Result<Real, RollError> {
    let (min, max) = corner.roll_at_rack(0.0)?.roll_range_deg()?;
    let reach = (-min).min(max);
    Ok(if reach > DEFAULT_SPAN_DEG { DEFAULT_SPAN_DEG } else { 0.98 * reach })
}

/// The report's roll angles: 61 steps over ±[`roll_span_deg`].
pub fn report_roll(corner: &Corner) -> Result<Vec<Real>, RollError> {
    let span = roll_span_deg(corner)?;
    Ok(linspace(-span, span, 61))
}

/// Rows of [`RollPoint`]s.
#[derive(Debug, Clone)]
pub struct RollSweep {
    pub rows: Vec<RollPoint>,
}

impl RollSweep {
    /// Every (rack, roll) point of `racks × rolls`, rows ordered by rack then roll.
    pub fn run(corner: &Corner, rolls: &[Real], racks: &[Real]) -> Result<RollSweep, RollError> {
        let rows =
            racks.par_iter().flat_map_iter(|&r| rolls.iter().map(move |&phi| corner.roll_point(phi, r))).collect::<Result<Vec<_>, _>>()?;
        Ok(RollSweep { rows })
    }

    /// The values of a column, one per row (`None` in a row where it is undefined).
    pub fn column(&self, col: RollCol) -> Vec<Option<Real>> {
        self.rows.iter().map(|p| p.get(col)).collect()
    }

    /// Whether the axle has an anti-roll bar (the table then has [`ROLL_BAR_COLUMN`]).
    pub fn has_bar(&self) -> bool {
        self.rows.first().is_some_and(|p| p.arb_twist().is_some())
    }

    /// The values of a column, by its name (`None` for a name that is not a roll column).
    pub fn values(&self, name: &str) -> Option<Vec<Option<Real>>> {
        if name == ROLL_BAR_COLUMN.0 {
            return self.has_bar().then(|| self.rows.iter().map(|p| p.arb_twist().map(deg)).collect());
        }
        let col = RollCol::ALL.into_iter().find(|c| c.name() == name)?;
        Some(self.column(col))
    }
}

impl RollPoint {
    /// The value of roll column `col` at this point (`None` where it is undefined).
    pub fn get(&self, col: RollCol) -> Option<Real> {
        match col {
            RollCol::Roll => Some(self.roll_deg),
            RollCol::Rack => Some(self.rack_mm),
            RollCol::TravelLeft => Some(self.travel_left_mm),
            RollCol::TravelRight => Some(self.travel_right_mm),
            RollCol::CamberGroundLeft => Some(self.camber_ground_left_deg),
            RollCol::CamberGroundRight => Some(self.camber_ground_right_deg),
            RollCol::ToeLeft => Some(self.toe_left_deg),
            RollCol::ToeRight => Some(self.toe_right_deg),
            RollCol::RollSteer => Some(self.roll_steer_deg),
            RollCol::RollCenterY => self.roll_center_y_mm(),
            RollCol::RollCenterHeight => self.roll_center_height_mm,
            RollCol::Track => Some(self.track_mm),
            RollCol::RollCamberLeft => Some(self.roll_camber_left_deg_per_deg),
            RollCol::RollCamberRight => Some(self.roll_camber_right_deg_per_deg),
            RollCol::RollSteerRate => Some(self.roll_steer_deg_per_deg),
        }
    }
}

impl Table for RollSweep {
    fn header(&self) -> Vec<&'static str> {
        let mut h = ROLL_COLUMNS.to_vec();
        if self.has_bar() {
            h.push(ROLL_BAR_COLUMN.0);
        }
        h
    }
    fn len(&self) -> usize {
        self.rows.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let p = &self.rows[i];
        out.extend(RollCol::ALL.map(|c| p.get(c)));
        if self.has_bar() {
            out.push(p.arb_twist().map(deg));
        }
    }
}
