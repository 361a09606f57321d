//! Charts (`wishbone plot`): goldens for each family with and without a baseline, every chart of
//! every example design in both formats, byte-identical reruns, honest axis spans, exit codes.

use crate::golden;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex, OnceLock};
use wishbone::picture::diff::Tolerance;
use wishbone::plot::{self, Chart, Family, Figure, Format, PlotError, PlotInput, Subject, CATALOGUE};

/// Golden tolerance (FLIP): a mean error of at most 0.02 and at most 0.15 at the 99.99th
/// percentile (all but the worst 29 of 640 × 448 pixels). Charts are drawn on the CPU by plotters
/// and ab_glyph, the same bytes every run; the slack is for another platform's libm and
/// rasteriser rounding an edge's coverage differently. Measured here (`cargo test --release
/// --test it -- --ignored measure_flip_charts --nocapture`): every non-white pixel moved by up to
/// ±4 levels reaches a mean of 0.018 and 0.10 at p99.99; the two heat maps drawn with the renders'
/// viridis instead of their old 8-bit table of it (one or two levels on 39–46 % of the pixels)
/// reached a mean of 0.019–0.023 and 0.07 at p99.99 against their old goldens, so those were
/// re-blessed. Broken charts (tolerance.rs proves each fails): the page 20 levels
/// darker, mean ≥ 0.24; a curve 20 levels darker, p99.99 ≥ 0.25; the design-point markers
/// removed (≈ 110–140 px), p99.99 ≥ 0.84; a curve moved by one pixel, p99.99 ≥ 0.47.
pub(crate) const TOLERANCE: Tolerance = Tolerance { mean: 0.02, percentile: 0.9999, at_percentile: 0.15 };

/// Goldens are smaller than the default size to keep the repository light.
pub(crate) const GOLDEN_SIZE: (u32, u32) = (640, 448);

fn design(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("designs").join(format!("{name}.yaml"))
}

/// Each example design loaded once, its sweeps shared by every test (a debug build solves slowly).
fn subject(name: &str) -> Arc<Subject> {
    static CACHE: OnceLock<Mutex<HashMap<String, Arc<Subject>>>> = OnceLock::new();
    let mut cache = CACHE.get_or_init(Default::default).lock().unwrap();
    cache.entry(name.to_string()).or_insert_with(|| Arc::new(Subject::load(&design(name)).unwrap())).clone()
}

pub(crate) fn input(name: &str, baseline: Option<&str>) -> PlotInput {
    PlotInput::new(subject(name), baseline.map(subject))
}

fn designs() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("designs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    v.sort();
    v
}

pub(crate) fn golden_chart(golden_name: &str, chart: &str, design: &str, baseline: Option<&str>) {
    let chart = Chart::from_name(chart).unwrap();
    let img = plot::render_image(chart, &input(design, baseline), GOLDEN_SIZE).unwrap();
    golden::check(golden_name, &img, TOLERANCE);
}

#[test]
fn golden_plot_travel_camber() {
    golden_chart("plot_camber_fsae_front", "camber", "fsae-front", None);
}

#[test]
fn golden_plot_travel_toe_with_baseline_and_target() {
    golden_chart("plot_toe_fsae_front_vs_road_front", "toe", "fsae-front", Some("road-front"));
}

#[test]
fn golden_plot_travel_roll_centre() {
    golden_chart("plot_roll_centre_fsae_rear", "roll-centre", "fsae-rear", None);
}

#[test]
fn golden_plot_roll_camber() {
    golden_chart("plot_roll_camber_fsae_front", "roll-camber", "fsae-front", None);
}

#[test]
fn golden_plot_roll_steer_with_baseline() {
    golden_chart("plot_roll_steer_road_front_vs_fsae_front", "roll-steer", "road-front", Some("fsae-front"));
}

#[test]
fn golden_plot_roll_centre_path() {
    golden_chart("plot_roll_centre_path_fsae_rear", "roll-centre-path", "fsae-rear", None);
}

#[test]
fn golden_plot_steer_angle() {
    golden_chart("plot_steer_angle_road_front", "steer-angle", "road-front", None);
}

#[test]
fn golden_plot_steer_ackermann_with_baseline() {
    golden_chart("plot_ackermann_fsae_front_vs_road_front", "ackermann", "fsae-front", Some("road-front"));
}

