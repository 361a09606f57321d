//! `wishbone export`: the .glb read back with the `gltf` crate (node names, accessor bounds against
//! the hardpoints, animation channels, every keyframe against the independent Newton reference) and
//! validated by the Khronos glTF validator (npm `gltf-validator`, installed by `.ci/run`).

use crate::reference::{solve_pose, RefPose};
use crate::support::{load, on_ci, root, skip, stderr, to_ref, wishbone};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use std::path::Path;

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-export-test-").tempdir().unwrap()
}

/// A design point, mm, in glTF's frame and unit (X = y, Y = z, Z = x, metres): as the README says.
fn g(p: [f64; 3]) -> Vector3<f64> {
    Vector3::new(p[1], p[2], p[0]) * 1e-3
}

fn export(design: &str, mirror: bool) -> Vec<u8> {
    let t = tmp();
    let out = t.path().join("c.glb");
    let mut args = vec!["export", design, "-o", out.to_str().unwrap()];
    if mirror {
        args.push("--mirror");
    }
    let o = wishbone(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::read(out).unwrap()
}

/// Per animation, per node name: the keyframe times and the (rotation, translation) at each.
type Tracks = BTreeMap<String, BTreeMap<String, (Vec<f32>, Vec<(UnitQuaternion<f64>, Vector3<f64>)>)>>;

fn tracks(doc: &gltf::Document, blob: &[u8]) -> Tracks {
    use gltf::animation::util::ReadOutputs;
    let mut out = Tracks::new();
    for a in doc.animations() {
        let mut rot: BTreeMap<String, (Vec<f32>, Vec<UnitQuaternion<f64>>)> = BTreeMap::new();
        let mut tr: BTreeMap<String, Vec<Vector3<f64>>> = BTreeMap::new();
        for ch in a.channels() {
            let name = ch.target().node().name().unwrap().to_string();
            let r = ch.reader(|_| Some(blob));
            let times: Vec<f32> = r.read_inputs().unwrap().collect();
            match r.read_outputs().unwrap() {
                ReadOutputs::Rotations(q) => {
                    let q = q
                        .into_f32()
                        .map(|[x, y, z, w]| UnitQuaternion::from_quaternion(Quaternion::new(w as f64, x as f64, y as f64, z as f64)));
                    rot.insert(name, (times, q.collect()));
                }
                ReadOutputs::Translations(t) => {
                    tr.insert(name, t.map(|[x, y, z]| Vector3::new(x as f64, y as f64, z as f64)).collect());
                }
                _ => panic!("only rotation and translation channels"),
            }
        }
        assert_eq!(rot.keys().collect::<Vec<_>>(), tr.keys().collect::<Vec<_>>(), "a rotation and a translation for each moving node");
        let per_node = rot.into_iter().map(|(n, (times, q))| {
            let t = &tr[&n];
            assert_eq!(q.len(), t.len());
            (n, (times, q.into_iter().zip(t.iter().copied()).collect()))
        });
        out.insert(a.name().unwrap().to_string(), per_node.collect());
    }
    out
}

#[test]
fn the_glb_reads_back_with_named_nodes_bounds_on_the_hardpoints_and_exact_keyframes() {
    let bytes = export("designs/fsae-front.yaml", false);
    let gl = gltf::Gltf::from_slice(&bytes).expect("a .glb the gltf crate reads");
    let blob = gl.blob.as_deref().expect("a BIN chunk");
    let doc = &gl.document;
    let names: Vec<&str> = doc.nodes().filter_map(|n| n.name()).collect();
    for want in [
        "corner",
        "chassis",
        "upper_arm",
        "lower_arm",
        "knuckle",
        "wheel",
        "rim",
        "tie_rod",
        "rack",
        "rack_housing",
        "rod",
        "rocker",
        "damper_body",
        "damper_shaft",
    ] {
        assert!(names.contains(&want), "no node {want} in {names:?}");
    }
    let materials: Vec<&str> = doc.materials().filter_map(|m| m.name()).collect();
    assert!(materials.contains(&"upper_arm") && materials.contains(&"wheel"), "{materials:?}");

    // Bounds: each body's mesh holds its hardpoints, and reaches past them by no more than its
    // drawn radius (the arms 7 mm, the pickups' boxes 9 mm, on an FSAE wheel).
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let rd = to_ref(&design);
    let bounds = |node: &str| {
        let n = doc.nodes().find(|n| n.name() == Some(node)).unwrap();
        let bb = n.mesh().unwrap().primitives().next().unwrap().bounding_box();
        (Vector3::from(bb.min.map(f64::from)), Vector3::from(bb.max.map(f64::from)))
    };
    let check = |node: &str, points: &[[f64; 3]], reach_mm: f64| {
        let (lo, hi) = bounds(node);
        let pts: Vec<Vector3<f64>> = points.iter().map(|p| g(*p)).collect();
        for i in 0..3 {
            let (pl, ph) =
                (pts.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min), pts.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max));
            assert!(lo[i] <= pl + 1e-6 && hi[i] >= ph - 1e-6, "{node}: the hardpoints are outside the bounds on axis {i}");
            assert!(
                pl - lo[i] <= reach_mm * 1e-3 + 1e-6 && hi[i] - ph <= reach_mm * 1e-3 + 1e-6,
                "{node}: the bounds reach past the hardpoints on axis {i}"
            );
        }
    };
    check("upper_arm", &[rd.upper_front, rd.upper_rear, rd.upper_ball], 7.0);
    check("lower_arm", &[rd.lower_front, rd.lower_rear, rd.lower_ball], 7.0);
    check("chassis", &[rd.upper_front, rd.upper_rear, rd.lower_front, rd.lower_rear, [0.0, 0.0, 400.0]], 9.0);
    check("tie_rod", &[rd.tie_rod_inner, rd.tie_rod_outer], 12.0);

    // Animations: bump and steer, a rotation and a translation channel for each of the 11 moving nodes.
    let tr = tracks(doc, blob);
    assert_eq!(tr.keys().collect::<Vec<_>>(), ["bump", "steer"]);
    for a in doc.animations() {
        assert_eq!(a.channels().count(), 22, "{:?}", a.name());
    }
    assert!(!tr["bump"].contains_key("chassis") && !tr["bump"].contains_key("rack_housing"), "static parts do not move");

    // Every keyframe against the Newton reference: the ball joints carried by each body land where
    // the reference solves them, to f32's resolution (the file stores metres as f32).
    let apply = |(q, t): &(UnitQuaternion<f64>, Vector3<f64>), p: [f64; 3]| q * g(p) + t;
    let mut worst: f64 = 0.0;
    for (anim, drive) in [("bump", 0usize), ("steer", 1)] {
        let (lo, hi) =
            if drive == 0 { (-design.travel.droop, design.travel.bump) } else { (design.rack.unwrap().min, design.rack.unwrap().max) };
        let values = wishbone::math::there_and_back(lo, hi, wishbone::export::gltf::KEYFRAMES);
        let (times, _) = &tr[anim]["knuckle"];
        assert_eq!(times.len(), values.len());
        assert_eq!((times[0], *times.last().unwrap()), (0.0, 2.0), "a 2 s loop");
        assert!(times.windows(2).all(|w| w[1] > w[0]));
        for (k, v) in values.iter().enumerate() {
            let (travel, rack) = if drive == 0 { (*v, 0.0) } else { (0.0, *v) };
            let p: RefPose = solve_pose(&rd, travel, rack).unwrap_or_else(|| panic!("the reference solves travel {travel}, rack {rack}"));
            let mut err = |node: &str, design_pt: [f64; 3], want: [f64; 3]| {
                let got = apply(&tr[anim][node].1[k], design_pt);
                let e = (got - g(want)).norm() * 1e3;
                worst = worst.max(e);
                assert!(e < 2e-3, "{anim} keyframe {k} ({node}): {e} mm from the reference");
            };
            err("upper_arm", rd.upper_ball, p.upper_ball);
            err("lower_arm", rd.lower_ball, p.lower_ball);
            for (d, w) in [
                (rd.upper_ball, p.upper_ball),
                (rd.lower_ball, p.lower_ball),
                (rd.tie_rod_outer, p.tie_rod_outer),
                (rd.wheel_center, p.wheel_center),
            ] {
                err("knuckle", d, w);
                err("wheel", d, w);
            }
            err("tie_rod", rd.tie_rod_outer, p.tie_rod_outer);
            err("tie_rod", rd.tie_rod_inner, p.tie_rod_inner);
            err("rack", rd.tie_rod_inner, p.tie_rod_inner);
            // The arms keep their chassis pivots.
            err("upper_arm", rd.upper_front, rd.upper_front);
            err("lower_arm", rd.lower_rear, rd.lower_rear);
        }
    }
    let _ = writeln_worst(worst);
}

