//! The golden tolerances, proved: each is loose enough for what may honestly change (another
//! backend, another run) and too tight for a broken picture. Every broken picture below must
//! fail the golden comparison its test uses: a part dropped, the colours shifted by 20 levels,
//! dimmer lighting, the camera turned by 1°, a ball joint or design-point marker of about
//! 150 px removed; for the charts, the colours shifted, a marker-sized patch erased, a curve
//! moved by a pixel; for the animation frames, the linkage 2 mm off, another frame's caption, a
//! 12 × 12 px patch erased; for the text strip, a digit changed, the glyphs without their
//! bearings, the text a pixel lower. Every golden in tests/golden/ is in one of these lists
//! (`every_golden_has_a_tolerance_proof`).
//!
//! `cargo test --release --test it -- --ignored measure_flip --nocapture` prints the numbers the
//! thresholds in render.rs and plot.rs were chosen from.

use crate::golden;
use crate::render::{renderer, scene, Mode, DESIGN, H, W};
use image::RgbaImage;
use nalgebra::{Rotation3, Vector3};
use wishbone::picture::diff::flip;
use wishbone::plot::{self, Chart, Figure};
use wishbone::render::{AdapterChoice, Renderer};
use wishbone::scene::{Camera, PartKind, Scene, SurfaceMetric, View};

/// The goldens of renders: (golden, design, mode, view), as render.rs draws them.
fn render_cases() -> Vec<(&'static str, &'static str, Mode, View)> {
    use Mode::*;
    vec![
        ("render_front", "fsae-front.yaml", DESIGN, View::Front),
        ("render_front_axle", "fsae-front.yaml", Pose { travel: 15.0, rack: 10.0, mirror: true }, View::Front),
        ("render_roll_axle", "fsae-front.yaml", Roll { roll: 2.0 }, View::Front),
        ("render_side", "fsae-front.yaml", DESIGN, View::Side),
        ("render_top", "fsae-front.yaml", DESIGN, View::Top),
        ("render_iso", "fsae-front.yaml", DESIGN, View::Iso),
        ("render_iso_rear", "fsae-rear.yaml", DESIGN, View::Iso),
        ("render_ghost_front", "fsae-front.yaml", Ghost, View::Front),
        ("render_ghost_iso", "road-front.yaml", Ghost, View::Iso),
        ("render_surface_camber", "fsae-front.yaml", Surface(SurfaceMetric::Camber), View::Iso),
        ("render_surface_toe", "road-front.yaml", Surface(SurfaceMetric::Toe), View::Iso),
        ("render_surface_travel", "fsae-rear.yaml", Surface(SurfaceMetric::Travel), View::Side),
        ("render_packaging_iso", "fsae-front.yaml", Packaged { travel: 30.0, rack: -30.0 }, View::Iso),
    ]
}

fn draw_with(r: &Renderer, s: &Scene, cam: &Camera) -> RgbaImage {
    r.render(s, cam, W, H).unwrap()
}

/// The camera turned by `deg` about the vertical through its eye.
fn turned(cam: &Camera, deg: f64) -> Camera {
    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians());
    Camera { forward: rot * cam.forward, up: rot * cam.up, ..*cam }
}

/// Every part's colour `levels` darker (of 255): dimmer lighting.
fn dimmer(s: &Scene, levels: f32) -> Scene {
    let mut s = s.clone();
    for p in &mut s.parts {
        for c in 0..3 {
            p.color[c] = (p.color[c] - levels / 255.0).max(0.0);
        }
    }
    s
}

/// Every channel of every pixel `levels` darker: the page (and all else) shifted.
fn shifted(img: &RgbaImage, levels: u8) -> RgbaImage {
    let mut out = img.clone();
    for p in out.pixels_mut() {
        for c in 0..3 {
            p[c] = p[c].saturating_sub(levels);
        }
    }
    out
}

/// Without the first part of `kind` (the scene order: for ball joints, the upper arm's inner
/// front pivot comes first; for markers on a surface, the design point).
fn without_first(s: &Scene, kind: PartKind) -> Scene {
    let mut s = s.clone();
    let i = s.parts.iter().position(|p| p.kind == kind).unwrap_or_else(|| panic!("no {kind:?} in the scene"));
    s.parts.remove(i);
    s
}

