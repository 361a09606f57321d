//! The column catalogue: every quantity a sweep writes, by its SPEC §3 name, in output order, with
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
    RearWithVehicle,
    /// With an `actuation` section (SPEC §5).
    WithActuation,
    /// With an actuation of `kind: rocker`.
    WithRocker,
    /// With a spring rate.
    WithSpring,
    /// With a spring rate and a sprung mass.
    WithMass,
}

/// What a design has beyond its axle, for which columns apply (`Features::new` is beside the
/// design's `Actuation`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Features {
    pub vehicle: bool,
    pub actuation: bool,
    pub rocker: bool,
    pub spring: bool,
    pub mass: bool,
}

impl Features {
    /// What the design lacks for an actuation column, for messages (empty otherwise).
    pub fn missing_for(&self, c: &Column) -> &'static str {
        match c.applies {
            Applies::WithActuation if !self.actuation => ", no `actuation`",
            Applies::WithRocker if !self.rocker => ", no rocker (`actuation.kind: rocker`)",
            Applies::WithSpring if !self.spring => ", no `actuation.spring_rate_n_per_mm`",
            Applies::WithMass if !self.mass => ", no `actuation.spring_rate_n_per_mm` and `sprung_mass_kg`",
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
            Applies::RearWithVehicle => axle == Axle::Rear && has.vehicle,
            Applies::WithActuation => has.actuation,
            Applies::WithRocker => has.rocker,
            Applies::WithSpring => has.spring,
            Applies::WithMass => has.mass,
        }
    }
}

/// The id enum and [`ALL`] from one list, so they cannot disagree: `ALL[id as usize].id == id`.
macro_rules! catalogue {
    ($($id:ident: $name:literal, $unit:literal, $label:literal, $applies:ident, $kind:ident;)*) => {
        /// A column of the catalogue, by a name the compiler checks.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Col {
            $(#[doc = concat!("`", $name, "`: ", $label, ".")] $id,)*
        }

        impl Col {
            /// The column's SPEC §3 name (usable in constants).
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
        }

        /// Every column, in output order: SPEC §3 first, then the extras.
        pub static ALL: &[Column] = &[
            $(Column { id: Col::$id, name: $name, unit: $unit, label: $label, applies: Applies::$applies, kind: Kind::$kind },)*
        ];
    };
}

