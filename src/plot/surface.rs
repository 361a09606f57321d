//! Heat maps of the seed's kinematic surface over the (λ, rack) grid, with contours and a colour bar.
//!
//! λ (the lower arm angle, absolute, degrees) runs from the pose at full droop to the pose at full
//! bump with a margin, clamped to what the linkage reaches at every rack of the grid; rack runs
//! over the design's rack range.

use super::contour::{self, Segment};
use super::lines::{self, DrawResult, Header, LegendEntry, Swatch};
use super::scale::{self, Axis, Fit};
use super::style::{self, Sizes};
use super::{desc, Chart, PlotError, PlotInput};
use crate::design::Design;
use crate::kinematics::{Corner, PoseError};
use crate::math::{deg, rad};
use crate::sweep::{linspace, travel_lambda_span, Surface, SurfacePoint};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Grid size: λ values × rack values.
pub const GRID: (usize, usize) = (81, 61);

/// The surface of one design on its grid, with its design point (λ₀ in degrees, rack 0).
#[derive(Debug, Clone)]
pub struct SurfaceGrid {
    pub surface: Surface,
    pub lambda0_deg: f64,
    /// Wheel travel (mm) at rack 0 at each λ of the grid; `None` where rack 0 has no pose at
    /// some λ of it.
    pub travel_at_rack0: Option<Vec<f64>>,
}

impl SurfaceGrid {
    pub fn compute(corner: &Corner, design: &Design) -> Result<SurfaceGrid, PoseError> {
        let racks = linspace(design.rack_range().0, design.rack_range().1, GRID.1);
        let racks = if racks.len() < 2 { design.default_rack() } else { racks };
        let (a, b) = travel_lambda_span(design, corner)?;
        let margin = 0.1 * (b - a).max(rad(1.0));
        let (mut lo, mut hi) = (a - margin, b + margin);
        let lambda0 = corner.design_pose().lambda;
        for &r in &racks {
            match corner.lambda_range(r) {
                // Keep a hair inside the edge, where the closed form is still well conditioned.
                Some((rlo, rhi)) => {
                    lo = lo.max(rlo + 1e-6);
                    hi = hi.min(rhi - 1e-6);
                }
                None => return Err(corner.pose(lambda0, r).err().unwrap_or(PoseError::NotFinite { what: "rack" })),
            }
        }
        let lambdas = linspace(deg(lo), deg(hi), GRID.0);
        let surface = Surface::compute(corner, &lambdas, &racks)?;
        let travel_at_rack0 = Surface::compute(corner, &lambdas, &[0.0]).ok().map(|z| z.points().map(|p| p.travel_mm).collect());
        Ok(SurfaceGrid { surface, lambda0_deg: deg(lambda0), travel_at_rack0 })
    }

    /// The values of one quantity, row-major (rack, then λ).
    fn values(&self, get: fn(&SurfacePoint) -> f64) -> Vec<f64> {
        self.surface.points().map(|p| get(&p)).collect()
    }
}

/// A heat map with contours, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub subtitle: String,
    pub x_desc: String,
    pub y_desc: String,
    /// The coloured quantity, with its unit: the colour bar's caption.
    pub value_desc: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// Row-major: `values[j * xs.len() + i]` at `(xs[i], ys[j])`.
    pub values: Vec<f64>,
    /// The colour scale; its ticks are the contour levels.
    pub scale: Axis,
    pub contours: Vec<(f64, Vec<Segment>)>,
    pub design_point: (f64, f64),
    /// The baseline's contours at the same levels and its design point, in the baseline colour.
    pub baseline: Option<(String, Vec<Segment>, (f64, f64))>,
    /// Wheel travel (mm) at rack 0 at each of `xs`, monotonic: the top axis's labels, so λ reads
    /// as the travel it is (issue 25). `None` where rack 0 has no pose or travel turns back.
    pub travel: Option<Vec<f64>>,
    /// Contours drawn over the others in the targets' green, each named in the legend (a target's
    /// bound: the clearance heat maps, [`super::clearance`]).
    pub targets: Vec<(String, Vec<Segment>)>,
}

