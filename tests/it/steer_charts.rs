//! Issue 25, item 5, the charts and rows: Ackermann against the inner wheel's angle with its
//! references, the turning circle, trail / scrub / wheel lift under steer, the swing arms and
//! instant centres against travel, each against the Newton reference (tests/it/reference.rs, which
//! calls no product code).

use crate::reference::{contact_point, design_pose, quantities, RefDesign};
use crate::support::{html_text, load, root, to_ref, wishbone};
use wishbone::plot::{self, Chart, Figure, LineChart, PlotInput, Subject};

fn input(design: &str) -> PlotInput {
    PlotInput::new(Subject::load(&root().join("designs").join(format!("{design}.yaml"))).unwrap(), None::<Subject>)
}

fn lines(chart: Chart, input: &PlotInput) -> LineChart {
    match plot::figure(chart, input).unwrap() {
        Figure::Lines(l) => l,
        Figure::Heat(_) => panic!("{} is a line chart", chart.name()),
    }
}

/// The reference's value of `name` at (travel, rack).
fn at(d: &RefDesign, name: &str, travel: f64, rack: f64) -> f64 {
    quantities(d, travel, rack).unwrap_or_else(|| panic!("the reference reaches ({travel}, {rack})"))[name]
}

/// The reference's inner and outer steer angles (deg, + into the turn) at rack `r` for the turn
/// it makes: the right wheel the mirror of the left at −r.
fn inner_outer(d: &RefDesign, r: f64) -> (f64, f64) {
    let (dl, dr) = (at(d, "steer_deg", 0.0, r), -at(d, "steer_deg", 0.0, -r));
    if dl + dr >= 0.0 {
        (dl, dr)
    } else {
        (-dr, -dl)
    }
}

/// 2·C_y at design over the wheelbase, in the reference.
fn track_and_wheelbase(d: &RefDesign) -> (f64, f64) {
    let p = design_pose(d);
    (2.0 * contact_point(p.wheel_center, p.spin_axis, d.radius)[1], d.vehicle.as_ref().unwrap().wheelbase)
}

/// The outer wheel's angle against the inner's: the design's points are the reference's at every
/// rack of the sweep that turns left, the 100 % curve meets cot δ_o − cot δ_i = track/wheelbase
/// and parallel steer is δ_o = δ_i. Seen failing with the ideal's sign flipped (cos − sin·t/w)
/// and with the inner and outer swapped.
#[test]
fn ackermann_against_the_inner_wheel_matches_the_reference() {
    for name in ["fsae-front", "road-front"] {
        let input = input(name);
        let (design, _) = load(&root().join(format!("designs/{name}.yaml")));
        let rd = to_ref(&design);
        let c = lines(Chart::AckermannInner, &input);
        let curve = c.series.iter().find(|s| s.label == design.name).expect("the design's curve");
        let mut want: Vec<(f64, f64)> = design.default_rack().into_iter().filter(|&r| r >= 0.0).map(|r| inner_outer(&rd, r)).collect();
        want.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(curve.points.len(), want.len(), "{name}: one point a rack of the left turn");
        for (got, want) in curve.points.iter().zip(&want) {
            assert!((got.0 - want.0).abs() < 1e-7 && (got.1 - want.1).abs() < 1e-7, "{name}: {got:?} vs the reference {want:?}");
        }
        assert_eq!(curve.design_point, Some((0.0, 0.0)), "{name}: straight ahead");
        let lock = want.last().unwrap().0;
        assert!(lock > 10.0, "{name}: full lock {lock}°");

        let (track, wheelbase) = track_and_wheelbase(&rd);
        let ideal = c.series.iter().find(|s| s.label.starts_with("100 % Ackermann")).expect("the 100 % curve");
        let parallel = c.series.iter().find(|s| s.label == "parallel steer (0 %)").expect("the parallel-steer line");
        assert!(ideal.label.contains(&format!("{:.3}", track / wheelbase)), "{}", ideal.label);
        assert!((ideal.points.last().unwrap().0 - lock).abs() < 1e-12 && (parallel.points.last().unwrap().0 - lock).abs() < 1e-12);
        let cot = |deg: f64| 1.0 / deg.to_radians().tan();
        for &(i, o) in ideal.points.iter().filter(|p| p.0 > 0.5) {
            assert!((cot(o) - cot(i) - track / wheelbase).abs() < 1e-9, "{name}: 100 % at inner {i}°: outer {o}°");
        }
        assert!(parallel.points.iter().all(|p| p.0 == p.1));
        // Full lock's Ackermann, from the chart's last point, is the reference's.
        let full = crate::reference::ackermann_pct(&rd, 0.0, design.rack.unwrap().max).unwrap();
        let (i, o) = *curve.points.last().unwrap();
        let ideal_i = (1.0 / (cot(o) - track / wheelbase)).atan().to_degrees();
        let at_lock = 100.0 * (i - o) / (ideal_i - o);
        assert!((at_lock - full).abs() < 1e-5 * full.abs().max(1.0), "{name}: {full} %, the chart's end {i}° {o}° gives {at_lock} %");
    }
}

