//! The scene against the independent solver: what a picture marks is where the linkage puts it.

use crate::reference;
use crate::support::{bundled_designs, load, to_ref};
use wishbone::scene::{palette, Scene, SceneOptions, Shape};

/// The roll-centre marker sits on the centreline at the roll-centre height the reference solver
/// gives (its own contact point and instant-axis construction, not the library's metrics).
#[test]
fn roll_centre_marker_is_where_the_reference_puts_it() {
    let mut checked = 0;
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let r = to_ref(&design);
        for travel in [-20.0, 0.0, 25.0] {
            let pose = corner.pose_at_travel(travel, 0.0).unwrap();
            let scene = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
            let rc = scene.parts.iter().find_map(|p| match (&p.shape, p.color == palette::ROLL_CENTER) {
                (Shape::Sphere { center, .. }, true) => Some(*center),
                _ => None,
            });
            let rc = rc.unwrap_or_else(|| panic!("{}: no roll-centre marker at travel {travel}", path.display()));
            let q = reference::quantities(&r, travel, 0.0).unwrap();
            let want = q["contact_z_mm"] + q["roll_center_z_mm"];
            assert!(rc.y.abs() < 1e-12, "{}: roll centre off the centreline: y = {}", path.display(), rc.y);
            // The height comes from the instant axes, which the reference builds from its own Newton
            // poses and velocities: the two agree to 2e-14 relative on the bundled designs (measured),
            // so 1e-10 leaves room for rounding and catches any real offset (1e-4 used to be allowed).
            let tol = 1e-10 * (1.0 + want.abs());
            assert!((rc.z - want).abs() <= tol, "{} travel {travel}: marker at z {}, reference {want}", path.display(), rc.z);
            assert!(
                (rc.x - q["contact_x_mm"]).abs() <= 1e-10 * (1.0 + rc.x.abs()),
                "{}: marker x {} vs contact {}",
                path.display(),
                rc.x,
                q["contact_x_mm"]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 9);
}

/// The surface view's mesh is the kinematic surface itself: one vertex per grid point at its wheel
/// centre (λ fastest), coloured by the metric through the colour map over the metric's own range
/// (the legend's), and two triangles per grid cell on that cell's four corners, all wound the same
/// way. A mesh of the right size in the wrong place, with its grid transposed, or coloured by
/// another quantity fails here (the count of triangles alone passed all three).
#[test]
fn the_surface_mesh_is_the_surface_coloured_by_its_metric() {
    use wishbone::scene::{colormap, default_surface, PartKind, SurfaceMetric};
    for (file, metric) in [("fsae-front.yaml", SurfaceMetric::Camber), ("road-front.yaml", SurfaceMetric::Toe)] {
        let (design, corner) = load(&crate::support::root().join("designs").join(file));
        let surface = default_surface(&design, &corner).unwrap();
        let (nl, nr) = (surface.lambdas_deg.len(), surface.racks.len());
        assert!(nl >= 3 && nr >= 3, "{file}: a {nl} × {nr} grid");
        let scene = Scene::surface(&design, &corner, &surface, metric);
        let meshes: Vec<_> = scene
            .parts
            .iter()
            .filter_map(|p| match &p.shape {
                Shape::Mesh { positions, colors, triangles } => Some((p.kind, positions, colors, triangles)),
                _ => None,
            })
            .collect();
        assert_eq!(meshes.len(), 1, "{file}: one mesh");
        let (kind, positions, colors, triangles) = meshes[0];
        assert_eq!(kind, PartKind::Surface);
        let value = |il: usize, ir: usize| {
            let p = surface.at(il, ir);
            match metric {
                SurfaceMetric::Camber => p.camber_deg,
                SurfaceMetric::Toe => p.toe_deg,
                SurfaceMetric::Travel => p.travel_mm,
            }
        };
        let values: Vec<f64> = (0..nr).flat_map(|ir| (0..nl).map(move |il| (il, ir))).map(|(il, ir)| value(il, ir)).collect();
        let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        assert!(hi - lo > 0.1, "{file}: the metric must vary over the grid for the colours to prove anything");
        let legend = scene.legend.as_ref().unwrap();
        assert_eq!((legend.min, legend.max), (lo, hi), "{file}: the legend spans the metric");
        assert!(legend.title.starts_with(metric.name()), "{file}: legend {:?}", legend.title);
        assert_eq!((positions.len(), colors.len()), (nl * nr, nl * nr));
        for ir in 0..nr {
            for il in 0..nl {
                let i = ir * nl + il;
                assert_eq!(positions[i], surface.at(il, ir).wheel_center, "{file}: vertex {i} is not W at λ #{il}, rack #{ir}");
                let want = colormap(((values[i] - lo) / (hi - lo)) as f32);
                let off = (0..4).map(|k| (colors[i][k] - want[k]).abs()).fold(0.0f32, f32::max);
                assert!(off <= 1e-6, "{file}: vertex {i} coloured {:?}, the map gives {want:?} for {}", colors[i], values[i]);
            }
        }
        // Every cell: two triangles on its four corners, sharing a diagonal; all wound alike in
        // the (λ, rack) plane.
        assert_eq!(triangles.len(), 2 * (nl - 1) * (nr - 1));
        let grid = |v: u32| ((v as usize) % nl, (v as usize) / nl);
        let mut cells = std::collections::BTreeMap::<(usize, usize), Vec<[u32; 3]>>::new();
        for t in triangles {
            assert!(t.iter().all(|&v| (v as usize) < positions.len()), "{file}: {t:?} indexes past the vertices");
            let g = t.map(grid);
            let (il, ir) = (g.iter().map(|p| p.0).min().unwrap(), g.iter().map(|p| p.1).min().unwrap());
            assert!(g.iter().all(|p| p.0 <= il + 1 && p.1 <= ir + 1), "{file}: {t:?} spans more than one cell: {g:?}");
            let area = (g[1].0 as f64 - g[0].0 as f64) * (g[2].1 as f64 - g[0].1 as f64)
                - (g[2].0 as f64 - g[0].0 as f64) * (g[1].1 as f64 - g[0].1 as f64);
            assert!(area > 0.0, "{file}: {t:?} is degenerate or wound the other way ({g:?})");
            cells.entry((il, ir)).or_default().push(*t);
        }
        assert_eq!(cells.len(), (nl - 1) * (nr - 1), "{file}: a cell without triangles");
        for ((il, ir), ts) in &cells {
            let mut corners: Vec<u32> = ts.iter().flatten().copied().collect();
            corners.sort();
            corners.dedup();
            let want = [(*il, *ir), (il + 1, *ir), (*il, ir + 1), (il + 1, ir + 1)].map(|(a, b)| (b * nl + a) as u32);
            let mut want = want.to_vec();
            want.sort();
            assert_eq!((ts.len(), &corners), (2, &want), "{file}: cell ({il}, {ir})");
        }
    }
}

/// CIELAB (D65) of a display sRGB colour in 0–1: the standard formulas (IEC 61966-2-1, CIE 15).
fn lab(c: [f32; 4]) -> [f64; 3] {
    let lin = |v: f32| {
        let v = v as f64;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    let (r, g, b) = (lin(c[0]), lin(c[1]), lin(c[2]));
    let xyz = [0.4124 * r + 0.3576 * g + 0.1805 * b, 0.2126 * r + 0.7152 * g + 0.0722 * b, 0.0193 * r + 0.1192 * g + 0.9505 * b];
    let f = |t: f64| if t > (6.0f64 / 29.0).powi(3) { t.cbrt() } else { t / (3.0 * (6.0f64 / 29.0).powi(2)) + 4.0 / 29.0 };
    let (fx, fy, fz) = (f(xyz[0] / 0.95047), f(xyz[1]), f(xyz[2] / 1.08883));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIE76 ΔE: the distance in CIELAB (about 2.3 is a just-noticeable difference side by side).
fn delta_e(a: [f32; 4], b: [f32; 4]) -> f64 {
    let (p, q) = (lab(a), lab(b));
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// Issue 25: the key's swatches are told apart. Damper, push/pull rod and contact point (a grey, a
/// darker grey and black before: ΔE 16.6 rod–damper, 26.5 damper–contact) are at least 40 apart
/// (a difference of kind, not of shade, at a 9 px swatch), and no two entries of the key are
/// closer than 25 (the closest, upper arm and rack, two blues, 26.4). The CIELAB conversion is
/// checked on the CIE's reference values first.
#[test]
fn the_key_tells_damper_rod_and_contact_apart() {
    let near = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.05);
    assert!(near(lab([1.0, 1.0, 1.0, 1.0]), [100.0, 0.0, 0.0]), "{:?}", lab([1.0, 1.0, 1.0, 1.0]));
    assert!(near(lab([1.0, 0.0, 0.0, 1.0]), [53.24, 80.09, 67.20]), "{:?}", lab([1.0, 0.0, 0.0, 1.0]));
    assert!(near(lab([0.0, 0.0, 1.0, 1.0]), [32.30, 79.19, -107.86]), "{:?}", lab([0.0, 0.0, 1.0, 1.0]));
    let key = palette::KEY;
    let colour = |name: &str| key.iter().find(|e| e.1 == name).unwrap_or_else(|| panic!("no `{name}` in the key")).2;
    for (a, b) in [("damper", "push/pull rod"), ("damper", "contact point"), ("push/pull rod", "contact point")] {
        let d = delta_e(colour(a), colour(b));
        assert!(d >= 40.0, "{a} and {b} are ΔE {d:.1} apart");
    }
    for (i, a) in key.iter().enumerate() {
        for b in &key[i + 1..] {
            let d = delta_e(a.2, b.2);
            assert!(d >= 25.0, "{} and {} are ΔE {d:.1} apart", a.1, b.1);
        }
    }
}

/// The front and side views' dimensions (issue 25) carry the tables' numbers, to the digit
/// (`fixed`, as the key-metric table prints them), and are drawn on the pose's own points: KPI
/// and caster from G, their rays at the columns' angles from the vertical; camber from C; scrub
/// radius and trail as long as the columns, from G and from C. Over travel and rack, both axles.
#[test]
fn dimensions_carry_the_tables_values_on_the_poses_points() {
    use wishbone::format::fixed;
    use wishbone::scene::{DimensionShape, View};
    let mut checked = 0;
    for path in bundled_designs() {
        let (design, corner) = load(&path);
        let racks: &[f64] = if design.rack.is_some() { &[-10.0, 0.0, 10.0] } else { &[0.0] };
        for travel in [-15.0, 0.0, 20.0] {
            for &rack in racks {
                let pose = corner.pose_at_travel(travel, rack).unwrap();
                let m = corner.metrics(&pose);
                let g = wishbone::kinematics::ground(&pose, corner.radius);
                let scene = Scene::from_pose(&design, &corner, &pose, SceneOptions::default());
                let find = |prefix: &str| {
                    scene.dimensions.iter().find(|d| d.label.starts_with(prefix)).unwrap_or_else(|| panic!("no {prefix} dimension"))
                };
                let at = format!("{} at travel {travel}, rack {rack}", path.display());
                for (prefix, view, value, unit) in [
                    ("camber ", View::Front, m.camber_deg, "deg"),
                    ("KPI ", View::Front, m.kpi_deg, "deg"),
                    ("scrub radius ", View::Front, m.scrub_radius_mm, "mm"),
                    ("caster ", View::Side, m.caster_deg, "deg"),
                    ("trail ", View::Side, m.trail_mm, "mm"),
                ] {
                    let d = find(prefix);
                    let want = format!("{prefix}{}{}", fixed(value, unit), if unit == "mm" { " mm" } else { "°" });
                    assert_eq!(d.label, want, "{at}");
                    assert_eq!(d.view, view, "{at}: {prefix}");
                    match &d.shape {
                        DimensionShape::Angle { vertex, from, to, .. } => {
                            assert_eq!(*from, wishbone::math::Vector3::z(), "{at}: {prefix} from the vertical");
                            let drawn = if view == View::Front { (-to.y).atan2(to.z) } else { (-to.x).atan2(to.z) }.to_degrees();
                            if prefix == "camber " {
                                assert!((vertex - m.contact).norm() < 1e-9, "{at}: camber from C");
                                // The wheel plane's trace from ahead: ⟂ to the spin axis there.
                                assert!((to.y * m.spin_axis.y + to.z * m.spin_axis.z).abs() < 1e-12, "{at}");
                                assert!((drawn.abs() - m.camber_deg.abs()).abs() < 0.05, "{at}: camber drawn {drawn}");
                            } else {
                                assert!((vertex - g.kingpin_ground).norm() < 1e-9, "{at}: {prefix} from G");
                                let want = if view == View::Front { m.kpi_deg } else { m.caster_deg };
                                assert!((drawn - want).abs() < 1e-9, "{at}: {prefix} drawn at {drawn}°, the column {want}");
                            }
                        }
                        DimensionShape::Distance { a, b, offset } => {
                            let from = if view == View::Front { g.kingpin_ground } else { m.contact };
                            assert!((a - from).norm() < 1e-9, "{at}: {prefix} starts at {a}");
                            assert!(((b - a).norm() - value.abs()).abs() < 1e-9, "{at}: {prefix} is {} long", (b - a).norm());
                            assert!(offset.z < 0.0 && offset.x == 0.0 && offset.y == 0.0, "{at}: {prefix} below the ground");
                        }
                    }
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 21);
}

/// The ghosted view names its poses (issue 25): one label a ghost, at its tyre: full bump at the
/// top of the bump ghost's tyre, full droop at the bottom of the droop ghost's, each full lock
/// at its ghost's leading edge; the values the caption gives. A rear corner has bump and droop.
#[test]
fn ghosts_are_named_at_their_wheels() {
    use wishbone::math::Vector3;
    for (file, n) in [("fsae-front.yaml", 4), ("fsae-rear.yaml", 2)] {
        let (design, corner) = load(&crate::support::root().join("designs").join(file));
        let scene = Scene::ghosted(&design, &corner, corner.design_pose(), SceneOptions::default()).unwrap();
        let texts: Vec<&str> = scene.labels.iter().map(|l| l.text.as_str()).collect();
        let r = design.wheel.radius;
        let bump = corner.pose_at_travel(design.travel.bump, 0.0).unwrap();
        let droop = corner.pose_at_travel(-design.travel.droop, 0.0).unwrap();
        let mut want = vec![
            (format!("full bump +{} mm", wishbone::format::display(design.travel.bump)), bump.wheel_center + Vector3::z() * r),
            (format!("full droop −{} mm", wishbone::format::display(design.travel.droop)), droop.wheel_center - Vector3::z() * r),
        ];
        if let Some(rack) = design.rack {
            for v in [rack.min, rack.max] {
                let lock = corner.pose_at_travel(0.0, v).unwrap();
                let h = wishbone::kinematics::ground(&lock, corner.radius).heading;
                let sign = if v < 0.0 { "−" } else { "+" };
                want.push((format!("full lock, rack {sign}{} mm", wishbone::format::display(v.abs())), lock.wheel_center + h * r));
            }
        }
        assert_eq!(scene.labels.len(), n, "{file}: {texts:?}");
        for (l, (text, at)) in scene.labels.iter().zip(&want) {
            assert_eq!(&l.text, text, "{file}");
            assert!((l.at - at).norm() < 1e-9, "{file}: `{text}` at {}, its ghost's tyre at {at}", l.at);
        }
    }
}
