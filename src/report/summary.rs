//! `summary.json`: the report's numbers for scripts and CI, at full precision (serde_json writes
//! the shortest text that reads back as the same f64), keys in a fixed order (structs serialise
//! in declaration order; maps are written from ordered lists).

use super::{Analysis, Identity, VERSION};
use crate::columns::Col;
use crate::math::Real;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// A JSON object whose keys come in the order given.
struct Ordered<T>(Vec<(&'static str, T)>);

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// No −0 in the output (it reads back equal, but a diff would show it).
fn n(v: Real) -> Real {
    v + 0.0
}

#[derive(Serialize)]
struct Summary {
    wishbone_version: &'static str,
    design: DesignJson,
    targets: TargetsJson,
    /// Every docs/columns.md column that applies, by name.
    quantities: Ordered<QuantityJson>,
    gains_at_design: Ordered<Option<Real>>,
    sweeps: SweepsJson,
    /// The spring and damper over the travel sweep (docs/actuation.md), when the design has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    spring_damper: Option<SpringJson>,
    /// The load cases (docs/loads.md), when the design has them: every row of `wishbone loads`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    loads: Vec<CaseJson>,
    /// Full lock and the turning circle (front, with `vehicle`: the page's steering table).
    #[serde(skip_serializing_if = "Option::is_none")]
    steering: Option<SteeringJson>,
    baseline: Option<BaselineJson>,
}

#[derive(Serialize)]
struct SteeringJson {
    full_lock_rack_mm: Real,
    inner_deg: Real,
    outer_deg: Real,
    ackermann_pct: Option<Real>,
    turning_circle_kerb_to_kerb_mm: Option<Real>,
    turning_radius_centre_line_mm: Option<Real>,
    wheelbase_mm: Real,
    track_mm: Real,
}

fn steering_json(s: &super::steering::SteerSummary) -> SteeringJson {
    SteeringJson {
        full_lock_rack_mm: n(s.rack),
        inner_deg: n(s.inner_deg),
        outer_deg: n(s.outer_deg),
        ackermann_pct: s.ackermann_pct.map(n),
        turning_circle_kerb_to_kerb_mm: s.kerb_to_kerb_mm().map(n),
        turning_radius_centre_line_mm: s.centre_line_radius_mm().map(n),
        wheelbase_mm: n(s.wheelbase),
        track_mm: n(s.track),
    }
}

#[derive(Serialize)]
struct CaseJson {
    case: String,
    travel_mm: Real,
    rack_mm: Real,
    /// The items in the table's order, each with the table's columns (absent where it has none).
    items: Vec<ItemJson>,
}

#[derive(Serialize)]
struct ItemJson {
    item: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    position_mm: Option<[Real; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    axial_n: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    force_n: Option<[Real; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    shear_n: Option<Real>,
}

fn loads_json(loads: &[crate::kinematics::statics::CaseLoads]) -> Vec<CaseJson> {
    loads
        .iter()
        .map(|c| CaseJson {
            case: c.case.clone(),
            travel_mm: n(c.travel),
            rack_mm: n(c.pose.rack),
            items: c
                .items
                .iter()
                .map(|i| ItemJson {
                    item: i.name,
                    position_mm: i.position.map(|p| [n(p.x), n(p.y), n(p.z)]),
                    axial_n: i.axial.map(n),
                    force_n: i.force.map(|f| [n(f.x), n(f.y), n(f.z)]),
                    shear_n: i.shear.map(n),
                })
                .collect(),
        })
        .collect()
}

#[derive(Serialize)]
struct AtTravel {
    droop: Real,
    design: Real,
    bump: Real,
}

#[derive(Serialize)]
struct SpringJson {
    motion_ratio: AtTravel,
    /// Change from full droop to full bump, % of the design value.
    progression_pct: Real,
    damper_length_mm: AtTravel,
    damper_length_range_mm: Range,
    damper_stroke_used_mm: Real,
    damper_length_limits_mm: Option<[Real; 2]>,
    wheel_rate_n_per_mm: Option<Real>,
    ride_rate_n_per_mm: Option<Real>,
    ride_frequency_hz: Option<Real>,
}

fn spring_json(s: &super::actuation::SpringDamper) -> SpringJson {
    let at = |v: [Real; 3]| AtTravel { droop: n(v[0]), design: n(v[1]), bump: n(v[2]) };
    SpringJson {
        motion_ratio: at(s.motion_ratio),
        progression_pct: n(s.progression_pct()),
        damper_length_mm: at(s.damper_length),
        damper_length_range_mm: Range { min: n(s.length_range.0), max: n(s.length_range.1) },
        damper_stroke_used_mm: n(s.stroke_used()),
        damper_length_limits_mm: s.limits.map(|(lo, hi)| [n(lo), n(hi)]),
        wheel_rate_n_per_mm: s.wheel_rate.and_then(finite),
        ride_rate_n_per_mm: s.ride_rate.and_then(finite),
        ride_frequency_hz: s.ride_frequency.and_then(finite),
    }
}

#[derive(Serialize)]
struct DesignJson {
    name: String,
    file: String,
    sha256: String,
    axle: &'static str,
    hardpoints: Ordered<Xyz>,
}

#[derive(Serialize)]
struct Xyz {
    x: Real,
    y: Real,
    z: Real,
}

#[derive(Serialize)]
struct TargetsJson {
    met: usize,
    total: usize,
    all_met: bool,
    /// Failures first, then file order.
    results: Vec<TargetJson>,
}

#[derive(Serialize)]
struct TargetJson {
    quantity: &'static str,
    unit: &'static str,
    over: &'static str,
    range: [Real; 2],
    /// The smallest and largest value over the scope (equal at design).
    min: Option<Real>,
    max: Option<Real>,
    /// The value farthest outside the range, or the design value.
    value: Option<Real>,
    pass: bool,
    /// A failing travel target: the travel nearest design outside the range (for the damper's
    /// length, where it runs out of stroke).
    #[serde(skip_serializing_if = "Option::is_none")]
    first_out_at_travel: Option<Real>,
}

#[derive(Serialize)]
struct Range {
    min: Real,
    max: Real,
}

#[derive(Serialize)]
struct QuantityJson {
    unit: &'static str,
    label: &'static str,
    design: Option<Real>,
    travel: Option<Range>,
    rack: Option<Range>,
}

#[derive(Serialize)]
struct SweepsJson {
    travel: SweepJson,
    rack: Option<SweepJson>,
}

#[derive(Serialize)]
struct SweepJson {
    min: Real,
    max: Real,
    points: usize,
    /// The other parameter, held.
    held: &'static str,
}

#[derive(Serialize)]
struct BaselineJson {
    design: DesignJson,
    quantities: Ordered<QuantityJson>,
    /// Hardpoints whose position differs from the design's.
    hardpoints_moved: Vec<&'static str>,
}

fn design_json(id: &Identity, a: &Analysis) -> DesignJson {
    DesignJson {
        name: id.name.clone(),
        file: id.file.clone(),
        sha256: id.sha256.clone(),
        axle: id.axle.as_str(),
        hardpoints: Ordered(a.hardpoints.iter().map(|(k, p)| (*k, Xyz { x: n(p.x), y: n(p.y), z: n(p.z) })).collect()),
    }
}

fn finite(v: Real) -> Option<Real> {
    v.is_finite().then(|| n(v))
}

fn quantities(a: &Analysis) -> Ordered<QuantityJson> {
    let range = |r: Option<(Real, Real)>| r.map(|(lo, hi)| Range { min: n(lo), max: n(hi) });
    Ordered(
        a.quantities
            .iter()
            .map(|q| {
                (
                    q.column.name,
                    QuantityJson {
                        unit: q.column.unit,
                        label: q.column.label,
                        design: q.design.and_then(finite),
                        travel: range(q.travel),
                        rack: range(q.rack),
                    },
                )
            })
            .collect(),
    )
}

/// The names of the hardpoints that differ between the two designs.
pub fn moved(main: &Analysis, base: &Analysis) -> Vec<&'static str> {
    main.hardpoints
        .iter()
        .filter(|(k, p)| base.hardpoints.iter().find(|(bk, _)| bk == k).is_none_or(|(_, bp)| (p - bp).norm() > 1e-9))
        .map(|(k, _)| *k)
        .collect()
}

/// The summary as pretty JSON, ending in a newline.
pub fn to_json(main: &Analysis, baseline: Option<&Analysis>) -> String {
    let results = main
        .targets_failures_first()
        .into_iter()
        .map(|t| {
            let unit = t.target.measure.unit();
            let any = t.min.is_finite();
            TargetJson {
                quantity: t.target.quantity,
                unit,
                over: t.target.scope.as_str(),
                range: [n(t.target.min), n(t.target.max)],
                min: finite(t.min),
                max: finite(t.max),
                value: if any { finite(t.worst()) } else { None },
                pass: t.pass,
                first_out_at_travel: t.first_out_at_travel.map(n),
            }
        })
        .collect();
    let gains = [Col::CamberGain, Col::BumpSteer, Col::SteerRatio]
        .iter()
        .filter_map(|&g| main.quantity(g).map(|q| (g.name(), q.design.and_then(finite))))
        .collect();
    let summary = Summary {
        wishbone_version: VERSION,
        design: design_json(&main.identity, main),
        targets: TargetsJson {
            met: main.targets_met(),
            total: main.targets.len(),
            all_met: main.targets_met() == main.targets.len(),
            results,
        },
        quantities: quantities(main),
        gains_at_design: Ordered(gains),
        sweeps: SweepsJson {
            travel: SweepJson {
                min: n(main.travel_span.0),
                max: n(main.travel_span.1),
                points: crate::sweep::DEFAULT_POINTS,
                held: "rack 0 mm",
            },
            rack: main.rack_span.map(|(lo, hi)| SweepJson {
                min: n(lo),
                max: n(hi),
                points: crate::sweep::DEFAULT_POINTS,
                held: "travel 0 mm",
            }),
        },
        spring_damper: main.spring.as_ref().map(spring_json),
        loads: loads_json(&main.loads),
        steering: main.steering.as_ref().map(steering_json),
        baseline: baseline.map(|b| BaselineJson {
            design: design_json(&b.identity, b),
            quantities: quantities(b),
            hardpoints_moved: moved(main, b),
        }),
    };
    let mut s = serde_json::to_string_pretty(&summary).expect("the summary is plain data");
    s.push('\n');
    s
}
