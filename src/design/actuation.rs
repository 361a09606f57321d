//! The optional `actuation` section (docs/actuation.md): a pushrod or pullrod driving a rocker that drives
//! the damper, or a damper acting straight on the suspension. Validated here, posed in
//! `kinematics::actuation`.

use super::raw::{RawActuation, RawActuationKind, RawAntiRollBar, RawBarDrivenBy, RawDrivenBy};
use super::{DesignError, Validator, COINCIDENT_MM};
use crate::columns::Features;
use crate::format::shortest;
use crate::math::trig;
use crate::math::{Point3, Real, Vector3};

/// The suspension part that drives the rod (rocker) or the damper (direct).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DrivenBy {
    /// Turns with λ about the lower arm's pivot axis.
    LowerArm,
    /// Turns with τ about the upper arm's pivot axis.
    UpperArm,
    /// Moves with the knuckle.
    Knuckle,
}

impl DrivenBy {
    /// `lower_arm`, `upper_arm` or `knuckle`, as in the design file.
    pub fn as_str(self) -> &'static str {
        match self {
            DrivenBy::LowerArm => "lower_arm",
            DrivenBy::UpperArm => "upper_arm",
            DrivenBy::Knuckle => "knuckle",
        }
    }
}

/// A rocker (bell crank) turning about a chassis axis, driven by a rod from the suspension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rocker {
    /// The rod's joint on the driving part, at design.
    pub rod_outer: Point3,
    /// Two points on the rocker's chassis pivot axis; the rocker angle is right-handed about
    /// `axis[0] → axis[1]`.
    pub axis: [Point3; 2],
    /// The rod's joint on the rocker, at design.
    pub rocker_rod: Point3,
    /// The damper's joint on the rocker, at design.
    pub rocker_damper: Point3,
}

/// How the damper is driven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// Rod → rocker → damper.
    Rocker(Rocker),
    /// The damper's outer joint sits on the driving part.
    Direct {
        /// The damper's joint on the driving part, at design.
        damper_outer: Point3,
    },
}

/// Where an anti-roll bar's drop link hangs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BarDrivenBy {
    /// On the rocker (an actuation of `kind: rocker` only).
    Rocker,
    /// On the lower arm.
    LowerArm,
    /// On the upper arm.
    UpperArm,
    /// On the knuckle.
    Knuckle,
}

impl BarDrivenBy {
    /// `rocker`, `lower_arm`, `upper_arm` or `knuckle`, as in the design file.
    pub fn as_str(self) -> &'static str {
        match self {
            BarDrivenBy::Rocker => "rocker",
            BarDrivenBy::LowerArm => "lower_arm",
            BarDrivenBy::UpperArm => "upper_arm",
            BarDrivenBy::Knuckle => "knuckle",
        }
    }
}

/// A round torsion shaft, mm and GPa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaft {
    pub outer_diameter: Real,
    /// 0 for a solid bar.
    pub inner_diameter: Real,
    pub length: Real,
    pub shear_modulus_gpa: Real,
}

impl Shaft {
    /// G·J/L in N·m/rad, J = π(Do⁴ − Di⁴)/32: with G in GPa, J in mm⁴ and L in mm the powers of ten
    /// cancel (10⁹·10⁻¹²/10⁻³ = 1).
    pub fn rate_nm_per_rad(&self) -> Real {
        let j = std::f64::consts::PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 32.0;
        self.shear_modulus_gpa * j / self.length
    }
}

/// How stiff the bar is in torsion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BarRate {
    /// `rate_nm_per_deg`, as given.
    Given { nm_per_deg: Real },
    /// `shaft`: G·J/L.
    Shaft(Shaft),
}

/// The anti-roll bar of a corner (docs/actuation.md): a drop link from a point on the driving part
/// to a lever on the bar, which turns about its axis; the other side is the mirror image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiRollBar {
    pub driven_by: BarDrivenBy,
    /// The drop link's joint on the driving part, at design.
    pub link_outer: Point3,
    /// Two points on the bar's axis; the lever angle β is right-handed about `lever_axis[0] → [1]`.
    pub lever_axis: [Point3; 2],
    /// The drop link's joint on the lever, at design.
    pub lever_end: Point3,
    pub rate: BarRate,
}

