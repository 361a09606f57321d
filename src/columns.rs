//! The column catalogue: every quantity a sweep writes, by its docs/columns.md name, in output order, with
//! a typed id per column ([`Col`]) so that code names a column by a value the compiler checks.
//!
//! A leaf: the design (target validation) and the kinematics (the value of each column at a pose,
//! `Metrics::get` in `kinematics::columns`) both use it, and it uses neither. Names from users
//! (targets, `--chart`, `tune`) go through [`by_name`].

use serde::Serialize;

/// Whether the corner is steered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axle {
    /// Steered: the tie rod's inner joint rides on the rack (2 DOF: λ and rack).
    Front,
    /// The tie rod's inner joint is fixed to the chassis (1 DOF: λ).
    Rear,
}

impl Axle {
    /// `front` or `rear`, as in the design file.
    pub fn as_str(self) -> &'static str {
        match self {
            Axle::Front => "front",
            Axle::Rear => "rear",
        }
    }
}

/// Which designs a column applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Applies {
    All,
    Front,
    FrontWithVehicle,
    /// Front, with `vehicle.drive_front_fraction`.
    FrontWithDrive,
    RearWithVehicle,
    /// With an `actuation` section (docs/actuation.md).
    WithActuation,
    /// With an actuation of `kind: rocker`.
    WithRocker,
    /// With a spring rate.
    WithSpring,
    /// With a spring rate and a sprung mass.
    WithMass,
    /// With an anti-roll bar (`actuation.anti_roll_bar`).
    WithBar,
    /// With a `packaging` section (docs/packaging.md).
    WithPackaging,
}

impl Applies {
    /// Which designs have the column, in a word or two (`wishbone columns`).
    pub fn name(self) -> &'static str {
        match self {
            Applies::All => "all",
            Applies::Front => "front",
            Applies::FrontWithVehicle => "front+vehicle",
            Applies::FrontWithDrive => "front+drive",
            Applies::RearWithVehicle => "rear+vehicle",
            Applies::WithActuation => "actuation",
            Applies::WithRocker => "rocker",
            Applies::WithSpring => "spring",
            Applies::WithMass => "spring+mass",
            Applies::WithBar => "anti-roll bar",
            Applies::WithPackaging => "packaging",
        }
    }
}

/// What a design has beyond its axle, for which columns apply (`Features::new` is beside the
/// design's `Actuation`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Features {
    pub vehicle: bool,
    /// `vehicle.drive_front_fraction` is given.
    pub drive: bool,
    pub actuation: bool,
    pub rocker: bool,
    pub spring: bool,
    pub mass: bool,
    /// `actuation.anti_roll_bar` is given.
    pub bar: bool,
    /// A `packaging` section (docs/packaging.md).
    pub packaging: bool,
}

impl Features {
    /// What the design lacks for an actuation or drive column, for messages (empty otherwise).
    pub fn missing_for(&self, c: &Column) -> &'static str {
        match c.applies {
            Applies::FrontWithDrive if self.vehicle && !self.drive => ", no `vehicle.drive_front_fraction`",
            Applies::WithActuation if !self.actuation => ", no `actuation`",
            Applies::WithRocker if !self.rocker => ", no rocker (`actuation.kind: rocker`)",
            Applies::WithSpring if !self.spring => ", no `actuation.spring_rate_n_per_mm`",
            Applies::WithMass if !self.mass => ", no `actuation.spring_rate_n_per_mm` and `sprung_mass_kg`",
            Applies::WithBar if !self.bar => ", no `actuation.anti_roll_bar`",
            Applies::WithPackaging if !self.packaging => ", no `packaging`",
            _ => "",
        }
    }
}

/// What kind of value a column holds (tests hold derivative columns to a relative tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A coordinate or the pose's own parameters, mm or degrees.
    Position,
    /// An angle of the wheel or kingpin, degrees.
    Angle,
    /// From a derivative with respect to travel or rack.
    Derivative,
    /// A unit vector's component.
    Direction,
}

/// One output column. Its value at a pose is `Column::value(&Metrics)` (in `kinematics::columns`).
#[derive(Debug)]
pub struct Column {
    pub id: Col,
    /// The name in CSV headers, JSON keys and `targets`.
    pub name: &'static str,
    /// Unit, for tables and axis labels.
    pub unit: &'static str,
    /// A short human label (charts, tables).
    pub label: &'static str,
    /// A one-line definition with its sign convention (`wishbone columns`).
    pub definition: &'static str,
    pub applies: Applies,
    pub kind: Kind,
}

