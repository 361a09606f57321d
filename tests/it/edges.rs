//! Poses at the edges of the reachable range, and the `surface` command's own code path, against
//! the independent Newton solver (tests/it/reference.rs).
//!
//! At an edge the linkage is close to a singular configuration: the derivative columns grow
//! without bound and a central difference would step outside the range, so the gains are checked
//! against one-sided differences of the solver's poses, taken towards the inside.

use crate::reference::{self, RefDesign};
use crate::support::{bundled_designs, bundled_linkages, load, to_ref, wishbone};
use wishbone::columns::Kind;
use wishbone::sweep::Sweep;
use wishbone::Corner;

/// How far inside the reference's edge the poses are taken, mm: close enough that the gains are
/// well above their mid-range values, far enough that both solvers converge to round-off.
const INSIDE: [f64; 2] = [5.0, 2.0];

/// Closer still. It was known wrong with finite differences: the library's gains are fourth-order differences in λ with a
/// fixed step of 1e-4 rad, which near an edge (where λ turns, so that its distance to the edge
/// goes as the square of the travel's) fall back to one-sided stencils reaching across the
/// square-root singularity: fsae-front at rack −20, 0.25 mm inside the droop edge, has camber
/// gain −1.23551 deg/mm against −1.26344 from both the reference's implicit derivative and its
/// one-sided difference (2.2 %); 1 mm inside, 0.5 %; 0.01 mm inside, 3.5 % (2 mm inside, 3e-5, passes).
/// The exact derivatives (src/kinematics/velocity.rs) fixed it.
const CLOSER: [f64; 3] = [1.0, 0.25, 0.01];

/// The error of `ours` against `theirs` under the agreement rules (SPEC: positions and angles to
/// 1e-6, derivative columns to 1e-4 relative, directions to 1e-9), and whether it is within them.
fn agreement(name: &str, kind: Option<Kind>, ours: f64, theirs: f64) -> (f64, bool) {
    let derivative = matches!(kind, Some(Kind::Derivative))
        || (kind.is_none() && (name.contains("per_mm") || name.contains("pct") || name == "roll_center_z_mm"));
    if derivative {
        let e = (ours - theirs).abs() / theirs.abs().max(1e-3);
        (e, e <= 1e-4)
    } else if matches!(kind, Some(Kind::Direction)) || name.starts_with("spin_axis") {
        let e = (ours - theirs).abs();
        (e, e <= 1e-9)
    } else if name == "rho_deg" {
        let e = ((ours - theirs + 180.0).rem_euclid(360.0) - 180.0).abs();
        (e, e <= 1e-6)
    } else {
        // A position beyond a metre (the geometric roll centre of nearly parallel arms, 239 m
        // below road-front's wheel 1 mm from its droop edge) is an ill-conditioned intersection:
        // 1e-6 mm of it is 4e-12 relative, so such positions are held to 1e-9 relative instead.
        let e = (ours - theirs).abs();
        (e, e <= 1e-6 * (theirs.abs() / 1e3).max(1.0))
    }
}

/// Every column of the library's sweep at (travel, rack) against the reference there.
fn check_pose(label: &str, corner: &Corner, r: &RefDesign, travel: f64, rack: f64, worst: &mut f64) {
    let sweep = Sweep::run(corner, &[travel], &[rack]).unwrap_or_else(|e| panic!("{label}: the library cannot reach it: {e}"));
    let m = &sweep.rows[0];
    let q = reference::quantities(r, travel, rack).unwrap_or_else(|| panic!("{label}: the reference cannot reach it"));
    for c in sweep.columns.iter().filter(|c| !crate::packaging::COLUMNS.contains(&c.name)) {
        let (ours, theirs) = match (c.value(m), q.get(c.name)) {
            (Some(o), Some(&t)) => (o, t),
            // Ackermann needs the other wheel's pose at the opposite rack: near a rack edge
            // neither solver has it.
            (None, None) if c.name.starts_with("ackermann") => continue,
            // Within a millimetre of a travel edge the reference's continuation gives up short of
            // the library's edge (see `travel_edges`), so the other wheel at −rack may be beyond it.
            (Some(_), None) if c.name.starts_with("ackermann") && label.contains("mm inside the edge) rack") => continue,
            (o, t) => panic!("{label}: {} missing (library {o:?}, reference {t:?})", c.name),
        };
        let (err, ok) = agreement(c.name, Some(c.kind), ours, theirs);
        assert!(ok, "{label}: {}: closed form {ours}, Newton {theirs} (error {err:e})", c.name);
        if c.kind == Kind::Derivative {
            *worst = worst.max(err);
        }
    }
}