fn without_all(s: &Scene, kind: PartKind) -> Scene {
    let mut s = s.clone();
    s.parts.retain(|p| p.kind != kind);
    s
}

fn differing_pixels(a: &RgbaImage, b: &RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

fn stats(label: &str, a: &RgbaImage, b: &RgbaImage) {
    let m = flip(a, b).unwrap();
    println!(
        "{label:<44} px {:>6}  mean {:.6}  p99.9 {:.4}  p99.95 {:.4}  p99.99 {:.4}  max {:.4}",
        differing_pixels(a, b),
        m.mean(),
        m.percentile(0.999),
        m.percentile(0.9995),
        m.percentile(0.9999),
        m.max()
    );
}

#[test]
#[ignore = "prints the measurements behind the golden tolerances; run with --ignored --nocapture"]
fn measure_flip() {
    let vk = renderer();
    let gl = Renderer::with_backends(wgpu::Backends::GL, AdapterChoice::Cpu).ok();
    println!("Vulkan: {:?}; GL: {:?}", vk.info(), gl.as_ref().map(|g| g.info().clone()));
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let cam = Camera::for_scene(view, &s, W, H);
        let golden = image::open(crate::support::root().join(format!("tests/golden/{name}.png"))).unwrap().to_rgba8();
        let img = draw_with(vk, &s, &cam);
        stats(&format!("{name} vulkan vs golden"), &golden, &img);
        stats(&format!("{name} vulkan rerun"), &img, &draw_with(vk, &s, &cam));
        if let Some(gl) = &gl {
            stats(&format!("{name} gl vs golden"), &golden, &draw_with(gl, &s, &cam));
        }
        stats(&format!("{name} shift 20"), &golden, &shifted(&img, 20));
        stats(&format!("{name} dimmer 20"), &golden, &draw_with(vk, &dimmer(&s, 20.0), &cam));
        stats(&format!("{name} camera 1deg"), &golden, &draw_with(vk, &s, &turned(&cam, 1.0)));
        for kind in [PartKind::TieRod, PartKind::Knuckle, PartKind::BallJoint, PartKind::Marker, PartKind::Axes] {
            if s.parts.iter().any(|p| p.kind == kind) {
                stats(&format!("{name} without one {kind:?}"), &golden, &draw_with(vk, &without_first(&s, kind), &cam));
                stats(&format!("{name} without all {kind:?}"), &golden, &draw_with(vk, &without_all(&s, kind), &cam));
            }
        }
    }
}

/// The goldens of charts: (golden, chart, design, baseline), as plot.rs and actuation.rs draw them.
const CHART_CASES: [(&str, &str, &str, Option<&str>); 15] = [
    ("plot_camber_fsae_front", "camber", "fsae-front", None),
    ("plot_toe_fsae_front_vs_road_front", "toe", "fsae-front", Some("road-front")),
    ("plot_roll_centre_fsae_rear", "roll-centre", "fsae-rear", None),
    ("plot_steer_angle_road_front", "steer-angle", "road-front", None),
    ("plot_ackermann_fsae_front_vs_road_front", "ackermann", "fsae-front", Some("road-front")),
    ("plot_path_front_fsae_front", "path-front", "fsae-front", None),
    ("plot_path_side_fsae_front_vs_road_front", "path-side", "fsae-front", Some("road-front")),
    ("plot_surface_camber_fsae_front", "surface-camber", "fsae-front", None),
    ("plot_surface_wz_road_front_vs_fsae_front", "surface-wz", "road-front", Some("fsae-front")),
    ("plot_roll_camber_fsae_front", "roll-camber", "fsae-front", None),
    ("plot_roll_steer_road_front_vs_fsae_front", "roll-steer", "road-front", Some("fsae-front")),
    ("plot_roll_centre_path_fsae_rear", "roll-centre-path", "fsae-rear", None),
    ("plot_motion_ratio_fsae_front", "motion-ratio", "fsae-front", None),
    ("plot_damper_length_road_front", "damper-length", "road-front", None),
    ("plot_wheel_rate_fsae_front_vs_road_front", "wheel-rate", "fsae-front", Some("road-front")),
];

