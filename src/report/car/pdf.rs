//! The car's `report.pdf`: the car's pages (title and verdict, the car's targets, every quantity
//! at design with the baseline's and the deltas, the cornering charts as vectors, the cornering
//! states, then the views with the bar chart as its picture: the numbers fill the first page and
//! the pictures the second, where the views first on page 2 left page 1 half empty), then each
//! axle's pages as its own report lays them out ([`crate::report::pdf::design_pages`]), on one paper.

use super::views::{CarViews, ChartImages, SHEET_FRONT_SIZE, SHEET_SIDE_SIZE, SPLIT_PRINT_SIZE};
use super::{value_rows, CarAnalysis, CarCharts, ReportError, TABLE_AXLES};
use crate::car::Quantity;
use crate::format::{fixed, unit_cell};
use crate::plot::Figure;
use crate::report::pdf::{design_pages, Align, ChartType, DesignPages, Doc, Flow, Meta, Page, Paper, MARGIN};
use crate::report::{Report, VERSION};

const PASS: (u8, u8, u8) = (0, 122, 77);
const FAIL: (u8, u8, u8) = (190, 30, 30);
const TEXT: (u8, u8, u8) = (20, 20, 20);
const SUBTLE: (u8, u8, u8) = (90, 90, 90);
const BASE: (u8, u8, u8) = (213, 94, 0);
const RULE: (u8, u8, u8) = (200, 200, 200);
const STRIPE: (u8, u8, u8) = (244, 245, 247);
const WHITE: (u8, u8, u8) = (255, 255, 255);
const BODY: f32 = 8.0;
const SMALL: f32 = 7.0;
const HEAD: f32 = 11.0;
const ROW: f32 = 11.0;

/// The car's blocks of the design pages' flow (a y cursor over the pages).
impl Flow {
    fn heading(&mut self, doc: &mut Doc, s: &str) {
        self.need(doc, HEAD + 3.0 * ROW);
        last(doc).text(s, MARGIN, self.y + HEAD, HEAD, TEXT, Align::Left);
        self.y += HEAD + 6.0;
    }
}

/// The painter of the document's last page.
fn last(doc: &mut Doc) -> Page<'_> {
    doc.last_page()
}

