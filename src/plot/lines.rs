//! The x–y line chart every curve family draws through, and the frame (title, subtitle, legend)
//! shared with the heat maps.
//!
//! The legend is a row (wrapping if need be) between the subtitle and the plot, never inside the
//! plot area, so it cannot hide a curve or a tick label.

use super::scale::{self, Axis, Fit};
use super::style::{self, Sizes};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A drawing result, generic over the backend (bitmap or SVG).
pub type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// What a legend entry looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    Line { color: RGBColor, dashed: bool },
    Band,
    Marker(RGBColor),
}

#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    pub label: String,
    pub swatch: Swatch,
}

/// Title, subtitle and legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub title: String,
    pub subtitle: String,
    pub legend: Vec<LegendEntry>,
}

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub dashed: bool,
    /// The design point (travel 0 / rack 0), marked on the curve.
    pub design_point: Option<(f64, f64)>,
}

/// A target range drawn as a shaded band.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub label: String,
    /// The target's range on the y axis.
    pub y: (f64, f64),
    /// Where along x it applies: `None` across the chart (a sweep target), `Some` a short span
    /// around the design point (a target at design).
    pub x: Option<(f64, f64)>,
    /// Whether the y axis is stretched to hold it; else it is clipped to the axis, which is
    /// scaled to the curves (the toe chart: a ±0.1° band flattened a 0.02° bump-steer curve), and
    /// the legend says which of its edges lie beyond.
    pub fits: bool,
}

/// How far past the curves a target band's edge still widens the axis, in the curves' size (the
/// largest of their span, their largest magnitude and the axis's smallest span): a band of 0 … 40 mm
/// round a 30 mm scrub radius is drawn whole, one of ±1e308 (or ±1000 round a 1 mm curve) clipped.
pub const BAND_REACH: f64 = 10.0;

/// A complete x–y chart.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    pub title: String,
    pub subtitle: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x_fit: Fit,
    pub y_fit: Fit,
    pub series: Vec<Series>,
    pub bands: Vec<Band>,
    /// Draw the x = 0 and y = 0 lines a shade darker than the grid.
    pub zero_lines: bool,
}

