//! The design report (`wishbone report`): one folder a reviewer opens or CI publishes.
//!
//! The pipeline: inputs (a design, optionally a baseline) → an [`Analysis`] of each (plain data:
//! identity, hardpoints, every docs/columns.md quantity at design with its extremes over the travel and
//! rack sweeps, the targets) → images (the 3D views through [`views`], the charts through
//! [`crate::plot`], the one-page sheet through [`sheet`]) → the files of the folder
//! ([`html`], [`summary`], `sweep.csv`) → [`write`], which assembles them in a temporary folder
//! beside the destination and renames it into place.
//!
//! The folder:
//! - `index.html`: self-contained (images as PNG data URIs, CSS inline, no script);
//! - `report.png`: the one-page sheet (A4 portrait at 150 dpi, its resolution stored);
//! - `report.pdf`: the handout for print, vector text and charts, A4 or Letter ([`pdf`]);
//! - `summary.json`: the numbers, at full precision;
//! - `sweep.csv`: the default travel sweep at rack 0 (the same rows as `wishbone sweep DESIGN`);
//! - `targets.xml`: the targets as JUnit XML, one test case each, for CI's test reporters ([`junit`]);
//! - `summary.md`: GitHub-flavoured Markdown for a job summary or a pull-request comment ([`markdown`]);
//! - `corner.glb`: the linkage as binary glTF 2.0 with the bump and steer motions ([`crate::export::gltf`]);
//! - `animations/bump.png`, `animations/steer.png` (front): the motions as looping APNGs, also in the page;
//! - `views/<view>.png` and `charts/<chart>.png`: every image the page shows, as its own file.
//!
//! Same inputs, same bytes: nothing in the folder depends on the time, the machine's paths or the
//! order threads finish in.

pub mod actuation;
pub mod car;
pub mod html;
pub mod inputs;
pub mod junit;
pub mod loads;
pub mod markdown;
pub mod packaging;
pub mod pdf;
pub mod progress;
pub mod roll;
pub mod sensitivity;
pub mod sheet;
pub mod steering;
pub mod summary;
pub mod views;

use crate::columns::{self, Col, Column};
use crate::design::{Axle, Design, DesignError};
use crate::kinematics::{Corner, Metrics, PoseError, RollError};
use crate::math::{Point3, Real};
use crate::output::Inputs;
use crate::picture::{self, palette, to_rgb};
use crate::plot::{self, Chart, PlotError, PlotInput, Subject};
use crate::sweep::{targets_over, write_csv, Sweep, TargetResult};
use progress::Progress;
use rayon::prelude::*;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use crate::VERSION;

/// Chart size on the page, px: the size it is shown at (520 CSS px wide, one pixel a CSS px), so
/// the page carries no pixels it throws away (issue 13: about a third of the bytes of the 2×
/// chart); a little taller than 800 × 560's shape, so the longest y-axis descriptions fit beside
/// the plot at the slot's type.
pub const CHART_SIZE: (u32, u32) = (520, 390);

/// The type of the page's charts, px (ab_glyph's scale: ascent to descent, about 1.16 em), sized
/// for the 520 px slot rather than scaled down with the chart (issue 12: the 2× chart shown at half
/// size had its tick labels at 10 px, 7 px digits): about the 800 × 560 default's type, so tick
/// labels read at 12–13 CSS px, as the page's small print.
pub fn chart_sizes() -> plot::style::Sizes {
    plot::style::Sizes { title: 20.0, subtitle: 14.0, axis_desc: 14.0, tick: 15.0, legend: 14.0, line: 2, marker: 5, px: 1 }
}

/// What to report on.
#[derive(Debug, Clone)]
pub struct Options {
    /// The design file.
    pub design: PathBuf,
    /// A second design to compare with (`--baseline`).
    pub baseline: Option<PathBuf>,
    /// Leave out the 3D views (no graphics adapter needed); the page says so.
    pub no_3d: bool,
    /// Where the folder is published (`--link-base`, checked by [`markdown::link_base`]):
    /// `summary.md` links its files there; without it, it names them.
    pub link_base: Option<String>,
    /// The paper `report.pdf` is laid out for (`--paper`).
    pub paper: pdf::Paper,
}

/// Why no report could be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    Design(#[from] DesignError),
    #[error("{file}: {error}")]
    Pose { file: String, error: PoseError },
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("{file}: {error}")]
    Roll { file: String, error: RollError },
    #[error("{0}\nUse --no-3d for a report without the 3D views.")]
    NoAdapter(String),
    #[error("{0}")]
    Render(String),
    #[error("encoding {what} failed: {message}")]
    Encode { what: String, message: String },
    #[error(transparent)]
    Write(#[from] crate::output::OutputError),
    /// A car (docs/car.md) without an answer: bad input.
    #[error("{file}: {error}")]
    Car { file: String, error: crate::car::CarError },
}

