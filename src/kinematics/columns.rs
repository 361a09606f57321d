//! The column catalogue: every quantity a sweep writes, by its SPEC §3 name, in output order.

use super::metrics::Metrics;
use crate::design::{Actuation, Axle};
use crate::math::Real;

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

/// What a design has beyond its axle, for which columns apply.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Features {
    pub vehicle: bool,
    pub actuation: bool,
    pub rocker: bool,
    pub spring: bool,
    pub mass: bool,
}

impl Features {
    /// The features of a design with or without `vehicle`, and its `actuation` section if any.
    pub fn new(vehicle: bool, actuation: Option<&Actuation>) -> Features {
        Features {
            vehicle,
            actuation: actuation.is_some(),
            rocker: actuation.is_some_and(|a| a.rocker().is_some()),
            spring: actuation.is_some_and(|a| a.spring_rate_n_per_mm.is_some()),
            mass: actuation.is_some_and(|a| a.spring_rate_n_per_mm.is_some() && a.sprung_mass_kg.is_some()),
        }
    }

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

/// One output column.
#[derive(Debug)]
pub struct Column {
    /// The name in CSV headers, JSON keys and `targets`.
    pub name: &'static str,
    /// Unit, for tables and axis labels.
    pub unit: &'static str,
    /// A short human label (charts, tables).
    pub label: &'static str,
    pub applies: Applies,
    pub kind: Kind,
    pub get: fn(&Metrics) -> Option<Real>,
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

