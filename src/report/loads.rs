//! The report's Loads section (docs/loads.md): per case a table of member forces and of the forces at
//! every point, with its coloured view; and the worst tension and compression of each member over
//! every case (the page, the sheet and `summary.md` carry that table).

use super::fixed;
use crate::kinematics::statics::{CaseLoads, ItemKind, LEGS};
use crate::math::Real;
use serde::Serialize;

/// A member's worst over every case.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    /// The item's name (`tie_rod`, `rod`, `damper`, or an arm pivot for its leg).
    pub name: &'static str,
    /// The largest tension, N (> 0), and its case.
    pub tension: Option<(Real, String)>,
    /// The largest compression, N (< 0), and its case.
    pub compression: Option<(Real, String)>,
}

/// How a member reads in a table: the legs by their leg, the rest by name.
pub fn member_label(name: &str) -> &'static str {
    match name {
        "upper_front" => "upper arm, front leg",
        "upper_rear" => "upper arm, rear leg",
        "lower_front" => "lower arm, front leg",
        "lower_rear" => "lower arm, rear leg",
        "tie_rod" => "tie rod",
        "rod" => "push/pull rod",
        "damper" => "damper (spring)",
        _ => "",
    }
}

/// The members in table order (the legs, then the two-force members), each its worst tension and
/// compression over `loads`.
pub fn worst_members(loads: &[CaseLoads]) -> Vec<Worst> {
    let mut out: Vec<Worst> = Vec::new();
    for case in loads {
        for (name, f) in case.members() {
            let w = match out.iter().position(|w| w.name == name) {
                Some(i) => &mut out[i],
                None => {
                    out.push(Worst { name, tension: None, compression: None });
                    out.last_mut().expect("just pushed")
                }
            };
            if f > 0.0 && w.tension.as_ref().is_none_or(|(t, _)| f > *t) {
                w.tension = Some((f, case.case.clone()));
            }
            if f < 0.0 && w.compression.as_ref().is_none_or(|(c, _)| f < *c) {
                w.compression = Some((f, case.case.clone()));
            }
        }
    }
    // The legs first, in pivot order, as the cases list them.
    out.sort_by_key(|w| LEGS.iter().position(|l| *l == w.name).unwrap_or(LEGS.len()));
    out
}

