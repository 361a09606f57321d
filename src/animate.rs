//! `wishbone animate`: the linkage moving through its travel (bump), its rack (steer) or the axle's
//! roll, there and back, as a looping animated PNG (APNG, the `png` crate's animation support).
//!
//! Every frame is drawn by one [`Renderer`] (one device) with one camera, framed on the motion's
//! extremes so nothing moves out of the picture; the design pose is ghosted (translucent) under the
//! moving one, and a caption gives the frame's travel, rack or roll angle. The frames are one
//! indexed APNG ([`crate::picture::apng`]). The same inputs give the same bytes.

use crate::design::{Axle, Design};
use crate::kinematics::{Corner, PoseError, RollError};
use crate::math::there_and_back;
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
    /// The axle (docs/roll.md) at roll 0 → +3° → −3° → 0, rack 0, both corners from ahead.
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
    #[error("{file}: {error}")]
    Pose { file: String, error: PoseError },
    #[error("{file}: {error}")]
    Roll { file: String, error: RollError },
    #[error("{file}: --motion steer needs a front corner with a `rack` range")]
    NoSteer { file: String },
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Encode(#[from] crate::picture::EncodeError),
    #[error(transparent)]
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
    let pose_err = |source| AnimateError::Pose { file: design.file.clone(), error: source };
    Ok(match motion {
        Motion::Bump | Motion::Steer => {
            let (t, r) = if motion == Motion::Bump { (v, 0.0) } else { (0.0, v) };
            let pose = corner.pose_at_travel(t, r).map_err(pose_err)?;
            Scene::from_pose(design, corner, &pose, SceneOptions::default())
        }
        Motion::Roll => {
            let p = corner.roll_point(v, 0.0).map_err(|source| AnimateError::Roll { file: design.file.clone(), error: source })?;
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
        let extreme = scene_at(design, corner, req.motion, v)?;
        framing.parts.extend(extreme.parts);
        framing.dimensions.extend(extreme.dimensions);
    }
    let camera = Camera::for_scene(req.view, &framing, w, h);
    // One place for the key, clear of every pose the frames draw, so it does not jump.
    let key_at = crate::render::key_box(&framing, &camera, w, h).map(|r| (r.0, r.1));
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
        scene.key_at = key_at;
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
    crate::picture::font::draw_text(img, s, scale, (size * 0.5, baseline), [30, 30, 30]);
}

/// The animation of `req` as APNG bytes.
pub fn animate(renderer: &Renderer, design: &Design, corner: &Corner, req: &Request) -> Result<Vec<u8>, AnimateError> {
    // Checked before the first frame (issue 27: 240 frames of 1600 × 1200 aborted asking for
    // 1.4 GB at once, after drawing them all).
    crate::memory::check(estimated_bytes(req), || format!("an animation of {} frames of {}×{}", req.frames, req.size.0, req.size.1))?;
    Ok(crate::picture::apng::encode(&frames(renderer, design, corner, req)?, req.cycle_s)?)
}
