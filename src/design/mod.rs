//! The design file (docs/design-file.md): one LEFT corner as hardpoints, read with serde_yaml into a validated
//! [`Design`]. Every rejection is a [`DesignError`] naming the file, the key and, where known, the
//! line and column.

mod actuation;
pub mod edit;
mod loads;
mod locate;
mod packaging;
mod raw;

pub use self::packaging::Packaging;
pub use actuation::{Actuation, AntiRollBar, BarDrivenBy, BarRate, Drive, DrivenBy, Rocker, Shaft};
pub use loads::{LoadCase, MAX_CASES};
pub use locate::locate;
pub use raw::{Ordered, RawTarget};

pub use crate::columns::Axle;
use crate::columns::{self, Col, Features};
use crate::format::shortest;
use crate::math::{point, Point3, Real};
use raw::{RawAxle, RawDesign};
use std::fmt;
use std::path::Path;

/// The eight hardpoints at design (static) position, mm.
#[derive(Debug, Clone, PartialEq)]
pub struct Hardpoints {
    /// UF, upper arm chassis pivot, front.
    pub upper_front: Point3,
    /// UR, upper arm chassis pivot, rear.
    pub upper_rear: Point3,
    /// KU, upper ball joint.
    pub upper_ball: Point3,
    /// DF, lower arm chassis pivot, front.
    pub lower_front: Point3,
    /// DR, lower arm chassis pivot, rear.
    pub lower_rear: Point3,
    /// KD, lower ball joint.
    pub lower_ball: Point3,
    /// RAT, the rack end (front, at rack 0) or the chassis point (rear).
    pub tie_rod_inner: Point3,
    /// WCT, the tie-rod joint on the knuckle.
    pub tie_rod_outer: Point3,
}

impl Hardpoints {
    /// Name (as in the design file) and position of each hardpoint, in file order.
    pub fn named(&self) -> [(&'static str, Point3); 8] {
        [
            ("upper_front", self.upper_front),
            ("upper_rear", self.upper_rear),
            ("upper_ball", self.upper_ball),
            ("lower_front", self.lower_front),
            ("lower_rear", self.lower_rear),
            ("lower_ball", self.lower_ball),
            ("tie_rod_inner", self.tie_rod_inner),
            ("tie_rod_outer", self.tie_rod_outer),
        ]
    }
}

/// The wheel, fixed to the knuckle.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// W, the wheel centre at design.
    pub center: Point3,
    /// Loaded radius, mm.
    pub radius: Real,
    /// Tyre width, mm (drawing only).
    pub width: Real,
    /// Static camber at design, degrees (negative: top inboard).
    pub camber_deg: Real,
    /// Static toe at design, degrees (positive: toe-in).
    pub toe_deg: Real,
}

/// Default sweep range of wheel travel, mm (both ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Travel {
    pub bump: Real,
    pub droop: Real,
}

/// Rack travel range, mm (front only); `min ≤ 0 ≤ max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackTravel {
    pub min: Real,
    pub max: Real,
}

/// Whole-vehicle figures for anti-dive/anti-squat and Ackermann.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    pub wheelbase: Real,
    pub cg_height: Real,
    /// Share of the braking force on the front axle, 0..1.
    pub brake_front_fraction: Real,
    /// Share of the drive force on the front axle, 0..1, where the file gives it (anti-lift).
    pub drive_front_fraction: Option<Real>,
}

/// Which poses a target constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetScope {
    /// The design position only.
    Design,
    /// Every pose of the default travel sweep (rack 0).
    Travel,
    /// Every pose of the default rack sweep (travel 0), front only.
    Rack,
    /// Every load case of the `loads` section (docs/loads.md).
    Loads,
    /// Every pose of travel × rack: the design's travel and rack ranges (docs/packaging.md).
    Surface,
}