impl Column {
    /// Whether the column exists for a design of this axle, with or without `vehicle`.
    /// (The actuation columns need [`Column::applies_to`].)
    pub fn applies(&self, axle: Axle, has_vehicle: bool) -> bool {
        self.applies_to(axle, Features { vehicle: has_vehicle, ..Features::default() })
    }

    /// Whether the column exists for a design of this axle with these features.
    pub fn applies_to(&self, axle: Axle, has: Features) -> bool {
        match self.applies {
            Applies::All => true,
            Applies::Front => axle == Axle::Front,
            Applies::FrontWithVehicle => axle == Axle::Front && has.vehicle,
            Applies::FrontWithDrive => axle == Axle::Front && has.drive,
            Applies::RearWithVehicle => axle == Axle::Rear && has.vehicle,
            Applies::WithActuation => has.actuation,
            Applies::WithRocker => has.rocker,
            Applies::WithSpring => has.spring,
            Applies::WithMass => has.mass,
            Applies::WithBar => has.bar,
            Applies::WithPackaging => has.packaging,
        }
    }
}

/// The id enum and [`ALL`] from one list, so they cannot disagree: `ALL[id as usize].id == id`.
macro_rules! catalogue {
    ($($id:ident: $name:literal, $unit:literal, $label:literal, $applies:ident, $kind:ident, $definition:literal;)*) => {
        /// A column of the catalogue, by a name the compiler checks.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Col {
            $(#[doc = concat!("`", $name, "`: ", $label, ".")] $id,)*
        }

        impl Col {
            /// The column's docs/columns.md name (usable in constants).
            pub const fn name(self) -> &'static str {
                match self {
                    $(Col::$id => $name,)*
                }
            }

            /// The column's unit.
            pub const fn unit(self) -> &'static str {
                match self {
                    $(Col::$id => $unit,)*
                }
            }

            /// The column's short human label.
            pub const fn label(self) -> &'static str {
                match self {
                    $(Col::$id => $label,)*
                }
            }

            /// The column's one-line definition (`wishbone columns`; docs/columns.md has the full one).
            pub const fn definition(self) -> &'static str {
                match self {
                    $(Col::$id => $definition,)*
                }
            }
        }

        /// Every column, in output order: docs/columns.md first, then the extras.
        pub static ALL: &[Column] = &[
            $(Column { id: Col::$id, name: $name, unit: $unit, label: $label, definition: $definition, applies: Applies::$applies, kind: Kind::$kind },)*
        ];
    };
}

