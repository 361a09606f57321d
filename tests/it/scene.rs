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
            // The height is a derivative column: 1e-4 relative (docs/columns.md), of at least 1 mm.
            let tol = 1e-4 * q["roll_center_z_mm"].abs().max(1.0);
            assert!((rc.z - want).abs() <= tol, "{} travel {travel}: marker at z {}, reference {want}", path.display(), rc.z);
            assert!((rc.x - q["contact_x_mm"]).abs() < 1e-6, "{}: marker x {} vs contact {}", path.display(), rc.x, q["contact_x_mm"]);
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
