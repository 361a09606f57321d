//! Property tests over randomly perturbed hardpoints, and hand-checked cases with known answers.

use crate::support::{parse, sample_yaml};
use proptest::prelude::*;
use wishbone::design::Design;
use wishbone::math::{Point3, Real};
use wishbone::{Corner, Pose};

/// The sample design with every hardpoint coordinate moved by `d[i]` mm.
fn perturbed(d: &[Real; 24]) -> String {
    let mut yaml = String::new();
    let names = ["upper_front", "upper_rear", "upper_ball", "lower_front", "lower_rear", "lower_ball", "tie_rod_inner", "tie_rod_outer"];
    for line in sample_yaml().lines() {
        let t = line.trim_start();
        match names.iter().position(|n| t.starts_with(&format!("{n}:"))) {
            Some(i) => {
                let inner = &t[t.find('[').unwrap() + 1..t.find(']').unwrap()];
                let v: Vec<Real> = inner.split(',').map(|x| x.trim().parse().unwrap()).collect();
                yaml.push_str(&format!("  {}: [{}, {}, {}]\n", names[i], v[0] + d[3 * i], v[1] + d[3 * i + 1], v[2] + d[3 * i + 2]));
            }
            None => {
                yaml.push_str(line);
                yaml.push('\n');
            }
        }
    }
    yaml
}

/// The constant distances of the linkage: both legs of each arm, the kingpin, the tie rod and the
/// knuckle's internal distances (ball joints, tie-rod joint, wheel centre).
fn lengths(d: &Design, p: &Pose) -> Vec<Real> {
    let h = &d.hardpoints;
    let dist = |a: Point3, b: Point3| (a - b).norm();
    let knuckle = [p.upper_ball, p.lower_ball, p.tie_rod_outer, p.wheel_center];
    let mut v = vec![
        dist(h.upper_front, p.upper_ball),
        dist(h.upper_rear, p.upper_ball),
        dist(h.lower_front, p.lower_ball),
        dist(h.lower_rear, p.lower_ball),
        dist(p.tie_rod_inner, p.tie_rod_outer),
    ];
    for i in 0..knuckle.len() {
        for j in i + 1..knuckle.len() {
            v.push(dist(knuckle[i], knuckle[j]));
        }
    }
    v
}

fn check_lengths(design: &Design, corner: &Corner, p: &Pose) -> Result<(), TestCaseError> {
    let l0 = lengths(design, corner.design_pose());
    let l = lengths(design, p);
    for (i, (a, b)) in l0.iter().zip(&l).enumerate() {
        prop_assert!((a - b).abs() <= 1e-9, "length {i} changed by {:e} mm at λ {} rack {}", a - b, p.lambda, p.rack);
    }
    prop_assert!((p.spin_axis.norm() - 1.0).abs() < 1e-12);
    Ok(())
}

proptest! {
    // A perturbed design that does not parse or assemble is a reject (`prop_assume!`), not a
    // silent pass: proptest counts rejects and fails the test when they pass `max_global_rejects`.
    // Perturbations of ±15 mm leave the sample assembling nearly always (measured: none of 500
    // rejected, `perturbations_mostly_assemble` below); a quarter of the cases is the bound.
    #![proptest_config(ProptestConfig { cases: 96, max_global_rejects: 24, ..ProptestConfig::default() })]

    /// Link lengths hold to 1e-9 mm at every reachable pose, over the whole reachable λ range.
    #[test]
    fn link_lengths_hold_at_every_reachable_pose(
        d in prop::array::uniform24(-15.0..15.0f64),
        fl in prop::collection::vec(0.0..=1.0f64, 6),
        fr in prop::collection::vec(0.0..=1.0f64, 6),
    ) {
        let yaml = perturbed(&d);
        let design = Design::parse(&yaml, "perturbed.yaml");
        prop_assume!(design.is_ok(), "does not parse: {}", design.unwrap_err());
        let design = design.unwrap();
        let corner = Corner::new(&design);
        prop_assume!(corner.is_ok(), "does not assemble: {}", corner.unwrap_err());
        let corner = corner.unwrap();
        let (rmin, rmax) = corner.rack_range_at(corner.design_pose().lambda).unwrap();
        for (a, b) in fl.iter().zip(&fr) {
            let rack = rmin + (rmax - rmin) * b;
            // Every rack of the range at the design λ reaches that λ, so a λ range exists.
            let range = corner.lambda_range(rack);
            prop_assert!(range.is_some(), "no λ range at rack {rack} of {rmin} … {rmax}");
            let (lo, hi) = range.unwrap();
            let lambda = lo + (hi - lo) * a;
            let pose = corner.pose(lambda, rack).unwrap();
            check_lengths(&design, &corner, &pose)?;
            // By travel, too.
            let slice = corner.at_rack(rack).unwrap();
            let (tmin, tmax) = slice.travel_range();
            let t = tmin + (tmax - tmin) * a;
            let pose = slice.pose_at_travel(t).unwrap();
            prop_assert!((pose.wheel_center.z - corner.design_wheel_z() - t).abs() < 1e-9);
            check_lengths(&design, &corner, &pose)?;
        }
    }
}

