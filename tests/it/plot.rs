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
/// removed (≈ 110–140 px), p99.99 ≥ 0.84; a curve moved by one pixel, p99.99 ≥ 0.47. The text
/// strip: ±4 levels, p99.99 0.04; one digit changed, 0.84; the glyphs without their side bearings,
/// 0.87; the text a pixel lower, 0.64.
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
        .filter(|p| p.extension().is_some_and(|e| e == "yaml") && !crate::support::is_car_file(p))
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

/// Every chart of every example design, as PNG and SVG, is the chart it names: the PNG is the
/// figure's own pixels, its curves (or its heat map) are in them, the SVG carries its title and
/// the points of its curves (or the cells of its heat map), and no two charts of a design are the
/// same picture. A program that drew an empty frame, the same chart under every name, or an SVG
/// without the data passed the old checks (a PNG signature and size, `<svg` … `</svg>`).
#[test]
fn every_chart_renders_for_every_design_as_png_and_svg() {
    const SIZE: (u32, u32) = (800, 560);
    let mut drawn = 0;
    for path in designs() {
        let input = PlotInput::new(subject(path.file_stem().unwrap().to_str().unwrap()), None::<Arc<Subject>>);
        let mut pictures = HashMap::new();
        for info in CATALOGUE {
            let at = format!("{} on {}", info.name, path.display());
            match info.chart.not_applicable(&input.main.design) {
                Some(_) => {
                    let e = plot::draw(info.chart, &input, SIZE, Format::Png).unwrap_err();
                    assert!(matches!(e, PlotError::NotApplicable { .. }), "{}: {e}", info.name);
                }
                None => {
                    let png = plot::draw(info.chart, &input, SIZE, Format::Png).unwrap_or_else(|e| panic!("{at}: {e}"));
                    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{at}");
                    let img = image::load_from_memory(&png).unwrap().to_rgb8();
                    assert_eq!(img.dimensions(), SIZE);
                    let fig = plot::figure(info.chart, &input).unwrap();
                    assert!(img == plot::render_rgb(&fig, SIZE).unwrap(), "{at}: the PNG is not the chart's figure");
                    assert_shows_its_data(&at, &fig, &img);
                    if let Some(other) = pictures.insert(img.into_raw(), info.name) {
                        panic!("{at}: the same picture as {other}");
                    }
                    let svg = String::from_utf8(plot::draw(info.chart, &input, SIZE, Format::Svg).unwrap()).unwrap();
                    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{at}");
                    assert!(svg.contains("font-family=\"sans-serif\""), "{at}: the SVG names its font family");
                    assert_svg_holds_its_data(&at, &fig, &svg);
                    drawn += 1;
                }
            }
        }
    }
    // fsae-front: all but anti-squat and anti-lift (no drive_front_fraction); road-front: all but
    // anti-squat; fsae-rear: the travel, path and roll families but anti-dive and anti-lift, and its
    // rocker's three spring-and-damper charts (issue 22 gave it an actuation).
    assert_eq!(drawn, (CATALOGUE.len() - 2) + (CATALOGUE.len() - 1) + 17 + 3 + 3);
}

/// The figure holds data and the picture shows it: the curves recoloured (or the heat map's values
/// flattened) change the pixels where they are drawn.
fn assert_shows_its_data(at: &str, fig: &Figure, img: &image::RgbImage) {
    let mut flat = fig.clone();
    let least = match &mut flat {
        Figure::Lines(c) => {
            for s in &c.series {
                // A y that is not finite is a gap the chart leaves (a swing arm past its cap).
                let finite = s.points.iter().filter(|p| p.1.is_finite()).count();
                assert!(finite >= 2 && s.points.iter().all(|p| p.0.is_finite() && !p.1.is_infinite()), "{at}: {}", s.label);
            }
            c.series.iter_mut().for_each(|s| s.color = plotters::style::RGBColor(255, 0, 255));
            // A curve across the plot, 3 px wide: well over a thousand pixels.
            1000
        }
        Figure::Heat(h) => {
            assert_eq!(h.values.len(), h.xs.len() * h.ys.len(), "{at}");
            let mid = (h.scale.min + h.scale.max) / 2.0;
            h.values.iter_mut().for_each(|v| *v = mid);
            // The map fills most of the plot: a fifth of the picture.
            (img.width() * img.height() / 5) as usize
        }
    };
    let other = plot::render_rgb(&flat, img.dimensions()).unwrap();
    let changed = img.pixels().zip(other.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed >= least, "{at}: the data covers only {changed} px (at least {least})");
}

