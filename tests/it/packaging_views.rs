//! Packaging seen (docs/packaging.md, "Seen"): the closest pairs the pictures mark are their
//! value apart, that value the clearance's, and lie on the surfaces of the parts they name; the report's heat maps agree
//! with `wishbone clearance`; a design without a `packaging` section draws as before; one with it
//! draws the wheel solid where the wheel solid is.

use crate::render::{design, renderer};
use crate::support::{load, root, stdout, wishbone};
use wishbone::kinematics::packaging::distance::RING_TOLERANCE;
use wishbone::kinematics::packaging::{worst_over, Domain, Solids, CAPSULES};
use wishbone::math::{Point3, Real, Vector3};
use wishbone::plot::clearance::{heat_map, ClearanceGrid, Which};
use wishbone::scene::packaging::{Mark, HIGHLIGHT, TYRE_SOLID};
use wishbone::scene::{Camera, PartKind, Scene, SceneOptions, View};
use wishbone::Pose;

/// The wheel solid's signed distance, written again here: cylindrical coordinates by a cross
/// product, the meridian rectangle by clamping (inside: the nearest side).
fn ring_distance(solids: &Solids, pose: &Pose, p: Point3) -> Real {
    let r = solids.ring(pose);
    let a = r.axis.into_inner();
    let v = p - r.center;
    let (z, rho) = (v.dot(&a), a.cross(&v).norm());
    let (cr, cz) = (rho.clamp(r.inner, r.outer), z.clamp(-r.half_width, r.half_width));
    if cr == rho && cz == z {
        -[rho - r.inner, r.outer - rho, z + r.half_width, r.half_width - z].into_iter().fold(Real::INFINITY, Real::min)
    } else {
        (rho - cr).hypot(z - cz)
    }
}

