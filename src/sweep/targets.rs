//! The design's `targets`, checked against the design position, the travel sweep or the rack sweep.

use super::Sweep;
use crate::design::{Design, LoadMeasure, Measure, Target, TargetScope};
use crate::kinematics::statics::{self, CaseLoads};
use crate::kinematics::{Corner, Metrics, PoseError};
use crate::math::Real;

/// One target's outcome: the extremes of its quantity over its scope.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetResult {
    pub target: Target,
    /// Smallest and largest value over the scope (equal for `design`).
    pub min: Real,
    pub max: Real,
    pub pass: bool,
    /// Over the travel sweep: the travel nearest design at which the quantity is outside its range
    /// (for `damper_length_mm`, where the damper runs out of stroke).
    pub first_out_at_travel: Option<Real>,
    /// Where [`TargetResult::worst`] was found: the pose of the scope's sweep (the design pose for
    /// `design`) or the load case; `None` where the quantity has no value.
    pub worst_at: Option<WorstAt>,
}

/// Where a target's worst value lies.
#[derive(Debug, Clone, PartialEq)]
pub enum WorstAt {
    /// A pose: wheel travel and rack, mm.
    Pose { travel: Real, rack: Real },
    /// A load case, by its name in the file.
    Case(String),
}

impl TargetResult {
    /// The value that matters: the extreme nearest its limit, or the one farthest beyond it.
    pub fn worst(&self) -> Real {
        // The extreme with the smaller margin to its limit (a negative margin: outside the range).
        let t = &self.target;
        if self.min - t.min <= t.max - self.max {
            self.min
        } else {
            self.max
        }
    }
}

/// Every target of the design, in file order, sweeping only the scopes its targets use.
pub fn evaluate_targets(design: &Design, corner: &Corner) -> Result<Vec<TargetResult>, PoseError> {
    let needs = |scope: TargetScope| design.targets.iter().any(|t| t.scope == scope);
    let at_design = corner.metrics_at(0.0, 0.0)?;
    let travel = if needs(TargetScope::Travel) { Sweep::run(corner, &design.default_travel(), &[0.0])?.rows } else { Vec::new() };
    let rack = if needs(TargetScope::Rack) { Sweep::run(corner, &[0.0], &design.default_rack())?.rows } else { Vec::new() };
    let loads = loads_for_targets(design, corner);
    let mut results = targets_over(design, &at_design, &travel, &rack, &loads);
    over_surface(design, corner, &mut results)?;
    Ok(results)
}

/// The `over: surface` targets of `results` (which [`targets_over`] leaves without values), over
/// every pose of travel × rack (docs/packaging.md): a clearance by its worst over the domain
/// ([`crate::kinematics::packaging::worst_over`], to 0.01 mm), its largest and any other column on the grid
/// of the design's default travel × default rack.
pub fn over_surface(design: &Design, corner: &Corner, results: &mut [TargetResult]) -> Result<(), PoseError> {
    use crate::columns::Col;
    use crate::kinematics::packaging::{worst_over, Domain};
    if !results.iter().any(|r| r.target.scope == TargetScope::Surface) {
        return Ok(());
    }
    let clearance = |c: Col| matches!(c, Col::WheelClearance | Col::LinkClearance);
    let surface = |r: &&mut TargetResult| r.target.scope == TargetScope::Surface;
    // The default travel × rack grid, where a column other than a clearance needs it (a clearance's
    // largest value comes from the search's own coarse grid).
    let needs_grid = results.iter().any(|r| r.target.scope == TargetScope::Surface && !r.target.measure.col().is_some_and(clearance));
    let grid = if needs_grid { Sweep::run(corner, &design.default_travel(), &design.default_rack())?.rows } else { Vec::new() };
    let worst = match corner.packaging {
        Some(s) if results.iter().any(|r| r.target.scope == TargetScope::Surface && r.target.measure.col().is_some_and(clearance)) => {
            Some(worst_over(corner, &s, &Domain::of(design))?)
        }
        _ => None,
    };
    for r in results.iter_mut().filter(surface) {
        let Some(col) = r.target.measure.col() else { continue };
        let mut values: Vec<(Real, Real, Real)> = grid.iter().filter_map(|m| col.value(m).map(|v| (v, m.travel_mm, m.rack_mm))).collect();
        if let Some(w) = worst.as_ref().and_then(|w| match col {
            Col::WheelClearance => Some(&w.wheel),
            Col::LinkClearance => Some(&w.link),
            _ => None,
        }) {
            // The search's worst is the smallest value of the domain (to its tolerance); the largest
            // is its coarse grid's.
            values = vec![(w.value_mm, w.travel, w.rack), (w.largest_mm, Real::NAN, Real::NAN)];
        }
        if values.is_empty() {
            continue;
        }
        let t = &r.target;
        r.min = values.iter().map(|v| v.0).fold(Real::INFINITY, Real::min);
        r.max = values.iter().map(|v| v.0).fold(Real::NEG_INFINITY, Real::max);
        r.pass = r.min >= t.min && r.max <= t.max;
        let worst = r.worst();
        r.worst_at = values.iter().find(|v| v.0 == worst && v.1.is_finite()).map(|v| WorstAt::Pose { travel: v.1, rack: v.2 });
    }
    Ok(())
}

