//! Names written next to points of a rendered picture (`wishbone render --labels`): each point
//! marked with a ring, its name in a veiled box beside it joined by a leader line, and a triad of
//! the body axes (x forward, y left, z up) in the top-right corner. Drawn on the CPU in the
//! embedded DejaVu Sans after the picture is rendered, placed by a fixed search (no randomness),
//! so the same picture and points give the same pixels.

use crate::math::{Point3, Vector3};
use crate::scene::Camera;
use image::{Rgba, RgbaImage};

const INK: [u8; 3] = [28, 30, 36];
const RING: [u8; 3] = [200, 40, 40];

/// A point to name: the text, and the point in the body frame (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub text: String,
    pub at: Point3,
}

/// x, y, width, height in pixels.
pub type Rect = (i64, i64, i64, i64);

/// A line's two ends, in pixels.
type Leader = ((f64, f64), (f64, f64));

/// Whether two rectangles share a pixel (the overlay's labels and key use it too).
pub(super) fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
}

/// The text size unit: 1 up to pictures ~450 px tall, then one more every 450 px (at most 4).
fn unit(img: &RgbaImage) -> i64 {
    (img.height() as i64 / 450).clamp(1, 4)
}

fn scale(s: i64) -> ab_glyph::PxScale {
    ab_glyph::PxScale::from(11.0 * s as f32)
}

fn blend(img: &mut RgbaImage, x: i64, y: i64, c: [u8; 3], a: f32) {
    if x < 0 || y < 0 || x >= img.width() as i64 || y >= img.height() as i64 {
        return;
    }
    let Rgba(p) = img.get_pixel_mut(x as u32, y as u32);
    for k in 0..3 {
        p[k] = (p[k] as f32 * (1.0 - a) + c[k] as f32 * a).round() as u8;
    }
}

/// Lightens a rectangle most of the way to white, so that text over the linkage stays legible.
fn veil(img: &mut RgbaImage, r: &Rect) {
    for y in r.1..r.1 + r.3 {
        for x in r.0..r.0 + r.2 {
            blend(img, x, y, [255, 255, 255], 0.85);
        }
    }
}

/// A line `w` pixels wide from `a` to `b`.
fn line(img: &mut RgbaImage, a: (f64, f64), b: (f64, f64), w: i64, c: [u8; 3]) {
    let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as i64;
    for k in 0..=n.max(1) {
        let t = k as f64 / n.max(1) as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        for dy in 0..w {
            for dx in 0..w {
                blend(img, (x - w as f64 / 2.0).round() as i64 + dx, (y - w as f64 / 2.0).round() as i64 + dy, c, 1.0);
            }
        }
    }
}

/// A ring of radius `r` and width `w` about `c`.
fn ring(img: &mut RgbaImage, c: (f64, f64), r: f64, w: f64, col: [u8; 3]) {
    let reach = (r + w).ceil() as i64;
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            let d = ((dx * dx + dy * dy) as f64).sqrt();
            let a = (w / 2.0 + 0.5 - (d - r).abs()).clamp(0.0, 1.0) as f32;
            if a > 0.0 {
                blend(img, c.0.round() as i64 + dx, c.1.round() as i64 + dy, col, a);
            }
        }
    }
}

fn text(img: &mut RgbaImage, r: &Rect, s: &str, u: i64) {
    // The box is 16·u tall; DejaVu's capitals are ~0.73 em: the baseline 12·u below its top.
    crate::picture::font::draw_text(img, s, scale(u), ((r.0 + 3 * u) as f32, (r.1 + 12 * u) as f32), INK);
}

fn text_width(s: &str, u: i64) -> i64 {
    crate::picture::font::width(s, scale(u)).ceil() as i64
}

/// Where the overlay's part key (top left) and scale note (bottom left) are drawn: labels keep off.
fn overlay_areas(w: i64, h: i64) -> [Rect; 2] {
    let s = (h / 560).clamp(1, 4);
    [(0, 0, 125 * s, 125 * s), (0, h - 26 * s, w * 3 / 4, 26 * s)]
}