/// The reject bound above is meaningful only if rejects are rare: count them over a fixed,
/// deterministic set of perturbations of the same size.
#[test]
fn perturbations_mostly_assemble() {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as Real / (1u64 << 53) as Real * 30.0 - 15.0
    };
    let (mut rejected, n) = (0, 500);
    for _ in 0..n {
        let d: [Real; 24] = std::array::from_fn(|_| next());
        let ok = Design::parse(&perturbed(&d), "perturbed.yaml").ok().is_some_and(|design| Corner::new(&design).is_ok());
        rejected += (!ok) as usize;
    }
    assert!(rejected * 8 <= n, "{rejected} of {n} perturbed designs do not assemble: the property test's 24-reject bound would fail");
}

fn parallelogram(camber: Real, toe: Real) -> String {
    format!(
        "name: parallelogram\naxle: front\nhardpoints:\n  upper_front: [100, 250, 300]\n  upper_rear: [-100, 250, 300]\n  upper_ball: [0, 550, 300]\n  lower_front: [100, 250, 100]\n  lower_rear: [-100, 250, 100]\n  lower_ball: [0, 550, 100]\n  tie_rod_inner: [-80, 250, 200]\n  tie_rod_outer: [-80, 550, 200]\nwheel:\n  center: [0, 600, 200]\n  radius: 200\n  width: 150\n  camber_deg: {camber}\n  toe_deg: {toe}\ntravel: {{ bump: 50, droop: 50 }}\nrack: {{ travel: [-20, 20] }}\n"
    )
}

/// Equal, parallel arms with a vertical kingpin and a parallel tie rod: the knuckle only
/// translates, so camber, toe, caster and KPI never change and the gains are zero.
#[test]
fn equal_parallel_arms_keep_the_wheel_upright() {
    let (_, corner) = parse(&parallelogram(-1.0, 0.2));
    let m0 = corner.metrics_at(0.0, 0.0).unwrap();
    for t in [-50.0, -20.0, 0.0, 13.0, 50.0] {
        let m = corner.metrics_at(t, 0.0).unwrap();
        assert!((m.camber_deg + 1.0).abs() < 1e-9, "camber {}", m.camber_deg);
        assert!((m.toe_deg - 0.2).abs() < 1e-9, "toe {}", m.toe_deg);
        assert!(m.caster_deg.abs() < 1e-9 && m.kpi_deg.abs() < 1e-9);
        assert!(m.camber_gain_deg_per_mm.abs() < 1e-9 && m.bump_steer_deg_per_mm.abs() < 1e-9);
        // The arms swing on 300 mm circles: W_y follows the circle; τ = λ.
        assert!((m.lambda_deg - m.tau_deg).abs() < 1e-9);
        let l = m.lambda_deg.to_radians();
        assert!((m.wheel_center.y - (250.0 + 300.0 * l.cos() + 50.0)).abs() < 1e-9);
        // The knuckle only translates, so the ground geometry is the design's.
        assert!((m.trail_mm - m0.trail_mm).abs() < 1e-9 && (m.scrub_radius_mm - m0.scrub_radius_mm).abs() < 1e-9);
    }
}

/// A vertical kingpin has zero caster and KPI; scrub and the kingpin offset are then the wheel's
/// lateral distances from the axis.
#[test]
fn vertical_kingpin_has_zero_caster_and_kpi() {
    let (_, corner) = parse(&parallelogram(0.0, 0.0));
    let m = corner.metrics_at(0.0, 0.0).unwrap();
    assert!(m.caster_deg.abs() < 1e-12 && m.kpi_deg.abs() < 1e-12);
    assert!((m.kingpin_offset_wc_mm - 50.0).abs() < 1e-9, "offset {}", m.kingpin_offset_wc_mm);
    assert!((m.scrub_radius_mm - 50.0).abs() < 1e-9, "scrub {}", m.scrub_radius_mm);
    assert!((m.contact.z - 0.0).abs() < 1e-9 && (m.contact.y - 600.0).abs() < 1e-9);
    // Horizontal parallel arms: both roll-centre estimates at the ground.
    assert!(m.roll_center_z_mm.abs() < 1e-6 && m.roll_center_geometric_z_mm.abs() < 1e-9);
}

