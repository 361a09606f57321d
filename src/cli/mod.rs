//! The command line (docs/commands.md): clap types, turned into calls on the library.

mod car;
mod clearance;
mod columns;
mod diff_folder;
mod tune;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use wishbone::design::Design;
use wishbone::math::Real;
use wishbone::output::{self, Inputs, OutputError};
use wishbone::sweep::{self, write_csv, write_json, Surface, SweepStream, Table};
use wishbone::Corner;

/// How a command ended, as docs/commands.md's exit status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// 0: success.
    Ok,
    /// 1: a check failed (a target, an image diff).
    CheckFailed,
}

/// An error with the exit status it deserves.
#[derive(Debug, thiserror::Error)]
#[error("{source:#}")]
pub struct Failure {
    pub code: u8,
    pub source: anyhow::Error,
}

/// Bad input or usage: exit 2.
pub fn bad_input(e: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 2, source: e.into() }
}

/// The environment cannot do it (e.g. no graphics adapter): exit 3.
pub fn environment(e: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 3, source: e.into() }
}

/// An output that could not be written: 2 or 3 as [`OutputError::exit_code`] decides.
pub fn output_failure(e: OutputError) -> Failure {
    Failure { code: e.exit_code(), source: e.into() }
}

/// Writes text to stdout: a reader that went away (a closed pipe) is not an error; anything else
/// (a full disk behind a redirection) is the environment, exit 3.
pub fn print_out(text: &str) -> Result<(), Failure> {
    let mut lock = std::io::stdout().lock();
    lock.write_all(text.as_bytes())
        .and_then(|_| lock.flush())
        .or_else(ignore_broken_pipe)
        .context("cannot write to stdout")
        .map_err(environment)
}

