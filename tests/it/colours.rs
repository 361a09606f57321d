//! Colours that mean their values (issue 25): every pixel of a heat map drawn in its colour map
//! (the fill, the colour bar), mapped back onto the map from the PNG the report writes, reads the
//! value it was drawn for. The committed reports' surface charts, Packaging clearance maps and
//! What moves what maps are checked as committed and as freshly encoded. The palette of before
//! (the 256 commonest colours) drew the top of viridis grey in fsae-front's surface-camber and its bottom in surface-wy, and
//! this test failed on both.

use crate::support::{bundled_designs, load, root};
use image::RgbImage;
use wishbone::plot::{self, Chart, Family, PlotInput, Subject};
use wishbone::report;

/// Steps of the colour map a pixel is looked up on (t = i / (FINE − 1)).
const FINE: usize = 1024;
/// A drawn pixel within this squared RGB distance of the map is the map's (a blend of two
/// neighbouring shades at a colour-bar step is one): its value is checked. Text, lines and their
/// blends are farther.
const ON_MAP: u32 = 3;
/// How far (squared RGB distance) a shown pixel may be from the map: about two levels a channel.
const OFF_MAP: u32 = 12;
/// How far the value a shown pixel reads may be from the value it was drawn for, as a fraction of
/// the colour scale: 1 % (the palette keeps the map at steps of 1/127, half a step at most).
const VALUE: f64 = 0.01;

/// A colour map sampled finely, for nearest-colour look-ups.
struct Map(Vec<[u8; 3]>);

impl Map {
    fn of(colour: fn(f64) -> [u8; 3]) -> Map {
        Map((0..FINE).map(|i| colour(i as f64 / (FINE - 1) as f64)).collect())
    }

    /// The value (0 ..= 1) of the map's colour nearest `c`, and its squared distance.
    fn read(&self, c: [u8; 3]) -> (f64, u32) {
        let d2 = |a: [u8; 3]| (0..3).map(|k| (a[k] as i32 - c[k] as i32).pow(2) as u32).sum::<u32>();
        let (i, d) = self.0.iter().map(|&m| d2(m)).enumerate().min_by_key(|&(i, d)| (d, i)).expect("samples");
        (i as f64 / (FINE - 1) as f64, d)
    }
}

/// What is wrong with `shown` (the PNG's pixels) where `drawn` (the chart before encoding) is in
/// the map `map`; empty when every such pixel reads its value.
fn misread(what: &str, map: &Map, drawn: &RgbImage, shown: &RgbImage) -> Vec<String> {
    if drawn.dimensions() != shown.dimensions() {
        return vec![format!("{what}: {:?} px, drawn at {:?}", shown.dimensions(), drawn.dimensions())];
    }
    let mut cache = std::collections::HashMap::new();
    let mut read = |c: [u8; 3]| *cache.entry(c).or_insert_with(|| map.read(c));
    let (mut checked, mut bad) = (0usize, Vec::new());
    for (x, y, p) in drawn.enumerate_pixels() {
        let (t0, d0) = read(p.0);
        if d0 > ON_MAP {
            continue;
        }
        checked += 1;
        let s = shown.get_pixel(x, y).0;
        let (t1, d1) = read(s);
        if d1 > OFF_MAP || (t1 - t0).abs() > VALUE {
            bad.push((x, y, p.0, t0, s, t1, d1));
        }
    }
    let mut out = Vec::new();
    if checked < 1000 {
        out.push(format!("{what}: only {checked} pixels in the colour map"));
    }
    if let Some(&(x, y, p, t0, s, t1, d1)) = bad.first() {
        out.push(format!(
            "{what}: {} of {checked} pixels in the map read wrong; the first at ({x}, {y}): drawn {p:?} (value {t0:.3} of the scale), shown {s:?} ({d1} from the map, reading {t1:.3})",
            bad.len()
        ));
    }
    out
}

fn decode(png: &[u8]) -> RgbImage {
    image::load_from_memory_with_format(png, image::ImageFormat::Png).expect("a PNG").to_rgb8()
}

