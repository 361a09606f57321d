//! The car report's charts (docs/car.md), in the charts' one style: ground camber of the outer
//! and inner wheel of each axle against lateral acceleration, each wheel's load against lateral
//! acceleration (with the zero line, where a wheel lifts), and the roll stiffness of each axle split
//! into springs, bar and tyres as a bar chart.
//!
//! The line charts are [`LineChart`]s (drawn, vectored and encoded as every other); the bar chart
//! is its own figure, [`StiffnessSplit`], drawn here.

use super::lines::{self, DrawResult, Header, LegendEntry, LineChart, Series, Swatch};
use super::scale::{self, Fit};
use super::style::{self, okabe_ito, Sizes};
use super::PlotError;
use crate::car::CarValues;
use crate::columns::Axle;
use crate::format::display;
use image::RgbImage;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A car drawn in a chart: its values (with the cornering states over the chart's lateral
/// accelerations) and its name for the legend.
#[derive(Debug, Clone, Copy)]
pub struct CarCurves<'a> {
    pub values: &'a CarValues,
    pub name: &'a str,
}

/// The colour of an axle's curves: the car's own (blue front, green rear) or, with a baseline,
/// the baseline's (vermillion front, purple rear).
fn axle_colour(axle: Axle, baseline: bool) -> RGBColor {
    match (axle, baseline) {
        (Axle::Front, false) => style::DESIGN,
        (Axle::Rear, false) => okabe_ito::GREEN,
        (Axle::Front, true) => style::BASELINE,
        (Axle::Rear, true) => okabe_ito::PURPLE,
    }
}

/// The curves of `value` (outer solid, inner dashed) for each axle of each car, baseline first.
fn curves(main: CarCurves, baseline: Option<CarCurves>, value: impl Fn(&crate::car::AxleState, bool) -> f64) -> Vec<Series> {
    let mut out = Vec::new();
    for (car, is_base) in baseline.iter().map(|b| (b, true)).chain([(&main, false)]) {
        for axle in [Axle::Front, Axle::Rear] {
            for outer in [true, false] {
                let points = car
                    .values
                    .states
                    .iter()
                    .map(|s| {
                        let a = if axle == Axle::Front { &s.front } else { &s.rear };
                        (s.lateral_g, value(a, outer))
                    })
                    .collect();
                let wheel = format!("{} {}", axle.as_str(), if outer { "outer" } else { "inner" });
                let label = if baseline.is_some() { format!("{wheel} — {}", car.name) } else { wheel };
                out.push(Series { label, points, color: axle_colour(axle, is_base), dashed: !outer, design_point: None });
            }
        }
    }
    out
}

fn subtitle(main: CarCurves, baseline: Option<CarCurves>) -> String {
    let n = main.values.states.len();
    let (lo, hi) = (main.values.states.first().map_or(0.0, |s| s.lateral_g), main.values.states.last().map_or(0.0, |s| s.lateral_g));
    let sweep = format!("steady turn to the left, {} … {} g, {n} states", display(lo), display(hi));
    match baseline {
        Some(_) => sweep,
        None => format!("{} · {sweep}", main.name),
    }
}

/// Ground camber of the outer and inner wheel of each axle against lateral acceleration.
pub fn camber_chart(main: CarCurves, baseline: Option<CarCurves>) -> LineChart {
    LineChart {
        title: "Ground camber in the turn".into(),
        subtitle: subtitle(main, baseline),
        x_desc: "Lateral acceleration [g]".into(),
        // Short enough for the handout's half-width chart (the longer "Camber to the ground, top
        // outboard +" ran past the plot's ends there and was clipped).
        y_desc: "Ground camber, top out + [deg]".into(),
        x_fit: Fit::exact(0.1),
        y_fit: Fit::new(1.0),
        series: curves(main, baseline, |a, outer| if outer { a.camber_ground_outer_deg } else { a.camber_ground_inner_deg }),
        bands: Vec::new(),
        zero_lines: true,
    }
}

