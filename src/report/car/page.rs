//! The car page (`index.html`) from a minijinja template compiled into the binary
//! (`templates/car.html`), fed pre-formatted strings as the corner page is (every value escaped).
//! Each number's cell carries its full-precision value in `data-value`, so a reader (and a test)
//! can take the exact number the table rounds.

use super::views::{CarViews, ChartImages};
use super::{value_rows, CarAnalysis, ReportError, TABLE_AXLES};
use crate::car::Quantity;
use crate::format::{fixed, format_number, unit_cell};
use crate::math::Real;
use crate::report::html::{data_uri, png_size, Verdict};
use crate::report::{Analysis, Report, KEY_METRICS, VERSION};
use minijinja::{Environment, Value};
use serde::Serialize;

const TEMPLATE: &str = include_str!("templates/car.html");

/// What the page is made from.
pub struct CarPageInput<'a> {
    pub main: &'a CarAnalysis,
    pub baseline: Option<&'a CarAnalysis>,
    /// `None`: made with --no-3d.
    pub views: Option<&'a CarViews>,
    pub charts: &'a ChartImages,
    /// The front and rear corner reports.
    pub axles: (&'a Report, &'a Report),
}

#[derive(Serialize)]
struct Page {
    title: String,
    version: &'static str,
    car: Ident,
    baseline: Option<Ident>,
    verdict: Verdict,
    targets: Vec<TargetRow>,
    quantities: Vec<QuantityRow>,
    has_baseline: bool,
    views: Vec<Img>,
    views_skipped: Option<String>,
    charts: Vec<Img>,
    states_head: Vec<String>,
    states: Vec<StateRow>,
    axles: Vec<AxleLink>,
    axle_metrics: Vec<AxleMetric>,
}

#[derive(Serialize)]
struct Ident {
    name: String,
    file: String,
    sha256: String,
    front: String,
    rear: String,
}

#[derive(Serialize)]
struct TargetRow {
    pass: bool,
    quantity: String,
    axle: &'static str,
    value: Cell,
    range: String,
}

/// A number's cell: the rounded text and the exact value (empty where there is none).
#[derive(Serialize)]
struct Cell {
    text: String,
    exact: String,
}

fn cell(v: Option<Real>, unit: &str) -> Cell {
    match v {
        Some(v) if v.is_finite() => {
            let mut exact = String::new();
            format_number(v, &mut exact);
            Cell { text: fixed(v, unit), exact }
        }
        Some(_) => Cell { text: "undefined".into(), exact: String::new() },
        None => Cell { text: String::new(), exact: String::new() },
    }
}

/// A signed delta: `+0.12`, `−0.12`, `0`.
fn delta_cell(v: Option<Real>, unit: &str) -> Cell {
    let mut c = cell(v, unit);
    if let Some(v) = v.filter(|v| v.is_finite()) {
        if !c.text.starts_with('-') && c.text.trim_start_matches(['0', '.']).is_empty() {
            // Rounds to zero: no sign.
        } else if v > 0.0 {
            c.text = format!("+{}", c.text);
        }
    }
    c.text = c.text.replacen('-', "−", 1);
    c
}

#[derive(Serialize)]
struct QuantityRow {
    name: &'static str,
    definition: &'static str,
    unit: &'static str,
    /// front, rear, car; with a baseline each followed by the baseline's value and the delta.
    cells: Vec<Cell>,
}

#[derive(Serialize)]
struct Img {
    title: String,
    caption: String,
    file: String,
    src: Value,
    width: u32,
    height: u32,
    wide: bool,
}

fn img(title: &str, caption: String, file: String, png: &[u8], wide: bool) -> Img {
    let (width, height) = png_size(png);
    Img { title: title.into(), caption, file, src: data_uri(png), width, height, wide }
}

#[derive(Serialize)]
struct StateRow {
    name: &'static str,
    unit: &'static str,
    cells: Vec<Cell>,
}

