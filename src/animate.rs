//! `wishbone animate`: the linkage moving through its travel (bump), its rack (steer) or the axle's
//! roll, there and back, as a looping animated PNG (APNG, the `png` crate's animation support).
//!
//! Every frame is drawn by one [`Renderer`] (one device) with one camera, framed on the motion's
//! extremes so nothing moves out of the picture; the design pose is ghosted (translucent) under the
//! moving one, and a caption gives the frame's travel, rack or roll angle. The frames share one
//! palette of [`COLOURS`] colours chosen from every frame's pixels ([`crate::quantize`]; an indexed
//! PNG is a third of the size of an RGB one for these pictures) and a transparent index: each frame after
//! the first is the rectangle that changed, its unchanged pixels transparent over the frame before.
//! The same inputs give the same bytes.

use crate::design::{Axle, Design};
use crate::export::there_and_back;
use crate::kinematics::{Corner, PoseError, RollError};
use crate::math::Real;
use crate::render::{RenderError, Renderer};
use crate::scene::{Camera, PartKind, Scene, SceneOptions, View};
use ab_glyph::PxScale;
use image::RgbaImage;

/// The motion shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Travel 0 → full bump → full droop → 0, at rack 0.
    Bump,
    /// Rack 0 → max → min → 0, at design travel (front only).
    Steer,
    /// The axle (SPEC §6) at roll 0 → +3° → −3° → 0, rack 0, both corners from ahead.
    Roll,
}

impl Motion {
    pub fn name(self) -> &'static str {
        match self {
            Motion::Bump => "bump",
            Motion::Steer => "steer",
            Motion::Roll => "roll",
        }
    }
}

/// The roll motion's extreme, degrees (as `wishbone roll`'s default range).
pub const ROLL_DEG: Real = 3.0;