catalogue! {
    Travel: "travel_mm", "mm", "Wheel travel", All, Position,
        "W_z − W_z at design, + in bump; in a sweep the requested value exactly (W_z is solved to it)";
    Rack: "rack_mm", "mm", "Rack travel", All, Position,
        "rack displacement along +y moving the tie rod's inner joint (0 on a rear corner)";
    Lambda: "lambda_deg", "deg", "Lower arm angle λ", All, Angle,
        "lower arm angle λ about its pivot axis, from horizontal in ΣTD, + arm up";
    Tau: "tau_deg", "deg", "Upper arm angle τ", All, Angle,
        "upper arm angle τ about its pivot axis, from horizontal in ΣTU, + arm up";
    Rho: "rho_deg", "deg", "Steering arm angle ρ", All, Angle,
        "steering arm angle ρ: the tie-rod joint's angle about the kingpin in ΣTK";
    WheelCenterX: "wheel_center_x_mm", "mm", "Wheel centre x", All, Position,
        "W_x, the wheel centre";
    WheelCenterY: "wheel_center_y_mm", "mm", "Wheel centre y", All, Position,
        "W_y, the wheel centre";
    WheelCenterZ: "wheel_center_z_mm", "mm", "Wheel centre z", All, Position,
        "W_z, the wheel centre";
    Camber: "camber_deg", "deg", "Camber", All, Angle,
        "−asin(a_z), a the spin axis (outboard): + with the wheel's top leaning outboard";
    Toe: "toe_deg", "deg", "Toe (in +)", All, Angle,
        "atan2(a_x, a_y): + toe-in (the wheel's front turned inboard)";
    Steer: "steer_deg", "deg", "Steer angle (left +)", All, Angle,
        "heading change from design about +z (toe at design − toe): + turns the car left";
    Caster: "caster_deg", "deg", "Caster", All, Angle,
        "atan2(−k_x, k_z), k the kingpin axis KD→KU: + with the kingpin's top rearward";
    Kpi: "kpi_deg", "deg", "Kingpin inclination", All, Angle,
        "atan2(−k_y, k_z): + with the kingpin's top inboard";
    ScrubRadius: "scrub_radius_mm", "mm", "Scrub radius", All, Position,
        "(C − G)·l at the ground, G the kingpin's ground point: + when G is inboard of C";
    Trail: "trail_mm", "mm", "Trail (ground)", All, Position,
        "(G − C)·h along the wheel's ground line: + when G is ahead of C";
    ContactX: "contact_x_mm", "mm", "Contact point x", All, Position,
        "C_x, the contact point (lowest point of the wheel's circle)";
    ContactY: "contact_y_mm", "mm", "Contact point y", All, Position,
        "C_y, the contact point";
    ContactZ: "contact_z_mm", "mm", "Contact point z", All, Position,
        "C_z, the contact point (the ground's height)";
    KingpinOffsetWc: "kingpin_offset_wc_mm", "mm", "Kingpin offset at wheel centre", All, Position,
        "(W − kingpin point at W's height)·l: + when the kingpin is inboard of W";
    CamberGain: "camber_gain_deg_per_mm", "deg/mm", "Camber gain", All, Derivative,
        "d camber / d travel at the pose, rack held";
    BumpSteer: "bump_steer_deg_per_mm", "deg/mm", "Bump steer", All, Derivative,
        "d toe / d travel at the pose, rack held";
    RollCenterZ: "roll_center_z_mm", "mm", "Roll centre height (kinematic)", All, Derivative,
        "kinematic roll centre height above C_z in symmetric heave, from the contact point's velocity";
    RollCenterGeometricZ: "roll_center_geometric_z_mm", "mm", "Roll centre height (geometric)", All, Position,
        "roll centre height above C_z from the two arm planes' front-view instant centre";
    AntiDive: "anti_dive_pct", "%", "Anti-dive", FrontWithVehicle, Derivative,
        "100·(v_x/v_z)·wheelbase/cg_height·brake_front_fraction, v = d C / d travel (outboard brakes)";
    AntiSquat: "anti_squat_pct", "%", "Anti-squat", RearWithVehicle, Derivative,
        "100·(−v_x/v_z)·wheelbase/cg_height, v = d W / d travel (inboard drive)";
    Ackermann: "ackermann_pct", "%", "Ackermann", FrontWithVehicle, Derivative,
        "100·(δ_inner − δ_outer)/(δ_inner,ideal − δ_outer), the right wheel the mirror at −rack";
    SteerRatio: "steer_ratio_deg_per_mm", "deg/mm", "Steering ratio (steer per rack)", Front, Derivative,
        "d steer / d rack at the pose, travel held";
    FvIcY: "fv_ic_y_mm", "mm", "Front-view instant centre y", All, Derivative,
        "IC_y = C_y − v_z/ω_x, v = d C / d travel, ω the knuckle's rate; empty where ω_x = 0 (to 1e-9·|v|)";
    FvIcZ: "fv_ic_z_mm", "mm", "Front-view instant centre z", All, Derivative,
        "IC_z = C_z + v_y/ω_x, the knuckle's front-view instant centre; empty where ω_x = 0";
    Fvsa: "fvsa_mm", "mm", "Front-view swing arm", All, Derivative,
        "|IC_y − C_y| = |v_z/ω_x|, the front-view swing-arm length; empty where ω_x = 0";
    SvIcX: "sv_ic_x_mm", "mm", "Side-view instant centre x", All, Derivative,
        "IC_x = C_x + v_z/ω_y, the knuckle's side-view instant centre; empty where ω_y = 0 (to 1e-9·|v|)";
    SvIcZ: "sv_ic_z_mm", "mm", "Side-view instant centre z", All, Derivative,
        "IC_z = C_z − v_x/ω_y, the knuckle's side-view instant centre; empty where ω_y = 0";
    Svsa: "svsa_mm", "mm", "Side-view swing arm", All, Derivative,
        "|IC_x − C_x| = |v_z/ω_y|, the side-view swing-arm length; empty where ω_y = 0";
    ToeMm: "toe_mm", "mm", "Toe at the rim (in +)", All, Position,
        "D·sin(toe), D = packaging.rim_inner_diameter, or 2·radius without a packaging section: + toe-in";
    AntiLift: "anti_lift_pct", "%", "Anti-lift (drive)", FrontWithDrive, Derivative,
        "100·(v_x/v_z)·wheelbase/cg_height·drive_front_fraction, v = d W / d travel (drive torque on the chassis)";
    Rocker: "rocker_deg", "deg", "Rocker angle", WithRocker, Angle,
        "rocker rotation from design, right hand about rocker_axis[0]→[1]";
    DamperLength: "damper_length_mm", "mm", "Damper length (eye to eye)", WithActuation, Position,
        "eye-to-eye length |damper end − damper_chassis|";
    DamperCompression: "damper_compression_mm", "mm", "Damper compression", WithActuation, Position,
        "damper length at design − length: + as the damper shortens";
    MotionRatio: "motion_ratio", "", "Motion ratio (damper / wheel)", WithActuation, Derivative,
        "d damper_compression / d travel (damper over wheel), rack held";
    WheelRate: "wheel_rate_n_per_mm", "N/mm", "Wheel rate", WithSpring, Derivative,
        "spring_rate · motion_ratio²";
    RideRate: "ride_rate_n_per_mm", "N/mm", "Ride rate", WithSpring, Derivative,
        "wheel rate in series with the tyre: wr·tr/(wr + tr); the wheel rate without a tyre rate";
    RideFrequency: "ride_frequency_hz", "Hz", "Ride frequency", WithMass, Derivative,
        "√(1000 · ride_rate / sprung_mass_kg) / 2π";
    ArbLever: "arb_lever_deg", "deg", "Anti-roll bar lever angle", WithBar, Angle,
        "the bar's lever angle β from design, right hand about lever_axis[0]→[1]";
    ArbLeverRate: "arb_lever_rate_deg_per_mm", "deg/mm", "Anti-roll bar lever rate", WithBar, Derivative,
        "dβ / d travel at the pose, rack held (exact)";
    TrailNormal: "trail_normal_mm", "mm", "Trail normal to kingpin", All, Position,
        "trail_mm · cos(caster): the lever arm square to the kingpin (some tools' mechanical trail)";
    HalfTrackChange: "half_track_change_mm", "mm", "Half-track change", All, Position,
        "C_y − C_y at design: + as the contact point moves outboard";
    WheelbaseChange: "wheelbase_change_mm", "mm", "Wheelbase change", All, Position,
        "C_x − C_x at design: + as the contact point moves forward";
    SpinAxisX: "spin_axis_x", "", "Spin axis x", All, Direction,
        "a_x, the spin axis (unit, outboard)";
    SpinAxisY: "spin_axis_y", "", "Spin axis y", All, Direction,
        "a_y, the spin axis (unit, outboard)";
    SpinAxisZ: "spin_axis_z", "", "Spin axis z", All, Direction,
        "a_z, the spin axis (unit, outboard)";
    UpperBallX: "upper_ball_x_mm", "mm", "Upper ball joint x", All, Position,
        "KU_x, the upper ball joint";
    UpperBallY: "upper_ball_y_mm", "mm", "Upper ball joint y", All, Position,
        "KU_y, the upper ball joint";
    UpperBallZ: "upper_ball_z_mm", "mm", "Upper ball joint z", All, Position,
        "KU_z, the upper ball joint";
    LowerBallX: "lower_ball_x_mm", "mm", "Lower ball joint x", All, Position,
        "KD_x, the lower ball joint";
    LowerBallY: "lower_ball_y_mm", "mm", "Lower ball joint y", All, Position,
        "KD_y, the lower ball joint";
    LowerBallZ: "lower_ball_z_mm", "mm", "Lower ball joint z", All, Position,
        "KD_z, the lower ball joint";
    TieRodOuterX: "tie_rod_outer_x_mm", "mm", "Tie-rod outer joint x", All, Position,
        "WCT_x, the tie-rod joint on the knuckle";
    TieRodOuterY: "tie_rod_outer_y_mm", "mm", "Tie-rod outer joint y", All, Position,
        "WCT_y, the tie-rod joint on the knuckle";
    TieRodOuterZ: "tie_rod_outer_z_mm", "mm", "Tie-rod outer joint z", All, Position,
        "WCT_z, the tie-rod joint on the knuckle";
    TieRodInnerX: "tie_rod_inner_x_mm", "mm", "Tie-rod inner joint x", All, Position,
        "RAT_x, the tie rod's inner joint (moved by the rack)";
    TieRodInnerY: "tie_rod_inner_y_mm", "mm", "Tie-rod inner joint y", All, Position,
        "RAT_y, the tie rod's inner joint (moved by the rack)";
    TieRodInnerZ: "tie_rod_inner_z_mm", "mm", "Tie-rod inner joint z", All, Position,
        "RAT_z, the tie rod's inner joint (moved by the rack)";
    WheelClearance: "wheel_clearance_mm", "mm", "Wheel clearance", WithPackaging, Position,
        "shortest distance from the wheel solid (rim barrel to tyre) to the nearest part, − by the depth of an overlap";
    LinkClearance: "link_clearance_mm", "mm", "Link clearance", WithPackaging, Position,
        "shortest distance between two capsules that share no joint (tie rod and legs, rod, damper), − by the depth of an overlap";
}