/// The steering table's numbers: full lock, the two wheels, Ackermann there and the turning circle,
/// from the reference's angles and the definitions the page states (2 · wheelbase / sin δ_outer
/// kerb to kerb; wheelbase / tan δ_outer − track / 2 at the centre line). Seen failing with sin for
/// tan in the centre-line radius and with the outer wheel's sign flipped.
#[test]
fn the_turning_circle_and_full_lock_match_the_reference() {
    for name in ["fsae-front", "road-front"] {
        let (design, corner) = load(&root().join(format!("designs/{name}.yaml")));
        let rd = to_ref(&design);
        let travel = wishbone::sweep::Sweep::travel(&corner, &design).unwrap();
        let rack = wishbone::sweep::Sweep::rack(&corner, &design).unwrap().unwrap();
        let a = wishbone::report::analyse(&design, &corner, &travel, Some(&rack)).unwrap();
        let s = a.steering.expect("a front corner with a vehicle has the table");
        let r = design.rack.unwrap();
        let lock = (-r.min).min(r.max);
        let (inner, outer) = inner_outer(&rd, lock);
        assert_eq!(s.rack.abs(), lock, "{name}");
        assert!((s.inner_deg - inner).abs() < 1e-7 && (s.outer_deg - outer).abs() < 1e-7, "{name}: {s:?} vs {inner} {outer}");
        let ack = crate::reference::ackermann_pct(&rd, 0.0, s.rack).unwrap();
        assert!((s.ackermann_pct.unwrap() - ack).abs() < 1e-6 * ack.abs().max(1.0), "{name}: {:?} vs {ack}", s.ackermann_pct);
        let (track, wheelbase) = track_and_wheelbase(&rd);
        let o = outer.to_radians();
        let (kerb, centre) = (2.0 * wheelbase / o.sin(), wheelbase / o.tan() - track / 2.0);
        assert!((s.kerb_to_kerb_mm().unwrap() - kerb).abs() < 1e-6 * kerb, "{name}: {:?} vs {kerb}", s.kerb_to_kerb_mm());
        assert!((s.centre_line_radius_mm().unwrap() - centre).abs() < 1e-6 * centre, "{name}: {:?} vs {centre}", s.centre_line_radius_mm());
        assert!(centre > 0.0 && kerb > 2.0 * centre, "{name}: {kerb} {centre}");
        // The page, summary.md and summary.json carry the same numbers.
        let t = tempfile::Builder::new().prefix("wishbone-steer-").tempdir().unwrap();
        let dir = t.path().join("r");
        let o = wishbone(&["report", &format!("designs/{name}.yaml"), "--no-3d", "--quiet", "-o", dir.to_str().unwrap()]);
        assert!(o.status.code().is_some_and(|c| c <= 1), "{}", crate::support::stderr(&o));
        let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
        let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
        let steering = section(&html, "charts-steering");
        for (label, want, unit) in [
            ("Turning circle, kerb to kerb", kerb, "mm"),
            ("Turning radius, centre line", centre, "mm"),
            ("Inner wheel at full lock", inner, "deg"),
            ("Outer wheel at full lock", outer, "deg"),
            ("Ackermann at full lock", ack, "%"),
        ] {
            let row = row_cells(steering, label);
            let half = 0.5 * 10f64.powi(-(wishbone::format::unit_decimals(unit) as i32)) + 1e-9;
            let page: f64 = row[2].parse().unwrap();
            assert!((page - want).abs() <= half, "{name}: {label}: page {page} vs the reference {want}");
            assert_eq!(row[1], unit);
            let md_row = md.lines().find(|l| l.starts_with(&format!("| {label} |"))).unwrap_or_else(|| panic!("{label} in summary.md"));
            assert!(md_row.contains(&format!("| {} |", row[2])), "{md_row} vs the page's {}", row[2]);
        }
        let j = &json["steering"];
        assert!((j["turning_circle_kerb_to_kerb_mm"].as_f64().unwrap() - kerb).abs() < 1e-6 * kerb, "{j}");
        assert!((j["outer_deg"].as_f64().unwrap() - outer).abs() < 1e-7, "{j}");
    }
    // A rear corner has no steering table.
    let (design, corner) = load(&root().join("designs/fsae-rear.yaml"));
    assert!(wishbone::report::steering::SteerSummary::of(&design, &corner).unwrap().is_none());
}