/// Why no animation could be made.
#[derive(Debug, thiserror::Error)]
pub enum AnimateError {
    #[error("{file}: {source}")]
    Pose { file: String, source: PoseError },
    #[error("{file}: {source}")]
    Roll { file: String, source: RollError },
    #[error("{file}: --motion steer needs a front corner with a `rack` range")]
    NoSteer { file: String },
    #[error("{0}")]
    Render(#[from] RenderError),
    #[error("encoding the animated PNG failed: {0}")]
    Encode(String),
    #[error("{0}")]
    Memory(#[from] crate::memory::MemoryError),
}

/// Bytes an animation holds at once, about: every frame's RGBA pixels, their RGB copy for the
/// shared palette and each pixel's index (8 bytes a pixel a frame), and the encoder's output at
/// most as large again as the index.
pub fn estimated_bytes(req: &Request) -> u64 {
    let pixels = req.size.0 as u64 * req.size.1 as u64 * req.frames as u64;
    pixels.saturating_mul(9)
}

/// What to draw.
#[derive(Debug, Clone, Copy)]
pub struct Request {
    pub motion: Motion,
    /// Frames per loop (at least 2).
    pub frames: usize,
    pub view: View,
    pub size: (u32, u32),
    /// One loop, seconds.
    pub cycle_s: Real,
}

/// The motion's value at each frame (travel or rack mm, roll degrees): there and back, the frame
/// after the last being the first again.
pub fn values(design: &Design, motion: Motion, frames: usize) -> Result<Vec<Real>, AnimateError> {
    let (lo, hi) = match motion {
        Motion::Bump => (-design.travel.droop, design.travel.bump),
        Motion::Steer => match (design.axle, design.rack) {
            (Axle::Front, Some(r)) => (r.min, r.max),
            _ => return Err(AnimateError::NoSteer { file: design.file.clone() }),
        },
        Motion::Roll => (-ROLL_DEG, ROLL_DEG),
    };
    let mut v = there_and_back(lo, hi, frames.max(2) + 1);
    v.pop();
    Ok(v)
}

/// The caption of a frame.
pub fn caption(motion: Motion, v: Real) -> String {
    let v = v + 0.0; // no "-0.0"
    match motion {
        Motion::Bump => format!("bump: travel {v:+.1} mm"),
        Motion::Steer => format!("steer: rack {v:+.1} mm"),
        Motion::Roll => format!("roll: {v:+.2}°"),
    }
}

/// The scene of one frame: the pose at `v`, and (when `ghost`) the design pose translucent.
fn scene_at(design: &Design, corner: &Corner, motion: Motion, v: Real) -> Result<Scene, AnimateError> {
    let pose_err = |source| AnimateError::Pose { file: design.file.clone(), source };
    Ok(match motion {
        Motion::Bump | Motion::Steer => {
            let (t, r) = if motion == Motion::Bump { (v, 0.0) } else { (0.0, v) };
            let pose = corner.pose_at_travel(t, r).map_err(pose_err)?;
            Scene::from_pose(design, corner, &pose, SceneOptions::default())
        }
        Motion::Roll => {
            let p = corner.roll_point(v, 0.0).map_err(|source| AnimateError::Roll { file: design.file.clone(), source })?;
            Scene::rolled(design, corner, &p, SceneOptions { mirror: true, ..Default::default() })
        }
    })
}

/// The moving parts of `ghost`, translucent, added to `scene`.
fn add_ghost(scene: &mut Scene, ghost: &Scene) {
    for p in &ghost.parts {
        let moves = !matches!(p.kind, PartKind::Chassis | PartKind::Rack | PartKind::Marker | PartKind::Axes | PartKind::Surface);
        if moves {
            let mut q = p.clone();
            q.color[3] *= 0.28;
            scene.parts.push(q);
        }
    }
}

/// Every frame of the animation, RGBA, with its caption drawn.
pub fn frames(renderer: &Renderer, design: &Design, corner: &Corner, req: &Request) -> Result<Vec<RgbaImage>, AnimateError> {
    let values = values(design, req.motion, req.frames)?;
    let (w, h) = req.size;
    let ghost = scene_at(design, corner, req.motion, 0.0)?;
    // One camera for every frame, framed on the extremes and the design pose.
    let (lo, hi) = values.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let mut framing = ghost.clone();
    for v in [lo, hi] {
        framing.parts.extend(scene_at(design, corner, req.motion, v)?.parts);
    }
    let camera = Camera::for_scene(req.view, &framing, w, h);
    // There and back passes most values twice (every one, when the range is symmetric and the
    // frame count a multiple of four): a frame at a value already drawn is that frame again, as
    // the same scene through the same camera draws the same pixels.
    let mut drawn: Vec<(u64, usize)> = Vec::with_capacity(values.len());
    let mut out: Vec<RgbaImage> = Vec::with_capacity(values.len());
    for &v in &values {
        if let Some(&(_, k)) = drawn.iter().find(|(bits, _)| *bits == v.to_bits()) {
            out.push(out[k].clone());
            continue;
        }
        let mut scene = scene_at(design, corner, req.motion, v)?;
        if v != 0.0 {
            add_ghost(&mut scene, &ghost);
        }
        let mut img = renderer.render(&scene, &camera, w, h)?;
        draw_caption(&mut img, &caption(req.motion, v));
        drawn.push((v.to_bits(), out.len()));
        out.push(img);
    }
    Ok(out)
}

/// Draws `s` at the bottom left, dark on a white band (opaque: the view's own caption, the grid's
/// size, is under it, and showed through a translucent band as a second line of text).
fn draw_caption(img: &mut RgbaImage, s: &str) {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let size = (h as f32 / 16.0).clamp(10.0, 40.0);
    let scale = PxScale::from(size);
    let band = (size * 1.5).ceil() as i64;
    for y in (h - band).max(0)..h {
        for x in 0..w {
            *img.get_pixel_mut(x as u32, y as u32) = image::Rgba([255, 255, 255, 255]);
        }
    }
    let baseline = (h - band / 2) as f32 + size * 0.36;
    crate::font::draw_text(img, s, scale, (size * 0.5, baseline), [30, 30, 30]);
}

/// One palette for every frame: [`crate::quantize`] over all their pixels, in [`COLOURS`].
fn palette(frames: &[RgbaImage]) -> crate::quantize::Quantized {
    let mut rgb = Vec::with_capacity(frames.iter().map(|f| f.as_raw().len() / 4 * 3).sum());
    for p in frames.iter().flat_map(|f| f.as_raw().chunks_exact(4)) {
        rgb.extend_from_slice(&p[..3]);
    }
    crate::quantize::quantize(&rgb, COLOURS)
}

/// The colours of an animation: moving, at its small size, 64 look as the views' 256 do (the
/// tyre's shading a step coarser), and the fsae-front animations take 153 kB instead of 199 kB.
const COLOURS: usize = 64;

/// The transparent index (after the palette's [`COLOURS`]): after the first frame, a pixel the
/// same as in the frame before.
const UNCHANGED: u8 = COLOURS as u8;

/// The frames as one looping APNG, indexed colour; each frame shows for `cycle_s / frames`.
pub fn encode(frames: &[RgbaImage], cycle_s: Real) -> Result<Vec<u8>, AnimateError> {
    let enc_err = |e: png::EncodingError| AnimateError::Encode(e.to_string());
    let first = frames.first().ok_or_else(|| AnimateError::Encode("no frames".into()))?;
    let (w, h) = first.dimensions();
    if frames.iter().any(|f| f.dimensions() != (w, h)) {
        return Err(AnimateError::Encode("frames of different sizes".into()));
    }
    let q = palette(frames);
    let mut pal = q.palette.concat();
    pal.resize(3 * (UNCHANGED as usize + 1), 255);
    let mut trns = vec![255u8; UNCHANGED as usize + 1];
    trns[UNCHANGED as usize] = 0;
    let n = (w * h) as usize;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_palette(pal);
        enc.set_trns(trns);
        // Level 7 (zlib-rs): 2 % more bytes than level 9 in 60 % of its time.
        enc.set_deflate_compression(png::DeflateCompression::Level(7));
        enc.set_filter(png::Filter::NoFilter);
        enc.set_animated(frames.len() as u32, 0).map_err(enc_err)?;
        let delay_ms = ((cycle_s * 1000.0 / frames.len() as Real).round() as u16).max(1);
        enc.set_frame_delay(delay_ms, 1000).map_err(enc_err)?;
        let mut writer = enc.write_header().map_err(enc_err)?;
        let mut prev: Option<&[u8]> = None;
        for index in q.index.chunks_exact(n) {
            // After the first, a frame is the rectangle that changed, drawn over the one before
            // (dispose none, blend over) with its unchanged pixels transparent; the camera is
            // fixed, so the legend, grid and chassis stay.
            let (x0, y0, x1, y1) = match prev {
                None => (0, 0, w, h),
                Some(p) => changed(p, index, w, h),
            };
            writer.reset_frame_position().map_err(enc_err)?;
            writer.set_frame_dimension(x1 - x0, y1 - y0).map_err(enc_err)?;
            writer.set_frame_position(x0, y0).map_err(enc_err)?;
            writer.set_blend_op(if prev.is_some() { png::BlendOp::Over } else { png::BlendOp::Source }).map_err(enc_err)?;
            let rect: Vec<u8> = (y0..y1)
                .flat_map(|y| {
                    ((y * w + x0) as usize..(y * w + x1) as usize).map(|i| match prev {
                        Some(p) if p[i] == index[i] => UNCHANGED,
                        _ => index[i],
                    })
                })
                .collect();
            writer.write_image_data(&rect).map_err(enc_err)?;
            prev = Some(index);
        }
        writer.finish().map_err(enc_err)?;
    }
    Ok(out)
}

/// The smallest rectangle (x0, y0, x1, y1), end exclusive, holding every pixel where `a` and `b`
/// differ (one pixel at the origin when none does).
fn changed(a: &[u8], b: &[u8], w: u32, h: u32) -> (u32, u32, u32, u32) {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            if a[i] != b[i] {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
            }
        }
    }
    if x1 == 0 {
        (0, 0, 1, 1)
    } else {
        (x0, y0, x1, y1)
    }
}