    /// The value at a pose: `None` where the column does not apply, or where the quantity is
    /// undefined at this pose (a derivative at a turning point of W_z, a roll centre whose lines
    /// are parallel): no output ever carries an infinity or a NaN.
    pub fn value(&self, m: &Metrics) -> Option<Real> {
        (self.get)(m).filter(|v| v.is_finite())
    }
}

macro_rules! col {
    ($name:literal, $unit:literal, $label:literal, $applies:ident, $kind:ident, |$m:ident| $e:expr) => {
        Column { name: $name, unit: $unit, label: $label, applies: Applies::$applies, kind: Kind::$kind, get: |$m| $e }
    };
}

/// Every column, in output order: SPEC §3 first, then the extras.
pub static ALL: &[Column] = &[
    col!("travel_mm", "mm", "Wheel travel", All, Position, |m| Some(m.travel_mm)),
    col!("rack_mm", "mm", "Rack travel", All, Position, |m| Some(m.rack_mm)),
    col!("lambda_deg", "deg", "Lower arm angle λ", All, Angle, |m| { Some(m.lambda_deg) }),
    col!("tau_deg", "deg", "Upper arm angle τ", All, Angle, |m| Some(m.tau_deg)),
    col!("rho_deg", "deg", "Steering arm angle ρ", All, Angle, |m| { Some(m.rho_deg) }),
    col!("wheel_center_x_mm", "mm", "Wheel centre x", All, Position, |m| Some(m.wheel_center.x)),
    col!("wheel_center_y_mm", "mm", "Wheel centre y", All, Position, |m| Some(m.wheel_center.y)),
    col!("wheel_center_z_mm", "mm", "Wheel centre z", All, Position, |m| Some(m.wheel_center.z)),
    col!("camber_deg", "deg", "Camber", All, Angle, |m| Some(m.camber_deg)),
    col!("toe_deg", "deg", "Toe (in +)", All, Angle, |m| Some(m.toe_deg)),
    col!("steer_deg", "deg", "Steer angle (left +)", All, Angle, |m| Some(m.steer_deg)),
    col!("caster_deg", "deg", "Caster", All, Angle, |m| Some(m.caster_deg)),
    col!("kpi_deg", "deg", "Kingpin inclination", All, Angle, |m| { Some(m.kpi_deg) }),
    col!("scrub_radius_mm", "mm", "Scrub radius", All, Position, |m| Some(m.scrub_radius_mm)),
    col!("trail_mm", "mm", "Trail (ground)", All, Position, |m| Some(m.trail_mm)),
    col!("contact_x_mm", "mm", "Contact point x", All, Position, |m| Some(m.contact.x)),
    col!("contact_y_mm", "mm", "Contact point y", All, Position, |m| Some(m.contact.y)),
    col!("contact_z_mm", "mm", "Contact point z", All, Position, |m| Some(m.contact.z)),
    col!("kingpin_offset_wc_mm", "mm", "Kingpin offset at wheel centre", All, Position, |m| Some(m.kingpin_offset_wc_mm)),
    col!("camber_gain_deg_per_mm", "deg/mm", "Camber gain", All, Derivative, |m| Some(m.camber_gain_deg_per_mm)),
    col!("bump_steer_deg_per_mm", "deg/mm", "Bump steer", All, Derivative, |m| Some(m.bump_steer_deg_per_mm)),
    col!("roll_center_z_mm", "mm", "Roll centre height (kinematic)", All, Derivative, |m| Some(m.roll_center_z_mm)),
    col!("roll_center_geometric_z_mm", "mm", "Roll centre height (geometric)", All, Position, |m| Some(m.roll_center_geometric_z_mm)),
    col!("anti_dive_pct", "%", "Anti-dive", FrontWithVehicle, Derivative, |m| m.anti_dive_pct),
    col!("anti_squat_pct", "%", "Anti-squat", RearWithVehicle, Derivative, |m| m.anti_squat_pct),
    col!("ackermann_pct", "%", "Ackermann", FrontWithVehicle, Derivative, |m| m.ackermann_pct),
    col!("steer_ratio_deg_per_mm", "deg/mm", "Steering ratio (steer per rack)", Front, Derivative, |m| m.steer_ratio_deg_per_mm),
    col!("rocker_deg", "deg", "Rocker angle", WithRocker, Angle, |m| m.actuation.and_then(|a| a.rocker_deg)),
    col!("damper_length_mm", "mm", "Damper length (eye to eye)", WithActuation, Position, |m| m.actuation.map(|a| a.damper_length_mm)),
    col!("damper_compression_mm", "mm", "Damper compression", WithActuation, Position, |m| m.actuation.map(|a| a.damper_compression_mm)),
    col!("motion_ratio", "", "Motion ratio (damper / wheel)", WithActuation, Derivative, |m| m.actuation.map(|a| a.motion_ratio)),
    col!("wheel_rate_n_per_mm", "N/mm", "Wheel rate", WithSpring, Derivative, |m| m.actuation.and_then(|a| a.wheel_rate_n_per_mm)),
    col!("ride_rate_n_per_mm", "N/mm", "Ride rate", WithSpring, Derivative, |m| m.actuation.and_then(|a| a.ride_rate_n_per_mm)),
    col!("ride_frequency_hz", "Hz", "Ride frequency", WithMass, Derivative, |m| m.actuation.and_then(|a| a.ride_frequency_hz)),
    col!("trail_normal_mm", "mm", "Trail normal to kingpin", All, Position, |m| Some(m.trail_normal_mm)),
    col!("half_track_change_mm", "mm", "Half-track change", All, Position, |m| Some(m.half_track_change_mm)),
    col!("wheelbase_change_mm", "mm", "Wheelbase change", All, Position, |m| Some(m.wheelbase_change_mm)),
    col!("spin_axis_x", "", "Spin axis x", All, Direction, |m| Some(m.spin_axis.x)),
    col!("spin_axis_y", "", "Spin axis y", All, Direction, |m| Some(m.spin_axis.y)),
    col!("spin_axis_z", "", "Spin axis z", All, Direction, |m| Some(m.spin_axis.z)),
    col!("upper_ball_x_mm", "mm", "Upper ball joint x", All, Position, |m| Some(m.upper_ball.x)),
    col!("upper_ball_y_mm", "mm", "Upper ball joint y", All, Position, |m| Some(m.upper_ball.y)),
    col!("upper_ball_z_mm", "mm", "Upper ball joint z", All, Position, |m| Some(m.upper_ball.z)),
    col!("lower_ball_x_mm", "mm", "Lower ball joint x", All, Position, |m| Some(m.lower_ball.x)),
    col!("lower_ball_y_mm", "mm", "Lower ball joint y", All, Position, |m| Some(m.lower_ball.y)),
    col!("lower_ball_z_mm", "mm", "Lower ball joint z", All, Position, |m| Some(m.lower_ball.z)),
    col!("tie_rod_outer_x_mm", "mm", "Tie-rod outer joint x", All, Position, |m| Some(m.tie_rod_outer.x)),
    col!("tie_rod_outer_y_mm", "mm", "Tie-rod outer joint y", All, Position, |m| Some(m.tie_rod_outer.y)),
    col!("tie_rod_outer_z_mm", "mm", "Tie-rod outer joint z", All, Position, |m| Some(m.tie_rod_outer.z)),
    col!("tie_rod_inner_x_mm", "mm", "Tie-rod inner joint x", All, Position, |m| Some(m.tie_rod_inner.x)),
    col!("tie_rod_inner_y_mm", "mm", "Tie-rod inner joint y", All, Position, |m| Some(m.tie_rod_inner.y)),
    col!("tie_rod_inner_z_mm", "mm", "Tie-rod inner joint z", All, Position, |m| Some(m.tie_rod_inner.z)),
];

/// The column called `name`.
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
