//! The loads table (`wishbone loads`, docs/loads.md): one row per (case, item), cases in file order.

use super::table::Table;
use crate::kinematics::statics::CaseLoads;
use crate::math::Real;

/// The table's columns: the two text columns, then the numbers (`shear_n` last, beyond docs/loads.md's
/// list, empty except at the arm pivots).
pub const LOADS_COLUMNS: [&str; 10] = ["case", "item", "x_mm", "y_mm", "z_mm", "axial_n", "force_x_n", "force_y_n", "force_z_n", "shear_n"];

/// Solved load cases as a table.
pub struct LoadsTable<'a> {
    rows: Vec<(&'a str, &'a crate::kinematics::statics::Item)>,
}

impl<'a> LoadsTable<'a> {
    /// Every item of every case, in order.
    pub fn new(cases: &'a [CaseLoads]) -> LoadsTable<'a> {
        LoadsTable { rows: cases.iter().flat_map(|c| c.items.iter().map(move |i| (c.case.as_str(), i))).collect() }
    }
}

impl Table for LoadsTable<'_> {
    fn header(&self) -> Vec<&'static str> {
        LOADS_COLUMNS.to_vec()
    }

    fn len(&self) -> usize {
        self.rows.len()
    }

    fn text_columns(&self) -> usize {
        2
    }

    fn text(&self, i: usize, j: usize) -> &str {
        let (case, item) = self.rows[i];
        if j == 0 {
            case
        } else {
            item.name
        }
    }

    fn row(&self, i: usize, out: &mut Vec<Option<Real>>) {
        let item = self.rows[i].1;
        let p = item.position;
        let f = item.force;
        out.extend([
            p.map(|p| p.x),
            p.map(|p| p.y),
            p.map(|p| p.z),
            item.axial,
            f.map(|f| f.x),
            f.map(|f| f.y),
            f.map(|f| f.z),
            item.shear,
        ]);
    }
}
