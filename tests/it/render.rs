//! Headless renders: golden images of every view and mode, byte-identical reruns, the shaders'
//! validity, and the `render` and `diff` commands' exit statuses.
//!
//! The renders need a graphics adapter; without a GPU, Mesa's lavapipe (Debian:
//! `mesa-vulkan-drivers`). The backend is pinned to Vulkan (unless `WGPU_BACKEND` says otherwise)
//! and the adapter to the CPU one (`AdapterChoice::Cpu`, `WISHBONE_ADAPTER=cpu` for the binary),
//! so that the pixels are the ones the goldens were blessed with, on a machine with a GPU too.

use crate::golden;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use wishbone::picture::diff::Tolerance;
use wishbone::picture::{encode_png, to_rgb};
use wishbone::render::{AdapterChoice, Renderer, SHADERS};
use wishbone::scene::{default_surface, palette, Camera, Scene, SceneOptions, SurfaceMetric, View};

/// Golden tolerance (FLIP): a mean error of at most 0.002 and at most 0.1 at the 99.99th
/// percentile (all but the worst 31 of 640 × 480 pixels). On one machine and backend the renders
/// are byte-identical (tested below); the slack is for other CPUs and Mesa builds. Measured here
/// (`cargo test --release --test it -- --ignored measure_flip --nocapture`, 2×2 supersampled
/// renders): the same scenes through GL (llvmpipe) instead of Vulkan (lavapipe) reach a mean of
/// 0.00041 and 0.039 at p99.99 (max 0.13); a second run, 0. Broken pictures (tolerance.rs proves
/// each fails): the page 20 levels darker, mean ≥ 0.24; every part 20 levels darker, mean
/// ≥ 0.0044 and p99.99 ≥ 0.37; the camera turned 1°, mean ≥ 0.08; one marker removed, mean
/// 0.0001–0.0004, which only the percentile sees: p99.99 0.38–0.90. The animation frames (400 ×
/// 300, 64 colours) are held to it too: through GL, p99.99 ≤ 0.05; the linkage 2 mm off,
/// p99.99 ≥ 0.42; the caption of the frame 10 mm away, ≥ 0.73; a 12 × 12 px patch erased, ≥ 0.98.
pub(crate) const TOLERANCE: Tolerance = Tolerance { mean: 0.002, percentile: 0.9999, at_percentile: 0.1 };

pub(crate) const W: u32 = 640;
pub(crate) const H: u32 = 480;

pub(crate) fn design(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("designs").join(name)
}

/// One device for every render test in the process: the CPU adapter (lavapipe), so that a machine
/// with a GPU compares like with like. Vulkan is asked for by name rather than by setting
/// `WGPU_BACKEND`: the test threads run beside Mesa's, which read the environment (`getenv`), and
/// writing it there is a data race (and `unsafe` from edition 2024). A `WGPU_BACKEND` the run was
/// started with is still honoured.
pub(crate) fn renderer() -> &'static Renderer {
    static R: OnceLock<Renderer> = OnceLock::new();
    R.get_or_init(|| {
        let r = match std::env::var_os("WGPU_BACKEND") {
            None => Renderer::with_backends(wgpu::Backends::VULKAN, AdapterChoice::Cpu),
            Some(_) => Renderer::with_choice(AdapterChoice::Cpu),
        };
        r.unwrap_or_else(|e| panic!("{e}"))
    })
}

pub(crate) enum Mode {
    Pose {
        travel: f64,
        rack: f64,
        mirror: bool,
    },
    Ghost,
    Surface(SurfaceMetric),
    /// The whole axle rolled by `roll` degrees (docs/roll.md), at rack 0.
    Roll {
        roll: f64,
    },
    /// The packaging solids at (travel, rack), both clearances' pairs marked (docs/packaging.md).
    Packaged {
        travel: f64,
        rack: f64,
    },
}