#[derive(Debug, Parser)]
#[command(
    name = "wishbone",
    version,
    about = "Closed-form SLA double-wishbone kinematics: sweeps, surfaces, renders, charts and reports",
    long_about = "wishbone solves one corner of an SLA (short-long arm) double-wishbone suspension in closed form.\n\
Axes: x forward, y left, z up (ISO 8855, body fixed); mm and degrees everywhere. A design file describes one LEFT corner.\n\
Exit status: 0 success, 1 a check failed (targets, diff), 2 bad input or usage, 3 environment."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a design, print its design-position table and check its targets (exit 1 when one fails).
    #[command(
        after_help = "Examples:\n  wishbone check designs/fsae-front.yaml\n  wishbone check designs/fsae-front.yaml --junit targets.xml"
    )]
    Check(CheckArgs),
    /// Every docs/columns.md column at each (rack, travel) pose, rows ordered by rack then travel.
    #[command(
        after_help = "Examples:\n  wishbone sweep designs/fsae-front.yaml\n  wishbone sweep designs/fsae-front.yaml --travel -30:30:7 --rack -20,0,20 \\\n      -o sweep.csv\n  wishbone sweep designs/fsae-rear.yaml --travel -25:25:11 --format json"
    )]
    Sweep(SweepArgs),
    /// The axle in roll (docs/roll.md): the corner and its mirror in equal and opposite travel, one row per (rack, roll angle).
    #[command(
        after_help = "Examples:\n  wishbone roll designs/fsae-front.yaml\n  wishbone roll designs/fsae-front.yaml --roll -2:2:9 --rack -10,0,10 \\\n      -o roll.csv\n  wishbone roll designs/fsae-rear.yaml --roll 1.5 --format json\nRoll is positive when the body's left side rises; left travel is −s, right +s, the right wheel at −rack."
    )]
    Roll(RollArgs),
    /// The whole car (docs/car.md): loads, ride, roll stiffness split, roll gradient, load transfer, LLTD and cornering states.
    #[command(
        after_help = "Examples:\n  wishbone car designs/fsae-car.yaml\n  wishbone car designs/fsae-car.yaml --lateral 0:2:9 --format json -o car.json\nRows: quantity, axle (front, rear or car), lateral_g (cornering states only), value, unit.\nExit status: 0 every car target met, 1 a target failed (the table is still written), 2 bad input."
    )]
    Car(car::CarArgs),
    /// The seed's kinematic surface: W, spin axis and wheel angles on a (λ, rack) grid (λ absolute, as lambda_deg).
    #[command(
        after_help = "Examples:\n  wishbone surface designs/fsae-front.yaml --lambda -10:10:201 --rack \\\n      -30:30:121 -o surface.csv\n  wishbone surface designs/fsae-front.yaml --lambda -10:10:1000 --rack \\\n      -30:30:1000 --format parquet -o surface.parquet"
    )]
    Surface(SurfaceArgs),
    /// One 2D chart of a corner (PNG or SVG by the extension of -o); --list names every chart.
    #[command(
        after_help = "Examples:\n  wishbone plot --list\n  wishbone plot designs/fsae-front.yaml --chart camber -o camber.png\n  wishbone plot designs/fsae-front.yaml --chart steer-angle \\\n      --baseline designs/road-front.yaml -o steer.svg"
    )]
    Plot(PlotArgs),
    /// A headless 3D picture of the linkage (wgpu; software Vulkan works): PNG.
    #[command(
        after_help = "Examples:\n  wishbone render designs/fsae-front.yaml -o corner.png\n  wishbone render designs/fsae-front.yaml --view front --mirror --travel 20 \\\n      --rack 10 -o front.png\n  wishbone render designs/fsae-front.yaml --view front --mirror --roll 2 \\\n      -o roll.png\n  wishbone render designs/fsae-front.yaml --view iso --ghost -o ghost.png\n  wishbone render designs/fsae-front.yaml --surface camber --size 1200x900 \\\n      -o surface.png\nWithout a graphics adapter this exits 3; on Debian install mesa-vulkan-drivers (software Vulkan)."
    )]
    Render(RenderArgs),
    /// Compare two PNGs, or two folders of them, for image regression tests: exit 0 within the tolerance, 1 outside it, 2 on bad input.
    #[command(
        after_help = "Examples:\n  wishbone diff expected.png actual.png\n  wishbone diff expected.png actual.png --tolerance mean=0.002,p99.99=0.1 \\\n      --diff-out flip.png\n  wishbone diff expected.png actual.png --metric pixel --tolerance 8/0.1%\n  wishbone diff golden/ out/ -o diff-report\nTwo folders: every .png in either (recursively, by relative path) is changed, new, deleted or passed; OUT gets index.html (changed first, each with expected, actual and the difference), junit.xml (a test case a picture) and summary.md; exit 1 when any fails. Files with the same bytes, or the same decoded pixels, pass without the metric. --update copies ACTUAL's picture over EXPECTED's for each failing one (a deleted one is removed from EXPECTED); refused under CI.\nWith --metric flip (the default) each pixel gets NVIDIA's FLIP error (0-1, how visible the change is) and TOLERANCE is mean=M,pQ=E: the mean error at most M and the error at the Q-th percentile at most E (default mean=0.002,p99.99=0.1, the renders' golden tolerance); the diff image is the FLIP error map.\nWith --metric pixel, TOLERANCE is THRESHOLD[/FRACTION]: a pixel differs when a channel differs by more than THRESHOLD (0-255); the images match when at most FRACTION of the pixels differ (0.001 or 0.1%; default 8/0.1%)."
    )]
    Diff(DiffArgs),
    /// The design report: a self-contained index.html, a one-page report.png, summary.json, sweep.csv and every image.
    #[command(
        after_help = "Examples:\n  wishbone report designs/fsae-front.yaml -o report\n  wishbone report designs/fsae-front.yaml \\\n      --baseline designs/road-front.yaml -o compare\n  wishbone report designs/fsae-rear.yaml --no-3d --quiet -o rear\nExit status: 0 all targets met, 1 a target failed (the report is still written), 2 bad input, 3 no graphics adapter (use --no-3d)."
    )]
    Report(ReportArgs),
    /// The corner as binary glTF 2.0 (.glb) with the bump and steer motions as animations, for any 3D viewer.
    #[command(
        after_help = "Examples:\n  wishbone export designs/fsae-front.yaml -o corner.glb\n  wishbone export designs/fsae-front.yaml --mirror -o axle.glb\nglTF is metres, +Y up, +Z forward: a design point (x, y, z) mm is (y, z, x) / 1000 in the file. Nodes and materials are named after the parts (upper_arm, knuckle, wheel, …); the animations are `bump` and (front) `steer`."
    )]
    Export(ExportArgs),
    /// The linkage moving through its travel, rack or roll and back, as a looping animated PNG (APNG).
    #[command(
        after_help = "Examples:\n  wishbone animate designs/fsae-front.yaml --motion bump -o bump.png\n  wishbone animate designs/fsae-front.yaml --motion steer --view top \\\n      --frames 32 --size 640x480 -o steer.png\n  wishbone animate designs/fsae-front.yaml --motion roll -o roll.png\nThe design pose is drawn translucent under the moving one; each frame's caption gives its travel, rack or roll angle. One loop takes 2.4 s. Without a graphics adapter this exits 3."
    )]
    Animate(AnimateArgs),
    /// The force in every link and at every chassis point for the design's load cases (docs/loads.md), one row per (case, item).
    #[command(
        after_help = "Examples:\n  wishbone loads designs/fsae-front.yaml\n  wishbone loads designs/road-front.yaml --case bump,braking --format json\n  wishbone loads designs/fsae-front.yaml --format parquet -o loads.parquet\nColumns: case, item, x_mm, y_mm, z_mm, axial_n, force_x_n, force_y_n, force_z_n, shear_n.\nChassis points (upper_front … damper_chassis): the force the suspension puts on the chassis; joints (upper_ball, lower_ball, tie_rod_outer, rod_outer or damper_outer): the force on the knuckle or arm; members (tie_rod, rod, damper): axial_n, tension positive; spring: axial_n, compression positive; rack: the force along +y that holds it still. At the arm pivots axial_n is along the leg to the ball joint (tension positive) and shear_n the rest. N, mm, body axes; each case at its own pose."
    )]
    Loads(LoadsArgs),
    /// Which hardpoint to move (docs/sensitivity.md): d quantity / d coordinate for every coordinate of every point of the file.
    #[command(
        after_help = "Examples:\n  wishbone sensitivity designs/fsae-front.yaml\n  wishbone sensitivity designs/fsae-rear.yaml --format json -o sens.json\nColumns: point, axis, quantity, unit, per_mm (quantity units per mm of the coordinate; empty where the move breaks the linkage).\nMethod: Richardson-extrapolated central differences of re-solved designs (steps 1, 0.5, 0.25 mm)."
    )]
    Sensitivity(SensitivityArgs),
    /// Move the named coordinates (each within ±--limit mm) so every target is met and --minimize COLUMN is flattest over travel.
    #[command(
        after_help = "Examples:\n  wishbone tune designs/fsae-front.yaml --free tie_rod_inner.z \\\n      --minimize toe_deg -o tuned.yaml\n  wishbone tune designs/road-front.yaml \\\n      --free tie_rod_inner.y,tie_rod_inner.z --limit 5 -o tuned.yaml\nTUNED.yaml is the input with only those numbers rewritten (comments and layout kept).\nExit status: 0 every target met, 1 a target still fails (the file is still written), 2 bad input."
    )]
    Tune(TuneArgs),
    /// The worst wheel and link clearance over the whole travel × rack domain, with the parts and the pose (docs/packaging.md).
    #[command(
        after_help = "Examples:\n  wishbone clearance designs/fsae-front.yaml\n  wishbone clearance designs/fsae-front.yaml --travel -20:20:2 \\\n      --rack -10:10:2 --format json\nColumns: quantity, value_mm, parts, travel_mm, rack_mm (one row each for wheel_clearance_mm and link_clearance_mm; negative: overlap depth).\nThe domain is the range of --travel and --rack (default: the design's travel and rack ranges); the worst is found to 0.01 mm."
    )]
    Clearance(ClearanceArgs),
    /// Every output column with its unit and a one-line definition (docs/columns.md has the full ones).
    #[command(
        after_help = "Examples:\n  wishbone columns\n  wishbone columns | grep camber\nTables: sweep (also check, targets and --minimize; surface: those marked S), roll, loads, sensitivity.\nApplies: all, front, front+vehicle, rear+vehicle, actuation, rocker, spring, spring+mass; roll columns need an axle."
    )]
    Columns,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MotionArg {
    /// Travel 0 → full bump → full droop → 0 (rack 0).
    Bump,
    /// Rack 0 → max → min → 0 (design travel; front only).
    Steer,
    /// The whole axle (docs/roll.md) rolled 0 → +3° → −3° → 0, from ahead by default.
    Roll,
}

