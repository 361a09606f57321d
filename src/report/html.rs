//! `index.html` from a minijinja template compiled into the binary (`templates/report.html`).
//!
//! The template stays dumb: it is fed a [`Serialize`] context of pre-formatted strings, and
//! minijinja escapes every value (auto-escape is on for `.html` templates). The one exception is
//! an image's `src`: a `data:image/png;base64,…` URI built here from base64's own alphabet, passed
//! as a safe string so the escaper does not turn each `/` into `&#x2f;` (6 % more bytes).
//!
//! Images are PNG data URIs, not SVG: a PNG has the embedded font's exact pixels in every viewer
//! (an SVG's text falls back to whatever sans-serif the viewer has), the page shows the very bytes
//! written beside it under `charts/` and `views/`, and the heat maps would be thousands of SVG
//! rectangles each.

use super::summary::moved;
use super::{display, fixed, found_text, range_text, worst_at_text, Analysis, ChartImage, Group, ReportError, Views, KEY_METRICS, VERSION};
use crate::columns::Col;
use crate::format::span;
use crate::plot::Chart;
use base64::Engine;
use minijinja::{Environment, Value};
use serde::Serialize;

const TEMPLATE: &str = include_str!("templates/report.html");

/// What the page is made from.
pub struct PageInput<'a> {
    pub main: &'a Analysis,
    pub baseline: Option<&'a Analysis>,
    pub views: &'a Views,
    pub charts: &'a [ChartImage],
    pub skipped_charts: &'a [(Chart, String)],
    /// The roll coefficients of the design and of the baseline.
    pub roll: (&'a super::roll::RollSummary, Option<&'a super::roll::RollSummary>),
    /// The motion animations (APNG) shown beside the views.
    pub animations: &'a [super::Animation],
    /// What moves what (docs/sensitivity.md): each quantity's strongest levers and the heat map's PNG.
    pub levers: (&'a [super::sensitivity::Levers], &'a [u8]),
    /// Each load case's coloured view (PNG), in case order; empty without views.
    pub load_views: &'a [Vec<u8>],
    /// The Packaging section (docs/packaging.md); `None` without a `packaging` section.
    pub packaging: Option<&'a super::packaging::Page>,
}

#[derive(Serialize)]
struct Page<'a> {
    title: String,
    version: &'static str,
    design: Ident,
    baseline: Option<Ident>,
    verdict: Verdict,
    targets: Vec<TargetRow>,
    hardpoints: Vec<HardpointRow>,
    moved: usize,
    key_metrics: Vec<MetricRow>,
    all_metrics: Vec<MetricRow>,
    views: Vec<Img>,
    animations: Vec<Img>,
    views_skipped: Option<String>,
    groups: Vec<ChartGroup>,
    /// The charts that do not apply, grouped by their reason (each reason said once).
    skipped_charts: Vec<Skipped>,
    sweep_note: String,
    /// Whether the design has a rack sweep (front): the tables' rack columns.
    has_rack: bool,
    /// The poses of the tables' columns: `-30 mm` travel at full droop, `+30 mm` at full bump, the
    /// rack's two ends.
    poses: Poses,
    /// Every value of the design file, by section.
    inputs: Vec<InputGroup>,
    levers: Vec<super::sensitivity::Levers>,
    levers_chart: Img,
    /// The Loads section (docs/loads.md); `None` without load cases.
    loads: Option<LoadsSection>,
    /// The Packaging section (docs/packaging.md).
    packaging: Option<&'a super::packaging::Page>,
}

#[derive(Serialize)]
struct Poses {
    droop: String,
    bump: String,
    rack_min: String,
    rack_max: String,
}

#[derive(Serialize)]
struct InputGroup {
    title: &'static str,
    rows: Vec<InputRow>,
}

#[derive(Serialize)]
struct InputRow {
    key: String,
    value: String,
    unit: &'static str,
    /// The line in the file, or `default` where the file leaves the key out.
    line: String,
    what: String,
}

/// The Inputs section's tables: the design's inputs grouped by section, in file-section order.
fn input_groups(main: &Analysis) -> Vec<InputGroup> {
    let mut groups: Vec<InputGroup> = Vec::new();
    for i in &main.inputs {
        if groups.last().is_none_or(|g| g.title != i.section) {
            groups.push(InputGroup { title: i.section, rows: Vec::new() });
        }
        groups.last_mut().expect("pushed").rows.push(InputRow {
            key: i.key.clone(),
            value: i.value.clone(),
            unit: i.unit,
            line: i.line.map_or_else(|| "default".to_string(), |l| l.to_string()),
            what: i.what.clone(),
        });
    }
    groups
}

