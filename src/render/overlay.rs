//! What is drawn over the rendered picture on the CPU: a key of the parts' colours, the view and
//! grid spacing (the scale), and the surface's colour legend, in the embedded DejaVu Sans
//! (rasterised on the CPU, so the same pixels on every machine).

use crate::format::shortest as fmt_mm;
use crate::math::Point3;
use crate::scene::{palette, Camera, GridPlane, PartKind, Projection, Rgba, Scene};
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

/// The font size for text `scale` (1 at up to ~800 px wide pictures): cap height ≈ 7·scale px.
fn font_scale(scale: i64) -> PxScale {
    PxScale::from(9.6 * scale as f32)
}

/// Text width in pixels at `scale`.
fn text_width(s: &str, scale: i64) -> i64 {
    crate::picture::font::width(s, font_scale(scale)).ceil() as i64
}

/// Draws `s` anti-aliased with its capitals' tops at `y` (cap height ≈ 7·scale px).
fn text(img: &mut RgbaImage, x: i64, y: i64, s: &str, scale: i64, c: Px<u8>) {
    crate::picture::font::draw_text(img, s, font_scale(scale), (x as f32, y as f32 + 7.0 * scale as f32), [c[0], c[1], c[2]]);
}

/// The part key, the scale note (naming the grid lines drawn) and the legend.
pub fn annotate(img: &mut RgbaImage, scene: &Scene, camera: &Camera, grid: &GridPlane, minor_shown: bool) {
    let mut taken: Vec<Rect> = Vec::new();
    let (w, h) = (img.width() as i64, img.height() as i64);
    let scale = (h / 560).clamp(1, 4);
    let pad = 8 * scale;
    let line = 10 * scale;

    // The scale: which view, and what the grid's lines are.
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
    let r = (pad - 3 * scale, h - pad - 7 * scale - 3 * scale, nw + 6 * scale, 13 * scale);
    taken.push(r);
    veil(img, r.0, r.1, r.2, r.3);
    text(img, pad, h - pad - 7 * scale, &note, scale, INK);

    // The part key, for the kinds present.
    let entries: [(PartKind, &str, Rgba); 11] = [
        (PartKind::UpperArm, "upper arm", palette::UPPER_ARM),
        (PartKind::LowerArm, "lower arm", palette::LOWER_ARM),
        (PartKind::TieRod, "tie rod", palette::TIE_ROD),
        (PartKind::Knuckle, "knuckle", palette::KNUCKLE),
        (PartKind::Rack, "rack", palette::RACK),
        (PartKind::KingpinAxis, "kingpin axis", palette::KINGPIN),
        (PartKind::Rod, "push/pull rod", palette::ROD),
        (PartKind::Rocker, "rocker", palette::ROCKER),
        (PartKind::Damper, "damper", palette::DAMPER_BODY),
        (PartKind::Marker, "roll centre", palette::ROLL_CENTER),
        (PartKind::Marker, "contact point", palette::CONTACT),
    ];
    let present: Vec<_> =
        entries.iter().filter(|(k, _, c)| scene.parts.iter().any(|p| p.kind == *k && (p.color == *c || *k != PartKind::Marker))).collect();
    if scene.legend.is_none() && !present.is_empty() {
        let kw = present.iter().map(|(_, n, _)| text_width(n, scale)).max().unwrap_or(0) + 12 * scale;
        let r = (pad - 3 * scale, pad - 3 * scale, kw + 6 * scale, present.len() as i64 * line + 5 * scale);
        taken.push(r);
        veil(img, r.0, r.1, r.2, r.3);
        for (i, (_, name, c)) in present.iter().enumerate() {
            let y = pad + i as i64 * line;
            fill(img, pad, y, 8 * scale, 7 * scale, px(*c));
            text(img, pad + 12 * scale, y, name, scale, INK);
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
        let r = (x - 4 * scale, y - 22 * scale, block_w + 8 * scale, bar_h + 30 * scale);
        taken.push(r);
        veil(img, r.0, r.1, r.2, r.3);
        text(img, x, y - 18 * scale, &legend.title, scale, INK);
        for r in 0..bar_h {
            let t = 1.0 - r as f32 / (bar_h - 1).max(1) as f32;
            fill(img, x, y + r, bar_w, 1, px(legend.scale.color(t)));
        }
        let span = (legend.max - legend.min).max(1e-12);
        for (v, l) in ticks.iter().zip(&labels) {
            let ly = y + ((bar_h - 1) as f64 * (legend.max - v) / span).round() as i64;
            fill(img, x + bar_w - 3 * scale, ly, 3 * scale, scale, INK);
            text(img, x + bar_w + 4 * scale, ly - 3 * scale, l, scale, INK);
        }
    }

    edge_axes(img, scene, camera, scale, &mut taken);
    grid_labels(img, grid, camera, scale, &mut taken);
}

/// x, y, width, height in pixels.
type Rect = (i64, i64, i64, i64);

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
}

/// The coordinates of the major grid lines in the orthographic views, in mm, written at the image's
/// top edge (lines upright on the screen) and right edge (level lines), wherever they have room.
fn grid_labels(img: &mut RgbaImage, grid: &GridPlane, camera: &Camera, scale: i64, taken: &mut Vec<Rect>) {
    use crate::scene::View;
    let (w, h) = (img.width() as i64, img.height() as i64);
    let to_px = |p: &crate::math::Point3| {
        let q = camera.project(p);
        ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
    };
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
                vec![(x - scale, pad - scale, tw + 2 * scale, 9 * scale)]
            } else {
                let y = pa.1.round() as i64 - 9 * scale;
                vec![(w - pad - tw - scale, y - scale, tw + 2 * scale, 9 * scale), (pad - scale, y - scale, tw + 2 * scale, 9 * scale)]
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
    let to_px = |p: &Point3| {
        let q = camera.project(p);
        ((q.x + 1.0) / 2.0 * w as f64, (1.0 - q.y) / 2.0 * h as f64)
    };
    let s = scale as f64;
    let (tick_len, gap) = (5.0 * s, 3.0 * s);
    let th = 9 * scale;
    for axis in &scene.edge_axes {
        let (Some(&lo), Some(&hi)) = (axis.values.first(), axis.values.last()) else { continue };
        let mut best: Option<(usize, Vec<Placed>)> = None;
        for (points, outward) in &axis.edges {
            let length: f64 = points.windows(2).map(|p| (p[1] - p[0]).norm()).sum();
            // The screen direction away from the edge at `p`: `outward` projected.
            let dir = |p: &Point3| {
                let (a, b) = (to_px(p), to_px(&(p + outward * (0.05 * length.max(1e-6)))));
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let n = (dx * dx + dy * dy).sqrt();
                if n > 1e-6 {
                    (dx / n, dy / n)
                } else {
                    (0.0, 1.0)
                }
            };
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