/// Trail, scrub radius and wheel lift (the contact point's z, W_z held) under steer: each curve's
/// two ends are the reference's at the rack's ends, travel 0. Seen failing with the lift chart on
/// wheel_center_z (flat: W_z is what is held).
#[test]
fn trail_scrub_and_lift_under_steer_match_the_reference_at_their_ends() {
    for name in ["fsae-front", "road-front"] {
        let input = input(name);
        let (design, _) = load(&root().join(format!("designs/{name}.yaml")));
        let rd = to_ref(&design);
        let r = design.rack.unwrap();
        for (chart, column) in [(Chart::TrailSteer, "trail_mm"), (Chart::ScrubSteer, "scrub_radius_mm"), (Chart::LiftSteer, "contact_z_mm")]
        {
            let c = lines(chart, &input);
            assert_eq!(c.series.len(), 1, "{}", chart.name());
            let pts = &c.series[0].points;
            let (first, last) = (pts[0], *pts.last().unwrap());
            assert_eq!((first.0, last.0), (r.min, r.max), "{name} {}", chart.name());
            for (x, y) in [first, last] {
                let want = at(&rd, column, 0.0, x);
                assert!((y - want).abs() < 1e-6, "{name} {} at rack {x}: {y} vs the reference {want}", chart.name());
            }
            // The curve moves: steering changes each (fsae-front's scrub radius least, by 0.12 mm).
            let span = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max) - pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            assert!(span > 0.05, "{name} {}: span {span}", chart.name());
        }
    }
}

/// The swing arms and the instant centres' heights against travel: the ends are the reference's;
/// road-front's front view passes through parallel arms, and the pose with a swing arm of 2.8 km
/// is left out of the curve (a gap, said in the subtitle), the rest drawn. Seen failing with the
/// cap at 1e9 (nothing left out: the spike drawn).
#[test]
fn swing_arm_and_instant_centre_charts_match_the_reference() {
    for name in ["fsae-front", "fsae-rear", "road-front"] {
        let input = input(name);
        let (design, _) = load(&root().join(format!("designs/{name}.yaml")));
        let rd = to_ref(&design);
        let (droop, bump) = (-design.travel.droop, design.travel.bump);
        for (chart, columns) in [
            (Chart::SwingArmFront, &["fvsa_mm"][..]),
            (Chart::SwingArmSide, &["svsa_mm"][..]),
            (Chart::IcHeight, &["fv_ic_z_mm", "sv_ic_z_mm"][..]),
        ] {
            let c = lines(chart, &input);
            assert_eq!(c.series.len(), columns.len(), "{name} {}", chart.name());
            for (s, column) in c.series.iter().zip(columns) {
                for p in s.points.iter().filter(|p| p.0 == droop || p.0 == bump).filter(|p| p.1.is_finite()) {
                    let want = at(&rd, column, p.0, 0.0);
                    assert!((p.1 - want).abs() <= 1e-6 * want.abs().max(1.0), "{name} {column} at {}: {} vs {want}", p.0, p.1);
                }
                let finite = s.points.iter().filter(|p| p.1.is_finite()).count();
                // road-front's front view leaves out 8 of 61 poses, 20 mm of travel round the pole.
                assert!(finite * 5 >= s.points.len() * 4, "{name} {column}: {finite} of {} drawn", s.points.len());
            }
        }
        let c = lines(Chart::SwingArmFront, &input);
        let cut = c.series[0].points.iter().filter(|p| !p.1.is_finite()).count();
        assert_eq!(cut > 0, c.subtitle.contains("not drawn"), "{name}: {}", c.subtitle);
        assert_eq!(cut > 0, name == "road-front", "{name}: {cut} poses left out");
        let drawn: Vec<f64> = c.series[0].points.iter().map(|p| p.1).filter(|v| v.is_finite()).collect();
        assert!(drawn.iter().all(|&v| v < 100_000.0), "{name}: {drawn:?}");
    }
    // Anti-lift (road-front gives vehicle.drive_front_fraction): its ends are the reference's.
    let input = input("road-front");
    let (design, _) = load(&root().join("designs/road-front.yaml"));
    let rd = to_ref(&design);
    let pts = &lines(Chart::AntiLift, &input).series[0].points;
    for p in [pts[0], *pts.last().unwrap()] {
        let want = at(&rd, "anti_lift_pct", p.0, 0.0);
        assert!((p.1 - want).abs() < 1e-6 * want.abs().max(1.0), "anti-lift at {}: {} vs {want}", p.0, p.1);
    }
    assert!(Chart::AntiLift.not_applicable(&load(&root().join("designs/fsae-front.yaml")).0).is_some());
}

pub(crate) fn section<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<section id=\"{id}\"")).unwrap_or_else(|| panic!("no section {id}"));
    let end = html[start..].find("</section>").unwrap() + start;
    &html[start..end]
}

/// The cells of the table row whose first cell is `label`, tags stripped.
pub(crate) fn row_cells(html: &str, label: &str) -> Vec<String> {
    let row = html.split("<tr>").find(|r| r.starts_with(&format!("<td>{label}</td>"))).unwrap_or_else(|| panic!("no row {label}"));
    row.split("<td").skip(1).map(|c| html_text(c[c.find('>').unwrap() + 1..].split("</td>").next().unwrap())).collect()
}
