//! Spring-and-damper charts (docs/actuation.md) against wheel travel: the motion ratio, the damper's length
//! with its stroke limits, and the wheel and ride rates. The design's targets on these columns
//! (the `damper_length` limits among them) are drawn as bands.

use super::lines::LineChart;
use super::scale::Fit;
use super::travel::{bands, column_desc, series, Curve};
use super::{subtitle, Chart, PlotError, PlotInput};
use crate::columns::Col;
use crate::design::{Design, TargetScope};

/// Whether `chart` is one of this file's.
pub(super) fn is_actuation(chart: Chart) -> bool {
    matches!(chart, Chart::MotionRatio | Chart::DamperLength | Chart::WheelRate)
}

/// Why an actuation chart does not apply to `design`, if it does not.
pub(super) fn not_applicable(chart: Chart, design: &Design) -> Option<String> {
    match &design.actuation {
        None => Some("it needs the design's `actuation` section (docs/actuation.md), which this design does not give".into()),
        Some(a) if chart == Chart::WheelRate && a.spring_rate_n_per_mm.is_none() => {
            Some("the wheel rate needs `actuation.spring_rate_n_per_mm`, which this design does not give".into())
        }
        _ => None,
    }
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    let one = |column| vec![Curve { column, name: "", dashed: false }];
    let (title, curves, min_span) = match chart {
        Chart::MotionRatio => ("Motion ratio vs wheel travel", one(Col::MotionRatio), 0.1),
        Chart::DamperLength => ("Damper length vs wheel travel", one(Col::DamperLength), 20.0),
        Chart::WheelRate => (
            "Wheel rate vs wheel travel",
            if input.main.design.actuation.is_some_and(|a| a.tyre_rate_n_per_mm.is_some()) {
                vec![
                    Curve { column: Col::WheelRate, name: "wheel rate", dashed: false },
                    Curve { column: Col::RideRate, name: "ride rate (with the tyre)", dashed: true },
                ]
            } else {
                one(Col::WheelRate)
            },
            5.0,
        ),
        _ => unreachable!("not an actuation chart: {chart:?}"),
    };
    let series = series(input, chart, &curves, |s| s.travel(), Col::Travel)?;
    let d = &input.main.design;
    let x_span = d.travel.bump + d.travel.droop;
    let y_desc = match chart {
        Chart::MotionRatio => "Motion ratio, damper / wheel".to_string(),
        Chart::WheelRate if curves.len() > 1 => "Rate at the wheel [N/mm]".to_string(),
        _ => column_desc("", curves[0].column),
    };
    Ok(LineChart {
        title: title.to_string(),
        subtitle: subtitle(input, chart, "rack 0 mm"),
        x_desc: "Wheel travel, bump + [mm]".into(),
        y_desc,
        x_fit: Fit::exact(10.0),
        y_fit: Fit::new(min_span),
        bands: bands(input, &curves, TargetScope::Travel, x_span)
            .into_iter()
            .map(|mut b| {
                // The damper's `damper_length` limits are the travel target on its length.
                if chart == Chart::DamperLength && d.actuation.and_then(|a| a.damper_length) == Some(b.y) && b.x.is_none() {
                    b.label = b.label.replacen("target over travel", "damper limits", 1);
                }
                b
            })
            .collect(),
        series,
        zero_lines: false,
    })
}
