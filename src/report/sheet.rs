//! `report.png`: the one-page sheet a reviewer hands around the table. A4 portrait at 150 dpi:
//! the title block and the targets' verdict, the iso view beside the targets and key metrics (at
//! full droop, design and full bump, and at the rack's ends), four charts, then the loads' worst
//! case and the inputs in brief. Text is drawn with plotters in the charts' embedded font, so the sheet has the same
//! pixels on every machine; the pictures are pasted in after.

use super::{display, fixed, range_text, Analysis, ReportError, KEY_METRICS, VERSION};
use crate::format::span;
use crate::plot::style;
use image::RgbImage;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The sheet, px: A4 (210 × 297 mm) at 150 dpi.
pub const SIZE: (u32, u32) = (1240, 1754);
/// The sheet's resolution, px a metre, as its PNG stores it (pHYs): 150 dpi, so the sheet prints at
/// A4 size (1240 px / 5906 px/m = 209.96 mm).
pub const PX_PER_METRE: u32 = 5906;

/// `png` with its resolution stored: a pHYs chunk of [`PX_PER_METRE`] after IHDR (a PNG that has
/// one already keeps its own).
pub fn with_resolution(png: &[u8]) -> Vec<u8> {
    // The signature (8 bytes), then IHDR: length, type, 13 bytes, CRC.
    const AFTER_IHDR: usize = 8 + 4 + 4 + 13 + 4;
    if png.len() < AFTER_IHDR || chunk_types(png).any(|t| t == b"pHYs") {
        return png.to_vec();
    }
    let mut body = Vec::with_capacity(4 + 9);
    body.extend_from_slice(b"pHYs");
    body.extend_from_slice(&PX_PER_METRE.to_be_bytes());
    body.extend_from_slice(&PX_PER_METRE.to_be_bytes());
    body.push(1); // the unit: the metre
    let mut out = Vec::with_capacity(png.len() + 21);
    out.extend_from_slice(&png[..AFTER_IHDR]);
    out.extend_from_slice(&9u32.to_be_bytes());
    out.extend_from_slice(&body);
    out.extend_from_slice(&crc32fast::hash(&body).to_be_bytes());
    out.extend_from_slice(&png[AFTER_IHDR..]);
    out
}
const MARGIN: i32 = 36;
/// The iso view on the sheet, px.
pub const ISO_SIZE: (u32, u32) = (470, 420);
/// Each of the four charts, px (two columns, two rows).
pub const CHART_SIZE: (u32, u32) = (576, 370);
const TITLE_H: i32 = 104;
const GAP: i32 = 16;
const ROW: i32 = 19;

/// The sheets' colours (the car's sheet too): a met and a missed target, rules and table stripes.
pub(crate) const PASS: RGBColor = RGBColor(0, 122, 77);
pub(crate) const FAIL: RGBColor = RGBColor(190, 30, 30);
pub(crate) const RULE: RGBColor = RGBColor(200, 200, 200);
pub(crate) const STRIPE: RGBColor = RGBColor(244, 245, 247);

pub(crate) type Area<'a> = DrawingArea<crate::plot::text::GlyphText<BitMapBackend<'a>>, plotters::coord::Shift>;

/// A drawing error of the sheet, as text (the backend's error types differ by backend).
pub(crate) type Drawn = Result<(), String>;

/// The types of `png`'s chunks, in file order.
pub fn chunk_types(png: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut at = 8;
    std::iter::from_fn(move || {
        let len = u32::from_be_bytes(png.get(at..at + 4)?.try_into().ok()?) as usize;
        let kind = png.get(at + 4..at + 8)?;
        at += 12 + len;
        Some(kind)
    })
}

/// Text in the sheet's font with its top at `y` (the car's sheet draws with it too).
pub(crate) fn text(root: &Area, s: &str, x: i32, y: i32, size: f64, color: RGBColor, h: HPos) -> Drawn {
    text_in(root, style::FAMILY, s, x, y, size, color, h)
}