/// Every load case solved, when a target bounds them (empty otherwise, or where a case has no
/// answer: its targets then fail with no value, never a made-up one).
pub fn loads_for_targets(design: &Design, corner: &Corner) -> Vec<CaseLoads> {
    if design.targets.iter().any(|t| t.scope == TargetScope::Loads) {
        statics::solve_all(design, corner).unwrap_or_default()
    } else {
        Vec::new()
    }
}

/// A load quantity's value over every case (the largest of the cases), `None` without cases.
pub fn load_value(m: LoadMeasure, loads: &[CaseLoads]) -> Option<Real> {
    loads.iter().map(|c| case_value(m, c)).reduce(Real::max)
}

/// A load quantity's value in one case.
fn case_value(m: LoadMeasure, c: &CaseLoads) -> Real {
    match m {
        LoadMeasure::MaxMemberForce => c.max_member_force(),
        LoadMeasure::MaxPickupForce => c.max_pickup_force(),
    }
}

/// Every target of the design, in file order, over poses already solved: the design position, the
/// default travel sweep's rows and the default rack sweep's rows (empty for a rear corner), and
/// the load cases (for the load targets).
pub fn targets_over(design: &Design, at_design: &Metrics, travel: &[Metrics], rack: &[Metrics], loads: &[CaseLoads]) -> Vec<TargetResult> {
    design
        .targets
        .iter()
        .map(|t| {
            let rows = match t.scope {
                TargetScope::Design => std::slice::from_ref(at_design),
                TargetScope::Travel => travel,
                TargetScope::Rack => rack,
                TargetScope::Loads | TargetScope::Surface => &[],
            };
            let values: Vec<Real> = match t.measure {
                Measure::Column(column) => rows.iter().filter_map(|m| column.value(m)).collect(),
                Measure::Load(m) => load_value(m, loads).into_iter().collect(),
            };
            let min = values.iter().copied().fold(Real::INFINITY, Real::min);
            let max = values.iter().copied().fold(Real::NEG_INFINITY, Real::max);
            let pass = !values.is_empty() && min >= t.min && max <= t.max;
            let first_out_at_travel = match t.scope {
                TargetScope::Travel => rows
                    .iter()
                    .filter(|m| t.measure.col().and_then(|c| c.value(m)).is_some_and(|v| v < t.min || v > t.max))
                    .map(|m| m.travel_mm)
                    .min_by(|a, b| a.abs().total_cmp(&b.abs())),
                _ => None,
            };
            let mut r = TargetResult { target: t.clone(), min, max, pass, first_out_at_travel, worst_at: None };
            if !values.is_empty() {
                // The first pose (or case) that holds the worst value: the extremes are those very values.
                let worst = r.worst();
                r.worst_at = match t.measure {
                    Measure::Column(column) => {
                        rows.iter().find(|m| column.value(m) == Some(worst)).map(|m| WorstAt::Pose { travel: m.travel_mm, rack: m.rack_mm })
                    }
                    Measure::Load(m) => loads.iter().find(|c| case_value(m, c) == worst).map(|c| WorstAt::Case(c.case.clone())),
                };
            }
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::Col;

    fn result(min: Real, max: Real, range: (Real, Real)) -> TargetResult {
        let target = Target {
            quantity: Col::Toe.name(),
            measure: Measure::Column(Col::Toe),
            scope: TargetScope::Travel,
            min: range.0,
            max: range.1,
        };
        TargetResult { pass: min >= range.0 && max <= range.1, target, min, max, first_out_at_travel: None, worst_at: None }
    }

    #[test]
    fn worst_is_the_value_nearest_its_limit() {
        // Toe over travel in [-0.1, 0.1]: −0.024 … 0 — the −0.024 is 0.076 from its limit, 0 is 0.1 away.
        assert_eq!(result(-0.024, 0.0, (-0.1, 0.1)).worst(), -0.024);
        assert_eq!(result(0.0, 0.09, (-0.1, 0.1)).worst(), 0.09);
        // Outside: the one beyond its limit, the farther beyond when both are.
        assert_eq!(result(-0.2, 0.05, (-0.1, 0.1)).worst(), -0.2);
        assert_eq!(result(-0.15, 0.3, (-0.1, 0.1)).worst(), 0.3);
        // At design (min = max): that value.
        assert_eq!(result(12.0, 12.0, (0.0, 40.0)).worst(), 12.0);
    }
}
