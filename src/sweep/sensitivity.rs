//! The table of `wishbone sensitivity` (docs/sensitivity.md): `point, axis, quantity, unit, per_mm`, through
//! the writers every table uses (issue 27: it had a CSV and a JSON writer of its own).

use super::table::Table;
use crate::kinematics::sensitivity::{unit_per_mm, Sensitivity};
use crate::math::Real;

/// The columns: four of text, then the derivative.
pub const SENSITIVITY_COLUMNS: [&str; 5] = ["point", "axis", "quantity", "unit", "per_mm"];

/// Sensitivity rows as a table, their texts formed once.
pub struct SensitivityTable<'a> {
    rows: &'a [Sensitivity],
    texts: Vec<[String; 4]>,
}

impl<'a> SensitivityTable<'a> {
    pub fn new(rows: &'a [Sensitivity]) -> SensitivityTable<'a> {
        let texts = rows
            .iter()
            .map(|r| {
                [
                    r.coordinate.point.clone(),
                    r.coordinate.axis_name().to_string(),
                    r.quantity.name.to_string(),
                    unit_per_mm(r.quantity.unit),
                ]
            })
            .collect();
        SensitivityTable { rows, texts }
    }
}

impl Table for SensitivityTable<'_> {
    fn header(&self) -> Vec<&'static str> {
        SENSITIVITY_COLUMNS.to_vec()
    }

    fn len(&self) -> usize {
        self.rows.len()
    }

    fn text_columns(&self) -> usize {
        4
    }

    fn text(&self, i: usize, j: usize) -> &str {
        &self.texts[i][j]
    }

    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        out.push(self.rows[i].per_mm);
    }
}
