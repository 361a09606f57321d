//! What is drawn over the rendered picture on the CPU: a key of the parts' colours, the view and
//! grid spacing (the scale), the surface's colour legend, the view's dimensions and the labels of
//! the scene (the ghosts' names), in the embedded DejaVu Sans (rasterised on the CPU, so the same
//! pixels on every machine).

use super::labels::{overlaps, Rect};
use crate::format::shortest as fmt_mm;
use crate::math::Point3;
use crate::scene::{palette, Camera, DimensionShape, GridPlane, PartKind, Projection, Rgba, Scene};
use ab_glyph::PxScale;
use image::{Rgba as Px, RgbaImage};

const INK: Px<u8> = Px([40, 40, 44, 255]);

fn px(c: Rgba) -> Px<u8> {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Px([b(c[0]), b(c[1]), b(c[2]), 255])
}

fn fill(img: &mut RgbaImage, x: i64, y: i64, w: i64, h: i64, c: Px<u8>) {
    for yy in y.max(0)..(y + h).min(img.height() as i64) {
        for xx in x.max(0)..(x + w).min(img.width() as i64) {
            img.put_pixel(xx as u32, yy as u32, c);
        }
    }
}

/// Lightens a rectangle towards white so text over the picture stays legible.
fn veil(img: &mut RgbaImage, x: i64, y: i64, w: i64, h: i64) {
    for yy in y.max(0)..(y + h).min(img.height() as i64) {
        for xx in x.max(0)..(x + w).min(img.width() as i64) {
            let p = img.get_pixel_mut(xx as u32, yy as u32);
            for c in 0..3 {
                p[c] = (255 - (255 - p[c] as u16) * 3 / 20) as u8;
            }
        }
    }
}

/// The type at `scale` 1 (pictures up to 1119 px tall), px of ab_glyph's scale (DejaVu Sans'
/// ascent to descent, 1.164 em): an em of 12.0 px, so the key and the labels read at no less than
/// the page's 11 px small print where the page shows a picture at its own size (issue 25; it was
/// 9.6, an 8.2 px em).
pub const TYPE_PX: f32 = 14.0;

/// The font size for text `scale` (1 up to 1119 px tall pictures, then 2, …).
fn font_scale(scale: i64) -> PxScale {
    PxScale::from(TYPE_PX * scale as f32)
}

/// DejaVu Sans' cap height (1493 of its 2384 units ascent to descent) at `scale`, px.
fn cap(scale: i64) -> i64 {
    (0.6263 * TYPE_PX * scale as f32).round() as i64
}

/// Its descender ('p': 426 units) at `scale`, px, rounded up.
fn desc(scale: i64) -> i64 {
    (0.1787 * TYPE_PX * scale as f32).ceil() as i64
}

/// The height of a one-line label's box: the text and a pixel a scale above and below.
fn label_h(scale: i64) -> i64 {
    cap(scale) + desc(scale) + 2 * scale
}

/// Text width in pixels at `scale`.
fn text_width(s: &str, scale: i64) -> i64 {
    crate::picture::font::width(s, font_scale(scale)).ceil() as i64
}

/// Draws `s` anti-aliased with its capitals' tops at `y` (see [`cap`]).
fn text(img: &mut RgbaImage, x: i64, y: i64, s: &str, scale: i64, c: Px<u8>) {
    crate::picture::font::draw_text(img, s, font_scale(scale), (x as f32, (y + cap(scale)) as f32), [c[0], c[1], c[2]]);
}

/// The scale of the overlay's type and lines for a picture `height` px tall.
pub fn scale_for(height: u32) -> i64 {
    (height as i64 / 560).clamp(1, 4)
}

/// One line of the part key: the kind, its name and its colour.
type KeyEntry = (PartKind, &'static str, Rgba);

/// The key's entries: the kinds present (a marker's by its colour).
fn key_entries(scene: &Scene) -> Vec<&'static KeyEntry> {
    let entries: &'static [KeyEntry] = &palette::KEY;
    entries.iter().filter(|(k, _, c)| scene.parts.iter().any(|p| p.kind == *k && (p.color == *c || *k != PartKind::Marker))).collect()
}

