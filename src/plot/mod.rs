//! 2D charts of a corner (plotters): the curves an engineer reads values from.
//!
//! The pipeline: a [`PlotInput`] (the design, its corner and, computed once on first use, its
//! sweeps and surface; optionally a baseline design) → a [`Figure`] (plain data: series, bands,
//! axes, a grid of values) → pixels through plotters' bitmap backend or an SVG string. One file per
//! family builds its figures (`travel`, `steer`, `path`, `surface`); `lines` and `surface` draw them;
//! `style` holds the one palette, the embedded font and the sizes.

mod actuation;
pub mod car;
pub mod clearance;
mod contour;
mod lines;
mod path;
mod roll;
pub mod scale;
pub mod sensitivity;
mod steer;
pub mod style;
mod surface;
pub mod text;
mod travel;

pub use lines::{Band, LineChart, Series};
pub use surface::{colour as heat_colour, ramp as heat_ramp, HeatMap};

use crate::columns::Col;
use crate::design::{Axle, Design, DesignError, TargetScope};
use crate::format::shortest;
use crate::kinematics::{Corner, PoseError, RollError};
use crate::sweep::{RollSweep, Sweep};
use image::{RgbImage, RgbaImage};
use plotters::prelude::*;
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// Chart families: what the x axis is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Against wheel travel (rack 0).
    Travel,
    /// Against rack travel (travel 0), front only.
    Steer,
    /// The wheel-centre path, front and side view.
    Path,
    /// Heat maps over the seed's (λ, rack) grid, front only.
    Surface,
    /// The axle in roll (docs/roll.md): against the roll angle, rack 0.
    Roll,
}

impl Family {
    pub fn as_str(self) -> &'static str {
        match self {
            Family::Travel => "travel",
            Family::Steer => "steer",
            Family::Path => "path",
            Family::Surface => "surface",
            Family::Roll => "roll",
        }
    }
}

/// Every chart `wishbone plot` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Chart {
    Camber,
    Toe,
    Caster,
    Kpi,
    ScrubRadius,
    Trail,
    RollCentre,
    HalfTrack,
    WheelbaseChange,
    CamberGain,
    AntiDive,
    AntiSquat,
    AntiLift,
    SwingArmFront,
    SwingArmSide,
    IcHeight,
    SteerAngle,
    Ackermann,
    SteerRatio,
    CamberSteer,
    CasterSteer,
    AckermannInner,
    TrailSteer,
    ScrubSteer,
    LiftSteer,
    PathFront,
    PathSide,
    SurfaceCamber,
    SurfaceToe,
    SurfaceWx,
    SurfaceWy,
    SurfaceWz,
    MotionRatio,
    DamperLength,
    WheelRate,
    RollCamber,
    RollSteer,
    RollCentrePath,
    RollCentreLateral,
}

/// A chart's name, family and one line on what it shows.
#[derive(Debug, Clone, Copy)]
pub struct ChartInfo {
    pub chart: Chart,
    pub name: &'static str,
    pub family: Family,
    pub description: &'static str,
}

macro_rules! info {
    ($c:ident, $name:literal, $fam:ident, $desc:literal) => {
        ChartInfo { chart: Chart::$c, name: $name, family: Family::$fam, description: $desc }
    };
}

