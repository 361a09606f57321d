//! Where the part key goes: the place along the picture's edges that covers the least of the
//! drawing (issue 25: the key in the top left corner hid the damper's chassis end in the front
//! views). The drawing is sampled from the scene's own shapes, projected through the camera, so the
//! choice is the same on every machine and needs no rendered pixels.

use super::labels::{overlaps, Rect};
use crate::math::{Point3, Real};
use crate::scene::{Camera, DimensionShape, Scene, Shape};

/// A sample of the drawing: a point, px, with the radius it is drawn at, px, and its weight (a
/// translucent part counts less: hiding some of the tyre is better than hiding a joint).
struct Sample {
    at: (f64, f64),
    radius: f64,
    weight: f64,
}

fn to_px(camera: &Camera, (w, h): (i64, i64), p: &Point3) -> (f64, f64) {
    let q = camera.project(p);
    ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
}

/// About one sample every 3 px along the segment `a`–`b` on screen (at most 400).
fn segment(out: &mut Vec<Sample>, camera: &Camera, size: (i64, i64), a: &Point3, b: &Point3, radius_mm: Real, weight: f64) {
    let (pa, pb) = (to_px(camera, size, a), to_px(camera, size, b));
    let len = ((pb.0 - pa.0).powi(2) + (pb.1 - pa.1).powi(2)).sqrt();
    if !len.is_finite() {
        return;
    }
    let n = ((len / 3.0).ceil() as usize).clamp(1, 400);
    let mm_per_px = camera.mm_per_px(&nalgebra::center(a, b), size.1 as u32).max(1e-9);
    let radius = radius_mm / mm_per_px;
    for i in 0..=n {
        let t = i as f64 / n as f64;
        out.push(Sample { at: (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)), radius, weight });
    }
}

/// A circle of `radius` about `axis` through `center`, as 48 chords.
#[allow(clippy::too_many_arguments)]
fn circle(
    out: &mut Vec<Sample>,
    camera: &Camera,
    size: (i64, i64),
    center: &Point3,
    axis: &crate::math::UnitVector3,
    radius: Real,
    thickness: Real,
    weight: f64,
) {
    let u = axis.cross(&if axis.x.abs() < 0.9 { crate::math::Vector3::x() } else { crate::math::Vector3::y() }).normalize();
    let v = axis.cross(&u);
    let at = |k: usize| {
        let a = k as Real * std::f64::consts::TAU / 48.0;
        center + radius * (a.cos() * u + a.sin() * v)
    };
    for k in 0..48 {
        segment(out, camera, size, &at(k), &at(k + 1), thickness, weight);
    }
}

fn samples(scene: &Scene, camera: &Camera, size: (i64, i64)) -> Vec<Sample> {
    let mut out = Vec::new();
    for part in &scene.parts {
        let weight = if part.translucent() { 0.25 } else { 1.0 };
        match &part.shape {
            Shape::Tube { a, b, radius } => segment(&mut out, camera, size, a, b, *radius, weight),
            Shape::Cone { base, tip, radius } => segment(&mut out, camera, size, base, tip, *radius, weight),
            // A joint counts as some 18 px of a link's line: hiding one is what a reader minds most.
            Shape::Sphere { center, radius } => segment(&mut out, camera, size, center, center, *radius, 3.0 * weight),
            Shape::Cuboid { center, half } => {
                let c = |sx: Real, sy: Real, sz: Real| center + crate::math::Vector3::new(sx * half.x, sy * half.y, sz * half.z);
                let r = half.min();
                for (a, b) in
                    [(c(-1.0, 0.0, 0.0), c(1.0, 0.0, 0.0)), (c(0.0, -1.0, 0.0), c(0.0, 1.0, 0.0)), (c(0.0, 0.0, -1.0), c(0.0, 0.0, 1.0))]
                {
                    segment(&mut out, camera, size, &a, &b, r, weight);
                }
            }
            Shape::Plate { corners, .. } => {
                // The edges, and lines from each corner to the middle of the opposite edge.
                for i in 0..3 {
                    let (a, b, c) = (&corners[i], &corners[(i + 1) % 3], &corners[(i + 2) % 3]);
                    segment(&mut out, camera, size, a, b, 0.0, weight);
                    segment(&mut out, camera, size, a, &nalgebra::center(b, c), 0.0, weight);
                }
            }
            Shape::Ring { center, axis, radius, tube_radius } => {
                circle(&mut out, camera, size, center, axis, *radius, *tube_radius, weight);
            }
            Shape::Shell { center, axis, radius, width } | Shape::Tyre { center, axis, radius, width, .. } => {
                for s in [-0.5, 0.0, 0.5] {
                    circle(&mut out, camera, size, &(center + axis.into_inner() * (s * width)), axis, *radius, 0.0, weight);
                }
                if let Shape::Tyre { inner_radius, .. } = &part.shape {
                    circle(&mut out, camera, size, center, axis, *inner_radius, 0.0, weight);
                }
            }
            Shape::Mesh { positions, .. } => {
                let step = (positions.len() / 2000).max(1);
                for p in positions.iter().step_by(step) {
                    segment(&mut out, camera, size, p, p, 0.0, weight);
                }
            }
        }
    }
    // The view's dimensions and their labels come after the key: leave them room.
    for d in scene.dimensions.iter().filter(|d| d.view == camera.view) {
        match &d.shape {
            DimensionShape::Angle { vertex, to, length, .. } => segment(&mut out, camera, size, vertex, &(vertex + to * *length), 0.0, 1.0),
            DimensionShape::Distance { a, b, offset } => segment(&mut out, camera, size, &(a + offset), &(b + offset), 0.0, 1.0),
        }
        segment(&mut out, camera, size, &d.label_at, &d.label_at, 0.0, 3.0);
    }
    out
}