/// The box (x, y, width, height, px) of the key of `entries` at `scale` in a `(w, h)` picture:
/// where the scene fixed it, else clear of the drawing and of `taken`; `None` when there is no key
/// (a colour legend takes its place, or nothing is keyed).
fn place_key_box(scene: &Scene, camera: &Camera, (w, h): (i64, i64), entries: &[&KeyEntry], scale: i64, taken: &[Rect]) -> Option<Rect> {
    if scene.legend.is_some() || entries.is_empty() {
        return None;
    }
    let line = cap(scale) + desc(scale) + scale;
    let kw = entries.iter().map(|(_, n, _)| text_width(n, scale)).max().unwrap_or(0) + cap(scale) + 5 * scale + 6 * scale;
    let kh = entries.len() as i64 * line + 4 * scale;
    let (x, y) = scene.key_at.unwrap_or_else(|| super::keyplace::place_key(scene, camera, (w, h), (kw, kh), 5 * scale, taken));
    Some((x, y, kw, kh))
}

/// Where [`annotate`] puts the part key of `scene` in a `width` × `height` picture through
/// `camera` (its box: x, y, width, height, px), or `None` when it draws none: an animation asks
/// once, of a scene holding all its poses, and fixes the corner in every frame's [`Scene::key_at`].
pub fn key_box(scene: &Scene, camera: &Camera, (width, height): (u32, u32), minor_shown: bool) -> Option<Rect> {
    let (w, h) = (width as i64, height as i64);
    let scale = scale_for(height);
    let (_, note) = scale_note(scene, camera, minor_shown, h, scale);
    place_key_box(scene, camera, (w, h), &key_entries(scene), scale, &[note])
}

/// The note at the bottom left, naming the view and the grid lines drawn, and its box.
fn scale_note(scene: &Scene, camera: &Camera, minor_shown: bool, h: i64, scale: i64) -> (String, Rect) {
    let pad = 8 * scale;
    let projection = match camera.projection {
        Projection::Orthographic { .. } => "orthographic",
        Projection::Perspective { .. } => "perspective",
    };
    let plane = match camera.view {
        crate::scene::View::Front | crate::scene::View::Side => {
            format!("behind, z from {}", scene.z_datum.1)
        }
        _ => "on the ground".to_string(),
    };
    let spacing = if minor_shown {
        format!("{} mm / {} mm", fmt_mm(scene.grid.0), fmt_mm(scene.grid.1))
    } else {
        format!("{} mm", fmt_mm(scene.grid.1))
    };
    let note = format!("{} view ({projection})   grid {spacing}, {plane}", camera.view.name());
    let nw = text_width(&note, scale);
    let top = h - pad - cap(scale);
    let r = (pad - 3 * scale, top - 3 * scale, nw + 6 * scale, cap(scale) + desc(scale) + 4 * scale);
    (note, r)
}