impl LineChart {
    /// The x and y axes that hold every series and, where it `fits`, each band edge within
    /// [`BAND_REACH`] of the curves: an edge further off (a target of [−1e308, 1e308] aborted the
    /// report counting ticks) would flatten the curve into a line, so the band is clipped there
    /// and its legend entry says which edge is off the axis.
    pub fn axes(&self) -> (Axis, Axis) {
        let xs = scale::extent(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
        let data = scale::extent(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
        let size = (data.1 - data.0).max(self.y_fit.min_span).max(data.0.abs()).max(data.1.abs());
        let reach = if data.0 <= data.1 { BAND_REACH * size } else { f64::INFINITY };
        let near = |e: f64| e.is_finite() && (data.0 > data.1 || (e >= data.0 - reach && e <= data.1 + reach));
        let edges = self.bands.iter().filter(|b| b.fits).flat_map(|b| [b.y.0, b.y.1]).filter(|&e| near(e));
        let ys = scale::extent(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(edges));
        (scale::fit(xs.0, xs.1, self.x_fit), scale::fit(ys.0, ys.1, self.y_fit))
    }

    /// The legend: every series when there is more than one, and every target band.
    pub fn legend(&self) -> Vec<LegendEntry> {
        let mut out = Vec::new();
        if self.series.len() > 1 {
            // The design's series first: they are drawn last (on top), so they come last in `series`.
            let mut by_design: Vec<&Series> = self.series.iter().collect();
            by_design.sort_by_key(|s| s.color != style::DESIGN);
            out.extend(
                by_design
                    .into_iter()
                    .map(|s| LegendEntry { label: s.label.clone(), swatch: Swatch::Line { color: s.color, dashed: s.dashed } }),
            );
        }
        let (_, ya) = self.axes();
        out.extend(self.bands.iter().map(|b| {
            let beyond = match (b.y.0 < ya.min, b.y.1 > ya.max) {
                (true, true) => " (both edges off the axis)",
                (false, true) => " (its top off the axis)",
                (true, false) => " (its bottom off the axis)",
                (false, false) => "",
            };
            LegendEntry { label: format!("{}{beyond}", b.label), swatch: Swatch::Band }
        }));
        out
    }
}

fn font(size: f64, color: &RGBColor) -> TextStyle<'static> {
    (style::FAMILY, size).into_font().color(color)
}

/// Draws the title, subtitle and legend at the top of `root`; returns the area left below them.
pub fn draw_header<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, h: &Header, sz: &Sizes) -> DrawResult<DrawingArea<DB, Shift>, DB> {
    let (w, _) = root.dim_in_pixel();
    let left = (sz.title * 0.8) as i32;
    let mut y = (sz.title * 0.5) as i32;
    root.draw(&Text::new(h.title.clone(), (left, y), font(sz.title, &style::TEXT)))?;
    y += (sz.title * 1.25) as i32;
    if !h.subtitle.is_empty() {
        // A long subtitle (a long design name, the path charts' design W) is set smaller to fit
        // the width rather than run off the edge; the rows below keep their places.
        let room = (w as i32 - 2 * left).max(1) as f64;
        let wide = root.estimate_text_size(&h.subtitle, &font(sz.subtitle, &style::SUBTLE_TEXT)).map_or(0.0, |(tw, _)| tw as f64);
        let size = if wide > room { (sz.subtitle * room / wide).floor() } else { sz.subtitle };
        root.draw(&Text::new(h.subtitle.clone(), (left, y), font(size, &style::SUBTLE_TEXT)))?;
        y += (sz.subtitle * 1.4) as i32;
    }
    if !h.legend.is_empty() {
        let row = (sz.legend * 1.55) as i32;
        let swatch_w = (sz.legend * 2.2) as i32;
        let gap = (sz.legend * 1.4) as i32;
        let lf = font(sz.legend, &style::TEXT);
        let mut x = left;
        y += (sz.legend * 0.2) as i32;
        for e in &h.legend {
            let (tw, _) = root.estimate_text_size(&e.label, &lf)?;
            let need = swatch_w + 6 * sz.px as i32 + tw as i32;
            if x > left && x + need > w as i32 - left {
                x = left;
                y += row;
            }
            let mid = y + (sz.legend * 0.55) as i32;
            match e.swatch {
                Swatch::Line { color, dashed } => {
                    let st = color.stroke_width(sz.line);
                    if dashed {
                        let d = swatch_w / 3;
                        root.draw(&PathElement::new(vec![(x, mid), (x + d, mid)], st))?;
                        root.draw(&PathElement::new(vec![(x + 2 * d, mid), (x + swatch_w, mid)], st))?;
                    } else {
                        root.draw(&PathElement::new(vec![(x, mid), (x + swatch_w, mid)], st))?;
                    }
                }
                Swatch::Band => {
                    let hgt = (sz.legend * 0.45) as i32;
                    root.draw(&Rectangle::new([(x, mid - hgt), (x + swatch_w, mid + hgt)], style::TARGET_FILL.filled()))?;
                    root.draw(&Rectangle::new([(x, mid - hgt), (x + swatch_w, mid + hgt)], style::TARGET_EDGE.stroke_width(sz.px)))?;
                }
                Swatch::Marker(color) => {
                    root.draw(&Circle::new((x + swatch_w / 2, mid), sz.marker + sz.px, WHITE.filled()))?;
                    root.draw(&Circle::new((x + swatch_w / 2, mid), sz.marker, color.filled()))?;
                }
            }
            root.draw(&Text::new(e.label.clone(), (x + swatch_w + 6 * sz.px as i32, y), lf.clone()))?;
            x += need + gap;
        }
        y += row;
    }
    let (_, below) = root.split_vertically(y + (sz.tick * 0.3) as i32);
    Ok(below)
}

/// Label-area sizes around a plot, px.
pub fn label_areas(sz: &Sizes, y_axis: &Axis, root: &DrawingArea<impl DrawingBackend, Shift>) -> (u32, u32) {
    let tf = font(sz.tick, &style::TEXT);
    let widest = y_axis
        .ticks
        .iter()
        .map(|t| root.estimate_text_size(&scale::label(*t, y_axis.decimals), &tf).map(|s| s.0).unwrap_or(40))
        .max()
        .unwrap_or(40);
    let y_area = widest + (sz.tick * 0.6) as u32 + (sz.axis_desc * 1.9) as u32;
    let x_area = (sz.tick * 1.6 + sz.axis_desc * 1.9) as u32;
    (x_area, y_area)
}

/// The chart builder every figure starts from: the plot's margins (`margin_right` px on the
/// right) and its label areas (x, y), in the one style.
pub fn plot_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    sz: &Sizes,
    margin_right: f64,
    (x_area, y_area): (u32, u32),
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin_right(margin_right as u32)
        .margin_top((sz.tick * 0.6) as u32)
        .margin_bottom((sz.tick * 0.4) as u32)
        .margin_left((sz.tick * 0.6) as u32)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    b
}