/// [`text`] in the font `family` (a family plotters does not know is an error, not a blank).
#[allow(clippy::too_many_arguments)]
fn text_in(root: &Area, family: &str, s: &str, x: i32, y: i32, size: f64, color: RGBColor, h: HPos) -> Drawn {
    // A glyph the font lacks is skipped; anything else that fails is reported, never swallowed.
    let style = TextStyle::from((family, size).into_font()).color(&color).pos(Pos::new(h, VPos::Top));
    root.draw_text(s, &style, (x, y)).map_err(|e| format!("text {s:?}: {e}"))
}

pub(crate) fn rect(root: &Area, x0: i32, y0: i32, x1: i32, y1: i32, color: RGBColor) -> Drawn {
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], color.filled())).map_err(|e| format!("a rectangle: {e}"))
}

/// Shortens `s` to `max` characters with an ellipsis.
pub(crate) fn clip(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(max.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// Composes the sheet from the analysis, the iso view (`None`: renders were skipped) and up to six
/// charts of [`CHART_SIZE`]. A failure to draw (text the font cannot lay out, say) is an error,
/// not a sheet with a blank where the text was.
pub fn compose(main: &Analysis, baseline: Option<&Analysis>, iso: Option<&RgbImage>, charts: &[RgbImage]) -> Result<RgbImage, ReportError> {
    compose_laid_out(main, baseline, iso, charts).map(|(img, _)| img)
}

/// The targets' and key metrics' headings and the gap between them, px: what the two tables
/// beside the iso view take besides their rows.
const TABLES_HEAD: i32 = 26 + 10 + 26 + ROW;

/// The lines the targets table may take of the `lines` rows beside the iso view (its "+ N more"
/// line included): what the key metrics leave, at least three and at most seven (issue 25:
/// road-front's fourteen metrics ran under the charts, the last three hidden by them).
fn target_lines(main: &Analysis, lines: usize) -> usize {
    let metrics = KEY_METRICS.iter().filter(|&&k| main.quantity(k).is_some()).count();
    lines.saturating_sub(metrics).clamp(3, 7)
}

/// Where the sheet's key-metric table ended, and where the charts begin, px.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub metrics_bottom: i32,
    /// How many of the key metrics the table shows (the rest: "+ N more in index.html").
    pub metrics_shown: usize,
    pub charts_top: i32,
}

/// [`compose`], and its [`Layout`] (a test holds the key metrics above the charts).
pub fn compose_laid_out(
    main: &Analysis,
    baseline: Option<&Analysis>,
    iso: Option<&RgbImage>,
    charts: &[RgbImage],
) -> Result<(RgbImage, Layout), ReportError> {
    style::ensure_font();
    let (w, h) = SIZE;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    let right = w as i32 - MARGIN;
    let row2 = MARGIN + TITLE_H + GAP;
    let charts_top = row2 + ISO_SIZE.1 as i32 + GAP;
    let mut layout = Layout { metrics_bottom: 0, metrics_shown: 0, charts_top };
    let drawn = (|| -> Drawn {
        let root = crate::plot::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
        title_block(&root, main, baseline, right)?;
        if iso.is_none() {
            rect(&root, MARGIN, row2, MARGIN + ISO_SIZE.0 as i32, row2 + ISO_SIZE.1 as i32, STRIPE)?;
            let cx = MARGIN + ISO_SIZE.0 as i32 / 2;
            text(&root, "3D views not rendered", cx, row2 + 190, 18.0, style::SUBTLE_TEXT, HPos::Center)?;
            text(&root, "(report made with --no-3d)", cx, row2 + 216, 14.0, style::SUBTLE_TEXT, HPos::Center)?;
        }
        let x = MARGIN + ISO_SIZE.0 as i32 + 24;
        let lines = ((charts_top - 4 - row2 - TABLES_HEAD) / ROW) as usize;
        let y = targets_table(&root, main, x, row2, right, target_lines(main, lines))?;
        (layout.metrics_bottom, layout.metrics_shown) = metrics_table(&root, main, baseline, x, y + 10, right, charts_top - 4)?;
        let mut y = charts_top + 2 * (CHART_SIZE.1 as i32 + 8);
        if !main.loads.is_empty() {
            y = loads_table(&root, main, MARGIN, y, right)? + GAP;
        }
        inputs_block(&root, main, MARGIN, y, right)?;
        root.present().map_err(|e| e.to_string())
    })();
    drawn.map_err(|message| ReportError::Encode { what: "report.png".into(), message: format!("drawing the sheet: {message}") })?;
    let mut img = RgbImage::from_raw(w, h, buf).expect("buffer sized w × h × 3");
    if let Some(iso) = iso {
        image::imageops::replace(&mut img, iso, MARGIN as i64, row2 as i64);
    }
    for (i, c) in charts.iter().take(chart_slots(main)).enumerate() {
        let col = (i % 2) as i64;
        let row = (i / 2) as i64;
        let x = MARGIN as i64 + col * (CHART_SIZE.0 as i64 + GAP as i64);
        let y = charts_top as i64 + row * (CHART_SIZE.1 as i64 + 8);
        image::imageops::replace(&mut img, c, x, y);
    }
    Ok((img, layout))
}

/// How many charts the sheet has room for: four, the third row holding the inputs in brief (and
/// the loads' worst case, when the design has load cases).
pub fn chart_slots(_main: &Analysis) -> usize {
    4
}

/// Lines of the inputs' block in each of its three columns.
const INPUT_ROW: i32 = 16;

/// The design file's values in brief ([`super::inputs::brief`]), in three columns; every one of
/// them with its line is in index.html's Inputs section.
fn inputs_block(root: &Area, main: &Analysis, x: i32, y: i32, right: i32) -> Drawn {
    text(
        root,
        "Inputs: every value the design file gave (mm, deg; each with its line in index.html)",
        x,
        y,
        17.0,
        style::TEXT,
        HPos::Left,
    )?;
    let lines = super::inputs::brief(&main.inputs);
    let per_column = lines.len().div_ceil(3).max(1);
    let width = (right - x) / 3;
    for (i, line) in lines.iter().enumerate() {
        let (col, row) = ((i / per_column) as i32, (i % per_column) as i32);
        let cy = y + 26 + row * INPUT_ROW;
        text(root, &clip(line, super::inputs::BRIEF_WIDTH + 4), x + col * width, cy, 12.0, style::TEXT, HPos::Left)?;
    }
    Ok(())
}

/// The loads' worst case over every case (docs/loads.md), in the third row: each member's largest
/// tension and compression on the left, each chassis point's largest force on the right; returns
/// the y below it.
fn loads_table(root: &Area, main: &Analysis, x: i32, y: i32, right: i32) -> Result<i32, String> {
    use super::loads::{member_label, newtons, worst_members, worst_pickups};
    let mid = x + (right - x) / 2;
    text(root, "Loads: worst over every case (N; tension +, compression −)", x, y, 17.0, style::TEXT, HPos::Left)?;
    let cases: Vec<&str> = main.loads.iter().map(|c| c.case.as_str()).collect();
    text(root, &clip(&format!("cases: {}", cases.join(", ")), 60), right, y + 3, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
    let y = y + 28;
    let cell = |v: &Option<(f64, String)>| v.as_ref().map_or("—".to_string(), |(f, c)| clip(&format!("{} {c}", newtons(*f)), 22));
    let (c1, c2) = (mid - 190, mid - 16);
    text(root, "largest tension", c1, y, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
    text(root, "largest compression", c2, y, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
    let mut row = y + ROW;
    for (i, w) in worst_members(&main.loads).iter().enumerate() {
        if i % 2 == 0 {
            rect(root, x - 4, row - 2, mid - 10, row + ROW - 3, STRIPE)?;
        }
        text(root, member_label(w.name), x, row, 13.0, style::TEXT, HPos::Left)?;
        text(root, &cell(&w.tension), c1, row, 13.0, style::TEXT, HPos::Right)?;
        text(root, &cell(&w.compression), c2, row, 13.0, style::TEXT, HPos::Right)?;
        row += ROW;
    }
    let c3 = right;
    text(root, "largest force at the chassis", c3, y, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
    let mut row = y + ROW;
    for (i, (name, f, case)) in worst_pickups(&main.loads).iter().enumerate() {
        if i % 2 == 0 {
            rect(root, mid + 6, row - 2, right + 2, row + ROW - 3, STRIPE)?;
        }
        text(root, name, mid + 10, row, 13.0, style::TEXT, HPos::Left)?;
        text(root, &clip(&format!("{} {case}", newtons(*f)), 28), c3, row, 13.0, style::TEXT, HPos::Right)?;
        row += ROW;
    }
    let members = y + ROW * (1 + worst_members(&main.loads).len() as i32);
    Ok(row.max(members))
}

fn title_block(root: &Area, main: &Analysis, baseline: Option<&Analysis>, right: i32) -> Drawn {
    let id = &main.identity;
    let (met, total) = (main.targets_met(), main.targets.len());
    let (verdict, color) = match total {
        0 => ("no targets".to_string(), style::SUBTLE_TEXT),
        _ if met == total => (format!("{met} of {total} targets met"), PASS),
        _ => (format!("{met} of {total} targets met"), FAIL),
    };
    // The verdict box, top right.
    let bw = 300;
    rect(root, right - bw, MARGIN, right, MARGIN + 50, color)?;
    text(root, &verdict, right - bw / 2, MARGIN + 13, 22.0, RGBColor(255, 255, 255), HPos::Center)?;

    text(root, &clip(&id.name, 44), MARGIN, MARGIN - 2, 32.0, style::TEXT, HPos::Left)?;
    let line = format!("{}  ·  {} axle  ·  wishbone {VERSION}", id.file, id.axle.as_str());
    text(root, &clip(&line, 96), MARGIN, MARGIN + 42, 15.0, style::SUBTLE_TEXT, HPos::Left)?;
    text(root, &format!("sha256 {}", id.sha256), MARGIN, MARGIN + 62, 13.0, style::SUBTLE_TEXT, HPos::Left)?;
    if let Some(b) = baseline {
        let line = format!("baseline: {} ({}, sha256 {}…)", b.identity.name, b.identity.file, &b.identity.sha256[..12]);
        text(root, &clip(&line, 110), MARGIN, MARGIN + 81, 13.0, style::BASELINE, HPos::Left)?;
    }
    rect(root, MARGIN, MARGIN + TITLE_H - 2, right, MARGIN + TITLE_H, RULE)
}

/// The targets, failures first, in at most `max_lines` lines; returns the y below the table.
fn targets_table(root: &Area, main: &Analysis, x: i32, y: i32, right: i32, max_lines: usize) -> Result<i32, String> {
    text(root, "Targets", x, y, 17.0, style::TEXT, HPos::Left)?;
    let mut y = y + 26;
    if main.targets.is_empty() {
        text(root, "The design sets no targets.", x, y, 13.0, style::SUBTLE_TEXT, HPos::Left)?;
        return Ok(y + ROW);
    }
    let sorted = main.targets_failures_first();
    let rows = if sorted.len() <= max_lines { sorted.len() } else { max_lines.saturating_sub(1) };
    for t in sorted.iter().take(rows) {
        let (label, unit) = (t.target.measure.label(), t.target.measure.unit());
        let (mark, color) = if t.pass { ("PASS", PASS) } else { ("FAIL", FAIL) };
        rect(root, x, y - 1, x + 44, y + ROW - 3, color)?;
        text(root, mark, x + 22, y + 1, 12.0, RGBColor(255, 255, 255), HPos::Center)?;
        text(root, &clip(&format!("{label} {}", t.target.scope.text()), 34), x + 52, y + 1, 13.0, style::TEXT, HPos::Left)?;
        let value = if !t.min.is_finite() { "no value".to_string() } else { span(t.min, t.max, |v| fixed(v, unit)) };
        text(root, &value, right - 170, y + 1, 13.0, color, HPos::Right)?;
        text(root, &format!("in {}", range_text(t)), right - 160, y + 1, 12.0, style::SUBTLE_TEXT, HPos::Left)?;
        y += ROW;
    }
    if sorted.len() > rows {
        text(root, &format!("+ {} more in index.html", sorted.len() - rows), x + 52, y + 1, 12.0, style::SUBTLE_TEXT, HPos::Left)?;
        y += ROW;
    }
    Ok(y)
}

/// The key-metric table as the sheet writes it: the column heads and, per row, the label and the
/// cells (with a baseline, design | baseline | Δ; else each quantity at full droop, design and full
/// bump and, front, at the rack's two ends).
pub fn metric_cells(main: &Analysis, baseline: Option<&Analysis>) -> (Vec<String>, Vec<(String, Vec<String>)>) {
    let pose = |v: f64| if v > 0.0 { format!("+{}", display(v)) } else { display(v) };
    let (droop, bump) = main.travel_span;
    let mut heads: Vec<String> = match baseline {
        Some(_) => vec!["design".into(), "baseline".into(), "Δ".into()],
        None => vec![format!("droop {}", pose(droop)), "design".into(), format!("bump {}", pose(bump))],
    };
    if let (None, Some((r0, r1))) = (baseline, main.rack_span) {
        heads.push(format!("rack {}", pose(r0)));
        heads.push(format!("rack {}", pose(r1)));
    }
    let rows = KEY_METRICS
        .iter()
        .filter_map(|&k| main.quantity(k))
        .map(|q| {
            let unit = q.column.unit;
            let value = |v: Option<f64>| v.map_or("—".to_string(), |v| fixed(v, unit));
            let label = if unit.is_empty() { q.column.label.to_string() } else { format!("{} [{unit}]", q.column.label) };
            let cells = match baseline {
                Some(b) => {
                    let bv = b.quantity(q.column.id).and_then(|bq| bq.design);
                    let delta = match (q.design, bv) {
                        (Some(a), Some(b)) => fixed(a - b, unit),
                        _ => "—".into(),
                    };
                    vec![value(q.design), value(bv), delta]
                }
                None if main.rack_span.is_some() => {
                    vec![value(q.droop), value(q.design), value(q.bump), value(q.rack_min), value(q.rack_max)]
                }
                None => vec![value(q.droop), value(q.design), value(q.bump)],
            };
            (label, cells)
        })
        .collect();
    (heads, rows)
}

/// The key metrics, in the rows that fit above `bottom` (the rest: "+ N more in index.html");
/// returns the y below the table and how many rows it shows.
fn metrics_table(
    root: &Area,
    main: &Analysis,
    baseline: Option<&Analysis>,
    x: i32,
    y: i32,
    right: i32,
    bottom: i32,
) -> Result<(i32, usize), String> {
    text(root, "Key metrics", x, y, 17.0, style::TEXT, HPos::Left)?;
    let y = y + 26;
    let (heads, rows) = metric_cells(main, baseline);
    // Columns right-aligned 74 px apart, the last at the right edge; three columns spread wider.
    let step = if heads.len() == 3 { 148 } else { 74 };
    let col = |i: usize| right - step * (heads.len() - 1 - i) as i32;
    for (i, h) in heads.iter().enumerate() {
        text(root, h, col(i), y, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
    }
    let mut y = y + ROW;
    let fit = ((bottom - y) / ROW).max(0) as usize;
    let shown = if rows.len() <= fit { rows.len() } else { fit.saturating_sub(1) };
    for (i, (label, cells)) in rows.iter().take(shown).enumerate() {
        if i % 2 == 0 {
            rect(root, x - 4, y - 2, right + 2, y + ROW - 3, STRIPE)?;
        }
        text(root, &clip(label, 40), x, y, 13.0, style::TEXT, HPos::Left)?;
        for (c, s) in cells.iter().enumerate() {
            text(root, s, col(c), y, 13.0, style::TEXT, HPos::Right)?;
        }
        y += ROW;
    }
    if rows.len() > shown {
        text(root, &format!("+ {} more in index.html", rows.len() - shown), x, y + 1, 12.0, style::SUBTLE_TEXT, HPos::Left)?;
        y += ROW;
    }
    Ok((y, shown))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 12: a draw error reaches the caller (it was `let _ =`, and the sheet came out blank).
    #[test]
    fn draw_errors_are_returned() {
        style::ensure_font();
        let mut buf = vec![255u8; 64 * 32 * 3];
        let root = crate::plot::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (64, 32))).into_drawing_area();
        assert!(text(&root, "ok", 2, 2, 12.0, style::TEXT, HPos::Left).is_ok());
        let e = text_in(&root, "no-such-family", "lost", 2, 2, 12.0, style::TEXT, HPos::Left).expect_err("an unknown font fails");
        assert!(e.contains("lost"), "{e}");
    }
}
