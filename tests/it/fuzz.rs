//! Fuzzing the parser and the solver with proptest: whatever the input, no panic, and whatever is
//! written is finite (never a NaN).

use crate::support::sample_yaml;
use proptest::prelude::*;
use wishbone::design::Design;
use wishbone::sweep::{write_csv, Surface, Sweep};
use wishbone::Corner;

/// Mutations of a design file's text: replace, delete or insert a byte, duplicate or drop a line.
#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, u8),
    Delete(usize),
    Insert(usize, u8),
    DupLine(usize),
    DropLine(usize),
    Number(usize, f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    let byte = prop::sample::select(b" -:,[]{}#.0123456789eE\n\tabz_\"'&*!|>%@`".to_vec());
    prop_oneof![
        (any::<usize>(), byte.clone()).prop_map(|(i, b)| Edit::Replace(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), byte).prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::DupLine),
        any::<usize>().prop_map(Edit::DropLine),
        (any::<usize>(), prop_oneof![-1e6..1e6f64, Just(0.0), Just(1e300), Just(-1e-300)]).prop_map(|(i, v)| Edit::Number(i, v)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for e in edits {
        let n = bytes.len().max(1);
        match *e {
            Edit::Replace(i, b) => {
                if !bytes.is_empty() {
                    bytes[i % n] = b
                }
            }
            Edit::Delete(i) => {
                if !bytes.is_empty() {
                    bytes.remove(i % n);
                }
            }
            Edit::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Edit::DupLine(i) | Edit::DropLine(i) | Edit::Number(i, _) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                if lines.is_empty() {
                    continue;
                }
                let k = i % lines.len();
                match *e {
                    Edit::DupLine(_) => lines.insert(k, lines[k].clone()),
                    Edit::DropLine(_) => {
                        lines.remove(k);
                    }
                    Edit::Number(_, v) => {
                        // Replace the first number on the line.
                        let l = &lines[k];
                        if let Some(start) = l.find(|c: char| c.is_ascii_digit()) {
                            let end = l[start..].find(|c: char| !(c.is_ascii_digit() || c == '.')).map_or(l.len(), |e| start + e);
                            lines[k] = format!("{}{}{}", &l[..start], v, &l[end..]);
                        }
                    }
                    _ => unreachable!(),
                }
                bytes = (lines.join("\n") + "\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Parses, sets up, sweeps; any failure must be an error value, and any output finite.
fn exercise(text: &str) -> Result<(), TestCaseError> {
    let Ok(design) = Design::parse(text, "fuzz.yaml") else {
        return Ok(());
    };
    let Ok(corner) = Corner::new(&design) else {
        return Ok(());
    };
    let travels = wishbone::sweep::linspace(-design.travel.droop.min(500.0), design.travel.bump.min(500.0), 5);
    let (rmin, rmax) = design.rack_range();
    let racks = if design.rack.is_some() { vec![rmin, 0.0, rmax] } else { vec![0.0] };
    if let Ok(sweep) = Sweep::run(&corner, &travels, &racks) {
        let mut out = Vec::new();
        write_csv(&sweep, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        prop_assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"), "non-finite output:\n{text}");
    }
    let l0 = corner.design_pose().lambda.to_degrees();
    if let Ok(surface) = Surface::compute(&corner, &[l0 - 20.0, l0, l0 + 20.0], &racks) {
        let mut out = Vec::new();
        write_csv(&surface, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        prop_assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"), "non-finite surface:\n{text}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_design_files_never_panic(edits in prop::collection::vec(edit(), 1..6)) {
        exercise(&apply(&sample_yaml(), &edits))?;
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        exercise(&text)?;
    }

    /// Random hardpoints anywhere in a 2 m box: degenerate, unassemblable or wild, never a panic.
    #[test]
    fn random_geometry_never_panics(p in prop::array::uniform24(-1000.0..1000.0f64), r in 1.0..500.0f64) {
        let pt = |i: usize| format!("[{}, {}, {}]", p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        let yaml = format!(
            "name: random\naxle: front\nhardpoints:\n  upper_front: {}\n  upper_rear: {}\n  upper_ball: {}\n  lower_front: {}\n  lower_rear: {}\n  lower_ball: {}\n  tie_rod_inner: {}\n  tie_rod_outer: {}\nwheel: {{ center: [0, 600, 228], radius: {r}, width: 180, camber_deg: -1, toe_deg: 0 }}\ntravel: {{ bump: 30, droop: 30 }}\nrack: {{ travel: [-30, 30] }}\nvehicle: {{ wheelbase: 1550, cg_height: 280, brake_front_fraction: 0.6 }}\n",
            pt(0), pt(1), pt(2), pt(3), pt(4), pt(5), pt(6), pt(7)
        );
        exercise(&yaml)?;
    }
}
