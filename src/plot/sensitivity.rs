//! "What moves what" (docs/sensitivity.md): a heat map of |d quantity / d coordinate| with one column per
//! quantity and one row per coordinate (point and axis, in file order), each column normalised by
//! its largest entry, so the strongest levers of every quantity read as the darkest cells.

use super::style::{self, Sizes};
use super::PlotError;
use crate::kinematics::sensitivity::Sensitivity;
use crate::math::Real;
use image::RgbImage;
use plotters::prelude::*;

/// Cell colour for a normalised magnitude 0…1: white to the palette's blue; empty cells grey.
fn shade(v: Option<Real>) -> RGBColor {
    match v {
        None => RGBColor(200, 200, 200),
        Some(v) => {
            let t = v.clamp(0.0, 1.0).sqrt();
            let (r, g, b) = style::DESIGN.rgb();
            let mix = |c: u8| (255.0 + (c as Real - 255.0) * t).round() as u8;
            RGBColor(mix(r), mix(g), mix(b))
        }
    }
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
        root.draw(&Text::new("each column scaled to its largest", (12, 10 + (s.title * 0.95) as i32), second)).map_err(|e| err(&e))?;
        let left = (s.tick * 11.0) as i32;
        let top = title_h + (s.tick * 9.0) as i32;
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