impl ReportError {
    /// docs/commands.md's exit status: 3 when the machine cannot render, encode or write (no adapter, a
    /// graphics failure, disk full, read-only), 2 for bad input (the designs, an output that would
    /// replace an input or someone's folder).
    pub fn exit_code(&self) -> u8 {
        match self {
            ReportError::NoAdapter(_) | ReportError::Render(_) | ReportError::Encode { .. } => 3,
            ReportError::Write(e) => e.exit_code(),
            ReportError::Design(_)
            | ReportError::Pose { .. }
            | ReportError::Plot(_)
            | ReportError::Roll { .. }
            | ReportError::Car { .. } => 2,
        }
    }
}

/// Where a design came from and which revision it is.
#[derive(Debug, Clone)]
pub struct Identity {
    pub name: String,
    /// The file, as given on the command line.
    pub file: String,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    pub axle: Axle,
}

/// One docs/columns.md quantity of a design: its value at design and its extremes over the sweeps.
#[derive(Debug, Clone)]
pub struct Quantity {
    pub column: &'static Column,
    pub design: Option<Real>,
    /// (min, max) over the default travel sweep (rack 0).
    pub travel: Option<(Real, Real)>,
    /// (min, max) over the default rack sweep (travel 0), front only.
    pub rack: Option<(Real, Real)>,
    /// At full droop and full bump: the travel sweep's ends (rack 0).
    pub droop: Option<Real>,
    pub bump: Option<Real>,
    /// At the rack's two ends (travel 0): its most negative and most positive rack, front only.
    pub rack_min: Option<Real>,
    pub rack_max: Option<Real>,
}

/// Everything the report says about one design, as plain data.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub identity: Identity,
    /// The eight hardpoints and the wheel centre W, by their design-file names.
    pub hardpoints: Vec<(&'static str, Point3)>,
    /// Every column that applies to the design, in catalogue order.
    pub quantities: Vec<Quantity>,
    /// The design's targets, in file order.
    pub targets: Vec<TargetResult>,
    /// (−droop, +bump) and the rack range, mm: the sweeps' spans.
    pub travel_span: (Real, Real),
    pub rack_span: Option<(Real, Real)>,
    /// The spring and damper over the travel sweep (docs/actuation.md), when the design has them.
    pub spring: Option<actuation::SpringDamper>,
    /// Every load case solved (docs/loads.md), in file order; empty without a `loads` section.
    pub loads: Vec<crate::kinematics::statics::CaseLoads>,
    /// Every value the design file gave, with where it came from (the Inputs section).
    pub inputs: Vec<inputs::Input>,
    /// The steering at full lock and the turning circle (front, with `vehicle`).
    pub steering: Option<steering::SteerSummary>,
    /// The worst of each clearance over the domain (docs/packaging.md), with a `packaging` section.
    pub packaging: Option<packaging::Clearances>,
}

impl Analysis {
    /// The quantity of column `col`, if it applies to the design.
    pub fn quantity(&self, col: Col) -> Option<&Quantity> {
        self.quantities.iter().find(|q| q.column.id == col)
    }

    /// How many targets pass.
    pub fn targets_met(&self) -> usize {
        self.targets.iter().filter(|t| t.pass).count()
    }

    /// Targets in the order a reader needs them: failures first, then file order.
    pub fn targets_failures_first(&self) -> Vec<&TargetResult> {
        let mut v: Vec<&TargetResult> = self.targets.iter().collect();
        v.sort_by_key(|t| t.pass); // stable: file order within each group
        v
    }
}

fn extremes(values: impl Iterator<Item = Real>) -> Option<(Real, Real)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Analyses one design from its sweeps.
pub fn analyse(design: &Design, corner: &Corner, travel: &Sweep, rack: Option<&Sweep>) -> Result<Analysis, ReportError> {
    let pose_err = |source: PoseError| ReportError::Pose { file: design.file.clone(), error: source };
    let at_design: Metrics = corner.metrics_at(0.0, 0.0).map_err(pose_err)?;
    // Angles are shown continuous with the design value (ρ runs through ±180° on some designs: its
    // range over the rack is −174 … −186°, not −179.8 … 179.4°).
    let unwrap = |c: &Column, v: Real| match (c.kind, c.value(&at_design)) {
        // Whole turns only, so an angle that does not wrap keeps every bit.
        (columns::Kind::Angle, Some(d)) if (v - d).abs() > 180.0 => v - 360.0 * ((v - d) / 360.0).round(),
        _ => v,
    };
    let over = |s: &Sweep, c: &Column| extremes(s.rows.iter().filter_map(|m| c.value(m)).map(|v| unwrap(c, v)));
    let at = |m: Option<&Metrics>, c: &Column| m.and_then(|m| c.value(m)).map(|v| unwrap(c, v));
    let quantities = columns::for_features(design.axle, design.features())
        .into_iter()
        .map(|c| Quantity {
            column: c,
            design: c.value(&at_design),
            travel: over(travel, c),
            rack: rack.and_then(|r| over(r, c)),
            droop: at(travel.rows.first(), c),
            bump: at(travel.rows.last(), c),
            rack_min: at(rack.and_then(|r| r.rows.first()), c),
            rack_max: at(rack.and_then(|r| r.rows.last()), c),
        })
        .collect();
    let mut hardpoints: Vec<(&'static str, Point3)> = design.hardpoints.named().to_vec();
    hardpoints.push(("wheel_center", design.wheel.center));
    // `load` checked that every case solves; one that does not is the design's fault all the same.
    let loads = crate::kinematics::statics::solve_all(design, corner)
        .map_err(|(i, e)| ReportError::Design(design.error_at(&format!("loads.{}", design.loads[i].name), e.to_string())))?;
    let mut targets = targets_over(design, &at_design, &travel.rows, rack.map_or(&[], |r| &r.rows[..]), &loads);
    // `over: surface` (docs/packaging.md): the whole travel × rack domain, which no sweep above holds.
    crate::sweep::over_surface(design, corner, &mut targets).map_err(pose_err)?;
    Ok(Analysis {
        identity: Identity { name: design.name.clone(), file: design.file.clone(), sha256: design.content_hash(), axle: design.axle },
        hardpoints,
        quantities,
        targets,
        travel_span: (-design.travel.droop, design.travel.bump),
        rack_span: design.rack.map(|r| (r.min, r.max)),
        spring: actuation::SpringDamper::from_sweep(design, &at_design, &travel.rows),
        loads,
        inputs: inputs::inputs(design),
        steering: steering::SteerSummary::of(design, corner).map_err(pose_err)?,
        packaging: packaging::Clearances::of(design, corner).map_err(pose_err)?,
    })
}

/// How the charts are grouped on the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    RideBump,
    Steering,
    RollAnti,
    /// The axle in roll (docs/roll.md).
    Roll,
    Surface,
    SpringDamper,
}