/// The sweep's text columns (docs/columns.md): name, one-line definition, and the number column it
/// follows in a sweep's header (it names that column's part or pair).
pub const SWEEP_TEXT_COLUMNS: [(&str, &str, Col); 2] = [
    ("wheel_clearance_part", "the part wheel_clearance_mm is measured to: a capsule's name or a joint's key", Col::WheelClearance),
    ("link_clearance_parts", "the two capsules link_clearance_mm is measured between, written A+B", Col::LinkClearance),
];

/// The columns of `wishbone loads` (docs/loads.md): name, unit, one-line definition, in output
/// order (a test holds them to the table's header).
pub const LOADS_DEFINITIONS: [(&str, &str, &str); 10] = [
    ("case", "", "the load case's name, as in the design's `loads` section"),
    ("item", "", "the chassis point, joint or member the row is about"),
    ("x_mm", "mm", "the item's position at the case's pose, x (empty for a member)"),
    ("y_mm", "mm", "the item's position at the case's pose, y"),
    ("z_mm", "mm", "the item's position at the case's pose, z"),
    ("axial_n", "N", "a member's tension (spring: compression) or, at an arm pivot, the force along the leg to its ball joint, + pulling"),
    ("force_x_n", "N", "the force's x component: on the chassis at a chassis point, on the knuckle or arm at a joint"),
    ("force_y_n", "N", "the force's y component"),
    ("force_z_n", "N", "the force's z component"),
    ("shear_n", "N", "at an arm pivot: the magnitude of the force square to the leg (empty elsewhere)"),
];

