//! The car file (docs/car.md): a front and a rear corner design (paths relative to the
//! car file), the mass, the lateral accelerations to evaluate and the car's targets. Every
//! rejection is a [`DesignError`] naming the car file, the key and its line, as a design's are.

use crate::columns::Axle;
use crate::design::{parse_yaml, read_source, Design, DesignError, Ordered, RawTarget, Validator as Checker, MAX_NAME_CHARS};
use crate::format::shortest;
use crate::kinematics::{ground, Corner};
use crate::math::{Point3, Real};
use serde::Deserialize;
use std::path::{Path, PathBuf};

use super::quantity::{self, Quantity};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCar {
    name: String,
    front: String,
    rear: String,
    mass: RawMass,
    lateral_g: Option<Vec<f64>>,
    targets: Option<Ordered<RawTarget>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMass {
    total_kg: f64,
    cg: [f64; 3],
    unsprung_front_kg: f64,
    unsprung_rear_kg: f64,
}

/// The car's mass: the whole car's and one corner's unsprung mass per axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mass {
    /// The car with its driver, kg.
    pub total_kg: Real,
    /// The whole car's centre of mass (y = 0), mm.
    pub cg: Point3,
    /// One front corner's unsprung mass, kg (its centre at the wheel centre).
    pub unsprung_front_kg: Real,
    /// One rear corner's unsprung mass, kg.
    pub unsprung_rear_kg: Real,
}

/// A car target: a static quantity's value on every row that has it (each axle, for an axle
/// quantity) must lie in `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarTarget {
    pub quantity: Quantity,
    pub min: Real,
    pub max: Real,
}

/// One axle of the car: its corner design, set up.
#[derive(Debug, Clone)]
pub struct CarAxle {
    pub design: Design,
    pub corner: Corner,
    /// The design file's path, as resolved from the car file.
    pub path: PathBuf,
}

/// A validated car file with both corners loaded.
#[derive(Debug, Clone)]
pub struct Car {
    pub name: String,
    /// The file it was read from, as given (for messages).
    pub file: String,
    pub front: CarAxle,
    pub rear: CarAxle,
    pub mass: Mass,
    /// The lateral accelerations to evaluate, g (+ turning left).
    pub lateral_g: Vec<Real>,
    pub targets: Vec<CarTarget>,
    /// Things worth a word that do not stop the car (the corners' `vehicle` values that disagree
    /// with the car's).
    pub warnings: Vec<String>,
    source: String,
}

/// The default lateral accelerations, g.
pub const DEFAULT_LATERAL_G: [Real; 3] = [0.5, 1.0, 1.5];

/// The largest |lateral acceleration| evaluated, g: beyond it a number is a slip (no tyre grips so).
pub const MAX_LATERAL_G: Real = 5.0;

/// The most lateral accelerations one run evaluates.
pub const MAX_LATERAL_VALUES: usize = 1000;

/// How far apart (mm) the two corners' design contact points may stand in z and still be on one
/// ground: a rake of 100 mm over a wheelbase is already extreme.
pub const MAX_GROUND_STEP_MM: Real = 100.0;

/// How far (mm) a corner's `vehicle` value may differ from the car's before a warning names it.
pub const VEHICLE_AGREEMENT_MM: Real = 1.0;

/// How far off the centre line (mm) the centre of mass may be: none (y must be 0, to round-off).
const CENTRE_LINE_MM: Real = 1e-9;

impl Car {
    /// Reads and validates a car file and both its corners.
    pub fn load(path: &Path) -> Result<Car, DesignError> {
        let (source, file) = read_source(path, "car file", "a few lines of YAML")?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Car::parse(&source, &file, &base)
    }

    /// Parses and validates car text; `file` names it in messages and the corners' paths are
    /// relative to `base`.
    pub fn parse(source: &str, file: &str, base: &Path) -> Result<Car, DesignError> {
        let raw: RawCar = parse_yaml(source, file, "car file")?;
        Checker { source, file }.car(raw, base)
    }

    /// A [`DesignError`] about `key` of this car file, at the key's line where it can be found.
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> DesignError {
        Checker { source: &self.source, file: &self.file }.error(key, message)
    }

