//! The wheel-centre path over the travel sweep: front view (y, z) and side view (x, z).
//!
//! Drawn as the displacement of W from its design position (the design position is given in the
//! subtitle), so two designs of different size or on different axles overlay on one scale.

use super::lines::{LineChart, Series};
use super::scale::Fit;
use super::{subtitle, Chart, PlotError, PlotInput};

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    let (axis, title, x_desc) = match chart {
        Chart::PathFront => (1, "Wheel-centre path, front view", "Wheel centre Δy from design, outboard + [mm]"),
        Chart::PathSide => (0, "Wheel-centre path, side view", "Wheel centre Δx from design, forward + [mm]"),
        _ => unreachable!("not a path chart: {chart:?}"),
    };
    let mut series = Vec::new();
    let mut at_design = Vec::new();
    for (s, color) in input.subjects(chart) {
        let sweep = s.travel()?;
        let w0 = s.corner.design_pose().wheel_center;
        let pts: Vec<(f64, f64)> = sweep.rows.iter().map(|m| (m.wheel_center[axis] - w0[axis], m.wheel_center.z - w0.z)).collect();
        let design_point = sweep.rows.iter().zip(&pts).find(|(m, _)| m.travel_mm.abs() < 1e-9).map(|(_, p)| *p);
        let mm = |v: f64| super::scale::label(v, 0);
        at_design.push(format!("W ({}, {}, {}) mm", mm(w0.x), mm(w0.y), mm(w0.z)));
        series.push(Series { label: s.label(), points: pts, color, dashed: false, design_point });
    }
    // The design's W comes last in `subjects`: the subtitle names it.
    let at_design = at_design.pop().unwrap_or_default();
    Ok(LineChart {
        title: title.into(),
        subtitle: subtitle(input, chart, &format!("rack 0 mm · design {at_design}")),
        x_desc: x_desc.into(),
        y_desc: "Wheel travel, bump + [mm]".into(),
        // Sideways and fore-aft motion is small: at least 10 mm shown, so it is not blown up.
        x_fit: Fit::new(10.0),
        y_fit: Fit::exact(10.0),
        series,
        bands: Vec::new(),
        zero_lines: true,
    })
}