/// Writes each label beside its point (projected by `camera`) and the axes triad. A label goes in
/// the first place, of a fixed list of directions and distances starting outward from the points'
/// centre, that stays inside the picture and clear of the other labels, the other points and the
/// overlay's key and note; where none is clear, in the least crowded of them. Returns each
/// label's box, in order (`None` for one that no place inside the picture can hold).
pub fn draw(img: &mut RgbaImage, camera: &Camera, labels: &[Label]) -> Vec<Option<Rect>> {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let u = unit(img);
    let to_px = |p: &Point3| {
        let q = camera.project(p);
        ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
    };
    let points: Vec<(f64, f64)> = labels.iter().map(|l| to_px(&l.at)).collect();
    if points.is_empty() {
        return Vec::new();
    }
    let centre =
        (points.iter().map(|p| p.0).sum::<f64>() / points.len() as f64, points.iter().map(|p| p.1).sum::<f64>() / points.len() as f64);
    let mut taken: Vec<Rect> = overlay_areas(w, h).to_vec();
    taken.push(axes(img, camera, u));
    // The points themselves (a marker's worth about each), so that no label hides one.
    let marks: Vec<Rect> = points.iter().map(|p| (p.0 as i64 - 5 * u, p.1 as i64 - 5 * u, 10 * u, 10 * u)).collect();
    // Each placed box with its leader (from the point to the box's nearest edge).
    let mut placed: Vec<(Rect, Leader)> = Vec::new();
    let mut boxes: Vec<Option<Rect>> = Vec::new();
    for (i, (label, &p)) in labels.iter().zip(&points).enumerate() {
        let (tw, th) = (text_width(&label.text, u) + 6 * u, 16 * u);
        let out = {
            let (dx, dy) = (p.0 - centre.0, p.1 - centre.1);
            let n = (dx * dx + dy * dy).sqrt();
            if n > 1.0 {
                dy.atan2(dx)
            } else {
                -std::f64::consts::FRAC_PI_2
            }
        };
        let mut best: Option<(usize, Rect, (f64, f64))> = None;
        'search: for gap in [14.0, 30.0, 52.0, 80.0, 115.0] {
            for k in [0i32, 1, -1, 2, -2, 3, -3, 4] {
                let a = out + k as f64 * std::f64::consts::FRAC_PI_4;
                let d = (a.cos(), a.sin());
                let r = beside(p, d, gap * u as f64, tw, th);
                if r.0 < 0 || r.1 < 0 || r.0 + r.2 > w || r.1 + r.3 > h {
                    continue;
                }
                let clash = taken.iter().chain(placed.iter().map(|(r, _)| r)).filter(|t| overlaps(t, &r)).count()
                    + marks.iter().enumerate().filter(|&(j, m)| j != i && overlaps(m, &r)).count();
                if clash == 0 {
                    best = Some((0, r, d));
                    break 'search;
                }
                if best.as_ref().is_none_or(|(c, _, _)| clash < *c) {
                    best = Some((clash, r, d));
                }
            }
        }
        if let Some((_, r, _)) = best {
            // The leader ends on the box's edge nearest the point.
            let end = ((p.0.clamp(r.0 as f64, (r.0 + r.2) as f64)), (p.1.clamp(r.1 as f64, (r.1 + r.3) as f64)));
            placed.push((r, (p, end)));
        }
        boxes.push(best.map(|(_, r, _)| r));
    }
    for (_, (p, end)) in &placed {
        line(img, *p, *end, u, INK);
    }
    for p in &points {
        ring(img, *p, 4.0 * u as f64, 1.5 * u as f64, RING);
    }
    for (r, label) in boxes.iter().zip(labels) {
        if let Some(r) = r {
            veil(img, r);
            text(img, r, &label.text, u);
        }
    }
    boxes
}

/// The box of `tw` × `th` pixels whose edge nearest `a` lies `gap` pixels from it along `d`.
fn beside(a: (f64, f64), d: (f64, f64), gap: f64, tw: i64, th: i64) -> Rect {
    let (hw, hh) = (tw as f64 / 2.0, th as f64 / 2.0);
    let reach = (hw / d.0.abs().max(1e-9)).min(hh / d.1.abs().max(1e-9));
    let (cx, cy) = (a.0 + d.0 * (gap + reach), a.1 + d.1 * (gap + reach));
    ((cx - hw).round() as i64, (cy - hh).round() as i64, tw, th)
}