fn chart_figure(chart: &str, design: &str, baseline: Option<&str>) -> Figure {
    plot::figure(Chart::from_name(chart).unwrap(), &crate::plot::input(design, baseline)).unwrap()
}

fn draw_figure(fig: &Figure) -> RgbaImage {
    image::DynamicImage::ImageRgb8(plot::render_rgb(fig, crate::plot::GOLDEN_SIZE).unwrap()).to_rgba8()
}

/// Ways to break a chart, each a real change a reviewer would want to see: (what, figure).
fn broken_charts(fig: &Figure) -> Vec<(&'static str, Figure)> {
    let mut v = Vec::new();
    match fig {
        Figure::Lines(c) => {
            let mut f = c.clone();
            f.series.iter_mut().for_each(|s| s.design_point = None);
            v.push(("without the design-point markers", Figure::Lines(f)));
            let mut f = c.clone();
            let col = &mut f.series[0].color;
            (col.0, col.1, col.2) = (col.0.saturating_sub(20), col.1.saturating_sub(20), col.2.saturating_sub(20));
            v.push(("the curve's colour 20 levels darker", Figure::Lines(f)));
            // A curve moved by about one pixel: 1/400 of the axis span the points cover.
            let mut f = c.clone();
            let (lo, hi) = f.series[0].points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
            let dy = (hi - lo).max(1e-9) / 400.0;
            f.series[0].points.iter_mut().for_each(|p| p.1 += dy);
            v.push(("the curve moved by a pixel", Figure::Lines(f)));
            if c.series.len() > 1 {
                let mut f = c.clone();
                f.series.pop();
                v.push(("without the baseline", Figure::Lines(f)));
            }
        }
        Figure::Heat(h) => {
            let mut f = h.clone();
            let span = f.xs.last().unwrap() - f.xs[0];
            f.design_point.0 += span * 0.05;
            v.push(("the design-point marker moved by 5 % of the axis", Figure::Heat(f)));
            let mut f = h.clone();
            f.contours.remove(f.contours.len() / 2);
            v.push(("without one contour", Figure::Heat(f)));
            if h.baseline.is_some() {
                let mut f = h.clone();
                f.baseline = None;
                v.push(("without the baseline", Figure::Heat(f)));
            }
        }
    }
    v
}

/// Anti-aliasing rounding differently: every pixel that is not white moved by up to `levels`
/// per channel in a fixed pattern (what another platform's rasteriser might do to edges).
fn aa_noise(img: &RgbaImage, levels: u8) -> RgbaImage {
    let mut out = img.clone();
    let mut state = 0x2545_f491_u32;
    for p in out.pixels_mut() {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        if p[0] == 255 && p[1] == 255 && p[2] == 255 {
            continue;
        }
        let d = (state % (2 * levels as u32 + 1)) as i32 - levels as i32;
        for c in 0..3 {
            p[c] = (p[c] as i32 + d).clamp(0, 255) as u8;
        }
    }
    out
}

#[test]
#[ignore = "prints the measurements behind the chart tolerance; run with --ignored --nocapture"]
fn measure_flip_charts() {
    for (name, chart, design, baseline) in CHART_CASES {
        let fig = chart_figure(chart, design, baseline);
        let golden = image::open(crate::support::root().join(format!("tests/golden/{name}.png"))).unwrap().to_rgba8();
        let img = draw_figure(&fig);
        stats(&format!("{name} vs golden"), &golden, &img);
        stats(&format!("{name} aa noise 4"), &golden, &aa_noise(&img, 4));
        stats(&format!("{name} aa noise 8"), &golden, &aa_noise(&img, 8));
        stats(&format!("{name} shift 20"), &golden, &shifted(&img, 20));
        for (what, f) in broken_charts(&fig) {
            stats(&format!("{name} {what}"), &golden, &draw_figure(&f));
        }
    }
}

// --- renders ----------------------------------------------------------------------------------

/// Each broken render must fail `render::TOLERANCE` against its golden.
fn assert_fails(name: &str, what: &str, img: &RgbaImage) {
    let c = golden::compare_with(name, img, crate::render::TOLERANCE);
    eprintln!("{name} {what}: {}", c.summary(&crate::render::TOLERANCE));
    assert!(!c.within, "{name} {what} passes the render tolerance: {}", c.summary(&crate::render::TOLERANCE));
}