/// The SVG's title, and its data: for a line chart, at least as many polyline vertices in each
/// curve's colour as that colour's curves have points over two (a curve may draw a point twice,
/// or a dashed one split it between dashes; a point never vanishes from every one); for a heat map,
/// a rectangle per cell.
fn assert_svg_holds_its_data(at: &str, fig: &Figure, svg: &str) {
    let title = match fig {
        Figure::Lines(c) => &c.title,
        Figure::Heat(h) => &h.title,
    };
    let escaped = title.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    assert!(svg.contains(&format!(">\n{escaped}\n</text>")), "{at}: the SVG lacks its title {title:?}");
    match fig {
        Figure::Lines(c) => {
            let mut wanted: HashMap<String, usize> = HashMap::new();
            for s in &c.series {
                *wanted.entry(format!("#{:02X}{:02X}{:02X}", s.color.0, s.color.1, s.color.2)).or_default() += s.points.len();
            }
            for (color, points) in wanted {
                let vertices: usize = svg
                    .split("<polyline ")
                    .skip(1)
                    .filter(|el| el.split("/>").next().unwrap().contains(&format!("stroke=\"{color}\"")))
                    .map(|el| el.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split_whitespace().count())
                    .sum();
                assert!(2 * vertices >= points, "{at}: {vertices} polyline vertices in {color} for {points} points");
            }
        }
        Figure::Heat(h) => {
            let rects = svg.matches("<rect ").count();
            assert!(rects > h.xs.len() * h.ys.len(), "{at}: {rects} rectangles for {} × {} cells", h.xs.len(), h.ys.len());
        }
    }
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
    let spans = [
        ("camber", 1.0),
        ("toe", 0.05),
        ("caster", 1.0),
        ("kpi", 1.0),
        ("scrub-radius", 10.0),
        ("half-track", 10.0),
        ("camber-gain", 0.02),
    ];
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

/// Issue 25's reader pass, the charts: the toe chart's axis is its curve's (the ±0.1° band
/// stretched it to ±0.3° and flattened a 0.02° curve), the band clipped and the legend saying so;
/// Ackermann against |rack|, one smooth side (against signed rack it has a corner at 0, where the
/// inner wheel changes sides); a design's two curves in two colours (the geometric roll centre
/// was lost under the kinematic one); the surface charts' travel at rack 0, 0 at the design's λ.
#[test]
fn charts_read_right() {
    let fsae = input("fsae-front", None);
    let Figure::Lines(toe) = plot::figure(Chart::Toe, &fsae).unwrap() else { panic!() };
    let (_, y) = toe.axes();
    assert!(y.max - y.min < 0.1, "toe axis {} … {}: stretched past the curve", y.min, y.max);
    assert!(toe.legend().iter().any(|e| e.label.contains("both edges off the axis")), "{:?}", toe.legend());
    let Figure::Lines(ack) = plot::figure(Chart::Ackermann, &fsae).unwrap() else { panic!() };
    let p = &ack.series[0].points;
    assert!(p[0].0 == 0.0 && p.windows(2).all(|w| w[1].0 > w[0].0), "Ackermann from rack 0 outwards: {p:?}");
    for chart in [Chart::RollCentre, Chart::SteerAngle, Chart::RollCamber] {
        let Figure::Lines(c) = plot::figure(chart, &fsae).unwrap() else { panic!() };
        assert_ne!(c.series[0].color, c.series[1].color, "{chart:?}: one design's two curves in one colour");
    }
    let Figure::Lines(c) = plot::figure(Chart::RollCentre, &input("fsae-front", Some("road-front"))).unwrap() else { panic!() };
    assert_eq!(c.series[2].color, c.series[3].color, "with a baseline the colour is the design's");
    let Figure::Heat(h) = plot::figure(Chart::SurfaceCamber, &fsae).unwrap() else { panic!() };
    let t = h.travel.as_ref().expect("travel at rack 0 over λ");
    let i = h.xs.iter().position(|&x| x > h.design_point.0).unwrap();
    let f = (h.design_point.0 - h.xs[i - 1]) / (h.xs[i] - h.xs[i - 1]);
    let at_design = t[i - 1] + f * (t[i] - t[i - 1]);
    assert!(at_design.abs() < 0.5, "travel {at_design} mm at the design's λ");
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
    golden::check("plot_text_strip", &text_strip(TEXT_STRIP, true, (8, 18)), TOLERANCE);
}

/// The text of the strip.
pub(crate) const TEXT_STRIP: &str = "-0.0312  30.10  1111  sha256 1a1b0c11";

/// `text` drawn at `at` as the charts draw text (`bearings`: through `GlyphText`, which places
/// each glyph at its side bearing; without, as plotters alone does), 22 px black on white.
pub(crate) fn text_strip(text: &str, bearings: bool, at: (i32, i32)) -> image::RgbaImage {
    use plotters::prelude::*;
    wishbone::plot::style::ensure_font();
    let (w, h) = (520u32, 60u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let style = TextStyle::from((wishbone::plot::style::FAMILY, 22.0).into_font()).color(&BLACK);
        if bearings {
            let root = wishbone::plot::text::GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
            root.draw_text(text, &style, at).unwrap();
        } else {
            BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area().draw_text(text, &style, at).unwrap();
        }
    }
    let rgb = image::RgbImage::from_raw(w, h, buf).unwrap();
    image::DynamicImage::ImageRgb8(rgb).to_rgba8()
}

/// The names in a TrueType font's `name` table, by name id (Windows Unicode records, else Mac
/// Roman ones): read here from the bytes, without the font crates the product uses.
fn font_names(ttf: &[u8]) -> HashMap<u16, String> {
    let u16_at = |o: usize| u16::from_be_bytes([ttf[o], ttf[o + 1]]);
    let u32_at = |o: usize| u32::from_be_bytes([ttf[o], ttf[o + 1], ttf[o + 2], ttf[o + 3]]) as usize;
    let tables = u16_at(4) as usize;
    let name = (0..tables).map(|i| 12 + 16 * i).find(|&r| &ttf[r..r + 4] == b"name").expect("a name table");
    let base = u32_at(name + 8);
    let (count, strings) = (u16_at(base + 2) as usize, base + u16_at(base + 4) as usize);
    let mut names = HashMap::new();
    for r in (0..count).map(|i| base + 6 + 12 * i) {
        let (platform, id, len, off) = (u16_at(r), u16_at(r + 6), u16_at(r + 8) as usize, u16_at(r + 10) as usize);
        let bytes = &ttf[strings + off..strings + off + len];
        match platform {
            3 => {
                let units: Vec<u16> = bytes.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect();
                names.insert(id, String::from_utf16_lossy(&units));
            }
            1 => {
                names.entry(id).or_insert_with(|| bytes.iter().map(|&b| b as char).collect());
            }
            _ => {}
        }
    }
    names
}

/// The one embedded font is DejaVu Sans Book, by its own name table: any other font with a 'W'
/// (another face of DejaVu, a system font) passed the check that it parses.
#[test]
fn the_embedded_font_is_dejavu_sans_book() {
    let names = font_names(wishbone::picture::font::DEJAVU_SANS);
    assert_eq!(names.get(&1).map(String::as_str), Some("DejaVu Sans"), "family: {names:?}");
    assert_eq!(names.get(&2).map(String::as_str), Some("Book"), "subfamily: {names:?}");
    // And it is the committed file, whose licence sits beside it.
    let committed = std::fs::read(crate::support::root().join("assets/fonts/DejaVuSans.ttf")).unwrap();
    assert!(committed == wishbone::picture::font::DEJAVU_SANS, "the embedded font is not assets/fonts/DejaVuSans.ttf");
}

/// plotters measures the charts' text with the embedded font: a string's width is its glyphs'
/// advances and kerning in DejaVu Sans at the size asked for, at several sizes. A chart family
/// registered with another font (a bolder face, a monospace fallback) measured "wide enough" text
/// and passed the check that text has a size at all.
#[test]
fn chart_text_is_measured_with_the_embedded_font() {
    use ab_glyph::{Font, ScaleFont};
    use plotters::style::{FontDesc, FontFamily, FontStyle};
    wishbone::plot::style::ensure_font();
    let font = wishbone::picture::font::dejavu_sans();
    let mut widths = Vec::new();
    for size in [12.0f64, 20.0, 31.5] {
        for text in ["Camber gain [deg/mm]", "iiiiiiii", "WWWWWWWW", "AVAVAV To"] {
            let scaled = font.as_scaled(size as f32);
            // Summed in plotters' order (each advance, then the kerning before it), in f32.
            let (mut want, mut prev) = (0.0f32, None);
            for id in text.chars().map(|c| font.glyph_id(c)) {
                want += scaled.h_advance(id);
                if let Some(p) = prev {
                    want += scaled.kern(p, id);
                }
                prev = Some(id);
            }
            let desc = FontDesc::new(FontFamily::Name(wishbone::plot::style::FAMILY), size, FontStyle::Normal);
            let (w, _) = desc.box_size(text).expect("the embedded font measures text");
            assert_eq!(w, want as u32, "{text:?} at {size} px: {w} px wide, DejaVu Sans gives {want}");
            widths.push((text, size, w));
        }
    }
    // A proportional font: eight i's are far narrower than eight W's.
    let at = |t: &str| widths.iter().find(|w| w.0 == t && w.1 == 20.0).unwrap().2;
    assert!(3 * at("iiiiiiii") < at("WWWWWWWW"), "{widths:?}");
}

/// The renders' captions are drawn in the embedded font where its layout puts the glyphs: the ink
/// of "Wishbone 1" starts at the first glyph's bearing and ends within a pixel of where the last
/// glyph's outline does.
#[test]
fn captions_are_drawn_where_the_font_puts_them() {
    use ab_glyph::{Font, ScaleFont};
    let font = wishbone::picture::font::dejavu_sans();
    let (size, origin) = (24.0f32, (10.0f32, 30.0f32));
    let mut img = image::RgbaImage::from_pixel(240, 40, image::Rgba([255, 255, 255, 255]));
    wishbone::picture::font::draw_text(&mut img, "Wishbone 1", ab_glyph::PxScale::from(size), origin, [0, 0, 0]);
    let inked: Vec<(u32, u32)> = img.enumerate_pixels().filter(|(_, _, p)| p[0] < 128).map(|(x, y, _)| (x, y)).collect();
    assert!(inked.len() > 200, "only {} dark pixels", inked.len());
    let (left, right) = (inked.iter().map(|p| p.0).min().unwrap(), inked.iter().map(|p| p.0).max().unwrap());
    let scaled = font.as_scaled(size);
    let mut caret = origin.0;
    let mut ink_right = 0.0f32;
    let mut prev = None;
    for c in "Wishbone 1".chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        if let Some(o) = font.outline_glyph(id.with_scale_and_position(size, ab_glyph::point(caret, origin.1))) {
            ink_right = ink_right.max(o.px_bounds().max.x);
        }
        caret += scaled.h_advance(id);
        prev = Some(id);
    }
    let ink_left = origin.0 + scaled.h_side_bearing(font.glyph_id('W'));
    assert!((left as f32 - ink_left).abs() <= 1.5, "ink starts at {left}, the font puts it at {ink_left}");
    assert!((right as f32 + 1.0 - ink_right).abs() <= 1.5, "ink ends at {right}, the font puts it at {ink_right}");
}