#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// The motion.
    #[arg(long, value_enum)]
    pub motion: MotionArg,
    /// Frames per loop, 2 … 240.
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u16).range(2..=240))]
    pub frames: u16,
    /// Which view (default: iso; front for --motion roll).
    #[arg(long, value_enum)]
    pub view: Option<ViewArg>,
    /// Frame size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "480x360", value_parser = parse_size)]
    pub size: (u32, u32),
    /// The APNG to write (atomically).
    #[arg(short, long, value_name = "FILE.png")]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Add the mirrored right corner (the whole axle; its nodes are named right_…).
    #[arg(long)]
    pub mirror: bool,
    /// The .glb to write (atomically).
    #[arg(short, long, value_name = "FILE.glb")]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct LoadsArgs {
    /// The design file (YAML, docs/design-file.md) with a `loads` section (docs/loads.md).
    pub design: PathBuf,
    /// Only these cases (by name, repeated or comma-separated), in the file's order. Default: every case.
    #[arg(long, value_name = "NAME", value_delimiter = ',')]
    pub case: Vec<String>,
    #[command(flatten)]
    pub out: DataOut,
}

#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    #[command(flatten)]
    pub out: TableOut,
}

#[derive(Debug, Args)]
pub struct TuneArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// The coordinates to move: POINT.AXIS[,POINT.AXIS…], POINT as `wishbone sensitivity` names it (e.g. tie_rod_inner.z, wheel.center.x, actuation.rod_outer.y).
    #[arg(long, value_name = "POINT.AXIS,…", required = true)]
    pub free: Vec<String>,
    /// The largest move of each coordinate from the file's value, mm.
    #[arg(long, value_name = "MM", default_value_t = 10.0, allow_hyphen_values = true)]
    pub limit: Real,
    /// A column of `wishbone sweep` to make as flat as possible over the design's travel sweep (e.g. toe_deg).
    #[arg(long, value_name = "COLUMN")]
    pub minimize: Option<String>,
    /// The tuned design file to write (atomically; never over the input).
    #[arg(short, long, value_name = "TUNED.yaml")]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct ClearanceArgs {
    /// The design file (YAML, docs/design-file.md) with a `packaging` section (docs/packaging.md).
    pub design: PathBuf,
    /// Wheel travel, mm: the domain is from the smallest to the largest value (MIN:MAX:N or a comma list). Default: -droop … bump.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub travel: Option<Values>,
    /// Rack, mm: the domain is from the smallest to the largest value. Default: the design's rack range. Front only.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub rack: Option<Values>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write to FILE (atomically: whole or not at all) instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Also write the targets as JUnit XML to FILE (one test case per target, for CI's test reporters).
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
}

/// Where and how a table is written.
#[derive(Debug, Args)]
pub struct TableOut {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write to FILE (atomically: whole or not at all) instead of stdout.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// Comma-separated, one header line.
    Csv,
    /// An array of objects, keys in column order.
    Json,
}