/// Each wheel's load against lateral acceleration, with the zero line drawn (a wheel whose load
/// reaches it lifts).
pub fn loads_chart(main: CarCurves, baseline: Option<CarCurves>) -> LineChart {
    let mut series = curves(main, baseline, |a, outer| if outer { a.load_outer_n } else { a.load_inner_n });
    let xs = scale::extent(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    if xs.0 <= xs.1 {
        // Drawn first (under the wheels' curves): the load at which a wheel lifts.
        series.insert(
            0,
            Series {
                label: "wheel lift (0 N)".into(),
                points: vec![(xs.0, 0.0), (xs.1, 0.0)],
                color: okabe_ito::BLACK,
                dashed: true,
                design_point: None,
            },
        );
    }
    LineChart {
        title: "Wheel loads in the turn".into(),
        subtitle: subtitle(main, baseline),
        x_desc: "Lateral acceleration [g]".into(),
        y_desc: "Vertical load on the wheel [N]".into(),
        x_fit: Fit::exact(0.1),
        y_fit: Fit::new(100.0),
        series,
        bands: Vec::new(),
        zero_lines: true,
    }
}

/// The roll-stiffness split as a bar chart: per axle, the springs', the bar's and the tyres'
/// stiffness and the axle's (all three in series), N·m/deg; a baseline's beside each.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessSplit {
    pub title: String,
    pub subtitle: String,
    /// (axle, [springs, bar, tyres, axle]) of the car, and of the baseline.
    pub main: [(Axle, [f64; 4]); 2],
    pub baseline: Option<[(Axle, [f64; 4]); 2]>,
    pub main_name: String,
    pub baseline_name: Option<String>,
}

/// The bars' names, in order.
pub const SPLIT_PARTS: [&str; 4] = ["springs", "bar", "tyres", "axle"];

fn split_of(v: &CarValues) -> [(Axle, [f64; 4]); 2] {
    [Axle::Front, Axle::Rear].map(|axle| {
        let a = v.axle(axle);
        (
            axle,
            [
                a.roll_stiffness_springs_nm_per_deg,
                a.roll_stiffness_bar_nm_per_deg,
                a.roll_stiffness_tyres_nm_per_deg,
                a.roll_stiffness_nm_per_deg,
            ],
        )
    })
}

/// The split of `main` (and `baseline`).
pub fn stiffness_split(main: CarCurves, baseline: Option<CarCurves>) -> StiffnessSplit {
    StiffnessSplit {
        title: "Roll stiffness split".into(),
        subtitle: match baseline {
            Some(_) => "springs, bar and tyres; the axle's is the three in series".into(),
            None => format!("{} · springs, bar and tyres; the axle's is the three in series", main.name),
        },
        main: split_of(main.values),
        baseline: baseline.map(|b| split_of(b.values)),
        main_name: main.name.into(),
        baseline_name: baseline.map(|b| b.name.to_string()),
    }
}

fn font(size: f64, color: &RGBColor) -> TextStyle<'static> {
    (style::FAMILY, size).into_font().color(color)
}

