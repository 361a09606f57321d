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
pub(crate) fn g(p: [f64; 3]) -> Vector3<f64> {
    Vector3::new(p[1], p[2], p[0]) * 1e-3
}

pub(crate) fn export(design: &str, mirror: bool) -> Vec<u8> {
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

/// Per animation, per node name: the keyframe times and the (rotation, translation) at each, as
/// the motion of the design-frame points (a node whose mesh is drawn about its rest translation
/// has it taken off: point ↦ q (point − rest) + t).
pub(crate) type Tracks = BTreeMap<String, BTreeMap<String, (Vec<f32>, Vec<(UnitQuaternion<f64>, Vector3<f64>)>)>>;

/// A node's rest translation (its mesh's origin in the design frame, glTF metres).
fn rest_of(doc: &gltf::Document, node: &str) -> Vector3<f64> {
    let n = doc.nodes().find(|n| n.name() == Some(node)).unwrap();
    Vector3::from(n.transform().decomposed().0.map(f64::from))
}

pub(crate) fn tracks(doc: &gltf::Document, blob: &[u8]) -> Tracks {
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
                // The coil's morph weight: read by `weights` below.
                ReadOutputs::MorphTargetWeights(_) => assert!(name.ends_with("spring"), "{name}: only the springs have a morph target"),
                ReadOutputs::Scales(_) => panic!("{name}: no node is scaled"),
            }
        }
        assert_eq!(rot.keys().collect::<Vec<_>>(), tr.keys().collect::<Vec<_>>(), "a rotation and a translation for each moving node");
        let per_node = rot.into_iter().map(|(n, (times, q))| {
            let t = &tr[&n];
            assert_eq!(q.len(), t.len());
            let rest = rest_of(doc, &n);
            (n, (times, q.into_iter().zip(t.iter().copied()).map(|(q, t)| (q, t - q * rest)).collect()))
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
        "anti_roll_bar",
        "drop_link",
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

    // Animations: bump and steer, a rotation and a translation channel for each of the 14 moving
    // nodes (the anti-roll bar's lever and drop link among them) and the spring's weight; spin, the
    // wheel and the rim.
    let tr = tracks(doc, blob);
    assert_eq!(tr.keys().collect::<Vec<_>>(), ["bump", "spin", "steer"]);
    for a in doc.animations() {
        let want = if a.name() == Some("spin") { 4 } else { 29 };
        assert_eq!(a.channels().count(), want, "{:?}", a.name());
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
        let want = if a.name() == Some("spin") { 8 } else { 58 };
        assert_eq!(a.channels().count(), want, "{:?}", a.name());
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
    assert_eq!(anims, ["bump", "spin"]);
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
pub(crate) fn validate(path: &Path) -> Option<serde_json::Value> {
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
        ("designs/fsae-front.yaml", false, 3),
        ("designs/fsae-front.yaml", true, 4),
        ("designs/fsae-rear.yaml", false, 2),
        ("designs/fsae-rear.yaml", true, 3),
        ("designs/road-front.yaml", false, 3),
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

/// A node's mesh positions (glTF metres) and its morph target's displacements, if it has one.
fn mesh_points(doc: &gltf::Document, blob: &[u8], node: &str) -> (Vec<Vector3<f64>>, Option<Vec<Vector3<f64>>>) {
    let n = doc.nodes().find(|n| n.name() == Some(node)).unwrap_or_else(|| panic!("no node {node}"));
    let prim = n.mesh().unwrap().primitives().next().unwrap();
    let r = prim.reader(|_| Some(blob));
    let v3 = |p: [f32; 3]| Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64);
    let rest = rest_of(doc, node);
    let pos = r.read_positions().unwrap().map(|p| v3(p) + rest).collect();
    let delta = r.read_morph_targets().next().map(|(p, _, _)| p.unwrap().map(v3).collect());
    (pos, delta)
}

/// A node's morph weight at each keyframe of `anim`.
fn weights(doc: &gltf::Document, blob: &[u8], anim: &str, node: &str) -> Vec<f64> {
    use gltf::animation::util::ReadOutputs;
    let a = doc.animations().find(|a| a.name() == Some(anim)).unwrap();
    let ch = a
        .channels()
        .find(|c| c.target().node().name() == Some(node) && c.target().property() == gltf::animation::Property::MorphTargetWeights);
    match ch.unwrap_or_else(|| panic!("{anim}: no weights for {node}")).reader(|_| Some(blob)).read_outputs().unwrap() {
        ReadOutputs::MorphTargetWeights(w) => w.into_f32().map(f64::from).collect(),
        _ => unreachable!(),
    }
}

/// The spring is a coil between its perches that closes as the damper does: at every bump keyframe
/// its drawing, morphed by its weight and moved by its node, spans the damper's axis (from the
/// reference's chassis eye towards its moving eye) over a length that changes exactly as the
/// reference's damper length, from a perch that stays put on the body, at the same distance from
/// the axis. Catches a weight of the wrong sign or scale, a wrong morph target, a coil turned
/// about the wrong point, and a coil left at its design length.
#[test]
fn the_spring_closes_and_opens_with_the_damper() {
    use crate::reference_actuation as ra;
    for design_file in ["designs/fsae-front.yaml", "designs/road-front.yaml"] {
        let bytes = export(design_file, false);
        let gl = gltf::Gltf::from_slice(&bytes).unwrap();
        let (doc, blob) = (&gl.document, gl.blob.as_deref().unwrap());
        let (design, _) = load(&root().join(design_file));
        let (rd, act) = (to_ref(&design), ra::to_ref(&design).expect("an actuation"));
        let (pos, delta) = mesh_points(doc, blob, "spring");
        let delta = delta.expect("the spring has a morph target");
        let w = weights(doc, blob, "bump", "spring");
        let values = wishbone::math::there_and_back(-design.travel.droop, design.travel.bump, wishbone::export::gltf::KEYFRAMES);
        assert_eq!(w.len(), values.len());
        let eye = g(act.damper_chassis);
        let length0 = ra::damper_length(&rd, &act, 0.0, 0.0).unwrap();
        // (lowest and highest point along the axis, largest distance from it), mm.
        let extent = |k: usize, axis: Vector3<f64>| {
            let (q, t) = tr_of(doc, blob, "bump", "spring", k);
            let (mut lo, mut hi, mut off) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
            for (p, d) in pos.iter().zip(&delta) {
                let x = q * (p + d * w[k]) + t - eye;
                let along = x.dot(&axis);
                (lo, hi, off) = (lo.min(along), hi.max(along), off.max((x - axis * along).norm()));
            }
            (lo * 1e3, hi * 1e3, off * 1e3)
        };
        let axis_at = |travel: f64| {
            let (_, ap) = ra::solve(&rd, &act, travel, 0.0).unwrap();
            (g(ap.damper_end) - eye).normalize()
        };
        let (lo0, hi0, off0) = extent(0, axis_at(0.0));
        let mut moved: f64 = 0.0;
        for (k, travel) in values.iter().enumerate() {
            let length = ra::damper_length(&rd, &act, *travel, 0.0).unwrap();
            let (lo, hi, off) = extent(k, axis_at(*travel));
            let what = format!("{design_file} keyframe {k} (travel {travel:.2} mm)");
            assert!((lo - lo0).abs() < 2e-3, "{what}: the body's perch moved along the damper by {} mm", lo - lo0);
            assert!(
                ((hi - lo) - (hi0 - lo0) - (length - length0)).abs() < 2e-3,
                "{what}: the coil spans {} mm more than at design, the damper {} mm",
                (hi - lo) - (hi0 - lo0),
                length - length0
            );
            assert!((off - off0).abs() < 2e-3, "{what}: the coil is {} mm off the damper's axis, {off0} at design", off);
            moved = moved.max((length - length0).abs());
        }
        assert!(moved > 5.0, "{design_file}: the damper moves only {moved} mm over the bump clip");
    }
}

/// A node's (rotation, translation) at keyframe `k` of `anim`.
fn tr_of(doc: &gltf::Document, blob: &[u8], anim: &str, node: &str, k: usize) -> (UnitQuaternion<f64>, Vector3<f64>) {
    tracks(doc, blob)[anim][node].1[k]
}

/// `spin`: the wheel and the rim (and nothing else) turn once a cycle about the wheel's spin
/// axis, forward on both sides (the top of each wheel moves ahead), the wheel centre in place.
#[test]
fn spin_turns_both_wheels_forward_once_about_their_axes() {
    let bytes = export("designs/fsae-front.yaml", true);
    let gl = gltf::Gltf::from_slice(&bytes).unwrap();
    let (doc, blob) = (&gl.document, gl.blob.as_deref().unwrap());
    let tr = tracks(doc, blob);
    assert_eq!(tr["spin"].keys().collect::<Vec<_>>(), ["right_rim", "right_wheel", "rim", "wheel"]);
    let (design, _) = load(&root().join("designs/fsae-front.yaml"));
    let rd = to_ref(&design);
    let design_pose = solve_pose(&rd, 0.0, 0.0).unwrap();
    let mirror = |v: Vector3<f64>| Vector3::new(-v.x, v.y, v.z);
    let n = wishbone::export::gltf::SPIN_KEYFRAMES;
    for (node, side) in [("wheel", 1.0), ("rim", 1.0), ("right_wheel", -1.0), ("right_rim", -1.0)] {
        let place = |v: Vector3<f64>| if side < 0.0 { mirror(v) } else { v };
        let w = place(g(rd.wheel_center));
        let axis = place(g(design_pose.spin_axis) * 1e3);
        let up = Vector3::new(0.0, 1.0, 0.0);
        let top = w + (up - axis * axis.dot(&up)).normalize() * 0.2;
        for (k, qt) in tr["spin"][node].1.iter().enumerate() {
            let want = std::f64::consts::TAU * k as f64 / (n - 1) as f64;
            let (q, t) = qt;
            assert!((q * w + t - w).norm() < 1e-6, "{node} keyframe {k}: the wheel centre moved");
            assert!((q * axis - axis).norm() < 1e-6, "{node} keyframe {k}: the spin axis turned");
            let angle = q.angle();
            let turned = if want > std::f64::consts::PI { std::f64::consts::TAU - want } else { want };
            assert!((angle - turned).abs() < 1e-5, "{node} keyframe {k}: turned {angle} rad, not {turned}");
            assert_eq!(tr["spin"][node].1.len(), n);
            // The node's own translation stays put (its origin is the wheel centre), so a
            // viewer's interpolation between keyframes turns the wheel without moving it.
            let raw = t + q * rest_of(doc, node);
            assert!((raw - rest_of(doc, node)).norm() < 1e-7, "{node} keyframe {k}: the node's translation changes");
            if k == 1 {
                // Forward is glTF +Z (the design's x): the top of the wheel moves ahead.
                assert!((q * (top - w) + w - top).z > 0.05, "{node}: the wheel turns backwards");
            }
        }
    }
}

/// `roll` (with --mirror): the axle at 0 → +span → −span → 0 with the body fixed; at each keyframe
/// both wheel centres land where the reference's roll solution puts them, so that the ground
/// through the two contact points tilts by the keyframe's roll angle.
#[test]
fn roll_moves_the_wheels_as_the_reference_rolls_the_axle() {
    use crate::reference_roll::solve_roll;
    let bytes = export("designs/fsae-front.yaml", true);
    let gl = gltf::Gltf::from_slice(&bytes).unwrap();
    let tr = tracks(&gl.document, gl.blob.as_deref().unwrap());
    let (design, corner) = load(&root().join("designs/fsae-front.yaml"));
    let rd = to_ref(&design);
    let span = wishbone::sweep::roll_span_deg(&corner).unwrap();
    let values = wishbone::math::there_and_back(-span, span, wishbone::export::gltf::KEYFRAMES);
    assert!(span > 1.0);
    let mirror = |v: Vector3<f64>| Vector3::new(-v.x, v.y, v.z);
    for (k, phi) in values.iter().enumerate() {
        let x = solve_roll(&rd, 0.0, phi.to_radians()).unwrap_or_else(|| panic!("the reference rolls to {phi}°"));
        let (ql, tl) = tr["roll"]["wheel"].1[k];
        let (qr, trr) = tr["roll"]["right_wheel"].1[k];
        let left = ql * g(rd.wheel_center) + tl;
        let right = qr * mirror(g(rd.wheel_center)) + trr;
        assert!((left - g(x.left.wheel_center)).norm() * 1e3 < 2e-3, "keyframe {k} (roll {phi}°): left wheel {left:?}");
        assert!((right - mirror(g(x.right.wheel_center))).norm() * 1e3 < 2e-3, "keyframe {k} (roll {phi}°): right wheel {right:?}");
    }
}