/// The animation of `req` as APNG bytes.
pub fn animate(renderer: &Renderer, design: &Design, corner: &Corner, req: &Request) -> Result<Vec<u8>, AnimateError> {
    // Checked before the first frame (issue 27: 240 frames of 1600 × 1200 aborted asking for
    // 1.4 GB at once, after drawing them all).
    crate::memory::check(estimated_bytes(req), || format!("an animation of {} frames of {}×{}", req.frames, req.size.0, req.size.1))?;
    encode(&frames(renderer, design, corner, req)?, req.cycle_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames of few colours come back exactly, composited as a player does (each frame's
    /// rectangle over the canvas, its transparent pixels leaving it as it was); after the first,
    /// a frame is only the rectangle that changed, with the unchanged pixels in it transparent.
    #[test]
    fn frames_come_back_exactly_and_only_changes_are_sent() {
        let frame = |k: u32| {
            RgbaImage::from_fn(40, 30, |x, y| {
                let moving = (5 + 3 * k..11 + 3 * k).contains(&x) && (10..16).contains(&y);
                let still = (30..36).contains(&x) && (2..8).contains(&y);
                image::Rgba(if moving {
                    [200, 30, 40, 255]
                } else if still || (x + y) % 7 == 0 {
                    [20, 60, 200, 255]
                } else {
                    [255, 255, 255, 255]
                })
            })
        };
        let frames: Vec<RgbaImage> = (0..4).map(frame).collect();
        let bytes = encode(&frames, 1.0).unwrap();
        let mut dec = png::Decoder::new(std::io::Cursor::new(&bytes));
        dec.set_transformations(png::Transformations::EXPAND);
        let mut r = dec.read_info().unwrap();
        let mut canvas = RgbaImage::new(40, 30);
        for (k, want) in frames.iter().enumerate() {
            let mut buf = vec![0; r.output_buffer_size().unwrap()];
            let out = r.next_frame(&mut buf).unwrap();
            let fc = r.info().frame_control.unwrap();
            let mut transparent = 0;
            for (i, px) in buf[..out.buffer_size()].chunks_exact(4).enumerate() {
                let (x, y) = (fc.x_offset + i as u32 % fc.width, fc.y_offset + i as u32 / fc.width);
                if px[3] == 0 {
                    transparent += 1;
                } else {
                    canvas.put_pixel(x, y, image::Rgba([px[0], px[1], px[2], 255]));
                }
            }
            assert_eq!(&canvas, want, "frame {k}");
            if k == 0 {
                assert_eq!((fc.width, fc.height, transparent), (40, 30, 0));
            } else {
                // The square moved 3 px: a 9 × 6 rectangle, of which the pixels the square
                // covers in both frames (and the background between) are sent transparent.
                assert_eq!((fc.x_offset, fc.y_offset, fc.width, fc.height), (5 + 3 * (k as u32 - 1), 10, 9, 6), "frame {k}");
                assert!(transparent > 0, "frame {k}");
            }
        }
    }
}
