//! Charts of the axle in roll (docs/roll.md), over the default roll sweep (−3° … 3°, rack 0): camber
//! to the ground of both wheels and roll steer against the roll angle, and the roll centre's path
//! in the front view (one point per roll angle), and its lateral position against the outer wheel's
//! travel in roll (in heave it stays on the centre line).

use super::lines::{LineChart, Series};
use super::scale::Fit;
use super::{subtitle, Chart, PlotError, PlotInput};
use crate::columns::RollCol;
use crate::sweep::RollSweep;

/// The (x, y) points of two roll-sweep columns, dropping rows where either is undefined.
fn points(sweep: &RollSweep, x: RollCol, y: RollCol) -> Vec<(f64, f64)> {
    let (xs, ys) = (sweep.column(x), sweep.column(y));
    xs.into_iter().zip(ys).filter_map(|(x, y)| Some((x?, y?))).filter(|(x, y)| x.is_finite() && y.is_finite()).collect()
}

/// The design position: the row at roll 0.
fn at_zero_roll(sweep: &RollSweep, pts: &[(f64, f64)], x: RollCol, y: RollCol) -> Option<(f64, f64)> {
    let row = sweep.rows.iter().find(|p| p.roll_deg == 0.0)?;
    let one = RollSweep { rows: vec![*row] };
    let p = points(&one, x, y).first().copied();
    p.filter(|_| !pts.is_empty())
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    // (title, y description, curves (column, name, dashed), min y span, x column, x description)
    let (title, y_desc, curves, min_span): (&str, &str, &[(RollCol, &str, bool)], f64) = match chart {
        Chart::RollCamber => (
            "Camber to the ground vs roll",
            "Camber to the ground, top outboard + [deg]",
            &[(RollCol::CamberGroundLeft, "left wheel", false), (RollCol::CamberGroundRight, "right wheel", true)],
            1.0,
        ),
        Chart::RollSteer => ("Roll steer vs roll", "Roll steer (mean steer), left + [deg]", &[(RollCol::RollSteer, "", false)], 0.1),
        Chart::RollCentrePath => {
            ("Roll-centre path in roll", "Roll-centre height above the ground line [mm]", &[(RollCol::RollCenterHeight, "", false)], 20.0)
        }
        Chart::RollCentreLateral => (
            "Roll-centre lateral position vs travel in roll",
            "Roll-centre lateral position, left + [mm]",
            &[(RollCol::RollCenterY, "", false)],
            20.0,
        ),
        _ => unreachable!("not a roll chart: {chart:?}"),
    };
    let (x_col, x_desc, x_fit) = match chart {
        Chart::RollCentrePath => (RollCol::RollCenterY, "Roll-centre lateral position, left + [mm]", Fit::new(20.0)),
        // In heave the roll centre stays on the centre line (the axle is symmetric); in roll it
        // moves, and travel is the outer (right) wheel's as the body rolls.
        Chart::RollCentreLateral => (RollCol::TravelRight, "Outer (right) wheel travel in roll, bump + [mm]", Fit::new(10.0)),
        _ => (RollCol::Roll, "Roll angle, body's left side up + [deg]", Fit::exact(1.0)),
    };
    let subjects = input.subjects(chart);
    let several = subjects.len() > 1;
    let mut series = Vec::new();
    for (s, color) in subjects {
        let sweep = s.roll()?;
        for (k, &(column, name, dashed)) in curves.iter().enumerate() {
            let color = super::style::curve_colour(color, several, k);
            let pts = points(sweep, x_col, column);
            let label = match (several, name.is_empty()) {
                (true, true) => s.label(),
                (true, false) => format!("{name} — {}", s.label()),
                (false, _) => name.to_string(),
            };
            series.push(Series { label, design_point: at_zero_roll(sweep, &pts, x_col, column), points: pts, color, dashed });
        }
    }
    let condition = match chart {
        Chart::RollCentrePath => "roll −3° … 3°, one point per 0.1°, rack 0 mm",
        Chart::RollCentreLateral => "roll −3° … 3° (left side up +), one point per 0.1°, rack 0 mm; in heave RC_y = 0",
        _ => "left travel −s, right +s, rack 0 mm",
    };
    Ok(LineChart {
        title: title.into(),
        subtitle: subtitle(input, chart, condition),
        x_desc: x_desc.into(),
        y_desc: y_desc.into(),
        x_fit,
        y_fit: Fit::new(min_span),
        series,
        bands: Vec::new(),
        zero_lines: true,
    })
}