/// Steering a vertical kingpin turns the wheel about it: the wheel centre stays on a circle about
/// the axis and W_z does not change with the rack.
#[test]
fn steering_a_vertical_kingpin_turns_about_it() {
    let (_, corner) = parse(&parallelogram(0.0, 0.0));
    let p0 = *corner.design_pose();
    for rack in [-15.0, -5.0, 5.0, 15.0] {
        let p = corner.pose(p0.lambda, rack).unwrap();
        assert!((p.wheel_center.z - p0.wheel_center.z).abs() < 1e-9);
        let r = |w: Point3| ((w.x - 0.0).powi(2) + (w.y - 550.0).powi(2)).sqrt();
        assert!((r(p.wheel_center) - 50.0).abs() < 1e-9);
        let m = corner.metrics(&p);
        assert!(m.camber_deg.abs() < 1e-9);
        // Rack outboard pushes the arm (behind the axis) outward: the wheel turns right.
        assert!(m.steer_deg * rack < 0.0, "steer {} at rack {rack}", m.steer_deg);
    }
}

/// The closed form's own symmetry: λ → pose → λ is the identity, and the design pose is exact.
#[test]
fn design_pose_reproduces_the_hardpoints() {
    for path in crate::support::bundled_designs() {
        let (design, corner) = crate::support::load(&path);
        let p = corner.pose_at_travel(0.0, 0.0).unwrap();
        let h = &design.hardpoints;
        for (a, b) in [
            (p.upper_ball, h.upper_ball),
            (p.lower_ball, h.lower_ball),
            (p.tie_rod_outer, h.tie_rod_outer),
            (p.wheel_center, design.wheel.center),
        ] {
            assert!((a - b).norm() < 1e-9, "{}: {a} vs {b}", path.display());
        }
        let m = corner.metrics(&p);
        assert!((m.camber_deg - design.wheel.camber_deg).abs() < 1e-9);
        assert!((m.toe_deg - design.wheel.toe_deg).abs() < 1e-9);
        assert_eq!(m.travel_mm, 0.0);
    }
}

/// A steered sweep takes Ackermann's partner wheels (rack 0 and −rack at each travel) and its
/// rows' own λ from one table solved up front, where `metrics_at` solves each pose alone: both
/// must give the same numbers to the bit, in memory and streamed, whether −rack is one of the
/// sweep's racks (−8, 8) or not (−3, 5), and at rack 0 (the limit). Fails when a partner is taken
/// at the wrong rack or travel, or a row's λ from the wrong slice.
#[test]
fn a_steered_sweep_gives_metrics_at_to_the_bit() {
    use wishbone::sweep::{SweepStream, Table};
    for path in crate::support::bundled_designs() {
        let (_, corner) = crate::support::load(&path);
        if corner.axle != wishbone::design::Axle::Front || corner.vehicle.is_none() {
            continue;
        }
        let (travels, racks) = ([-20.0, -7.5, 0.0, 3.25, 15.0], [-8.0, -3.0, 0.0, 5.0, 8.0]);
        let sweep = wishbone::Sweep::run(&corner, &travels, &racks).unwrap();
        let stream = SweepStream::new(&corner, &travels, &racks).unwrap();
        assert_eq!(stream.len(), travels.len() * racks.len());
        let mut streamed = Vec::new();
        for (i, m) in sweep.rows.iter().enumerate() {
            let (r, t) = (racks[i / travels.len()], travels[i % travels.len()]);
            let alone = corner.metrics_at(t, r).unwrap();
            streamed.clear();
            stream.row(i, &mut streamed);
            for (c, s) in sweep.columns.iter().zip(&streamed) {
                let bits = |v: Option<Real>| v.map(Real::to_bits);
                let want = bits(c.value(&alone));
                assert_eq!(bits(c.value(m)), want, "{}: {} at travel {t}, rack {r}", path.display(), c.name);
                assert_eq!(bits(*s), want, "{} streamed: {} at travel {t}, rack {r}", path.display(), c.name);
            }
            assert!(r == 0.0 || m.ackermann_pct.is_some_and(Real::is_finite), "{}: rack {r}", path.display());
        }
    }
}