/// How much of the drawing `rect` covers.
fn covered(samples: &[Sample], r: &Rect) -> f64 {
    let (x0, y0, x1, y1) = (r.0 as f64, r.1 as f64, (r.0 + r.2) as f64, (r.1 + r.3) as f64);
    samples
        .iter()
        .filter(|s| s.at.0 + s.radius >= x0 && s.at.0 - s.radius <= x1 && s.at.1 + s.radius >= y0 && s.at.1 - s.radius <= y1)
        .map(|s| s.weight)
        .sum()
}

/// The width, px at scale 1, of the band along the right edge that the grid's tick labels take.
const TICK_BAND: i64 = 60;

/// How much of the drawing the top left may cover and still be chosen: about 15 px of a link's
/// line (a sample every 3 px), or the edge of a translucent tyre.
const TOP_LEFT_ALLOWS: f64 = 5.0;

/// The top left corner, px, of a `(width, height)` key in a `size` picture through `camera`:
/// the top left (the first place a reader looks) unless it covers the drawing there; then, of the
/// places along the top, the left side and the bottom (above `taken`, the scale note), `margin`
/// from the edges, clear of `taken` and of the right edge's tick labels, the one that covers the
/// least of `scene`'s drawing.
pub fn place_key(scene: &Scene, camera: &Camera, size: (i64, i64), (kw, kh): (i64, i64), margin: i64, taken: &[Rect]) -> (i64, i64) {
    let (w, h) = size;
    let scale = super::overlay::scale_for(h as u32);
    let x_max = (w - kw - TICK_BAND * scale).max(margin);
    let y_max = (h - kh - margin).max(margin);
    let steps = 8;
    let along = |lo: i64, hi: i64| (0..=steps).map(move |k| lo + (hi - lo) * k / steps);
    let note_top = taken.iter().map(|r| r.1).min().unwrap_or(h);
    let bottom = (note_top - kh - margin).min(y_max).max(margin);
    let mut places: Vec<(i64, i64)> = Vec::new();
    places.extend(along(margin, x_max).map(|x| (x, margin)));
    places.extend(along(margin, bottom).map(|y| (margin, y)));
    places.extend(along(margin, x_max).map(|x| (x, bottom)));
    let clear = |p: &(i64, i64)| !taken.iter().any(|t| overlaps(t, &(p.0, p.1, kw, kh)));
    let samples = samples(scene, camera, size);
    let top_left = (margin, margin);
    if covered(&samples, &(margin, margin, kw, kh)) < TOP_LEFT_ALLOWS {
        return top_left;
    }
    let mut best: Option<((i64, i64), f64)> = None;
    for p in places.into_iter().filter(clear) {
        let c = covered(&samples, &(p.0, p.1, kw, kh));
        // Clearly less, so that the earlier place (the top first) keeps near ties.
        if best.is_none_or(|(_, b)| c + 2.0 < b) {
            best = Some((p, c));
        }
    }
    best.map_or(top_left, |(p, _)| p)
}