impl TargetScope {
    /// How a target's scope reads in a sentence: `at design`, `over travel`, `over rack`.
    pub fn text(self) -> &'static str {
        match self {
            TargetScope::Design => "at design",
            TargetScope::Travel => "over travel",
            TargetScope::Rack => "over rack",
            TargetScope::Loads => "over every load case",
            TargetScope::Surface => "over travel × rack",
        }
    }

    /// `design`, `travel` or `rack`, as in the design file's `over`.
    pub fn as_str(self) -> &'static str {
        match self {
            TargetScope::Design => "design",
            TargetScope::Travel => "travel",
            TargetScope::Rack => "rack",
            TargetScope::Loads => "loads",
            TargetScope::Surface => "surface",
        }
    }
}

/// A quantity over every load case (docs/loads.md) that a target can bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadMeasure {
    /// `max_member_force_n`: the largest axial force, tension or compression, in any member (the
    /// tie rod, the rod, the damper and the four arm legs) over every case.
    MaxMemberForce,
    /// `max_pickup_force_n`: the largest force at any chassis point over every case.
    MaxPickupForce,
}

impl LoadMeasure {
    /// Both, in the order the docs list them.
    pub const ALL: [LoadMeasure; 2] = [LoadMeasure::MaxMemberForce, LoadMeasure::MaxPickupForce];

    /// The target's name in the design file.
    pub const fn name(self) -> &'static str {
        match self {
            LoadMeasure::MaxMemberForce => "max_member_force_n",
            LoadMeasure::MaxPickupForce => "max_pickup_force_n",
        }
    }

    /// A short human label.
    pub const fn label(self) -> &'static str {
        match self {
            LoadMeasure::MaxMemberForce => "Largest member force (any case)",
            LoadMeasure::MaxPickupForce => "Largest chassis-point force (any case)",
        }
    }

    /// The one of `name`, if any.
    pub fn by_name(name: &str) -> Option<LoadMeasure> {
        LoadMeasure::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// What a target bounds: a sweep column at its poses, or a load quantity over the load cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    Column(Col),
    Load(LoadMeasure),
}

impl Measure {
    /// The unit, for tables.
    pub fn unit(self) -> &'static str {
        match self {
            Measure::Column(c) => c.unit(),
            Measure::Load(_) => "N",
        }
    }

    /// A short human label.
    pub fn label(self) -> &'static str {
        match self {
            Measure::Column(c) => c.label(),
            Measure::Load(l) => l.label(),
        }
    }

    /// The column, for a column target.
    pub fn col(self) -> Option<Col> {
        match self {
            Measure::Column(c) => Some(c),
            Measure::Load(_) => None,
        }
    }
}

/// A design target: `quantity` (a docs/columns.md column, or a docs/loads.md load quantity) must lie in
/// `[min, max]` over `scope`.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The quantity's name, for messages.
    pub quantity: &'static str,
    pub measure: Measure,
    pub scope: TargetScope,
    pub min: Real,
    pub max: Real,
}

/// A validated design: one LEFT corner.
#[derive(Debug, Clone)]
pub struct Design {
    /// Free text, shown in reports.
    pub name: String,
    /// The file it was read from, as given (for messages).
    pub file: String,
    pub axle: Axle,
    pub hardpoints: Hardpoints,
    pub wheel: Wheel,
    pub travel: Travel,
    /// Present exactly when `axle` is front.
    pub rack: Option<RackTravel>,
    pub vehicle: Option<Vehicle>,
    pub targets: Vec<Target>,
    /// The spring and damper (docs/actuation.md), when the file has an `actuation` section.
    pub actuation: Option<Actuation>,
    /// The load cases (docs/loads.md), in file order; empty without a `loads` section.
    pub loads: Vec<LoadCase>,
    /// The wheel solid's and the parts' sizes (docs/packaging.md), when the file has a `packaging` section.
    pub packaging: Option<Packaging>,
    source: String,
}

/// A design file that cannot be used, with where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct DesignError {
    pub file: String,
    /// Dotted key, e.g. `hardpoints.upper_ball`; empty for the whole file.
    pub key: String,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub message: String,
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        if !self.key.is_empty() {
            write!(f, ": {}", self.key)?;
        }
        write!(f, ": {}", self.message)
    }
}

