//! The anti-roll bar in the glTF export (docs/actuation.md): its nodes, every bump keyframe of the
//! lever and the drop link against the independent Newton reference of `reference_arb.rs`, the
//! mirrored axle, and the Khronos validator.

use crate::export::{export, g, tracks, validate};
use crate::reference_actuation as refact;
use crate::reference_arb::{lever, to_ref_bar, CAR_FRONT};
use crate::support::{load, root, to_ref};

#[test]
fn the_bar_and_drop_link_move_in_the_bump_animation_as_the_reference_solves_them() {
    let bytes = export(CAR_FRONT, false);
    let gl = gltf::Gltf::from_slice(&bytes).unwrap();
    let doc = &gl.document;
    let names: Vec<&str> = doc.nodes().filter_map(|n| n.name()).collect();
    assert!(names.contains(&"anti_roll_bar") && names.contains(&"drop_link"), "{names:?}");
    let tr = tracks(doc, gl.blob.as_deref().unwrap());
    let (design, _) = load(&root().join(CAR_FRONT));
    let (r, a, b) = (to_ref(&design), refact::to_ref(&design).unwrap(), to_ref_bar(&design).unwrap());
    let values = wishbone::math::there_and_back(-design.travel.droop, design.travel.bump, wishbone::export::gltf::KEYFRAMES);
    let apply = |(q, t): &(nalgebra::UnitQuaternion<f64>, nalgebra::Vector3<f64>), p: [f64; 3]| q * g(p) + t;
    let mut worst: f64 = 0.0;
    let mut turned: f64 = 0.0;
    for (k, travel) in values.iter().enumerate() {
        let want = lever(&r, &a, &b, *travel, 0.0).unwrap_or_else(|| panic!("the reference solves travel {travel}"));
        let mut err = |node: &str, design_pt: [f64; 3], at: [f64; 3]| {
            let e = (apply(&tr["bump"][node].1[k], design_pt) - g(at)).norm() * 1e3;
            worst = worst.max(e);
            assert!(e < 2e-3, "bump keyframe {k} ({node}): {e} mm from the reference");
        };
        err("anti_roll_bar", b.lever_end, want.lever_end);
        // The bar's axis stays put: the lever turns about it.
        err("anti_roll_bar", b.axis[0], b.axis[0]);
        err("anti_roll_bar", b.axis[1], b.axis[1]);
        err("drop_link", b.lever_end, want.lever_end);
        err("drop_link", b.link_outer, want.link_outer);
        turned = turned.max(want.beta.abs());
    }
    assert!(turned > 0.03, "the lever turns in the bump animation ({turned} rad)");
    println!("glTF bar keyframes: worst distance from the Newton reference {worst:.2e} mm");
}

#[test]
fn the_mirrored_axle_has_both_bar_halves_and_the_validator_accepts_both_exports() {
    let bytes = export(CAR_FRONT, true);
    let gl = gltf::Gltf::from_slice(&bytes).unwrap();
    let names: Vec<&str> = gl.document.nodes().filter_map(|n| n.name()).collect();
    for want in ["anti_roll_bar", "drop_link", "right_anti_roll_bar", "right_drop_link"] {
        assert!(names.contains(&want), "no node {want} in {names:?}");
    }
    let t = tempfile::tempdir().unwrap();
    for (mirror, anims) in [(false, 3), (true, 4)] {
        let path = t.path().join("bar.glb");
        std::fs::write(&path, export(CAR_FRONT, mirror)).unwrap();
        let Some(r) = validate(&path) else { return };
        let issues = &r["issues"];
        assert_eq!(issues["numErrors"], 0, "mirror {mirror}: {}", issues["messages"]);
        assert_eq!(issues["numWarnings"], 0, "mirror {mirror}: {}", issues["messages"]);
        assert_eq!(r["info"]["animationCount"], anims);
    }
}