/// A surface chart's quantity: short name, label, unit, how to read it, the smallest colour span.
type Quantity = (&'static str, &'static str, &'static str, fn(&SurfacePoint) -> f64, f64);

fn quantity(chart: Chart) -> Quantity {
    match chart {
        Chart::SurfaceCamber => ("camber", "Camber", "deg", |p| p.camber_deg, 1.0),
        Chart::SurfaceToe => ("toe", "Toe, toe-in +", "deg", |p| p.toe_deg, 1.0),
        Chart::SurfaceWx => ("W_x", "Wheel centre x", "mm", |p| p.wheel_center.x, 10.0),
        Chart::SurfaceWy => ("W_y", "Wheel centre y", "mm", |p| p.wheel_center.y, 10.0),
        Chart::SurfaceWz => ("W_z", "Wheel centre z", "mm", |p| p.wheel_center.z, 10.0),
        _ => unreachable!("not a surface chart: {chart:?}"),
    }
}

pub(super) fn figure(chart: Chart, input: &PlotInput) -> Result<HeatMap, PlotError> {
    let (short, label, unit, get, min_span) = quantity(chart);
    let g = input.main.surface()?;
    let values = g.values(get);
    let (lo, hi) = scale::extent(values.iter().copied());
    let scale = scale::fit(lo, hi, Fit { min_span, pad: 0.0, intervals: 8 });
    let (xs, ys) = (g.surface.lambdas_deg.clone(), g.surface.racks.clone());
    let levels: Vec<f64> = scale.ticks.iter().copied().filter(|&t| t > lo && t < hi).collect();
    let contours = levels.iter().map(|&l| (l, contour::segments(&xs, &ys, &values, l))).collect();
    let baseline = match &input.baseline {
        Some(b) if chart.not_applicable(&b.design).is_none() => {
            let bg = b.surface()?;
            let bv = bg.values(get);
            let segs = levels.iter().flat_map(|&l| contour::segments(&bg.surface.lambdas_deg, &bg.surface.racks, &bv, l)).collect();
            Some((b.design.name.clone(), segs, (bg.lambda0_deg, 0.0)))
        }
        _ => None,
    };
    let who = match &baseline {
        Some((name, ..)) => format!("{} vs baseline {name}", input.main.design.name),
        None => input.main.design.name.clone(),
    };
    Ok(HeatMap {
        title: format!("Kinematic surface: {short} over (λ, rack)"),
        subtitle: format!("{who} · contour every {} {unit} · ● design position", scale::label(scale.step, scale.decimals)),
        x_desc: "Lower arm angle λ [deg]".into(),
        y_desc: "Rack travel, +y [mm]".into(),
        value_desc: desc(label, unit),
        xs,
        ys,
        values,
        scale,
        contours,
        design_point: (g.lambda0_deg, 0.0),
        baseline,
        travel: g.travel_at_rack0.clone().filter(|t| monotonic(t)),
        targets: Vec::new(),
    })
}

/// Whether `v` (two values or more, all finite) strictly rises or strictly falls.
fn monotonic(v: &[f64]) -> bool {
    v.len() >= 2 && v.iter().all(|x| x.is_finite()) && (v.windows(2).all(|w| w[1] > w[0]) || v.windows(2).all(|w| w[1] < w[0]))
}

/// The x (λ) at which `travel` (monotonic, at each of `xs`) takes `t`, linear between grid
/// points; `None` outside its range.
fn lambda_at(xs: &[f64], travel: &[f64], t: f64) -> Option<f64> {
    (0..xs.len() - 1).find_map(|i| {
        let (a, b) = (travel[i], travel[i + 1]);
        let f = (t - a) / (b - a);
        (0.0..=1.0).contains(&f).then(|| xs[i] + f * (xs[i + 1] - xs[i]))
    })
}

/// The top axis: wheel travel at rack 0, its ticks at round travels placed at their λ.
pub fn travel_ticks(h: &HeatMap) -> Vec<(f64, String)> {
    let Some(travel) = &h.travel else { return Vec::new() };
    let (lo, hi) = scale::extent(travel.iter().copied());
    let step = scale::nice_step(hi - lo, 6);
    let decimals = scale::decimals_for(step);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * step })
        .filter_map(|t| Some((lambda_at(&h.xs, travel, t)?, scale::label(t, decimals))))
        .collect()
}