impl Group {
    pub const ALL: [Group; 6] = [Group::RideBump, Group::Steering, Group::RollAnti, Group::SpringDamper, Group::Roll, Group::Surface];

    pub fn title(self) -> &'static str {
        match self {
            Group::RideBump => "Ride and bump",
            Group::Steering => "Steering",
            Group::RollAnti => "Roll centre and anti-geometry",
            Group::Roll => "Axle in roll",
            Group::Surface => "Kinematic surface",
            Group::SpringDamper => "Spring and damper",
        }
    }

    /// The charts of the group, in page order.
    pub fn charts(self) -> &'static [Chart] {
        use Chart::*;
        match self {
            Group::RideBump => &[Camber, Toe, Caster, Kpi, CamberGain, HalfTrack, WheelbaseChange, PathFront, PathSide],
            Group::Steering => &[
                SteerAngle,
                Ackermann,
                AckermannInner,
                SteerRatio,
                CamberSteer,
                CasterSteer,
                ScrubRadius,
                ScrubSteer,
                Trail,
                TrailSteer,
                LiftSteer,
            ],
            Group::RollAnti => &[RollCentre, SwingArmFront, IcHeight, SwingArmSide, AntiDive, AntiLift, AntiSquat],
            Group::Roll => &[RollCamber, RollSteer, RollCentrePath, RollCentreLateral],
            Group::Surface => &[SurfaceCamber, SurfaceToe, SurfaceWx, SurfaceWy, SurfaceWz],
            Group::SpringDamper => &[MotionRatio, DamperLength, WheelRate],
        }
    }
}

/// The charts on the sheet: the first [`sheet::chart_slots`] of these that apply.
const SHEET_CHARTS: &[Chart] = &[
    Chart::Camber,
    Chart::Toe,
    Chart::RollCentre,
    Chart::SteerAngle,
    // With an actuation (docs/actuation.md) the sheet shows the spring: these take the last two places.
    Chart::MotionRatio,
    Chart::WheelRate,
    Chart::Ackermann,
    Chart::AntiDive,
    Chart::AntiSquat,
    Chart::Caster,
    Chart::CamberGain,
    Chart::HalfTrack,
    Chart::ScrubRadius,
    Chart::Kpi,
];

/// The rows of the key-metric table (page and sheet); those that do not apply are left out.
pub const KEY_METRICS: &[Col] = &[
    Col::Camber,
    Col::Toe,
    Col::Caster,
    Col::Kpi,
    Col::ScrubRadius,
    Col::Trail,
    Col::KingpinOffsetWc,
    Col::CamberGain,
    Col::BumpSteer,
    Col::RollCenterZ,
    Col::RollCenterGeometricZ,
    Col::AntiDive,
    Col::AntiSquat,
    Col::Ackermann,
    Col::SteerRatio,
];

/// A chart as the page shows it.
#[derive(Debug, Clone)]
pub struct ChartImage {
    pub chart: Chart,
    pub group: Group,
    pub png: Vec<u8>,
    /// Whether the chart draws a target's band (the page says what green bands are only then).
    pub bands: bool,
}

/// The 3D views, or why there are none.
#[derive(Debug, Clone)]
pub enum Views {
    Rendered(Vec<(views::ViewImage, Vec<u8>)>),
    Skipped(String),
}

/// A motion animation of the page (APNG): `bump` and, front only, `steer`.
#[derive(Debug, Clone)]
pub struct Animation {
    /// File stem under `animations/`.
    pub name: &'static str,
    pub title: &'static str,
    pub caption: String,
    pub apng: Vec<u8>,
    /// Pixels (shown at this size).
    pub size: (u32, u32),
}

