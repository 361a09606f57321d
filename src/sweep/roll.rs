//! The roll sweep (SPEC §6): one row per (rack, roll angle), rows ordered by rack then roll.

use super::{linspace, Table};
use crate::kinematics::{Corner, RollError, RollPoint};
use crate::math::Real;
use rayon::prelude::*;

/// The columns of `wishbone roll`, in output order.
pub const ROLL_COLUMNS: [&str; 15] = [
    "roll_deg",
    "rack_mm",
    "travel_left_mm",
    "travel_right_mm",
    "camber_ground_left_deg",
    "camber_ground_right_deg",
    "toe_left_deg",
    "toe_right_deg",
    "roll_steer_deg",
    "roll_center_y_mm",
    "roll_center_height_mm",
    "track_mm",
    "roll_camber_left_deg_per_deg",
    "roll_camber_right_deg_per_deg",
    "roll_steer_deg_per_deg",
];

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

    /// The values of a column, by name (`None` in a row where it is undefined).
    pub fn values(&self, name: &str) -> Option<Vec<Option<Real>>> {
        let j = ROLL_COLUMNS.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|p| row_values(p)[j]).collect())
    }
}

fn row_values(p: &RollPoint) -> [Option<Real>; 15] {
    [
        Some(p.roll_deg),
        Some(p.rack_mm),
        Some(p.travel_left_mm),
        Some(p.travel_right_mm),
        Some(p.camber_ground_left_deg),
        Some(p.camber_ground_right_deg),
        Some(p.toe_left_deg),
        Some(p.toe_right_deg),
        Some(p.roll_steer_deg),
        p.roll_center_y_mm(),
        p.roll_center_height_mm,
        Some(p.track_mm),
        Some(p.roll_camber_left_deg_per_deg),
        Some(p.roll_camber_right_deg_per_deg),
        Some(p.roll_steer_deg_per_deg),
    ]
}

impl Table for RollSweep {
    fn header(&self) -> Vec<&'static str> {
        ROLL_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.rows.len()
    }
    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        out.extend(row_values(&self.rows[i]));
    }
}