#[test]
fn the_render_goldens_pass_unbroken() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let c = golden::compare_with(name, &draw_with(renderer(), &s, &Camera::for_scene(view, &s, W, H)), crate::render::TOLERANCE);
        assert!(c.within, "{name}: {}", c.summary(&crate::render::TOLERANCE));
    }
}

#[test]
fn renders_shifted_by_20_levels_fail() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        assert_fails(name, "shifted by 20 levels", &shifted(&draw_with(renderer(), &s, &Camera::for_scene(view, &s, W, H)), 20));
    }
}

#[test]
fn renders_with_dimmer_lighting_fail() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        assert_fails(
            name,
            "with every part 20 levels darker",
            &draw_with(renderer(), &dimmer(&s, 20.0), &Camera::for_scene(view, &s, W, H)),
        );
    }
}

#[test]
fn renders_from_a_camera_turned_one_degree_fail() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let cam = turned(&Camera::for_scene(view, &s, W, H), 1.0);
        assert_fails(name, "seen from a camera turned by 1°", &draw_with(renderer(), &s, &cam));
    }
}

#[test]
fn renders_with_a_part_dropped_fail() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let cam = Camera::for_scene(view, &s, W, H);
        // The tie rod where there is one; on a surface, the x-y-z triad's first arrow.
        let kind = if s.parts.iter().any(|p| p.kind == PartKind::TieRod) { PartKind::TieRod } else { PartKind::Axes };
        // In the packaging view the tie rod's capsule covers its line: drop both there.
        let broken = match mode {
            Mode::Packaged { .. } => without_all(&s, kind),
            _ => without_first(&s, kind),
        };
        assert_fails(name, &format!("without its {kind:?}"), &draw_with(renderer(), &broken, &cam));
    }
}

/// The first marker of each scene (the contact patch's ball; on a surface, the design point):
/// 29 to 160 px in the poses, 64 to 72 px on the surfaces, measured.
#[test]
fn renders_without_a_marker_fail() {
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let cam = Camera::for_scene(view, &s, W, H);
        // In the packaging view the tyre solid hides the contact patch's ball: the pair's marks
        // are its markers there (all of them dropped).
        let broken = match mode {
            Mode::Packaged { .. } => without_all(&s, PartKind::Marker),
            _ => without_first(&s, PartKind::Marker),
        };
        let (whole, broken) = (draw_with(renderer(), &s, &cam), draw_with(renderer(), &broken, &cam));
        let px = differing_pixels(&whole, &broken);
        assert!(px >= 25, "{name}: the marker covers only {px} px: the test would prove nothing");
        assert_fails(name, &format!("without its first marker ({px} px)"), &broken);
    }
}

/// The surface views' own axes (λ and rack tick values, tick marks and titles drawn at the
/// surface's edges): a picture without them, or without either one, fails its golden.
#[test]
fn surface_renders_without_their_axis_labels_fail() {
    let mut tried = 0;
    for (name, file, mode, view) in render_cases().into_iter().filter(|c| c.0.starts_with("render_surface")) {
        let s = scene(file, &mode);
        let cam = Camera::for_scene(view, &s, W, H);
        assert!(!s.edge_axes.is_empty(), "{name} has no axes of its own");
        let mut broken = vec![("without its axis labels", Scene { edge_axes: Vec::new(), ..s.clone() })];
        for i in 0..s.edge_axes.len() {
            let mut b = s.clone();
            let gone = b.edge_axes.remove(i);
            broken.push((if gone.title.starts_with('λ') { "without its λ axis" } else { "without its rack axis" }, b));
        }
        for (what, b) in broken {
            assert_fails(name, what, &draw_with(renderer(), &b, &cam));
            tried += 1;
        }
    }
    // Three pictures without labels, two λ axes, two rack axes and the rear line's λ.
    assert_eq!(tried, 8);
}