/// The catalogue, in the order `--list` prints and a report lays out.
pub static CATALOGUE: &[ChartInfo] = &[
    info!(Camber, "camber", Travel, "camber angle against wheel travel"),
    info!(Toe, "toe", Travel, "toe angle against wheel travel: the bump-steer curve"),
    info!(Caster, "caster", Travel, "caster angle against wheel travel"),
    info!(Kpi, "kpi", Travel, "kingpin inclination against wheel travel"),
    info!(ScrubRadius, "scrub-radius", Travel, "scrub radius at the ground against wheel travel"),
    info!(Trail, "trail", Travel, "trail at the ground, along the wheel's heading, against wheel travel"),
    info!(RollCentre, "roll-centre", Travel, "roll-centre height, kinematic and geometric estimate, against wheel travel"),
    info!(HalfTrack, "half-track", Travel, "half-track change (contact patch, lateral) against wheel travel"),
    info!(WheelbaseChange, "wheelbase-change", Travel, "wheelbase change (contact patch, fore-aft) against wheel travel"),
    info!(CamberGain, "camber-gain", Travel, "camber gain d camber / d travel against wheel travel"),
    info!(AntiDive, "anti-dive", Travel, "anti-dive against wheel travel (front, needs vehicle)"),
    info!(AntiSquat, "anti-squat", Travel, "anti-squat against wheel travel (rear, needs vehicle)"),
    info!(AntiLift, "anti-lift", Travel, "anti-lift under drive against wheel travel (front, needs vehicle.drive_front_fraction)"),
    info!(SwingArmFront, "fvsa", Travel, "front-view swing-arm length against wheel travel"),
    info!(SwingArmSide, "svsa", Travel, "side-view swing-arm length against wheel travel"),
    info!(IcHeight, "ic-height", Travel, "front- and side-view instant-centre heights against wheel travel"),
    info!(SteerAngle, "steer-angle", Steer, "steer angle of the left wheel and the mirrored right wheel against rack travel (front)"),
    info!(Ackermann, "ackermann", Steer, "Ackermann percentage against rack travel (front, needs vehicle)"),
    info!(SteerRatio, "steer-ratio", Steer, "steering ratio, steer angle per mm of rack, against rack travel (front)"),
    info!(CamberSteer, "camber-steer", Steer, "camber under steer: camber against rack travel (front)"),
    info!(CasterSteer, "caster-steer", Steer, "caster under steer: caster against rack travel (front)"),
    info!(
        AckermannInner,
        "ackermann-inner",
        Steer,
        "the outer wheel's steer angle against the inner's, with parallel steer and 100 % Ackermann (front, needs vehicle)"
    ),
    info!(TrailSteer, "trail-steer", Steer, "trail at the ground against rack travel (front)"),
    info!(ScrubSteer, "scrub-steer", Steer, "scrub radius at the ground against rack travel (front)"),
    info!(LiftSteer, "wheel-lift-steer", Steer, "wheel lift (jacking): the contact point's height against rack travel, W_z held (front)"),
    info!(PathFront, "path-front", Path, "wheel-centre path over the travel sweep, front view (y, z)"),
    info!(PathSide, "path-side", Path, "wheel-centre path over the travel sweep, side view (x, z)"),
    info!(
        SurfaceCamber,
        "surface-camber", Surface, "kinematic surface: camber over the (lambda, rack) grid, heat map with contours (front)"
    ),
    info!(SurfaceToe, "surface-toe", Surface, "kinematic surface: toe over the (lambda, rack) grid, heat map with contours (front)"),
    info!(SurfaceWx, "surface-wx", Surface, "kinematic surface: wheel centre x over the (lambda, rack) grid (front)"),
    info!(SurfaceWy, "surface-wy", Surface, "kinematic surface: wheel centre y over the (lambda, rack) grid (front)"),
    info!(SurfaceWz, "surface-wz", Surface, "kinematic surface: wheel centre z over the (lambda, rack) grid (front)"),
    info!(MotionRatio, "motion-ratio", Travel, "motion ratio, damper over wheel, against wheel travel (needs actuation)"),
    info!(DamperLength, "damper-length", Travel, "damper eye-to-eye length against wheel travel, with its limits (needs actuation)"),
    info!(WheelRate, "wheel-rate", Travel, "wheel rate and ride rate against wheel travel (needs actuation with a spring rate)"),
    info!(RollCamber, "roll-camber", Roll, "the axle in roll: camber to the ground of the left and right wheel against roll angle"),
    info!(RollSteer, "roll-steer", Roll, "the axle in roll: roll steer (mean steer of both wheels) against roll angle"),
    info!(
        RollCentrePath,
        "roll-centre-path", Roll, "the axle in roll: the roll centre's path, lateral position against height, one point per roll angle"
    ),
    info!(
        RollCentreLateral,
        "roll-centre-lateral", Roll, "the axle in roll: the roll centre's lateral position against the outer (right) wheel's travel"
    ),
];