/// The page's animations: frames per loop and pixel size. Issue 25: smooth, at the views' size,
/// 24 frames a 2.4 s loop (10 a second; it was 12 frames of 320 × 240, which jumped), as the views
/// show the corner, its key at the views' type.
pub const ANIMATION_FRAMES: usize = 24;
pub const ANIMATION_SIZE: (u32, u32) = views::VIEW_SIZE;

/// The bump and (front) steer animations, drawn on `renderer`: one motion's frames are encoded
/// on another thread while the next motion's are drawn.
pub fn animations(renderer: &crate::render::Renderer, design: &Design, corner: &Corner) -> Result<Vec<Animation>, ReportError> {
    use crate::animate::{self, AnimateError, Motion, Request};
    let mut motions = vec![Motion::Bump];
    if design.axle == Axle::Front && design.rack.is_some() {
        motions.push(Motion::Steer);
    }
    let anim_err = |e: AnimateError| match e {
        AnimateError::Pose { file, error: source } => ReportError::Pose { file, error: source },
        e => ReportError::Render(e.to_string()),
    };
    let requests: Vec<Request> = motions
        .iter()
        .map(|&motion| Request { motion, frames: ANIMATION_FRAMES, view: crate::scene::View::Iso, size: ANIMATION_SIZE, cycle_s: 2.4 })
        .collect();
    let mut encoded: Vec<Option<Result<Vec<u8>, AnimateError>>> = (0..requests.len()).map(|_| None).collect();
    rayon::scope(|s| -> Result<(), ReportError> {
        for (req, slot) in requests.iter().zip(encoded.iter_mut()) {
            let frames = animate::frames(renderer, design, corner, req).map_err(anim_err)?;
            s.spawn(move |_| *slot = Some(crate::picture::apng::encode(&frames, req.cycle_s).map_err(AnimateError::from)));
        }
        Ok(())
    })?;
    motions
        .into_iter()
        .zip(encoded)
        .map(|(motion, apng)| {
            let apng = apng.expect("every motion was encoded").map_err(anim_err)?;
            let (title, caption) = match motion {
                Motion::Bump => ("Bump, animated", format!(
                    "The travel sweep there and back, 0 → +{} → −{} → 0 mm at rack 0, {ANIMATION_FRAMES} frames a 2.4 s loop; the design pose ghosted.",
                    display(design.travel.bump), display(design.travel.droop)
                )),
                _ => ("Steer, animated", {
                    let r = design.rack.expect("front with a rack");
                    format!(
                        "The rack sweep there and back, 0 → {} → {} → 0 mm at design travel, {ANIMATION_FRAMES} frames a 2.4 s loop; the design pose ghosted.",
                        display(r.max), display(r.min)
                    )
                }),
            };
            Ok(Animation { name: motion.name(), title, caption, apng, size: ANIMATION_SIZE })
        })
        .collect()
}

/// A file of the report folder: its path relative to the folder, and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutFile {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// A finished report: the analyses and every file of the folder, in a fixed order.
#[derive(Debug, Clone)]
pub struct Report {
    pub main: Analysis,
    pub baseline: Option<Analysis>,
    pub files: Vec<OutFile>,
    /// The figures of `report.pdf`'s charts and its iso view's PNG (`None` with --no-3d): what a
    /// car report's PDF lays out again for this corner ([`pdf::design_pages`]).
    pub pdf_charts: Vec<plot::Figure>,
    pub print_iso: Option<Vec<u8>>,
}

impl Report {
    /// Whether every target of the design passes (exit 0; else 1).
    pub fn all_targets_met(&self) -> bool {
        self.main.targets.iter().all(|t| t.pass)
    }
}

/// A chart's PNG. A line chart in [`palette::LINE_CHART_COLOURS`] ([`palette::encode_reduced`]);
/// a heat map in 256 colours that keep its whole colour map ([`palette::encode_keeping`]), else
/// [`encode_png`].
pub fn encode_chart_png(img: &image::RgbImage, fig: &plot::Figure) -> Result<Vec<u8>, ReportError> {
    let png = match fig.ramp() {
        None => palette::encode_reduced(img, palette::LINE_CHART_COLOURS),
        Some(ramp) => palette::encode_keeping(img, &ramp),
    };
    match png {
        Some(png) => Ok(png),
        None => encode_png(img),
    }
}

/// The What moves what heat map's PNG: in 256 colours that keep its whole colour scale
/// ([`palette::encode_keeping`]), else [`encode_png`].
pub fn encode_sensitivity_png(img: &image::RgbImage) -> Result<Vec<u8>, ReportError> {
    match palette::encode_keeping(img, &plot::sensitivity::ramp()) {
        Some(png) => Ok(png),
        None => encode_png(img),
    }
}

/// A rendered picture's PNG (a 3D view, the sheet):
/// [`palette::encode_reduced`] in 256 colours, else [`encode_png`].
pub fn encode_render_png(img: &image::RgbImage) -> Result<Vec<u8>, ReportError> {
    match palette::encode_reduced(img, 256) {
        Some(png) => Ok(png),
        None => encode_png(img),
    }
}

/// PNG bytes of an RGB image ([`picture::encode_png`]), as the report's error.
pub fn encode_png(img: &image::RgbImage) -> Result<Vec<u8>, ReportError> {
    picture::encode_png(img).map_err(|e| ReportError::Encode { what: e.what.into(), message: e.message })
}

