//! The report's "What moves what" section (docs/sensitivity.md): for each quantity of `wishbone sensitivity`,
//! the three coordinate moves with the most effect, in an engineer's words, beside a heat map of
//! every |derivative| (each quantity scaled to its largest).

use crate::format::signed;
use crate::kinematics::sensitivity::Sensitivity;

/// The chart's file in the report folder.
pub const CHART_FILE: &str = "charts/what-moves-what.png";
/// The chart's size, px, for `coordinates` rows: shown at this size, as the other charts; 520 px
/// wide and 18 px a row (so the row labels read at 11.5 px) below 200 px of title and heads and
/// the colour scale's row.
pub fn chart_size(coordinates: usize) -> (u32, u32) {
    (520, 200 + crate::plot::sensitivity::scale_row(&chart_sizes()) as u32 + 18 * coordinates.max(1) as u32)
}

/// The chart's type: 11.5 px row labels (18 px rows), 12 px column heads, a 16 px title (issue
/// 12: the 2× chart shown at half size read at 7 px).
pub fn chart_sizes() -> crate::plot::style::Sizes {
    crate::plot::style::Sizes { tick: 16.0, title: 20.0, ..super::chart_sizes() }
}

/// One quantity's strongest levers.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Levers {
    /// The quantity's label, lower case ("bump steer").
    pub quantity: String,
    /// The column name (`bump_steer_deg_per_mm`).
    pub name: &'static str,
    /// Up to three sentences: "raise tie_rod_inner by 1 mm → −0.0021 deg/mm".
    pub moves: Vec<String>,
}

/// A +1 mm move of `point` along an axis of a LEFT corner (x forward, y left = outboard, z up).
fn phrase(point: &str, axis: usize) -> String {
    match axis {
        0 => format!("move {point} forward"),
        1 => format!("move {point} outboard"),
        _ => format!("raise {point}"),
    }
}

/// The unit of a quantity, as people write it.
fn unit(u: &str) -> &str {
    match u {
        "deg/mm" => "°/mm",
        "deg" => "°",
        u => u,
    }
}

/// For each quantity (in the rows' order), the three moves with the largest |effect|.
pub fn levers(rows: &[Sensitivity]) -> Vec<Levers> {
    let mut out: Vec<Levers> = Vec::new();
    for q in rows.iter().map(|r| r.quantity) {
        if out.iter().any(|l| l.name == q.name) {
            continue;
        }
        let mut of_q: Vec<&Sensitivity> = rows.iter().filter(|r| r.quantity.name == q.name && r.per_mm.is_some()).collect();
        // Largest effect first; ties in file order (the sort is stable).
        of_q.sort_by(|a, b| b.per_mm.unwrap_or(0.0).abs().total_cmp(&a.per_mm.unwrap_or(0.0).abs()));
        let moves = of_q
            .iter()
            .take(3)
            .filter(|r| r.per_mm.is_some_and(|v| v != 0.0))
            .map(|r| {
                let v = r.per_mm.unwrap_or(0.0);
                format!("{} by 1 mm → {} {} per mm", phrase(&r.coordinate.point, r.coordinate.axis), signed(v), unit(q.unit))
                    .replace("  ", " ")
            })
            .collect();
        out.push(Levers { quantity: q.label.to_lowercase(), name: q.name, moves });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::Col;
    use crate::kinematics::sensitivity::Coordinate;

    #[test]
    fn the_three_largest_in_words() {
        let q = Col::BumpSteer.column();
        let row = |p: &str, axis, v| Sensitivity {
            coordinate: Coordinate { point: p.into(), axis },
            quantity: q,
            per_mm: Some(v),
            error_estimate: None,
        };
        let rows = [
            row("upper_ball", 0, 1e-5),
            row("tie_rod_inner", 2, -0.00210417),
            row("tie_rod_outer", 1, 0.001),
            row("lower_ball", 2, 0.0015),
        ];
        let l = levers(&rows);
        assert_eq!(l.len(), 1);
        assert_eq!(l[0].quantity, "bump steer");
        assert_eq!(
            l[0].moves,
            [
                "raise tie_rod_inner by 1 mm → −0.00210 °/mm per mm",
                "raise lower_ball by 1 mm → +0.00150 °/mm per mm",
                "move tie_rod_outer outboard by 1 mm → +0.00100 °/mm per mm"
            ]
        );
    }
}