impl Chart {
    /// Every chart, in catalogue order.
    pub fn all() -> impl Iterator<Item = Chart> {
        CATALOGUE.iter().map(|i| i.chart)
    }

    pub fn info(self) -> &'static ChartInfo {
        CATALOGUE.iter().find(|i| i.chart == self).expect("every chart is in the catalogue")
    }

    pub fn name(self) -> &'static str {
        self.info().name
    }

    pub fn family(self) -> Family {
        self.info().family
    }

    /// The chart called `name`.
    pub fn from_name(name: &str) -> Option<Chart> {
        CATALOGUE.iter().find(|i| i.name == name).map(|i| i.chart)
    }

    /// Why the chart does not apply to `design`, if it does not.
    pub fn not_applicable(self, design: &Design) -> Option<String> {
        let front = design.axle == Axle::Front;
        let vehicle = design.vehicle.is_some();
        if actuation::is_actuation(self) {
            return actuation::not_applicable(self, design);
        }
        match self {
            Chart::AntiDive if !front => Some("anti-dive is a front-axle quantity; this is a rear corner (use anti-squat)".into()),
            Chart::AntiSquat if front => Some("anti-squat is a rear-axle quantity; this is a front corner (use anti-dive)".into()),
            Chart::AntiLift if !front => Some("anti-lift is a front-axle quantity here (a rear corner's drive is anti-squat)".into()),
            Chart::AntiLift if !design.features().drive => {
                Some("it needs the design's `vehicle.drive_front_fraction`, which this design does not give".into())
            }
            Chart::AntiDive | Chart::AntiSquat if !vehicle => {
                Some("it needs the design's `vehicle` (wheelbase, cg_height, brake_front_fraction), which this design does not give".into())
            }
            _ if !front && matches!(self.family(), Family::Steer | Family::Surface) => {
                Some("a rear corner has no rack, so there is no steering sweep or (λ, rack) surface".into())
            }
            Chart::Ackermann | Chart::AckermannInner if !vehicle => {
                Some("Ackermann needs the design's `vehicle` (its wheelbase), which this design does not give".into())
            }
            _ => None,
        }
    }
}

/// Output formats, chosen by the file extension of `-o`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    /// `.png` or `.svg` (any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            _ => None,
        }
    }
}