/// The text of `path`, a `what` (e.g. "design file") that is `looks` (e.g. "a few kB of YAML"), at
/// most [`MAX_FILE_BYTES`], and its name for messages; a file too big, not text or unreadable is a
/// [`DesignError`] naming it (the car file reads through this too).
pub(crate) fn read_source(path: &Path, what: &str, looks: &str) -> Result<(String, String), DesignError> {
    let file = path.display().to_string();
    let source = crate::output::read_bounded(path, MAX_FILE_BYTES).map_err(|e| DesignError {
        file: file.clone(),
        key: String::new(),
        line: None,
        column: None,
        message: match e.kind() {
            std::io::ErrorKind::FileTooLarge => format!("{e}: a {what} is {looks}, this is not one"),
            std::io::ErrorKind::InvalidData => format!("{e}: a {what} is YAML text"),
            _ => format!("cannot read the {what}: {e}"),
        },
    })?;
    Ok((source, file))
}

/// Points in a default sweep (travel from −droop to +bump, or the rack's range).
pub const DEFAULT_POINTS: usize = 61;

impl Design {
    /// Reads and validates a design file.
    pub fn load(path: &Path) -> Result<Design, DesignError> {
        let (source, file) = read_source(path, "design file", "a few kB of YAML")?;
        Design::parse(&source, &file)
    }

    /// Parses and validates design text; `file` names it in messages.
    pub fn parse(source: &str, file: &str) -> Result<Design, DesignError> {
        if source.trim().is_empty() {
            return Err(DesignError {
                file: file.into(),
                key: String::new(),
                line: None,
                column: None,
                message: "the design file is empty".into(),
            });
        }
        if let Some((line, column)) = too_deep(source) {
            return Err(DesignError {
                file: file.into(),
                key: String::new(),
                line: Some(line),
                column: Some(column),
                message: format!("brackets nested deeper than {MAX_NESTING} levels: a design file is not this deep"),
            });
        }
        let raw: RawDesign = serde_yaml::from_str(source).map_err(|e| yaml_error(&e, file))?;
        Validator { source, file }.design(raw)
    }

    /// Whether `other` says the same as this design, field by field (its text and file aside):
    /// what a rewrite of some numbers must leave unchanged besides them.
    pub fn same_content(&self, other: &Design) -> bool {
        self.name == other.name
            && self.axle == other.axle
            && self.hardpoints == other.hardpoints
            && self.wheel == other.wheel
            && self.travel == other.travel
            && self.rack == other.rack
            && self.vehicle == other.vehicle
            && self.targets == other.targets
            && self.actuation == other.actuation
            && self.loads == other.loads
            && self.packaging == other.packaging
    }

    /// The design file's text, as read.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// A [`DesignError`] about `key` of this design, placed at the key's line where it can be found.
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> DesignError {
        Validator { source: &self.source, file: &self.file }.error(key, message)
    }

    /// The default travel values: −droop … +bump in [`DEFAULT_POINTS`].
    pub fn default_travel(&self) -> Vec<Real> {
        crate::math::linspace(-self.travel.droop, self.travel.bump, DEFAULT_POINTS)
    }

    /// The default rack values: the rack range in [`DEFAULT_POINTS`] (just 0 for a rear corner).
    pub fn default_rack(&self) -> Vec<Real> {
        match self.rack {
            Some(r) => crate::math::linspace(r.min, r.max, DEFAULT_POINTS),
            None => vec![0.0],
        }
    }

    /// The rack range, `[0, 0]` for a rear corner.
    pub fn rack_range(&self) -> (Real, Real) {
        self.rack.map_or((0.0, 0.0), |r| (r.min, r.max))
    }