/// Each committed report's heat maps: (where, the map, the chart as drawn, its PNG as committed,
/// its PNG as encoded now).
fn heat_maps() -> Vec<(String, &'static Map, RgbImage, RgbImage, RgbImage)> {
    static SURFACE: std::sync::OnceLock<Map> = std::sync::OnceLock::new();
    static LEVERS: std::sync::OnceLock<Map> = std::sync::OnceLock::new();
    let surface = SURFACE.get_or_init(|| Map::of(plot::heat_colour));
    let levers = LEVERS.get_or_init(|| Map::of(plot::sensitivity::colour));
    let mut out = Vec::new();
    for path in bundled_designs() {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let dir = root().join("reports").join(&stem);
        if !dir.join("index.html").is_file() {
            continue;
        }
        let committed = |f: &str| image::open(dir.join(f)).unwrap_or_else(|e| panic!("reports/{stem}/{f}: {e}")).to_rgb8();
        let (design, corner) = load(&path);
        let rows = wishbone::kinematics::sensitivity::sensitivities(&design);
        let size = report::sensitivity::chart_size(plot::sensitivity::coordinates(&rows).len());
        let drawn = plot::sensitivity::heat_map_with(&rows, size, report::sensitivity::chart_sizes()).unwrap();
        let fresh = decode(&report::encode_sensitivity_png(&drawn).unwrap());
        out.push((
            format!("reports/{stem}/{}", report::sensitivity::CHART_FILE),
            levers,
            drawn,
            committed(report::sensitivity::CHART_FILE),
            fresh,
        ));
        // The Packaging section's heat maps (docs/packaging.md), as the report draws them.
        if let Some(c) = report::packaging::Clearances::of(&design, &corner).unwrap() {
            let figures = report::packaging::figures(&design, &corner, &c).unwrap();
            for (w, fig) in report::packaging::WHICH.iter().zip(figures) {
                let Some(fig) = fig else { continue };
                let drawn = plot::render_rgb_with(&fig, report::CHART_SIZE, report::chart_sizes()).unwrap();
                let fresh = decode(&report::encode_chart_png(&drawn, &fig).unwrap());
                let file = report::packaging::chart_file(*w);
                out.push((format!("reports/{stem}/{file}"), surface, drawn, committed(&file), fresh));
            }
        }
        let input = PlotInput::new(Subject::new(design, corner), None::<Subject>);
        for chart in Chart::all().filter(|c| c.family() == Family::Surface) {
            if chart.not_applicable(&input.main.design).is_some() {
                continue;
            }
            let fig = plot::figure(chart, &input).unwrap();
            let drawn = plot::render_rgb_with(&fig, report::CHART_SIZE, report::chart_sizes()).unwrap();
            let fresh = decode(&report::encode_chart_png(&drawn, &fig).unwrap());
            let file = format!("charts/{}.png", chart.name());
            out.push((format!("reports/{stem}/{file}"), surface, drawn, committed(&file), fresh));
        }
    }
    out
}

/// The committed reports' heat maps and colour bars read the values they were drawn for, pixel by
/// pixel (and as the report encodes them now).
#[test]
fn heat_maps_keep_their_whole_colour_map() {
    let maps = heat_maps();
    assert!(maps.len() >= 2 * 5 + 3 + 2, "only {} heat maps", maps.len());
    let mut wrong = Vec::new();
    for (what, map, drawn, committed, fresh) in &maps {
        wrong.extend(misread(what, map, drawn, committed));
        wrong.extend(misread(&format!("{what} (encoded now)"), map, drawn, fresh));
    }
    assert!(wrong.is_empty(), "heat-map pixels off their colour map:\n  {}", wrong.join("\n  "));
}

/// The check can fail: a map's top tenth drawn grey (as the palette of before drew it) and the
/// colours a step of 2 % along the map off are both found.
#[test]
fn a_heat_map_off_its_colour_map_is_found() {
    let (what, map, drawn, _, fresh) = heat_maps().into_iter().find(|m| m.0.ends_with("surface-camber.png")).expect("a surface chart");
    assert!(misread(&what, map, &drawn, &fresh).is_empty());
    let mut grey = fresh.clone();
    let mut shifted = fresh.clone();
    for (x, y, p) in drawn.enumerate_pixels() {
        let (t, d) = map.read(p.0);
        if d <= ON_MAP && t > 0.9 {
            grey.put_pixel(x, y, image::Rgb([170, 170, 170]));
        }
        if d <= ON_MAP {
            shifted.put_pixel(x, y, image::Rgb(plot::heat_colour((t + 0.02).min(1.0))));
        }
    }
    assert!(!misread(&what, map, &drawn, &grey).is_empty(), "the top of the map grey was not found");
    assert!(!misread(&what, map, &drawn, &shifted).is_empty(), "the map shifted by 2 % was not found");
}