/// A thread joined when dropped, so that no early return leaves it running: a process that exits
/// while a graphics driver is still setting up can crash in its teardown.
struct JoinedOnDrop<T>(Option<std::thread::JoinHandle<T>>);

impl<T> JoinedOnDrop<T> {
    fn join(mut self) -> std::thread::Result<T> {
        self.0.take().expect("a thread is joined once").join()
    }
}

impl<T> Drop for JoinedOnDrop<T> {
    fn drop(&mut self) {
        if let Some(h) = self.0.take() {
            let _ = h.join();
        }
    }
}

/// Builds the whole report in memory: sweeps, views, charts, sheet, page, summary.
pub fn build(opts: &Options, progress: &Progress) -> Result<Report, ReportError> {
    // As every command loads a design: its own travel and rack ranges must be reachable.
    let (main_design, main_corner) = crate::load(&opts.design)?;
    let baseline = opts.baseline.as_deref().map(crate::load).transpose()?;

    // The device opens on a thread of its own (tens of milliseconds, most of it compiling the
    // pipelines) while the sweeps run and the charts start; the views wait for it. Without a
    // device (and without --no-3d) the report fails as soon as the stages beside it end.
    let opening = (!opts.no_3d).then(|| JoinedOnDrop(Some(std::thread::spawn(views::ViewRenderer::open))));

    let charts_wanted = applicable_charts(&main_design);
    let view_count = if opening.is_some() {
        views::count(&main_design) + 1 + usize::from(!main_design.loads.is_empty()) + usize::from(main_design.packaging.is_some())
    } else {
        0
    };
    progress.start(2 + view_count + charts_wanted.len() + 2);

    progress.step("sweeps");
    let (main_travel, main_rack) = sweeps(&main_design, &main_corner)?;
    let main = analyse(&main_design, &main_corner, &main_travel, main_rack.as_ref())?;
    let mut sweep_csv = Vec::new();
    write_csv(&main_travel, &mut sweep_csv).map_err(|e| ReportError::Encode { what: "sweep.csv".into(), message: e.to_string() })?;
    progress.advance();

    progress.step("baseline");
    let (base_analysis, base_subject) = match baseline {
        Some((d, c)) => {
            let (t, r) = sweeps(&d, &c)?;
            let a = analyse(&d, &c, &t, r.as_ref())?;
            (Some(a), Some(Arc::new(Subject::new(d, c).with_travel_sweep(t))))
        }
        None => (None, None),
    };
    progress.advance();

    let main_subject = Arc::new(Subject::new(main_design.clone(), main_corner.clone()).with_travel_sweep(main_travel));
    let input = PlotInput { main: main_subject, baseline: base_subject };
    let sheet_charts: Vec<Chart> =
        SHEET_CHARTS.iter().copied().filter(|c| c.not_applicable(&main_design).is_none()).take(sheet::chart_slots(&main)).collect();
    let stage = Stage {
        design: &main_design,
        corner: &main_corner,
        main: &main,
        baseline: base_analysis.as_ref(),
        input: &input,
        sheet_charts: &sheet_charts,
        progress,
        link_base: opts.link_base.as_deref(),
        paper: opts.paper,
    };

    // The views (one device, frame after frame) on one thread while the charts draw on the rest,
    // and What moves what (docs/sensitivity.md: some hundreds of re-solved designs) beside them, so no core
    // waits for another stage.
    let ((drawn, charts), beside) =
        rayon::join(|| rayon::join(|| stage.draw_3d(opening), || stage.draw_charts(&charts_wanted)), || stage.beside());
    let (drawn, charts, beside) = (drawn?, charts?, beside?);

    progress.step("page and summary");
    let print_iso = drawn.print_iso.clone();
    let (files, pdf_charts) = stage.files(sweep_csv, drawn, charts, beside)?;
    progress.advance();
    Ok(Report { main, baseline: base_analysis, files, pdf_charts, print_iso })
}

/// The charts of the page that apply to `d`, by group.
fn applicable_charts(d: &Design) -> Vec<(Group, Chart)> {
    Group::ALL.iter().flat_map(|g| g.charts().iter().map(move |c| (*g, *c))).filter(|(_, c)| c.not_applicable(d).is_none()).collect()
}

/// The travel sweep and (front) the rack sweep of a design, as the report's error.
fn sweeps(d: &Design, c: &Corner) -> Result<(Sweep, Option<Sweep>), ReportError> {
    let pose_err = |source: PoseError| ReportError::Pose { file: d.file.clone(), error: source };
    let t = Sweep::travel(c, d).map_err(pose_err)?;
    let r = Sweep::rack(c, d).transpose().map_err(pose_err)?;
    Ok((t, r))
}

/// What the stages after the sweeps share: the design, its analysis, the charts' input.
struct Stage<'a> {
    design: &'a Design,
    corner: &'a Corner,
    main: &'a Analysis,
    baseline: Option<&'a Analysis>,
    input: &'a PlotInput,
    sheet_charts: &'a [Chart],
    progress: &'a Progress,
    /// `--link-base`, for `summary.md`.
    link_base: Option<&'a str>,
    /// `--paper`, for `report.pdf`.
    paper: pdf::Paper,
}