    /// A hex SHA-256 of the file's bytes: names the exact revision in reports.
    pub fn content_hash(&self) -> String {
        use sha2::{Digest, Sha256};
        let digest = Sha256::digest(self.source.as_bytes());
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Reads YAML text into `T` with the design file's checks and messages: empty text, brackets
/// nested too deep, then serde_yaml's errors with the file, key, line and column (the car file,
/// `src/car`, is read this way too; serde_yaml lives only in this module).
pub fn parse_yaml<T: serde::de::DeserializeOwned>(source: &str, file: &str, what: &str) -> Result<T, DesignError> {
    let whole = |line, column, message: String| DesignError { file: file.into(), key: String::new(), line, column, message };
    if source.trim().is_empty() {
        return Err(whole(None, None, format!("the {what} is empty")));
    }
    if let Some((line, column)) = too_deep(source) {
        return Err(whole(
            Some(line),
            Some(column),
            format!("brackets nested deeper than {MAX_NESTING} levels: a {what} is not this deep"),
        ));
    }
    serde_yaml::from_str(source).map_err(|e| yaml_error(&e, file))
}

/// The largest design file read: a real one is a few kB; this bounds memory and parse time on any
/// input (`/dev/zero`, a huge file).
pub const MAX_FILE_BYTES: u64 = 4 << 20;

/// The longest design name, in characters: a title, not a document (issue 27: a 3 MB name took
/// 109 s to report, every chart drawing all of it).
pub const MAX_NAME_CHARS: usize = 200;

/// The deepest bracket nesting accepted before parsing (a design needs 2). The YAML parser's time
/// grows with the square of the depth, so this keeps parsing linear in the file's size.
pub const MAX_NESTING: usize = 32;

/// The largest magnitude of any length in a design, mm: 100 m. Beyond it a number is a slip (an
/// extra zero, metres typed as µm…), and geometry that large would only exhaust memory downstream.
pub const MAX_MM: Real = 1e5;

/// Where flow brackets (`[`, `{`) first nest deeper than [`MAX_NESTING`], 1-based (line, column);
/// brackets inside quotes and comments do not count.
fn too_deep(source: &str) -> Option<(usize, usize)> {
    let mut depth = 0usize;
    for (n, line) in source.lines().enumerate() {
        let mut quote: Option<char> = None;
        let mut prev = ' ';
        let mut chars = line.char_indices().peekable();
        while let Some((i, c)) = chars.next() {
            match quote {
                Some('"') if c == '\\' => {
                    chars.next();
                }
                Some(q) if c == q => quote = None,
                Some(_) => {}
                None => match c {
                    '#' if prev.is_whitespace() || i == 0 => break,
                    '"' | '\'' if prev.is_whitespace() || "[{,:-".contains(prev) || i == 0 => quote = Some(c),
                    '[' | '{' => {
                        depth += 1;
                        if depth > MAX_NESTING {
                            return Some((n + 1, line[..i].chars().count() + 1));
                        }
                    }
                    ']' | '}' => depth = depth.saturating_sub(1),
                    _ => {}
                },
            }
            prev = c;
        }
    }
    None
}

/// serde_yaml's message is `path: reason at line L column C`; split it into our parts.
fn yaml_error(e: &serde_yaml::Error, file: &str) -> DesignError {
    let mut message = e.to_string();
    let (line, column) = match e.location() {
        Some(loc) => (Some(loc.line()), Some(loc.column())),
        None => (None, None),
    };
    // Drop serde_yaml's own " at line L column C" (we give file:line:col in front).
    while let Some(i) = message.find(" at line ") {
        let rest = &message[i + 9..];
        let end = rest.find(" column ").map(|c| {
            let tail = &rest[c + 8..];
            c + 8 + tail.find(|ch: char| !ch.is_ascii_digit()).unwrap_or(tail.len())
        });
        match end {
            Some(e) => message.replace_range(i..i + 9 + e, ""),
            None => break,
        }
    }
    if message.contains("while parsing") || message.contains("while scanning") {
        message = format!("YAML syntax: {message}");
    }
    let mut message = message.replace("expected f64", "expected a number");
    let mut key = String::new();
    // serde_yaml prefixes the path of the failing value, e.g. `hardpoints.upper_ball: invalid type…`.
    if let Some((path, rest)) = message.split_once(": ") {
        let is_path = !path.is_empty() && path.chars().all(|c| c.is_ascii_alphanumeric() || "_.[]-".contains(c));
        if is_path {
            key = path.to_string();
            message = rest.to_string();
        }
    }
    if key.is_empty() && message.contains("missing field") {
        key = "(top level)".to_string();
    }
    // serde names our private structs (`struct RawWheel`): say what the file needs instead.
    let message = match message.find("struct Raw") {
        Some(i) => {
            let end = message[i + 10..].find(|c: char| !c.is_ascii_alphanumeric()).map_or(message.len(), |e| i + 10 + e);
            format!("{}a mapping{}", &message[..i], &message[end..])
        }
        None => message,
    };
    let message = match message.strip_prefix("invalid type: ").and_then(|m| m.split_once(", expected ")) {
        Some((found, expected)) => format!("wrong type: expected {expected}, found {found}"),
        None if message.starts_with("invalid length") => format!("wrong number of values: {}", &message["invalid length ".len()..]),
        None => message,
    };
    DesignError { file: file.to_string(), key, line, column, message }
}

/// Checks values of a YAML file, each error placed at its key's line (the car file's checks, in
/// src/car/file.rs, are methods of this too).
pub(crate) struct Validator<'a> {
    pub(crate) source: &'a str,
    pub(crate) file: &'a str,
}

/// Below this (mm) two points count as coincident, or a point as lying on a line.
const COINCIDENT_MM: Real = 1e-6;

impl Validator<'_> {
    pub(crate) fn error(&self, key: &str, message: impl Into<String>) -> DesignError {
        let (line, column) = match locate(self.source, key) {
            Some((l, c)) => (Some(l), Some(c)),
            None => (None, None),
        };
        DesignError { file: self.file.to_string(), key: key.to_string(), line, column, message: message.into() }
    }