/// The part key, the scale note (naming the grid lines drawn), the legend, the view's dimensions
/// and the scene's labels; returns where the dimensions and labels went.
pub fn annotate(img: &mut RgbaImage, scene: &Scene, camera: &Camera, grid: &GridPlane, minor_shown: bool) -> Vec<super::Annotation> {
    let mut taken: Vec<Rect> = Vec::new();
    let (w, h) = (img.width() as i64, img.height() as i64);
    let scale = scale_for(img.height());
    let pad = 8 * scale;
    let line = cap(scale) + desc(scale) + scale;

    // The scale: which view, and what the grid's lines are.
    let (note, r) = scale_note(scene, camera, minor_shown, h, scale);
    let top = r.1 + 3 * scale;
    taken.push(r);
    veil(img, r.0, r.1, r.2, r.3);
    text(img, pad, top, &note, scale, INK);

    // The part key, for the kinds present, where it covers the least of the drawing.
    let entries = key_entries(scene);
    if let Some(r) = place_key_box(scene, camera, (w, h), &entries, scale, &taken) {
        let (x, y) = (r.0, r.1);
        taken.push(r);
        veil(img, r.0, r.1, r.2, r.3);
        let swatch = cap(scale);
        for (i, (_, name, c)) in entries.iter().enumerate() {
            let (x, y) = (x + 3 * scale, y + 3 * scale + i as i64 * line);
            fill(img, x, y, swatch, swatch, px(*c));
            text(img, x + swatch + 5 * scale, y, name, scale, INK);
        }
    }

    // The colour legend: a vertical bar, ticked at round values (a 1-2-5 step).
    if let Some(legend) = &scene.legend {
        let bar_w = 14 * scale;
        let bar_h = (h * 55 / 100).max(20);
        let (ticks, decimals) = round_ticks(legend.min, legend.max, 5);
        let labels: Vec<String> = ticks.iter().map(|&v| crate::plot::scale::label(v, decimals)).collect();
        let label_w = labels.iter().map(|l| text_width(l, scale)).max().unwrap_or(0);
        let title_w = text_width(&legend.title, scale);
        let block_w = (bar_w + 6 * scale + label_w).max(title_w);
        let x = w - pad - block_w;
        let y = (h - bar_h) / 2;
        let title_y = y - cap(scale) - desc(scale) - 5 * scale;
        let r = (x - 4 * scale, title_y - 4 * scale, block_w + 8 * scale, bar_h + (y - title_y) + 12 * scale);
        taken.push(r);
        veil(img, r.0, r.1, r.2, r.3);
        text(img, x, title_y, &legend.title, scale, INK);
        for r in 0..bar_h {
            let t = 1.0 - r as f32 / (bar_h - 1).max(1) as f32;
            fill(img, x, y + r, bar_w, 1, px(legend.scale.color(t)));
        }
        let span = (legend.max - legend.min).max(1e-12);
        for (v, l) in ticks.iter().zip(&labels) {
            let ly = y + ((bar_h - 1) as f64 * (legend.max - v) / span).round() as i64;
            fill(img, x + bar_w - 3 * scale, ly, 3 * scale, scale, INK);
            text(img, x + bar_w + 4 * scale, ly - cap(scale) / 2, l, scale, INK);
        }
    }

    let mut placed = dimensions(img, scene, camera, scale, &mut taken);
    placed.extend(labels(img, scene, camera, scale, &mut taken));
    edge_axes(img, scene, camera, scale, &mut taken);
    grid_labels(img, grid, camera, scale, &mut taken);
    placed
}

/// The coordinates of the major grid lines in the orthographic views, in mm, written at the image's
/// top edge (lines upright on the screen) and right edge (level lines), wherever they have room.
fn grid_labels(img: &mut RgbaImage, grid: &GridPlane, camera: &Camera, scale: i64, taken: &mut Vec<Rect>) {
    use crate::scene::View;
    let (w, h) = (img.width() as i64, img.height() as i64);
    let to_px = |p: &Point3| to_px(camera, (w, h), p);
    // The world axis each grid direction measures, and the sign from grid to world coordinates.
    let (u_axis, u_sign, v_axis) = match camera.view {
        View::Front => ("y", 1.0, "z"),
        View::Side => ("x", -1.0, "z"),
        View::Top => ("x", 1.0, "y"),
        View::Iso => return,
    };
    let major = grid.spacing.1;
    let pad = 8 * scale;
    for (along_u, (r0, r1), o, axis, sign) in
        [(true, grid.s_range, grid.origin_uv.0, u_axis, u_sign), (false, grid.t_range, grid.origin_uv.1, v_axis, 1.0)]
    {
        let mut placed: Vec<Rect> = Vec::new();
        for k in ((o + r0) / major).ceil() as i64..=((o + r1) / major).floor() as i64 {
            let c = k as f64 * major - o;
            let (a, b) = if along_u {
                (grid.origin + grid.u * c + grid.v * grid.t_range.0, grid.origin + grid.u * c + grid.v * grid.t_range.1)
            } else {
                (grid.origin + grid.v * c + grid.u * grid.s_range.0, grid.origin + grid.v * c + grid.u * grid.s_range.1)
            };
            let (pa, pb) = (to_px(&a), to_px(&b));
            let value = sign * k as f64 * major;
            let label = format!("{axis} {}", fmt_mm(if value == 0.0 { 0.0 } else { value }));
            let tw = text_width(&label, scale);
            let upright = (pa.0 - pb.0).abs() < (pa.1 - pb.1).abs();
            // Upright lines are labelled at the top; level ones at the right, else the left.
            let candidates: Vec<Rect> = if upright {
                let x = pa.0.round() as i64 + 3 * scale;
                vec![(x - scale, pad - scale, tw + 2 * scale, label_h(scale))]
            } else {
                let y = pa.1.round() as i64 - label_h(scale);
                let lh = label_h(scale);
                vec![(w - pad - tw - scale, y - scale, tw + 2 * scale, lh), (pad - scale, y - scale, tw + 2 * scale, lh)]
            };
            let fits = |r: &Rect| {
                let inside = r.0 >= 0 && r.1 >= 0 && r.0 + r.2 <= w && r.1 + r.3 <= h;
                let gap = (r.0 - 4 * scale, r.1 - 2 * scale, r.2 + 8 * scale, r.3 + 4 * scale);
                inside && !taken.iter().any(|t| overlaps(t, r)) && !placed.iter().any(|l| overlaps(l, &gap))
            };
            if let Some(r) = candidates.into_iter().find(fits) {
                veil(img, r.0, r.1, r.2, r.3);
                text(img, r.0 + scale, r.1 + scale, &label, scale, LABEL);
                placed.push(r);
            }
        }
        taken.append(&mut placed);
    }
}