/// A pose's signed value for a column head: `-30 mm`, `+30 mm`.
fn pose(v: f64) -> String {
    if v > 0.0 {
        format!("+{} mm", display(v))
    } else {
        format!("{} mm", display(v))
    }
}

#[derive(Serialize)]
struct LoadsSection {
    file: String,
    worst: Vec<super::loads::WorstRow>,
    cases: Vec<LoadCaseBlock>,
    views_skipped: bool,
}

#[derive(Serialize)]
struct LoadCaseBlock {
    #[serde(flatten)]
    case: super::loads::CaseSection,
    view: Option<Img>,
}

#[derive(Serialize)]
struct Ident {
    name: String,
    file: String,
    sha256: String,
    axle: &'static str,
}

/// The page's verdict box: its text, the line under it and its CSS class (`pass`, `fail`, `none`);
/// the car page's too.
#[derive(Serialize)]
pub(crate) struct Verdict {
    pub(crate) text: String,
    pub(crate) detail: String,
    pub(crate) class: &'static str,
}

#[derive(Serialize)]
struct TargetRow {
    status: &'static str,
    class: &'static str,
    label: &'static str,
    quantity: &'static str,
    scope: &'static str,
    range: String,
    value: String,
    worst: String,
    /// Where the worst value lies (`at travel -30.00 mm, rack 0.00 mm`).
    worst_at: String,
    baseline: Option<String>,
    /// Whether the baseline meets the same target (with `--baseline`).
    baseline_status: Option<&'static str>,
    baseline_class: &'static str,
}

#[derive(Serialize)]
struct HardpointRow {
    name: &'static str,
    symbol: &'static str,
    description: &'static str,
    xyz: [String; 3],
    base: Option<[String; 3]>,
    delta: Option<[Delta; 3]>,
    distance: Option<String>,
    moved: bool,
}

#[derive(Serialize)]
struct Delta {
    text: String,
    changed: bool,
}

#[derive(Serialize)]
struct MetricRow {
    label: &'static str,
    name: &'static str,
    unit: &'static str,
    design: String,
    /// At full droop and full bump (the travel sweep's ends, rack 0).
    droop: String,
    bump: String,
    travel: String,
    /// At the rack's two ends (travel 0).
    rack_min: String,
    rack_max: String,
    rack: String,
    baseline: Option<String>,
    delta: Option<String>,
    changed: bool,
}

/// A picture as a page shows it: its title and caption, its file in the folder, its `src` (a data
/// URI or the file) and its size, px. The Packaging section's too.
#[derive(Debug, Serialize)]
pub struct Img {
    pub title: String,
    pub caption: String,
    pub file: String,
    pub src: Value,
    pub width: u32,
    pub height: u32,
}

#[derive(Serialize)]
struct ChartGroup {
    id: &'static str,
    title: &'static str,
    charts: Vec<Img>,
    /// The charts of the group that draw a target's band (the lead says what green bands are only
    /// where they are drawn, naming those charts).
    bands: Vec<&'static str>,
    /// A table of coefficients before the charts (the Roll section's); empty for the others.
    table: Vec<CoefficientRow>,
    /// A table above the charts (the spring-and-damper figures), empty for the others.
    spring_table: Vec<super::actuation::Row>,
}

#[derive(Serialize)]
struct CoefficientRow {
    label: &'static str,
    unit: &'static str,
    value: String,
    baseline: Option<String>,
    how: String,
}

/// The Roll section's coefficients, formatted; an undefined one (parallel roll-centre lines) reads "—".
fn roll_rows(design: &super::roll::RollSummary, baseline: Option<&super::roll::RollSummary>) -> Vec<CoefficientRow> {
    design
        .rows()
        .into_iter()
        .enumerate()
        .map(|(i, (label, unit, value, how))| {
            let text = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| fixed(v, unit));
            CoefficientRow { label, unit, value: text(value), baseline: baseline.map(|b| text(b.rows()[i].2)), how }
        })
        .collect()
}

/// The steering table (full lock, Ackermann, the turning circle), formatted; empty where the design
/// has none (a rear corner, no `vehicle`).
fn steering_rows(main: &Analysis, baseline: Option<&Analysis>) -> Vec<CoefficientRow> {
    let Some(s) = main.steering else { return Vec::new() };
    let base = baseline.map(|b| b.steering.map(|b| b.rows()));
    s.rows()
        .into_iter()
        .enumerate()
        .map(|(i, (label, unit, v, how))| CoefficientRow {
            label,
            unit,
            value: value(v, unit),
            baseline: base.as_ref().map(|b| b.as_ref().map_or_else(|| "—".to_string(), |rows| value(rows[i].2, unit))),
            how,
        })
        .collect()
}

