//! The design file exactly as written (docs/design-file.md), before validation. serde_yaml lives here.

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDesign {
    pub name: String,
    pub axle: RawAxle,
    pub hardpoints: RawHardpoints,
    pub wheel: RawWheel,
    pub travel: Option<RawTravel>,
    pub rack: Option<RawRack>,
    pub vehicle: Option<RawVehicle>,
    pub targets: Option<RawTargets>,
    pub actuation: Option<RawActuation>,
    #[serde(default, deserialize_with = "present")]
    pub loads: Option<RawLoads>,
    pub packaging: Option<RawPackaging>,
}

/// `packaging:` (docs/packaging.md): the wheel solid's and the parts' sizes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPackaging {
    pub rim_inner_diameter: f64,
    pub tyre: RawTyre,
    pub tubes: f64,
    pub ball_joints: f64,
}

/// `packaging.tyre`: the unloaded tyre, centred on W.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTyre {
    pub diameter: f64,
    pub width: f64,
}

/// A section written with no value (`loads:` alone) read as an empty one, so that validation says
/// what it lacks rather than taking it as absent.
fn present<'de, D: de::Deserializer<'de>, T: Deserialize<'de> + Default>(d: D) -> Result<Option<T>, D::Error> {
    Ok(Some(Option::<T>::deserialize(d)?.unwrap_or_default()))
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RawAxle {
    Front,
    Rear,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHardpoints {
    pub upper_front: [f64; 3],
    pub upper_rear: [f64; 3],
    pub upper_ball: [f64; 3],
    pub lower_front: [f64; 3],
    pub lower_rear: [f64; 3],
    pub lower_ball: [f64; 3],
    pub tie_rod_inner: [f64; 3],
    pub tie_rod_outer: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWheel {
    pub center: [f64; 3],
    pub radius: f64,
    pub width: f64,
    pub camber_deg: f64,
    pub toe_deg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTravel {
    pub bump: f64,
    pub droop: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRack {
    pub travel: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    pub wheelbase: f64,
    pub cg_height: f64,
    /// Front only (anti-dive); a rear corner may leave it out.
    pub brake_front_fraction: Option<f64>,
    /// Optional: the front axle's share of the drive force (anti-lift).
    pub drive_front_fraction: Option<f64>,
}

/// `actuation:` (docs/actuation.md); which points a kind needs is checked in `actuation.rs`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawActuation {
    pub kind: RawActuationKind,
    pub driven_by: RawDrivenBy,
    pub rod_outer: Option<[f64; 3]>,
    pub rocker_axis: Option<[[f64; 3]; 2]>,
    pub rocker_rod: Option<[f64; 3]>,
    pub rocker_damper: Option<[f64; 3]>,
    pub damper_outer: Option<[f64; 3]>,
    pub damper_chassis: [f64; 3],
    pub spring_rate_n_per_mm: Option<f64>,
    pub damper_length: Option<[f64; 2]>,
    pub sprung_mass_kg: Option<f64>,
    pub tyre_rate_n_per_mm: Option<f64>,
    pub anti_roll_bar: Option<RawAntiRollBar>,
}

/// `actuation.anti_roll_bar:` (docs/actuation.md); checked in `actuation.rs`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAntiRollBar {
    pub driven_by: RawBarDrivenBy,
    pub link_outer: [f64; 3],
    pub lever_axis: [[f64; 3]; 2],
    pub lever_end: [f64; 3],
    pub rate_nm_per_deg: Option<f64>,
    pub shaft: Option<RawShaft>,
}

/// `anti_roll_bar.shaft:` a round bar's torsion (rate = G·J/L).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShaft {
    pub outer_diameter: f64,
    pub inner_diameter: f64,
    pub length: f64,
    pub shear_modulus_gpa: f64,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RawBarDrivenBy {
    Rocker,
    LowerArm,
    UpperArm,
    Knuckle,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RawActuationKind {
    Rocker,
    Direct,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RawDrivenBy {
    LowerArm,
    UpperArm,
    Knuckle,
}

/// A mapping read in file order, each key once (targets, load cases).
#[derive(Debug)]
pub struct Ordered<T>(pub Vec<(String, T)>);

impl<T> Default for Ordered<T> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Ordered<T> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Ordered<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping from names to values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Ordered<T>, A::Error> {
                let mut out: Vec<(String, T)> = Vec::new();
                // A set, not a scan of `out`: a file of a hundred thousand keys (aliases make
                // them cheap to write) is checked in linear time.
                let mut seen = rustc_hash::FxHashSet::default();
                while let Some(key) = map.next_key::<String>()? {
                    if !seen.insert(key.clone()) {
                        return Err(de::Error::custom(format_args!("`{key}` is given twice")));
                    }
                    let value = map.next_value::<T>()?;
                    out.push((key, value));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// `targets:` in file order (a mapping from a docs/columns.md column to its allowed range).
pub type RawTargets = Ordered<RawTarget>;

/// `loads:` in file order (docs/loads.md): a mapping from a case's name to the case.
pub type RawLoads = Ordered<RawLoadCase>;

/// One load case: a force at the contact point, optionally a moment and a pose.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoadCase {
    /// N, body axes.
    pub force: [f64; 3],
    /// N·m about the contact point.
    pub moment: Option<[f64; 3]>,
    /// mm.
    pub travel: Option<f64>,
    /// mm (front only).
    pub rack: Option<f64>,
}

/// One target: `[min, max]` at design, `{ over: travel|rack|design, range: [min, max] }`, or (a
/// load target, docs/loads.md) a single number: the largest value allowed.
#[derive(Debug, Clone)]
pub struct RawTarget {
    pub over: Option<String>,
    pub range: [f64; 2],
    /// Given as one number (`max_member_force_n: 6000`): `range` is then `[0, that number]`.
    pub single: bool,
}

impl<'de> Deserialize<'de> for RawTarget {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawTarget;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a range [min, max], a mapping { over: travel|rack|design, range: [min, max] }, or (a load target) one number")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RawTarget, A::Error> {
                let range = <[f64; 2]>::deserialize(de::value::SeqAccessDeserializer::new(seq))?;
                Ok(RawTarget { over: None, range, single: false })
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawTarget, E> {
                Ok(RawTarget { over: None, range: [0.0, v], single: true })
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawTarget, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawTarget, E> {
                self.visit_f64(v as f64)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawTarget, A::Error> {
                let mut over = None;
                let mut range = None;
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "over" => over = Some(map.next_value::<String>()?),
                        "range" => range = Some(map.next_value::<[f64; 2]>()?),
                        other => {
                            return Err(de::Error::unknown_field(other, &["over", "range"]));
                        }
                    }
                }
                let range = range.ok_or_else(|| de::Error::missing_field("range"))?;
                Ok(RawTarget { over, range, single: false })
            }
        }
        d.deserialize_any(V)
    }
}
