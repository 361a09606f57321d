//! Numbers for people: the check and tune tables, summary.md, the JUnit messages, the sheet, the
//! page, chart and render legends. One place decides rounding and signs, so the same value reads
//! the same everywhere. (CSV and JSON keep full precision: [`format_number`].)

use crate::math::Real;

/// `v` at `decimals` decimals, never `-0.00` (a value that rounds to zero reads as zero).
pub fn decimals(v: Real, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// At most 6 significant digits, trailing zeros dropped: prose (captions, notes) and the tables of
/// `check` and `tune`. Never `-0` (a value below 1e-9 in size rounds to zero).
pub fn display(v: Real) -> String {
    if v.abs() < 1e-12 {
        return "0".into();
    }
    if !v.is_finite() {
        return v.to_string();
    }
    let mag = v.abs().log10().floor() as i32;
    if mag >= 12 {
        // Beyond any length, force or angle a design has: six significant digits in powers of
        // ten, not a line of 300 digits (a target's bound of 1e308, a flag's huge value).
        let s = format!("{v:.5e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let s = decimals(v, (5 - mag).clamp(0, 9) as usize);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The decimals a value in `unit` is shown with to people (the report's page, sheet and
/// `summary.md`, and the JUnit messages): about what a drawing or a rig can tell apart.
pub fn unit_decimals(unit: &str) -> usize {
    known_unit_decimals(unit).unwrap_or(4)
}

/// [`unit_decimals`] of a unit the outputs use, `None` for any other (shown with 4; a test holds
/// every unit of the catalogues and the report's tables to an entry here, so none falls back).
pub fn known_unit_decimals(unit: &str) -> Option<usize> {
    Some(match unit {
        "mm" => 2,
        "deg" => 3,
        // Rates per mm or per degree, and dimensionless ratios (motion ratio, a unit vector's
        // component): four decimals.
        "deg/mm" | "mm/deg" | "deg/deg" | "" => 4,
        "%" => 1,
        "N" | "N·m" | "kg" => 1,
        "N/mm" => 2,
        "Hz" => 3,
        // The car's (docs/car.md): roll stiffness, load transfer per g, roll gradient.
        "N·m/deg" | "N/g" => 1,
        "deg/g" => 3,
        _ => return None,
    })
}

/// A unit as a table's unit cell shows it: `–` for a dimensionless quantity (an empty cell read
/// as a unit left out).
pub fn unit_cell(unit: &str) -> &str {
    if unit.is_empty() {
        "–"
    } else {
        unit
    }
}

/// A value for people: [`unit_decimals`] of its unit, never `-0` and so no `1e-14` noise (a value
/// that rounds to zero reads as zero), so columns line up and every output shows the same digits.
pub fn fixed(v: Real, unit: &str) -> String {
    decimals(v, unit_decimals(unit))
}

/// A required range `lo … hi unit` at [`unit_decimals`], with more decimals where it takes them
/// for `value` (when it lies outside) to read outside (see [`bounds_apart`]).
pub fn bounds(lo: Real, hi: Real, unit: &str, value: Option<Real>) -> String {
    let v = value.filter(|v| v.is_finite()).unwrap_or((lo + hi) / 2.0);
    format!("{} {unit}", bounds_apart(v, lo, hi, unit_decimals(unit), "")).trim_end().to_string()
}

/// About three significant figures, for a legend: 123, 12.3, 1.23, 0.123.
pub fn legend(v: Real) -> String {
    let a = v.abs();
    let d = if a >= 100.0 {
        0
    } else if a >= 10.0 {
        1
    } else if a >= 1.0 {
        2
    } else {
        3
    };
    decimals(v, d)
}

/// The shortest text that reads back as `v` (a limit as the design file wrote it, a grid spacing).
pub fn shortest(v: Real) -> String {
    let mut s = String::new();
    format_number(v, &mut s);
    s
}

/// The bounds `lo … hi` of a range that `value` lies outside, each followed by `unit`, with
/// `decimals` decimals or as many more as it takes for the text to show it outside:
/// `7.379° is outside −7.3790° … 7.3790°` read as a contradiction (the bound was 7.378996); this
/// gives `−7.378996° … 7.378996°`. Large or tiny bounds are written shortest (`1e300`).
pub fn bounds_apart(value: Real, lo: Real, hi: Real, decimals: usize, unit: &str) -> String {
    let text = |v: Real, d: usize| if v.abs() >= 1e15 || (v != 0.0 && v.abs() < 1e-9) { shortest(v) } else { self::decimals(v, d) };
    let shown = |v: Real, d: usize| text(v, d).parse::<Real>().unwrap_or(v);
    let mut d = decimals;
    // Outside means below lo or above hi; once the shown bound lies on the value's own side of it
    // (or at 17 decimals, all a double has), the text says so.
    while d < 17 && ((value < lo && shown(lo, d) <= value) || (value > hi && shown(hi, d) >= value)) {
        d += 1;
    }
    format!("{}{unit} … {}{unit}", text(lo, d), text(hi, d))
}

/// Three significant figures with an explicit sign and a true minus (`+1.23`, `−0.0456`).
pub fn signed(v: Real) -> String {
    let d = if v == 0.0 { 0 } else { (2 - v.abs().log10().floor() as i32).clamp(0, 12) as usize };
    let s = decimals(v, d);
    match s.strip_prefix('-') {
        Some(rest) => format!("−{rest}"),
        None if v > 0.0 => format!("+{s}"),
        None => s,
    }
}

/// What was found over a target's scope: the one value (the design position, or a sweep where it
/// does not change) or `min … max`, each number by `number`.
pub fn span(min: Real, max: Real, number: impl Fn(Real) -> String) -> String {
    if min == max {
        number(min)
    } else {
        format!("{} … {}", number(min), number(max))
    }
}

/// The shortest text that reads back as the same f64 (ryu), without a redundant `.0`; −0 as 0.
/// `v` must be finite (the writers turn a non-finite value into an empty cell / null).
///
/// zmij and ryu give the same shortest digits and the same fixed notation for 1e-5 ≤ |v| < 1e16;
/// zmij is the faster, and ryu writes the exponent forms (`1e-7`, not zmij's `1e-07`), so the text
/// is ryu's throughout.
pub fn format_number(v: Real, out: &mut String) {
    debug_assert!(v.is_finite(), "format_number({v})");
    let v = v + 0.0;
    if !(v == 0.0 || (1e-5..1e16).contains(&v.abs())) {
        return format_number_ryu(v, out);
    }
    let mut b = zmij::Buffer::new();
    let s = b.format_finite(v);
    out.push_str(s.strip_suffix(".0").unwrap_or(s));
}

/// [`format_number`] by ryu alone.
fn format_number_ryu(v: Real, out: &mut String) {
    let mut b = ryu::Buffer::new();
    let s = b.format_finite(v + 0.0);
    out.push_str(s.strip_suffix(".0").unwrap_or(s));
}

/// Appends a CSV field, quoted when it holds a comma, a quote or a line break.
pub fn csv_field(text: &str, out: &mut String) {
    if text.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&text.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_as_ryu_writes_them() {
        // Random bit patterns (every exponent) and values of the sizes a sweep writes.
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let (mut a, mut b) = (String::new(), String::new());
        for i in 0..400_000 {
            let bits = next();
            let v = match i % 4 {
                0 => f64::from_bits(bits),
                1 => (bits >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0,
                2 => ((bits >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-3,
                _ => f64::from_bits(bits) * 1e-300,
            };
            if !v.is_finite() {
                continue;
            }
            a.clear();
            b.clear();
            format_number(v, &mut a);
            format_number_ryu(v, &mut b);
            assert_eq!(a, b, "{v:e}");
        }
        for v in [
            0.0,
            -0.0,
            1e-5,
            -1e-5,
            9.999999999999999e-6,
            1e16,
            -9999999999999998.0,
            9999999999999998.0,
            1e15,
            123456789012345680.0,
            0.5,
            1.0,
            100.0,
        ] {
            a.clear();
            b.clear();
            format_number(v, &mut a);
            format_number_ryu(v, &mut b);
            assert_eq!(a, b, "{v:e}");
        }
    }

    #[test]
    fn numbers_round_trip_shortest() {
        for v in [0.0, -0.0, 1.0, -30.0, 0.1, 1e-20, 123456.789, f64::MAX, 5e-324, -1.5e300] {
            let mut s = String::new();
            format_number(v, &mut s);
            assert_eq!(s.parse::<f64>().unwrap(), v + 0.0, "{s}");
        }
        let mut s = String::new();
        format_number(-0.0, &mut s);
        format_number(30.0, &mut s);
        assert_eq!(s, "030");
    }

    #[test]
    fn no_negative_zero() {
        assert_eq!(decimals(-0.0001, 3), "0.000");
        assert_eq!(decimals(-0.0, 0), "0");
        assert_eq!(decimals(-1.5, 3), "-1.500");
        assert_eq!(fixed(-0.0001, "deg"), "0.000");
        assert_eq!(fixed(12.345, "mm"), "12.35");
        assert_eq!(fixed(0.5, "%"), "0.5");
        assert_eq!(legend(-0.0002), "0.000");
        assert_eq!(shortest(-0.0), "0");
        assert_eq!(signed(-0.0), "0");
    }

    #[test]
    fn display_keeps_six_significant_digits() {
        assert_eq!(display(0.0), "0");
        assert_eq!(display(1e-13), "0");
        assert_eq!(display(123.456789), "123.457");
        assert_eq!(display(-0.0123456789), "-0.0123457");
        assert_eq!(display(2.5), "2.5");
        assert_eq!(display(40.0), "40");
        assert_eq!(display(1234567.0), "1234567");
        // Huge values in powers of ten (1e308 printed 309 digits), still six significant digits.
        assert_eq!(display(1e308), "1e308");
        assert_eq!(display(-1.2345678e15), "-1.23457e15");
        assert_eq!(display(999_999_999_999.0), "999999999999");
        assert_eq!(display(f64::INFINITY), "inf");
        // Noise below the shown digits reads as zero, never `-0` (it did for -1e-11).
        assert_eq!(display(-1e-11), "0");
        assert_eq!(display(-4e-10), "0");
    }

    #[test]
    fn every_unit_has_its_digits_and_bounds_read_outside() {
        assert_eq!(fixed(24.65321, "N/mm"), "24.65");
        assert_eq!(fixed(3.108964, "Hz"), "3.109");
        assert_eq!(fixed(-3e-14, "mm"), "0.00");
        assert_eq!(bounds(-0.1, 0.1, "deg", Some(0.02)), "-0.100 … 0.100 deg");
        assert_eq!(bounds(0.0, 6000.0, "N", None), "0.0 … 6000.0 N");
        // A value just outside: the bound gets the digits that show it.
        assert_eq!(bounds(-7.378996, 7.378996, "deg", Some(7.379)), "-7.378996 … 7.378996 deg");
        assert_eq!(bounds(-0.0, 1.0, "", None), "0.0000 … 1.0000");
    }

    /// Every unit a column, a roll column or a report table shows has its own digits (issue 25:
    /// `mm/deg` fell back to the default), and the rates and ratios have four.
    #[test]
    fn every_unit_in_use_has_an_entry() {
        let roll = crate::report::roll::RollSummary {
            camber_outer: 0.0,
            camber_inner: 0.0,
            rc_lateral: None,
            rc_vertical: None,
            steer: 0.0,
            span_deg: 3.0,
        };
        let units = crate::columns::ALL
            .iter()
            .map(|c| c.unit)
            .chain(crate::columns::RollCol::ALL.iter().map(|c| c.unit()))
            .chain(roll.rows().into_iter().map(|r| r.1))
            .chain(["%", "N", "N·m", "N/mm", "Hz"]);
        for u in units {
            assert!(known_unit_decimals(u).is_some(), "`{u}` has no digits of its own");
        }
        for u in ["deg/mm", "mm/deg", "deg/deg", ""] {
            assert_eq!(unit_decimals(u), 4, "{u}");
        }
        assert_eq!(fixed(-1.234567, "mm/deg"), "-1.2346");
        assert_eq!((unit_cell(""), unit_cell("mm")), ("–", "mm"));
    }

    #[test]
    fn legend_has_about_three_figures() {
        assert_eq!(legend(123.4), "123");
        assert_eq!(legend(12.34), "12.3");
        assert_eq!(legend(-1.234), "-1.23");
        assert_eq!(legend(0.1234), "0.123");
    }

    #[test]
    fn shortest_reads_back() {
        assert_eq!(shortest(10.0), "10");
        assert_eq!(shortest(2.5), "2.5");
        assert_eq!(shortest(0.1), "0.1");
    }

    #[test]
    fn signed_has_a_sign_and_a_true_minus() {
        assert_eq!(signed(0.01234), "+0.0123");
        assert_eq!(signed(-1.234), "−1.23");
        assert_eq!(signed(123.4), "+123");
    }

    #[test]
    fn span_is_one_value_or_a_range() {
        assert_eq!(span(1.0, 1.0, display), "1");
        assert_eq!(span(-1.5, 2.0, |v| fixed(v, "mm")), "-1.50 … 2.00");
    }
}