/// The columns of `wishbone sensitivity` (docs/sensitivity.md), as [`LOADS_DEFINITIONS`].
pub const SENSITIVITY_DEFINITIONS: [(&str, &str, &str); 5] = [
    ("point", "", "the point moved: a hardpoint, `wheel.center` or `actuation.…`, in file order"),
    ("axis", "", "the coordinate moved: x, y or z"),
    ("quantity", "", "the design-position column differentiated"),
    ("unit", "", "the quantity's unit per mm, e.g. (deg/mm)/mm"),
    ("per_mm", "see unit", "d quantity / d coordinate, everything else held; empty where the move breaks the linkage"),
];

/// The columns of `wishbone car`'s table (docs/car.md), as [`LOADS_DEFINITIONS`]; the quantities
/// in its `quantity` column are `car::Quantity`'s, each with its unit and definition.
pub const CAR_DEFINITIONS: [(&str, &str, &str); 5] = [
    ("quantity", "", "the car quantity of the row (listed below with its unit), in docs/car.md's order"),
    ("axle", "", "front or rear for an axle's value, car for the whole car's"),
    ("lateral_g", "g", "a cornering state's lateral acceleration, + turning left (empty for a static quantity)"),
    ("value", "see unit", "the quantity's value (empty where it is undefined, e.g. parallel roll-centre lines)"),
    ("unit", "", "the quantity's unit, e.g. N·m/deg, deg/g (empty for a ratio or a flag)"),
];

impl Col {
    /// The catalogue entry.
    pub fn column(self) -> &'static Column {
        &ALL[self as usize]
    }
}

/// The column called `name` (for names from users: targets, `--chart`, `tune`).
pub fn by_name(name: &str) -> Option<&'static Column> {
    ALL.iter().find(|c| c.name == name)
}

/// The columns that apply to a design, in output order (without the actuation columns: see
/// [`for_features`]).
pub fn for_design(axle: Axle, has_vehicle: bool) -> Vec<&'static Column> {
    ALL.iter().filter(|c| c.applies(axle, has_vehicle)).collect()
}

/// The columns that apply to a design of this axle with these features, in output order.
pub fn for_features(axle: Axle, has: Features) -> Vec<&'static Column> {
    ALL.iter().filter(|c| c.applies_to(axle, has)).collect()
}