const LABEL: Px<u8> = Px([95, 98, 104, 255]);

/// Round values within `lo ..= hi`: the multiples of the 1-2-5 step (the charts' `nice_step`) that
/// divides the span into about `intervals`, and the decimals their labels need.
fn round_ticks(lo: f64, hi: f64, intervals: usize) -> (Vec<f64>, usize) {
    use crate::plot::scale::{decimals_for, nice_step};
    if !lo.is_finite() || !hi.is_finite() || hi <= lo {
        return (Vec::new(), 0);
    }
    let step = nice_step(hi - lo, intervals);
    let (first, last) = ((lo / step - 1e-9).ceil() as i64, (hi / step + 1e-9).floor() as i64);
    let ticks = (first..=last).map(|k| k as f64 * step).map(|v| if v == 0.0 { 0.0 } else { v }).collect();
    (ticks, decimals_for(step))
}

/// The point of a polyline at parameter `v`, linear between its points (`values` increasing).
fn along(points: &[Point3], values: &[f64], v: f64) -> Option<Point3> {
    let i = values.windows(2).position(|w| w[0] <= v && v <= w[1])?;
    let f = if values[i + 1] > values[i] { (v - values[i]) / (values[i + 1] - values[i]) } else { 0.0 };
    Some(points[i] + (points[i + 1] - points[i]) * f)
}

/// A label laid out beside an anchor: its box, and where its text starts.
struct Placed {
    rect: Rect,
    text: String,
    tick: ((f64, f64), (f64, f64)),
}

/// The box of `tw` × `th` pixels whose edge nearest the anchor `a` lies `gap` pixels from it in
/// the screen direction `d` (unit).
fn beside(a: (f64, f64), d: (f64, f64), gap: f64, tw: i64, th: i64) -> Rect {
    let (hw, hh) = (tw as f64 / 2.0, th as f64 / 2.0);
    let reach = (hw / d.0.abs().max(1e-9)).min(hh / d.1.abs().max(1e-9));
    let (cx, cy) = (a.0 + d.0 * (gap + reach), a.1 + d.1 * (gap + reach));
    ((cx - hw).round() as i64, (cy - hh).round() as i64, tw, th)
}

