//! The optional `packaging` section (docs/packaging.md): the wheel solid (rim barrel and tyre) and the
//! sizes of the parts (capsules and spheres). Validated here; the distances are computed in src/kinematics/packaging.

use super::raw::RawPackaging;
use super::{DesignError, Validator};
use crate::format::shortest;
use crate::math::Real;

/// The validated `packaging` section, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Packaging {
    /// The inside diameter of the rim's barrel.
    pub rim_inner_diameter: Real,
    /// The unloaded tyre's outer diameter.
    pub tyre_diameter: Real,
    /// The tyre's width, centred on W along the spin axis.
    pub tyre_width: Real,
    /// The diameter of the arms' legs, the tie rod, the rod and the damper (capsules).
    pub tubes: Real,
    /// The diameter of every joint (spheres).
    pub ball_joints: Real,
}

impl Packaging {
    /// The wheel solid's inner radius (the rim barrel's inside).
    pub fn rim_radius(&self) -> Real {
        self.rim_inner_diameter / 2.0
    }

    /// The wheel solid's outer radius (the tyre's).
    pub fn tyre_radius(&self) -> Real {
        self.tyre_diameter / 2.0
    }
}

/// The largest size any packaging number may have, mm: a 4 m tyre is a mining truck's, not a
/// double wishbone's.
pub const MAX_PACKAGING_MM: Real = 4000.0;

impl Validator<'_> {
    pub(super) fn packaging(&self, raw: &RawPackaging) -> Result<Packaging, DesignError> {
        let size = |key: &str, v: Real| -> Result<Real, DesignError> {
            let v = self.positive(key, v)?;
            if v > MAX_PACKAGING_MM {
                return Err(self.error(key, format!("{} mm is beyond {MAX_PACKAGING_MM} mm: not a suspension part's size", shortest(v))));
            }
            Ok(v)
        };
        let p = Packaging {
            rim_inner_diameter: size("packaging.rim_inner_diameter", raw.rim_inner_diameter)?,
            tyre_diameter: size("packaging.tyre.diameter", raw.tyre.diameter)?,
            tyre_width: size("packaging.tyre.width", raw.tyre.width)?,
            tubes: size("packaging.tubes", raw.tubes)?,
            ball_joints: size("packaging.ball_joints", raw.ball_joints)?,
        };
        if p.tyre_diameter <= p.rim_inner_diameter {
            return Err(self.error(
                "packaging.tyre.diameter",
                format!(
                    "{} mm is not larger than rim_inner_diameter ({} mm): the wheel solid runs from the rim's barrel out to the tyre",
                    shortest(p.tyre_diameter),
                    shortest(p.rim_inner_diameter)
                ),
            ));
        }
        Ok(p)
    }
}