/// The roll columns' id enum, [`RollCol::ALL`] and [`ROLL_COLUMNS`] from one list.
macro_rules! roll_catalogue {
    ($($id:ident: $name:literal, $unit:literal, $definition:literal;)*) => {
        /// A column of `wishbone roll` (docs/roll.md), by a name the compiler checks; its value at a
        /// roll point is `RollPoint::get` (beside the roll sweep).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum RollCol {
            $(#[doc = concat!("`", $name, "`.")] $id,)*
        }

        impl RollCol {
            /// Every roll column, in output order.
            pub const ALL: [RollCol; [$($name),*].len()] = [$(RollCol::$id),*];

            /// The column's docs/roll.md name.
            pub const fn name(self) -> &'static str {
                match self {
                    $(RollCol::$id => $name,)*
                }
            }

            /// The column's unit.
            pub const fn unit(self) -> &'static str {
                match self {
                    $(RollCol::$id => $unit,)*
                }
            }

            /// The column's one-line definition (`wishbone columns`).
            pub const fn definition(self) -> &'static str {
                match self {
                    $(RollCol::$id => $definition,)*
                }
            }
        }

        /// The columns of `wishbone roll`, in output order.
        pub const ROLL_COLUMNS: [&str; [$($name),*].len()] = [$($name),*];
    };
}

roll_catalogue! {
    Roll: "roll_deg", "deg", "roll angle φ = atan2(C_z,R − C_z,L, C_y,L − C_y,R): + with the body's left side up; the requested value";
    Rack: "rack_mm", "mm", "the left wheel's rack (the right wheel is the mirror at −rack)";
    TravelLeft: "travel_left_mm", "mm", "the left wheel's travel, −s";
    TravelRight: "travel_right_mm", "mm", "the right wheel's travel, +s";
    CamberGroundLeft: "camber_ground_left_deg", "deg", "−asin(a_L·n), n the normal of the ground line through C_L and C_R: + top outboard";
    CamberGroundRight: "camber_ground_right_deg", "deg", "−asin(a_R·n), the right wheel's spin axis outboard (−y): + top outboard";
    ToeLeft: "toe_left_deg", "deg", "the left wheel's toe, + toe-in (as toe_deg)";
    ToeRight: "toe_right_deg", "deg", "the right wheel's toe, + toe-in";
    RollSteer: "roll_steer_deg", "deg", "(toe_R − toe_L)/2, the mean steer: + to the left";
    RollCenterY: "roll_center_y_mm", "mm", "RC_y, where the two sides' front-view lines meet: + left; empty where they are parallel";
    RollCenterHeight: "roll_center_height_mm", "mm", "(RC − C_L)·n, above the ground line; empty where the lines are parallel";
    Track: "track_mm", "mm", "|C_L − C_R|";
    RollCamberLeft: "roll_camber_left_deg_per_deg", "deg/deg", "d camber_ground_left / d φ";
    RollCamberRight: "roll_camber_right_deg_per_deg", "deg/deg", "d camber_ground_right / d φ";
    RollSteerRate: "roll_steer_deg_per_deg", "deg/deg", "d roll_steer / d φ";
}

/// The column `wishbone roll` adds, after [`ROLL_COLUMNS`], for an axle with an anti-roll bar
/// (docs/actuation.md): name, unit, one-line definition.
pub const ROLL_BAR_COLUMN: (&str, &str, &str) =
    ("arb_twist_deg", "deg", "ψ = β_left − β_right, the bar's twist, each lever's angle in its own mirrored sense: 0 in heave");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_index_the_catalogue() {
        for (i, c) in ALL.iter().enumerate() {
            assert_eq!(c.id as usize, i, "{}", c.name);
            assert_eq!(c.id.column().name, c.name);
            assert_eq!((c.id.name(), c.id.unit(), c.id.label(), c.id.definition()), (c.name, c.unit, c.label, c.definition));
            assert!(!c.definition.is_empty() && !c.definition.contains('\n'), "{}: one line", c.name);
            assert_eq!(by_name(c.name).map(|b| b.id), Some(c.id));
        }
    }

    #[test]
    fn roll_ids_index_their_names() {
        for (i, c) in RollCol::ALL.iter().enumerate() {
            assert_eq!((*c as usize, c.name()), (i, ROLL_COLUMNS[i]));
        }
    }

    #[test]
    fn names_are_unique() {
        let mut names: Vec<&str> = ALL.iter().map(|c| c.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), ALL.len());
    }
}
