//! `wishbone columns`: every output column with its unit and one-line definition, from the
//! column registry (`wishbone::columns`), table by table in output order.

use std::fmt::Write;
use wishbone::car::{Quantity, Scope};
use wishbone::columns::{RollCol, ALL, CAR_DEFINITIONS, LOADS_DEFINITIONS, ROLL_BAR_COLUMN, SENSITIVITY_DEFINITIONS, SWEEP_TEXT_COLUMNS};
use wishbone::sweep::SURFACE_COLUMNS;

/// The width of the listing's name column: the longest name (a car quantity's) and a space.
pub const NAME_WIDTH: usize = 34;

/// Where a car quantity lives, in the listing's `applies` column.
fn scope_name(s: Scope) -> &'static str {
    match s {
        Scope::Car => "car",
        Scope::Axle => "each axle",
        Scope::StateCar => "state, car",
        Scope::StateAxle => "state, each axle",
    }
}

/// The listing `wishbone columns` prints.
pub fn listing() -> String {
    let mut out = String::new();
    let row = |out: &mut String, name: &str, unit: &str, applies: &str, definition: &str| {
        let _ = writeln!(out, "  {name:<NAME_WIDTH$} {unit:<8} {applies:<16} {definition}");
    };
    let _ = writeln!(
        out,
        "Units: mm and degrees (ISO 8855 body axes: x forward, y left, z up); definitions and signs in full: docs/columns.md.\n"
    );
    let _ = writeln!(out, "wishbone sweep (also check, targets, tune --minimize; S: also wishbone surface)");
    for c in ALL {
        let applies = if SURFACE_COLUMNS.contains(&c.name) { format!("{} S", c.applies.name()) } else { c.applies.name().to_string() };
        row(&mut out, c.name, c.unit, &applies, c.definition);
        for (name, definition, _) in SWEEP_TEXT_COLUMNS.iter().filter(|t| t.2 == c.id) {
            row(&mut out, name, "", c.applies.name(), definition);
        }
    }
    let _ = writeln!(out, "\nwishbone roll (the axle: the corner and its mirror in y = 0)");
    for c in RollCol::ALL {
        row(&mut out, c.name(), c.unit(), "all", c.definition());
    }
    row(&mut out, ROLL_BAR_COLUMN.0, ROLL_BAR_COLUMN.1, "anti-roll bar", ROLL_BAR_COLUMN.2);
    let _ = writeln!(out, "\nwishbone loads (N; docs/loads.md)");
    for (name, unit, definition) in LOADS_DEFINITIONS {
        row(&mut out, name, unit, "loads", definition);
    }
    let _ = writeln!(out, "\nwishbone sensitivity (docs/sensitivity.md)");
    for (name, unit, definition) in SENSITIVITY_DEFINITIONS {
        row(&mut out, name, unit, "all", definition);
    }
    let _ = writeln!(
        out,
        "\nwishbone car (a car file; docs/car.md): the table's columns, then its quantities (state: a cornering state, per lateral_g)"
    );
    for (name, unit, definition) in CAR_DEFINITIONS {
        row(&mut out, name, unit, "car", definition);
    }
    for q in Quantity::ALL {
        row(&mut out, q.name(), q.unit(), scope_name(q.scope()), q.definition());
    }
    out
}

#[cfg(test)]
mod tests {
    use wishbone::sweep::{LOADS_COLUMNS, ROLL_COLUMNS, SENSITIVITY_COLUMNS};

    /// The definitions name the tables' own columns, in their order.
    #[test]
    fn the_definitions_follow_the_tables() {
        let names = |d: &[(&str, &str, &str)]| d.iter().map(|r| r.0.to_string()).collect::<Vec<_>>();
        assert_eq!(names(&wishbone::columns::LOADS_DEFINITIONS), LOADS_COLUMNS);
        assert_eq!(names(&wishbone::columns::SENSITIVITY_DEFINITIONS), SENSITIVITY_COLUMNS);
        let roll: Vec<&str> = wishbone::columns::RollCol::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(roll, ROLL_COLUMNS);
        assert_eq!(names(&wishbone::columns::CAR_DEFINITIONS), wishbone::car::CAR_COLUMNS);
    }

    /// Every name fits the listing's name column (the definitions start in one column).
    #[test]
    fn every_name_fits_its_column() {
        let longest = super::listing().lines().filter(|l| l.starts_with("  ")).map(|l| l.split_whitespace().next().unwrap().len()).max();
        assert!(longest.is_some_and(|n| n < super::NAME_WIDTH), "{longest:?}");
    }
}
