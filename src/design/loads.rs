//! The optional `loads` section (docs/loads.md): named load cases at the contact point, each with its
//! pose. Validated here; solved in `kinematics::statics`.

use super::raw::RawLoads;
use super::{Axle, DesignError, Validator};
use crate::math::{Real, Vector3};

/// One load case: a force (and moment) on the wheel at the contact point C of its pose.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// The case's name in the file (letters, digits, `_` and `-`).
    pub name: String,
    /// N, body axes, on the wheel at C.
    pub force: Vector3,
    /// N·m about C (zero when the file gives none).
    pub moment_nm: Vector3,
    /// The pose's wheel travel, mm.
    pub travel: Real,
    /// The pose's rack, mm (0 for a rear corner).
    pub rack: Real,
}

/// The most load cases a design may have: a design review sizes parts by a handful.
pub const MAX_CASES: usize = 64;

/// The longest case name, bytes.
pub const MAX_NAME: usize = 40;

/// The largest force component, N (a thousand tonnes): beyond it a number is a slip.
pub const MAX_FORCE_N: Real = 1e7;

/// The largest moment component, N·m.
pub const MAX_MOMENT_NM: Real = 1e6;

impl Validator<'_> {
    pub(super) fn loads(&self, raw: &RawLoads, axle: Axle, has_actuation: bool) -> Result<Vec<LoadCase>, DesignError> {
        if !has_actuation {
            return Err(self.error(
                "loads",
                "a corner without an `actuation` section cannot carry a load: nothing holds the wheel up (add the spring and damper, docs/actuation.md)",
            ));
        }
        if raw.0.is_empty() {
            return Err(self.error("loads", "no load cases: give at least one, e.g. `bump: { force: [0, 0, 3000] }`, or remove `loads`"));
        }
        if raw.0.len() > MAX_CASES {
            return Err(self.error("loads", format!("{} load cases: at most {MAX_CASES}", raw.0.len())));
        }
        let mut cases: Vec<LoadCase> = Vec::with_capacity(raw.0.len());
        for (name, c) in &raw.0 {
            let key = format!("loads.{name}");
            let ok_char = |ch: char| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-';
            if name.is_empty() || name.len() > MAX_NAME || !name.chars().all(ok_char) {
                // Named by position: a bad name may not be locatable as a key. A long one is
                // shown by its start and its length, never cut to a length that looks valid.
                let chars = name.chars().count();
                let shown =
                    if chars <= 2 * MAX_NAME { name.clone() } else { format!("{}…", name.chars().take(MAX_NAME).collect::<String>()) };
                return Err(self.error(
                    "loads",
                    format!(
                        "case name `{shown}` ({chars} characters): a case is named with 1 … {MAX_NAME} letters, digits, `_` or `-` (it names rows of the loads table and its view's file)"
                    ),
                ));
            }
            if let Some(other) = cases.iter().find(|c| c.name.eq_ignore_ascii_case(name)) {
                return Err(self.error(
                    &key,
                    format!("`{name}` and `{}` differ only in case: their views would be one file on some file systems", other.name),
                ));
            }
            let vector = |what: &str, v: [Real; 3], max: Real, unit: &str| -> Result<Vector3, DesignError> {
                for (i, x) in v.iter().enumerate() {
                    let k = format!("{key}.{what}[{i}]");
                    let x = self.finite(&k, *x)?;
                    if x.abs() > max {
                        return Err(self.error(
                            &k,
                            format!("{} {unit} is beyond ±{max:e} {unit}: not a load a corner carries", crate::format::shortest(x)),
                        ));
                    }
                }
                Ok(Vector3::new(v[0], v[1], v[2]))
            };
            let force = vector("force", c.force, MAX_FORCE_N, "N")?;
            let moment_nm = match c.moment {
                Some(m) => vector("moment", m, MAX_MOMENT_NM, "N·m")?,
                None => Vector3::zeros(),
            };
            if force.norm() == 0.0 && moment_nm.norm() == 0.0 {
                return Err(self.error(&format!("{key}.force"), "the case carries no load (force and moment are zero)"));
            }
            let travel = c.travel.map(|t| self.length(&format!("{key}.travel"), t)).transpose()?.unwrap_or(0.0);
            let rack = match (axle, c.rack) {
                (Axle::Rear, Some(_)) => {
                    return Err(self.error(&format!("{key}.rack"), "a rear corner has no rack: a load case's pose is its travel alone"))
                }
                (_, Some(r)) => self.length(&format!("{key}.rack"), r)?,
                (_, None) => 0.0,
            };
            cases.push(LoadCase { name: name.clone(), force, moment_nm, travel, rack });
        }
        Ok(cases)
    }
}