    /// The car file's text, as read.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// A hex SHA-256 of the car file's bytes and both corners' (in that order).
    pub fn content_hash(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        for text in [self.source.as_str(), self.front.design.source(), self.rear.design.source()] {
            h.update((text.len() as u64).to_le_bytes());
            h.update(text.as_bytes());
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The axle's corner.
    pub fn axle(&self, axle: Axle) -> &CarAxle {
        match axle {
            Axle::Front => &self.front,
            Axle::Rear => &self.rear,
        }
    }
}

impl Checker<'_> {
    /// A finite number greater than 0 (no length bound: masses and rates).
    fn positive_finite(&self, key: &str, v: Real) -> Result<Real, DesignError> {
        let v = self.finite(key, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.error(key, format!("must be greater than 0 (got {})", shortest(v))))
        }
    }

    /// Loads the corner at `key` (`front` or `rear`): a design of that axle with a spring and a
    /// tyre rate.
    fn corner(&self, key: &str, given: &str, base: &Path, axle: Axle) -> Result<CarAxle, DesignError> {
        if given.trim().is_empty() {
            return Err(self.error(key, format!("needs the path of a {} corner design (relative to the car file)", axle.as_str())));
        }
        let path = base.join(given);
        let (design, corner) = crate::load(&path).map_err(|e| self.error(key, format!("the {} corner: {e}", axle.as_str())))?;
        if design.axle != axle {
            return Err(self.error(
                key,
                format!(
                    "{given} is a {} corner (`axle: {}`); `{key}` needs a design with `axle: {}`",
                    design.axle.as_str(),
                    design.axle.as_str(),
                    axle.as_str()
                ),
            ));
        }
        let Some(a) = &design.actuation else {
            return Err(self.error(
                key,
                format!("{given} has no `actuation` section: a car needs each corner's spring (`spring_rate_n_per_mm`) and tyre (`tyre_rate_n_per_mm`) rates"),
            ));
        };
        for (what, present) in
            [("spring_rate_n_per_mm", a.spring_rate_n_per_mm.is_some()), ("tyre_rate_n_per_mm", a.tyre_rate_n_per_mm.is_some())]
        {
            if !present {
                return Err(self.error(key, format!("{given} has no `actuation.{what}`: a car's roll stiffness and ride need it")));
            }
        }
        Ok(CarAxle { design, corner, path })
    }