/// A one-sided difference against the library's value: relative 1e-4, of at least 1e-2 deg/mm
/// (a small bump steer near a fold is a difference of nearly equal values).
fn check_rate(label: &str, what: &str, ours: f64, fd: f64) {
    let e = (ours - fd).abs() / fd.abs().max(1e-2);
    assert!(e <= 1e-4, "{label}: {what}: closed form {ours}, one-sided difference {fd} (error {e:e})");
}

fn travel_edges(inside_by: &[f64]) {
    let mut poses = 0;
    let mut worst = 0.0f64;
    let mut steepest = 0.0f64;
    let (mut differenced, mut unchecked) = (0, 0);
    for (path, design, corner) in bundled_linkages() {
        let r = to_ref(&design);
        let racks = match design.rack {
            Some(rk) => vec![rk.min * 2.0 / 3.0, 0.0, rk.max * 2.0 / 3.0],
            None => vec![0.0],
        };
        for rack in racks {
            let slice = corner.at_rack(rack).unwrap();
            let (tmin, tmax) = slice.travel_range();
            for dir in [-1.0, 1.0] {
                let (edge, _) = reference::travel_edge(&r, rack, dir, 1e-6).expect("an edge");
                let ours = if dir < 0.0 { tmin } else { tmax };
                // The library's reachable range ends where the linkage's does. Where the travel
                // itself turns (a fold: the knuckle moves as the square root of the travel left),
                // the reference's continuation gives up a little early, its branch guard refusing
                // the large moves of tiny steps (fsae-front, rack −20, bump: 0.47 mm): so the
                // library's edge may lie up to 1 mm beyond, never short of it.
                let beyond = dir * (ours - edge);
                assert!((-1e-3..=1.0).contains(&beyond), "{}: rack {rack}: travel edge {ours} vs Newton {edge}", path.display());
                for &inside in inside_by {
                    let travel = edge - dir * inside;
                    let label = format!("{} travel {travel} ({inside} mm inside the edge) rack {rack}", path.display());
                    check_pose(&label, &corner, &r, travel, rack, &mut worst);
                    let p = reference::solve_pose(&r, travel, rack).unwrap();
                    let row = &Sweep::run(&corner, &[travel], &[rack]).unwrap().rows[0];
                    let col = |n: &str| wishbone::columns::by_name(n).unwrap().value(row).unwrap();
                    let h = inside / 100.0;
                    let cg = reference::fd_travel_one_sided(&r, &p, h, -dir, reference::pose_camber_deg);
                    let bs = reference::fd_travel_one_sided(&r, &p, h, -dir, reference::pose_toe_deg);
                    poses += 1;
                    let (Some(cg), Some(bs)) = (cg, bs) else {
                        // Within 1 mm of a fold the reference's continuation may refuse the tiny
                        // steps of its own difference (its branch guard): the columns were still
                        // checked against its implicit derivatives above.
                        assert!(inside < 1.0, "{label}: the reference has no one-sided difference");
                        unchecked += 1;
                        eprintln!("{label}: no one-sided difference from the reference (checked against its implicit derivatives only)");
                        continue;
                    };
                    check_rate(&label, "camber gain", col("camber_gain_deg_per_mm"), cg);
                    check_rate(&label, "bump steer", col("bump_steer_deg_per_mm"), bs);
                    differenced += 1;
                    steepest = steepest.max(cg.abs());
                }
            }
        }
    }
    eprintln!(
        "{poses} edge poses ({differenced} also against one-sided differences, {unchecked} without); worst derivative-column error {worst:e}; steepest camber gain {steepest} deg/mm"
    );
    assert!(2 * differenced >= poses, "only {differenced} of {poses} poses had the reference's one-sided difference");
    assert!(poses >= inside_by.len() * 2 * (3 + 1 + 3), "{poses}");
    // Near an edge the gains are large: the poses really are where the linkage stiffens.
    assert!(steepest > 0.2, "steepest camber gain {steepest} deg/mm: not near a singular edge");
}

#[test]
fn poses_at_the_travel_edges_match_the_reference() {
    travel_edges(&INSIDE);
}

#[test]
fn poses_at_the_travel_edges_match_the_reference_closer() {
    travel_edges(&CLOSER);
}