/// Draws the bar chart filling `root`.
pub fn draw_split<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &StiffnessSplit, sz: &Sizes) -> DrawResult<(), DB> {
    root.fill(&style::BACKGROUND)?;
    let legend = match (&c.baseline, &c.baseline_name) {
        (Some(_), Some(b)) => vec![
            LegendEntry { label: c.main_name.clone(), swatch: Swatch::Marker(style::DESIGN) },
            LegendEntry { label: b.clone(), swatch: Swatch::Marker(style::BASELINE) },
        ],
        _ => Vec::new(),
    };
    let area = lines::draw_header(root, &Header { title: c.title.clone(), subtitle: c.subtitle.clone(), legend }, sz)?;
    let all = c.main.iter().chain(c.baseline.iter().flatten()).flat_map(|(_, v)| v.iter().copied());
    let top = all.filter(|v| v.is_finite()).fold(0.0, f64::max);
    let ya = scale::fit(0.0, top * 1.12, Fit { min_span: 1.0, pad: 0.0, intervals: 6 });
    // Slots along x: per axle four bars and a gap; each bar one unit wide (two with a baseline).
    let per_bar = if c.baseline.is_some() { 2.0 } else { 1.0 };
    let group = 4.0 * (per_bar + 0.4) + 1.0;
    let x_max = 2.0 * group;
    let (x_area, y_area) = lines::label_areas(sz, &ya, root);
    // Two rows of text under the bars (the part, then the axle) instead of tick labels.
    let mut chart = lines::plot_builder(&area, sz, sz.title * 0.8, (x_area + (sz.tick * 1.2) as u32, y_area))
        .build_cartesian_2d(0.0..x_max, scale::Ticked::from(&ya))?;
    let yfmt = |v: &f64| scale::label(*v, ya.decimals);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(ya.ticks.len() + 1)
        .max_light_lines(0)
        .bold_line_style(style::GRID.stroke_width(sz.px))
        .axis_style(style::AXIS.stroke_width(sz.px))
        .y_label_formatter(&yfmt)
        .label_style(font(sz.tick, &style::TEXT))
        .axis_desc_style(font(sz.axis_desc, &style::TEXT))
        .y_desc("Roll stiffness [N·m/deg]")
        .draw()?;
    let value_font = font(sz.legend * 0.85, &style::TEXT).pos(Pos::new(HPos::Center, VPos::Bottom));
    let under = font(sz.tick, &style::TEXT).pos(Pos::new(HPos::Center, VPos::Top));
    let axle_font = font(sz.axis_desc, &style::TEXT).pos(Pos::new(HPos::Center, VPos::Top));
    let bottom = chart.backend_coord(&(0.0, ya.min)).1;
    for (g, (axle, values)) in c.main.iter().enumerate() {
        let x0 = g as f64 * group + 0.7;
        for (k, part) in SPLIT_PARTS.iter().enumerate() {
            let x = x0 + k as f64 * (per_bar + 0.4);
            let mut bars = vec![(x, values[k], style::DESIGN)];
            if let Some(b) = &c.baseline {
                bars.push((x + 1.0, b[g].1[k], style::BASELINE));
            }
            for (bx, v, color) in bars {
                if !v.is_finite() {
                    continue;
                }
                chart.draw_series(std::iter::once(Rectangle::new([(bx, 0.0), (bx + 0.9, v)], color.filled())))?;
                let (px, py) = chart.backend_coord(&(bx + 0.45, v));
                root.draw(&Text::new(format!("{v:.0}"), (px, py - (sz.px * 3) as i32), value_font.clone()))?;
            }
            let (px, _) = chart.backend_coord(&(x + per_bar * 0.45 + (per_bar - 1.0) * 0.05, 0.0));
            root.draw(&Text::new(part.to_string(), (px, bottom + (sz.tick * 0.4) as i32), under.clone()))?;
        }
        let (px, _) = chart.backend_coord(&(x0 + 2.0 * (per_bar + 0.4) - 0.2, 0.0));
        root.draw(&Text::new(axle.as_str().to_string(), (px, bottom + (sz.tick * 1.7) as i32), axle_font.clone()))?;
    }
    root.present()
}

/// The bar chart as an RGB image of `size` px with the type `sizes` (supersampled as every chart).
pub fn render_split(c: &StiffnessSplit, size: (u32, u32), sizes: Sizes) -> Result<RgbImage, PlotError> {
    super::render_supersampled(size, sizes, |root, sz| draw_split(root, c, sz).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car() -> CarValues {
        let car = crate::car::Car::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-car.yaml")).unwrap();
        crate::car::solve(&car, &[0.0, 0.5, 1.0, 1.5]).unwrap()
    }

    /// One curve a wheel: outer solid, inner dashed, the values the states hold; the loads' chart
    /// has the zero line first.
    #[test]
    fn curves_are_the_states() {
        let v = car();
        let main = CarCurves { values: &v, name: "car" };
        let c = camber_chart(main, None);
        assert_eq!(c.series.len(), 4);
        assert_eq!(c.series[1].label, "front inner");
        assert!(c.series[1].dashed && !c.series[0].dashed);
        assert_eq!(c.series[3].points[2], (1.0, v.states[2].rear.camber_ground_inner_deg));
        let l = loads_chart(main, None);
        assert_eq!(l.series.len(), 5);
        assert_eq!(l.series[0].points, vec![(0.0, 0.0), (1.5, 0.0)]);
        assert_eq!(l.series[2].points[3], (1.5, v.states[3].front.load_inner_n));
        let s = stiffness_split(main, Some(main));
        assert_eq!(s.main[1].1[0], v.rear.roll_stiffness_springs_nm_per_deg);
        assert_eq!(s.main[0].1[3], v.front.roll_stiffness_nm_per_deg);
    }

    /// The bar chart draws: bars in the design's colour, text, and the same pixels twice.
    #[test]
    fn the_split_draws_bars() {
        let v = car();
        let s = stiffness_split(CarCurves { values: &v, name: "car" }, None);
        let a = render_split(&s, (520, 390), Sizes::for_chart(520, 390)).unwrap();
        let b = render_split(&s, (520, 390), Sizes::for_chart(520, 390)).unwrap();
        assert_eq!(a, b);
        let blue = a.pixels().filter(|p| p.0 == [style::DESIGN.0, style::DESIGN.1, style::DESIGN.2]).count();
        assert!(blue > 2000, "{blue} px of bars");
    }
}