/// What the renderer's thread makes: the views, the sheet's PNG, the animations and each load
/// case's coloured view (PNG).
struct Drawn3d {
    views: Views,
    sheet: Vec<u8>,
    /// The iso view for `report.pdf` at [`pdf::PRINT_ISO_SIZE`], PNG.
    print_iso: Option<Vec<u8>>,
    animations: Vec<Animation>,
    loads: Vec<Vec<u8>>,
    /// The Packaging section's views (PNG), in [`packaging::WHICH`] order; empty without them.
    packaging: Vec<Vec<u8>>,
}

/// What is made beside the views and charts: What moves what (its levers and heat map), the
/// roll summaries and the glTF.
struct Beside {
    levers: Vec<sensitivity::Levers>,
    sensitivity_png: Vec<u8>,
    roll: (roll::RollSummary, Option<roll::RollSummary>),
    glb: Vec<u8>,
    /// The Packaging section's heat maps (PNG), in [`packaging::WHICH`] order.
    packaging_charts: Vec<Option<Vec<u8>>>,
}

impl Stage<'_> {
    /// The handout sheet (report.png): its charts, the iso view (if drawn) and the tables.
    fn sheet(&self, iso: Option<&image::RgbImage>) -> Result<Vec<u8>, ReportError> {
        self.progress.step("sheet");
        let small = self
            .sheet_charts
            .par_iter()
            .map(|&c| Ok(plot::render_rgb(&plot::figure(c, self.input)?, sheet::CHART_SIZE)?))
            .collect::<Result<Vec<_>, ReportError>>()?;
        let png = sheet::with_resolution(&encode_render_png(&sheet::compose(self.main, self.baseline, iso, &small)?)?);
        self.progress.advance();
        Ok(png)
    }

    /// The 3D views, the load cases' views and the animations on the device's thread, their
    /// encoding and the sheet on the others; without a device (--no-3d), the sheet alone.
    fn draw_3d(&self, opening: Option<JoinedOnDrop<Result<views::ViewRenderer, views::ViewError>>>) -> Result<Drawn3d, ReportError> {
        let Some(opening) = opening else {
            let views = Views::Skipped("the report was made with --no-3d".into());
            return Ok(Drawn3d {
                views,
                sheet: self.sheet(None)?,
                print_iso: None,
                animations: Vec::new(),
                loads: Vec::new(),
                packaging: Vec::new(),
            });
        };
        let r = &opening
            .join()
            .unwrap_or_else(|_| Err(views::ViewError::NoAdapter("the thread opening the device panicked".into())))
            .map_err(|e| ReportError::NoAdapter(e.to_string()))?;
        self.progress.step("3D views");
        let (imgs, sheet_iso) = r.render_all(self.design, self.corner, sheet::ISO_SIZE, |_| self.progress.advance()).map_err(view_error)?;
        let sheet_iso = to_rgb(&sheet_iso);
        let print_iso = r.render_iso(self.design, self.corner, pdf::PRINT_ISO_SIZE).map_err(view_error)?;
        self.progress.advance();
        let load_views = r.render_loads(self.design, self.corner, &self.main.loads).map_err(view_error)?;
        if !load_views.is_empty() {
            self.progress.advance();
        }
        let packaging_views = match &self.main.packaging {
            Some(c) => {
                let v = r.render_packaging(self.design, self.corner, c).map_err(view_error)?;
                self.progress.advance();
                v
            }
            None => Vec::new(),
        };
        // This thread draws the animations while the others encode the views and make the sheet.
        let (animations, rest) = rayon::join(
            || animations(r.renderer(), self.design, self.corner),
            || -> Result<_, ReportError> {
                let encoded = imgs
                    .into_par_iter()
                    .map(|v| {
                        let png = encode_render_png(&to_rgb(&v.image))?;
                        Ok((v, png))
                    })
                    .collect::<Result<Vec<_>, ReportError>>()?;
                let loads = load_views.par_iter().map(|v| encode_render_png(&to_rgb(v))).collect::<Result<Vec<_>, _>>()?;
                let packaging = packaging_views.par_iter().map(|v| encode_render_png(&to_rgb(v))).collect::<Result<Vec<_>, _>>()?;
                let (sheet, print_iso) = rayon::join(|| self.sheet(Some(&sheet_iso)), || encode_render_png(&to_rgb(&print_iso)));
                Ok((encoded, sheet?, print_iso?, loads, packaging))
            },
        );
        let ((encoded, sheet, print_iso, loads, packaging), animations) = (rest?, animations?);
        Ok(Drawn3d { views: Views::Rendered(encoded), sheet, print_iso: Some(print_iso), animations, loads, packaging })
    }

    /// The page's charts, in parallel.
    fn draw_charts(&self, wanted: &[(Group, Chart)]) -> Result<Vec<ChartImage>, ReportError> {
        self.progress.step("charts");
        wanted
            .par_iter()
            .map(|&(group, chart)| {
                let fig = plot::figure(chart, self.input)?;
                let img = plot::render_rgb_with(&fig, CHART_SIZE, chart_sizes())?;
                let png = encode_chart_png(&img, &fig)?;
                self.progress.advance();
                let bands = matches!(&fig, plot::Figure::Lines(l) if !l.bands.is_empty());
                Ok(ChartImage { chart, group, png, bands })
            })
            .collect()
    }

    /// What moves what (docs/sensitivity.md): the design's sensitivities, in words and as a heat map; and the
    /// rest that needs neither views nor charts (roll, the glTF).
    fn beside(&self) -> Result<Beside, ReportError> {
        let sens_rows = crate::kinematics::sensitivity::sensitivities(self.design);
        let levers = sensitivity::levers(&sens_rows);
        let sensitivity_img = plot::sensitivity::heat_map_with(
            &sens_rows,
            sensitivity::chart_size(plot::sensitivity::coordinates(&sens_rows).len()),
            sensitivity::chart_sizes(),
        )?;
        let sensitivity_png = encode_sensitivity_png(&sensitivity_img)?;
        let roll_of =
            |d: &Design, c: &Corner| roll::RollSummary::of(c).map_err(|source| ReportError::Roll { file: d.file.clone(), error: source });
        let roll_main = roll_of(self.design, self.corner)?;
        let roll_base = match &self.input.baseline {
            Some(b) => Some(roll_of(&b.design, &b.corner)?),
            None => None,
        };
        let glb = crate::export::gltf::export(self.design, self.corner, false).map_err(|e| match e {
            crate::export::gltf::ExportError::Pose { file, error } => ReportError::Pose { file, error },
            crate::export::gltf::ExportError::Roll { file, error } => ReportError::Roll { file, error },
        })?;
        let packaging_charts = match &self.main.packaging {
            Some(c) => packaging::charts(self.design, self.corner, c)?,
            None => Vec::new(),
        };
        Ok(Beside { levers, sensitivity_png, roll: (roll_main, roll_base), glb, packaging_charts })
    }

    /// The page, the summaries and every file of the report, in its layout.
    fn files(
        &self,
        sweep_csv: Vec<u8>,
        drawn: Drawn3d,
        charts: Vec<ChartImage>,
        beside: Beside,
    ) -> Result<(Vec<OutFile>, Vec<plot::Figure>), ReportError> {
        let skipped_charts: Vec<(Chart, String)> =
            Group::ALL.iter().flat_map(|g| g.charts().iter()).filter_map(|c| c.not_applicable(self.design).map(|r| (*c, r))).collect();
        let packaging_page = self.main.packaging.as_ref().map(|c| {
            packaging::page(self.design, c, &drawn.packaging, &beside.packaging_charts, |png| (html::data_uri(png), html::png_size(png)))
        });
        let page = html::render(&html::PageInput {
            main: self.main,
            baseline: self.baseline,
            views: &drawn.views,
            charts: &charts,
            skipped_charts: &skipped_charts,
            roll: (&beside.roll.0, beside.roll.1.as_ref()),
            animations: &drawn.animations,
            levers: (&beside.levers, &beside.sensitivity_png),
            load_views: &drawn.loads,
            packaging: packaging_page.as_ref(),
        })?;
        let figures = self.sheet_charts.iter().map(|&c| plot::figure(c, self.input)).collect::<Result<Vec<_>, _>>()?;
        let pdf = pdf::design_pdf(
            self.paper,
            &pdf::DesignPages { main: self.main, baseline: self.baseline, charts: &figures, iso_png: drawn.print_iso.as_deref() },
        )?;
        let summary = summary::to_json(self.main, self.baseline);
        let id = &self.main.identity;
        let targets_xml = junit::to_xml(&junit::Suite { name: &id.name, file: &id.file, sha256: &id.sha256 }, &self.main.targets);
        let summary_md = markdown::render(
            self.main,
            self.baseline,
            (&beside.roll.0, beside.roll.1.as_ref()),
            markdown::Links { glb: true, base: self.link_base },
        );

        let mut files = vec![
            OutFile { path: "index.html".into(), bytes: page.into_bytes() },
            OutFile { path: "report.png".into(), bytes: drawn.sheet },
            OutFile { path: "report.pdf".into(), bytes: pdf },
            OutFile { path: "summary.json".into(), bytes: summary.into_bytes() },
            OutFile { path: "sweep.csv".into(), bytes: sweep_csv },
            OutFile { path: "targets.xml".into(), bytes: targets_xml.into_bytes() },
            OutFile { path: "summary.md".into(), bytes: summary_md.into_bytes() },
            OutFile { path: "corner.glb".into(), bytes: beside.glb },
        ];
        if let Views::Rendered(v) = drawn.views {
            files.extend(v.into_iter().map(|(v, png)| OutFile { path: format!("views/{}.png", v.name), bytes: png }));
        }
        files.extend(drawn.animations.into_iter().map(|a| OutFile { path: format!("animations/{}.png", a.name), bytes: a.apng }));
        files.extend(
            self.main
                .loads
                .iter()
                .zip(drawn.loads)
                .map(|(c, png)| OutFile { path: format!("views/{}", loads::view_file(&c.case)), bytes: png }),
        );
        files.extend(charts.into_iter().map(|c| OutFile { path: format!("charts/{}.png", c.chart.name()), bytes: c.png }));
        files.push(OutFile { path: sensitivity::CHART_FILE.into(), bytes: beside.sensitivity_png });
        for (w, png) in packaging::WHICH.iter().zip(drawn.packaging) {
            files.push(OutFile { path: packaging::view_file(*w), bytes: png });
        }
        for (w, png) in packaging::WHICH.iter().zip(beside.packaging_charts) {
            if let Some(png) = png {
                files.push(OutFile { path: packaging::chart_file(*w), bytes: png });
            }
        }
        Ok((files, figures))
    }
}