#[test]
fn golden_plot_path_front() {
    golden_chart("plot_path_front_fsae_front", "path-front", "fsae-front", None);
}

#[test]
fn golden_plot_path_side_with_baseline() {
    golden_chart("plot_path_side_fsae_front_vs_road_front", "path-side", "fsae-front", Some("road-front"));
}

#[test]
fn golden_plot_surface_camber() {
    golden_chart("plot_surface_camber_fsae_front", "surface-camber", "fsae-front", None);
}

#[test]
fn golden_plot_surface_wz_with_baseline() {
    golden_chart("plot_surface_wz_road_front_vs_fsae_front", "surface-wz", "road-front", Some("fsae-front"));
}

#[test]
fn every_chart_renders_for_every_design_as_png_and_svg() {
    let mut drawn = 0;
    for path in designs() {
        let input = PlotInput::new(subject(path.file_stem().unwrap().to_str().unwrap()), None::<Arc<Subject>>);
        for info in CATALOGUE {
            match info.chart.not_applicable(&input.main.design) {
                Some(_) => {
                    let e = plot::draw(info.chart, &input, (800, 560), Format::Png).unwrap_err();
                    assert!(matches!(e, PlotError::NotApplicable { .. }), "{}: {e}", info.name);
                }
                None => {
                    let png = plot::draw(info.chart, &input, (800, 560), Format::Png)
                        .unwrap_or_else(|e| panic!("{} on {}: {e}", info.name, path.display()));
                    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{}", info.name);
                    let img = image::load_from_memory(&png).unwrap();
                    assert_eq!((img.width(), img.height()), (800, 560));
                    let svg = String::from_utf8(plot::draw(info.chart, &input, (800, 560), Format::Svg).unwrap()).unwrap();
                    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{}", info.name);
                    assert!(svg.contains("font-family=\"sans-serif\""), "{}: the SVG names its font family", info.name);
                    drawn += 1;
                }
            }
        }
    }
    // fsae-front and road-front: all but anti-squat; fsae-rear: the travel, path and roll families
    // but anti-dive.
    assert_eq!(drawn, 2 * (CATALOGUE.len() - 1) + 13 + 3);
}

#[test]
fn a_rerun_gives_the_same_bytes() {
    // Fresh subjects each time: nothing carried over from the first draw but the inputs.
    let fresh = |baseline: Option<&str>| PlotInput::new(Subject::load(&design("fsae-front")).unwrap(), baseline.map(subject));
    for (chart, baseline) in [("camber", None), ("steer-angle", Some("road-front")), ("surface-toe", None)] {
        let chart = Chart::from_name(chart).unwrap();
        let (first, second) = (fresh(baseline), fresh(baseline));
        for format in [Format::Png, Format::Svg] {
            let a = plot::draw(chart, &first, (800, 560), format).unwrap();
            let b = plot::draw(chart, &second, (800, 560), format).unwrap();
            assert!(a == b, "{chart:?} {format:?} differs between runs");
        }
    }
}

#[test]
fn flat_curves_keep_their_minimum_span() {
    // Scrub radius of the road design barely moves with travel: at least 10 mm is shown, so
    // it reads as the flat line it is.
    let spans =
        [("camber", 1.0), ("toe", 0.5), ("caster", 1.0), ("kpi", 1.0), ("scrub-radius", 10.0), ("half-track", 10.0), ("camber-gain", 0.02)];
    for d in ["fsae-front", "fsae-rear", "road-front"] {
        let input = input(d, None);
        for (name, min) in spans {
            let Figure::Lines(c) = plot::figure(Chart::from_name(name).unwrap(), &input).unwrap() else { panic!("{name} is a line chart") };
            let (x, y) = c.axes();
            assert!(y.max - y.min >= min - 1e-12, "{d} {name}: y span {} < {min}", y.max - y.min);
            assert!(y.ticks.len() >= 3 && y.ticks.len() <= 11, "{d} {name}: {} ticks", y.ticks.len());
            let (lo, hi) = (input.main.design.travel.droop, input.main.design.travel.bump);
            assert!(x.min <= -lo && x.max >= hi, "{d} {name}: the x axis holds the travel sweep");
        }
    }
}