impl AntiRollBar {
    /// The bar's torsional rate, one lever turned against the other, N·m/rad.
    pub fn rate_nm_per_rad(&self) -> Real {
        match self.rate {
            BarRate::Given { nm_per_deg } => nm_per_deg.to_degrees(),
            BarRate::Shaft(s) => s.rate_nm_per_rad(),
        }
    }

    /// The same in N·m/deg.
    pub fn rate_nm_per_deg(&self) -> Real {
        match self.rate {
            BarRate::Given { nm_per_deg } => nm_per_deg,
            BarRate::Shaft(s) => s.rate_nm_per_rad().to_radians(),
        }
    }

    /// The drop link's length, mm.
    pub fn link_length(&self) -> Real {
        (self.lever_end - self.link_outer).norm()
    }
}

/// The validated `actuation` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    pub driven_by: DrivenBy,
    pub drive: Drive,
    /// The damper's chassis eye.
    pub damper_chassis: Point3,
    /// Coil spring rate on the damper axis, N/mm.
    pub spring_rate_n_per_mm: Option<Real>,
    /// Eye-to-eye limits (min, max), mm.
    pub damper_length: Option<(Real, Real)>,
    /// Sprung mass on this corner, kg (needs a spring rate).
    pub sprung_mass_kg: Option<Real>,
    /// Vertical tyre rate, N/mm (needs a spring rate).
    pub tyre_rate_n_per_mm: Option<Real>,
    /// The anti-roll bar, when the section has one.
    pub anti_roll_bar: Option<AntiRollBar>,
}

impl Actuation {
    /// The joint on the driving part: the rod's (rocker) or the damper's (direct), at design.
    pub fn part_joint(&self) -> Point3 {
        match self.drive {
            Drive::Rocker(r) => r.rod_outer,
            Drive::Direct { damper_outer } => damper_outer,
        }
    }

    /// The damper's moving eye at design: on the rocker or on the part.
    pub fn damper_end(&self) -> Point3 {
        match self.drive {
            Drive::Rocker(r) => r.rocker_damper,
            Drive::Direct { damper_outer } => damper_outer,
        }
    }

    /// The rocker, when there is one.
    pub fn rocker(&self) -> Option<&Rocker> {
        match &self.drive {
            Drive::Rocker(r) => Some(r),
            Drive::Direct { .. } => None,
        }
    }

    /// Eye-to-eye damper length at design, mm.
    pub fn design_damper_length(&self) -> Real {
        (self.damper_end() - self.damper_chassis).norm()
    }

    /// The actuation points as (key in the design file, design position), in file order.
    pub fn named_points(&self) -> Vec<(&'static str, Point3)> {
        let mut v = Vec::new();
        match self.drive {
            Drive::Rocker(r) => {
                v.push(("rod_outer", r.rod_outer));
                v.push(("rocker_axis[0]", r.axis[0]));
                v.push(("rocker_axis[1]", r.axis[1]));
                v.push(("rocker_rod", r.rocker_rod));
                v.push(("rocker_damper", r.rocker_damper));
            }
            Drive::Direct { damper_outer } => v.push(("damper_outer", damper_outer)),
        }
        v.push(("damper_chassis", self.damper_chassis));
        v
    }
}

/// Below this the rod is taken as in line with the rocker's arc at design (the dimensionless
/// discriminant of the rocker equation, `B²/(A² + B²)` there).
const DEAD_CENTRE_MARGIN: Real = 1e-8;

/// The dimensionless margin (`trig::margin`) of `A cos θ + B sin θ + C = 0` at θ = 0 for a crank
/// joint `on_crank` turning about the axis through `origin` along unit `u`, tied by a link to `other`:
/// near 0 the link is in line with the crank's arm (a dead centre).
fn crank_margin(origin: Point3, u: Vector3, on_crank: Point3, other: Point3) -> Real {
    let v = on_crank - origin;
    let a = v - u * v.dot(&u);
    let q = (on_crank - a) - other;
    let (ca, cb) = (2.0 * q.dot(&a), 2.0 * q.dot(&u.cross(&a)));
    let cc = q.norm_squared() + a.norm_squared() - (on_crank - other).norm_squared();
    trig::margin(ca, cb, cc)
}