/// Every ball joint of the front and side views removed in turn: each one that shows (25 px or
/// more) must fail, and at least one of them is of the 100–250 px the tolerance is meant for.
#[test]
fn renders_without_one_ball_joint_fail() {
    let mut sizes = Vec::new();
    for (name, file, mode, view) in render_cases().into_iter().filter(|c| c.0 == "render_front" || c.0 == "render_side") {
        let s = scene(file, &mode);
        let cam = Camera::for_scene(view, &s, W, H);
        let whole = draw_with(renderer(), &s, &cam);
        for (i, _) in s.parts.iter().enumerate().filter(|(_, p)| p.kind == PartKind::BallJoint) {
            let mut broken = s.clone();
            broken.parts.remove(i);
            let img = draw_with(renderer(), &broken, &cam);
            let px = differing_pixels(&whole, &img);
            if px >= 25 {
                assert_fails(name, &format!("without ball joint part #{i} ({px} px)"), &img);
                sizes.push(px);
            }
        }
    }
    assert!(sizes.iter().any(|px| (100..=250).contains(px)), "no ball joint of 100–250 px was removed: {sizes:?}");
    assert!(sizes.len() >= 6, "{sizes:?}");
}

/// The other side of the threshold: the same scenes through GL (llvmpipe) instead of Vulkan
/// (lavapipe) move edge pixels, and must still pass.
#[test]
fn renders_through_gl_pass() {
    let Ok(gl) = Renderer::with_backends(wgpu::Backends::GL, AdapterChoice::Cpu) else {
        return crate::support::skip("no GL adapter (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)");
    };
    let mut moved = 0;
    for (name, file, mode, view) in render_cases() {
        let s = scene(file, &mode);
        let img = draw_with(&gl, &s, &Camera::for_scene(view, &s, W, H));
        let c = golden::compare_with(name, &img, crate::render::TOLERANCE);
        assert!(c.within, "{name} through GL: {}", c.summary(&crate::render::TOLERANCE));
        moved += (c.max > 0.0) as usize;
    }
    assert!(moved >= 3, "GL drew the same pixels as Vulkan in all but {moved} scenes: this test proves nothing here");
}

// --- charts -----------------------------------------------------------------------------------

fn assert_chart_fails(name: &str, what: &str, img: &RgbaImage) {
    let c = golden::compare_with(name, img, crate::plot::TOLERANCE);
    eprintln!("{name} {what}: {}", c.summary(&crate::plot::TOLERANCE));
    assert!(!c.within, "{name} {what} passes the chart tolerance: {}", c.summary(&crate::plot::TOLERANCE));
}

#[test]
fn broken_charts_fail() {
    let mut tried = 0;
    for (name, chart, design, baseline) in CHART_CASES {
        let fig = chart_figure(chart, design, baseline);
        assert_chart_fails(name, "shifted by 20 levels", &shifted(&draw_figure(&fig), 20));
        for (what, f) in broken_charts(&fig) {
            assert_chart_fails(name, what, &draw_figure(&f));
            tried += 1;
        }
    }
    assert!(tried >= 25, "{tried}");
}

#[test]
fn charts_with_antialiasing_moved_by_four_levels_pass() {
    for (name, chart, design, baseline) in CHART_CASES {
        let img = aa_noise(&draw_figure(&chart_figure(chart, design, baseline)), 4);
        let c = golden::compare_with(name, &img, crate::plot::TOLERANCE);
        assert!(c.within, "{name}: {}", c.summary(&crate::plot::TOLERANCE));
        assert!(c.max > 0.0);
    }
}

// --- animation frames ---------------------------------------------------------------------------

/// The goldens of `animate --motion bump --frames 12 --size 400x300` (animate.rs): (golden, frame).
const ANIMATION_CASES: [(&str, usize); 3] = [("animate_bump_first", 0), ("animate_bump_full_bump", 3), ("animate_bump_full_droop", 9)];

/// The bump animation of the sample with `frames` frames at 400 × 300, as the `animate` command
/// makes it (its default iso view, 2.4 s a loop), drawn by `r` and decoded as a player shows it.
fn bump_frames(r: &Renderer, frames: usize) -> Vec<RgbaImage> {
    use wishbone::animate::{animate, Motion, Request};
    let (d, c) = wishbone::load(&crate::render::design("fsae-front.yaml")).unwrap();
    let req = Request { motion: Motion::Bump, frames, view: View::Iso, size: (400, 300), cycle_s: 2.4 };
    crate::animate::decode_apng(&animate(r, &d, &c, &req).unwrap()).3
}

