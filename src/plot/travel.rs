//! Charts against wheel travel (the default travel sweep, rack 0): x is travel, bump positive.

use super::lines::{Band, LineChart, Series};
use super::scale::Fit;
use super::{desc, subtitle, Chart, PlotError, PlotInput, Subject};
use crate::columns::Col;
use crate::design::TargetScope;
use crate::sweep::Sweep;

/// One curve of a chart: a column and, on charts with several, its legend name.
pub(super) struct Curve {
    pub column: Col,
    pub name: &'static str,
    pub dashed: bool,
}

const fn curve(column: Col) -> Curve {
    Curve { column, name: "", dashed: false }
}

/// The toe chart's smallest y span, deg: a bump-steer curve of a few hundredths of a degree
/// fills half the plot (its target band, typically ±0.1°, does not stretch the axis).
pub const TOE_SPAN: f64 = 0.05;

/// What a travel chart shows.
pub(super) struct Spec {
    pub title: &'static str,
    /// The y axis description; empty: the column's label and unit.
    pub y_desc: &'static str,
    pub curves: Vec<Curve>,
    /// The smallest y span shown, in the column's unit.
    pub min_span: f64,
}

fn spec(chart: Chart) -> Spec {
    let one = |title, column, min_span| Spec { title, y_desc: "", curves: vec![curve(column)], min_span };
    match chart {
        Chart::Camber => one("Camber vs wheel travel", Col::Camber, 1.0),
        Chart::Toe => Spec { y_desc: "Toe, toe-in + [deg]", ..one("Toe vs wheel travel (bump steer)", Col::Toe, TOE_SPAN) },
        Chart::Caster => one("Caster vs wheel travel", Col::Caster, 1.0),
        Chart::Kpi => one("Kingpin inclination vs wheel travel", Col::Kpi, 1.0),
        Chart::ScrubRadius => one("Scrub radius vs wheel travel", Col::ScrubRadius, 10.0),
        Chart::Trail => {
            Spec { y_desc: "Trail at the ground, along the heading [mm]", ..one("Trail (ground) vs wheel travel", Col::Trail, 10.0) }
        }
        Chart::RollCentre => Spec {
            title: "Roll-centre height vs wheel travel",
            y_desc: "Roll-centre height above ground [mm]",
            curves: vec![
                Curve { column: Col::RollCenterZ, name: "kinematic", dashed: false },
                Curve { column: Col::RollCenterGeometricZ, name: "geometric estimate", dashed: true },
            ],
            min_span: 20.0,
        },
        Chart::HalfTrack => one("Half-track change vs wheel travel", Col::HalfTrackChange, 10.0),
        Chart::WheelbaseChange => one("Wheelbase change vs wheel travel", Col::WheelbaseChange, 10.0),
        Chart::CamberGain => one("Camber gain vs wheel travel", Col::CamberGain, 0.02),
        Chart::AntiDive => one("Anti-dive vs wheel travel", Col::AntiDive, 10.0),
        Chart::AntiSquat => one("Anti-squat vs wheel travel", Col::AntiSquat, 10.0),
        Chart::AntiLift => one("Anti-lift (drive) vs wheel travel", Col::AntiLift, 10.0),
        Chart::SwingArmFront => one("Front-view swing arm vs wheel travel", Col::Fvsa, 200.0),
        Chart::SwingArmSide => one("Side-view swing arm vs wheel travel", Col::Svsa, 200.0),
        Chart::IcHeight => Spec {
            title: "Instant-centre heights vs wheel travel",
            y_desc: "Instant-centre height, z [mm]",
            curves: vec![
                Curve { column: Col::FvIcZ, name: "front view", dashed: false },
                Curve { column: Col::SvIcZ, name: "side view", dashed: true },
            ],
            min_span: 50.0,
        },
        _ => unreachable!("not a travel chart: {chart:?}"),
    }
}