    pub(crate) fn finite(&self, key: &str, v: Real) -> Result<Real, DesignError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(key, format!("not a finite number ({v})")))
        }
    }

    /// A finite length in mm, at most [`MAX_MM`] in magnitude.
    fn length(&self, key: &str, v: Real) -> Result<Real, DesignError> {
        let v = self.finite(key, v)?;
        if v.abs() > MAX_MM {
            return Err(self.error(key, format!("{} mm is beyond ±{MAX_MM} mm (100 m): not a suspension dimension", shortest(v))));
        }
        Ok(v)
    }

    fn point(&self, key: &str, p: [Real; 3]) -> Result<Point3, DesignError> {
        for (i, v) in p.iter().enumerate() {
            self.length(&format!("{key}[{i}]"), *v)?;
        }
        Ok(point(p))
    }

    fn positive(&self, key: &str, v: Real) -> Result<Real, DesignError> {
        let v = self.length(key, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.error(key, format!("must be greater than 0 (got {})", shortest(v))))
        }
    }

    fn design(&self, raw: RawDesign) -> Result<Design, DesignError> {
        let chars = raw.name.chars().count();
        if chars > MAX_NAME_CHARS {
            // Every chart, page and sheet sets the name: a megabyte of it took minutes to draw.
            return Err(self.error(
                "name",
                format!("{chars} characters: a design's name is at most {MAX_NAME_CHARS} (it titles every chart and page; keep notes in comments)"),
            ));
        }
        let axle = match raw.axle {
            RawAxle::Front => Axle::Front,
            RawAxle::Rear => Axle::Rear,
        };
        let h = &raw.hardpoints;
        let hp = Hardpoints {
            upper_front: self.point("hardpoints.upper_front", h.upper_front)?,
            upper_rear: self.point("hardpoints.upper_rear", h.upper_rear)?,
            upper_ball: self.point("hardpoints.upper_ball", h.upper_ball)?,
            lower_front: self.point("hardpoints.lower_front", h.lower_front)?,
            lower_rear: self.point("hardpoints.lower_rear", h.lower_rear)?,
            lower_ball: self.point("hardpoints.lower_ball", h.lower_ball)?,
            tie_rod_inner: self.point("hardpoints.tie_rod_inner", h.tie_rod_inner)?,
            tie_rod_outer: self.point("hardpoints.tie_rod_outer", h.tie_rod_outer)?,
        };
        self.geometry(&hp)?;
        let w = &raw.wheel;
        let wheel = Wheel {
            center: self.point("wheel.center", w.center)?,
            radius: self.positive("wheel.radius", w.radius)?,
            width: self.positive("wheel.width", w.width)?,
            camber_deg: self.finite("wheel.camber_deg", w.camber_deg)?,
            toe_deg: self.finite("wheel.toe_deg", w.toe_deg)?,
        };
        for (key, v) in [("wheel.camber_deg", wheel.camber_deg), ("wheel.toe_deg", wheel.toe_deg)] {
            if v.abs() >= 45.0 {
                return Err(self.error(key, format!("{}° is not a plausible static angle (|angle| < 45°)", shortest(v))));
            }
        }
        if (wheel.center - hp.upper_ball).norm() < COINCIDENT_MM || (wheel.center - hp.lower_ball).norm() < COINCIDENT_MM {
            // Not degenerate in itself, but almost certainly a copy-paste slip.
            return Err(self.error("wheel.center", "coincides with a ball joint"));
        }

        let travel = match &raw.travel {
            Some(t) => {
                let bump = self.length("travel.bump", t.bump)?;
                let droop = self.length("travel.droop", t.droop)?;
                if bump < 0.0 || droop < 0.0 {
                    return Err(
                        self.error(if bump < 0.0 { "travel.bump" } else { "travel.droop" }, "must be ≥ 0 (both are distances from design)")
                    );
                }
                if bump + droop == 0.0 {
                    return Err(self.error("travel", "bump and droop are both 0: the sweep would be a single pose"));
                }
                Travel { bump, droop }
            }
            None => return Err(self.error("", "missing field `travel`")),
        };

        let rack = match (axle, &raw.rack) {
            (Axle::Rear, Some(_)) => {
                return Err(self.error(
                    "rack",
                    "a rear corner has no rack: its tie rod is fixed to the chassis (remove `rack`, or set `axle: front`)",
                ));
            }
            (Axle::Rear, None) => None,
            (Axle::Front, None) => return Err(self.error("", "missing field `rack` (a front corner needs its rack travel)")),
            (Axle::Front, Some(r)) => {
                let min = self.length("rack.travel[0]", r.travel[0])?;
                let max = self.length("rack.travel[1]", r.travel[1])?;
                if !(min <= 0.0 && 0.0 <= max && min < max) {
                    return Err(
                        self.error("rack.travel", format!("must be [min, max] with min ≤ 0 ≤ max and min < max (got [{min}, {max}])"))
                    );
                }
                Some(RackTravel { min, max })
            }
        };

        let vehicle = match &raw.vehicle {
            None => None,
            Some(v) => {
                // Anti-dive needs the brake balance; a rear corner (anti-squat) does not.
                let brake = match (axle, v.brake_front_fraction) {
                    (_, Some(b)) => self.finite("vehicle.brake_front_fraction", b)?,
                    (Axle::Rear, None) => 0.0,
                    (Axle::Front, None) => {
                        return Err(self.error("vehicle", "missing field `brake_front_fraction` (a front corner's anti-dive needs it)"))
                    }
                };
                if !(0.0..=1.0).contains(&brake) {
                    return Err(self.error("vehicle.brake_front_fraction", format!("must lie in [0, 1] (got {})", shortest(brake))));
                }
                let drive = v.drive_front_fraction.map(|d| self.finite("vehicle.drive_front_fraction", d)).transpose()?;
                if let Some(d) = drive.filter(|d| !(0.0..=1.0).contains(d)) {
                    return Err(self.error("vehicle.drive_front_fraction", format!("must lie in [0, 1] (got {})", shortest(d))));
                }
                Some(Vehicle {
                    wheelbase: self.positive("vehicle.wheelbase", v.wheelbase)?,
                    cg_height: self.positive("vehicle.cg_height", v.cg_height)?,
                    brake_front_fraction: brake,
                    drive_front_fraction: drive,
                })
            }
        };

        let actuation = raw.actuation.as_ref().map(|a| self.actuation(a)).transpose()?;
        let loads = raw.loads.as_ref().map(|l| self.loads(l, axle, actuation.is_some())).transpose()?.unwrap_or_default();

        let packaging = raw.packaging.as_ref().map(|p| self.packaging(p)).transpose()?;
        let features = Features { packaging: packaging.is_some(), ..Features::new(vehicle.as_ref(), actuation.as_ref()) };

        let mut targets = Vec::new();
        for (name, t) in raw.targets.map(|t| t.0).unwrap_or_default() {
            let key = format!("targets.{name}");
            if let Some(m) = LoadMeasure::by_name(&name) {
                targets.push(self.load_target(&key, m, &t, !loads.is_empty())?);
                continue;
            }
            let Some(column) = columns::by_name(&name) else {
                return Err(self.error(&key, format!("unknown quantity `{name}`; targets name a column of `wishbone sweep` (see docs/columns.md), e.g. camber_gain_deg_per_mm, scrub_radius_mm, toe_deg, or a load quantity (max_member_force_n, max_pickup_force_n)")));
            };
            if t.single {
                return Err(self.error(&key, format!("`{name}` needs a range [min, max] (one number bounds only the load targets)")));
            }
            if !column.applies_to(axle, features) {
                return Err(self.error(
                    &key,
                    format!(
                        "`{name}` is not defined for this design ({} axle{}{})",
                        axle.as_str(),
                        if vehicle.is_some() { "" } else { ", no `vehicle`" },
                        features.missing_for(column),
                    ),
                ));
            }
            let scope = match t.over.as_deref() {
                None | Some("design") => TargetScope::Design,
                Some("travel") => TargetScope::Travel,
                Some("rack") if axle == Axle::Front => TargetScope::Rack,
                Some("rack") => return Err(self.error(&format!("{key}.over"), "`over: rack` needs a front (steered) corner")),
                Some("surface") => TargetScope::Surface,
                Some(other) => {
                    return Err(
                        self.error(&format!("{key}.over"), format!("unknown scope `{other}`: expected design, travel, rack or surface"))
                    )
                }
            };
            let min = self.finite(&format!("{key}.range[0]"), t.range[0])?;
            let max = self.finite(&format!("{key}.range[1]"), t.range[1])?;
            if min > max {
                return Err(self.error(&key, format!("range [{}, {}] is empty: min must not exceed max", shortest(min), shortest(max))));
            }
            targets.push(Target { quantity: column.name, measure: Measure::Column(column.id), scope, min, max });
        }
        // The damper's stroke limits are a target over the travel sweep (docs/actuation.md).
        if let Some((min, max)) = actuation.and_then(|a| a.damper_length) {
            targets.push(Target {
                quantity: Col::DamperLength.name(),
                measure: Measure::Column(Col::DamperLength),
                scope: TargetScope::Travel,
                min,
                max,
            });
        }

        Ok(Design {
            name: raw.name,
            file: self.file.to_string(),
            axle,
            hardpoints: hp,
            wheel,
            travel,
            rack,
            vehicle,
            targets,
            actuation,
            loads,
            packaging,
            source: self.source.to_string(),
        })
    }

    /// A load target (docs/loads.md): one number (the largest allowed) or a range, over every case.
    fn load_target(&self, key: &str, m: LoadMeasure, t: &raw::RawTarget, has_loads: bool) -> Result<Target, DesignError> {
        if !has_loads {
            return Err(self.error(key, format!("`{}` bounds the load cases, and the design has no `loads` section", m.name())));
        }
        if let Some(over) = &t.over {
            if over != "loads" {
                return Err(
                    self.error(&format!("{key}.over"), format!("a load target is over every load case (`over: loads`), not `{over}`"))
                );
            }
        }
        let min = self.finite(&format!("{key}.range[0]"), t.range[0])?;
        let max = self.finite(&format!("{key}.range[1]"), t.range[1])?;
        if max <= 0.0 || min > max {
            return Err(self
                .error(key, format!("must be a largest force > 0 N, or a range [min, max] (got [{}, {}])", shortest(min), shortest(max))));
        }
        Ok(Target { quantity: m.name(), measure: Measure::Load(m), scope: TargetScope::Loads, min, max })
    }

    /// Degenerate geometry: zero-length arms, pivot axes, kingpin or tie rod.
    fn geometry(&self, h: &Hardpoints) -> Result<(), DesignError> {
        let same = |a: Point3, b: Point3| (a - b).norm() < COINCIDENT_MM;
        let on_line = |p: Point3, a: Point3, b: Point3| {
            let d = (b - a).normalize();
            let v = p - a;
            (v - d * v.dot(&d)).norm() < COINCIDENT_MM
        };
        let pairs = [
            (
                "hardpoints.upper_rear",
                h.upper_front,
                h.upper_rear,
                "coincides with upper_front: the upper arm's pivot axis has zero length",
            ),
            (
                "hardpoints.lower_rear",
                h.lower_front,
                h.lower_rear,
                "coincides with lower_front: the lower arm's pivot axis has zero length",
            ),
            ("hardpoints.lower_ball", h.upper_ball, h.lower_ball, "coincides with upper_ball: the kingpin has zero length"),
            ("hardpoints.tie_rod_outer", h.tie_rod_inner, h.tie_rod_outer, "coincides with tie_rod_inner: the tie rod has zero length"),
        ];
        for (key, a, b, why) in pairs {
            if same(a, b) {
                return Err(self.error(key, why));
            }
        }
        let lines = [
            (
                "hardpoints.upper_ball",
                h.upper_ball,
                h.upper_front,
                h.upper_rear,
                "lies on the upper arm's pivot axis (upper_front–upper_rear): the arm has zero length",
            ),
            (
                "hardpoints.lower_ball",
                h.lower_ball,
                h.lower_front,
                h.lower_rear,
                "lies on the lower arm's pivot axis (lower_front–lower_rear): the arm has zero length",
            ),
            (
                "hardpoints.tie_rod_outer",
                h.tie_rod_outer,
                h.lower_ball,
                h.upper_ball,
                "lies on the kingpin axis (lower_ball–upper_ball): the tie rod cannot steer the knuckle",
            ),
        ];
        for (key, p, a, b, why) in lines {
            if on_line(p, a, b) {
                return Err(self.error(key, why));
            }
        }
        for (key, a, b, what) in [
            ("hardpoints.upper_rear", h.upper_front, h.upper_rear, "the upper arm's pivot axis"),
            ("hardpoints.lower_rear", h.lower_front, h.lower_rear, "the lower arm's pivot axis"),
        ] {
            let d = (b - a).normalize();
            if d.z.abs() > 1.0 - 1e-9 {
                return Err(
                    self.error(key, format!("{what} is vertical: an arm's angle is measured from the horizontal about its pivot axis"))
                );
            }
        }
        let k = (h.upper_ball - h.lower_ball).normalize();
        if k.z.abs() < 1e-9 {
            return Err(self.error("hardpoints.upper_ball", "the kingpin (lower_ball → upper_ball) is horizontal"));
        }
        if k.z < 0.0 {
            return Err(self.error("hardpoints.upper_ball", "upper_ball is below lower_ball: the kingpin must point up (swap them?)"));
        }
        Ok(())
    }
}