#[derive(Serialize)]
struct AxleLink {
    axle: &'static str,
    name: String,
    file: String,
    href: String,
    verdict: String,
    pass: bool,
}

#[derive(Serialize)]
struct AxleMetric {
    label: &'static str,
    unit: &'static str,
    front: Cell,
    rear: Cell,
}

fn ident(a: &CarAnalysis) -> Ident {
    let c = &a.car;
    Ident {
        name: c.name.clone(),
        file: c.file.clone(),
        sha256: a.sha256.clone(),
        front: c.front.path.display().to_string(),
        rear: c.rear.path.display().to_string(),
    }
}

/// The cornering states' rows: body roll, then each axle quantity, a column per (g, axle).
fn states(main: &CarAnalysis) -> (Vec<String>, Vec<StateRow>) {
    let gs: Vec<Real> = main.values.states.iter().map(|s| s.lateral_g).collect();
    let head = gs.iter().flat_map(|g| ["front", "rear"].map(|a| format!("{} g {a}", crate::format::display(*g)))).collect();
    let rows = Quantity::ALL
        .into_iter()
        .filter(|q| q.scope().is_state())
        .map(|q| {
            let cells = gs
                .iter()
                .flat_map(|&g| {
                    ["front", "rear"].map(|axle| {
                        // A car quantity (body roll) once, in the front column.
                        if q.scope() == crate::car::Scope::StateCar && axle == "rear" {
                            return Cell { text: String::new(), exact: String::new() };
                        }
                        let axle = if q.scope() == crate::car::Scope::StateCar { "car" } else { axle };
                        let v =
                            main.rows.iter().find(|r| r.quantity == q && r.axle == axle && r.lateral_g == Some(g)).and_then(|r| r.value);
                        if q == Quantity::WheelLift {
                            Cell {
                                text: if v == Some(1.0) { "lifts".into() } else { "no".into() },
                                exact: v.map_or(String::new(), |v| format!("{v}")),
                            }
                        } else {
                            cell(v, q.unit())
                        }
                    })
                })
                .collect();
            StateRow { name: q.name(), unit: unit_cell(q.unit()), cells }
        })
        .collect();
    (head, rows)
}

/// The corner's key metrics at design (the corner report's key-metric rows).
fn axle_metrics(front: &Analysis, rear: &Analysis) -> Vec<AxleMetric> {
    KEY_METRICS
        .iter()
        .filter_map(|&col| {
            let (f, r) = (front.quantity(col), rear.quantity(col));
            let q = f.or(r)?;
            let unit = q.column.unit;
            Some(AxleMetric {
                label: q.column.label,
                unit: unit_cell(unit),
                front: cell(f.and_then(|q| q.design), unit),
                rear: cell(r.and_then(|q| q.design), unit),
            })
        })
        .collect()
}