fn writeln_worst(worst: f64) -> f64 {
    // Shown with --nocapture: the worst keyframe distance from the reference.
    println!("glTF keyframes: worst distance from the Newton reference {worst:.2e} mm");
    worst
}

#[test]
fn mirror_adds_the_right_corner_and_a_rear_has_no_steer() {
    let bytes = export("designs/fsae-front.yaml", true);
    let gl = gltf::Gltf::from_slice(&bytes).unwrap();
    let names: Vec<&str> = gl.document.nodes().filter_map(|n| n.name()).collect();
    assert!(names.contains(&"axle") && names.contains(&"right_knuckle") && names.contains(&"knuckle"), "{names:?}");
    let tr = tracks(&gl.document, gl.blob.as_deref().unwrap());
    for a in gl.document.animations() {
        assert_eq!(a.channels().count(), 44);
    }
    // The right knuckle at keyframe k is the mirror image (glTF X negated) of the left one at −rack.
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let rd = to_ref(&design);
    let values = wishbone::math::there_and_back(design.rack.unwrap().min, design.rack.unwrap().max, wishbone::export::gltf::KEYFRAMES);
    let mirror = |v: Vector3<f64>| Vector3::new(-v.x, v.y, v.z);
    for (k, x) in values.iter().enumerate() {
        let p = solve_pose(&rd, 0.0, -x).unwrap();
        let (q, t) = tr["steer"]["right_knuckle"].1[k];
        let got = q * mirror(g(rd.upper_ball)) + t;
        assert!((got - mirror(g(p.upper_ball))).norm() * 1e3 < 2e-3, "keyframe {k}");
    }

    let rear = gltf::Gltf::from_slice(&export("designs/fsae-rear.yaml", false)).unwrap();
    let anims: Vec<&str> = rear.document.animations().filter_map(|a| a.name()).collect();
    assert_eq!(anims, ["bump"]);
    assert!(!rear.document.nodes().any(|n| n.name() == Some("rack")));
}