/// Each chassis point's largest force over `loads`, N (a magnitude), and its case.
pub fn worst_pickups(loads: &[CaseLoads]) -> Vec<(&'static str, Real, String)> {
    let mut out: Vec<(&'static str, Real, String)> = Vec::new();
    for case in loads {
        for i in case.items.iter().filter(|i| i.kind == ItemKind::Chassis) {
            let Some(f) = i.force.map(|f| f.norm()) else { continue };
            match out.iter_mut().find(|w| w.0 == i.name) {
                Some(w) if f > w.1 => *w = (i.name, f, case.case.clone()),
                Some(_) => {}
                None => out.push((i.name, f, case.case.clone())),
            }
        }
    }
    out
}

/// The file of a case's view under `views/` (a case's name is letters, digits, `_` and `-`).
pub fn view_file(case: &str) -> String {
    format!("loads-{case}.png")
}

/// A force for people: one decimal, N.
pub fn newtons(v: Real) -> String {
    fixed(v, "N")
}

/// `3390.5 N (bump)`, or `—`.
fn with_case(v: &Option<(Real, String)>) -> String {
    v.as_ref().map_or_else(|| "—".to_string(), |(f, c)| format!("{} ({c})", newtons(*f)))
}

/// A row of the page's worst-case table.
#[derive(Debug, Serialize)]
pub struct WorstRow {
    pub member: &'static str,
    pub name: &'static str,
    pub tension: String,
    pub compression: String,
}

/// The worst-case table's rows.
pub fn worst_rows(loads: &[CaseLoads]) -> Vec<WorstRow> {
    worst_members(loads)
        .iter()
        .map(|w| WorstRow {
            member: member_label(w.name),
            name: w.name,
            tension: with_case(&w.tension),
            compression: with_case(&w.compression),
        })
        .collect()
}

/// One case on the page.
#[derive(Debug, Serialize)]
pub struct CaseSection {
    pub name: String,
    /// `force [0, 0, 3000] N at travel 0 mm, rack 0 mm`.
    pub what: String,
    pub members: Vec<MemberRow>,
    pub points: Vec<PointRow>,
}

#[derive(Debug, Serialize)]
pub struct MemberRow {
    pub member: &'static str,
    pub name: &'static str,
    pub axial: String,
    /// `tension`, `compression`, `none` (a member at zero), or empty (the rack).
    pub state: &'static str,
}

#[derive(Debug, Serialize)]
pub struct PointRow {
    pub name: &'static str,
    /// `on the chassis` or `on the knuckle or arm`.
    pub on: &'static str,
    pub magnitude: String,
    pub xyz: [String; 3],
}

/// The page's section of each case.
pub fn case_sections(loads: &[CaseLoads]) -> Vec<CaseSection> {
    loads
        .iter()
        .map(|c| {
            let f = c.item("contact").and_then(|i| i.force).unwrap_or_default();
            let what = format!(
                "force [{}, {}, {}] N at the contact point, travel {} mm, rack {} mm",
                super::display(f.x),
                super::display(f.y),
                super::display(f.z),
                super::display(c.travel),
                super::display(c.pose.rack)
            );
            let mut members: Vec<MemberRow> = c
                .members()
                .map(|(name, f)| MemberRow {
                    member: member_label(name),
                    name,
                    axial: newtons(f),
                    state: if f > 0.0 {
                        "tension"
                    } else if f < 0.0 {
                        "compression"
                    } else {
                        "none"
                    },
                })
                .collect();
            members.sort_by_key(|m| LEGS.iter().position(|l| *l == m.name).unwrap_or(LEGS.len()));
            for i in c.items.iter().filter(|i| matches!(i.kind, ItemKind::Spring | ItemKind::Rack)) {
                let v = i.axial.unwrap_or(0.0);
                let (member, state) = match i.kind {
                    ItemKind::Spring => (
                        "spring (compression +)",
                        if v > 0.0 {
                            "compression"
                        } else if v < 0.0 {
                            "tension"
                        } else {
                            "none"
                        },
                    ),
                    _ => ("rack: force holding it (+y)", ""),
                };
                members.push(MemberRow { member, name: i.name, axial: newtons(v), state });
            }
            let points = c
                .items
                .iter()
                .filter(|i| matches!(i.kind, ItemKind::Chassis | ItemKind::Joint))
                .filter_map(|i| {
                    let f = i.force?;
                    Some(PointRow {
                        name: i.name,
                        on: if i.kind == ItemKind::Chassis { "on the chassis" } else { "on the knuckle or arm" },
                        magnitude: newtons(f.norm()),
                        xyz: [newtons(f.x), newtons(f.y), newtons(f.z)],
                    })
                })
                .collect();
            CaseSection { name: c.case.clone(), what, members, points }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::statics;

    #[test]
    fn the_worst_of_each_member_is_the_extreme_over_every_case() {
        let (design, corner) = crate::bundled("fsae-front.yaml");
        let loads = statics::solve_all(&design, &corner).unwrap();
        let worst = worst_members(&loads);
        assert_eq!(worst.len(), 7, "four legs, the tie rod, the rod and the damper");
        assert_eq!(worst[..4].iter().map(|w| w.name).collect::<Vec<_>>(), LEGS);
        for w in &worst {
            let all: Vec<(Real, &str)> = loads.iter().map(|c| (c.members().find(|m| m.0 == w.name).unwrap().1, c.case.as_str())).collect();
            let max = all.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
            let min = all.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
            assert_eq!(w.tension.as_ref().map(|(f, c)| (*f, c.as_str())), (max.0 > 0.0).then_some(max), "{}", w.name);
            assert_eq!(w.compression.as_ref().map(|(f, c)| (*f, c.as_str())), (min.0 < 0.0).then_some(min), "{}", w.name);
        }
        // The rod pushes in every case (a pushrod), hardest in bump.
        let rod = worst.iter().find(|w| w.name == "rod").unwrap();
        assert!(rod.tension.is_none());
        assert_eq!(rod.compression.as_ref().unwrap().1, "bump");
        let pickups = worst_pickups(&loads);
        assert!(pickups.iter().all(|p| loads.iter().all(|c| c.item(p.0).unwrap().force.unwrap().norm() <= p.1)));
    }
}
