//! The car's `report.png`: the car on one A4 page at 150 dpi (its resolution stored, as the corner
//! sheet's): the title block and the verdict, the side view across the page, the front view beside
//! the quantities (front, rear, car), the ground-camber and wheel-load charts, the roll-stiffness
//! split beside the car's targets and each axle's verdict. Text in the charts' embedded font.

use super::views::{CarViews, ChartImages, SHEET_FRONT_SIZE, SHEET_SIDE_SIZE};
use super::{value_rows, CarAnalysis, ReportError, TABLE_AXLES};
use crate::format::{fixed, unit_cell};
use crate::plot::style;
use crate::report::sheet::{clip, rect, text, with_resolution, Drawn, CHART_SIZE, FAIL, PASS, RULE, SIZE, STRIPE};
use crate::report::{encode_render_png, Report, VERSION};
use image::RgbImage;
use plotters::prelude::*;
use plotters::style::text_anchor::HPos;

const MARGIN: i32 = 36;
const TITLE_H: i32 = 96;
const GAP: i32 = 14;
const ROW: i32 = 17;

/// Where the sheet's blocks lie, px from the top.
pub struct Layout {
    pub side_top: i32,
    pub front_top: i32,
    pub charts_top: i32,
}

pub const LAYOUT: Layout = {
    let side_top = MARGIN + TITLE_H + GAP;
    let front_top = side_top + SHEET_SIDE_SIZE.1 as i32 + GAP;
    Layout { side_top, front_top, charts_top: front_top + SHEET_FRONT_SIZE.1 as i32 + GAP }
};