/// Why a chart could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    #[error("chart `{chart}` does not apply to {design}: {reason}")]
    NotApplicable { chart: &'static str, design: String, reason: String },
    #[error("{design}: {error}")]
    Pose { design: String, error: PoseError },
    #[error("{design}: {error}")]
    Roll { design: String, error: RollError },
    #[error("chart size {w}×{h} px is outside 200×150 … 8000×8000")]
    Size { w: u32, h: u32 },
    #[error("drawing chart `{chart}` failed: {message}")]
    Draw { chart: &'static str, message: String },
    #[error("encoding PNG failed: {0}")]
    Encode(String),
}

/// A design with its corner, and its sweeps computed once on first use.
#[derive(Debug)]
pub struct Subject {
    pub design: Design,
    pub corner: Corner,
    travel: OnceLock<Result<Sweep, PoseError>>,
    steer: OnceLock<Result<steer::SteerSweep, PoseError>>,
    surface: OnceLock<Result<surface::SurfaceGrid, PoseError>>,
    roll: OnceLock<Result<RollSweep, RollError>>,
}

impl Subject {
    pub fn new(design: Design, corner: Corner) -> Subject {
        Subject { design, corner, travel: OnceLock::new(), steer: OnceLock::new(), surface: OnceLock::new(), roll: OnceLock::new() }
    }

    /// Reads a design file and sets up its corner.
    pub fn load(path: &Path) -> Result<Subject, DesignError> {
        let (design, corner) = crate::load(path)?;
        Ok(Subject::new(design, corner))
    }

    /// Uses an already-computed default travel sweep (`Sweep::travel`), e.g. the report's.
    pub fn with_travel_sweep(self, sweep: Sweep) -> Subject {
        let _ = self.travel.set(Ok(sweep));
        self
    }

    fn pose_err(&self, e: &PoseError) -> PlotError {
        PlotError::Pose { design: self.design.file.clone(), error: e.clone() }
    }

    /// The default travel sweep (rack 0, −droop … +bump).
    pub fn travel(&self) -> Result<&Sweep, PlotError> {
        self.travel.get_or_init(|| Sweep::travel(&self.corner, &self.design)).as_ref().map_err(|e| self.pose_err(e))
    }

    fn steer(&self) -> Result<&steer::SteerSweep, PlotError> {
        self.steer.get_or_init(|| steer::SteerSweep::compute(&self.corner, &self.design)).as_ref().map_err(|e| self.pose_err(e))
    }

    fn surface(&self) -> Result<&surface::SurfaceGrid, PlotError> {
        self.surface.get_or_init(|| surface::SurfaceGrid::compute(&self.corner, &self.design)).as_ref().map_err(|e| self.pose_err(e))
    }

    /// The default roll sweep (−3° … 3°, 61 angles, rack 0).
    pub fn roll(&self) -> Result<&RollSweep, PlotError> {
        self.roll
            .get_or_init(|| crate::sweep::report_roll(&self.corner).and_then(|r| RollSweep::run(&self.corner, &r, &[0.0])))
            .as_ref()
            .map_err(|e| PlotError::Roll { design: self.design.file.clone(), error: e.clone() })
    }

    /// How the design is named in legends.
    fn label(&self) -> String {
        self.design.name.clone()
    }

    /// The design's targets on `quantity` that a chart over `scope` shows (the sweep's own scope
    /// and the design position, which every sweep passes through).
    fn bands(&self, quantity: Col, scope: TargetScope, unit: &str) -> Vec<(TargetScope, f64, f64, String)> {
        self.design
            .targets
            .iter()
            .filter(|t| t.measure.col() == Some(quantity) && (t.scope == scope || t.scope == TargetScope::Design))
            .map(|t| {
                let label = format!("target {}: {} … {} {unit}", t.scope.text(), shortest(t.min), shortest(t.max));
                (t.scope, t.min, t.max, label)
            })
            .collect()
    }
}

/// What a chart is drawn from: the design and, with `--baseline`, a second design overlaid.
/// Subjects are shared (`Arc`), so one design's sweeps serve the charts with and without a
/// baseline alike.
#[derive(Debug, Clone)]
pub struct PlotInput {
    pub main: Arc<Subject>,
    pub baseline: Option<Arc<Subject>>,
}

impl PlotInput {
    pub fn new(main: impl Into<Arc<Subject>>, baseline: Option<impl Into<Arc<Subject>>>) -> PlotInput {
        PlotInput { main: main.into(), baseline: baseline.map(Into::into) }
    }

    /// The designs to draw, baseline first (so the design draws on top), with their colours;
    /// a baseline the chart does not apply to is left out.
    fn subjects(&self, chart: Chart) -> Vec<(&Subject, RGBColor)> {
        let mut v = Vec::new();
        if let Some(b) = &self.baseline {
            if chart.not_applicable(&b.design).is_none() {
                v.push((&**b, style::BASELINE));
            }
        }
        v.push((&*self.main, style::DESIGN));
        v
    }

    fn has_baseline(&self, chart: Chart) -> bool {
        self.subjects(chart).len() > 1
    }
}

/// A chart as plain data, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Figure {
    Lines(LineChart),
    Heat(HeatMap),
}

impl Figure {
    /// The colour map the figure's PNG must keep whole (a heat map's), if it has one.
    pub fn ramp(&self) -> Option<crate::picture::palette::Ramp> {
        match self {
            Figure::Lines(_) => None,
            Figure::Heat(_) => Some(surface::ramp()),
        }
    }
}