/// The caption of the top axis.
pub const TRAVEL_DESC: &str = "Wheel travel at rack 0, bump + [mm]";

/// The colour of `t` in 0..1: the renders' viridis (`scene::colormap`).
fn colormap(t: f64) -> RGBColor {
    let [r, g, b] = colour(t);
    RGBColor(r, g, b)
}

/// The heat maps' colour at `t` in 0 ..= 1 of the colour scale (viridis, 8-bit).
pub fn colour(t: f64) -> [u8; 3] {
    crate::scene::colormap_rgb8(t)
}

/// The heat maps' colour map as their palette PNG keeps it.
pub fn ramp() -> crate::picture::palette::Ramp {
    crate::picture::palette::Ramp::sample(colour, crate::picture::palette::RAMP_ENTRIES)
}

/// An axis over exactly `lo ..= hi` (a grid's extent), ticks at round values inside it.
fn axis_within(lo: f64, hi: f64) -> Axis {
    let step = scale::nice_step(hi - lo, 6);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let ticks = (first..=last).map(|k| k as f64 * step).map(|v| if v == 0.0 { 0.0 } else { v }).collect();
    Axis { min: lo, max: hi, step, ticks, decimals: scale::decimals_for(step) }
}

/// Bilinear interpolation of the grid at (x, y) (clamped to the grid).
fn sample(h: &HeatMap, x: f64, y: f64) -> f64 {
    let (nx, ny) = (h.xs.len(), h.ys.len());
    let fx = ((x - h.xs[0]) / (h.xs[nx - 1] - h.xs[0]) * (nx - 1) as f64).clamp(0.0, (nx - 1) as f64);
    let fy = ((y - h.ys[0]) / (h.ys[ny - 1] - h.ys[0]) * (ny - 1) as f64).clamp(0.0, (ny - 1) as f64);
    let (i, j) = ((fx.floor() as usize).min(nx - 2), (fy.floor() as usize).min(ny - 2));
    let (u, v) = (fx - i as f64, fy - j as f64);
    let z = |i: usize, j: usize| h.values[j * nx + i];
    (1.0 - v) * ((1.0 - u) * z(i, j) + u * z(i + 1, j)) + v * ((1.0 - u) * z(i, j + 1) + u * z(i + 1, j + 1))
}