#[test]
fn targets_are_drawn_as_bands_and_baselines_add_series() {
    let Figure::Lines(toe) = plot::figure(Chart::Toe, &input("fsae-front", Some("road-front"))).unwrap() else { panic!() };
    assert_eq!(toe.series.len(), 2, "design and baseline");
    assert_eq!(toe.bands.len(), 1, "fsae-front's toe target over travel");
    assert_eq!(toe.bands[0].y, (-0.1, 0.1));
    assert!(toe.bands[0].x.is_none(), "a travel target spans the chart");
    let Figure::Lines(gain) = plot::figure(Chart::CamberGain, &input("fsae-front", None)).unwrap() else { panic!() };
    assert!(gain.bands[0].x.is_some(), "a target at design is marked at the design point");
    let Figure::Lines(steer) = plot::figure(Chart::SteerAngle, &input("fsae-front", None)).unwrap() else { panic!() };
    // The right wheel mirrors the left: δ_R(r) = −δ_L(−r); with a symmetric rack range the right
    // curve is the left one rotated by half a turn about the origin.
    let (l, r) = (&steer.series[0].points, &steer.series[1].points);
    assert_eq!(l.len(), r.len());
    for (p, q) in l.iter().zip(r.iter().rev()) {
        assert!((p.0 + q.0).abs() < 1e-9 && (p.1 + q.1).abs() < 1e-9);
    }
    assert!(Chart::all().all(|c| c.family() != Family::Surface || c.not_applicable(&subject("fsae-rear").design).is_some()));
}

fn wishbone(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wishbone")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn cli_list_names_every_chart() {
    let out = wishbone(&["plot", "--list"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    for info in CATALOGUE {
        assert!(text.lines().any(|l| l.split_whitespace().next() == Some(info.name)), "{} missing from --list", info.name);
    }
}

#[test]
fn cli_writes_png_and_svg_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let svg = dir.path().join("c.svg");
    let d = design("fsae-front");
    let out = wishbone(&["plot", d.to_str().unwrap(), "--chart", "camber", "-o", png.to_str().unwrap(), "--size", "640x448"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (640, 448));
    let out = wishbone(&[
        "plot",
        d.to_str().unwrap(),
        "--chart",
        "camber",
        "-o",
        svg.to_str().unwrap(),
        "--baseline",
        design("road-front").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

#[test]
fn cli_bad_requests_exit_2_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("x.png");
    let o = o.to_str().unwrap();
    let front = design("fsae-front");
    let rear = design("fsae-rear");
    let cases: [(&[&str], &str); 6] = [
        (&["plot", front.to_str().unwrap(), "--chart", "nope", "-o", o], "camber-gain"),
        (&["plot", rear.to_str().unwrap(), "--chart", "steer-angle", "-o", o], "rear corner has no rack"),
        (&["plot", rear.to_str().unwrap(), "--chart", "anti-dive", "-o", o], "anti-squat"),
        (&["plot", front.to_str().unwrap(), "--chart", "camber", "-o", "x.jpg"], ".png or .svg"),
        (&["plot", front.to_str().unwrap(), "--chart", "camber", "--size", "10x10", "-o", o], "size"),
        (&["plot", "--chart", "camber"], "DESIGN"),
    ];
    for (args, reason) in cases {
        let out = wishbone(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(reason), "{args:?}: `{reason}` not in: {err}");
    }
    assert!(!Path::new(o).exists(), "nothing is written on failure");
}

/// The numbers people read on the sheet and the charts, drawn through the charts' text path: a
/// golden that shows (and fails on) glyphs placed without their side bearings ("-0.031 2").
#[test]
fn text_strip_golden() {
    use plotters::prelude::*;
    wishbone::plot::style::ensure_font();
    let (w, h) = (520u32, 60u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = wishbone::plot::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
        let style = TextStyle::from((wishbone::plot::style::FAMILY, 22.0).into_font()).color(&BLACK);
        root.draw_text("-0.0312  30.10  1111  sha256 1a1b0c11", &style, (8, 18)).unwrap();
    }
    let rgb = image::RgbImage::from_raw(w, h, buf).unwrap();
    let img = image::DynamicImage::ImageRgb8(rgb).to_rgba8();
    golden::check("plot_text_strip", &img, TOLERANCE);
}
