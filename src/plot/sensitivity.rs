//! "What moves what" (docs/sensitivity.md): a heat map of |d quantity / d coordinate| with one column per
//! quantity and one row per coordinate (point and axis, in file order), each column normalised by
//! its largest entry, so the strongest levers of every quantity read as the darkest cells.

use super::style::{self, Sizes};
use super::PlotError;
use crate::kinematics::sensitivity::Sensitivity;
use crate::math::Real;
use image::RgbImage;
use plotters::prelude::*;

/// Cell colour for a normalised magnitude 0…1 (at [`colour`] of its square root, so the small
/// levers still show); empty cells (a move that breaks the linkage) grey.
fn shade(v: Option<Real>) -> RGBColor {
    match v {
        None => RGBColor(200, 200, 200),
        Some(v) => {
            let [r, g, b] = colour(v.clamp(0.0, 1.0).sqrt());
            RGBColor(r, g, b)
        }
    }
}

/// The map's colour scale at `t` in 0 ..= 1: white to the palette's blue.
pub fn colour(t: f64) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = style::DESIGN.rgb();
    let mix = |c: u8| (255.0 + (c as Real - 255.0) * t).round() as u8;
    [mix(r), mix(g), mix(b)]
}

/// The map's colour scale as its palette PNG keeps it.
pub fn ramp() -> crate::picture::palette::Ramp {
    crate::picture::palette::Ramp::sample(colour, crate::picture::palette::RAMP_ENTRIES)
}

/// The colour scale's ticks: these fractions of a column's largest, drawn at [`colour`] of their
/// square roots.
pub const SCALE_TICKS: [Real; 5] = [0.0, 0.1, 0.25, 0.5, 1.0];

/// Height of the colour scale's row under the subtitle, px (its bar and its tick labels).
pub fn scale_row(s: &Sizes) -> i32 {
    (s.tick * 1.6) as i32
}

/// The heat map as an RGB image of `size` px. `labels` are the quantities' short names, in the
/// order of `rows`' quantities.
pub fn heat_map(rows: &[Sensitivity], size: (u32, u32)) -> Result<RgbImage, PlotError> {
    heat_map_with(rows, size, Sizes::for_chart(size.0, size.1))
}

/// The heat map's rows: the coordinates `rows` cover, labelled, in order of first appearance.
pub fn coordinates(rows: &[Sensitivity]) -> Vec<String> {
    let mut coords: Vec<String> = Vec::new();
    for r in rows {
        let label = r.coordinate.label();
        if !coords.contains(&label) {
            coords.push(label);
        }
    }
    coords
}

/// [`heat_map`] with the type sizes `s` (the report's: sized for the slot the page shows it in).
pub fn heat_map_with(rows: &[Sensitivity], size: (u32, u32), s: Sizes) -> Result<RgbImage, PlotError> {
    style::ensure_font();
    let err = |e: &dyn std::fmt::Display| PlotError::Draw { chart: "what-moves-what", message: e.to_string() };
    let mut quantities: Vec<&'static str> = Vec::new();
    for r in rows {
        if !quantities.contains(&r.quantity.name) {
            quantities.push(r.quantity.name);
        }
    }
    let coords = coordinates(rows);
    if quantities.is_empty() {
        return Err(err(&"no sensitivities to draw"));
    }
    let scale: Vec<Real> = quantities
        .iter()
        .map(|q| rows.iter().filter(|r| r.quantity.name == *q).filter_map(|r| r.per_mm).map(Real::abs).fold(0.0, Real::max))
        .collect();
    let (w, h) = size;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        // Glyphs placed as the font says (plotters' own text drops the side bearings: "lo wer").
        let root = super::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
        root.fill(&style::BACKGROUND).map_err(|e| err(&e))?;
        let font = |px: f64| (style::FAMILY, px).into_font().color(&style::TEXT);
        let title_h = (s.title * 2.4) as i32;
        // Two lines, so the title fits the page's 520 px slot.
        root.draw(&Text::new("What moves what: |d quantity / d coordinate|", (12, 8), font(s.title * 0.8))).map_err(|e| err(&e))?;
        let second = font(s.subtitle).color(&style::SUBTLE_TEXT);
        let sub_y = 10 + (s.title * 0.95) as i32;
        root.draw(&Text::new("each column scaled to its largest:", (12, sub_y), second)).map_err(|e| err(&e))?;
        // The colour scale, right of the subtitle: the bar at the subtitle's height, its tick
        // labels under it.
        let (bx0, bx1) = (w as i32 - 12 - (s.tick * 13.0) as i32, w as i32 - 12 - (s.tick * 0.8) as i32);
        let (by0, by1) = (sub_y + 2, sub_y + (s.subtitle * 0.8) as i32);
        // Two pixels wide each (a one-pixel filled rectangle draws nothing), the next over it.
        for x in bx0..bx1 {
            let t = (x - bx0) as f64 / (bx1 - bx0 - 1) as f64;
            let [r, g, b] = colour(t);
            root.draw(&Rectangle::new([(x, by0), (x + 1, by1)], RGBColor(r, g, b).filled())).map_err(|e| err(&e))?;
        }
        root.draw(&Rectangle::new([(bx0 - 1, by0 - 1), (bx1, by1 + 1)], style::AXIS.stroke_width(1))).map_err(|e| err(&e))?;
        let label = font(s.tick * 0.72).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
        for v in SCALE_TICKS {
            let x = bx0 + (v.sqrt() * (bx1 - bx0 - 1) as f64).round() as i32;
            root.draw(&PathElement::new(vec![(x, by1 + 1), (x, by1 + 4)], style::AXIS.stroke_width(1))).map_err(|e| err(&e))?;
            root.draw(&Text::new(crate::format::shortest(v), (x, by1 + 5), label.clone())).map_err(|e| err(&e))?;
        }
        let left = (s.tick * 11.0) as i32;
        let top = title_h + scale_row(&s) + (s.tick * 9.0) as i32;
        let (cw, ch) =
            (((w as i32 - left - 12) / quantities.len() as i32).max(4), ((h as i32 - top - 8) / coords.len().max(1) as i32).max(2));
        // Column heads, rotated: the quantity names.
        for (j, q) in quantities.iter().enumerate() {
            let x = left + j as i32 * cw + cw / 2;
            let style = font(s.tick * 0.75).transform(FontTransform::Rotate270);
            root.draw(&Text::new(q.to_string(), (x - (s.tick * 0.4) as i32, top - 4), style)).map_err(|e| err(&e))?;
        }
        let tick = (s.tick * 0.72).min(ch as f64 * 0.95);
        for (i, c) in coords.iter().enumerate() {
            let y = top + i as i32 * ch;
            root.draw(&Text::new(c.clone(), (6, y + (ch - tick as i32) / 2), font(tick))).map_err(|e| err(&e))?;
            for (j, q) in quantities.iter().enumerate() {
                let v = rows.iter().find(|r| r.quantity.name == *q && r.coordinate.label() == *c).and_then(|r| r.per_mm);
                let n = v.map(|v| if scale[j] > 0.0 { v.abs() / scale[j] } else { 0.0 });
                let x = left + j as i32 * cw;
                root.draw(&Rectangle::new([(x, y), (x + cw - 1, y + ch - 1)], shade(n).filled())).map_err(|e| err(&e))?;
            }
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(RgbImage::from_raw(w, h, buf).expect("buffer sized w × h × 3"))
}