/// The rack edges at droop, design and bump: the library's reachable rack range at a travel (the
/// racks `wishbone sweep --travel T --rack R` accepts) against the Newton edge at that travel, and
/// poses just inside it against the reference. Where the tie rod reaches further at bump or droop
/// than at the design's λ, the library follows it (it used to stop at the design λ's reach, so a
/// pose the linkage reaches was refused; this test then allowed 2 mm at travel 0 only).
#[test]
fn poses_at_the_rack_edges_match_the_reference() {
    let mut poses = 0;
    let mut beyond_design_reach = 0;
    let mut worst = 0.0f64;
    for (path, design, corner) in bundled_linkages() {
        if design.rack.is_none() {
            continue;
        }
        let r = to_ref(&design);
        let (t0, t1) = (-design.travel.droop, design.travel.bump);
        let lambda0 = corner.design_pose().lambda;
        let at_design = corner.rack_range_at(lambda0).unwrap();
        for travel in [t0, 0.0, t1] {
            let (rmin, rmax) = corner.rack_range_at_travel(travel).unwrap();
            for dir in [-1.0, 1.0] {
                let (edge, _) = reference::rack_edge(&r, travel, dir, 1e-7).expect("an edge");
                let ours = if dir < 0.0 { rmin } else { rmax };
                eprintln!("{}: travel {travel}: rack edge {ours} (library) vs {edge} (Newton continuation)", path.display());
                // The reference's continuation in rack stops a little short of a fold (its Newton
                // steps from the last pose fail there), so its edge bounds the library's from inside;
                // at the library's edge itself the reference, solving afresh, has the pose. (Beyond
                // it the reference may still converge, onto the tie rod's other assembly branch: on
                // road-front at travel 80 the wheel is then steered 150°; the library keeps to the
                // design's branches.)
                let label = format!("{} travel {travel}", path.display());
                assert!(dir * (ours - edge) > -1e-6 && (ours - edge).abs() < 0.2, "{label}: rack edge {ours} vs Newton {edge}");
                assert!(
                    reference::solve_pose(&r, travel, ours - dir * 1e-6).is_some(),
                    "{label}: the reference has no pose at the library's edge {ours}"
                );
                if dir * (ours - if dir < 0.0 { at_design.0 } else { at_design.1 }) > 0.5 {
                    beyond_design_reach += 1;
                }
                for inside in INSIDE {
                    let rack = ours - dir * inside;
                    let label = format!("{} travel {travel} rack {rack} ({inside} mm inside the edge)", path.display());
                    check_pose(&label, &corner, &r, travel, rack, &mut worst);
                    let p = reference::solve_pose(&r, travel, rack).unwrap();
                    let row = &Sweep::run(&corner, &[travel], &[rack]).unwrap().rows[0];
                    let ratio = wishbone::columns::by_name("steer_ratio_deg_per_mm").unwrap().value(row).unwrap();
                    let fd = -reference::fd_rack_one_sided(&r, &p, inside / 20.0, -dir, reference::pose_toe_deg).unwrap();
                    check_rate(&label, "steer ratio", ratio, fd);
                    poses += 1;
                }
            }
        }
    }
    eprintln!("{poses} rack-edge poses ({beyond_design_reach} edges beyond the design λ's reach); worst derivative-column error {worst:e}");
    assert!(poses >= 2 * 2 * 3, "{poses}");
    assert!(
        beyond_design_reach > 0,
        "no bundled design reaches further in rack at bump or droop than at the design λ: the test shows nothing new"
    );
}

/// `wishbone surface` (its own path: λ in, a grid of poses out) against the reference at every
/// grid point, including λ close to both ends of the reachable range.
#[test]
fn surface_command_matches_the_reference() {
    let mut points = 0;
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let r = to_ref(&design);
        // λ of the poses 1 mm and 0.05 mm inside both travel edges at rack 0, and the design's;
        // at other racks λ well inside. (λ beyond where the travel turns back, near the ends of
        // the λ range, has the travel of another pose: a reference solved by travel cannot check
        // it; at another rack that point moves, so the edge λ of rack 0 is checked at rack 0.)
        let (tmin, tmax) = corner.at_rack(0.0).unwrap().travel_range();
        let lambda_at = |t: f64| corner.pose_at_travel(t, 0.0).unwrap().lambda.to_degrees();
        let list = |ts: &[f64]| ts.iter().map(|&t| lambda_at(t).to_string()).collect::<Vec<_>>().join(",");
        let mut runs = vec![(list(&[tmin + 0.05, tmin + 1.0, 0.0, tmax - 1.0, tmax - 0.05]), "0")];
        if design.rack.is_some() {
            runs.push((list(&[tmin + 30.0, -10.0, 0.0, 10.0, tmax - 30.0]), "-10,10"));
        }
        let rel = format!("designs/{}", path.file_name().unwrap().to_string_lossy());
        for (lambdas, racks) in runs {
            let out = wishbone(&["surface", &rel, "--lambda", &lambdas, "--rack", racks, "--format", "json"]);
            assert_eq!(out.status.code(), Some(0), "{}", crate::support::stderr(&out));
            let rows: Vec<serde_json::Map<String, serde_json::Value>> = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(rows.len(), 5 * racks.split(',').count());
            for row in &rows {
                let num = |k: &str| row[k].as_f64().unwrap_or_else(|| panic!("{k} is not a number: {}", row[k]));
                let (travel, rack) = (num("travel_mm"), num("rack_mm"));
                let label = format!("{} surface λ {} rack {rack}", path.display(), num("lambda_deg"));
                let q = reference::quantities(&r, travel, rack)
                    .unwrap_or_else(|| panic!("{label}: the reference cannot reach travel {travel}"));
                let mut compared = 0;
                for (name, v) in row {
                    let Some(&theirs) = q.get(name.as_str()) else { panic!("{label}: the reference lacks {name}") };
                    let kind = wishbone::columns::by_name(name).map(|c| c.kind);
                    let (err, ok) = agreement(name, kind, v.as_f64().unwrap(), theirs);
                    assert!(ok, "{label}: {name}: surface {v}, Newton {theirs} (error {err:e})");
                    compared += 1;
                }
                assert!(compared >= 15, "{label}: {compared} columns");
                points += 1;
            }
        }
    }
    assert!(points >= 5 * 3 + 10 * 2, "{points}");
}