/// Draws a line chart filling `root`.
pub fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &LineChart, sz: &Sizes) -> DrawResult<(), DB> {
    root.fill(&style::BACKGROUND)?;
    let header = Header { title: c.title.clone(), subtitle: c.subtitle.clone(), legend: c.legend() };
    let area = draw_header(root, &header, sz)?;
    let (xa, ya) = c.axes();
    let (x_area, y_area) = label_areas(sz, &ya, root);
    let mut chart =
        plot_builder(&area, sz, sz.title * 1.4, (x_area, y_area)).build_cartesian_2d(scale::Ticked::from(&xa), scale::Ticked::from(&ya))?;
    let xfmt = |v: &f64| scale::label(*v, xa.decimals);
    let yfmt = |v: &f64| scale::label(*v, ya.decimals);
    chart
        .configure_mesh()
        .x_labels(xa.ticks.len() + 1)
        .y_labels(ya.ticks.len() + 1)
        .max_light_lines(0)
        .bold_line_style(style::GRID.stroke_width(sz.px))
        .axis_style(style::AXIS.stroke_width(sz.px))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(font(sz.tick, &style::TEXT))
        .axis_desc_style(font(sz.axis_desc, &style::TEXT))
        .x_desc(c.x_desc.clone())
        .y_desc(c.y_desc.clone())
        .draw()?;

    let zero = RGBColor(165, 165, 165).stroke_width(sz.px);
    if c.zero_lines {
        if ya.min < 0.0 && ya.max > 0.0 {
            chart.draw_series(std::iter::once(PathElement::new(vec![(xa.min, 0.0), (xa.max, 0.0)], zero)))?;
        }
        if xa.min < 0.0 && xa.max > 0.0 {
            chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, ya.min), (0.0, ya.max)], zero)))?;
        }
    }

    for b in &c.bands {
        let (x0, x1) = b.x.unwrap_or((xa.min, xa.max));
        let (y0, y1) = (b.y.0.max(ya.min), b.y.1.min(ya.max));
        chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], style::TARGET_FILL.filled())))?;
        let edge = style::TARGET_EDGE.stroke_width(sz.px);
        for yv in [b.y.0, b.y.1] {
            if yv >= ya.min && yv <= ya.max {
                chart.draw_series(std::iter::once(PathElement::new(vec![(x0, yv), (x1, yv)], edge)))?;
            }
        }
        if b.x.is_some() {
            for xv in [x0, x1] {
                chart.draw_series(std::iter::once(PathElement::new(vec![(xv, y0), (xv, y1)], edge)))?;
            }
        }
    }

    // Later series draw on top: callers put the baseline first, the design last. A point whose y
    // is not finite breaks the curve (a pose the chart leaves out: the line does not bridge it).
    for s in &c.series {
        let st = s.color.stroke_width(sz.line);
        for run in s.points.split(|p| !p.1.is_finite()).filter(|r| !r.is_empty()) {
            if s.dashed {
                let dash = (sz.line * 4) as i32;
                chart.draw_series(DashedLineSeries::new(run.iter().copied(), dash, dash * 2 / 3, st))?;
            } else {
                chart.draw_series(LineSeries::new(run.iter().copied(), st))?;
            }
        }
    }
    for s in &c.series {
        if let Some(p) = s.design_point {
            chart.draw_series(std::iter::once(Circle::new(p, sz.marker + 2 * sz.px, WHITE.filled())))?;
            chart.draw_series(std::iter::once(Circle::new(p, sz.marker, s.color.filled())))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(band: (f64, f64)) -> LineChart {
        LineChart {
            title: String::new(),
            subtitle: String::new(),
            x_desc: String::new(),
            y_desc: String::new(),
            x_fit: Fit::exact(10.0),
            y_fit: Fit::new(0.1),
            series: vec![Series {
                label: "design".into(),
                points: (0..=10).map(|i| (i as f64, i as f64 / 10.0)).collect(),
                color: style::DESIGN,
                dashed: false,
                design_point: None,
            }],
            bands: vec![Band { label: "target".into(), y: band, x: None, fits: true }],
            zero_lines: true,
        }
    }

    #[test]
    fn a_band_far_off_the_curve_is_clipped_and_the_legend_says_so() {
        // Within reach (10 × the curve's size, here 1, past it): the axis holds the band.
        let (_, y) = chart((-5.0, 9.0)).axes();
        assert!(y.min <= -5.0 && y.max >= 9.0, "{y:?}");
        assert_eq!(chart((-5.0, 9.0)).legend().last().unwrap().label, "target");
        // Far off (a target of ±1e308 aborted the report; ±50 flattens the curve to a line):
        // the curve's axis, the band clipped.
        for far in [(-1e308, 1e308), (-50.0, 50.0), (f64::NEG_INFINITY, f64::INFINITY)] {
            let c = chart(far);
            let (_, y) = c.axes();
            assert!(y.min >= -0.5 && y.max <= 1.5, "{far:?}: {y:?}");
            assert_eq!(c.legend().last().unwrap().label, "target (both edges off the axis)", "{far:?}");
        }
        // One edge near, one far.
        let c = chart((-0.2, 1e9));
        let (_, y) = c.axes();
        assert!(y.min <= -0.2 && y.max <= 1.5, "{y:?}");
        assert_eq!(c.legend().last().unwrap().label, "target (its top off the axis)");
    }
}