/// Builds the figure of `chart` from `input` (computing any sweep not yet computed).
pub fn figure(chart: Chart, input: &PlotInput) -> Result<Figure, PlotError> {
    if let Some(reason) = chart.not_applicable(&input.main.design) {
        return Err(PlotError::NotApplicable { chart: chart.name(), design: input.main.design.file.clone(), reason });
    }
    Ok(match chart.family() {
        Family::Travel if actuation::is_actuation(chart) => Figure::Lines(actuation::figure(chart, input)?),
        Family::Travel => Figure::Lines(travel::figure(chart, input)?),
        Family::Steer => Figure::Lines(steer::figure(chart, input)?),
        Family::Path => Figure::Lines(path::figure(chart, input)?),
        Family::Surface => Figure::Heat(surface::figure(chart, input)?),
        Family::Roll => Figure::Lines(roll::figure(chart, input)?),
    })
}

fn check_size((w, h): (u32, u32)) -> Result<(), PlotError> {
    if (200..=8000).contains(&w) && (150..=8000).contains(&h) {
        Ok(())
    } else {
        Err(PlotError::Size { w, h })
    }
}

fn paint<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    fig: &Figure,
    sizes: style::Sizes,
    supersample: u32,
    bitmap: bool,
) -> lines::DrawResult<(), DB> {
    let sz = sizes.scaled(supersample);
    match fig {
        Figure::Lines(c) => lines::draw(root, c, &sz)?,
        Figure::Heat(h) => surface::draw(root, h, &sz, bitmap)?,
    }
    root.present()
}

/// Draws `fig` as vectors on any plotters backend with the sizes `sizes` (the PDF handout's charts,
/// `report::pdf`): heat maps as rectangles, as in SVG.
pub fn paint_vector<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    fig: &Figure,
    sizes: style::Sizes,
) -> Result<(), PlotError> {
    style::ensure_font();
    paint(root, fig, sizes, 1, false).map_err(|e| PlotError::Draw { chart: "", message: e.to_string() })
}

/// Bitmaps are drawn at this many times their size and averaged down: plotters' bitmap backend
/// does not anti-alias lines, and a 2 × 2 box filter gives smooth curves and text, exactly and the
/// same on every machine.
const SUPERSAMPLE: u32 = 2;

/// Draws a figure into an RGB image of `size` px.
pub fn render_rgb(fig: &Figure, size: (u32, u32)) -> Result<RgbImage, PlotError> {
    render_rgb_with(fig, size, style::Sizes::for_chart(size.0, size.1))
}

/// Draws a figure into an RGB image of `size` px with the type and line sizes `sizes` (the
/// report's charts: drawn at the size the page shows them, with type sized for that slot).
pub fn render_rgb_with(fig: &Figure, size: (u32, u32), sizes: style::Sizes) -> Result<RgbImage, PlotError> {
    render_supersampled(size, sizes, |root, sz| paint(root, fig, *sz, 1, true).map_err(|e| e.to_string()))
}

/// The bitmap backend every chart is drawn on, with the embedded font's text.
pub(crate) type Bitmap<'a> = DrawingArea<text::GlyphText<BitMapBackend<'a>>, plotters::coord::Shift>;