/// The page as HTML.
pub fn render(input: &CarPageInput) -> Result<String, ReportError> {
    let main = input.main;
    let (front, rear) = input.axles;
    let (met, total) = (main.targets_met(), main.targets.len());
    let corners_failing: Vec<&str> =
        [("front", front), ("rear", rear)].into_iter().filter(|(_, r)| !r.all_targets_met()).map(|(a, _)| a).collect();
    let corner_note = match corners_failing.len() {
        0 => "Both corners meet their targets.".to_string(),
        _ => format!("The {} corner fails a target of its own.", corners_failing.join(" and ")),
    };
    let verdict = match total {
        0 => Verdict {
            text: "No car targets".into(),
            detail: format!("The car file sets no targets. {corner_note}"),
            class: if corners_failing.is_empty() { "none" } else { "fail" },
        },
        _ if met == total && corners_failing.is_empty() => {
            Verdict { text: format!("{met} of {total} car targets met"), detail: corner_note, class: "pass" }
        }
        _ => Verdict { text: format!("{met} of {total} car targets met"), detail: corner_note, class: "fail" },
    };
    let mut targets: Vec<&crate::car::CarTargetResult> = main.targets.iter().collect();
    targets.sort_by_key(|t| t.met());
    let targets = targets
        .into_iter()
        .map(|t| TargetRow {
            pass: t.met(),
            quantity: t.target.quantity.name().into(),
            axle: t.axle,
            value: cell(t.value, t.target.quantity.unit()),
            range: crate::format::bounds(t.target.min, t.target.max, t.target.quantity.unit(), t.value),
        })
        .collect();
    let quantities = value_rows(main, input.baseline)
        .into_iter()
        .map(|row| {
            let unit = row.quantity.unit();
            let cells = (0..TABLE_AXLES.len())
                .flat_map(|k| {
                    let mut c = vec![cell(row.values[k], unit)];
                    if let Some(b) = row.baseline {
                        c.push(cell(b[k], unit));
                        c.push(delta_cell(row.delta(k), unit));
                    }
                    c
                })
                .collect();
            QuantityRow { name: row.quantity.name(), definition: row.quantity.definition(), unit: unit_cell(unit), cells }
        })
        .collect();
    let (views, views_skipped) = match input.views {
        Some(v) => (
            vec![
                img(
                    "Side view",
                    "The car at design from the left, orthographic (forward to the left): both axles, the roll axis (pink) through the front and rear roll centres, the sprung mass's centre (yellow).".into(),
                    format!("views/{}.png", super::views::SIDE),
                    &v.side_png,
                    true,
                ),
                img(
                    "Front view",
                    "From ahead, orthographic: both axles one behind the other, the roll centres on the centre line (front one nearer) and the roll axis between them.".into(),
                    format!("views/{}.png", super::views::FRONT),
                    &v.front_png,
                    false,
                ),
            ],
            None,
        ),
        None => (Vec::new(), Some("3D views were not rendered: the report was made with --no-3d.".to_string())),
    };
    let c = input.charts;
    let charts = vec![
        img(
            "Ground camber",
            "Each axle's outer (solid) and inner (dashed) wheel's camber to the ground in a steady turn to the left.".into(),
            "charts/car-camber.png".into(),
            &c.camber,
            false,
        ),
        img(
            "Wheel loads",
            "Each wheel's vertical load; where an inner wheel's curve crosses the dashed zero line, it lifts.".into(),
            "charts/car-loads.png".into(),
            &c.loads,
            false,
        ),
        img(
            "Roll-stiffness split",
            "Each axle's roll stiffness from its springs, its anti-roll bar and its tyres, and the axle's (the three in series).".into(),
            "charts/car-roll-stiffness.png".into(),
            &c.split,
            false,
        ),
    ];
    let (states_head, states) = states(main);
    let axles = [("front", front), ("rear", rear)]
        .into_iter()
        .map(|(axle, r)| {
            let (m, t) = (r.main.targets_met(), r.main.targets.len());
            AxleLink {
                axle,
                name: r.main.identity.name.clone(),
                file: r.main.identity.file.clone(),
                href: format!("{axle}/index.html"),
                verdict: if t == 0 { "no targets".into() } else { format!("{m} of {t} targets met") },
                pass: r.all_targets_met(),
            }
        })
        .collect();
    let page = Page {
        title: format!("{} — wishbone car report", main.car.name),
        version: VERSION,
        car: ident(main),
        baseline: input.baseline.map(ident),
        verdict,
        targets,
        quantities,
        has_baseline: input.baseline.is_some(),
        views,
        views_skipped,
        charts,
        states_head,
        states,
        axles,
        axle_metrics: axle_metrics(&front.main, &rear.main),
    };
    let mut env = Environment::new();
    let err = |e: minijinja::Error| ReportError::Encode { what: "index.html".into(), message: format!("{e:#}") };
    env.add_template("car.html", TEMPLATE).map_err(err)?;
    env.get_template("car.html").map_err(err)?.render(&page).map_err(err)
}