impl Validator<'_> {
    pub(super) fn actuation(&self, raw: &RawActuation) -> Result<Actuation, DesignError> {
        let kind = match raw.kind {
            RawActuationKind::Rocker => "rocker",
            RawActuationKind::Direct => "direct",
        };
        let need = |key: &str, v: Option<[Real; 3]>| -> Result<Point3, DesignError> {
            match v {
                Some(p) => self.point(&format!("actuation.{key}"), p),
                None => Err(self.error("actuation", format!("missing field `{key}` (`kind: {kind}` needs it)"))),
            }
        };
        let forbid = |key: &str, present: bool| -> Result<(), DesignError> {
            if present {
                let instead = if kind == "rocker" { "use `kind: direct`" } else { "use `kind: rocker`" };
                Err(self.error(&format!("actuation.{key}"), format!("`{key}` does not belong to `kind: {kind}` ({instead}, or remove it)")))
            } else {
                Ok(())
            }
        };
        let same = |a: Point3, b: Point3| (a - b).norm() < COINCIDENT_MM;
        let damper_chassis = self.point("actuation.damper_chassis", raw.damper_chassis)?;
        let drive = match raw.kind {
            RawActuationKind::Rocker => {
                forbid("damper_outer", raw.damper_outer.is_some())?;
                let rod_outer = need("rod_outer", raw.rod_outer)?;
                let Some(axis) = raw.rocker_axis else {
                    return Err(self.error("actuation", "missing field `rocker_axis` (`kind: rocker` needs it)"));
                };
                let axis = [self.point("actuation.rocker_axis[0]", axis[0])?, self.point("actuation.rocker_axis[1]", axis[1])?];
                let rocker_rod = need("rocker_rod", raw.rocker_rod)?;
                let rocker_damper = need("rocker_damper", raw.rocker_damper)?;
                if same(axis[0], axis[1]) {
                    return Err(self.error("actuation.rocker_axis", "its two points coincide: the rocker's pivot axis has zero length"));
                }
                let u = (axis[1] - axis[0]).normalize();
                let off_axis = |p: Point3| {
                    let v = p - axis[0];
                    v - u * v.dot(&u)
                };
                for (key, p) in [("rocker_rod", rocker_rod), ("rocker_damper", rocker_damper)] {
                    if off_axis(p).norm() < COINCIDENT_MM {
                        return Err(self.error(
                            &format!("actuation.{key}"),
                            "lies on the rocker's pivot axis (rocker_axis): the rocker has no lever arm there",
                        ));
                    }
                }
                if same(rod_outer, rocker_rod) {
                    return Err(self.error("actuation.rocker_rod", "coincides with rod_outer: the rod has zero length"));
                }
                if same(rocker_damper, damper_chassis) {
                    return Err(self.error("actuation.damper_chassis", "coincides with rocker_damper: the damper has zero length"));
                }
                // θ = 0 is a root by construction; where the rod is square to the rocker's arc the
                // two roots meet and the rocker can go either way.
                if crank_margin(axis[0], u, rocker_rod, rod_outer) < DEAD_CENTRE_MARGIN {
                    return Err(self.error(
                        "actuation.rocker_rod",
                        "the linkage cannot close at design: the rod is square to the rocker's arm (a dead centre), so the rocker angle has no unique branch",
                    ));
                }
                Drive::Rocker(Rocker { rod_outer, axis, rocker_rod, rocker_damper })
            }
            RawActuationKind::Direct => {
                for (key, present) in [
                    ("rod_outer", raw.rod_outer.is_some()),
                    ("rocker_axis", raw.rocker_axis.is_some()),
                    ("rocker_rod", raw.rocker_rod.is_some()),
                    ("rocker_damper", raw.rocker_damper.is_some()),
                ] {
                    forbid(key, present)?;
                }
                let damper_outer = need("damper_outer", raw.damper_outer)?;
                if same(damper_outer, damper_chassis) {
                    return Err(self.error("actuation.damper_chassis", "coincides with damper_outer: the damper has zero length"));
                }
                Drive::Direct { damper_outer }
            }
        };
        let driven_by = match raw.driven_by {
            RawDrivenBy::LowerArm => DrivenBy::LowerArm,
            RawDrivenBy::UpperArm => DrivenBy::UpperArm,
            RawDrivenBy::Knuckle => DrivenBy::Knuckle,
        };
        let optional_positive = |key: &str, v: Option<Real>| v.map(|v| self.positive(&format!("actuation.{key}"), v)).transpose();
        let spring = optional_positive("spring_rate_n_per_mm", raw.spring_rate_n_per_mm)?;
        let mass = optional_positive("sprung_mass_kg", raw.sprung_mass_kg)?;
        let tyre = optional_positive("tyre_rate_n_per_mm", raw.tyre_rate_n_per_mm)?;
        for (key, present) in [("sprung_mass_kg", mass.is_some()), ("tyre_rate_n_per_mm", tyre.is_some())] {
            if present && spring.is_none() {
                return Err(
                    self.error(&format!("actuation.{key}"), "needs `spring_rate_n_per_mm`: without a spring there is no wheel rate")
                );
            }
        }
        let damper_length = match raw.damper_length {
            None => None,
            Some([lo, hi]) => {
                let lo = self.positive("actuation.damper_length[0]", lo)?;
                let hi = self.positive("actuation.damper_length[1]", hi)?;
                if lo >= hi {
                    return Err(self.error("actuation.damper_length", format!("must be [min, max] with min < max (got [{lo}, {hi}])")));
                }
                Some((lo, hi))
            }
        };
        let anti_roll_bar = raw.anti_roll_bar.as_ref().map(|b| self.anti_roll_bar(b, matches!(drive, Drive::Rocker(_)))).transpose()?;
        Ok(Actuation {
            anti_roll_bar,
            driven_by,
            drive,
            damper_chassis,
            spring_rate_n_per_mm: spring,
            damper_length,
            sprung_mass_kg: mass,
            tyre_rate_n_per_mm: tyre,
        })
    }
}