/// The charts that do not apply for one reason.
#[derive(Serialize)]
struct Skipped {
    names: Vec<&'static str>,
    reason: String,
}

/// `skipped` grouped by reason, in the order each reason first appears (a rear corner's page said
/// "a rear corner has no rack" ten times, once a chart).
fn skipped_by_reason(skipped: &[(Chart, String)]) -> Vec<Skipped> {
    let mut out: Vec<Skipped> = Vec::new();
    for (c, reason) in skipped {
        match out.iter_mut().find(|s| &s.reason == reason) {
            Some(s) => s.names.push(c.name()),
            None => out.push(Skipped { names: vec![c.name()], reason: reason.clone() }),
        }
    }
    out
}

pub(crate) fn data_uri(png: &[u8]) -> Value {
    let b64 = base64::engine::general_purpose::STANDARD.encode(png);
    // Only [A-Za-z0-9+/=] follows the prefix: nothing to escape in an attribute.
    Value::from_safe_string(format!("data:image/png;base64,{b64}"))
}

/// Width and height from a PNG's IHDR (the page gives every image its size, so the layout does
/// not jump while it loads).
pub(crate) fn png_size(png: &[u8]) -> (u32, u32) {
    let be = |i: usize| png.get(i..i + 4).map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]));
    (be(16), be(20))
}

fn ident(a: &Analysis) -> Ident {
    let id = &a.identity;
    Ident { name: id.name.clone(), file: id.file.clone(), sha256: id.sha256.clone(), axle: id.axle.as_str() }
}

/// A hardpoint's seed symbol and what it is, in words.
pub fn hardpoint_info(name: &str) -> (&'static str, &'static str) {
    match name {
        "upper_front" => ("UF", "upper arm chassis pivot, front"),
        "upper_rear" => ("UR", "upper arm chassis pivot, rear"),
        "upper_ball" => ("KU", "upper ball joint"),
        "lower_front" => ("DF", "lower arm chassis pivot, front"),
        "lower_rear" => ("DR", "lower arm chassis pivot, rear"),
        "lower_ball" => ("KD", "lower ball joint"),
        "tie_rod_inner" => ("RAT", "tie rod, inner joint (rack end or chassis, at rack 0)"),
        "tie_rod_outer" => ("WCT", "tie rod, outer joint on the knuckle"),
        "wheel_center" => ("W", "wheel centre"),
        _ => ("", ""),
    }
}

fn mm(v: f64) -> String {
    fixed(v, "mm")
}

fn hardpoints(main: &Analysis, base: Option<&Analysis>) -> Vec<HardpointRow> {
    let moved_names = base.map(|b| moved(main, b)).unwrap_or_default();
    main.hardpoints
        .iter()
        .map(|(name, p)| {
            let (symbol, description) = hardpoint_info(name);
            let bp = base.and_then(|b| b.hardpoints.iter().find(|(k, _)| k == name).map(|(_, q)| *q));
            HardpointRow {
                name,
                symbol,
                description,
                xyz: [mm(p.x), mm(p.y), mm(p.z)],
                base: bp.map(|q| [mm(q.x), mm(q.y), mm(q.z)]),
                delta: bp.map(|q| [p.x - q.x, p.y - q.y, p.z - q.z].map(|d| Delta { text: mm(d), changed: mm(d) != mm(0.0) })),
                distance: bp.map(|q| mm((p - q).norm())),
                moved: moved_names.contains(name),
            }
        })
        .collect()
}

fn range(r: Option<(f64, f64)>, unit: &str) -> String {
    r.map_or_else(|| "—".to_string(), |(lo, hi)| format!("{} … {}", fixed(lo, unit), fixed(hi, unit)))
}

fn value(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "—".to_string(), |v| fixed(v, unit))
}

