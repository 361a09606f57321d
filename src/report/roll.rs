//! The report's "Roll" section (docs/roll.md): the axle's roll coefficients beside its roll charts.

use crate::kinematics::{Corner, RollError};
use crate::math::Real;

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
    /// The roll angle (deg) the migration rates are taken over: 3°, or less where the axle cannot
    /// roll that far ([`crate::sweep::roll_span_deg`]).
    pub span_deg: Real,
}

impl RollSummary {
    pub fn of(corner: &Corner) -> Result<RollSummary, RollError> {
        let span = crate::sweep::roll_span_deg(corner)?;
        let p0 = corner.roll_point(0.0, 0.0)?;
        let up = corner.roll_point(span, 0.0)?;
        let down = corner.roll_point(-span, 0.0)?;
        let lateral = match (up.roll_center_y_mm(), down.roll_center_y_mm()) {
            (Some(a), Some(b)) => Some((a - b) / (2.0 * span)),
            _ => None,
        };
        let vertical = match (up.roll_center_height_mm, p0.roll_center_height_mm) {
            (Some(a), Some(b)) => Some((a - b) / span),
            _ => None,
        };
        Ok(RollSummary {
            camber_outer: p0.roll_camber_right_deg_per_deg,
            camber_inner: p0.roll_camber_left_deg_per_deg,
            rc_lateral: lateral,
            rc_vertical: vertical,
            steer: p0.roll_steer_deg_per_deg,
            span_deg: span,
        })
    }

    /// (label, unit, value, how it is measured), in page order.
    pub fn rows(&self) -> [(&'static str, &'static str, Option<Real>, String); 5] {
        let span = crate::report::display(self.span_deg);
        let twice = crate::report::display(2.0 * self.span_deg);
        [
            ("Roll camber, outer wheel", "deg/deg", Some(self.camber_outer), "d camber to ground / d roll at 0° (right wheel)".into()),
            ("Roll camber, inner wheel", "deg/deg", Some(self.camber_inner), "d camber to ground / d roll at 0° (left wheel)".into()),
            ("Roll-centre migration, lateral", "mm/deg", self.rc_lateral, format!("(RC y at +{span}° − at −{span}°) / {twice}°, left +")),
            ("Roll-centre migration, vertical", "mm/deg", self.rc_vertical, format!("(RC height at {span}° − at 0°) / {span}°")),
            ("Roll steer", "deg/deg", Some(self.steer), "d roll steer / d roll at 0°, left +".into()),
        ]
    }
}