impl Validator<'_> {
    /// `actuation.anti_roll_bar`; `has_rocker`: the actuation is `kind: rocker`.
    fn anti_roll_bar(&self, raw: &RawAntiRollBar, has_rocker: bool) -> Result<AntiRollBar, DesignError> {
        const KEY: &str = "actuation.anti_roll_bar";
        let key = |k: &str| format!("{KEY}.{k}");
        let driven_by = match raw.driven_by {
            RawBarDrivenBy::Rocker if !has_rocker => {
                return Err(self.error(
                    &key("driven_by"),
                    "`rocker`, but the actuation has no rocker (`kind: direct`): hang the drop link on lower_arm, upper_arm or knuckle",
                ))
            }
            RawBarDrivenBy::Rocker => BarDrivenBy::Rocker,
            RawBarDrivenBy::LowerArm => BarDrivenBy::LowerArm,
            RawBarDrivenBy::UpperArm => BarDrivenBy::UpperArm,
            RawBarDrivenBy::Knuckle => BarDrivenBy::Knuckle,
        };
        let link_outer = self.point(&key("link_outer"), raw.link_outer)?;
        let lever_axis = [self.point(&key("lever_axis[0]"), raw.lever_axis[0])?, self.point(&key("lever_axis[1]"), raw.lever_axis[1])?];
        let lever_end = self.point(&key("lever_end"), raw.lever_end)?;
        if (lever_axis[1] - lever_axis[0]).norm() < COINCIDENT_MM {
            return Err(self.error(&key("lever_axis"), "its two points coincide: the bar's axis has zero length"));
        }
        let u = (lever_axis[1] - lever_axis[0]).normalize();
        let v = lever_end - lever_axis[0];
        if (v - u * v.dot(&u)).norm() < COINCIDENT_MM {
            return Err(self.error(&key("lever_end"), "lies on the bar's axis (lever_axis): the lever has no arm"));
        }
        if (lever_end - link_outer).norm() < COINCIDENT_MM {
            return Err(self.error(&key("lever_end"), "coincides with link_outer: the drop link has zero length"));
        }
        // β = 0 is a root by construction; with the link in line with the lever's arm the two roots
        // meet and the lever can go either way.
        if crank_margin(lever_axis[0], u, lever_end, link_outer) < DEAD_CENTRE_MARGIN {
            return Err(self.error(
                &key("lever_end"),
                "the drop link cannot reach the lever at design: the link is in line with the lever's arm (a dead centre), so the lever angle has no unique branch",
            ));
        }
        let rate = match (raw.rate_nm_per_deg, &raw.shaft) {
            (Some(_), Some(_)) => {
                return Err(self.error(&key("shaft"), "give `rate_nm_per_deg` or `shaft`, not both"));
            }
            (None, None) => {
                return Err(self.error(
                    KEY,
                    "missing its rate: give `rate_nm_per_deg` or `shaft: { outer_diameter, inner_diameter, length, shear_modulus_gpa }`",
                ));
            }
            (Some(r), None) => {
                let r = self.finite(&key("rate_nm_per_deg"), r)?;
                if r <= 0.0 {
                    return Err(self.error(&key("rate_nm_per_deg"), format!("must be greater than 0 (got {})", shortest(r))));
                }
                BarRate::Given { nm_per_deg: r }
            }
            (None, Some(s)) => {
                let outer_diameter = self.positive(&key("shaft.outer_diameter"), s.outer_diameter)?;
                let inner_diameter = self.length(&key("shaft.inner_diameter"), s.inner_diameter)?;
                if inner_diameter < 0.0 {
                    return Err(self.error(
                        &key("shaft.inner_diameter"),
                        format!("must be 0 (a solid bar) or more (got {})", shortest(inner_diameter)),
                    ));
                }
                if inner_diameter >= outer_diameter {
                    return Err(self.error(
                        &key("shaft.inner_diameter"),
                        format!("must be less than outer_diameter ({} mm) (got {} mm)", shortest(outer_diameter), shortest(inner_diameter)),
                    ));
                }
                let length = self.positive(&key("shaft.length"), s.length)?;
                let shear_modulus_gpa = self.finite(&key("shaft.shear_modulus_gpa"), s.shear_modulus_gpa)?;
                if !(shear_modulus_gpa > 0.0 && shear_modulus_gpa <= 1000.0) {
                    return Err(self.error(
                        &key("shaft.shear_modulus_gpa"),
                        format!("must be above 0 and at most 1000 GPa (steel is about 79) (got {})", shortest(shear_modulus_gpa)),
                    ));
                }
                BarRate::Shaft(Shaft { outer_diameter, inner_diameter, length, shear_modulus_gpa })
            }
        };
        Ok(AntiRollBar { driven_by, link_outer, lever_axis, lever_end, rate })
    }
}

impl super::Design {
    /// What this design has beyond its axle (for which columns apply).
    pub fn features(&self) -> Features {
        Features { packaging: self.packaging.is_some(), ..Features::new(self.vehicle.as_ref(), self.actuation.as_ref()) }
    }
}

impl Features {
    /// The features of a design with its `vehicle` and `actuation` sections, if any.
    pub fn new(vehicle: Option<&super::Vehicle>, actuation: Option<&Actuation>) -> Features {
        Features {
            vehicle: vehicle.is_some(),
            drive: vehicle.is_some_and(|v| v.drive_front_fraction.is_some()),
            actuation: actuation.is_some(),
            rocker: actuation.is_some_and(|a| a.rocker().is_some()),
            spring: actuation.is_some_and(|a| a.spring_rate_n_per_mm.is_some()),
            mass: actuation.is_some_and(|a| a.spring_rate_n_per_mm.is_some() && a.sprung_mass_kg.is_some()),
            bar: actuation.is_some_and(|a| a.anti_roll_bar.is_some()),
            packaging: false,
        }
    }
}
