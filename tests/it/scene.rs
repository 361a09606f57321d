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
            // The height is a derivative column: 1e-4 relative (SPEC §3), of at least 1 mm.
            let tol = 1e-4 * q["roll_center_z_mm"].abs().max(1.0);
            assert!((rc.z - want).abs() <= tol, "{} travel {travel}: marker at z {}, reference {want}", path.display(), rc.z);
            assert!((rc.x - q["contact_x_mm"]).abs() < 1e-6, "{}: marker x {} vs contact {}", path.display(), rc.x, q["contact_x_mm"]);
            checked += 1;
        }
    }
    assert_eq!(checked, 9);
}