pub(crate) fn scene(file: &str, mode: &Mode) -> Scene {
    let (d, c) = wishbone::load(&design(file)).unwrap();
    match mode {
        Mode::Pose { travel, rack, mirror } => {
            let pose = c.pose_at_travel(*travel, *rack).unwrap();
            Scene::from_pose(&d, &c, &pose, SceneOptions { mirror: *mirror, ..Default::default() })
        }
        Mode::Ghost => Scene::ghosted(&d, &c, c.design_pose(), SceneOptions::default()).unwrap(),
        Mode::Surface(m) => Scene::surface(&d, &c, &default_surface(&d, &c).unwrap(), *m),
        Mode::Roll { roll } => {
            Scene::rolled(&d, &c, &c.roll_point(*roll, 0.0).unwrap(), SceneOptions { mirror: true, ..Default::default() })
        }
        Mode::Packaged { travel, rack } => {
            use wishbone::scene::packaging::Mark;
            let pose = c.pose_at_travel(*travel, *rack).unwrap();
            Scene::packaged(&d, &c, &pose, SceneOptions::default(), &[Mark::Wheel, Mark::Link])
        }
    }
}

fn draw(file: &str, mode: &Mode, view: View) -> image::RgbaImage {
    let s = scene(file, mode);
    let cam = Camera::for_scene(view, &s, W, H);
    renderer().render(&s, &cam, W, H).unwrap()
}

pub(crate) const DESIGN: Mode = Mode::Pose { travel: 0.0, rack: 0.0, mirror: false };

#[test]
fn render_front() {
    golden::check("render_front", &draw("fsae-front.yaml", &DESIGN, View::Front), TOLERANCE);
}

#[test]
fn render_front_axle() {
    let mode = Mode::Pose { travel: 15.0, rack: 10.0, mirror: true };
    golden::check("render_front_axle", &draw("fsae-front.yaml", &mode, View::Front), TOLERANCE);
}

/// The whole axle rolled 2° (left side up): the ground line tilted, the roll centre marked.
#[test]
fn render_roll_axle() {
    golden::check("render_roll_axle", &draw("fsae-front.yaml", &Mode::Roll { roll: 2.0 }, View::Front), TOLERANCE);
}

#[test]
fn render_side() {
    golden::check("render_side", &draw("fsae-front.yaml", &DESIGN, View::Side), TOLERANCE);
}

#[test]
fn render_top() {
    golden::check("render_top", &draw("fsae-front.yaml", &DESIGN, View::Top), TOLERANCE);
}

#[test]
fn render_iso() {
    golden::check("render_iso", &draw("fsae-front.yaml", &DESIGN, View::Iso), TOLERANCE);
}

#[test]
fn render_iso_rear() {
    golden::check("render_iso_rear", &draw("fsae-rear.yaml", &DESIGN, View::Iso), TOLERANCE);
}

#[test]
fn render_ghost_front() {
    golden::check("render_ghost_front", &draw("fsae-front.yaml", &Mode::Ghost, View::Front), TOLERANCE);
}

#[test]
fn render_ghost_iso() {
    golden::check("render_ghost_iso", &draw("road-front.yaml", &Mode::Ghost, View::Iso), TOLERANCE);
}

#[test]
fn render_surface_camber() {
    let img = draw("fsae-front.yaml", &Mode::Surface(SurfaceMetric::Camber), View::Iso);
    golden::check("render_surface_camber", &img, TOLERANCE);
}

#[test]
fn render_surface_toe() {
    let img = draw("road-front.yaml", &Mode::Surface(SurfaceMetric::Toe), View::Iso);
    golden::check("render_surface_toe", &img, TOLERANCE);
}

#[test]
fn render_surface_travel() {
    let img = draw("fsae-rear.yaml", &Mode::Surface(SurfaceMetric::Travel), View::Side);
    golden::check("render_surface_travel", &img, TOLERANCE);
}

/// The 3D surface view spans the λ range of the 2D surface charts, to the last bit, and the
/// design's rack range.
#[test]
fn surface_view_spans_the_surface_charts_lambda_range() {
    for name in ["fsae-front", "road-front"] {
        let (d, c) = wishbone::load(&design(&format!("{name}.yaml"))).unwrap();
        let s = default_surface(&d, &c).unwrap();
        let wishbone::plot::Figure::Heat(chart) =
            wishbone::plot::figure(wishbone::plot::Chart::SurfaceCamber, &crate::plot::input(name, None)).unwrap()
        else {
            panic!("the camber surface chart is not a heat map")
        };
        assert_eq!((s.lambdas_deg[0], *s.lambdas_deg.last().unwrap()), (chart.xs[0], *chart.xs.last().unwrap()), "{name}: λ");
        assert_eq!((s.racks[0], *s.racks.last().unwrap()), (chart.ys[0], *chart.ys.last().unwrap()), "{name}: rack");
    }
}