fn view_error(e: views::ViewError) -> ReportError {
    match e {
        views::ViewError::NoAdapter(m) => ReportError::NoAdapter(m),
        views::ViewError::Pose { file, error: source } => ReportError::Pose { file, error: source },
        e @ views::ViewError::Render { .. } => ReportError::Render(e.to_string()),
    }
}

/// Writes `report`'s files as the folder `dir` (see [`crate::output::write_folder`]), never
/// replacing a folder that holds one of `inputs`.
pub fn write(dir: &Path, inputs: &Inputs, report: &Report) -> Result<(), ReportError> {
    crate::output::write_folder(dir, inputs, report.files.iter().map(|f| Ok((f.path.as_str(), f.bytes.as_slice()))))
        .map_err(ReportError::Write)
}

/// Writes the folder `dir` from `entries` (relative path, bytes) whole or not at all (see
/// [`crate::output::write_folder`]).
pub fn write_entries<'a>(
    dir: &Path,
    entries: impl IntoIterator<Item = io::Result<(&'a str, &'a [u8])>>,
) -> Result<(), crate::output::OutputError> {
    crate::output::write_folder(dir, &Inputs::default(), entries)
}

pub use crate::format::{display, fixed};

/// A target's required range, `min … max unit`, for people (see [`crate::format::bounds`]):
/// the same text on the page, the sheet, `summary.md` and in `targets.xml`.
pub fn range_text(t: &TargetResult) -> String {
    let unit = t.target.measure.unit();
    crate::format::bounds(t.target.min, t.target.max, unit, t.min.is_finite().then(|| t.worst()))
}