catalogue! {
    Travel: "travel_mm", "mm", "Wheel travel", All, Position;
    Rack: "rack_mm", "mm", "Rack travel", All, Position;
    Lambda: "lambda_deg", "deg", "Lower arm angle λ", All, Angle;
    Tau: "tau_deg", "deg", "Upper arm angle τ", All, Angle;
    Rho: "rho_deg", "deg", "Steering arm angle ρ", All, Angle;
    WheelCenterX: "wheel_center_x_mm", "mm", "Wheel centre x", All, Position;
    WheelCenterY: "wheel_center_y_mm", "mm", "Wheel centre y", All, Position;
    WheelCenterZ: "wheel_center_z_mm", "mm", "Wheel centre z", All, Position;
    Camber: "camber_deg", "deg", "Camber", All, Angle;
    Toe: "toe_deg", "deg", "Toe (in +)", All, Angle;
    Steer: "steer_deg", "deg", "Steer angle (left +)", All, Angle;
    Caster: "caster_deg", "deg", "Caster", All, Angle;
    Kpi: "kpi_deg", "deg", "Kingpin inclination", All, Angle;
    ScrubRadius: "scrub_radius_mm", "mm", "Scrub radius", All, Position;
    Trail: "trail_mm", "mm", "Trail (ground)", All, Position;
    ContactX: "contact_x_mm", "mm", "Contact point x", All, Position;
    ContactY: "contact_y_mm", "mm", "Contact point y", All, Position;
    ContactZ: "contact_z_mm", "mm", "Contact point z", All, Position;
    KingpinOffsetWc: "kingpin_offset_wc_mm", "mm", "Kingpin offset at wheel centre", All, Position;
    CamberGain: "camber_gain_deg_per_mm", "deg/mm", "Camber gain", All, Derivative;
    BumpSteer: "bump_steer_deg_per_mm", "deg/mm", "Bump steer", All, Derivative;
    RollCenterZ: "roll_center_z_mm", "mm", "Roll centre height (kinematic)", All, Derivative;
    RollCenterGeometricZ: "roll_center_geometric_z_mm", "mm", "Roll centre height (geometric)", All, Position;
    AntiDive: "anti_dive_pct", "%", "Anti-dive", FrontWithVehicle, Derivative;
    AntiSquat: "anti_squat_pct", "%", "Anti-squat", RearWithVehicle, Derivative;
    Ackermann: "ackermann_pct", "%", "Ackermann", FrontWithVehicle, Derivative;
    SteerRatio: "steer_ratio_deg_per_mm", "deg/mm", "Steering ratio (steer per rack)", Front, Derivative;
    Rocker: "rocker_deg", "deg", "Rocker angle", WithRocker, Angle;
    DamperLength: "damper_length_mm", "mm", "Damper length (eye to eye)", WithActuation, Position;
    DamperCompression: "damper_compression_mm", "mm", "Damper compression", WithActuation, Position;
    MotionRatio: "motion_ratio", "", "Motion ratio (damper / wheel)", WithActuation, Derivative;
    WheelRate: "wheel_rate_n_per_mm", "N/mm", "Wheel rate", WithSpring, Derivative;
    RideRate: "ride_rate_n_per_mm", "N/mm", "Ride rate", WithSpring, Derivative;
    RideFrequency: "ride_frequency_hz", "Hz", "Ride frequency", WithMass, Derivative;
    TrailNormal: "trail_normal_mm", "mm", "Trail normal to kingpin", All, Position;
    HalfTrackChange: "half_track_change_mm", "mm", "Half-track change", All, Position;
    WheelbaseChange: "wheelbase_change_mm", "mm", "Wheelbase change", All, Position;
    SpinAxisX: "spin_axis_x", "", "Spin axis x", All, Direction;
    SpinAxisY: "spin_axis_y", "", "Spin axis y", All, Direction;
    SpinAxisZ: "spin_axis_z", "", "Spin axis z", All, Direction;
    UpperBallX: "upper_ball_x_mm", "mm", "Upper ball joint x", All, Position;
    UpperBallY: "upper_ball_y_mm", "mm", "Upper ball joint y", All, Position;
    UpperBallZ: "upper_ball_z_mm", "mm", "Upper ball joint z", All, Position;
    LowerBallX: "lower_ball_x_mm", "mm", "Lower ball joint x", All, Position;
    LowerBallY: "lower_ball_y_mm", "mm", "Lower ball joint y", All, Position;
    LowerBallZ: "lower_ball_z_mm", "mm", "Lower ball joint z", All, Position;
    TieRodOuterX: "tie_rod_outer_x_mm", "mm", "Tie-rod outer joint x", All, Position;
    TieRodOuterY: "tie_rod_outer_y_mm", "mm", "Tie-rod outer joint y", All, Position;
    TieRodOuterZ: "tie_rod_outer_z_mm", "mm", "Tie-rod outer joint z", All, Position;
    TieRodInnerX: "tie_rod_inner_x_mm", "mm", "Tie-rod inner joint x", All, Position;
    TieRodInnerY: "tie_rod_inner_y_mm", "mm", "Tie-rod inner joint y", All, Position;
    TieRodInnerZ: "tie_rod_inner_z_mm", "mm", "Tie-rod inner joint z", All, Position;
}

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
    ($($id:ident: $name:literal;)*) => {
        /// A column of `wishbone roll` (SPEC §6), by a name the compiler checks; its value at a
        /// roll point is `RollPoint::get` (beside the roll sweep).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum RollCol {
            $(#[doc = concat!("`", $name, "`.")] $id,)*
        }

        impl RollCol {
            /// Every roll column, in output order.
            pub const ALL: [RollCol; [$($name),*].len()] = [$(RollCol::$id),*];

            /// The column's SPEC §6 name.
            pub const fn name(self) -> &'static str {
                match self {
                    $(RollCol::$id => $name,)*
                }
            }
        }

        /// The columns of `wishbone roll`, in output order.
        pub const ROLL_COLUMNS: [&str; [$($name),*].len()] = [$($name),*];
    };
}

roll_catalogue! {
    Roll: "roll_deg";
    Rack: "rack_mm";
    TravelLeft: "travel_left_mm";
    TravelRight: "travel_right_mm";
    CamberGroundLeft: "camber_ground_left_deg";
    CamberGroundRight: "camber_ground_right_deg";
    ToeLeft: "toe_left_deg";
    ToeRight: "toe_right_deg";
    RollSteer: "roll_steer_deg";
    RollCenterY: "roll_center_y_mm";
    RollCenterHeight: "roll_center_height_mm";
    Track: "track_mm";
    RollCamberLeft: "roll_camber_left_deg_per_deg";
    RollCamberRight: "roll_camber_right_deg_per_deg";
    RollSteerRate: "roll_steer_deg_per_deg";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_index_the_catalogue() {
        for (i, c) in ALL.iter().enumerate() {
            assert_eq!(c.id as usize, i, "{}", c.name);
            assert_eq!(c.id.column().name, c.name);
            assert_eq!((c.id.name(), c.id.unit(), c.id.label()), (c.name, c.unit, c.label));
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