    fn car(&self, raw: RawCar, base: &Path) -> Result<Car, DesignError> {
        let chars = raw.name.chars().count();
        if chars > MAX_NAME_CHARS {
            return Err(self.error("name", format!("{chars} characters: a car's name is at most {MAX_NAME_CHARS}")));
        }
        let m = &raw.mass;
        let total_kg = self.positive_finite("mass.total_kg", m.total_kg)?;
        let unsprung_front_kg = self.positive_finite("mass.unsprung_front_kg", m.unsprung_front_kg)?;
        let unsprung_rear_kg = self.positive_finite("mass.unsprung_rear_kg", m.unsprung_rear_kg)?;
        let cg = Point3::new(self.finite("mass.cg[0]", m.cg[0])?, self.finite("mass.cg[1]", m.cg[1])?, self.finite("mass.cg[2]", m.cg[2])?);
        if cg.y.abs() > CENTRE_LINE_MM {
            return Err(self.error(
                "mass.cg[1]",
                format!(
                    "y = {} mm: the centre of mass must be on the centre line (y = 0; the car is its left corners and their mirror)",
                    shortest(cg.y)
                ),
            ));
        }
        let unsprung = 2.0 * (unsprung_front_kg + unsprung_rear_kg);
        if unsprung >= total_kg {
            return Err(self.error(
                "mass.total_kg",
                format!(
                    "{} kg is no more than the four unsprung masses ({} kg): nothing would be sprung",
                    shortest(total_kg),
                    shortest(unsprung)
                ),
            ));
        }
        let lateral_g = match raw.lateral_g {
            None => DEFAULT_LATERAL_G.to_vec(),
            Some(v) => self.lateral(v, "lateral_g")?,
        };

        let front = self.corner("front", &raw.front, base, Axle::Front)?;
        let rear = self.corner("rear", &raw.rear, base, Axle::Rear)?;
        let (wf, wr) = (front.design.wheel.center, rear.design.wheel.center);
        if wr.x >= wf.x {
            return Err(self.error(
                "rear",
                format!(
                    "the rear wheel centre (x = {} mm) is not behind the front one (x = {} mm): the corners must be in one frame, x forward",
                    shortest(wr.x),
                    shortest(wf.x)
                ),
            ));
        }
        let contact = |a: &CarAxle| ground(a.corner.design_pose(), a.corner.radius).contact;
        let (cf, cr) = (contact(&front), contact(&rear));
        if (cf.z - cr.z).abs() > MAX_GROUND_STEP_MM {
            return Err(self.error(
                "rear",
                format!(
                    "the rear contact point stands at z = {} mm and the front one at z = {} mm: more than {} mm apart, the corners are not in one frame (one ground)",
                    shortest(cr.z),
                    shortest(cf.z),
                    shortest(MAX_GROUND_STEP_MM)
                ),
            ));
        }
        if !(wr.x < cg.x && cg.x < wf.x) {
            return Err(self.error(
                "mass.cg[0]",
                format!(
                    "x = {} mm is not between the axles (rear x = {} mm, front x = {} mm)",
                    shortest(cg.x),
                    shortest(wr.x),
                    shortest(wf.x)
                ),
            ));
        }
        let z_g = 0.5 * (cf.z + cr.z);
        if cg.z <= z_g {
            return Err(self.error("mass.cg[2]", format!("z = {} mm is not above the ground (z = {} mm)", shortest(cg.z), shortest(z_g))));
        }

        let mut targets = Vec::new();
        for (name, t) in raw.targets.map(|t| t.0).unwrap_or_default() {
            let key = format!("targets.{name}");
            let Some(q) = quantity::by_name(&name) else {
                let names: Vec<&str> = Quantity::ALL.iter().filter(|q| !q.scope().is_state()).map(|q| q.name()).collect();
                return Err(self.error(&key, format!("unknown car quantity `{name}`; a car target names one of: {}", names.join(", "))));
            };
            if t.single || t.over.is_some() {
                return Err(self.error(&key, format!("`{name}` needs a range [min, max]")));
            }
            let min = self.finite(&format!("{key}.range[0]"), t.range[0])?;
            let max = self.finite(&format!("{key}.range[1]"), t.range[1])?;
            if min > max {
                return Err(self.error(&key, format!("range [{}, {}] is empty: min must not exceed max", shortest(min), shortest(max))));
            }
            targets.push(CarTarget { quantity: q, min, max });
        }

        let mut warnings = Vec::new();
        let wheelbase = wf.x - wr.x;
        let cg_height = cg.z - z_g;
        for a in [&front, &rear] {
            if let Some(v) = a.design.vehicle {
                for (what, theirs, ours) in [("wheelbase", v.wheelbase, wheelbase), ("cg_height", v.cg_height, cg_height)] {
                    if (theirs - ours).abs() > VEHICLE_AGREEMENT_MM {
                        warnings.push(format!(
                            "{}: {}: `vehicle.{what}` is {} mm, the car's is {} mm (the car's is used)",
                            self.file,
                            a.path.display(),
                            shortest(theirs),
                            crate::format::decimals(ours, 3)
                        ));
                    }
                }
            }
        }

        Ok(Car {
            name: raw.name,
            file: self.file.to_string(),
            front,
            rear,
            mass: Mass { total_kg, cg, unsprung_front_kg, unsprung_rear_kg },
            lateral_g,
            targets,
            warnings,
            source: self.source.to_string(),
        })
    }

    /// Lateral accelerations: 1 … [`MAX_LATERAL_VALUES`] finite values, each within ±[`MAX_LATERAL_G`].
    fn lateral(&self, v: Vec<Real>, key: &str) -> Result<Vec<Real>, DesignError> {
        check_lateral(&v).map_err(|(i, m)| self.error(&i.map_or(key.to_string(), |i| format!("{key}[{i}]")), m))?;
        Ok(v)
    }
}

/// Checks lateral accelerations (the file's `lateral_g` or `--lateral`): the index of the bad one
/// (`None`: the list) and why.
pub fn check_lateral(v: &[Real]) -> Result<(), (Option<usize>, String)> {
    if v.is_empty() {
        return Err((None, "needs at least one lateral acceleration (g)".into()));
    }
    if v.len() > MAX_LATERAL_VALUES {
        return Err((None, format!("{} values: at most {MAX_LATERAL_VALUES}", v.len())));
    }
    for (i, a) in v.iter().enumerate() {
        if !a.is_finite() || a.abs() > MAX_LATERAL_G {
            return Err((Some(i), format!("{a} g is not a lateral acceleration within ±{MAX_LATERAL_G} g")));
        }
    }
    Ok(())
}
