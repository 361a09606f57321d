//! The wheel-centre path over the travel sweep: front view (y, z) and side view (x, z).

use super::lines::{LineChart, Series};
use super::scale::Fit;
use super::travel::points;
use super::{subtitle, Chart, PlotError, PlotInput};

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    let (x_column, title, x_desc) = match chart {
        Chart::PathFront => ("wheel_center_y_mm", "Wheel-centre path, front view", "Wheel centre y, outboard + [mm]"),
        Chart::PathSide => ("wheel_center_x_mm", "Wheel-centre path, side view", "Wheel centre x, forward + [mm]"),
        _ => unreachable!("not a path chart: {chart:?}"),
    };
    let mut series = Vec::new();
    for (s, color) in input.subjects(chart) {
        let sweep = s.travel()?;
        let pts = points(sweep, x_column, "wheel_center_z_mm");
        // The design point: the row at travel 0.
        let design_point = sweep.rows.iter().zip(&pts).find(|(m, _)| m.travel_mm.abs() < 1e-9).map(|(_, p)| *p);
        series.push(Series { label: s.label(), points: pts, color, dashed: false, design_point });
    }
    Ok(LineChart {
        title: title.into(),
        subtitle: subtitle(input, chart, "rack 0 mm, default travel sweep"),
        x_desc: x_desc.into(),
        y_desc: "Wheel centre z [mm]".into(),
        // Sideways and fore-aft motion is small: at least 10 mm shown, so it is not blown up.
        x_fit: Fit::new(10.0),
        y_fit: Fit::new(10.0),
        series,
        bands: Vec::new(),
        zero_lines: false,
    })
}