fn metric_rows(main: &Analysis, base: Option<&Analysis>, names: Option<&[Col]>) -> Vec<MetricRow> {
    let quantities: Vec<_> = match names {
        Some(n) => n.iter().filter_map(|&k| main.quantity(k)).collect(),
        None => main.quantities.iter().collect(),
    };
    quantities
        .into_iter()
        .map(|q| {
            let unit = q.column.unit;
            let bv = base.and_then(|b| b.quantity(q.column.id)).and_then(|bq| bq.design);
            let delta = match (q.design, bv) {
                (Some(a), Some(b)) => Some(a - b),
                _ => None,
            };
            MetricRow {
                label: q.column.label,
                name: q.column.name,
                unit: crate::format::unit_cell(unit),
                design: value(q.design, unit),
                droop: value(q.droop, unit),
                bump: value(q.bump, unit),
                rack_min: value(q.rack_min, unit),
                rack_max: value(q.rack_max, unit),
                travel: range(q.travel, unit),
                rack: range(q.rack, unit),
                baseline: base.map(|_| bv.map_or_else(|| "—".to_string(), |v| fixed(v, unit))),
                delta: base.map(|_| delta.map_or_else(|| "—".to_string(), |d| fixed(d, unit))),
                changed: delta.is_some_and(|d| fixed(d, unit) != fixed(0.0, unit)),
            }
        })
        .collect()
}

fn targets(main: &Analysis, base: Option<&Analysis>) -> Vec<TargetRow> {
    main.targets_failures_first()
        .into_iter()
        .map(|t| {
            let (label, unit) = (t.target.measure.label(), t.target.measure.unit());
            let any = t.min.is_finite();
            // The baseline's values over the same scope, for comparison, and whether they meet the
            // same target (a comparison shows which design fails what).
            let base_extremes = base.map(|b| match t.target.measure {
                crate::design::Measure::Column(col) => b.quantity(col).and_then(|q| match t.target.scope {
                    crate::design::TargetScope::Design => q.design.map(|v| (v, v)),
                    crate::design::TargetScope::Travel => q.travel,
                    crate::design::TargetScope::Rack => q.rack,
                    crate::design::TargetScope::Loads | crate::design::TargetScope::Surface => None,
                }),
                crate::design::Measure::Load(m) => crate::sweep::load_value(m, &b.loads).map(|v| (v, v)),
            });
            let baseline = base_extremes.map(|e| match e {
                Some((lo, hi)) => format!("{} {unit}", span(lo, hi, |v| fixed(v, unit))).trim_end().to_string(),
                None => "—".into(),
            });
            let baseline_pass = base_extremes.flatten().map(|(lo, hi)| lo >= t.target.min && hi <= t.target.max);
            TargetRow {
                status: if t.pass { "PASS" } else { "FAIL" },
                class: if t.pass { "pass" } else { "fail" },
                label,
                quantity: t.target.quantity,
                scope: t.target.scope.text(),
                range: range_text(t),
                value: found_text(t),
                worst: if any { format!("{} {unit}", fixed(t.worst(), unit)).trim_end().to_string() } else { "—".into() },
                worst_at: worst_at_text(t),
                baseline,
                baseline_status: baseline_pass.map(|p| if p { "PASS" } else { "FAIL" }),
                baseline_class: baseline_pass.map_or("", |p| if p { "pass" } else { "fail" }),
            }
        })
        .collect()
}