/// What a target found over its scope, for people: the one value, or `min … max`, with the unit;
/// `no value` where the quantity has none.
pub fn found_text(t: &TargetResult) -> String {
    let unit = t.target.measure.unit();
    if !t.min.is_finite() || !t.max.is_finite() {
        return "no value".into();
    }
    format!("{} {unit}", crate::format::span(t.min, t.max, |v| fixed(v, unit))).trim_end().to_string()
}

/// Where a target's worst value lies, in words: `at design`, `at travel -30 mm, rack 0 mm`,
/// `in case braking`; empty where it has no value.
pub fn worst_at_text(t: &TargetResult) -> String {
    use crate::design::TargetScope;
    match (&t.worst_at, t.target.scope) {
        (None, _) => String::new(),
        (Some(_), TargetScope::Design) => "at design".into(),
        (Some(crate::sweep::WorstAt::Pose { travel, rack }), _) => {
            format!("at travel {} mm, rack {} mm", fixed(*travel, "mm"), fixed(*rack, "mm"))
        }
        (Some(crate::sweep::WorstAt::Case(c)), _) => format!("in case {c}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dropping the handle waits for the thread (an early return of `build` must not leave the
    /// device thread running); `join` gives its result. Fails when the drop only detaches it.
    #[test]
    fn a_thread_is_joined_when_its_handle_drops() {
        use std::sync::atomic::{AtomicBool, Ordering};
        static DONE: AtomicBool = AtomicBool::new(false);
        let t = JoinedOnDrop(Some(std::thread::spawn(|| {
            std::thread::sleep(std::time::Duration::from_millis(50));
            DONE.store(true, Ordering::SeqCst);
        })));
        drop(t);
        assert!(DONE.load(Ordering::SeqCst), "the drop did not wait");
        assert_eq!(JoinedOnDrop(Some(std::thread::spawn(|| 7))).join().unwrap(), 7);
    }

    #[test]
    fn angle_ranges_are_continuous_with_the_design() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let (travel, rack) = (Sweep::travel(&corner, &design).unwrap(), Sweep::rack(&corner, &design).unwrap().unwrap());
        let a = analyse(&design, &corner, &travel, Some(&rack)).unwrap();
        let rho = a.quantity(Col::Rho).unwrap();
        let (d, (lo, hi)) = (rho.design.unwrap(), rho.rack.unwrap());
        // ρ passes −180° over the rack on this design: shown as one interval through the design value.
        assert!(lo < -180.0 && lo <= d && d <= hi && hi - lo < 180.0, "ρ over rack {lo} … {hi}, design {d}");
        // An angle that does not wrap keeps its exact values.
        let camber = a.quantity(Col::Camber).unwrap();
        let raw = travel.values(Col::Camber).unwrap();
        assert_eq!(camber.travel.unwrap().0, raw.iter().copied().fold(f64::INFINITY, f64::min));
    }

    #[test]
    fn every_chart_is_in_one_group() {
        for c in Chart::all() {
            let n = Group::ALL.iter().filter(|g| g.charts().contains(&c)).count();
            assert_eq!(n, 1, "{}", c.name());
        }
    }
}