/// The unquantized frames of the same animation with `frames` frames, as `animate::frames` draws
/// them for the encoder.
fn bump_frames_rgba(frames: usize) -> Vec<RgbaImage> {
    use wishbone::animate::{Motion, Request};
    let (d, c) = wishbone::load(&crate::render::design("fsae-front.yaml")).unwrap();
    let req = Request { motion: Motion::Bump, frames, view: View::Iso, size: (400, 300), cycle_s: 2.4 };
    wishbone::animate::frames(renderer(), &d, &c, &req).unwrap()
}

/// `img` in the colours of `palette_of` (each pixel its nearest, as the encoder maps them): a
/// frame as the golden animation's palette would draw it.
fn in_palette_of(img: &RgbaImage, palette_of: &[RgbaImage]) -> RgbaImage {
    let mut palette: Vec<[u8; 3]> = palette_of.iter().flat_map(|f| f.pixels().map(|p| [p[0], p[1], p[2]])).collect();
    palette.sort();
    palette.dedup();
    assert!(palette.len() <= 65, "{} colours", palette.len());
    let d2 = |a: [u8; 3], b: [u8; 3]| (0..3).map(|k| (a[k] as i32 - b[k] as i32).pow(2)).sum::<i32>();
    let mut out = img.clone();
    for p in out.pixels_mut() {
        let c = [p[0], p[1], p[2]];
        let best = *palette.iter().min_by_key(|q| d2(c, **q)).unwrap();
        *p = image::Rgba([best[0], best[1], best[2], 255]);
    }
    out
}

/// `img` with the bottom rows (the caption's band, 3/32 of the height) taken from `caption`.
fn with_caption_of(img: &RgbaImage, caption: &RgbaImage) -> RgbaImage {
    let mut out = img.clone();
    let top = img.height() - img.height() / 8;
    for y in top..img.height() {
        for x in 0..img.width() {
            out.put_pixel(x, y, *caption.get_pixel(x, y));
        }
    }
    out
}

/// `img` with the 12 × 12 px square of most ink (above the caption) painted white: a marker's
/// worth of the picture (144 px) gone.
fn without_inkiest_patch(img: &RgbaImage) -> RgbaImage {
    let ink = |x: u32, y: u32| {
        let p = img.get_pixel(x, y);
        765 - (p[0] as u32 + p[1] as u32 + p[2] as u32)
    };
    let (mut best, mut at) = (0, (0, 0));
    for y0 in (0..img.height() - img.height() / 8 - 12).step_by(4) {
        for x0 in (0..img.width() - 12).step_by(4) {
            let sum: u32 = (y0..y0 + 12).flat_map(|y| (x0..x0 + 12).map(move |x| (x, y))).map(|(x, y)| ink(x, y)).sum();
            if sum > best {
                (best, at) = (sum, (x0, y0));
            }
        }
    }
    let mut out = img.clone();
    for y in at.1..at.1 + 12 {
        for x in at.0..at.0 + 12 {
            out.put_pixel(x, y, image::Rgba([255, 255, 255, 255]));
        }
    }
    out
}