fn point_segment(p: Point3, a: Point3, b: Point3) -> Real {
    let e = b - a;
    let t = ((p - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
    (p - (a + e * t)).norm()
}

/// How far `p` is off the surface of the part `name` (a capsule or a joint's sphere) at `pose`.
fn off_part(solids: &Solids, pose: &Pose, name: &str, p: Point3) -> Real {
    let parts = solids.parts(pose);
    if let Some(i) = CAPSULES.iter().position(|c| *c == name) {
        let c = parts.capsules[i].unwrap_or_else(|| panic!("{name} is not drawn"));
        return (point_segment(p, c.a, c.b) - c.radius).abs();
    }
    let (_, s) = parts.spheres().iter().find(|(k, _)| *k == name).unwrap_or_else(|| panic!("no part {name}"));
    ((p - s.center).norm() - s.radius).abs()
}

fn packaged(file: &str) -> (wishbone::Design, wishbone::Corner, Solids) {
    let (d, c) = load(&root().join(file));
    let s = c.packaging.expect("a packaging section");
    (d, c, s)
}

/// Over poses spread across the domain and at the worst of each clearance: the marked pair is
/// the clearance's (same parts; the same value, a capsule's refined within the search's
/// tolerance below it), its two points are |value| apart to 1e-6 mm and each lies on its part's
/// surface; where the parts are apart, the part's point is
/// the clearance from the wheel solid (it is the part's nearest point, not any point of it).
#[test]
fn the_marked_points_are_the_clearance_apart_on_the_named_parts() {
    let mut checked = 0;
    for file in ["designs/fsae-front.yaml", "tests/data/packaging-front.yaml"] {
        let (d, c, solids) = packaged(file);
        let domain = Domain::of(&d);
        let worst = worst_over(&c, &solids, &domain).unwrap();
        let mut poses = vec![(worst.wheel.travel, worst.wheel.rack), (worst.link.travel, worst.link.rack)];
        for i in 0..7 {
            for j in 0..7 {
                let f = |k: usize, (a, b): (Real, Real)| a + (b - a) * k as Real / 6.0;
                poses.push((f(i, domain.travel), f(j, domain.rack)));
            }
        }
        for (t, r) in poses {
            let pose = c.pose_at_travel(t, r).unwrap();
            let want = solids.clearance(&pose);
            let got = solids.closest_pairs(&pose);
            let at = format!("{file} at travel {t}, rack {r}");
            // The wheel: the solid and the part `clearance` names, at its value (a capsule's
            // refined: at most the search's tolerance below it).
            let v = got.wheel.value_mm;
            assert!(v <= want.wheel_mm && v >= want.wheel_mm - RING_TOLERANCE, "{at}: {v} vs clearance {}", want.wheel_mm);
            if !CAPSULES.contains(&want.wheel_part) {
                assert_eq!(v, want.wheel_mm, "{at}: a sphere's is closed form");
            }
            assert_eq!(got.wheel.parts, ("wheel", want.wheel_part), "{at}");
            let [on_ring, on_part] = got.wheel.points;
            assert!(
                ((on_ring - on_part).norm() - v.abs()).abs() < 1e-6,
                "{at}: wheel points {} apart, value {v}",
                (on_ring - on_part).norm()
            );
            assert!(ring_distance(&solids, &pose, on_ring).abs() < 1e-6, "{at}: the wheel's point is off the wheel solid");
            assert!(off_part(&solids, &pose, want.wheel_part, on_part) < 1e-6, "{at}: the point is off {}", want.wheel_part);
            if v > 0.0 {
                assert!((ring_distance(&solids, &pose, on_part) - v).abs() < 1e-6, "{at}: not the part's nearest point");
            }
            // The links: both capsules `clearance` names.
            assert_eq!(got.link.value_mm, want.link_mm, "{at}");
            assert_eq!(got.link.parts, want.link_parts, "{at}");
            let [p, q] = got.link.points;
            assert!(
                ((p - q).norm() - want.link_mm.abs()).abs() < 1e-6,
                "{at}: link points {} apart, clearance {}",
                (p - q).norm(),
                want.link_mm
            );
            assert!(off_part(&solids, &pose, want.link_parts.0, p) < 1e-6, "{at}: off {}", want.link_parts.0);
            assert!(off_part(&solids, &pose, want.link_parts.1, q) < 1e-6, "{at}: off {}", want.link_parts.1);
            checked += 1;
        }
    }
    assert_eq!(checked, 2 * 51);
}

/// The value column of `wishbone clearance --format json`, by quantity.
fn cli_worst(file: &str) -> (Real, Real) {
    let out = wishbone(&["clearance", &root().join(file).to_string_lossy(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let v = |q: &str| rows.as_array().unwrap().iter().find(|r| r["quantity"] == q).unwrap()["value_mm"].as_f64().unwrap();
    (v("wheel_clearance_mm"), v("link_clearance_mm"))
}

/// The report's heat maps: the grid's smallest cell is `wishbone clearance`'s worst within the
/// grid's resolution (no lower than it less its 0.01 mm, no higher than it plus the largest
/// change between neighbouring cells), the marked point is its pose, and the target's contour is
/// drawn where the map crosses its bound.
#[test]
fn the_heat_maps_worst_cell_agrees_with_clearance() {
    let file = "designs/fsae-front.yaml";
    let (d, c, solids) = packaged(file);
    let domain = Domain::of(&d);
    let grid = ClearanceGrid::compute(&c, &solids, &domain).unwrap();
    assert_eq!((grid.travels.len(), grid.racks.len()), wishbone::plot::clearance::GRID);
    assert_eq!((grid.travels[0], *grid.travels.last().unwrap()), domain.travel);
    assert_eq!((grid.racks[0], *grid.racks.last().unwrap()), domain.rack);
    let worst = worst_over(&c, &solids, &domain).unwrap();
    let (cli_wheel, cli_link) = cli_worst(file);
    for (which, cli, w) in [(Which::Wheel, cli_wheel, &worst.wheel), (Which::Link, cli_link, &worst.link)] {
        assert!((cli - w.value_mm).abs() < 1e-9, "{which:?}: the CLI's {cli} vs the search's {}", w.value_mm);
        let values = grid.values(which);
        let nx = grid.travels.len();
        let min = values.iter().copied().fold(Real::INFINITY, Real::min);
        let step = (0..values.len())
            .flat_map(|k| {
                let right = (k % nx + 1 < nx).then(|| (values[k + 1] - values[k]).abs());
                let up = (k + nx < values.len()).then(|| (values[k + nx] - values[k]).abs());
                right.into_iter().chain(up)
            })
            .fold(0.0, Real::max);
        assert!(step > 0.0 && step < 5.0, "{which:?}: neighbouring cells differ by up to {step} mm");
        assert!(min >= cli - 0.01, "{which:?}: a cell ({min}) below the worst over the domain ({cli})");
        assert!(min <= cli + step, "{which:?}: the smallest cell {min} is more than a cell's change {step} above the worst {cli}");
        let h = heat_map(&grid, which, &d.name, w, Some((5.0, 1000.0))).unwrap();
        assert_eq!(h.design_point, (w.travel, w.rack));
        assert_eq!(h.values, values);
        // A target bound inside the map's range is drawn; one outside it is not.
        let crossing = 0.5 * (min + values.iter().copied().fold(Real::NEG_INFINITY, Real::max));
        let t = heat_map(&grid, which, &d.name, w, Some((crossing, 1e6))).unwrap();
        assert_eq!(t.targets.len(), 1);
        assert!(!t.targets[0].1.is_empty(), "{which:?}: no contour at {crossing}");
        // Below the map: named as met, with no contour; the far upper bound left out.
        let below = heat_map(&grid, which, &d.name, w, Some((min - 1.0, 1e6))).unwrap().targets;
        assert_eq!(below.len(), 1);
        assert!(below[0].0.ends_with("met over the whole map") && below[0].1.is_empty(), "{below:?}");
    }
}

/// A design without a `packaging` section: `Scene::packaged` is the plain scene, part for part
/// (and the plain views' goldens, tests/it/render.rs, are unchanged by the packaging views).
#[test]
fn a_design_without_packaging_draws_as_before() {
    let (d, c) = load(&design("road-front.yaml"));
    assert!(c.packaging.is_none());
    for (t, r) in [(0.0, 0.0), (20.0, -10.0)] {
        let pose = c.pose_at_travel(t, r).unwrap();
        let options = SceneOptions { mirror: true, ..Default::default() };
        assert_eq!(Scene::packaged(&d, &c, &pose, options, &[Mark::Wheel, Mark::Link]), Scene::from_pose(&d, &c, &pose, options));
    }
    let out = wishbone(&["render", &design("road-front.yaml").to_string_lossy(), "--packaging", "-o", "/tmp/never.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no `packaging` section"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The wheel solid drawn: from ahead, across the tyre's band (between the rim's barrel and the
/// tread, above W), the picture is darker than the same scene without the wheel solid and nearer
/// the tyre's colour; away from the wheel nothing changes. Marked, the solid's edges are
/// highlighted and the pair labelled.
#[test]
fn a_design_with_packaging_draws_the_tyre() {
    let (d, c, solids) = packaged("designs/fsae-front.yaml");
    let pose = *c.design_pose();
    let marked = Scene::packaged(&d, &c, &pose, SceneOptions::default(), &[Mark::Wheel]);
    assert_eq!(marked.labels.len(), 1);
    assert!(marked.labels[0].text.starts_with("wheel clearance"), "{}", marked.labels[0].text);
    let edges = |s: &Scene| s.parts.iter().filter(|p| p.kind == PartKind::Wheel && p.color == HIGHLIGHT).count();
    assert_eq!(edges(&marked), 4, "the wheel solid's four edges highlighted");
    let scene = Scene::packaged(&d, &c, &pose, SceneOptions::default(), &[]);
    assert!(scene.labels.is_empty() && edges(&scene) == 0);
    let mut bare = scene.clone();
    bare.parts.retain(|p| p.kind != PartKind::Wheel);
    assert_eq!(scene.parts.len() - bare.parts.len(), 1, "one wheel solid, and the plain wheel's parts gone");
    let (w, h) = (640, 480);
    let camera = Camera::for_scene(View::Front, &scene, w, h);
    let with = renderer().render(&scene, &camera, w, h).unwrap();
    let without = renderer().render(&bare, &camera, w, h).unwrap();
    let px = |p: Point3| {
        let q = camera.project(&p);
        (((q.x + 1.0) / 2.0 * w as Real) as u32, ((1.0 - q.y) / 2.0 * h as Real) as u32)
    };
    let ring = solids.ring(&pose);
    let tyre = [TYRE_SOLID[0], TYRE_SOLID[1], TYRE_SOLID[2]].map(|v| v * 255.0);
    let dist = |p: [u8; 4]| (0..3).map(|k| (p[k] as f32 - tyre[k]).powi(2)).sum::<f32>().sqrt();
    let lum = |p: [u8; 4]| p[0] as u32 + p[1] as u32 + p[2] as u32;
    let mut darker = 0;
    let mut samples = 0;
    for k in 1..10 {
        // Up the tyre's band above W, in the wheel's plane.
        let r = ring.inner + (ring.outer - ring.inner) * k as Real / 10.0;
        let (x, y) = px(ring.center + Vector3::z() * r);
        let (a, b) = (with.get_pixel(x, y).0, without.get_pixel(x, y).0);
        samples += 1;
        if lum(a) + 30 < lum(b) && dist(a) < dist(b) {
            darker += 1;
        }
    }
    assert!(darker >= 8, "the tyre's band is drawn at only {darker} of {samples} samples");
    // Far from the wheel (the image's corners) the pictures agree.
    for (x, y) in [(2, 2), (w - 3, 2), (2, h - 3)] {
        assert_eq!(with.get_pixel(x, y), without.get_pixel(x, y), "({x}, {y})");
    }
}

/// The packaging view's golden (bless procedure: tests/it/golden.rs): fsae-front at full bump and
/// rack −30 mm (the wheel clearance's worst pose) from the iso view, both pairs marked.
#[test]
fn render_packaging_iso() {
    let (d, c, _) = packaged("designs/fsae-front.yaml");
    let pose = c.pose_at_travel(30.0, -30.0).unwrap();
    let s = Scene::packaged(&d, &c, &pose, SceneOptions::default(), &[Mark::Wheel, Mark::Link]);
    let (w, h) = (crate::render::W, crate::render::H);
    let cam = Camera::for_scene(View::Iso, &s, w, h);
    crate::golden::check("render_packaging_iso", &renderer().render(&s, &cam, w, h).unwrap(), crate::render::TOLERANCE);
}

/// A rear corner (one rack) with a `packaging` section: no map, but each chart is the clearance
/// against travel, point for point the clearance at that pose, the worst over the travel marked
/// where `worst_over` puts it (on the curve, within the search's tolerance) and the target a band.
#[test]
fn a_rear_corner_charts_its_clearances_against_travel() {
    use wishbone::plot::clearance::travel_chart;
    let yaml = std::fs::read_to_string(root().join("designs/fsae-rear.yaml")).unwrap();
    assert!(!yaml.contains("packaging:"), "fsae-rear.yaml has a packaging section now: use it as is");
    let yaml =
        format!("{yaml}\npackaging:\n  rim_inner_diameter: 330\n  tyre: {{ diameter: 470, width: 200 }}\n  tubes: 16\n  ball_joints: 28\n");
    let (d, c) = crate::support::parse(&yaml);
    let solids = c.packaging.expect("the section just added");
    let domain = Domain::of(&d);
    assert_eq!(domain.rack, (0.0, 0.0));
    let grid = ClearanceGrid::compute(&c, &solids, &domain).unwrap();
    assert_eq!((grid.travels.len(), grid.racks.len()), (wishbone::plot::clearance::GRID.0, 1));
    let worst = worst_over(&c, &solids, &domain).unwrap();
    let (fd, fc, fs) = packaged("designs/fsae-front.yaml");
    let front = ClearanceGrid::compute(&fc, &fs, &Domain::of(&fd)).unwrap();
    for (which, w) in [(Which::Wheel, &worst.wheel), (Which::Link, &worst.link)] {
        assert!(heat_map(&grid, which, &d.name, w, None).is_none(), "{which:?}: a map on one rack");
        let chart = travel_chart(&grid, which, &d.name, w, Some((5.0, 1000.0))).expect("a curve on one rack");
        assert_eq!(chart.series.len(), 1);
        let s = &chart.series[0];
        assert_eq!(s.points.len(), grid.travels.len());
        for &(t, v) in &s.points {
            let at = solids.clearance(&c.pose_at_travel(t, 0.0).unwrap());
            let want = if which == Which::Wheel { at.wheel_mm } else { at.link_mm };
            assert_eq!(v, want, "{which:?} at travel {t}");
        }
        let (t, v) = s.design_point.expect("the worst marked");
        assert_eq!((t, v), (w.travel, w.value_mm));
        // The search's worst is within its tolerance of the true minimum, which is at most the
        // curve's smallest and at least that less the curve's largest step between neighbours.
        let min = s.points.iter().map(|p| p.1).fold(Real::INFINITY, Real::min);
        let step = s.points.windows(2).map(|p| (p[1].1 - p[0].1).abs()).fold(0.0, Real::max);
        assert!(v <= min + 0.005 && v >= min - step - 0.005, "{which:?}: the worst {v} against the curve's smallest {min} (step {step})");
        assert_eq!(chart.bands.len(), 1);
        assert_eq!(chart.bands[0].y, (5.0, 1000.0));
        assert!(chart.subtitle.contains(&w.parts), "{}", chart.subtitle);
        // Several racks: the map, not the curve.
        assert!(travel_chart(&front, which, &fd.name, w, None).is_none());
    }
}
