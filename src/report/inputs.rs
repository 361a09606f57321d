//! The report's Inputs section (issue 25): every value the design file gave, as the tool read it,
//! with its unit and the line it came from, so that a reviewer checks the inputs from the report
//! alone. The page lists them all ([`inputs`]); the sheet carries the same in brief ([`brief`]).
//!
//! Numbers are written shortest ([`shortest`]): exactly the number read, not a rounding of it (an
//! input is checked digit for digit against the file). A value the tool used that the file left
//! out (a load case's travel, say) is listed with no line, as the default.

use crate::design::{locate, Axle, BarRate, Design, Drive};
use crate::format::shortest;
use crate::math::{Point3, Real};
use serde::Serialize;

/// One value of the design file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Input {
    /// The section it belongs to, as the page groups them (`Hardpoints`, `Wheel`, …).
    pub section: &'static str,
    /// The dotted key, as in the file: `hardpoints.upper_ball`, `loads.braking.force`.
    pub key: String,
    /// The value as read: numbers shortest, points `[x, y, z]`, ranges `[min, max]`.
    pub value: String,
    pub unit: &'static str,
    /// The key's 1-based line in the file; `None`: the file leaves it out, and this is the default.
    pub line: Option<usize>,
    /// What it is, in words.
    pub what: String,
}

fn num(v: Real) -> String {
    shortest(v)
}

fn point(p: &Point3) -> String {
    format!("[{}, {}, {}]", num(p.x), num(p.y), num(p.z))
}

fn pair(a: Real, b: Real) -> String {
    format!("[{}, {}]", num(a), num(b))
}

/// The line of `key` in `source` when the file has that very key (not only a key enclosing it).
pub fn line_of(source: &str, key: &str) -> Option<usize> {
    let (line, col) = locate(source, key)?;
    let last = key.rsplit('.').next()?.split('[').next()?;
    let text = source.lines().nth(line - 1)?;
    let rest = text.get(col - 1..)?;
    let rest = rest.strip_prefix("- ").unwrap_or(rest).trim_start_matches(['"', '\'']);
    let after = rest.strip_prefix(last)?.trim_start_matches(['"', '\'']).trim_start();
    after.starts_with(':').then_some(line)
}