/// Each broken animation frame must fail `render::TOLERANCE` against its golden, and the frames
/// the goldens were made from must pass it.
#[test]
fn broken_animation_frames_fail() {
    let tol = crate::render::TOLERANCE;
    let frames = bump_frames(renderer(), 12);
    // Five times the frames: 2 mm a step, the same extremes and so the same camera; in the
    // 12-frame animation's palette (its own, chosen over 60 frames, fails by itself: FLIP mean
    // 0.0067, p99.99 0.17 for the first frame).
    let fine = bump_frames_rgba(60);
    for (name, k) in ANIMATION_CASES {
        let c = golden::compare_with(name, &frames[k], tol);
        assert!(c.within, "{name}: {}", c.summary(&tol));
        let c = golden::compare_with(name, &in_palette_of(&fine[5 * k], &frames), tol);
        eprintln!("{name} from 60 frames, in the golden's palette: {}", c.summary(&tol));
        assert!(c.within, "{name} from 60 frames, in the golden's palette: {}", c.summary(&tol));
        // The neighbouring frame 10 mm away, the neighbouring fine frame 2 mm away (each under
        // the right caption), and the caption of the neighbouring frame over the right picture.
        let (near, finer) = (if k == 0 { 1 } else { k - 1 }, if k == 0 { 1 } else { 5 * k - 1 });
        let broken = [
            ("shifted by 20 levels", shifted(&frames[k], 20)),
            ("the linkage 10 mm off", with_caption_of(&frames[near], &frames[k])),
            ("the linkage 2 mm off", with_caption_of(&in_palette_of(&fine[finer], &frames), &frames[k])),
            ("the caption of the frame 10 mm off", with_caption_of(&frames[k], &frames[near])),
            ("a 12 × 12 px patch of the most ink erased", without_inkiest_patch(&frames[k])),
        ];
        for (what, img) in broken {
            assert_fails(name, what, &img);
        }
    }
}

/// The other side: the animation drawn through GL (llvmpipe) instead of Vulkan passes.
#[test]
fn animation_frames_through_gl_pass() {
    let Ok(gl) = Renderer::with_backends(wgpu::Backends::GL, AdapterChoice::Cpu) else {
        return crate::support::skip("no GL adapter (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)");
    };
    let frames = bump_frames(&gl, 12);
    for (name, k) in ANIMATION_CASES {
        let c = golden::compare_with(name, &frames[k], crate::render::TOLERANCE);
        eprintln!("{name} through GL: {}", c.summary(&crate::render::TOLERANCE));
        assert!(c.within, "{name} through GL: {}", c.summary(&crate::render::TOLERANCE));
    }
}

// --- the text strip ---------------------------------------------------------------------------

/// The text strip (plot.rs) against the chart tolerance: anti-aliasing moved by four levels
/// passes; one digit changed, the glyphs placed without their side bearings (the defect the
/// golden is for), the text a pixel lower, and the colours shifted fail.
#[test]
fn broken_text_strips_fail() {
    use crate::plot::{text_strip, TEXT_STRIP, TOLERANCE};
    let name = "plot_text_strip";
    let good = text_strip(TEXT_STRIP, true, (8, 18));
    let c = golden::compare_with(name, &aa_noise(&good, 4), TOLERANCE);
    eprintln!("{name} aa noise 4: {}", c.summary(&TOLERANCE));
    assert!(c.within && c.max > 0.0, "{name} aa noise 4: {}", c.summary(&TOLERANCE));
    let broken = [
        ("with one digit changed (-0.0313)", text_strip(&TEXT_STRIP.replace("0312", "0313"), true, (8, 18))),
        ("without side bearings", text_strip(TEXT_STRIP, false, (8, 18))),
        ("a pixel lower", text_strip(TEXT_STRIP, true, (8, 19))),
        ("shifted by 20 levels", shifted(&good, 20)),
    ];
    for (what, img) in broken {
        assert_chart_fails(name, what, &img);
    }
}

// --- every golden -------------------------------------------------------------------------------

/// Every golden in tests/golden/ has its tolerance proved above: a new golden joins a list here.
#[test]
fn every_golden_has_a_tolerance_proof() {
    let mut proved: Vec<String> = render_cases().into_iter().map(|c| c.0.to_string()).collect();
    proved.extend(CHART_CASES.iter().map(|c| c.0.to_string()));
    proved.extend(ANIMATION_CASES.iter().map(|c| c.0.to_string()));
    proved.push("plot_text_strip".into());
    let mut unproved = Vec::new();
    for entry in std::fs::read_dir(crate::support::root().join("tests/golden")).unwrap() {
        let file = entry.unwrap().file_name().into_string().unwrap();
        let Some(name) = file.strip_suffix(".png") else { continue };
        if name.ends_with(".new") || name.ends_with(".diff") {
            continue; // a failed run's actual and difference images
        }
        if !proved.iter().any(|p| p == name) {
            unproved.push(name.to_string());
        }
    }
    unproved.sort();
    assert!(unproved.is_empty(), "goldens without a tolerance proof: {unproved:?}");
}