/// Draws a heat map filling `root`. `bitmap`: fill pixel by pixel (smooth); otherwise one
/// rectangle per grid cell (compact SVG).
pub fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, h: &HeatMap, sz: &Sizes, bitmap: bool) -> DrawResult<(), DB> {
    root.fill(&style::BACKGROUND)?;
    let mut legend = Vec::new();
    if let Some((name, ..)) = &h.baseline {
        legend.push(LegendEntry {
            label: "contours and ● of this design".into(),
            swatch: Swatch::Line { color: style::CONTOUR, dashed: false },
        });
        legend.push(LegendEntry {
            label: format!("contours and ● of baseline {name}"),
            swatch: Swatch::Line { color: style::BASELINE, dashed: false },
        });
    }
    for (label, _) in &h.targets {
        legend.push(LegendEntry { label: label.clone(), swatch: Swatch::Line { color: style::TARGET_EDGE, dashed: false } });
    }
    let header = Header { title: h.title.clone(), subtitle: h.subtitle.clone(), legend };
    let area = lines::draw_header(root, &header, sz)?;
    let (w, _) = area.dim_in_pixel();
    let bar_w = (sz.tick * 7.5) as u32;
    let (plot_area, bar_area) = area.split_horizontally(w.saturating_sub(bar_w));
    let (xa, ya) = (axis_within(h.xs[0], h.xs[h.xs.len() - 1]), axis_within(h.ys[0], h.ys[h.ys.len() - 1]));
    let (x_area, y_area) = lines::label_areas(sz, &ya, root);
    let font = |s: f64| (style::FAMILY, s).into_font().color(&style::TEXT);
    // Room above the plot for the travel axis: its tick labels and its caption.
    let top = if h.travel.is_some() { top_axis_height(sz) } else { 0 };
    let mut builder = lines::plot_builder(&plot_area, sz, sz.tick * 0.8, (x_area, y_area));
    builder.margin_top((sz.tick * 0.6) as u32 + top);
    let mut chart = builder.build_cartesian_2d(scale::Ticked::from(&xa), scale::Ticked::from(&ya))?;
    let norm = |v: f64| (v - h.scale.min) / (h.scale.max - h.scale.min);
    // The fill first, then the mesh's ticks and labels over it.
    if bitmap {
        let (px, py) = chart.plotting_area().get_pixel_range();
        // The field is smooth: one sample per final pixel (a block of `sz.px` drawing pixels).
        let k = sz.px.max(1) as i32;
        for y in py.clone().step_by(k as usize) {
            let dy = ya.max - (y - py.start) as f64 / (py.end - py.start - 1).max(1) as f64 * (ya.max - ya.min);
            for x in px.clone().step_by(k as usize) {
                let dx = xa.min + (x - px.start) as f64 / (px.end - px.start - 1).max(1) as f64 * (xa.max - xa.min);
                let c = colormap(norm(sample(h, dx, dy)));
                for yy in y..(y + k).min(py.end) {
                    for xx in x..(x + k).min(px.end) {
                        root.draw_pixel((xx, yy), &c)?;
                    }
                }
            }
        }
    } else {
        let nx = h.xs.len();
        let edges = |v: &[f64], k: usize| {
            let a = if k == 0 { v[0] } else { 0.5 * (v[k - 1] + v[k]) };
            let b = if k + 1 == v.len() { v[k] } else { 0.5 * (v[k] + v[k + 1]) };
            (a, b)
        };
        chart.draw_series((0..h.ys.len()).flat_map(|j| {
            (0..nx).map(move |i| {
                let (x0, x1) = edges(&h.xs, i);
                let (y0, y1) = edges(&h.ys, j);
                Rectangle::new([(x0, y0), (x1, y1)], colormap(norm(h.values[j * nx + i])).filled())
            })
        }))?;
    }
    let xfmt = |v: &f64| scale::label(*v, xa.decimals);
    let yfmt = |v: &f64| scale::label(*v, ya.decimals);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xa.ticks.len() + 1)
        .y_labels(ya.ticks.len() + 1)
        .axis_style(style::AXIS.stroke_width(sz.px))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(font(sz.tick))
        .axis_desc_style(font(sz.axis_desc))
        .x_desc(h.x_desc.clone())
        .y_desc(h.y_desc.clone())
        .draw()?;

    if h.travel.is_some() {
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        let axis = style::AXIS.stroke_width(sz.px);
        let (x0, y0) = chart.backend_coord(&(xa.min, ya.max));
        let (x1, _) = chart.backend_coord(&(xa.max, ya.max));
        root.draw(&PathElement::new(vec![(x0, y0), (x1, y0)], axis))?;
        let tick_len = (sz.tick * 0.35) as i32;
        let label = font(sz.tick).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (lambda, text) in travel_ticks(h) {
            let (x, _) = chart.backend_coord(&(lambda, ya.max));
            root.draw(&PathElement::new(vec![(x, y0), (x, y0 - tick_len)], axis))?;
            root.draw(&Text::new(text, (x, y0 - tick_len - sz.px as i32), label.clone()))?;
        }
        let caption = font(sz.axis_desc).pos(Pos::new(HPos::Center, VPos::Bottom));
        let cy = y0 - tick_len - (sz.tick * 1.25) as i32;
        root.draw(&Text::new(TRAVEL_DESC, ((x0 + x1) / 2, cy), caption))?;
    }

    let inside = |p: (f64, f64)| p.0 >= xa.min && p.0 <= xa.max && p.1 >= ya.min && p.1 <= ya.max;
    // Contours: dark over the light half of the map, white over the dark half; 2 px, because
    // plotters anti-aliases 1 px lines per segment and short segments then look dashed.
    for (level, segs) in &h.contours {
        let color = if norm(*level) > 0.45 { style::CONTOUR } else { WHITE };
        chart.draw_series(segs.iter().map(|&(a, b)| PathElement::new(vec![a, b], color.stroke_width(2 * sz.px))))?;
    }
    for (_, segs) in &h.targets {
        let st = style::TARGET_EDGE.stroke_width(3 * sz.px);
        chart.draw_series(segs.iter().map(|&(a, b)| PathElement::new(vec![a, b], st)))?;
    }
    if let Some((_, segs, dp)) = &h.baseline {
        let st = style::BASELINE.stroke_width(2 * sz.px);
        chart.draw_series(segs.iter().filter(|s| inside(s.0) && inside(s.1)).map(|&(a, b)| PathElement::new(vec![a, b], st)))?;
        if inside(*dp) {
            chart.draw_series(std::iter::once(Circle::new(*dp, sz.marker + 2 * sz.px, WHITE.filled())))?;
            chart.draw_series(std::iter::once(Circle::new(*dp, sz.marker, style::BASELINE.filled())))?;
        }
    }
    chart.draw_series(std::iter::once(Circle::new(h.design_point, sz.marker + 2 * sz.px, WHITE.filled())))?;
    chart.draw_series(std::iter::once(Circle::new(h.design_point, sz.marker, style::DESIGN.filled())))?;

    draw_colour_bar(&bar_area, h, sz, x_area, top)
}