/// An RGB image of `size` px drawn by `draw` at [`SUPERSAMPLE`]× (given the sizes scaled to it)
/// and averaged down: [`render_rgb_with`]'s and the car report's bar chart's (`car`).
pub(crate) fn render_supersampled(
    size: (u32, u32),
    sizes: style::Sizes,
    draw: impl FnOnce(&Bitmap<'_>, &style::Sizes) -> Result<(), String>,
) -> Result<RgbImage, PlotError> {
    check_size(size)?;
    style::ensure_font();
    let (w, h) = size;
    let k = SUPERSAMPLE;
    let (bw, bh) = (w * k, h * k);
    let mut buf = vec![255u8; bw as usize * bh as usize * 3];
    {
        let root = text::GlyphText(BitMapBackend::with_buffer(&mut buf, (bw, bh))).into_drawing_area();
        draw(&root, &sizes.scaled(k)).map_err(|message| PlotError::Draw { chart: "", message })?;
    }
    let mut out = vec![0u8; w as usize * h as usize * 3];
    let n = k * k;
    for y in 0..h as usize {
        for x in 0..w as usize {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k as usize {
                    let row = (y * k as usize + dy) * bw as usize;
                    for dx in 0..k as usize {
                        sum += buf[(row + x * k as usize + dx) * 3 + c] as u32;
                    }
                }
                out[(y * w as usize + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    Ok(RgbImage::from_raw(w, h, out).expect("buffer sized w × h × 3"))
}

/// Draws a figure as an SVG document of `size` px.
pub fn render_svg(fig: &Figure, size: (u32, u32)) -> Result<String, PlotError> {
    check_size(size)?;
    style::ensure_font();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        paint(&root, fig, style::Sizes::for_chart(size.0, size.1), 1, false)
            .map_err(|e| PlotError::Draw { chart: "", message: e.to_string() })?;
    }
    Ok(s)
}

/// `chart` of `input` as an image (for golden tests and the report's sheet).
pub fn render_image(chart: Chart, input: &PlotInput, size: (u32, u32)) -> Result<RgbaImage, PlotError> {
    let fig = figure(chart, input)?;
    let rgb = render_rgb(&fig, size).map_err(|e| name_draw_error(e, chart))?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}

fn name_draw_error(e: PlotError, chart: Chart) -> PlotError {
    match e {
        PlotError::Draw { message, .. } => PlotError::Draw { chart: chart.name(), message },
        e => e,
    }
}

/// `chart` of `input`, `size` px, as the bytes of a PNG or SVG file: the entry point of
/// `wishbone plot` and the report.
pub fn draw(chart: Chart, input: &PlotInput, size: (u32, u32), format: Format) -> Result<Vec<u8>, PlotError> {
    let fig = figure(chart, input)?;
    match format {
        Format::Png => crate::picture::encode_png(&render_rgb(&fig, size).map_err(|e| name_draw_error(e, chart))?)
            .map_err(|e| PlotError::Encode(e.message)),
        Format::Svg => Ok(render_svg(&fig, size).map_err(|e| name_draw_error(e, chart))?.into_bytes()),
    }
}

/// The "y [unit]" axis description of a catalogue column.
fn desc(label: &str, unit: &str) -> String {
    if unit.is_empty() {
        label.to_string()
    } else {
        format!("{label} [{unit}]")
    }
}

/// The subtitle: which design(s), under which condition.
fn subtitle(input: &PlotInput, chart: Chart, condition: &str) -> String {
    // With a baseline the legend names both designs; the subtitle stays short enough to fit.
    if input.has_baseline(chart) {
        format!("{condition} · ● design position")
    } else {
        format!("{} · {condition} · ● design position", input.main.design.name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for i in CATALOGUE {
            assert_eq!(Chart::from_name(i.name), Some(i.chart));
            assert_eq!(CATALOGUE.iter().filter(|j| j.name == i.name).count(), 1);
        }
        assert_eq!(Chart::from_name("nope"), None);
    }

    /// The embedded font is registered under the family the charts ask for: text gets a size (a
    /// family plotters cannot find is an error from `box_size`, and a title would be dropped).
    #[test]
    fn embedded_font_measures_text() {
        use plotters::style::{FontDesc, FontFamily, FontStyle};
        style::ensure_font();
        let font = FontDesc::new(FontFamily::Name(style::FAMILY), 20.0, FontStyle::Normal);
        let (w, h) = font.box_size("Camber gain").expect("the embedded font measures text");
        let (w1, _) = font.box_size("C").unwrap();
        assert!(w > 5 * w1 && (10..=40).contains(&h), "{w}×{h} px (one glyph {w1} px wide)");
    }
}