#[test]
fn render_is_byte_identical_in_one_process() {
    let a = encode_png(&to_rgb(&draw("fsae-front.yaml", &Mode::Ghost, View::Iso))).unwrap();
    // Another size in between, so the second frame gets fresh targets.
    let _ = draw("fsae-front.yaml", &DESIGN, View::Top);
    let b = encode_png(&to_rgb(&draw("fsae-front.yaml", &Mode::Ghost, View::Iso))).unwrap();
    assert!(a == b, "two renders of one scene differ");
}

fn wishbone() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    crate::support::pin_adapter(&mut c);
    c
}

#[test]
fn render_is_byte_identical_across_processes() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let out = dir.path().join(name);
        let st = wishbone()
            .args(["render", design("fsae-front.yaml").to_str().unwrap(), "--view", "iso", "--ghost", "--size", "320x240", "-o"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(st.status.success(), "render failed: {}", String::from_utf8_lossy(&st.stderr));
        std::fs::read(out).unwrap()
    };
    let (a, b) = (run("a.png"), run("b.png"));
    assert!(a == b, "two processes rendered different bytes");
    let img = image::load_from_memory(&a).unwrap();
    assert_eq!((img.width(), img.height()), (320, 240));
}

#[test]
fn render_command_reports_bad_input_and_missing_adapters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let front = design("fsae-front.yaml");
    // A pose the linkage cannot reach: bad input, 2.
    let st = wishbone().args(["render", front.to_str().unwrap(), "--travel", "900", "-o"]).arg(&out).output().unwrap();
    assert_eq!(st.status.code(), Some(2), "{}", String::from_utf8_lossy(&st.stderr));
    let st = wishbone().args(["render", front.to_str().unwrap(), "--size", "0x10", "-o"]).arg(&out).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    // No backend that can exist here: environment, 3, naming the package to install.
    let st = wishbone().env("WGPU_BACKEND", "metal").args(["render", front.to_str().unwrap(), "-o"]).arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(st.status.code(), Some(3), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
    assert!(!out.exists(), "nothing is written when rendering fails");
}

#[test]
fn every_shader_validates_with_naga() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files: Vec<_> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "wgsl")).collect();
    files.sort();
    assert!(!files.is_empty());
    for path in &files {
        let src = std::fs::read_to_string(path).unwrap();
        let module = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
    }
    // The renderer compiles in exactly these files.
    let names: Vec<_> = files.iter().map(|p| p.file_name().unwrap().to_str().unwrap().to_string()).collect();
    for (name, src) in SHADERS {
        assert!(names.contains(&name.to_string()), "{name} is not in shaders/");
        assert_eq!(std::fs::read_to_string(dir.join(name)).unwrap(), src);
    }
}

fn gradient(w: u32, h: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| image::Rgba([(x * 4) as u8, (y * 5) as u8, 128, 255]))
}