/// The surface's own axes (λ, rack): round tick values along an edge of the part, each with a
/// tick mark pointing away from it, and the axis title past its high end. Of each axis's
/// edges, the one where most labels fit (inside the image, clear of the key and the legend).
fn edge_axes(img: &mut RgbaImage, scene: &Scene, camera: &Camera, scale: i64, taken: &mut Vec<Rect>) {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let to_px = |p: &Point3| to_px(camera, (w, h), p);
    let s = scale as f64;
    let (tick_len, gap) = (5.0 * s, 3.0 * s);
    let th = label_h(scale);
    for axis in &scene.edge_axes {
        let (Some(&lo), Some(&hi)) = (axis.values.first(), axis.values.last()) else { continue };
        let mut best: Option<(usize, Vec<Placed>)> = None;
        for (points, outward) in &axis.edges {
            let length: f64 = points.windows(2).map(|p| (p[1] - p[0]).norm()).sum();
            // The screen direction away from the edge at `p`: `outward` projected.
            let dir = |p: &Point3| screen_step_dir(camera, (w, h), p, &(outward * (0.05 * length.max(1e-6))), 1e-6);
            // Fewer ticks where the edge is short on screen: the most (up to six intervals) whose
            // labels keep clear of each other.
            let mut chosen: Vec<Placed> = Vec::new();
            for intervals in (2..=6).rev() {
                let (ticks, decimals) = round_ticks(lo, hi, intervals);
                let mut placed: Vec<Placed> = Vec::new();
                let mut clear = true;
                for v in ticks {
                    let Some(p) = along(points, &axis.values, v) else { continue };
                    let (a, d) = (to_px(&p), dir(&p));
                    let label = crate::plot::scale::label(v, decimals);
                    let rect = beside(a, d, tick_len + gap, text_width(&label, scale) + 2 * scale, th);
                    let spaced = (rect.0 - 3 * scale, rect.1 - scale, rect.2 + 6 * scale, rect.3 + 2 * scale);
                    clear &= !placed.iter().any(|q| overlaps(&q.rect, &spaced));
                    placed.push(Placed { rect, text: label, tick: (a, (a.0 + d.0 * tick_len, a.1 + d.1 * tick_len)) });
                }
                if clear && placed.len() >= 2 {
                    chosen = placed;
                    break;
                }
                chosen = placed;
            }
            // The title, past the edge's high end, along it (clear of the part and the labels).
            if let [.., p, q] = &points[..] {
                let (a, b) = (to_px(p), to_px(q));
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let n = (dx * dx + dy * dy).sqrt();
                let d = if n > 1e-6 { (dx / n, dy / n) } else { dir(q) };
                let rect = beside(b, d, tick_len + gap, text_width(&axis.title, scale) + 2 * scale, th);
                chosen.push(Placed { rect, text: axis.title.clone(), tick: (b, b) });
            }
            let fits = |r: &Rect| r.0 >= 0 && r.1 >= 0 && r.0 + r.2 <= w && r.1 + r.3 <= h && !taken.iter().any(|t| overlaps(t, r));
            let n = chosen.iter().filter(|q| fits(&q.rect)).count();
            if best.as_ref().is_none_or(|(m, _)| n > *m) {
                best = Some((n, chosen));
            }
        }
        let Some((_, placed)) = best else { continue };
        for q in placed {
            let fits = q.rect.0 >= 0 && q.rect.1 >= 0 && q.rect.0 + q.rect.2 <= w && q.rect.1 + q.rect.3 <= h;
            if !fits || taken.iter().any(|t| overlaps(t, &q.rect)) {
                continue;
            }
            line(img, q.tick.0, q.tick.1, scale, INK);
            veil(img, q.rect.0, q.rect.1, q.rect.2, q.rect.3);
            text(img, q.rect.0 + scale, q.rect.1 + scale, &q.text, scale, INK);
            taken.push(q.rect);
        }
    }
}

/// A point's pixel coordinates in a `w` × `h` picture through `camera`.
fn to_px(camera: &Camera, (w, h): (i64, i64), p: &Point3) -> (f64, f64) {
    let q = camera.project(p);
    ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
}

/// The unit screen direction of the world direction `d` at `p` (down the screen when it has none).
fn screen_dir(camera: &Camera, size: (i64, i64), p: &Point3, d: &crate::math::Vector3) -> (f64, f64) {
    screen_step_dir(camera, size, p, &(d * 10.0), 1e-9)
}

