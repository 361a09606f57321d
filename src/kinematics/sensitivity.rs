//! Which hardpoint to move (docs/sensitivity.md): the derivative of each design-position quantity with respect
//! to each coordinate of each point of the design file, everything else held.
//!
//! Method: Richardson-extrapolated central differences of re-solved designs. For a coordinate x the
//! design is rebuilt with x ± h (a [`Corner`] re-solves in microseconds) and the quantity taken at
//! the new design position; D(h) = (q(x+h) − q(x−h)) / 2h has an error series in h², h⁴, … (q is
//! smooth in x wherever the linkage assembles), so the Richardson table on h, h/2, h/4 cancels the
//! h² and h⁴ terms and leaves O(h⁶). With h = 1 mm on links of 100 mm and more that truncation is
//! about 1e-12 relative; the rounding noise of the quantities (≈1e-12 relative: the travel
//! derivatives inside them are 4th-order stencils in λ) grows by 1/h to ≈1e-11. The table's last
//! two diagonal entries differ by an estimate of the error, [`Sensitivity::error_estimate`].

use super::Corner;
use crate::columns::{Col, Column};
use crate::design::{Design, Drive};
use crate::math::{Point3, Real};

/// The design-position quantities of docs/sensitivity.md, in output order (those that apply to a design).
pub const QUANTITIES: &[Col] = &[
    Col::CamberGain,
    Col::BumpSteer,
    Col::RollCenterZ,
    Col::Caster,
    Col::Kpi,
    Col::ScrubRadius,
    Col::Trail,
    Col::KingpinOffsetWc,
    Col::AntiDive,
    Col::AntiSquat,
    Col::Ackermann,
    Col::SteerRatio,
    Col::MotionRatio,
    Col::ArbLeverRate,
];

/// The anti-roll bar's points (docs/actuation.md), as `sensitivity` names them after
/// `actuation.anti_roll_bar.`: they move the lever's rate (`arb_lever_rate_deg_per_mm`) and nothing
/// else. (`arb_lever_deg` is 0 at design by definition, so it has no sensitivity to report.)
pub const BAR_POINTS: [&str; 4] = ["link_outer", "lever_axis[0]", "lever_axis[1]", "lever_end"];

/// The first step of the Richardson table, mm.
pub const STEP_MM: Real = 1.0;
/// The first step for `ackermann_pct`, mm: that quantity is itself a second difference along the
/// rack of poses solved to their travel, so it carries rounding near 1e-8 relative; a longer step
/// divides it less (the O(h⁶) truncation at 4 mm is still ≈1e-9 relative).
pub const ACKERMANN_STEP_MM: Real = 4.0;

/// The first step of the table for a quantity.
pub fn step_mm(quantity: &Column) -> Real {
    if quantity.id == Col::Ackermann {
        ACKERMANN_STEP_MM
    } else {
        STEP_MM
    }
}
/// Levels of the table: steps h, h/2, h/4.
pub const LEVELS: usize = 3;

/// One coordinate of one point of the design file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coordinate {
    /// The point as `sensitivity` names it: a hardpoint's name (`tie_rod_inner`), `wheel.center`,
    /// or an actuation point as `actuation.rod_outer`, `actuation.rocker_axis[0]`.
    pub point: String,
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
}

impl Coordinate {
    /// `x`, `y` or `z`.
    pub fn axis_name(&self) -> &'static str {
        ["x", "y", "z"][self.axis]
    }

    /// The dotted key of the point in the design file (`hardpoints.tie_rod_inner`, `wheel.center`,
    /// `actuation.rocker_axis[1]`) — what `design::locate` and the editor take.
    pub fn key(&self) -> String {
        if self.point.contains('.') {
            self.point.clone()
        } else {
            format!("hardpoints.{}", self.point)
        }
    }

    /// `POINT.AXIS`, as `tune --free` takes it.
    pub fn label(&self) -> String {
        format!("{}.{}", self.point, self.axis_name())
    }
}

/// Every point of the design file that `sensitivity` moves, in file order: the hardpoints, the wheel
/// centre, then the actuation points when there are any, the anti-roll bar's last.
pub fn points(design: &Design) -> Vec<String> {
    let mut v: Vec<String> = design.hardpoints.named().iter().map(|(n, _)| n.to_string()).collect();
    v.push("wheel.center".into());
    if let Some(a) = &design.actuation {
        v.extend(a.named_points().iter().map(|(n, _)| format!("actuation.{n}")));
        if a.anti_roll_bar.is_some() {
            v.extend(BAR_POINTS.iter().map(|n| format!("actuation.anti_roll_bar.{n}")));
        }
    }
    v
}

/// Every coordinate, in file order of the points, then x, y, z.
pub fn coordinates(design: &Design) -> Vec<Coordinate> {
    points(design).into_iter().flat_map(|point| (0..3).map(move |axis| Coordinate { point: point.clone(), axis })).collect()
}

