//! The car report (`wishbone report CAR.yaml -o DIR`, docs/car.md): the whole car on top, then
//! each axle's corner report as `wishbone report` makes it for that corner.
//!
//! The pipeline: the car file (and a baseline car's) → a [`CarAnalysis`] (every docs/car.md
//! quantity and the car's targets, [`crate::car`]; and the cornering states over 0 … the largest
//! lateral acceleration for the charts) → beside each other: the two corner reports
//! ([`super::build`], each with the baseline car's corner as its baseline), the car's views
//! ([`views`]: the car from the front and from the side with its roll axis) and charts
//! ([`crate::plot::car`]) → the car's files ([`page`], [`text`], [`sheet`], [`pdf`]) with the
//! corner reports' files under `front/` and `rear/` → the one atomic write of the folder
//! ([`super::write`]).
//!
//! The folder: `index.html` (the car page, linking `front/index.html` and `rear/index.html`),
//! `report.png` (the car on one A4 page), `report.pdf` (the car's pages, then each axle's),
//! `summary.json` (the car's quantities at full precision), `summary.md`, `targets.xml` (the car's
//! targets and each corner's, JUnit), `views/car-front.png`, `views/car-side.png`,
//! `charts/car-*.png`; `front/` and `rear/`: the corner reports.

pub mod page;
pub mod pdf;
pub mod sheet;
pub mod text;
pub mod views;

use super::progress::Progress;
use super::{OutFile, Report, ReportError};
use crate::car::{self, Car, CarRow, CarTargetResult, CarValues, Quantity, Scope};
use crate::columns::Axle;
use crate::design::DesignError;
use crate::math::Real;
use crate::plot::car::{CarCurves, StiffnessSplit};
use crate::plot::LineChart;
use std::path::{Path, PathBuf};

/// What to report on.
#[derive(Debug, Clone)]
pub struct CarOptions {
    /// The car file.
    pub car: PathBuf,
    /// A second car file to compare with (`--baseline`).
    pub baseline: Option<PathBuf>,
    pub no_3d: bool,
    /// `--link-base`: the car's `summary.md` links its files there, each corner's its own under
    /// `/front` and `/rear`.
    pub link_base: Option<String>,
    pub paper: super::pdf::Paper,
}

/// Whether `path` is a car file (docs/car.md) rather than a corner design: a YAML mapping with a
/// top-level `front` or `rear` key (a design file has neither). A file that cannot be read or is
/// no YAML mapping is not one (the design's loader then says what is wrong with it).
pub fn is_car_file(path: &Path) -> bool {
    let Ok(text) = crate::output::read_bounded(path, crate::design::MAX_FILE_BYTES) else { return false };
    match serde_yaml::from_str::<serde_yaml::Value>(&text) {
        Ok(serde_yaml::Value::Mapping(m)) => m.contains_key("front") || m.contains_key("rear"),
        _ => false,
    }
}

/// How many cornering states the charts draw: 0 g to the car file's largest |lateral_g|.
pub const CHART_STATES: usize = 31;

/// Everything the report says about one car, as plain data.
#[derive(Debug, Clone)]
pub struct CarAnalysis {
    pub car: Car,
    /// SHA-256 of the car file and both corners' bytes (as `wishbone car`'s Parquet metadata).
    pub sha256: String,
    /// Every quantity, at the car file's lateral accelerations.
    pub values: CarValues,
    /// `wishbone car`'s table of `values`.
    pub rows: Vec<CarRow>,
    pub targets: Vec<CarTargetResult>,
    /// The cornering states over 0 … max |lateral_g|, [`CHART_STATES`] of them (for the charts).
    pub curves: CarValues,
}

impl CarAnalysis {
    pub fn targets_met(&self) -> usize {
        self.targets.iter().filter(|t| t.met()).count()
    }

    /// The chart input of this car.
    pub fn curves(&self) -> CarCurves<'_> {
        CarCurves { values: &self.curves, name: &self.car.name }
    }

    /// The static row of `q` on `axle` (`front`, `rear` or `car`).
    pub fn value(&self, q: Quantity, axle: &str) -> Option<Real> {
        self.rows.iter().find(|r| r.quantity == q && r.axle == axle && r.lateral_g.is_none()).and_then(|r| r.value)
    }
}