/// The unit screen direction from `p` to `p + step`, or down the screen where that is under
/// `min_px` pixels long.
fn screen_step_dir(camera: &Camera, size: (i64, i64), p: &Point3, step: &crate::math::Vector3, min_px: f64) -> (f64, f64) {
    let (a, b) = (to_px(camera, size, p), to_px(camera, size, &(p + step)));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = (dx * dx + dy * dy).sqrt();
    if n > min_px {
        (dx / n, dy / n)
    } else {
        (0.0, 1.0)
    }
}

/// `d` turned by `deg` on the screen (y down: positive turns clockwise).
fn turned(d: (f64, f64), deg: f64) -> (f64, f64) {
    let (s, c) = deg.to_radians().sin_cos();
    (d.0 * c - d.1 * s, d.0 * s + d.1 * c)
}

/// A label's box beside the anchor `a`: on the side `d` points to if it fits (inside the picture,
/// clear of `taken`), else turned a little, then square, then opposite; else where it overlaps
/// the fewest.
fn place(a: (f64, f64), d: (f64, f64), gap: f64, tw: i64, th: i64, (w, h): (i64, i64), taken: &[Rect]) -> Rect {
    let candidates: Vec<Rect> =
        [0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 135.0, -135.0, 180.0].iter().map(|&t| beside(a, turned(d, t), gap, tw, th)).collect();
    let inside = |r: &Rect| r.0 >= 0 && r.1 >= 0 && r.0 + r.2 <= w && r.1 + r.3 <= h;
    // Clear by 3 px, so that two names side by side do not read as one.
    let clashes = |r: &Rect| taken.iter().filter(|t| overlaps(t, &(r.0 - 3, r.1 - 1, r.2 + 6, r.3 + 2))).count();
    candidates.iter().filter(|r| inside(r)).min_by_key(|r| clashes(r)).or(candidates.first()).copied().expect("ten candidates")
}

/// The view's dimensions ([`crate::scene::Dimension`]): lines in the scene's plane projected, and
/// each value on a veil beside them, clear of the key, the note and each other where it can be.
fn dimensions(img: &mut RgbaImage, scene: &Scene, camera: &Camera, scale: i64, taken: &mut Vec<Rect>) -> Vec<super::Annotation> {
    let size = (img.width() as i64, img.height() as i64);
    let s = scale as f64;
    let mut out = Vec::new();
    for d in scene.dimensions.iter().filter(|d| d.view == camera.view) {
        let p = |q: &Point3| to_px(camera, size, q);
        let mut lines = Vec::new();
        match &d.shape {
            DimensionShape::Angle { vertex, from, to, length, radius } => {
                // The reference (the vertical) dashed, the measured ray solid, the arc between.
                let (v, f) = (p(vertex), p(&(vertex + from * *length)));
                // An odd number of dash lengths, so that dashes start and end the ray.
                let n = ((f.0 - v.0).hypot(f.1 - v.1) / (6.0 * s)).floor().max(1.0) as usize | 1;
                for k in (0..n).step_by(2) {
                    let t = |k: usize| k as f64 / n as f64;
                    let at = |t: f64| (v.0 + (f.0 - v.0) * t, v.1 + (f.1 - v.1) * t);
                    lines.push((at(t(k)), at(t(k + 1))));
                }
                lines.push((v, p(&(vertex + to * *length))));
                let arc: Vec<(f64, f64)> =
                    (0..=24).map(|k| k as f64 / 24.0).map(|t| p(&(vertex + (from * (1.0 - t) + to * t).normalize() * *radius))).collect();
                lines.extend(arc.windows(2).map(|w| (w[0], w[1])));
            }
            DimensionShape::Distance { a, b, offset } => {
                // Extension lines past the dimension line, which ends in ticks across it.
                let (pa, pb) = (p(&(a + offset)), p(&(b + offset)));
                lines.push((p(a), p(&(a + offset * 1.25))));
                lines.push((p(b), p(&(b + offset * 1.25))));
                lines.push((pa, pb));
                let up = screen_dir(camera, size, a, &-offset);
                let tick = 4.0 * s;
                for e in [pa, pb] {
                    lines.push(((e.0 - up.0 * tick, e.1 - up.1 * tick), (e.0 + up.0 * tick, e.1 + up.1 * tick)));
                }
            }
        }
        for (a, b) in &lines {
            line(img, *a, *b, scale, INK);
        }
        let (tw, th) = (text_width(&d.label, scale) + 2 * scale, label_h(scale));
        let anchor = p(&d.label_at);
        let rect = place(anchor, screen_dir(camera, size, &d.label_at, &d.label_dir), 4.0 * s, tw, th, size, taken);
        veil(img, rect.0, rect.1, rect.2, rect.3);
        text(img, rect.0 + scale, rect.1 + scale, &d.label, scale, INK);
        taken.push(rect);
        out.push(super::Annotation { text: d.label.clone(), rect, lines });
    }
    out
}