/// The point called `name` (as in [`points`]) of a design, to read or move.
pub fn point_mut<'a>(design: &'a mut Design, name: &str) -> Option<&'a mut Point3> {
    let h = &mut design.hardpoints;
    Some(match name {
        "upper_front" => &mut h.upper_front,
        "upper_rear" => &mut h.upper_rear,
        "upper_ball" => &mut h.upper_ball,
        "lower_front" => &mut h.lower_front,
        "lower_rear" => &mut h.lower_rear,
        "lower_ball" => &mut h.lower_ball,
        "tie_rod_inner" => &mut h.tie_rod_inner,
        "tie_rod_outer" => &mut h.tie_rod_outer,
        "wheel.center" => &mut design.wheel.center,
        other => {
            let a = design.actuation.as_mut()?;
            let rest = other.strip_prefix("actuation.")?;
            if let Some(bar_point) = rest.strip_prefix("anti_roll_bar.") {
                let b = a.anti_roll_bar.as_mut()?;
                return Some(match bar_point {
                    "link_outer" => &mut b.link_outer,
                    "lever_axis[0]" => &mut b.lever_axis[0],
                    "lever_axis[1]" => &mut b.lever_axis[1],
                    "lever_end" => &mut b.lever_end,
                    _ => return None,
                });
            }
            match (rest, &mut a.drive) {
                ("damper_chassis", _) => &mut a.damper_chassis,
                ("damper_outer", Drive::Direct { damper_outer }) => damper_outer,
                ("rod_outer", Drive::Rocker(r)) => &mut r.rod_outer,
                ("rocker_axis[0]", Drive::Rocker(r)) => &mut r.axis[0],
                ("rocker_axis[1]", Drive::Rocker(r)) => &mut r.axis[1],
                ("rocker_rod", Drive::Rocker(r)) => &mut r.rocker_rod,
                ("rocker_damper", Drive::Rocker(r)) => &mut r.rocker_damper,
                _ => return None,
            }
        }
    })
}

/// The value of a coordinate in a design.
pub fn get(design: &Design, c: &Coordinate) -> Option<Real> {
    let mut d = design.clone();
    point_mut(&mut d, &c.point).map(|p| p[c.axis])
}

/// The design with one coordinate set to `value`.
pub fn with_coordinate(design: &Design, c: &Coordinate, value: Real) -> Option<Design> {
    let mut d = design.clone();
    point_mut(&mut d, &c.point)?[c.axis] = value;
    Some(d)
}

/// The quantities of [`QUANTITIES`] that apply to a design, as columns.
pub fn quantities(design: &Design) -> Vec<&'static Column> {
    QUANTITIES.iter().map(|q| q.column()).filter(|c| c.applies_to(design.axle, design.features())).collect()
}

/// The quantities at the design position of a design (moved or not); `None` when it does not
/// assemble, or (with `check_ranges`) does not reach its own travel and rack sweeps. Entries are
/// `None` where a quantity is undefined there.
fn design_values(design: &Design, quantities: &[&Column], check_ranges: bool) -> Option<Vec<Option<Real>>> {
    let corner = Corner::new(design).ok()?;
    // A moved design must still reach its own travel and rack sweeps, as a loaded one does.
    if check_ranges {
        super::check_design_ranges(design, &corner).ok()?;
    }
    let m = corner.metrics(corner.design_pose());
    Some(quantities.iter().map(|c| c.value(&m)).collect())
}

/// The unit of a derivative of a quantity in `unit` per mm of a coordinate.
pub fn unit_per_mm(unit: &str) -> String {
    match unit {
        "" => "1/mm".into(),
        u if u.contains('/') => format!("({u})/mm"),
        u => format!("{u}/mm"),
    }
}

/// One derivative: d quantity / d coordinate.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    pub coordinate: Coordinate,
    pub quantity: &'static Column,
    /// Quantity units per mm; `None` where a move of the coordinate breaks the linkage (or the
    /// quantity is undefined near the design).
    pub per_mm: Option<Real>,
    /// |last − previous| diagonal entry of the Richardson table: an estimate of the error.
    pub error_estimate: Option<Real>,
}

/// Central difference of re-solved designs at step `h`, for every quantity: `None` entries where
/// a move breaks the linkage.
pub fn central_difference(design: &Design, c: &Coordinate, h: Real, quantities: &[&Column]) -> Vec<Option<Real>> {
    central_difference_checked(design, c, h, quantities, true).unwrap_or_else(|| vec![None; quantities.len()])
}

/// [`central_difference`], the moved designs' travel and rack sweeps checked only when
/// `check_ranges`; `None` where a move breaks the linkage.
fn central_difference_checked(
    design: &Design,
    c: &Coordinate,
    h: Real,
    quantities: &[&Column],
    check_ranges: bool,
) -> Option<Vec<Option<Real>>> {
    let x = get(design, c).unwrap_or(0.0);
    let at = |v: Real| with_coordinate(design, c, v).and_then(|d| design_values(&d, quantities, check_ranges));
    let (p, m) = (at(x + h)?, at(x - h)?);
    Some(p.iter().zip(&m).map(|(p, m)| Some(((*p)? - (*m)?) / (2.0 * h))).collect())
}

