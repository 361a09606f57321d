//! The report's "Roll" section (SPEC §6): the axle's roll coefficients beside its roll charts.

use crate::kinematics::{Corner, RollError};
use crate::math::Real;

/// The roll angle (deg) the migration rates are taken over: the default roll sweep's end.
pub const SPAN_DEG: Real = 3.0;

/// The coefficients of the axle in roll at rack 0, for roll with the body's left side up (a
/// left-hand turn, so the right wheel is the outer one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollSummary {
    /// d camber to ground / dφ of the outer (right) wheel at φ = 0, deg/deg.
    pub camber_outer: Real,
    /// d camber to ground / dφ of the inner (left) wheel at φ = 0, deg/deg.
    pub camber_inner: Real,
    /// (RC_y(+3°) − RC_y(−3°)) / 6°, mm/deg; `None` where the roll centre is undefined.
    pub rc_lateral: Option<Real>,
    /// (height(3°) − height(0)) / 3°, mm/deg (the height is even in φ at rack 0).
    pub rc_vertical: Option<Real>,
    /// d roll steer / dφ at φ = 0, deg/deg.
    pub steer: Real,
}

impl RollSummary {
    pub fn of(corner: &Corner) -> Result<RollSummary, RollError> {
        let p0 = corner.roll_point(0.0, 0.0)?;
        let up = corner.roll_point(SPAN_DEG, 0.0)?;
        let down = corner.roll_point(-SPAN_DEG, 0.0)?;
        let lateral = match (up.roll_center_y_mm(), down.roll_center_y_mm()) {
            (Some(a), Some(b)) => Some((a - b) / (2.0 * SPAN_DEG)),
            _ => None,
        };
        let vertical = match (up.roll_center_height_mm, p0.roll_center_height_mm) {
            (Some(a), Some(b)) => Some((a - b) / SPAN_DEG),
            _ => None,
        };
        Ok(RollSummary {
            camber_outer: p0.roll_camber_right_deg_per_deg,
            camber_inner: p0.roll_camber_left_deg_per_deg,
            rc_lateral: lateral,
            rc_vertical: vertical,
            steer: p0.roll_steer_deg_per_deg,
        })
    }

    /// (label, unit, value, how it is measured), in page order.
    pub fn rows(&self) -> [(&'static str, &'static str, Option<Real>, &'static str); 5] {
        [
            ("Roll camber, outer wheel", "deg/deg", Some(self.camber_outer), "d camber to ground / d roll at 0° (right wheel)"),
            ("Roll camber, inner wheel", "deg/deg", Some(self.camber_inner), "d camber to ground / d roll at 0° (left wheel)"),
            ("Roll-centre migration, lateral", "mm/deg", self.rc_lateral, "(RC y at +3° − at −3°) / 6°, left +"),
            ("Roll-centre migration, vertical", "mm/deg", self.rc_vertical, "(RC height at 3° − at 0°) / 3°"),
            ("Roll steer", "deg/deg", Some(self.steer), "d roll steer / d roll at 0°, left +"),
        ]
    }
}