/// `report.pdf` of the car.
pub fn car_pdf(
    paper: Paper,
    main: &CarAnalysis,
    baseline: Option<&CarAnalysis>,
    charts: &CarCharts,
    views: Option<&CarViews>,
    images: &ChartImages,
    (front, rear): (&Report, &Report),
) -> Result<Vec<u8>, ReportError> {
    let err = |message: String| ReportError::Encode { what: "report.pdf".into(), message };
    let mut doc = Doc::new(paper);
    doc.page();
    let (pw, _) = paper.size();
    let right = pw - MARGIN;
    let width = right - MARGIN;
    let mut flow = Flow { y: MARGIN };

    // Title and verdict.
    {
        let (met, total) = (main.targets_met(), main.targets.len());
        let ok = met == total && front.all_targets_met() && rear.all_targets_met();
        let verdict = if total == 0 { "no car targets".to_string() } else { format!("{met} of {total} car targets met") };
        let mut p = last(&mut doc);
        let bw = 150.0;
        p.rect(right - bw, MARGIN, bw, 26.0, if ok { PASS } else { FAIL });
        p.text(&verdict, right - bw / 2.0, MARGIN + 17.0, 11.0, WHITE, Align::Center);
        let name_w = width - bw - 10.0;
        p.text(&Page::fit(&main.car.name, 18.0, name_w), MARGIN, MARGIN + 16.0, 18.0, TEXT, Align::Left);
        let line = format!("car report  ·  {}  ·  wishbone {VERSION}", main.car.file);
        p.text(&Page::fit(&line, BODY, name_w), MARGIN, MARGIN + 30.0, BODY, SUBTLE, Align::Left);
        p.text(&format!("sha256 {}", main.sha256), MARGIN, MARGIN + 41.0, SMALL, SUBTLE, Align::Left);
        let mut bottom = MARGIN + 46.0;
        if let Some(b) = baseline {
            let line = format!("baseline: {} ({}, sha256 {})", b.car.name, b.car.file, b.sha256);
            p.text(&Page::fit(&line, SMALL, width), MARGIN, MARGIN + 52.0, SMALL, BASE, Align::Left);
            bottom += 11.0;
        }
        p.rect(MARGIN, bottom, width, 1.0, RULE);
        flow.y = bottom + 8.0;
    }

    // The car's targets.
    flow.heading(&mut doc, "Car targets");
    if main.targets.is_empty() {
        last(&mut doc).text("The car file sets no targets.", MARGIN, flow.y + BODY, BODY, SUBTLE, Align::Left);
        flow.y += ROW;
    }
    for t in &main.targets {
        flow.need(&mut doc, ROW);
        let mut p = last(&mut doc);
        let (mark, color) = if t.met() { ("PASS", PASS) } else { ("FAIL", FAIL) };
        p.rect(MARGIN, flow.y, 28.0, ROW - 2.0, color);
        p.text(mark, MARGIN + 14.0, flow.y + 7.5, SMALL, WHITE, Align::Center);
        let unit = t.target.quantity.unit();
        p.text(&format!("{} ({})", t.target.quantity.name(), t.axle), MARGIN + 34.0, flow.y + 8.0, BODY, TEXT, Align::Left);
        p.text(
            &t.value.map_or("undefined".into(), |v| format!("{} {unit}", fixed(v, unit))),
            MARGIN + 300.0,
            flow.y + 8.0,
            BODY,
            TEXT,
            Align::Right,
        );
        p.text(
            &format!("required {}", crate::format::bounds(t.target.min, t.target.max, unit, t.value)),
            MARGIN + 310.0,
            flow.y + 8.0,
            BODY,
            SUBTLE,
            Align::Left,
        );
        flow.y += ROW;
    }
    flow.y += 6.0;

    // Every quantity at design.
    flow.heading(&mut doc, "The car's quantities at design");
    let cols: Vec<(String, (u8, u8, u8))> = TABLE_AXLES
        .iter()
        .flat_map(|a| {
            let mut v = vec![(a.to_string(), TEXT)];
            if baseline.is_some() {
                v.push((format!("{a} baseline"), BASE));
                v.push((format!("{a} Δ"), TEXT));
            }
            v
        })
        .collect();
    let first = MARGIN + 190.0;
    let step = (right - first) / cols.len() as f32;
    let head = |doc: &mut Doc, flow: &mut Flow| {
        let mut p = last(doc);
        p.text("quantity [unit]", MARGIN, flow.y + SMALL, SMALL, SUBTLE, Align::Left);
        for (i, (c, color)) in cols.iter().enumerate() {
            p.text(c, first + step * (i + 1) as f32, flow.y + SMALL, SMALL, *color, Align::Right);
        }
        flow.y += ROW;
    };
    head(&mut doc, &mut flow);
    for (i, r) in value_rows(main, baseline).iter().enumerate() {
        flow.need(&mut doc, ROW);
        let unit = r.quantity.unit();
        let mut cells: Vec<(Option<f64>, (u8, u8, u8))> = Vec::new();
        for k in 0..TABLE_AXLES.len() {
            cells.push((r.values[k], TEXT));
            if let Some(b) = r.baseline {
                cells.push((b[k], BASE));
                cells.push((r.delta(k), TEXT));
            }
        }
        let mut p = last(&mut doc);
        if i % 2 == 1 {
            p.rect(MARGIN - 2.0, flow.y - 1.0, width + 4.0, ROW, STRIPE);
        }
        p.text(&format!("{} [{}]", r.quantity.name(), unit_cell(unit)), MARGIN, flow.y + BODY, BODY, TEXT, Align::Left);
        for (k, (v, color)) in cells.iter().enumerate() {
            if let Some(v) = v {
                p.text(&fixed(*v, unit), first + step * (k + 1) as f32, flow.y + BODY, BODY, *color, Align::Right);
            }
        }
        flow.y += ROW;
    }
    flow.y += 8.0;

    // The cornering charts, as vectors.
    let cw = (width - 12.0) / 2.0;
    let ch = (cw * 0.70).round();
    flow.need(&mut doc, ch + 6.0);
    for (i, fig) in [Figure::Lines(charts.camber.clone()), Figure::Lines(charts.loads.clone())].iter().enumerate() {
        last(&mut doc).chart(fig, MARGIN + i as f32 * (cw + 12.0), flow.y, cw, ch, ChartType::HANDOUT).map_err(err)?;
    }
    flow.y += ch + 8.0;

    // The cornering states.
    flow.heading(&mut doc, "Cornering states (steady turns to the left; the outer wheel is the right one)");
    let gs: Vec<f64> = main.values.states.iter().map(|s| s.lateral_g).collect();
    let n = 2 * gs.len();
    let step = (right - first) / n.max(1) as f32;
    {
        flow.need(&mut doc, ROW);
        let mut p = last(&mut doc);
        p.text("quantity [unit]", MARGIN, flow.y + SMALL, SMALL, SUBTLE, Align::Left);
        for (i, g) in gs.iter().enumerate() {
            for (j, a) in ["front", "rear"].iter().enumerate() {
                let x = first + step * (2 * i + j + 1) as f32;
                p.text(&format!("{} g {a}", crate::format::display(*g)), x, flow.y + SMALL, SMALL, SUBTLE, Align::Right);
            }
        }
        flow.y += ROW;
    }
    for (i, q) in Quantity::ALL.into_iter().filter(|q| q.scope().is_state()).enumerate() {
        flow.need(&mut doc, ROW);
        let mut p = last(&mut doc);
        if i % 2 == 1 {
            p.rect(MARGIN - 2.0, flow.y - 1.0, width + 4.0, ROW, STRIPE);
        }
        let unit = q.unit();
        p.text(&format!("{} [{}]", q.name(), unit_cell(unit)), MARGIN, flow.y + BODY, BODY, TEXT, Align::Left);
        for (k, g) in gs.iter().enumerate() {
            for (j, axle) in ["front", "rear"].iter().enumerate() {
                let axle = if q.scope() == crate::car::Scope::StateCar { "car" } else { axle };
                if q.scope() == crate::car::Scope::StateCar && j == 1 {
                    continue;
                }
                let v = main.rows.iter().find(|r| r.quantity == q && r.axle == axle && r.lateral_g == Some(*g)).and_then(|r| r.value);
                let s = match (q, v) {
                    (Quantity::WheelLift, Some(v)) => (if v == 1.0 { "lifts" } else { "no" }).to_string(),
                    (_, Some(v)) => fixed(v, unit),
                    (_, None) => "undefined".into(),
                };
                p.text(&s, first + step * (2 * k + j + 1) as f32, flow.y + BODY, BODY, TEXT, Align::Right);
            }
        }
        flow.y += ROW;
    }

    // The views.
    let pic = |size: (u32, u32), w: f32| (w, w * size.1 as f32 / size.0 as f32);
    let (sw, sh) = pic(SHEET_SIDE_SIZE, width);
    let (fw, fh) = pic(SHEET_FRONT_SIZE, (width - 12.0) / 2.0);
    flow.need(&mut doc, HEAD + 6.0 + sh + fh + 12.0);
    flow.heading(&mut doc, "The car at design: side and front views, roll axis and roll centres");
    match views {
        Some(v) => {
            last(&mut doc).picture(&v.sheet_side_png, MARGIN, flow.y, sw, sh).map_err(err)?;
            flow.y += sh + 6.0;
            last(&mut doc).picture(&v.sheet_front_png, MARGIN, flow.y, fw, fh).map_err(err)?;
        }
        None => {
            let mut p = last(&mut doc);
            p.rect(MARGIN, flow.y, width, 40.0, STRIPE);
            p.text("3D views not rendered (report made with --no-3d)", pw / 2.0, flow.y + 24.0, BODY, SUBTLE, Align::Center);
            flow.y += 46.0;
        }
    }
    // The roll-stiffness split beside the front view (or on its own row).
    let (bw, bh) = pic(SPLIT_PRINT_SIZE, (width - 12.0) / 2.0);
    let bx = if views.is_some() { MARGIN + fw + 12.0 } else { MARGIN };
    // The car's last block: each axle's pages begin on a page of their own.
    last(&mut doc).picture(&images.split_print, bx, flow.y, bw, bh).map_err(err)?;

    // Each axle's pages.
    for r in [front, rear] {
        design_pages(
            &mut doc,
            &DesignPages { main: &r.main, baseline: r.baseline.as_ref(), charts: &r.pdf_charts, iso_png: r.print_iso.as_deref() },
        )
        .map_err(err)?;
    }
    let mut keywords = format!("sha256 {}", main.sha256);
    if let Some(b) = baseline {
        keywords.push_str(&format!("; baseline {} sha256 {}", b.car.file, b.sha256));
    }
    let title = format!("{}: wishbone car report", main.car.name);
    doc.finish(&Meta { title: &title, subject: &main.car.file, keywords: &keywords }).map_err(err)
}
