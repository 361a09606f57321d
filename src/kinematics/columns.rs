//! The value of each catalogue column at a pose ([`Metrics::get`]); the catalogue itself (names,
//! units, labels, which designs a column applies to) is the leaf module [`crate::columns`].

use super::metrics::Metrics;
use crate::columns::{Col, Column};
use crate::math::{deg, Real};

impl Metrics {
    /// The value of column `c` at this pose: `None` where the column does not apply, or where the
    /// quantity is undefined at this pose (a derivative at a turning point of W_z, a roll centre
    /// whose lines are parallel): no output ever carries an infinity or a NaN.
    pub fn get(&self, c: Col) -> Option<Real> {
        let v = match c {
            Col::Travel => Some(self.travel_mm),
            Col::Rack => Some(self.rack_mm),
            Col::Lambda => Some(self.lambda_deg),
            Col::Tau => Some(self.tau_deg),
            Col::Rho => Some(self.rho_deg),
            Col::WheelCenterX => Some(self.wheel_center.x),
            Col::WheelCenterY => Some(self.wheel_center.y),
            Col::WheelCenterZ => Some(self.wheel_center.z),
            Col::Camber => Some(self.camber_deg),
            Col::Toe => Some(self.toe_deg),
            Col::Steer => Some(self.steer_deg),
            Col::Caster => Some(self.caster_deg),
            Col::Kpi => Some(self.kpi_deg),
            Col::ScrubRadius => Some(self.scrub_radius_mm),
            Col::Trail => Some(self.trail_mm),
            Col::ContactX => Some(self.contact.x),
            Col::ContactY => Some(self.contact.y),
            Col::ContactZ => Some(self.contact.z),
            Col::KingpinOffsetWc => Some(self.kingpin_offset_wc_mm),
            Col::CamberGain => Some(self.camber_gain_deg_per_mm),
            Col::BumpSteer => Some(self.bump_steer_deg_per_mm),
            Col::RollCenterZ => Some(self.roll_center_z_mm),
            Col::RollCenterGeometricZ => Some(self.roll_center_geometric_z_mm),
            Col::AntiDive => self.anti_dive_pct,
            Col::AntiSquat => self.anti_squat_pct,
            Col::Ackermann => self.ackermann_pct,
            Col::SteerRatio => self.steer_ratio_deg_per_mm,
            Col::FvIcY => self.front_view_ic.map(|ic| ic.0),
            Col::FvIcZ => self.front_view_ic.map(|ic| ic.1),
            Col::Fvsa => self.front_view_ic.map(|ic| (ic.0 - self.contact.y).abs()),
            Col::SvIcX => self.side_view_ic.map(|ic| ic.0),
            Col::SvIcZ => self.side_view_ic.map(|ic| ic.1),
            Col::Svsa => self.side_view_ic.map(|ic| (ic.0 - self.contact.x).abs()),
            Col::ToeMm => Some(self.toe_mm),
            Col::AntiLift => self.anti_lift_pct,
            Col::Rocker => self.actuation.and_then(|a| a.rocker_deg),
            Col::DamperLength => self.actuation.map(|a| a.damper_length_mm),
            Col::DamperCompression => self.actuation.map(|a| a.damper_compression_mm),
            Col::MotionRatio => self.actuation.map(|a| a.motion_ratio),
            Col::WheelRate => self.actuation.and_then(|a| a.wheel_rate_n_per_mm),
            Col::RideRate => self.actuation.and_then(|a| a.ride_rate_n_per_mm),
            Col::RideFrequency => self.actuation.and_then(|a| a.ride_frequency_hz),
            Col::ArbLever => self.actuation.and_then(|a| a.bar).map(|b| deg(b.lever)),
            Col::ArbLeverRate => self.actuation.and_then(|a| a.bar).map(|b| deg(b.lever_rate)),
            Col::TrailNormal => Some(self.trail_normal_mm),
            Col::HalfTrackChange => Some(self.half_track_change_mm),
            Col::WheelbaseChange => Some(self.wheelbase_change_mm),
            Col::SpinAxisX => Some(self.spin_axis.x),
            Col::SpinAxisY => Some(self.spin_axis.y),
            Col::SpinAxisZ => Some(self.spin_axis.z),
            Col::UpperBallX => Some(self.upper_ball.x),
            Col::UpperBallY => Some(self.upper_ball.y),
            Col::UpperBallZ => Some(self.upper_ball.z),
            Col::LowerBallX => Some(self.lower_ball.x),
            Col::LowerBallY => Some(self.lower_ball.y),
            Col::LowerBallZ => Some(self.lower_ball.z),
            Col::TieRodOuterX => Some(self.tie_rod_outer.x),
            Col::TieRodOuterY => Some(self.tie_rod_outer.y),
            Col::TieRodOuterZ => Some(self.tie_rod_outer.z),
            Col::TieRodInnerX => Some(self.tie_rod_inner.x),
            Col::TieRodInnerY => Some(self.tie_rod_inner.y),
            Col::TieRodInnerZ => Some(self.tie_rod_inner.z),
            Col::WheelClearance => self.clearance.map(|c| c.wheel_mm),
            Col::LinkClearance => self.clearance.map(|c| c.link_mm),
        };
        v.filter(|v| v.is_finite())
    }
}

impl Column {
    /// The value at a pose ([`Metrics::get`]).
    pub fn value(&self, m: &Metrics) -> Option<Real> {
        m.get(self.id)
    }
}

impl Col {
    /// The value at a pose ([`Metrics::get`]).
    pub fn value(self, m: &Metrics) -> Option<Real> {
        m.get(self)
    }
}
