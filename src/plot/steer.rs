//! Charts against rack travel (the default rack sweep at travel 0, front only).

use super::lines::{LineChart, Series};
use super::scale::Fit;
use super::travel::{self, Curve};
use super::{subtitle, Chart, PlotError, PlotInput};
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
        _ => unreachable!("not a steering chart: {chart:?}"),
    }
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    let sp = spec(chart);
    let curves = [Curve { column: sp.column, name: "", dashed: false }];
    let series = if chart == Chart::SteerAngle {
        steer_series(input, chart)?
    } else {
        travel::series(input, chart, &curves, |s| Ok(&s.steer()?.left), Col::Rack)?
    };
    let (lo, hi) = input.main.design.rack_range();
    Ok(LineChart {
        title: sp.title.to_string(),
        subtitle: subtitle(input, chart, "travel 0 mm"),
        x_desc: "Rack travel, +y [mm]".into(),
        y_desc: travel::column_desc(sp.y_desc, sp.column),
        x_fit: Fit::exact(10.0),
        y_fit: Fit::new(sp.min_span),
        bands: travel::bands(input, &curves, TargetScope::Rack, hi - lo),
        series,
        zero_lines: true,
    })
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
            color,
            dashed: true,
        });
    }
    Ok(out)
}
