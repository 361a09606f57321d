//! The design's `targets`, checked against the design position, the travel sweep or the rack sweep.

use super::{default_rack, default_travel, Sweep};
use crate::design::{Design, Target, TargetScope};
use crate::kinematics::columns;
use crate::kinematics::{Corner, PoseError};
use crate::math::Real;

/// One target's outcome: the extremes of its quantity over its scope.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetResult {
    pub target: Target,
    /// Smallest and largest value over the scope (equal for `design`).
    pub min: Real,
    pub max: Real,
    pub pass: bool,
}

impl TargetResult {
    /// The value that matters: the one farthest outside the range, or the design value.
    pub fn worst(&self) -> Real {
        let t = &self.target;
        if self.min < t.min || (self.max <= t.max && (t.min - self.min).abs() >= (self.max - t.max).abs()) {
            self.min
        } else {
            self.max
        }
    }
}

/// Every target of the design, in file order.
pub fn evaluate_targets(design: &Design, corner: &Corner) -> Result<Vec<TargetResult>, PoseError> {
    let mut design_sweep = None;
    let mut travel_sweep = None;
    let mut rack_sweep = None;
    let mut out = Vec::new();
    for t in &design.targets {
        let sweep: &Sweep = match t.scope {
            TargetScope::Design => design_sweep.get_or_insert(Sweep::run(corner, &[0.0], &[0.0])?),
            TargetScope::Travel => travel_sweep.get_or_insert(Sweep::run(corner, &default_travel(design), &[0.0])?),
            TargetScope::Rack => rack_sweep.get_or_insert(Sweep::run(corner, &[0.0], &default_rack(design))?),
        };
        let column = columns::by_name(t.quantity).expect("validated target name");
        let values: Vec<Real> = sweep.rows.iter().filter_map(|m| column.value(m)).collect();
        let min = values.iter().copied().fold(Real::INFINITY, Real::min);
        let max = values.iter().copied().fold(Real::NEG_INFINITY, Real::max);
        let pass = !values.is_empty() && min >= t.min && max <= t.max;
        out.push(TargetResult { target: t.clone(), min, max, pass });
    }
    Ok(out)
}