/// Where and how a table of numbers (sweep, surface, roll) is written.
#[derive(Debug, Args)]
pub struct DataOut {
    /// Output format.
    #[arg(long, value_enum, default_value_t = DataFormat::Csv)]
    pub format: DataFormat,
    /// Write to FILE (atomically: whole or not at all) instead of stdout (required for parquet).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

impl DataOut {
    /// Parquet is a binary file whose footer readers seek to: a file, never stdout.
    pub fn check(&self) -> Result<(), Failure> {
        if self.format == DataFormat::Parquet && self.output.is_none() {
            return Err(bad_input(anyhow::anyhow!(
                "--format parquet needs -o FILE (Parquet is a binary file; it is not written to stdout)"
            )));
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DataFormat {
    /// Comma-separated, one header line.
    Csv,
    /// An array of objects, keys in column order.
    Json,
    /// Apache Parquet: a DOUBLE column per CSV column (null where the CSV cell is empty), the units,
    /// design name and SHA-256 in the file's key-value metadata; to -o FILE only.
    Parquet,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Wheel travel, mm (W_z − W_z at design, + bump): MIN:MAX:N or a comma list. Default: the design's -droop:bump:61.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub travel: Option<Values>,
    /// Rack displacement along +y, mm: MIN:MAX:N or a comma list. Default: 0. Front only.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub rack: Option<Values>,
    #[command(flatten)]
    pub out: DataOut,
}

#[derive(Debug, Args)]
pub struct RollArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Roll angle φ, degrees (+ the body's left side up): MIN:MAX:N or a comma list. Default: -3:3:61.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub roll: Option<Values>,
    /// Rack displacement along +y, mm (the right wheel at −rack): MIN:MAX:N or a comma list. Default: 0. Front only.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub rack: Option<Values>,
    #[command(flatten)]
    pub out: DataOut,
}

#[derive(Debug, Args)]
pub struct SurfaceArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Lower-arm angle λ, degrees, absolute (as lambda_deg): MIN:MAX:N or a comma list.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub lambda: Values,
    /// Rack displacement, mm: MIN:MAX:N or a comma list. Default: 0.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = parse_range)]
    pub rack: Option<Values>,
    #[command(flatten)]
    pub out: DataOut,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The design file (YAML, docs/design-file.md), or a car file (docs/car.md: the car report, then each axle's).
    pub design: PathBuf,
    /// A second design to compare with: every chart overlays both, the tables show both and the deltas (a car file for a car).
    #[arg(long, value_name = "OTHER.yaml")]
    pub baseline: Option<PathBuf>,
    /// The report folder, written whole or not at all (an existing report there is replaced).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Leave out the 3D views (no graphics adapter needed); the page says they were skipped.
    #[arg(long)]
    pub no_3d: bool,
    /// Where the report folder is published (an http(s) URL): summary.md links its files as URL/FILE
    /// (without it, summary.md names them, for a job summary cannot follow a link into the artifact).
    #[arg(long, value_name = "URL", value_parser = parse_link_base)]
    pub link_base: Option<String>,
    /// The paper report.pdf (the printable handout) is laid out for.
    #[arg(long, value_enum, default_value_t = wishbone::report::pdf::Paper::A4)]
    pub paper: wishbone::report::pdf::Paper,
    /// No progress on stderr.
    #[arg(short, long)]
    pub quiet: bool,
}

fn parse_link_base(s: &str) -> Result<String, String> {
    wishbone::report::markdown::link_base(s)
}

/// The values of a range flag.
#[derive(Debug, Clone, PartialEq)]
pub struct Values(pub Vec<Real>);

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The design file (YAML, docs/design-file.md); not needed with --list.
    #[arg(required_unless_present = "list")]
    pub design: Option<PathBuf>,
    /// The chart to draw (see --list).
    #[arg(long, value_name = "NAME", required_unless_present = "list")]
    pub chart: Option<String>,
    /// Write to FILE.png or FILE.svg (atomically). Default: CHART.png in the current folder.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// A second design overlaid in a second colour.
    #[arg(long, value_name = "OTHER.yaml")]
    pub baseline: Option<PathBuf>,
    /// Chart size in px, WxH.
    #[arg(long, value_name = "WxH", default_value = "800x560", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Print every chart's name and what it shows, then exit.
    #[arg(long)]
    pub list: bool,
}

/// The image metric of `wishbone diff`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MetricArg {
    /// NVIDIA's FLIP: mean and a high percentile of the per-pixel perceptual error.
    Flip,
    /// Pixels whose largest channel difference is over a threshold, as a fraction of all.
    Pixel,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// Orthographic, from ahead.
    Front,
    /// Orthographic, from the left.
    Side,
    /// Orthographic, from above.
    Top,
    /// Perspective, from ahead, left and above.
    Iso,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SurfaceMetricArg {
    Camber,
    Toe,
    Travel,
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The design file (YAML, docs/design-file.md).
    pub design: PathBuf,
    /// Which view.
    #[arg(long, value_enum, default_value_t = ViewArg::Iso)]
    pub view: ViewArg,
    /// Wheel travel of the drawn pose, mm (+ bump).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub travel: Real,
    /// Rack displacement of the drawn pose, mm (front only).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub rack: Real,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "1600x1200", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Draw full bump, full droop and (front) both full locks translucent over the pose.
    #[arg(long, conflicts_with = "surface")]
    pub ghost: bool,
    /// Draw the kinematic surface (W over the λ × rack grid) coloured by this quantity instead of the linkage.
    #[arg(long, value_enum, value_name = "METRIC")]
    pub surface: Option<SurfaceMetricArg>,
    /// Add the mirrored right corner (a full-axle picture, best in the front view).
    #[arg(long)]
    pub mirror: bool,
    /// With --mirror: the whole axle at this roll angle, degrees (docs/roll.md: left travel −s, right +s), the
    /// ground line tilted and the roll centre marked. --rack steers both wheels.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true, requires = "mirror", conflicts_with_all = ["travel", "ghost", "surface"])]
    pub roll: Option<Real>,
    /// Write each hardpoint's name (and the seed's symbol) beside it, and the body axes (docs/conventions.md).
    #[arg(long, conflicts_with_all = ["surface", "roll"])]
    pub labels: bool,
    /// Draw the packaging solids (docs/packaging.md): the wheel solid, the links as capsules, the joints as
    /// spheres, and both clearances' closest pairs marked with their distances. Needs a `packaging` section.
    #[arg(long, conflicts_with_all = ["surface", "roll", "ghost"])]
    pub packaging: bool,
    /// The PNG to write (atomically).
    #[arg(short, long, value_name = "FILE.png")]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The expected image (PNG).
    pub expected: PathBuf,
    /// The actual image (PNG).
    pub actual: PathBuf,
    /// How to compare: FLIP (perceptual error per pixel) or pixel (count of differing pixels).
    #[arg(long, value_enum, default_value_t = MetricArg::Flip)]
    pub metric: MetricArg,
    /// flip: mean=M,pQ=E (mean FLIP error, error at the Q-th percentile); pixel: THRESHOLD[/FRACTION]. See below.
    #[arg(long)]
    pub tolerance: Option<String>,
    /// Where the difference image goes when they differ (default: ACTUAL with .diff.png).
    #[arg(long, value_name = "FILE.png")]
    pub diff_out: Option<PathBuf>,
    /// Two folders: the folder to write the page, junit.xml and summary.md into.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Two folders: copy ACTUAL's picture over EXPECTED's for every failing one (not under CI).
    #[arg(long)]
    pub update: bool,
}

/// `WIDTHxHEIGHT`, each 1 … 16384.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT (e.g. 1600x1200)"))?;
    let side = |t: &str| -> Result<u32, String> {
        let v: u32 = t.trim().parse().map_err(|_| format!("`{t}` is not a whole number of pixels"))?;
        if (1..=16384).contains(&v) {
            Ok(v)
        } else {
            Err(format!("{v} pixels: each side must be 1 … 16384"))
        }
    };
    Ok((side(w)?, side(h)?))
}

/// `MIN:MAX:N` (N evenly spaced values, both ends included) or a comma list of values.
pub fn parse_range(s: &str) -> Result<Values, String> {
    parse_values(s).map(Values)
}

fn parse_values(s: &str) -> Result<Vec<Real>, String> {
    let num = |t: &str| -> Result<Real, String> {
        let v: Real = t.trim().parse().map_err(|_| format!("`{t}` is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("`{t}` is not a finite number"))
        }
    };
    let parts: Vec<&str> = s.split(':').collect();
    match parts.len() {
        1 => s.split(',').map(num).collect(),
        3 => {
            let (min, max) = (num(parts[0])?, num(parts[1])?);
            let n: usize = parts[2].trim().parse().map_err(|_| format!("`{}` is not a count of values (N in MIN:MAX:N)", parts[2]))?;
            if n == 0 {
                return Err("N in MIN:MAX:N must be at least 1".into());
            }
            if n == 1 && min != max {
                return Err("MIN:MAX:1 is ambiguous: give N ≥ 2, or a single value".into());
            }
            if n > 10_000_000 {
                return Err(format!("N = {n} is more than 10,000,000 values"));
            }
            if min > max {
                return Err(format!("MIN ({}) is greater than MAX ({})", wishbone::format::shortest(min), wishbone::format::shortest(max)));
            }
            Ok(sweep::linspace(min, max, n))
        }
        _ => Err(format!("`{s}` is neither MIN:MAX:N nor a comma list")),
    }
}

/// Loads a design and its corner; bad files are exit 2.
pub fn load(path: &Path) -> Result<(Design, Corner), Failure> {
    wishbone::load(path).map_err(bad_input)
}

/// Writes a table of `design` to `-o FILE` (whole or not at all, never over one of `inputs`) or
/// stdout (not Parquet: a binary file whose footer readers seek to).
pub fn emit(table: &dyn Table, out: &DataOut, design: &Design, inputs: &Inputs) -> Result<(), Failure> {
    let metadata = [("wishbone.design.name", design.name.clone()), ("wishbone.design.sha256", design.content_hash())];
    let write = |w: &mut dyn Write| match out.format {
        DataFormat::Csv => write_csv(table, w),
        DataFormat::Json => write_json(table, w),
        DataFormat::Parquet => sweep::write_parquet(table, &metadata, w),
    };
    out.check()?;
    match &out.output {
        Some(path) => output::write_file(path, inputs, write).map_err(output_failure),
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            write(&mut lock).and_then(|_| lock.flush()).or_else(ignore_broken_pipe).context("cannot write to stdout").map_err(environment)
        }
    }
}

fn ignore_broken_pipe(e: std::io::Error) -> std::io::Result<()> {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Ok(())
    } else {
        Err(e)
    }
}

pub fn run(cli: Cli) -> Result<Outcome, Failure> {
    match cli.command {
        Command::Check(a) => check(&a),
        Command::Sweep(a) => {
            a.out.check()?;
            let (design, corner) = load(&a.design)?;
            let travel = a.travel.map_or_else(|| design.default_travel(), |v| v.0);
            let rack = a.rack.map_or_else(|| vec![0.0], |v| v.0);
            if let Some(m) = sweep::grid_too_large("the sweep (--travel × --rack)", travel.len(), rack.len(), sweep::MAX_SWEEP_POSES) {
                return Err(bad_input(anyhow::anyhow!(m)));
            }
            let s = SweepStream::new(&corner, &travel, &rack).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
            emit(&s, &a.out, &design, &Inputs::new([&a.design]))?;
            Ok(Outcome::Ok)
        }
        Command::Surface(a) => {
            a.out.check()?;
            let (design, corner) = load(&a.design)?;
            let rack = a.rack.map_or_else(|| vec![0.0], |v| v.0);
            if let Some(m) =
                sweep::grid_too_large("the surface (--lambda × --rack)", a.lambda.0.len(), rack.len(), sweep::MAX_SURFACE_POINTS)
            {
                return Err(bad_input(anyhow::anyhow!(m)));
            }
            // Within the point limit, a long λ range can still pass the machine's memory (issue 27:
            // 10,000,000 λ at one rack aborted asking for 2 GB at once): checked before the work.
            let (n_lambda, n_rack) = (a.lambda.0.len(), rack.len());
            wishbone::memory::check(Surface::estimated_bytes(n_lambda, n_rack), || format!("the surface ({n_lambda} λ × {n_rack} racks)"))
                .map_err(environment)?;
            let s = Surface::compute(&corner, &a.lambda.0, &rack).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
            emit(&s, &a.out, &design, &Inputs::new([&a.design]))?;
            Ok(Outcome::Ok)
        }
        Command::Roll(a) => {
            a.out.check()?;
            let (design, corner) = load(&a.design)?;
            let roll = a.roll.map_or_else(sweep::default_roll, |v| v.0);
            let rack = a.rack.map_or_else(|| vec![0.0], |v| v.0);
            if let Some(m) = sweep::grid_too_large("the roll sweep (--roll × --rack)", roll.len(), rack.len(), sweep::MAX_ROLL_POSES) {
                return Err(bad_input(anyhow::anyhow!(m)));
            }
            let s = sweep::RollSweep::run(&corner, &roll, &rack).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
            emit(&s, &a.out, &design, &Inputs::new([&a.design]))?;
            Ok(Outcome::Ok)
        }
        Command::Car(a) => car::run(&a),
        Command::Plot(a) => plot(&a),
        Command::Render(a) => render(&a),
        Command::Diff(a) => diff(&a),
        Command::Report(a) => report(&a),
        Command::Export(a) => export(&a),
        Command::Animate(a) => animate(&a),
        Command::Loads(a) => loads(&a),
        Command::Sensitivity(a) => tune::sensitivity(&a),
        Command::Tune(a) => tune::tune(&a),
        Command::Clearance(a) => clearance::clearance(&a),
        Command::Columns => print_out(&columns::listing()).map(|_| Outcome::Ok),
    }
}

fn loads(a: &LoadsArgs) -> Result<Outcome, Failure> {
    use wishbone::kinematics::statics;
    a.out.check()?;
    let (mut design, corner) = load(&a.design)?;
    if design.loads.is_empty() {
        return Err(bad_input(anyhow::anyhow!(
            "{}: the design has no `loads` section (docs/loads.md: named cases, e.g. `bump: {{ force: [0, 0, 3000] }}`)",
            design.file
        )));
    }
    if !a.case.is_empty() {
        let names = || design.loads.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ");
        if let Some(unknown) = a.case.iter().find(|n| !design.loads.iter().any(|c| &c.name == *n)) {
            return Err(bad_input(anyhow::anyhow!("--case: `{unknown}` is not a case of {}; its cases are: {}", design.file, names())));
        }
        design.loads.retain(|c| a.case.contains(&c.name));
    }
    let cases = statics::solve_all(&design, &corner)
        .map_err(|(i, e)| bad_input(design.error_at(&format!("loads.{}", design.loads[i].name), e.to_string())))?;
    emit(&sweep::LoadsTable::new(&cases), &a.out, &design, &Inputs::new([&a.design]))?;
    Ok(Outcome::Ok)
}

fn plot(a: &PlotArgs) -> Result<Outcome, Failure> {
    use wishbone::plot::{self, Chart, Format, PlotInput, Subject, CATALOGUE};
    if a.list {
        let width = CATALOGUE.iter().map(|i| i.name.len()).max().unwrap_or(0);
        let mut out = String::new();
        for i in CATALOGUE {
            out.push_str(&format!("{:<width$}  {:<8} {}\n", i.name, i.family.as_str(), i.description));
        }
        print_out(&out)?;
        return Ok(Outcome::Ok);
    }
    let (Some(design), Some(name)) = (&a.design, &a.chart) else {
        return Err(bad_input(anyhow::anyhow!("plot needs a DESIGN and --chart NAME (or --list)")));
    };
    let names = || CATALOGUE.iter().map(|i| i.name).collect::<Vec<_>>().join(", ");
    let chart = Chart::from_name(name).ok_or_else(|| bad_input(anyhow::anyhow!("unknown chart `{name}`; the charts are: {}", names())))?;
    let output = a.output.clone().unwrap_or_else(|| PathBuf::from(format!("{name}.png")));
    let format = Format::from_path(&output)
        .ok_or_else(|| bad_input(anyhow::anyhow!("{}: the output must end in .png or .svg", output.display())))?;
    let main = Subject::load(design).map_err(bad_input)?;
    let baseline = a.baseline.as_deref().map(Subject::load).transpose().map_err(bad_input)?;
    let input = PlotInput::new(main, baseline);
    let bytes = plot::draw(chart, &input, a.size, format).map_err(bad_input)?;
    output::write_bytes(&output, &Inputs::new(std::iter::once(design).chain(a.baseline.as_ref())), &bytes).map_err(output_failure)?;
    Ok(Outcome::Ok)
}

fn check(a: &CheckArgs) -> Result<Outcome, Failure> {
    let (design, corner) = load(&a.design)?;
    let c = wishbone::check::check(&design, &corner).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
    if let Some(path) = &a.junit {
        output::write_bytes(path, &Inputs::new([&a.design]), c.junit.as_bytes()).map_err(output_failure)?;
    }
    print_out(&c.text)?;
    Ok(if c.failed() > 0 { Outcome::CheckFailed } else { Outcome::Ok })
}

fn render(a: &RenderArgs) -> Result<Outcome, Failure> {
    use wishbone::scene::{Camera, Scene, SceneOptions, SurfaceMetric, View};
    let (design, corner) = load(&a.design)?;
    let pose_err = |e: wishbone::PoseError| bad_input(anyhow::anyhow!("{}: {e}", design.file));
    let pose = corner.pose_at_travel(a.travel, a.rack).map_err(pose_err)?;
    let options = SceneOptions { mirror: a.mirror, ..Default::default() };
    let scene = match a.surface {
        Some(m) => {
            let metric = match m {
                SurfaceMetricArg::Camber => SurfaceMetric::Camber,
                SurfaceMetricArg::Toe => SurfaceMetric::Toe,
                SurfaceMetricArg::Travel => SurfaceMetric::Travel,
            };
            let surface = wishbone::scene::default_surface(&design, &corner).map_err(pose_err)?;
            Scene::surface(&design, &corner, &surface, metric)
        }
        None if a.ghost => Scene::ghosted(&design, &corner, &pose, options).map_err(pose_err)?,
        None if a.roll.is_some() => {
            let point = corner.roll_point(a.roll.unwrap_or(0.0), a.rack).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
            Scene::rolled(&design, &corner, &point, options)
        }
        None if a.packaging => {
            if corner.packaging.is_none() {
                return Err(bad_input(anyhow::anyhow!(
                    "{}: --packaging: the design has no `packaging` section (docs/packaging.md: rim_inner_diameter, tyre, tubes, ball_joints)",
                    design.file
                )));
            }
            use wishbone::scene::packaging::Mark;
            Scene::packaged(&design, &corner, &pose, options, &[Mark::Wheel, Mark::Link])
        }
        None => Scene::from_pose(&design, &corner, &pose, options),
    };
    let view = match a.view {
        ViewArg::Front => View::Front,
        ViewArg::Side => View::Side,
        ViewArg::Top => View::Top,
        ViewArg::Iso => View::Iso,
    };
    let (w, h) = a.size;
    let camera = Camera::for_scene(view, &scene, w, h);
    let renderer = wishbone::render::Renderer::new().map_err(environment)?;
    let mut img = renderer.render(&scene, &camera, w, h).map_err(|e| match e {
        // Larger than this adapter can draw: the request, not the machine, has to change.
        wishbone::render::RenderError::Size { .. } => bad_input(e),
        e => environment(e),
    })?;
    if a.labels {
        wishbone::render::labels::draw(&mut img, &camera, &hardpoint_labels(&design, &pose));
    }
    let png = wishbone::picture::encode_png(&wishbone::picture::into_rgb(img)).map_err(environment)?;
    output::write_bytes(&a.output, &Inputs::new([&a.design]), &png).map_err(output_failure)?;
    Ok(Outcome::Ok)
}

/// The hardpoints and the wheel centre where `pose` puts them, named as in the design file with
/// the seed's symbol (docs/method.md) — the chassis points stay, the knuckle's joints and the rack
/// end move with the pose — and the contact point and the origin (docs/conventions.md).
fn hardpoint_labels(design: &Design, pose: &wishbone::kinematics::Pose) -> Vec<wishbone::render::labels::Label> {
    use wishbone::render::labels::Label;
    let moved = |name: &str, at| match name {
        "upper_ball" => pose.upper_ball,
        "lower_ball" => pose.lower_ball,
        "tie_rod_inner" => pose.tie_rod_inner,
        "tie_rod_outer" => pose.tie_rod_outer,
        _ => at,
    };
    let symbol = |name: &str| match name {
        "upper_front" => "UF",
        "upper_rear" => "UR",
        "upper_ball" => "KU",
        "lower_front" => "DF",
        "lower_rear" => "DR",
        "lower_ball" => "KD",
        "tie_rod_inner" => "RAT",
        _ => "WCT",
    };
    let mut labels: Vec<Label> = design
        .hardpoints
        .named()
        .into_iter()
        .map(|(name, at)| Label { text: format!("{name} ({})", symbol(name)), at: moved(name, at) })
        .collect();
    labels.push(Label { text: "wheel.center (W)".into(), at: pose.wheel_center });
    let ground = wishbone::kinematics::ground(pose, design.wheel.radius);
    labels.push(Label { text: "contact point (C)".into(), at: ground.contact });
    labels.push(Label { text: "origin (0, 0, 0)".into(), at: wishbone::math::Point3::origin() });
    labels
}

fn diff(a: &DiffArgs) -> Result<Outcome, Failure> {
    use wishbone::picture::diff::{compare, compare_pixels, pixel_diff_image, PixelTolerance, Tolerance};
    if a.expected.is_dir() || a.actual.is_dir() {
        return diff_folder::diff_folders(a);
    }
    if a.output.is_some() || a.update {
        return Err(bad_input(anyhow::anyhow!(
            "-o and --update are for two folders; for two pictures the difference image goes to --diff-out"
        )));
    }
    let read = |p: &Path| {
        image::open(p).map(|i| i.to_rgba8()).with_context(|| format!("cannot read {} as an image", p.display())).map_err(bad_input)
    };
    let bad_tolerance = |e: String| bad_input(anyhow::anyhow!("--tolerance: {e}"));
    // Parsed before reading the images, so a bad flag is reported whatever the files hold.
    enum Tol {
        Flip(Tolerance),
        Pixel(PixelTolerance),
    }
    let tol = match (a.metric, a.tolerance.as_deref()) {
        (MetricArg::Flip, None) => Tol::Flip(wishbone::picture::diff::DEFAULT_FLIP),
        (MetricArg::Flip, Some(t)) => Tol::Flip(Tolerance::parse(t).map_err(bad_tolerance)?),
        (MetricArg::Pixel, None) => Tol::Pixel(PixelTolerance { pixel_threshold: 8, max_differing: 0.001 }),
        (MetricArg::Pixel, Some(t)) => Tol::Pixel(PixelTolerance::parse(t).map_err(bad_tolerance)?),
    };
    // The memory the comparison takes, from the pictures' headers, before anything is decoded
    // (issue 27: two 62 kB PNGs of 8000 × 8000 made FLIP take 5.3 GB, and segfault in 4 GB).
    if let (Ok((w1, h1)), Ok((w2, h2))) = (image::image_dimensions(&a.expected), image::image_dimensions(&a.actual)) {
        let (pixels, (w, h)) = [(w1 as u64 * h1 as u64, (w1, h1)), (w2 as u64 * h2 as u64, (w2, h2))].into_iter().max().unwrap_or_default();
        let (per_pixel, metric) = match a.metric {
            MetricArg::Flip => (wishbone::picture::diff::FLIP_BYTES_PER_PIXEL, "FLIP"),
            MetricArg::Pixel => (wishbone::picture::diff::PIXEL_BYTES_PER_PIXEL, "the pixel metric"),
        };
        wishbone::memory::check(pixels.saturating_mul(per_pixel), || format!("comparing {w}×{h} pictures with {metric}"))
            .map_err(environment)?;
    }
    // Both decoded at once (rayon): a 1600 × 1200 PNG takes a few tens of ms.
    let (expected, actual) = rayon::join(|| read(&a.expected), || read(&a.actual));
    let (expected, actual) = (expected?, actual?);
    let size =
        |e: wishbone::picture::diff::SizeMismatch| bad_input(anyhow::anyhow!("{} vs {}: {e}", a.expected.display(), a.actual.display()));
    let (within, summary, img) = match tol {
        Tol::Flip(t) => {
            let (c, map) = compare(&expected, &actual, &t).map_err(size)?;
            (c.within, c.summary(&t), map.to_image())
        }
        Tol::Pixel(t) => {
            let c = compare_pixels(&expected, &actual, &t).map_err(size)?;
            (c.within, c.summary(&t), pixel_diff_image(&expected, &actual, &t).map_err(size)?)
        }
    };
    if within {
        print_out(&format!("match: {summary}\n"))?;
        return Ok(Outcome::Ok);
    }
    let out = a.diff_out.clone().unwrap_or_else(|| a.actual.with_extension("diff.png"));
    let png = wishbone::picture::encode_png(&wishbone::picture::into_rgb(img)).map_err(environment)?;
    output::write_bytes(&out, &Inputs::new([&a.expected, &a.actual]), &png).map_err(output_failure)?;
    print_out(&format!("differ: {summary}; diff image {}\n", out.display()))?;
    Ok(Outcome::CheckFailed)
}

fn report(a: &ReportArgs) -> Result<Outcome, Failure> {
    use wishbone::report::{
        self,
        progress::{Mode, Progress},
        Options,
    };
    let progress = Progress::new(Mode::detect(a.quiet));
    if report::car::is_car_file(&a.design) {
        return car_report(a, &progress);
    }
    if let Some(b) = a.baseline.as_deref().filter(|b| report::car::is_car_file(b)) {
        return Err(bad_input(anyhow::anyhow!(
            "{}: --baseline is a car file, but {} is a corner design: compare a corner with a corner, a car with a car",
            b.display(),
            a.design.display()
        )));
    }
    let opts =
        Options { design: a.design.clone(), baseline: a.baseline.clone(), no_3d: a.no_3d, link_base: a.link_base.clone(), paper: a.paper };
    let fail = |e: report::ReportError| {
        progress.abandon();
        Failure { code: e.exit_code(), source: e.into() }
    };
    let r = report::build(&opts, &progress).map_err(fail)?;
    progress.step("writing");
    let inputs = Inputs::new(std::iter::once(&a.design).chain(a.baseline.as_ref()));
    report::write(&a.output, &inputs, &r).map_err(fail)?;
    let (met, total) = (r.main.targets_met(), r.main.targets.len());
    progress.finish(&format!("{} written; {met} of {total} targets met", a.output.display()));
    Ok(if r.all_targets_met() { Outcome::Ok } else { Outcome::CheckFailed })
}

/// `wishbone report CAR.yaml` (docs/car.md): the car report.
fn car_report(a: &ReportArgs, progress: &wishbone::report::progress::Progress) -> Result<Outcome, Failure> {
    use wishbone::report::{self, car};
    let opts = car::CarOptions {
        car: a.design.clone(),
        baseline: a.baseline.clone(),
        no_3d: a.no_3d,
        link_base: a.link_base.clone(),
        paper: a.paper,
    };
    let fail = |e: report::ReportError| {
        progress.abandon();
        Failure { code: e.exit_code(), source: e.into() }
    };
    let r = car::build(&opts, progress).map_err(fail)?;
    progress.step("writing");
    wishbone::output::write_folder(&a.output, &r.inputs(), r.files.iter().map(|f| Ok((f.path.as_str(), f.bytes.as_slice()))))
        .map_err(|e| fail(report::ReportError::Write(e)))?;
    let (met, total) = r.targets_count();
    progress.finish(&format!("{} written; {met} of {total} targets met (the car's and both corners')", a.output.display()));
    Ok(if r.all_targets_met() { Outcome::Ok } else { Outcome::CheckFailed })
}

fn export(a: &ExportArgs) -> Result<Outcome, Failure> {
    if !a.output.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb")) {
        return Err(bad_input(anyhow::anyhow!("{}: the output must end in .glb (binary glTF)", a.output.display())));
    }
    let (design, corner) = load(&a.design)?;
    let bytes = wishbone::export::gltf::export(&design, &corner, a.mirror).map_err(bad_input)?;
    output::write_bytes(&a.output, &Inputs::new([&a.design]), &bytes).map_err(output_failure)?;
    Ok(Outcome::Ok)
}