/// The scene's labels: each name on a veil a leader's length from its point, on its side where
/// it fits, joined to the point by the leader.
fn labels(img: &mut RgbaImage, scene: &Scene, camera: &Camera, scale: i64, taken: &mut Vec<Rect>) -> Vec<super::Annotation> {
    let size = (img.width() as i64, img.height() as i64);
    let mut out = Vec::new();
    for l in &scene.labels {
        let a = to_px(camera, size, &l.at);
        let (tw, th) = (text_width(&l.text, scale) + 2 * scale, label_h(scale));
        let rect = place(a, screen_dir(camera, size, &l.at, &l.toward), 14.0 * scale as f64, tw, th, size, taken);
        // The leader: from the point to the nearest point of the box.
        let near = ((a.0).clamp(rect.0 as f64, (rect.0 + rect.2) as f64), (a.1).clamp(rect.1 as f64, (rect.1 + rect.3) as f64));
        line(img, a, near, scale, INK);
        fill(img, a.0.round() as i64 - scale, a.1.round() as i64 - scale, 2 * scale + 1, 2 * scale + 1, INK);
        veil(img, rect.0, rect.1, rect.2, rect.3);
        text(img, rect.0 + scale, rect.1 + scale, &l.text, scale, INK);
        taken.push(rect);
        out.push(super::Annotation { text: l.text.clone(), rect, lines: vec![(a, near)] });
    }
    out
}

/// A straight line `width` pixels thick from `a` to `b` (pixel coordinates).
fn line(img: &mut RgbaImage, a: (f64, f64), b: (f64, f64), width: i64, c: Px<u8>) {
    let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as i64;
    if n == 0 {
        return;
    }
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        fill(img, (x - width as f64 / 2.0).round() as i64, (y - width as f64 / 2.0).round() as i64, width, width, c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The colour bar's and the surface axes' ticks: round values inside the range, a 1-2-5 step.
    #[test]
    fn ticks_are_round_values_inside_the_range() {
        assert_eq!(round_ticks(-2.88, 0.875, 5), (vec![-2.0, -1.0, 0.0], 0));
        assert_eq!(round_ticks(-4.76, 6.3, 5), (vec![-4.0, -2.0, 0.0, 2.0, 4.0, 6.0], 0));
        assert_eq!(round_ticks(-30.0, 30.0, 6), (vec![-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0], 0));
        let (t, d) = round_ticks(0.013, 0.071, 5);
        assert_eq!((t.len(), d), (6, 2));
        assert!(t.iter().all(|v| (v * 100.0 - (v * 100.0).round()).abs() < 1e-9 && (0.013..=0.071).contains(v)), "{t:?}");
        assert_eq!(round_ticks(1.0, 1.0, 5).0, Vec::<f64>::new());
        assert_eq!(round_ticks(f64::NAN, 1.0, 5).0, Vec::<f64>::new());
    }

    #[test]
    fn along_interpolates_an_edge_by_its_parameter() {
        let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0), Point3::new(10.0, 20.0, 0.0)];
        let vals = [-1.0, 0.0, 2.0];
        assert_eq!(along(&pts, &vals, -0.5), Some(Point3::new(5.0, 0.0, 0.0)));
        assert_eq!(along(&pts, &vals, 1.0), Some(Point3::new(10.0, 10.0, 0.0)));
        assert_eq!(along(&pts, &vals, 2.0), Some(Point3::new(10.0, 20.0, 0.0)));
        assert_eq!(along(&pts, &vals, 2.5), None);
    }
}