#[test]
fn diff_command_exit_statuses() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let a = gradient(60, 40);
    a.save(p("a.png")).unwrap();
    let mut b = a.clone();
    for x in 0..20 {
        b.put_pixel(x, 0, image::Rgba([255, 0, 0, 255]));
    }
    b.save(p("b.png")).unwrap();
    gradient(60, 41).save(p("tall.png")).unwrap();
    std::fs::write(p("junk.png"), b"not a png").unwrap();
    let diff = |args: &[&Path], extra: &[&str]| {
        let out = wishbone().arg("diff").args(args).args(extra).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stdout).to_string(), String::from_utf8_lossy(&out.stderr).to_string())
    };

    let (code, stdout, _) = diff(&[&p("a.png"), &p("a.png")], &[]);
    assert_eq!(code, Some(0));
    assert_eq!(stdout.lines().count(), 1);
    assert!(stdout.starts_with("match: FLIP mean 0.000000"), "{stdout}");

    // --metric pixel: 20 of 2400 pixels (0.83 %) differ: outside the default 0.1 %, inside 1 %.
    let out = p("d.png");
    let (code, stdout, _) = diff(&[&p("a.png"), &p("b.png")], &["--metric", "pixel", "--diff-out", out.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.contains("20 of 2400 pixels differ"), "{stdout}");
    assert_eq!(image::open(&out).unwrap().to_rgba8().get_pixel(0, 0), &image::Rgba([230, 20, 20, 255]));
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--metric", "pixel", "--tolerance", "8/1%"]).0, Some(0));
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--metric", "pixel", "--tolerance", "255"]).0, Some(0));

    // FLIP, the default: a red streak of 20 px is far over the renders' p99.99 bound, and the
    // diff image is the error map (bright on the streak, dark elsewhere).
    let (code, stdout, _) = diff(&[&p("a.png"), &p("b.png")], &["--diff-out", out.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{stdout}");
    assert!(stdout.starts_with("differ: FLIP mean") && stdout.contains("p99.99"), "{stdout}");
    let map = image::open(&out).unwrap().to_rgba8();
    let luma = |x, y| map.get_pixel(x, y).0[..3].iter().map(|&c| c as u32).sum::<u32>();
    assert!(luma(5, 0) > 200 && luma(50, 30) < 40, "{} {}", luma(5, 0), luma(50, 30));
    // Within a looser FLIP bound; a mean bound alone (the streak barely moves the mean).
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--tolerance", "mean=0.5,p99=1"]).0, Some(0));
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--tolerance", "mean=0.1"]).0, Some(0));
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--tolerance", "mean=0.0001"]).0, Some(1));
    // Without --diff-out the diff image goes beside ACTUAL.
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &[]).0, Some(1));
    assert!(p("b.diff.png").exists());
    // A tolerance in the other metric's form is bad input, naming the flag.
    for (metric, tol) in [("flip", "8/0.1%"), ("pixel", "mean=0.1"), ("flip", "mean=2")] {
        let (code, _, stderr) = diff(&[&p("a.png"), &p("b.png")], &["--metric", metric, "--tolerance", tol]);
        assert_eq!(code, Some(2), "{metric} {tol}: {stderr}");
        assert!(stderr.contains("--tolerance"), "{stderr}");
    }

    for (args, why) in [
        (vec![p("a.png"), p("tall.png")], "differ in size"),
        (vec![p("a.png"), p("missing.png")], "missing.png"),
        (vec![p("junk.png"), p("a.png")], "junk.png"),
    ] {
        let refs: Vec<&Path> = args.iter().map(|x| x.as_path()).collect();
        let (code, _, stderr) = diff(&refs, &[]);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(stderr.contains(why), "{stderr}");
    }
    assert_eq!(diff(&[&p("a.png"), &p("b.png")], &["--metric", "pixel", "--tolerance", "8/300%"]).0, Some(2));
}

/// The rows of `img` in the key's text column (right of the swatches, `x0..x1`) that hold ink
/// (a pixel darker than 140 in every channel: the key's INK, not its anti-aliased fringe), as runs
/// of consecutive rows: one run a line of the key, each its height in px.
fn ink_runs(img: &image::RgbaImage, x0: u32, x1: u32, y1: u32) -> Vec<(u32, u32)> {
    let inked = |y: u32| (x0..x1.min(img.width())).any(|x| img.get_pixel(x, y).0[..3].iter().all(|&c| c < 140));
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for y in 0..y1.min(img.height()) {
        if inked(y) {
            match runs.last_mut() {
                Some((start, len)) if *start + *len == y => *len += 1,
                _ => runs.push((y, 1)),
            }
        }
    }
    runs
}

/// The top left corner of the key's first swatch (the upper arm's colour, a cap height square of
/// exactly its colour: the parts are shaded, so only the swatch is flat), scanning rows from the top.
pub(crate) fn find_key_swatch(img: &image::RgbaImage) -> Option<(u32, u32)> {
    let c = palette::KEY[0].2;
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    let want = [b(c[0]), b(c[1]), b(c[2]), 255];
    let side = 8;
    let flat = |x: u32, y: u32| (0..side).all(|dy| (0..side).all(|dx| img.get_pixel(x + dx, y + dy).0 == want));
    (0..img.height() - side).flat_map(|y| (0..img.width() - side).map(move |x| (x, y))).find(|&(x, y)| flat(x, y))
}