/// The Richardson table's diagonal value and error estimate from central differences at h, h/2, …
/// (`d[k]` at step h/2^k).
pub fn richardson(d: &[Real]) -> (Real, Real) {
    let mut prev: Vec<Real> = d.to_vec();
    let mut diag = vec![d[0]];
    for j in 1..d.len() {
        let f = (4.0 as Real).powi(j as i32);
        let next: Vec<Real> = (1..prev.len()).map(|k| prev[k] + (prev[k] - prev[k - 1]) / (f - 1.0)).collect();
        diag.push(*next.last().unwrap_or(&prev[prev.len() - 1]));
        prev = next;
    }
    let n = diag.len();
    let best = diag[n - 1];
    let err = if n > 1 { (diag[n - 1] - diag[n - 2]).abs() } else { Real::NAN };
    (best, err)
}

/// Within this distance (mm) of its own travel reach at rack 0, every move of a design is checked
/// for reach: there the reach itself (found by stepping and bisection) carries noise of about
/// 0.01 mm, so a longer move can pass where a shorter one fails.
pub const EDGE_MM: Real = 0.1;

/// Whether `design`'s bump or droop is within [`EDGE_MM`] of its reach at rack 0 (or it has none).
fn near_travel_edge(design: &Design) -> bool {
    let Some((min, max)) = Corner::new(design).ok().and_then(|c| c.at_rack(0.0).ok().map(|s| s.travel_range())) else {
        return true;
    };
    (max - design.travel.bump).min(-design.travel.droop - min) < EDGE_MM
}

/// Every sensitivity of a design: rows in file order of the points, then axis, then quantity.
pub fn sensitivities(design: &Design) -> Vec<Sensitivity> {
    use rayon::prelude::*;
    let qs = quantities(design);
    let coords = coordinates(design);
    let near_edge = near_travel_edge(design);
    let per_coord: Vec<Vec<Sensitivity>> = coords
        .par_iter()
        .map(|c| {
            // The steps of the tables: h0, h0/2, … for each first step a quantity takes, each step
            // solved once (the long table's last is the short one's first). The longest move
            // must reach the moved designs' travel and rack sweeps (the check a loaded design
            // passes); the shorter ones, between the design and it, are only re-assembled (the
            // range check was 90 % of the table's time). That assumes a move that reaches at h
            // reaches at h/2 and h/4, which holds but within the noise of the reach itself: a
            // design within EDGE_MM of its travel reach has every move checked. Where the longest
            // move breaks the linkage, the short table's first move is checked in its turn.
            let long_first = qs.iter().any(|q| step_mm(q) != STEP_MM);
            let mut solved: Vec<(Real, Option<Vec<Option<Real>>>)> = Vec::new();
            let mut table = |h0: Real| -> Vec<Vec<Option<Real>>> {
                (0..LEVELS)
                    .map(|k| {
                        let h = h0 / (1u32 << k) as Real;
                        if let Some((_, d)) = solved.iter().find(|(s, _)| *s == h) {
                            return d.clone().unwrap_or_else(|| vec![None; qs.len()]);
                        }
                        let longest_broke = solved.first().is_some_and(|(_, d)| d.is_none());
                        let first_of_a_table = h == STEP_MM || (long_first && h == ACKERMANN_STEP_MM);
                        let check = near_edge || (first_of_a_table && (solved.is_empty() || longest_broke));
                        let d = central_difference_checked(design, c, h, &qs, check);
                        solved.push((h, d.clone()));
                        d.unwrap_or_else(|| vec![None; qs.len()])
                    })
                    .collect()
            };
            let long = if long_first { table(ACKERMANN_STEP_MM) } else { Vec::new() };
            let levels = table(STEP_MM);
            qs.iter()
                .enumerate()
                .map(|(j, q)| {
                    let rows = if step_mm(q) == STEP_MM { &levels } else { &long };
                    let d: Option<Vec<Real>> = rows.iter().map(|l| l[j]).collect();
                    let (per_mm, error_estimate) = match d {
                        Some(d) => {
                            let (v, e) = richardson(&d);
                            (Some(v).filter(|v| v.is_finite()), Some(e).filter(|e| e.is_finite()))
                        }
                        None => (None, None),
                    };
                    Sensitivity { coordinate: c.clone(), quantity: q, per_mm, error_estimate }
                })
                .collect()
        })
        .collect();
    per_coord.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::richardson;

    #[test]
    fn richardson_cancels_even_powers() {
        // D(h) = 1 + h² + h⁴ (a central difference's series): the table gives 1 exactly.
        let d: Vec<f64> = [1.0, 0.5, 0.25].iter().map(|h: &f64| 1.0 + h * h + h.powi(4)).collect();
        let (v, e) = richardson(&d);
        assert!((v - 1.0).abs() < 1e-14, "{v}");
        assert!(e < 0.1);
    }
}