fn animate(a: &AnimateArgs) -> Result<Outcome, Failure> {
    use wishbone::animate::{self, AnimateError, Motion, Request};
    use wishbone::scene::View;
    let (design, corner) = load(&a.design)?;
    let motion = match a.motion {
        MotionArg::Bump => Motion::Bump,
        MotionArg::Steer => Motion::Steer,
        MotionArg::Roll => Motion::Roll,
    };
    let view = match a.view.unwrap_or(if motion == Motion::Roll { ViewArg::Front } else { ViewArg::Iso }) {
        ViewArg::Front => View::Front,
        ViewArg::Side => View::Side,
        ViewArg::Top => View::Top,
        ViewArg::Iso => View::Iso,
    };
    // The design's own faults first (a rear corner has no steer), then the machine's.
    animate::values(&design, motion, 2).map_err(bad_input)?;
    let renderer = wishbone::render::Renderer::new().map_err(environment)?;
    let req = Request { motion, frames: a.frames as usize, view, size: a.size, cycle_s: 2.4 };
    let png = animate::animate(&renderer, &design, &corner, &req).map_err(|e| match e {
        AnimateError::Render(wishbone::render::RenderError::Size { .. }) => bad_input(e),
        AnimateError::Render(_) | AnimateError::Encode(_) | AnimateError::Memory(_) => environment(e),
        e => bad_input(e),
    })?;
    output::write_bytes(&a.output, &Inputs::new([&a.design]), &png).map_err(output_failure)?;
    Ok(Outcome::Ok)
}