/// Solves `car` for the report.
pub fn analyse(car: Car) -> Result<CarAnalysis, ReportError> {
    let err = |error| ReportError::Car { file: car.file.clone(), error };
    let values = car::solve(&car, &car.lateral_g).map_err(err)?;
    let top = car.lateral_g.iter().fold(0.0, |m: Real, g| m.max(g.abs()));
    let top = if top > 0.0 { top } else { 1.0 };
    let dense: Vec<Real> = (0..CHART_STATES).map(|i| top * i as Real / (CHART_STATES - 1) as Real).collect();
    let curves = car::solve(&car, &dense).map_err(err)?;
    let rows = car::rows(&values);
    let targets = car::check_targets(&car, &rows);
    Ok(CarAnalysis { sha256: car.content_hash(), car, values, rows, targets, curves })
}

/// The columns of the car's quantities table: front, rear, car.
pub const TABLE_AXLES: [&str; 3] = ["front", "rear", "car"];

/// One static quantity of the table: its value per column (`None` where it has none: a car
/// quantity on an axle, an undefined value) and the baseline's.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueRow {
    pub quantity: Quantity,
    pub values: [Option<Real>; 3],
    pub baseline: Option<[Option<Real>; 3]>,
}

impl ValueRow {
    /// value − baseline, per column.
    pub fn delta(&self, k: usize) -> Option<Real> {
        Some(self.values[k]? - self.baseline?[k]?)
    }
}

/// Every static quantity, in the catalogue's order.
pub fn value_rows(main: &CarAnalysis, baseline: Option<&CarAnalysis>) -> Vec<ValueRow> {
    Quantity::ALL
        .into_iter()
        .filter(|q| matches!(q.scope(), Scope::Car | Scope::Axle))
        .map(|q| {
            let of = |a: &CarAnalysis| TABLE_AXLES.map(|axle| a.value(q, axle));
            ValueRow { quantity: q, values: of(main), baseline: baseline.map(of) }
        })
        .collect()
}

/// The car's charts, as figures.
pub struct CarCharts {
    pub camber: LineChart,
    pub loads: LineChart,
    pub split: StiffnessSplit,
}

impl CarCharts {
    pub fn of(main: &CarAnalysis, baseline: Option<&CarAnalysis>) -> CarCharts {
        let (m, b) = (main.curves(), baseline.map(CarAnalysis::curves));
        CarCharts {
            camber: crate::plot::car::camber_chart(m, b),
            loads: crate::plot::car::loads_chart(m, b),
            split: crate::plot::car::stiffness_split(m, b),
        }
    }
}

/// The charts' file stems under `charts/`, in page order.
pub const CHART_FILES: [&str; 3] = ["car-camber", "car-loads", "car-roll-stiffness"];

/// A finished car report.
#[derive(Debug, Clone)]
pub struct CarReport {
    pub main: CarAnalysis,
    pub baseline: Option<CarAnalysis>,
    pub front: Report,
    pub rear: Report,
    pub files: Vec<OutFile>,
}

impl CarReport {
    /// Whether every target passes: the car's and both corners' (exit 0; else 1).
    pub fn all_targets_met(&self) -> bool {
        self.main.targets.iter().all(CarTargetResult::met) && self.front.all_targets_met() && self.rear.all_targets_met()
    }

    /// (met, total) over the car's and both corners' targets.
    pub fn targets_count(&self) -> (usize, usize) {
        let met = self.main.targets_met() + self.front.main.targets_met() + self.rear.main.targets_met();
        (met, self.main.targets.len() + self.front.main.targets.len() + self.rear.main.targets.len())
    }

    /// Every input file: the car files and their corners (the folder may not replace one).
    pub fn inputs(&self) -> crate::output::Inputs {
        let paths = |a: &CarAnalysis| vec![PathBuf::from(&a.car.file), a.car.front.path.clone(), a.car.rear.path.clone()];
        crate::output::Inputs::new(paths(&self.main).into_iter().chain(self.baseline.iter().flat_map(paths)))
    }
}