/// The body axes as seen at the picture's centre, drawn in the top-right corner: an arrow along
/// each axis's image direction, named; an axis that points (nearly) at the viewer or away is a
/// ring with "toward you" / "away". Returns the area it covers.
fn axes(img: &mut RgbaImage, camera: &Camera, u: i64) -> Rect {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let len = 34.0 * u as f64;
    let size = 150 * u;
    let area: Rect = (w - size, 0, size, 100 * u);
    let origin = ((w - size + 50 * u) as f64, (52 * u) as f64);
    // A point in front of the camera, where the scene is.
    let at = camera.eye + camera.forward * 1000.0;
    let to_ndc = |p: &Point3| camera.project(p);
    let base = to_ndc(&at);
    for (name, axis) in [("x forward", Vector3::x()), ("y left", Vector3::y()), ("z up", Vector3::z())] {
        let q = to_ndc(&(at + axis * 10.0));
        // Image direction (pixels): NDC y grows upward, pixel y downward.
        let (dx, dy) = ((q.x - base.x) * w as f64, -(q.y - base.y) * h as f64);
        let n = (dx * dx + dy * dy).sqrt();
        let full = {
            // How long the axis would look if it were square to the view: the same step along up.
            let r = to_ndc(&(at + camera.up * 10.0));
            ((r.y - base.y) * h as f64).abs()
        };
        let (text_at, label) = if n < 0.25 * full {
            ring(img, origin, 5.0 * u as f64, 1.5 * u as f64, INK);
            let toward = axis.dot(&camera.forward) < 0.0;
            if toward {
                blend(img, origin.0.round() as i64, origin.1.round() as i64, INK, 1.0);
            }
            ((origin.0 + 9.0 * u as f64, origin.1 + 14.0 * u as f64), format!("{name} ({})", if toward { "toward you" } else { "away" }))
        } else {
            let d = (dx / n, dy / n);
            let tip = (origin.0 + d.0 * len, origin.1 + d.1 * len);
            line(img, origin, tip, u, INK);
            // The arrow head: two short strokes back from the tip.
            for turn in [0.5f64, -0.5] {
                let (c, s) = (turn.cos(), turn.sin());
                let back = (-(d.0 * c - d.1 * s), -(d.0 * s + d.1 * c));
                line(img, tip, (tip.0 + back.0 * 8.0 * u as f64, tip.1 + back.1 * 8.0 * u as f64), u, INK);
            }
            ((tip.0 + d.0 * 4.0 * u as f64, tip.1 + d.1 * 4.0 * u as f64), name.to_string())
        };
        let tw = text_width(&label, u);
        // Text to the right of a rightward tip, to the left of a leftward one.
        let x = if text_at.0 >= origin.0 { text_at.0 } else { text_at.0 - tw as f64 };
        let x = x.clamp(0.0, (w - tw) as f64);
        crate::picture::font::draw_text(img, &label, scale(u), (x as f32, (text_at.1 + 4.0 * u as f64) as f32), INK);
    }
    area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_beside_a_point_keeps_its_gap() {
        // To the right: the box's left edge is `gap` from the point, centred on it vertically.
        assert_eq!(beside((100.0, 50.0), (1.0, 0.0), 10.0, 40, 16), (110, 42, 40, 16));
        // Above: the bottom edge is `gap` above it.
        assert_eq!(beside((100.0, 50.0), (0.0, -1.0), 10.0, 40, 16), (80, 24, 40, 16));
    }

    /// Eight points in a ring and one at the centre, on a white picture: every label is placed,
    /// inside the picture, clear of every other label and of the axes' corner, and inked.
    #[test]
    fn every_label_is_placed_clear_and_drawn() {
        use crate::scene::{Aabb, View};
        let mut bounds = Aabb::empty();
        bounds.add(&Point3::new(0.0, -300.0, -300.0));
        bounds.add(&Point3::new(0.0, 300.0, 300.0));
        let camera = Camera::frame(View::Front, &bounds, 800, 600);
        let mut labels: Vec<Label> = (0..8)
            .map(|i| {
                let a = i as f64 * std::f64::consts::FRAC_PI_4;
                Label { text: format!("point_{i} (P{i})"), at: Point3::new(0.0, 200.0 * a.cos(), 200.0 * a.sin()) }
            })
            .collect();
        labels.push(Label { text: "centre (C)".into(), at: Point3::origin() });
        let mut img = RgbaImage::from_pixel(800, 600, Rgba([255, 255, 255, 255]));
        let boxes = draw(&mut img, &camera, &labels);
        assert_eq!(boxes.len(), labels.len());
        let boxes: Vec<Rect> = boxes.into_iter().map(|b| b.expect("every label placed")).collect();
        let axes_area = (800 - 150, 0, 150, 100);
        for (i, b) in boxes.iter().enumerate() {
            assert!(b.0 >= 0 && b.1 >= 0 && b.0 + b.2 <= 800 && b.1 + b.3 <= 600, "{b:?}");
            assert!(!overlaps(b, &axes_area), "label {i} over the axes: {b:?}");
            for (j, c) in boxes.iter().enumerate().skip(i + 1) {
                assert!(!overlaps(b, c), "labels {i} and {j} overlap: {b:?} {c:?}");
            }
            let ink = (b.1..b.1 + b.3)
                .flat_map(|y| (b.0..b.0 + b.2).map(move |x| (x, y)))
                .filter(|&(x, y)| img.get_pixel(x as u32, y as u32)[0] < 100)
                .count();
            // "point_0 (P0)" at 11 px: some 60 pixels darker than 100 (anti-aliased strokes); a box
            // with no text, only the veil, has none.
            assert!(ink > 25, "label {i} has {ink} dark pixels");
        }
        // The same input, the same pixels.
        let mut again = RgbaImage::from_pixel(800, 600, Rgba([255, 255, 255, 255]));
        draw(&mut again, &camera, &labels);
        assert!(img == again);
    }

    #[test]
    fn overlapping_rects() {
        assert!(overlaps(&(0, 0, 10, 10), &(5, 5, 10, 10)));
        assert!(!overlaps(&(0, 0, 10, 10), &(10, 0, 10, 10)));
    }
}