/// At a dead centre, where `A² + B² = C²` and the seed's equation has its double root, the solver
/// gives that root θ* = atan2(B, A) + π to rounding, on both branches, for C a few ulps either side
/// of √(A² + B²): the residual `A cos θ + B sin θ + C` within a few ulps of C (about 1e-16 here; it
/// is quadratic in the angle's error, so the former bound of 1e-7 let through a root 5e-4 rad off),
/// and the angle within √(4ε) (the roots' rounding-level split, 3e-8) of θ*.
#[test]
fn a_dead_centre_is_its_double_root_to_rounding() {
    use wishbone::math::trig::{angle_diff, solve};
    let mut tried = 0;
    for (a, b) in [(0.1_f64, 0.7_f64), (3.0, -4.0), (-250.0, 31.0), (1e-3, 2e-3)] {
        let r = (a * a + b * b).sqrt();
        let double = b.atan2(a) + std::f64::consts::PI;
        for ulps in [-2.0, -1.0, 0.0, 1.0, 2.0] {
            let c = r * (1.0 + ulps * f64::EPSILON);
            for sigma in [1.0, -1.0] {
                let Some(t) = solve(a, b, c, sigma) else {
                    assert!(ulps >= 2.0, "({a}, {b}, {c}) σ {sigma}: C {ulps} ulps from the dead centre has no root");
                    continue;
                };
                let residual = (a * t.cos() + b * t.sin() + c).abs();
                assert!(residual <= 8.0 * f64::EPSILON * c.abs(), "({a}, {b}, {c}) σ {sigma}: residual {residual:e}");
                let off = angle_diff(t, double).abs();
                assert!(off <= 4.0 * f64::EPSILON.sqrt(), "({a}, {b}, {c}) σ {sigma}: θ {t} is {off:e} rad from the double root {double}");
                tried += 1;
            }
        }
    }
    assert!(tried >= 32, "{tried}");
}

/// Near C = A one of the two forms of the root, (−B + σ√D)/(C − A), divides a cancellation by a
/// vanishing denominator; near C = −A the other, (A + C)/(−B − σ√D), does. Taking the form with
/// the larger denominator keeps both branches' residuals at rounding there (cargo mutants: the
/// choice reversed passed every other test).
#[test]
fn roots_keep_their_precision_where_a_denominator_vanishes() {
    use wishbone::math::trig::solve;
    let mut worst = 0.0f64;
    for (a, b) in [(1.0_f64, 0.5_f64), (-2.0, 3.0), (250.0, -40.0), (0.3, -0.01)] {
        for delta in [0.0, 1e-14, 1e-12, 1e-10, 1e-8, -1e-12] {
            for c in [a * (1.0 + delta), -a * (1.0 + delta)] {
                for sigma in [1.0, -1.0] {
                    let t = solve(a, b, c, sigma).unwrap_or_else(|| panic!("({a}, {b}, {c}) σ {sigma}: no root"));
                    let scale = a.abs() + b.abs() + c.abs();
                    let residual = (a * t.cos() + b * t.sin() + c).abs() / scale;
                    assert!(residual <= 8.0 * f64::EPSILON, "({a}, {b}, {c}) σ {sigma}: θ {t}, relative residual {residual:e}");
                    worst = worst.max(residual);
                }
            }
        }
    }
    eprintln!("worst relative residual {worst:e}");
}