/// Issue 25: the key reads at the page's 11 px small print in the views at the size the page
/// shows them. Measured in the picture: each line of the key is a run of inked rows, and the
/// the key's 'push/pull rod' (the l's ascender to the p's descender, 0.968 em in DejaVu Sans) is
/// at least 11 px, so the em is at least 11.4 px. The key as it was (9.6 px type, an 8.2 px em)
/// measured 8 px and fails. The key is found by its first swatch (it goes where it hides the
/// least of the drawing); returns where that is.
pub(crate) fn assert_key_reads_at_11_px(img: &image::RgbaImage, entries: usize, what: &str) -> (u32, u32) {
    let (sx, sy) = find_key_swatch(img).unwrap_or_else(|| panic!("{what}: no key swatch in the picture"));
    // The key's text starts right of its swatches (a cap height wide, 5 px gap); its box starts
    // 8 px above the first swatch. Runs of one or two rows are the dots of i's (the key's lines
    // are 3 px apart or less).
    // Its lines are 13 px apart at the views' size: the box ends 13 px a line below its top.
    let top = sy.saturating_sub(8);
    let bottom = sy + 13 * entries as u32 + 2;
    let runs: Vec<_> = ink_runs(img, sx + 16, sx + 122, bottom).into_iter().filter(|r| r.0 >= top && r.1 > 2).collect();
    assert_eq!(runs.len(), entries, "{what}: {} lines of ink in the key, {entries} entries: {runs:?}", runs.len());
    let rod = palette::KEY.iter().position(|e| e.1 == "push/pull rod").unwrap();
    assert!(runs[rod].1 >= 11, "{what}: the key's 'push/pull rod' is {} px of ink: {runs:?}", runs[rod].1);
    (sx, sy)
}

#[test]
fn the_key_reads_at_11_px_in_the_views() {
    let (w, h) = wishbone::report::views::VIEW_SIZE;
    assert!(wishbone::render::overlay_type_px(h) / 1.164 >= 11.0, "the type's em");
    for view in [View::Front, View::Iso] {
        let s = scene("fsae-front.yaml", &DESIGN);
        let cam = Camera::for_scene(view, &s, w, h);
        let img = renderer().render(&s, &cam, w, h).unwrap();
        // fsae-front's key: 13 entries (its anti-roll bar and drop link among them).
        let at = assert_key_reads_at_11_px(&img, 13, view.name());
        // Where the overlay says it puts the key (its box 3 px outside the first swatch).
        let (kx, ky, _, _) = wishbone::render::key_box(&s, &cam, w, h).unwrap();
        assert_eq!((at.0 as i64 - 3, at.1 as i64 - 3), (kx, ky), "{}", view.name());
    }
}

/// The key goes where it hides no joint (issue 25: in fsae-front's and fsae-rear's front views the
/// top left key covered the damper's chassis end): in every view of every bundled design, no
/// joint ball projects inside the key's box, and in those two front views the top left box would
/// have covered one (so this fails on the old fixed placement; seen failing so).
#[test]
fn the_key_hides_no_joint() {
    use wishbone::scene::{PartKind, Shape};
    let (w, h) = wishbone::report::views::VIEW_SIZE;
    let mut moved = 0;
    for file in ["fsae-front.yaml", "fsae-rear.yaml", "road-front.yaml"] {
        let s = scene(file, &DESIGN);
        for view in [View::Front, View::Side, View::Top, View::Iso] {
            let cam = Camera::for_scene(view, &s, w, h);
            let (kx, ky, kw, kh) = wishbone::render::key_box(&s, &cam, w, h).unwrap();
            let inside = |(x0, y0): (i64, i64), p: &wishbone::math::Point3| {
                let q = cam.project(p);
                let (x, y) = ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64);
                x >= x0 as f64 && x <= (x0 + kw) as f64 && y >= y0 as f64 && y <= (y0 + kh) as f64
            };
            let joints: Vec<_> = s
                .parts
                .iter()
                .filter(|p| !matches!(p.kind, PartKind::Marker | PartKind::Axes))
                .filter_map(|p| match &p.shape {
                    Shape::Sphere { center, .. } => Some(*center),
                    _ => None,
                })
                .collect();
            assert!(joints.len() >= 6, "{file}: {} joints", joints.len());
            for j in &joints {
                assert!(!inside((kx, ky), j), "{file} {}: the key at ({kx}, {ky}) hides the joint at {j:?}", view.name());
            }
            if view == View::Front && file != "road-front.yaml" {
                assert!(joints.iter().any(|j| inside((5, 5), j)), "{file}: the top left hides no joint: this proves nothing");
                moved += 1;
            }
        }
    }
    assert_eq!(moved, 2);
}