/// The sheet's PNG (with its resolution).
pub fn compose(
    main: &CarAnalysis,
    views: Option<&CarViews>,
    charts: &ChartImages,
    (front, rear): (&Report, &Report),
) -> Result<Vec<u8>, ReportError> {
    style::ensure_font();
    let (w, h) = SIZE;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    let right = w as i32 - MARGIN;
    let l = LAYOUT;
    let second_row = l.charts_top + CHART_SIZE.1 as i32 + 8;
    let drawn = (|| -> Drawn {
        let root = crate::plot::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
        // The title block.
        let (met, total) = (main.targets_met(), main.targets.len());
        let ok = met == total && front.all_targets_met() && rear.all_targets_met();
        let verdict = if total == 0 { "no car targets".to_string() } else { format!("{met} of {total} car targets met") };
        let bw = 300;
        rect(&root, right - bw, MARGIN, right, MARGIN + 50, if ok { PASS } else { FAIL })?;
        text(&root, &verdict, right - bw / 2, MARGIN + 13, 22.0, RGBColor(255, 255, 255), HPos::Center)?;
        text(&root, &clip(&main.car.name, 40), MARGIN, MARGIN - 2, 32.0, style::TEXT, HPos::Left)?;
        let line =
            format!("{}  ·  front {}  ·  rear {}  ·  wishbone {VERSION}", main.car.file, front.main.identity.file, rear.main.identity.file);
        text(&root, &clip(&line, 110), MARGIN, MARGIN + 42, 15.0, style::SUBTLE_TEXT, HPos::Left)?;
        text(&root, &format!("sha256 {}", main.sha256), MARGIN, MARGIN + 62, 13.0, style::SUBTLE_TEXT, HPos::Left)?;
        rect(&root, MARGIN, MARGIN + TITLE_H - 8, right, MARGIN + TITLE_H - 7, RULE)?;
        if views.is_none() {
            for (top, (vw, vh)) in [(l.side_top, SHEET_SIDE_SIZE), (l.front_top, SHEET_FRONT_SIZE)] {
                rect(&root, MARGIN, top, MARGIN + vw as i32, top + vh as i32, STRIPE)?;
                let cx = MARGIN + vw as i32 / 2;
                text(
                    &root,
                    "3D views not rendered (report made with --no-3d)",
                    cx,
                    top + vh as i32 / 2 - 9,
                    16.0,
                    style::SUBTLE_TEXT,
                    HPos::Center,
                )?;
            }
        }
        // The quantities beside the front view.
        let x = MARGIN + SHEET_FRONT_SIZE.0 as i32 + 24;
        let mut y = l.front_top;
        text(&root, "The car at design", x, y, 17.0, style::TEXT, HPos::Left)?;
        y += 24;
        let cols = [right - 250, right - 130, right];
        for (c, a) in cols.iter().zip(TABLE_AXLES) {
            text(&root, a, *c, y, 12.0, style::SUBTLE_TEXT, HPos::Right)?;
        }
        y += ROW;
        let rows = value_rows(main, None);
        let room = ((l.charts_top - GAP - y) / ROW) as usize;
        for (i, r) in rows.iter().take(room).enumerate() {
            if i % 2 == 1 {
                rect(&root, x - 4, y - 2, right + 2, y + ROW - 3, STRIPE)?;
            }
            let unit = r.quantity.unit();
            let name = format!("{} [{}]", r.quantity.name(), unit_cell(unit));
            text(&root, &clip(&name, 48), x, y, 12.0, style::TEXT, HPos::Left)?;
            for (c, v) in cols.iter().zip(r.values) {
                if let Some(v) = v {
                    text(&root, &fixed(v, unit), *c, y, 12.0, style::TEXT, HPos::Right)?;
                }
            }
            y += ROW;
        }
        // Beside the roll-stiffness split: the targets and the axles.
        let x = MARGIN + CHART_SIZE.0 as i32 + 16 + 8;
        let mut y = second_row + 6;
        text(&root, "Car targets", x, y, 17.0, style::TEXT, HPos::Left)?;
        y += 24;
        if main.targets.is_empty() {
            text(&root, "The car file sets no targets.", x, y, 13.0, style::SUBTLE_TEXT, HPos::Left)?;
            y += ROW;
        }
        let mut sorted: Vec<_> = main.targets.iter().collect();
        sorted.sort_by_key(|t| t.met());
        for t in sorted.iter().take(9) {
            let (mark, color) = if t.met() { ("PASS", PASS) } else { ("FAIL", FAIL) };
            rect(&root, x, y, x + 44, y + ROW - 2, color)?;
            text(&root, mark, x + 22, y + 1, 12.0, RGBColor(255, 255, 255), HPos::Center)?;
            let unit = t.target.quantity.unit();
            let value = t.value.map_or("undefined".into(), |v| fixed(v, unit));
            text(
                &root,
                &clip(&format!("{} ({}) {value}", t.target.quantity.name(), t.axle), 46),
                x + 52,
                y + 1,
                12.0,
                style::TEXT,
                HPos::Left,
            )?;
            y += ROW;
            text(
                &root,
                &clip(&format!("required {}", crate::format::bounds(t.target.min, t.target.max, unit, t.value)), 56),
                x + 52,
                y,
                11.0,
                style::SUBTLE_TEXT,
                HPos::Left,
            )?;
            y += ROW;
        }
        y += 10;
        text(&root, "Axles (each its own report under front/ and rear/)", x, y, 15.0, style::TEXT, HPos::Left)?;
        y += 22;
        for (axle, r) in [("front", front), ("rear", rear)] {
            let (m, t) = (r.main.targets_met(), r.main.targets.len());
            let color = if r.all_targets_met() { PASS } else { FAIL };
            text(&root, &clip(&format!("{axle}: {}", r.main.identity.name), 40), x, y, 13.0, style::TEXT, HPos::Left)?;
            text(&root, &format!("{m} of {t} targets met"), right, y, 13.0, color, HPos::Right)?;
            y += ROW + 2;
        }
        root.present().map_err(|e| e.to_string())
    })();
    drawn.map_err(|message| ReportError::Encode { what: "report.png".into(), message: format!("drawing the car sheet: {message}") })?;
    let mut img = RgbImage::from_raw(w, h, buf).expect("buffer sized w × h × 3");
    if let Some(v) = views {
        image::imageops::replace(&mut img, &v.sheet_side, MARGIN as i64, l.side_top as i64);
        image::imageops::replace(&mut img, &v.sheet_front, MARGIN as i64, l.front_top as i64);
    }
    let [camber, loads, split] = &charts.sheet;
    image::imageops::replace(&mut img, camber, MARGIN as i64, l.charts_top as i64);
    image::imageops::replace(&mut img, loads, (MARGIN + CHART_SIZE.0 as i32 + 16) as i64, l.charts_top as i64);
    image::imageops::replace(&mut img, split, MARGIN as i64, second_row as i64);
    Ok(with_resolution(&encode_render_png(&img)?))
}