/// (x, y) points of `column` against `x_column` over a sweep, dropping poses where it is undefined;
/// an angle continuous with the design ([`unwrap_angles`]).
pub(super) fn points(sweep: &Sweep, x_column: Col, column: Col) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> = sweep
        .rows
        .iter()
        .filter_map(|m| Some((m.get(x_column)?, m.get(column)?)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    if column.column().kind == crate::columns::Kind::Angle {
        unwrap_angles(pts)
    } else {
        pts
    }
}

/// Angles (deg) shown continuous with the design, as the tables show them (issue 12: ρ runs
/// through ±180° over the rack on some designs, and a chart of it jumped by 360°): each value by
/// whole turns to within 180° of the value at the design position (x = 0; the first point when the
/// sweep misses it). A value already within 180° keeps every bit.
pub(super) fn unwrap_angles(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let Some(d) = at_zero(&pts).or(pts.first().copied()).map(|p| p.1) else { return pts };
    for p in &mut pts {
        if (p.1 - d).abs() > 180.0 {
            p.1 -= 360.0 * ((p.1 - d) / 360.0).round();
        }
    }
    pts
}

/// The value at the design position (x = 0), when the sweep passes through it.
pub(super) fn at_zero(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    points.iter().copied().find(|p| p.0.abs() < 1e-9)
}

/// The series of every subject for every curve: baseline first, then the design.
pub(super) fn series(
    input: &PlotInput,
    chart: Chart,
    curves: &[Curve],
    sweep_of: impl Fn(&Subject) -> Result<&Sweep, PlotError>,
    x_column: Col,
) -> Result<Vec<Series>, PlotError> {
    let subjects = input.subjects(chart);
    let several = subjects.len() > 1;
    let mut out = Vec::new();
    for (s, color) in subjects {
        let sweep = sweep_of(s)?;
        for (k, c) in curves.iter().enumerate() {
            let color = super::style::curve_colour(color, several, k);
            let pts = points(sweep, x_column, c.column);
            let label = match (several, c.name.is_empty()) {
                (true, true) => s.label(),
                (true, false) => format!("{} — {}", c.name, s.label()),
                (false, _) => c.name.to_string(),
            };
            out.push(Series { label, design_point: at_zero(&pts), points: pts, color, dashed: c.dashed });
        }
    }
    Ok(out)
}

/// The main design's target bands on the chart's columns, for a chart over `scope`.
pub(super) fn bands(input: &PlotInput, curves: &[Curve], scope: TargetScope, x_span: f64) -> Vec<Band> {
    let mut out = Vec::new();
    for c in curves {
        for (sc, min, max, label) in input.main.bands(c.column, scope, c.column.unit()) {
            // A target at design is a short bar around x = 0; a sweep target spans the chart.
            let x = (sc == TargetScope::Design).then(|| (-0.04 * x_span, 0.04 * x_span));
            out.push(Band { label, y: (min, max), x, fits: true });
        }
    }
    out
}

/// The y description of a single-column chart: the catalogue's label and unit.
pub(super) fn column_desc(spec_desc: &str, column: Col) -> String {
    if !spec_desc.is_empty() {
        return spec_desc.to_string();
    }
    desc(column.label(), column.unit())
}

/// How far a swing arm is drawn: up to this many times its median over the sweep. Where a
/// view's arms pass through parallel the instant centre goes to infinity and back (road-front's
/// front view: 2.8 km at one pose, 2 to 7 m at the rest), and one such pose would flatten the
/// curve into the axis; beyond the cap the curve is broken, and the subtitle says so.
pub const SWING_ARM_CAP: f64 = 4.0;

/// The swing-arm column of an instant-centre column's view.
fn swing_arm_of(column: Col) -> Option<Col> {
    match column {
        Col::Fvsa | Col::FvIcY | Col::FvIcZ => Some(Col::Fvsa),
        Col::Svsa | Col::SvIcX | Col::SvIcZ => Some(Col::Svsa),
        _ => None,
    }
}

/// The travels of `sweep` at which the swing arm `arm` is over [`SWING_ARM_CAP`] times its median.
pub(super) fn far_travels(sweep: &Sweep, arm: Col) -> Vec<f64> {
    let mut arms: Vec<f64> = sweep.rows.iter().filter_map(|m| m.get(arm)).filter(|v| v.is_finite()).collect();
    if arms.is_empty() {
        return Vec::new();
    }
    arms.sort_by(f64::total_cmp);
    let cap = SWING_ARM_CAP * arms[arms.len() / 2];
    sweep.rows.iter().filter(|m| m.get(arm).is_some_and(|v| v > cap)).map(|m| m.travel_mm).collect()
}

/// Breaks the curves of instant-centre charts where their view's swing arm is far over its median
/// ([`far_travels`]): the point's y becomes NaN, which the chart draws as a gap. How many poses
/// were left out, for the subtitle.
fn break_far_points(input: &PlotInput, chart: Chart, curves: &[Curve], series: &mut [Series]) -> Result<usize, PlotError> {
    let mut cut = 0;
    let mut k = 0;
    for (s, _) in input.subjects(chart) {
        let sweep = s.travel()?;
        for c in curves {
            if let Some(arm) = swing_arm_of(c.column) {
                let far = far_travels(sweep, arm);
                let sr = &mut series[k];
                for p in sr.points.iter_mut().filter(|p| far.contains(&p.0)) {
                    p.1 = f64::NAN;
                    cut += 1;
                }
                if sr.design_point.is_some_and(|p| far.contains(&p.0)) {
                    sr.design_point = None;
                }
            }
            k += 1;
        }
    }
    Ok(cut)
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<LineChart, PlotError> {
    let sp = spec(chart);
    let mut series = series(input, chart, &sp.curves, |s| s.travel(), Col::Travel)?;
    let cut = break_far_points(input, chart, &sp.curves, &mut series)?;
    let condition = if cut == 0 {
        "rack 0 mm".to_string()
    } else {
        format!("rack 0 mm · swing arm over {}× its median: not drawn", super::shortest(SWING_ARM_CAP))
    };
    let d = &input.main.design;
    let x_span = d.travel.bump + d.travel.droop;
    Ok(LineChart {
        title: sp.title.to_string(),
        subtitle: subtitle(input, chart, &condition),
        x_desc: "Wheel travel, bump + [mm]".into(),
        y_desc: column_desc(sp.y_desc, sp.curves[0].column),
        x_fit: Fit::exact(10.0),
        y_fit: Fit::new(sp.min_span),
        bands: bands(input, &sp.curves, TargetScope::Travel, x_span)
            .into_iter()
            // Bump steer is read off the curve: the axis is the curve's, the band clipped to it.
            .map(|b| Band { fits: chart != Chart::Toe, ..b })
            .collect(),
        series,
        zero_lines: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_are_continuous_with_the_design() {
        // ρ near −180° at design, wrapping to +179° at one end of the rack.
        let pts = vec![(-30.0, 179.0), (-10.0, -179.9), (0.0, -179.5), (30.0, -170.25)];
        let u = unwrap_angles(pts.clone());
        assert_eq!(u[0], (-30.0, 179.0 - 360.0));
        assert_eq!(&u[1..], &pts[1..], "values within 180° of the design keep every bit");
        // Several turns away still comes back; no design point: the first point anchors.
        assert_eq!(unwrap_angles(vec![(5.0, 10.0), (6.0, 10.0 + 720.5)]), vec![(5.0, 10.0), (6.0, 10.5)]);
        assert!(unwrap_angles(Vec::new()).is_empty());
    }
}
