//! The report's "Spring and damper" table (docs/actuation.md): the motion ratio at full droop, design and
//! full bump and its progression, the damper's stroke over the travel sweep against its limits,
//! and the rates and ride frequency at design.

use super::{display, fixed, Analysis};
use crate::design::Design;
use crate::kinematics::Metrics;
use crate::math::Real;
use serde::Serialize;

/// The spring-and-damper figures of one design, from its travel sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDamper {
    /// Motion ratio at full droop, design and full bump.
    pub motion_ratio: [Real; 3],
    /// Damper length at full droop, design and full bump, mm.
    pub damper_length: [Real; 3],
    /// Shortest and longest damper over the travel sweep, mm.
    pub length_range: (Real, Real),
    /// The design's `damper_length` limits, mm.
    pub limits: Option<(Real, Real)>,
    /// At design.
    pub wheel_rate: Option<Real>,
    pub ride_rate: Option<Real>,
    pub ride_frequency: Option<Real>,
    /// (−droop, +bump), mm.
    pub travel_span: (Real, Real),
}

impl SpringDamper {
    /// From the design's travel sweep rows (−droop … +bump, rack 0) and its design pose; `None`
    /// without an actuation.
    pub fn from_sweep(design: &Design, at_design: &Metrics, travel: &[Metrics]) -> Option<SpringDamper> {
        let spec = design.actuation.as_ref()?;
        let (first, last) = (travel.first()?.actuation?, travel.last()?.actuation?);
        let here = at_design.actuation?;
        let lengths = travel.iter().filter_map(|m| m.actuation.map(|a| a.damper_length_mm));
        let length_range = lengths.fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), l| (lo.min(l), hi.max(l)));
        Some(SpringDamper {
            motion_ratio: [first.motion_ratio, here.motion_ratio, last.motion_ratio],
            damper_length: [first.damper_length_mm, here.damper_length_mm, last.damper_length_mm],
            length_range,
            limits: spec.damper_length,
            wheel_rate: here.wheel_rate_n_per_mm,
            ride_rate: here.ride_rate_n_per_mm,
            ride_frequency: here.ride_frequency_hz,
            travel_span: (-design.travel.droop, design.travel.bump),
        })
    }

    /// Change of the motion ratio from full droop to full bump, % of its design value (positive:
    /// rising rate).
    pub fn progression_pct(&self) -> Real {
        let [droop, design, bump] = self.motion_ratio;
        100.0 * (bump - droop) / design
    }

    /// Damper stroke the travel sweep uses, mm.
    pub fn stroke_used(&self) -> Real {
        self.length_range.1 - self.length_range.0
    }
}

/// One row of the table, as the page shows it.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub label: String,
    pub value: String,
    pub baseline: Option<String>,
    pub note: String,
}

/// The rows of the table for `main` (with the baseline's values beside, when it has them).
pub fn rows(main: &Analysis, base: Option<&Analysis>) -> Vec<Row> {
    let Some(s) = &main.spring else { return Vec::new() };
    let b = base.map(|b| b.spring.as_ref());
    let (droop, bump) = s.travel_span;
    let mut out = Vec::new();
    let mut push = |label: String, value: &dyn Fn(&SpringDamper) -> Option<String>, note: String| {
        out.push(Row {
            label,
            value: value(s).unwrap_or_else(|| "—".into()),
            baseline: b.map(|b| b.and_then(value).unwrap_or_else(|| "—".into())),
            note,
        });
    };
    let mr = |i: usize| move |s: &SpringDamper| Some(fixed(s.motion_ratio[i], ""));
    push(format!("Motion ratio at full droop ({} mm)", display(droop)), &mr(0), String::new());
    push("Motion ratio at design".into(), &mr(1), "damper compression per mm of wheel travel".into());
    push(format!("Motion ratio at full bump (+{} mm)", display(bump)), &mr(2), String::new());
    push(
        "Progression, droop → bump".into(),
        &|s| Some(format!("{:.1} %", s.progression_pct())),
        "change of the motion ratio, % of its design value (positive: rising rate)".into(),
    );
    push("Damper length at design".into(), &|s| Some(format!("{} mm", fixed(s.damper_length[1], "mm"))), "eye to eye".into());
    push(
        "Damper length over travel".into(),
        &|s| Some(format!("{} … {} mm", fixed(s.length_range.0, "mm"), fixed(s.length_range.1, "mm"))),
        String::new(),
    );
    let limits_note = match s.limits {
        Some((lo, hi)) => format!("of the limits {} … {} mm", display(lo), display(hi)),
        None => "no `damper_length` limits given".into(),
    };
    push(
        "Damper stroke used".into(),
        &|s| {
            Some(match s.limits {
                Some((lo, hi)) => format!("{} mm ({:.0} %)", fixed(s.stroke_used(), "mm"), 100.0 * s.stroke_used() / (hi - lo)),
                None => format!("{} mm", fixed(s.stroke_used(), "mm")),
            })
        },
        limits_note,
    );
    if s.limits.is_some() {
        push(
            "Stroke left at full bump / full droop".into(),
            &|s| s.limits.map(|(lo, hi)| format!("{} / {} mm", fixed(s.length_range.0 - lo, "mm"), fixed(hi - s.length_range.1, "mm"))),
            "negative: the damper runs out of stroke".into(),
        );
    }
    push(
        "Wheel rate at design".into(),
        &|s| s.wheel_rate.map(|v| format!("{} N/mm", fixed(v, "N/mm"))),
        "spring rate × motion ratio²".into(),
    );
    push(
        "Ride rate at design".into(),
        &|s| s.ride_rate.map(|v| format!("{} N/mm", fixed(v, "N/mm"))),
        "wheel rate in series with the tyre".into(),
    );
    push(
        "Ride frequency at design".into(),
        &|s| s.ride_frequency.map(|v| format!("{} Hz", fixed(v, "Hz"))),
        "√(ride rate / sprung mass) / 2π".into(),
    );
    out
}