#[test]
fn export_is_deterministic_and_refuses_bad_outputs() {
    assert_eq!(export("designs/road-front.yaml", false), export("designs/road-front.yaml", false));
    let t = tmp();
    let o = wishbone(&["export", "designs/fsae-front.yaml", "-o", t.path().join("c.gltf").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("must end in .glb"), "{}", stderr(&o));
    let o = wishbone(&["export", "tests/data/no-such.yaml", "-o", t.path().join("c.glb").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!t.path().join("c.glb").exists());
}

/// The Khronos validator's report on `path` (None, with a visible skip, where it is not installed).
fn validate(path: &Path) -> Option<serde_json::Value> {
    let modules = root().join(".ci/node/node_modules");
    if !modules.join("gltf-validator").is_dir() {
        assert!(!on_ci(), "the Khronos glTF validator is not installed under CI (.ci/run: npm ci in .ci/node)");
        skip("the Khronos glTF validator is not installed (cd .ci/node && npm ci)");
        return None;
    }
    let o =
        std::process::Command::new("node").arg(root().join("tests/data/gltf-validate.js")).arg(path).env("NODE_PATH", &modules).output();
    let o = match o {
        Ok(o) => o,
        Err(e) => {
            assert!(!on_ci(), "node cannot run under CI: {e}");
            skip("node is not installed");
            return None;
        }
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some(serde_json::from_slice(&o.stdout).unwrap())
}

#[test]
fn the_khronos_validator_accepts_every_export() {
    let t = tmp();
    for (design, mirror, anims) in [
        ("designs/fsae-front.yaml", false, 2),
        ("designs/fsae-front.yaml", true, 2),
        ("designs/fsae-rear.yaml", false, 1),
        ("designs/road-front.yaml", false, 2),
    ] {
        let path = t.path().join("c.glb");
        std::fs::write(&path, export(design, mirror)).unwrap();
        let Some(r) = validate(&path) else { return };
        let issues = &r["issues"];
        assert_eq!(issues["numErrors"], 0, "{design}: {}", issues["messages"]);
        assert_eq!(issues["numWarnings"], 0, "{design}: {}", issues["messages"]);
        assert_eq!(r["info"]["animationCount"], anims, "{design}");
    }
    // And it can fail: a broken file has errors.
    let path = t.path().join("broken.glb");
    let mut bytes = export("designs/fsae-rear.yaml", false);
    let n = bytes.len();
    bytes.truncate(n - 64);
    std::fs::write(&path, bytes).unwrap();
    let r = validate(&path).unwrap();
    assert!(r["issues"]["numErrors"].as_u64().unwrap() > 0, "a truncated .glb must fail validation");
}