/// Every value of `design`'s file, in file-section order: identity, hardpoints, wheel, travel,
/// rack, vehicle, actuation (its anti-roll bar last), targets, packaging, loads.
pub fn inputs(design: &Design) -> Vec<Input> {
    let src = design.source();
    let mut out = Vec::new();
    let mut push = |section: &'static str, key: String, value: String, unit: &'static str, what: &str| {
        let line = line_of(src, &key);
        out.push(Input { section, key, value, unit, line, what: what.to_string() });
    };
    push("Design", "name".into(), design.name.clone(), "", "free text, shown in reports");
    push("Design", "axle".into(), design.axle.as_str().into(), "", "front: steered by the rack; rear: tie rod fixed to the chassis");
    for (name, p) in design.hardpoints.named() {
        let (symbol, what) = super::html::hardpoint_info(name);
        push("Hardpoints", format!("hardpoints.{name}"), point(&p), "mm", &format!("{symbol}, {what}"));
    }
    let w = &design.wheel;
    push("Wheel", "wheel.center".into(), point(&w.center), "mm", "W, the wheel centre");
    push("Wheel", "wheel.radius".into(), num(w.radius), "mm", "loaded radius");
    push("Wheel", "wheel.width".into(), num(w.width), "mm", "for drawing only");
    push("Wheel", "wheel.camber_deg".into(), num(w.camber_deg), "deg", "static camber at design");
    push("Wheel", "wheel.toe_deg".into(), num(w.toe_deg), "deg", "static toe at design, toe-in positive");
    push("Travel and rack", "travel.bump".into(), num(design.travel.bump), "mm", "the travel sweep's full bump");
    push("Travel and rack", "travel.droop".into(), num(design.travel.droop), "mm", "the travel sweep's full droop");
    if let Some(r) = design.rack {
        push("Travel and rack", "rack.travel".into(), pair(r.min, r.max), "mm", "the rack sweep's two ends (locks)");
    }
    if let Some(v) = design.vehicle {
        push("Vehicle", "vehicle.wheelbase".into(), num(v.wheelbase), "mm", "wheelbase");
        push("Vehicle", "vehicle.cg_height".into(), num(v.cg_height), "mm", "centre of gravity above the ground");
        if design.axle == Axle::Front || line_of(src, "vehicle.brake_front_fraction").is_some() {
            push(
                "Vehicle",
                "vehicle.brake_front_fraction".into(),
                num(v.brake_front_fraction),
                "",
                "share of the braking force on the front axle",
            );
        }
        if let Some(d) = v.drive_front_fraction {
            push("Vehicle", "vehicle.drive_front_fraction".into(), num(d), "", "share of the drive force on the front axle");
        }
    }
    if let Some(a) = &design.actuation {
        let kind = match a.drive {
            Drive::Rocker(_) => "rocker",
            Drive::Direct { .. } => "direct",
        };
        push(
            "Actuation",
            "actuation.kind".into(),
            kind.into(),
            "",
            "rocker: a rod drives a rocker that drives the damper; direct: the damper on the suspension",
        );
        push("Actuation", "actuation.driven_by".into(), a.driven_by.as_str().into(), "", "the part that drives it");
        match a.drive {
            Drive::Rocker(r) => {
                push("Actuation", "actuation.rod_outer".into(), point(&r.rod_outer), "mm", "the rod's joint on the driving part");
                let axis = format!("[{}, {}]", point(&r.axis[0]), point(&r.axis[1]));
                push("Actuation", "actuation.rocker_axis".into(), axis, "mm", "two points on the rocker's chassis pivot axis");
                push("Actuation", "actuation.rocker_rod".into(), point(&r.rocker_rod), "mm", "the rod's joint on the rocker");
                push("Actuation", "actuation.rocker_damper".into(), point(&r.rocker_damper), "mm", "the damper's joint on the rocker");
            }
            Drive::Direct { damper_outer } => {
                push("Actuation", "actuation.damper_outer".into(), point(&damper_outer), "mm", "the damper's joint on the driving part");
            }
        }
        push("Actuation", "actuation.damper_chassis".into(), point(&a.damper_chassis), "mm", "the damper's chassis end");
        if let Some(k) = a.spring_rate_n_per_mm {
            push("Actuation", "actuation.spring_rate_n_per_mm".into(), num(k), "N/mm", "coil spring on the damper axis");
        }
        if let Some((lo, hi)) = a.damper_length {
            push("Actuation", "actuation.damper_length".into(), pair(lo, hi), "mm", "eye-to-eye limits, checked over the travel sweep");
        }
        if let Some(m) = a.sprung_mass_kg {
            push("Actuation", "actuation.sprung_mass_kg".into(), num(m), "kg", "sprung mass on this corner");
        }
        if let Some(k) = a.tyre_rate_n_per_mm {
            push("Actuation", "actuation.tyre_rate_n_per_mm".into(), num(k), "N/mm", "vertical tyre rate");
        }
        if let Some(b) = &a.anti_roll_bar {
            let key = |k: &str| format!("actuation.anti_roll_bar.{k}");
            const S: &str = "Anti-roll bar";
            push(S, key("driven_by"), b.driven_by.as_str().into(), "", "the part the drop link hangs from");
            push(S, key("link_outer"), point(&b.link_outer), "mm", "the drop link's joint on that part");
            let axis = format!("[{}, {}]", point(&b.lever_axis[0]), point(&b.lever_axis[1]));
            push(S, key("lever_axis"), axis, "mm", "two points on the bar's axis (the lever turns about it)");
            push(S, key("lever_end"), point(&b.lever_end), "mm", "the drop link's joint on the bar's lever");
            match b.rate {
                BarRate::Given { nm_per_deg } => {
                    push(S, key("rate_nm_per_deg"), num(nm_per_deg), "N·m/deg", "torsional rate, one lever turned against the other");
                }
                BarRate::Shaft(s) => {
                    push(S, key("shaft.outer_diameter"), num(s.outer_diameter), "mm", "the bar's tube: outer diameter");
                    push(S, key("shaft.inner_diameter"), num(s.inner_diameter), "mm", "inner diameter (0: a solid bar)");
                    push(S, key("shaft.length"), num(s.length), "mm", "length between the levers (rate G·J/L)");
                    push(S, key("shaft.shear_modulus_gpa"), num(s.shear_modulus_gpa), "GPa", "shear modulus G of its material");
                }
            }
        }
    }
    for t in &design.targets {
        let key = format!("targets.{}", t.quantity);
        // A target the file does not write (the damper's stroke, from `damper_length`) is listed
        // where it came from.
        if line_of(src, &key).is_some() {
            push("Targets", key, pair(t.min, t.max), t.measure.unit(), &format!("{} {}", t.measure.label(), t.scope.text()));
        }
    }
    if let Some(p) = &design.packaging {
        const S: &str = "Packaging";
        push(S, "packaging.rim_inner_diameter".into(), num(p.rim_inner_diameter), "mm", "the inside of the rim's barrel");
        push(S, "packaging.tyre.diameter".into(), num(p.tyre_diameter), "mm", "the unloaded tyre's outer diameter, centred on W");
        push(S, "packaging.tyre.width".into(), num(p.tyre_width), "mm", "the tyre's width along the spin axis");
        push(S, "packaging.tubes".into(), num(p.tubes), "mm", "diameter of the legs, the tie rod, the rod and the damper");
        push(S, "packaging.ball_joints".into(), num(p.ball_joints), "mm", "diameter of every joint");
    }
    for c in &design.loads {
        let key = |k: &str| format!("loads.{}.{k}", c.name);
        let f = &c.force;
        push(
            "Loads",
            key("force"),
            format!("[{}, {}, {}]", num(f.x), num(f.y), num(f.z)),
            "N",
            "on the wheel at the contact point, body axes",
        );
        let m = &c.moment_nm;
        push("Loads", key("moment"), format!("[{}, {}, {}]", num(m.x), num(m.y), num(m.z)), "N·m", "about the contact point");
        push("Loads", key("travel"), num(c.travel), "mm", "the case's pose: wheel travel");
        if design.axle == Axle::Front {
            push("Loads", key("rack"), num(c.rack), "mm", "the case's pose: rack");
        }
    }
    out
}