/// The height of the travel axis above a heat map's plot, drawing px: tick marks, their labels
/// and the caption.
fn top_axis_height(sz: &Sizes) -> u32 {
    (sz.tick * 0.35 + sz.tick * 1.25 + sz.axis_desc * 1.3) as u32
}

/// The colour bar at the right: the scale's range, ticks at the contour levels, the caption
/// running up its left side.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    h: &HeatMap,
    sz: &Sizes,
    x_area: u32,
    top: u32,
) -> DrawResult<(), DB> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let s = &h.scale;
    let font = (style::FAMILY, sz.tick).into_font().color(&style::TEXT);
    let cap_w = (sz.axis_desc * 1.8) as u32;
    let (cap, rest) = area.split_horizontally(cap_w);
    let mut bar = ChartBuilder::on(&rest)
        .margin_top((sz.tick * 0.6) as u32 + top)
        .margin_bottom((sz.tick * 0.4) as u32 + x_area)
        .y_label_area_size(0)
        .right_y_label_area_size((sz.tick * 4.2) as u32)
        .build_cartesian_2d(0.0..1.0, scale::Ticked::from(s))?;
    let n = 200;
    bar.draw_series((0..n).map(|k| {
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (v0, v1) = (s.min + a * (s.max - s.min), s.min + b * (s.max - s.min));
        Rectangle::new([(0.0, v0), (1.0, v1)], colormap(0.5 * (a + b)).filled())
    }))?;
    let fmt = |v: &f64| scale::label(*v, s.decimals);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(s.ticks.len() + 1)
        .y_label_formatter(&fmt)
        .label_style(font.clone())
        .axis_style(style::AXIS.stroke_width(sz.px))
        .draw()?;
    // Level marks across the bar, matching the contour lines.
    for (level, _) in &h.contours {
        bar.draw_series(std::iter::once(PathElement::new(vec![(0.0, *level), (1.0, *level)], style::CONTOUR.stroke_width(sz.px))))?;
    }
    let (_, py) = bar.plotting_area().get_pixel_range();
    let cy = (py.start + py.end) / 2 - cap.get_base_pixel().1;
    let caption = (style::FAMILY, sz.axis_desc)
        .into_font()
        .color(&style::TEXT)
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Center));
    cap.draw(&Text::new(h.value_desc.clone(), (cap_w as i32 / 2, cy), caption))?;
    Ok(())
}