/// The front and side views' dimensions are drawn where the scene's points project: the scrub
/// radius's and trail's extension lines rise from G and C on the ground (and the foot of the
/// other on its line), the angles' rays from G and C; each label inside the picture and clear of
/// the others; and the lines are in the picture's pixels (the overlay's ink on them).
#[test]
fn dimensions_are_drawn_on_the_projected_points() {
    use wishbone::scene::DimensionShape;
    let (w, h) = wishbone::report::views::VIEW_SIZE;
    let (d, c) = wishbone::load(&design("fsae-front.yaml")).unwrap();
    let pose = *c.design_pose();
    let s = Scene::from_pose(&d, &c, &pose, SceneOptions::default());
    for view in [View::Front, View::Side, View::Top] {
        let cam = Camera::for_scene(view, &s, w, h);
        let px = |p: &wishbone::math::Point3| {
            let q = cam.project(p);
            ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
        };
        let placed = wishbone::render::annotations(&s, &cam, w, h);
        let dims: Vec<_> = s.dimensions.iter().filter(|x| x.view == view).collect();
        assert_eq!(placed.len(), dims.len(), "{}: {placed:?}", view.name());
        assert_eq!(
            dims.len(),
            match view {
                View::Front => 3,
                View::Side => 2,
                _ => 0,
            },
            "{}",
            view.name()
        );
        let img = renderer().render(&s, &cam, w, h).unwrap();
        let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) < 1e-6;
        for (dim, a) in dims.iter().zip(&placed) {
            assert_eq!(a.text, dim.label);
            let (x, y, rw, rh) = a.rect;
            assert!(x >= 0 && y >= 0 && x + rw <= w as i64 && y + rh <= h as i64, "{}: `{}` at {:?}", view.name(), a.text, a.rect);
            let ends: Vec<(f64, f64)> = match &dim.shape {
                DimensionShape::Angle { vertex, from, to, length, .. } => {
                    vec![px(vertex), px(&(vertex + from * *length)), px(&(vertex + to * *length))]
                }
                DimensionShape::Distance { a, b, .. } => vec![px(a), px(b)],
            };
            for e in &ends {
                assert!(
                    a.lines.iter().any(|l| near(l.0, *e) || near(l.1, *e)),
                    "{}: `{}` has no line ending at {e:?}",
                    view.name(),
                    a.text
                );
            }
            // Ink on the line it drew first (an extension line, or the reference ray).
            let ((x0, y0), (x1, y1)) = a.lines[0];
            let (mx, my) = ((x0 + (x1 - x0) * 0.3).round() as u32, (y0 + (y1 - y0) * 0.3).round() as u32);
            let p = img.get_pixel(mx, my).0;
            assert!(p[..3].iter().all(|&c| c < 90), "{}: `{}`: no ink at ({mx}, {my}) on its line: {p:?}", view.name(), a.text);
        }
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                let (p, q) = (a.rect, b.rect);
                let clear = p.0 + p.2 <= q.0 || q.0 + q.2 <= p.0 || p.1 + p.3 <= q.1 || q.1 + q.3 <= p.1;
                assert!(clear, "{}: `{}` {p:?} overlaps `{}` {q:?}", view.name(), a.text, b.text);
            }
        }
    }
}

/// The ghosted view names its poses in the picture: each label's leader starts at its ghost's
/// point as projected, and its box is in the picture, clear of the other names.
#[test]
fn the_ghosted_view_names_its_poses() {
    let (w, h) = wishbone::report::views::VIEW_SIZE;
    for file in ["fsae-front.yaml", "road-front.yaml", "fsae-rear.yaml"] {
        let s = scene(file, &Mode::Ghost);
        let cam = Camera::for_scene(View::Iso, &s, w, h);
        let placed = wishbone::render::annotations(&s, &cam, w, h);
        assert_eq!(placed.len(), s.labels.len(), "{file}");
        assert!(s.labels.len() >= 2);
        for (l, a) in s.labels.iter().zip(&placed) {
            assert_eq!(a.text, l.text);
            let q = cam.project(&l.at);
            let at = ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64);
            assert!((a.lines[0].0 .0 - at.0).hypot(a.lines[0].0 .1 - at.1) < 1e-6, "{file}: `{}`'s leader", l.text);
            let (x, y, rw, rh) = a.rect;
            assert!(x >= 0 && y >= 0 && x + rw <= w as i64 && y + rh <= h as i64, "{file}: `{}` at {:?}", a.text, a.rect);
        }
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                let (p, q) = (a.rect, b.rect);
                assert!(
                    p.0 + p.2 <= q.0 || q.0 + q.2 <= p.0 || p.1 + p.3 <= q.1 || q.1 + q.3 <= p.1,
                    "{file}: `{}` overlaps `{}`",
                    a.text,
                    b.text
                );
            }
        }
    }
}