/// The widest line of [`brief`], characters: a third of the sheet's width in its small type.
pub const BRIEF_WIDTH: usize = 58;

/// A key's label in brief: its last part, shortened where the sheet has no room for it.
fn brief_label(key: &str) -> &str {
    match key {
        "wheel.center" => "wheel_center",
        "rack.travel" => "rack",
        "actuation.kind" => "",
        "actuation.driven_by" => "on",
        "actuation.spring_rate_n_per_mm" => "spring",
        "actuation.damper_length" => "damper",
        "actuation.sprung_mass_kg" => "mass",
        "actuation.tyre_rate_n_per_mm" => "tyre",
        "vehicle.brake_front_fraction" => "brake front",
        "vehicle.drive_front_fraction" => "drive front",
        "wheel.camber_deg" => "camber",
        "wheel.toe_deg" => "toe",
        "actuation.anti_roll_bar.driven_by" => "bar on",
        "actuation.anti_roll_bar.link_outer" => "drop link",
        "actuation.anti_roll_bar.lever_axis" => "bar axis",
        "actuation.anti_roll_bar.lever_end" => "lever end",
        "actuation.anti_roll_bar.rate_nm_per_deg" => "rate",
        "actuation.anti_roll_bar.shaft.outer_diameter" => "OD",
        "actuation.anti_roll_bar.shaft.inner_diameter" => "ID",
        "actuation.anti_roll_bar.shaft.length" => "L",
        "actuation.anti_roll_bar.shaft.shear_modulus_gpa" => "G",
        "packaging.rim_inner_diameter" => "rim",
        "packaging.tyre.diameter" => "tyre",
        "packaging.tyre.width" => "w",
        "packaging.tubes" => "tube",
        "packaging.ball_joints" => "joint",
        _ => key.rsplit('.').next().unwrap_or(key),
    }
}

