//! Charts against rack travel (the default rack sweep at travel 0, front only).

use super::lines::{LineChart, Series};
use super::scale::Fit;
use super::travel::{self, Curve};
use super::{subtitle, Chart, PlotError, PlotInput, Subject};
use crate::columns::Col;
use crate::design::{Design, TargetScope};
use crate::kinematics::{Corner, PoseError};
use crate::sweep::Sweep;

/// The rack sweep of the left wheel and, for the right wheel, the left swept at −rack.
#[derive(Debug, Clone)]
pub struct SteerSweep {
    /// The left wheel over the design's rack range, travel 0.
    pub left: Sweep,
    /// The right wheel's steer angle δ_R(r) = −δ_L(−r), at each rack r whose mirror −r is
    /// reachable (all of them for a symmetric rack range).
    pub right: Vec<(f64, f64)>,
}

impl SteerSweep {
    pub fn compute(corner: &Corner, design: &Design) -> Result<SteerSweep, PoseError> {
        let racks = design.default_rack();
        let left = Sweep::run(corner, &[0.0], &racks)?;
        // The mirror image of the left corner at rack r is the right corner at −r (the rack moves
        // both tie rods the same way along +y).
        let mirrored: Vec<f64> =
            racks.iter().map(|r| -r).filter(|&r| corner.at_rack(r).and_then(|s| s.pose_at_travel(0.0)).is_ok()).collect();
        let m = Sweep::run(corner, &[0.0], &mirrored)?;
        let right = m.rows.iter().map(|row| (-row.rack_mm, -row.steer_deg)).collect();
        Ok(SteerSweep { left, right })
    }
}

struct Spec {
    title: &'static str,
    y_desc: &'static str,
    column: Col,
    min_span: f64,
}

fn spec(chart: Chart) -> Spec {
    match chart {
        Chart::SteerAngle => {
            Spec { title: "Steer angle vs rack travel", y_desc: "Steer angle, left turn + [deg]", column: Col::Steer, min_span: 2.0 }
        }
        Chart::Ackermann => Spec { title: "Ackermann vs rack travel", y_desc: "", column: Col::Ackermann, min_span: 10.0 },
        Chart::SteerRatio => Spec {
            title: "Steering ratio vs rack travel",
            y_desc: "Steer angle per rack travel [deg/mm]",
            column: Col::SteerRatio,
            min_span: 0.02,
        },
        Chart::CamberSteer => Spec { title: "Camber under steer", y_desc: "", column: Col::Camber, min_span: 1.0 },
        Chart::CasterSteer => Spec { title: "Caster under steer", y_desc: "", column: Col::Caster, min_span: 1.0 },
        Chart::TrailSteer => {
            Spec { title: "Trail under steer", y_desc: "Trail at the ground, along the heading [mm]", column: Col::Trail, min_span: 10.0 }
        }
        Chart::ScrubSteer => Spec { title: "Scrub radius under steer", y_desc: "", column: Col::ScrubRadius, min_span: 10.0 },
        Chart::LiftSteer => Spec {
            title: "Wheel lift under steer (jacking)",
            y_desc: "Contact point z, W_z held [mm]",
            column: Col::ContactZ,
            min_span: 2.0,
        },
        _ => unreachable!("not a steering chart: {chart:?}"),
    }
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    if chart == Chart::AckermannInner {
        return inner_outer_figure(input);
    }
    let sp = spec(chart);
    let curves = [Curve { column: sp.column, name: "", dashed: false }];
    let mut series = if chart == Chart::SteerAngle {
        steer_series(input, chart)?
    } else {
        travel::series(input, chart, &curves, |s| Ok(&s.steer()?.left), Col::Rack)?
    };
    let (lo, hi) = input.main.design.rack_range();
    let (condition, x_desc) = if chart == Chart::Ackermann {
        series.iter_mut().for_each(|s| s.points = either_way(&s.points));
        ("travel 0 mm · the same either way", "Rack travel either way, |y| [mm]")
    } else {
        ("travel 0 mm", "Rack travel, +y [mm]")
    };
    Ok(LineChart {
        title: sp.title.to_string(),
        subtitle: subtitle(input, chart, condition),
        x_desc: x_desc.into(),
        y_desc: travel::column_desc(sp.y_desc, sp.column),
        x_fit: Fit::exact(10.0),
        y_fit: Fit::new(sp.min_span),
        bands: travel::bands(input, &curves, TargetScope::Rack, hi - lo),
        series,
        zero_lines: true,
    })
}

/// Ackermann's points against the rack's distance from centre. Ackermann % is even in the rack
/// (a turn either way has the same inner and outer angles, the wheels' roles swapped), and
/// where the inner wheel changes sides, at rack 0, it has a corner: its slope is ∓c either side
/// (fsae-front: 9.160 % at rack 0, the exact limit of the acceleration analysis, which the ratio
/// at ±0.01 mm (9.1591 %) and ±0.1 mm (9.1506 %) approaches linearly, 0.094 %/mm). Drawn against
/// signed rack the curve had a kink there that read as an error; against |rack| it is one smooth
/// curve. Where both sides reach a distance, the side drawn is the one with more points.
fn either_way(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let (neg, pos) = points.iter().copied().partition::<Vec<(f64, f64)>, _>(|p| p.0 < 0.0);
    let mut side: Vec<(f64, f64)> = if neg.len() > pos.len() { neg.iter().map(|p| (-p.0, p.1)).collect() } else { pos };
    if let Some(z) = points.iter().find(|p| p.0 == 0.0) {
        if !side.iter().any(|p| p.0 == 0.0) {
            side.push(*z);
        }
    }
    side.sort_by(|a, b| a.0.total_cmp(&b.0));
    side
}

