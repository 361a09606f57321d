//! The report's steering table: the wheels at full lock, Ackermann there and the turning circle
//! (front, with `vehicle`), beside the steering charts.

use crate::design::{Axle, Design};
use crate::kinematics::{Corner, PoseError};
use crate::math::Real;

/// The steering at full lock (travel 0), for a left turn (the left wheel inner); a right turn is
/// its mirror image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerSummary {
    /// The rack at full lock that turns the car left, mm: the end of the rack's range the
    /// mirror reaches too (the right wheel is the left one's mirror at −rack).
    pub rack: Real,
    /// The inner (left) wheel's steer angle, deg, + into the turn.
    pub inner_deg: Real,
    /// The outer (right) wheel's steer angle, deg, + into the turn: −δ_L(−rack).
    pub outer_deg: Real,
    /// `ackermann_pct` at full lock.
    pub ackermann_pct: Option<Real>,
    pub wheelbase: Real,
    /// 2·C_y at design, as the Ackermann column takes it.
    pub track: Real,
}

impl SteerSummary {
    /// The summary of a front corner with a rack and `vehicle`; `None` otherwise, or where the
    /// rack does not move both ways from 0.
    pub fn of(design: &Design, corner: &Corner) -> Result<Option<SteerSummary>, PoseError> {
        let (Axle::Front, Some(rack), Some(vehicle)) = (design.axle, design.rack, design.vehicle.as_ref()) else { return Ok(None) };
        let lock = (-rack.min).min(rack.max);
        if lock <= 0.0 {
            return Ok(None);
        }
        let (plus, minus) = (corner.metrics_at(0.0, lock)?, corner.metrics_at(0.0, -lock)?);
        // The rack turns the car left where δ_L(r) + δ_R(r) = δ_L(r) − δ_L(−r) > 0.
        let (left_turn, other) = if plus.steer_deg >= minus.steer_deg { (&plus, &minus) } else { (&minus, &plus) };
        let track = 2.0 * corner.metrics_at(0.0, 0.0)?.contact.y;
        Ok(Some(SteerSummary {
            rack: left_turn.rack_mm,
            inner_deg: left_turn.steer_deg,
            outer_deg: -other.steer_deg,
            ackermann_pct: left_turn.ackermann_pct,
            wheelbase: vehicle.wheelbase,
            track,
        }))
    }

    /// The kerb-to-kerb turning circle, mm: the diameter of the outer front contact point's
    /// circle, 2 · wheelbase / sin δ_outer, about a centre on the rear axle's line where the outer
    /// wheel's axis meets it (no slip, no rear steer; the tyre's width not counted).
    pub fn kerb_to_kerb_mm(&self) -> Option<Real> {
        let o = self.outer_deg.to_radians();
        (o.sin() > 0.0).then(|| 2.0 * self.wheelbase / o.sin())
    }

    /// The turning radius of the car's centre line at the rear axle, mm: wheelbase / tan δ_outer −
    /// track / 2, about the same centre.
    pub fn centre_line_radius_mm(&self) -> Option<Real> {
        let o = self.outer_deg.to_radians();
        (o.sin() > 0.0).then(|| self.wheelbase / o.tan() - self.track / 2.0)
    }

    /// (label, unit, value, how it is measured), in page order.
    pub fn rows(&self) -> [(&'static str, &'static str, Option<Real>, String); 6] {
        let mm = |v: Real| crate::format::fixed(v, "mm");
        [
            ("Full lock", "mm", Some(self.rack), "rack travel at the end of its range that turns left, travel 0 (a right turn is the mirror)".into()),
            ("Inner wheel at full lock", "deg", Some(self.inner_deg), "the left wheel's steer angle, + into the turn".into()),
            ("Outer wheel at full lock", "deg", Some(self.outer_deg), "the right wheel's: the left one's mirror at −rack".into()),
            ("Ackermann at full lock", "%", self.ackermann_pct, "ackermann_pct: 0 % parallel steer, 100 % both wheels' axes meet on the rear axle's line".into()),
            (
                "Turning circle, kerb to kerb",
                "mm",
                self.kerb_to_kerb_mm(),
                format!(
                    "2 · wheelbase / sin δ_outer, wheelbase {} mm: the outer front contact point's circle, its centre where the outer wheel's axis meets the rear axle's line (no slip; the tyre's width not counted)",
                    mm(self.wheelbase)
                ),
            ),
            (
                "Turning radius, centre line",
                "mm",
                self.centre_line_radius_mm(),
                format!("wheelbase / tan δ_outer − track / 2, track 2·C_y = {} mm: the rear axle's middle, about the same centre", mm(self.track)),
            ),
        ]
    }
}