/// The inputs in brief, for the sheet: a line per point (its `x, y, z` in mm), the other values of
/// a section joined on lines of at most [`BRIEF_WIDTH`], a load case on one line. Every value the
/// file gave is in it, identity and targets aside (the sheet's title block and targets table carry
/// those); the defaults the file left out are not.
pub fn brief(inputs: &[Input]) -> Vec<String> {
    let mut out = Vec::new();
    let mut section: Option<&str> = None;
    let mut rest: Vec<String> = Vec::new();
    let flush = |out: &mut Vec<String>, rest: &mut Vec<String>| {
        let mut line = String::new();
        for part in rest.drain(..) {
            if !line.is_empty() && line.chars().count() + 2 + part.chars().count() > BRIEF_WIDTH {
                out.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push_str(", ");
            }
            line.push_str(&part);
        }
        if !line.is_empty() {
            out.push(line);
        }
    };
    let given = inputs.iter().filter(|i| i.line.is_some());
    for i in given.clone().filter(|i| !matches!(i.section, "Design" | "Targets" | "Loads")) {
        if section != Some(i.section) {
            flush(&mut out, &mut rest);
            section = Some(i.section);
        }
        let label = brief_label(&i.key);
        let is_point = i.unit == "mm" && i.value.starts_with('[') && i.value.matches(',').count() >= 2;
        if is_point {
            let xyz = i.value.strip_prefix('[').and_then(|v| v.strip_suffix(']')).unwrap_or(&i.value);
            out.push(format!("{label} {}", xyz.replace("], [", " / ").replace(['[', ']'], "")));
        } else {
            let unit = if i.unit.is_empty() { String::new() } else { format!(" {}", i.unit) };
            rest.push(format!("{label} {}{unit}", i.value).trim_start().to_string());
        }
    }
    flush(&mut out, &mut rest);
    // A load case on one line: its force and the pose (and moment) the file gave.
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    for i in given.filter(|i| i.section == "Loads") {
        let mut parts = i.key.splitn(3, '.').skip(1);
        let (case, field) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
        if cases.last().is_none_or(|(c, _)| c != case) {
            cases.push((case.to_string(), Vec::new()));
        }
        let fields = &mut cases.last_mut().expect("pushed").1;
        fields.push(match field {
            "force" => format!("{} N", i.value),
            _ => format!("{field} {} {}", i.value, i.unit),
        });
    }
    out.extend(cases.into_iter().map(|(case, fields)| format!("load {case}: {}", fields.join(", "))));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_given_only_for_a_key_the_file_has() {
        let src = "name: x\nhardpoints:\n  upper_front: [1, 2, 3]\ntravel: { bump: 30, droop: 30 }\nloads:\n  bump: { force: [0, 0, 1] }\n";
        assert_eq!(line_of(src, "hardpoints.upper_front"), Some(3));
        assert_eq!(line_of(src, "travel.droop"), Some(4));
        assert_eq!(line_of(src, "loads.bump.force"), Some(6));
        // Only the enclosing key is there: no line.
        assert_eq!(line_of(src, "loads.bump.travel"), None);
        assert_eq!(line_of(src, "hardpoints.upper_rear"), None);
        assert_eq!(line_of(src, "vehicle"), None);
    }

    #[test]
    fn the_brief_has_every_number_of_the_inputs() {
        let (design, _) = crate::bundled("fsae-front.yaml");
        let all = inputs(&design);
        let brief = brief(&all).join("\n");
        let numbers = |s: &str| -> Vec<String> {
            s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
                .filter(|t| t.parse::<f64>().is_ok())
                .map(String::from)
                .collect()
        };
        let mut shown = numbers(&brief);
        for i in all.iter().filter(|i| i.line.is_some() && !matches!(i.section, "Design" | "Targets")) {
            for n in numbers(&i.value) {
                let at = shown
                    .iter()
                    .position(|s| *s == n)
                    .unwrap_or_else(|| panic!("{} = {} lacks {n} in the brief:\n{brief}", i.key, i.value));
                shown.remove(at);
            }
        }
        // Nine rows of three columns: the anti-roll bar's and the packaging's lines made it 27 (24
        // before); fsae-front's sheet, the fullest (its loads table above the block), was looked at.
        assert!(brief.lines().count() <= 27, "the sheet has room for 27 lines:\n{brief}");
        assert!(brief.lines().all(|l| l.chars().count() <= BRIEF_WIDTH + 4), "{brief}");
    }
}