/// Left wheel solid, right wheel dashed, for each subject.
fn steer_series(input: &PlotInput, chart: Chart) -> Result<Vec<Series>, PlotError> {
    let subjects = input.subjects(chart);
    let several = subjects.len() > 1;
    let mut out = Vec::new();
    for (s, color) in subjects {
        let st = s.steer()?;
        let left = travel::points(&st.left, Col::Rack, Col::Steer);
        let name = |side: &str| if several { format!("{side} — {}", s.label()) } else { side.to_string() };
        out.push(Series { label: name("left wheel"), design_point: travel::at_zero(&left), points: left, color, dashed: false });
        let right: Vec<(f64, f64)> = travel::unwrap_angles(st.right.clone());
        out.push(Series {
            label: name("right wheel (mirrored)"),
            design_point: travel::at_zero(&right),
            points: right,
            color: super::style::curve_colour(color, several, 1),
            dashed: true,
        });
    }
    Ok(out)
}

/// The inner and outer wheels' steer angles (deg, both + into the turn) at each rack of the sweep
/// where the car turns left (the inner wheel is the left one): (δ_inner, δ_outer) = (δ_L(r),
/// δ_R(r)), δ_R(r) = −δ_L(−r); a right turn is the mirror image of the left turn at −r, the same
/// pair. The straight-ahead pose (0, 0) included; sorted by the inner angle.
pub fn inner_outer(sweep: &SteerSweep) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = sweep
        .left
        .rows
        .iter()
        .filter_map(|row| {
            let right = sweep.right.iter().find(|(r, _)| *r == row.rack_mm)?.1;
            let left = row.steer_deg;
            (left + right > 0.0 || row.rack_mm == 0.0).then_some((left, right))
        })
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// The outer wheel's angle at 100 % Ackermann for the inner wheel's `inner` (deg): the two
/// wheels' axes meet on the rear axle's line, cot δ_outer − cot δ_inner = track / wheelbase.
pub fn ideal_outer_deg(inner: f64, track_over_wheelbase: f64) -> f64 {
    let i = inner.to_radians();
    i.sin().atan2(i.cos() + i.sin() * track_over_wheelbase).to_degrees()
}

/// Track over wheelbase as the Ackermann column takes it: 2·C_y at design / wheelbase.
pub fn track_over_wheelbase(subject: &Subject) -> Option<f64> {
    let wheelbase = subject.design.vehicle.as_ref()?.wheelbase;
    let c = subject.corner.metrics_at(0.0, 0.0).ok()?.contact;
    Some(2.0 * c.y / wheelbase)
}

/// Reference curves' points: this many along the inner angle.
const REFERENCE_POINTS: usize = 41;

/// The outer wheel's steer angle against the inner wheel's, with parallel steer (0 %) and 100 %
/// Ackermann (the main design's track and wheelbase) drawn for reference.
fn inner_outer_figure(input: &PlotInput) -> Result<LineChart, PlotError> {
    let chart = Chart::AckermannInner;
    let mut designs = Vec::new();
    for (s, color) in input.subjects(chart) {
        let pts = inner_outer(s.steer()?);
        designs.push(Series { label: s.label(), design_point: travel::at_zero(&pts), points: pts, color, dashed: false });
    }
    let lock = designs.iter().flat_map(|s| s.points.iter().map(|p| p.0)).fold(0.0, f64::max);
    let tw = track_over_wheelbase(&input.main).unwrap_or(0.0);
    let xs: Vec<f64> = (0..REFERENCE_POINTS).map(|i| lock * i as f64 / (REFERENCE_POINTS - 1) as f64).collect();
    let mut series = vec![
        Series {
            label: "parallel steer (0 %)".into(),
            points: vec![(0.0, 0.0), (lock, lock)],
            color: super::style::SUBTLE_TEXT,
            dashed: true,
            design_point: None,
        },
        Series {
            label: format!("100 % Ackermann (track / wheelbase {})", crate::format::decimals(tw, 3)),
            points: xs.iter().map(|&x| (x, ideal_outer_deg(x, tw))).collect(),
            color: super::style::okabe_ito::PURPLE,
            dashed: true,
            design_point: None,
        },
    ];
    series.extend(designs);
    Ok(LineChart {
        title: "Ackermann: outer wheel vs inner wheel".into(),
        subtitle: subtitle(input, chart, "travel 0 mm · right wheel the mirror at −rack"),
        x_desc: "Inner wheel's steer angle [deg]".into(),
        y_desc: "Outer wheel's steer angle [deg]".into(),
        x_fit: Fit::exact(5.0),
        y_fit: Fit::new(5.0),
        bands: Vec::new(),
        series,
        zero_lines: false,
    })
}