/// Loads a car file; a corner design given where a car file belongs is bad input that says so.
fn load_car(path: &Path, role: &str) -> Result<Car, ReportError> {
    if !is_car_file(path) && path.is_file() {
        return Err(ReportError::Design(DesignError {
            file: path.display().to_string(),
            key: String::new(),
            line: None,
            column: None,
            message: format!(
                "{role} is a car report's, so it must be a car file (top-level `front` and `rear`, docs/car.md); this is a corner design"
            ),
        }));
    }
    Ok(Car::load(path)?)
}

/// Builds the whole car report in memory.
pub fn build(opts: &CarOptions, progress: &Progress) -> Result<CarReport, ReportError> {
    let main_car = load_car(&opts.car, "the report's file")?;
    let base_car = opts.baseline.as_deref().map(|b| load_car(b, "--baseline")).transpose()?;
    progress.start(5);
    progress.step("car");
    let main = analyse(main_car)?;
    let baseline = base_car.map(analyse).transpose()?;
    progress.advance();

    let corner = |axle: Axle| -> Result<Report, ReportError> {
        let link_base = opts.link_base.as_ref().map(|b| format!("{}/{}", b.trim_end_matches('/'), axle.as_str()));
        let o = super::Options {
            design: main.car.axle(axle).path.clone(),
            baseline: baseline.as_ref().map(|b| b.car.axle(axle).path.clone()),
            no_3d: opts.no_3d,
            link_base,
            paper: opts.paper,
        };
        super::build(&o, &Progress::quiet())
    };
    progress.step("car views and charts, front and rear corner reports");
    let charts = CarCharts::of(&main, baseline.as_ref());
    let ((front, rear), own) = rayon::join(
        || rayon::join(|| corner(Axle::Front), || corner(Axle::Rear)),
        || -> Result<_, ReportError> {
            let drawn = (!opts.no_3d).then(|| views::render(&main)).transpose()?;
            let images = views::charts(&charts)?;
            Ok((drawn, images))
        },
    );
    let (front, rear, (drawn, images)) = (front?, rear?, own?);
    progress.advance();

    progress.step("car page and summary");
    let mut files = files(&main, baseline.as_ref(), &charts, drawn.as_ref(), &images, (&front, &rear), opts)?;
    for (axle, r) in [("front", &front), ("rear", &rear)] {
        files.extend(r.files.iter().map(|f| OutFile { path: format!("{axle}/{}", f.path), bytes: f.bytes.clone() }));
    }
    progress.advance();
    Ok(CarReport { main, baseline, front, rear, files })
}

/// The car's own files.
fn files(
    main: &CarAnalysis,
    baseline: Option<&CarAnalysis>,
    charts: &CarCharts,
    drawn: Option<&views::CarViews>,
    images: &views::ChartImages,
    axles: (&Report, &Report),
    opts: &CarOptions,
) -> Result<Vec<OutFile>, ReportError> {
    let page = page::render(&page::CarPageInput { main, baseline, views: drawn, charts: images, axles })?;
    let sheet = sheet::compose(main, drawn, images, axles)?;
    let pdf = pdf::car_pdf(opts.paper, main, baseline, charts, drawn, images, axles)?;
    let mut files = vec![
        OutFile { path: "index.html".into(), bytes: page.into_bytes() },
        OutFile { path: "report.png".into(), bytes: sheet },
        OutFile { path: "report.pdf".into(), bytes: pdf },
        OutFile { path: "summary.json".into(), bytes: text::summary_json(main, baseline, axles).into_bytes() },
        OutFile { path: "summary.md".into(), bytes: text::summary_md(main, baseline, axles, opts.link_base.as_deref()).into_bytes() },
        OutFile { path: "targets.xml".into(), bytes: text::targets_xml(main, axles).into_bytes() },
    ];
    if let Some(v) = drawn {
        files.push(OutFile { path: format!("views/{}.png", views::FRONT), bytes: v.front_png.clone() });
        files.push(OutFile { path: format!("views/{}.png", views::SIDE), bytes: v.side_png.clone() });
    }
    for (name, png) in CHART_FILES.iter().zip([&images.camber, &images.loads, &images.split]) {
        files.push(OutFile { path: format!("charts/{name}.png"), bytes: png.clone() });
    }
    Ok(files)
}