/// The page as HTML.
pub fn render(input: &PageInput) -> Result<String, ReportError> {
    let main = input.main;
    let (met, total) = (main.targets_met(), main.targets.len());
    let verdict = match total {
        0 => Verdict { text: "No targets".into(), detail: "The design file sets no targets.".into(), class: "none" },
        _ if met == total => {
            Verdict { text: format!("{met} of {total} targets met"), detail: "Every target passes.".into(), class: "pass" }
        }
        _ => Verdict {
            text: format!("{met} of {total} targets met"),
            detail: format!("{} failing; failures are listed first.", total - met),
            class: "fail",
        },
    };
    let (views, views_skipped) = match input.views {
        Views::Rendered(v) => (
            v.iter()
                .map(|(v, png)| Img {
                    title: v.title.to_string(),
                    caption: v.caption.clone(),
                    file: format!("views/{}.png", v.name),
                    src: data_uri(png),
                    // Shown at the size it was rendered (views::VIEW_SIZE).
                    width: v.image.width(),
                    height: v.image.height(),
                })
                .collect(),
            None,
        ),
        Views::Skipped(why) => (Vec::new(), Some(format!("3D views were not rendered: {why}."))),
    };
    let groups = Group::ALL
        .iter()
        .map(|&g| ChartGroup {
            id: match g {
                Group::RideBump => "ride",
                Group::Steering => "steering",
                Group::RollAnti => "roll",
                Group::Roll => "axle-roll",
                Group::Surface => "surface",
                Group::SpringDamper => "spring",
            },
            title: g.title(),
            charts: input
                .charts
                .iter()
                .filter(|c| c.group == g)
                .map(|c| {
                    let (w, h) = png_size(&c.png);
                    let info = c.chart.info();
                    Img {
                        title: info.name.to_string(),
                        caption: info.description.to_string(),
                        file: format!("charts/{}.png", info.name),
                        src: data_uri(&c.png),
                        // Shown at the size it was drawn (CHART_SIZE).
                        width: w,
                        height: h,
                    }
                })
                .collect(),
            bands: input.charts.iter().filter(|c| c.group == g && c.bands).map(|c| c.chart.name()).collect(),
            table: match g {
                Group::Roll => roll_rows(input.roll.0, input.roll.1),
                Group::Steering => steering_rows(main, input.baseline),
                _ => Vec::new(),
            },
            spring_table: if g == Group::SpringDamper { super::actuation::rows(main, input.baseline) } else { Vec::new() },
        })
        .filter(|g| !g.charts.is_empty())
        .collect();
    let (t0, t1) = main.travel_span;
    let mut sweep_note =
        format!("Travel sweep: {} … {} mm wheel travel at rack 0, {} poses.", display(t0), display(t1), crate::sweep::DEFAULT_POINTS);
    if let Some((r0, r1)) = main.rack_span {
        sweep_note.push_str(&format!(
            " Rack sweep: {} … {} mm at travel 0, {} poses.",
            display(r0),
            display(r1),
            crate::sweep::DEFAULT_POINTS
        ));
    }
    let page = Page {
        title: format!("{} — wishbone report", main.identity.name),
        version: VERSION,
        design: ident(main),
        baseline: input.baseline.map(ident),
        verdict,
        targets: targets(main, input.baseline),
        hardpoints: hardpoints(main, input.baseline),
        moved: input.baseline.map_or(0, |b| moved(main, b).len()),
        key_metrics: metric_rows(main, input.baseline, Some(KEY_METRICS)),
        all_metrics: metric_rows(main, input.baseline, None),
        views,
        animations: input
            .animations
            .iter()
            .map(|a| {
                let b64 = base64::engine::general_purpose::STANDARD.encode(&a.apng);
                Img {
                    title: a.title.to_string(),
                    caption: a.caption.clone(),
                    file: format!("animations/{}.png", a.name),
                    src: Value::from_safe_string(format!("data:image/apng;base64,{b64}")),
                    width: a.size.0,
                    height: a.size.1,
                }
            })
            .collect(),
        views_skipped,
        groups,
        skipped_charts: skipped_by_reason(input.skipped_charts),
        sweep_note,
        has_rack: main.rack_span.is_some(),
        poses: {
            let (r0, r1) = main.rack_span.unwrap_or((0.0, 0.0));
            Poses { droop: pose(main.travel_span.0), bump: pose(main.travel_span.1), rack_min: pose(r0), rack_max: pose(r1) }
        },
        inputs: input_groups(main),
        loads: (!main.loads.is_empty()).then(|| LoadsSection {
            file: main.identity.file.clone(),
            worst: super::loads::worst_rows(&main.loads),
            cases: super::loads::case_sections(&main.loads)
                .into_iter()
                .enumerate()
                .map(|(i, case)| {
                    let view = input.load_views.get(i).map(|png| {
                        let (width, height) = png_size(png);
                        Img {
                            title: format!("Loads: {}", case.name),
                            // Named for its case, so the page does not say one sentence once a case.
                            caption: format!("{}'s members coloured by their axial force, blue compression, red tension, one scale for every case; the arrow is its force at the contact point", case.name),
                            file: format!("views/{}", super::loads::view_file(&case.name)),
                            src: data_uri(png),
                            width,
                            height,
                        }
                    });
                    LoadCaseBlock { case, view }
                })
                .collect(),
            views_skipped: input.load_views.is_empty(),
        }),
        levers: input.levers.0.to_vec(),
        levers_chart: {
            let (w, h) = png_size(input.levers.1);
            Img {
                title: "what-moves-what".into(),
                caption: "|d quantity / d coordinate| for every coordinate of every point, each column scaled to its largest".into(),
                file: super::sensitivity::CHART_FILE.into(),
                src: data_uri(input.levers.1),
                width: w,
                height: h,
            }
        },
        packaging: input.packaging,
    };
    let mut env = Environment::new();
    env.add_template("report.html", TEMPLATE).map_err(template_error)?;
    let t = env.get_template("report.html").map_err(template_error)?;
    t.render(&page).map_err(template_error)
}

fn template_error(e: minijinja::Error) -> ReportError {
    ReportError::Encode { what: "index.html".into(), message: format!("{e:#}") }
}
