//! The animated PNG of `wishbone animate` and the report: the frames share one palette of at most
//! [`COLOURS`] colours chosen from every frame's pixels ([`super::quantize`]; an indexed PNG is a
//! third of the size of an RGB one for these pictures) and a transparent index: each frame after
//! the first is the rectangle that changed, its unchanged pixels transparent over the frame before.
//! The same frames give the same bytes.

use super::EncodeError;
use crate::math::Real;
use image::RgbaImage;

/// One palette for every frame: [`super::quantize`] over all their pixels, in [`COLOURS`].
fn palette(frames: &[RgbaImage]) -> super::quantize::Quantized {
    let mut rgb = Vec::with_capacity(frames.iter().map(|f| f.as_raw().len() / 4 * 3).sum());
    for p in frames.iter().flat_map(|f| f.as_raw().chunks_exact(4)) {
        rgb.extend_from_slice(&p[..3]);
    }
    super::quantize::quantize(&rgb, COLOURS)
}

/// The colours of an animation: moving, 48 look as the views' 256 do (the tyre's shading a step
/// coarser). At the views' size and 24 frames (issue 25) the fsae-front bump takes 377 kB in 48
/// against 395 kB in 64 (and 359 kB with deflate level 9).
pub const COLOURS: usize = 48;

/// The transparent index (after the palette's [`COLOURS`]): after the first frame, a pixel the
/// same as in the frame before.
const UNCHANGED: u8 = COLOURS as u8;

/// The frames as one looping APNG, indexed colour; each frame shows for `cycle_s / frames`.
pub fn encode(frames: &[RgbaImage], cycle_s: Real) -> Result<Vec<u8>, EncodeError> {
    let enc_err = |e: png::EncodingError| EncodeError { what: "the animated PNG", message: e.to_string() };
    let first = frames.first().ok_or_else(|| EncodeError { what: "the animated PNG", message: "no frames".into() })?;
    let (w, h) = first.dimensions();
    if frames.iter().any(|f| f.dimensions() != (w, h)) {
        return Err(EncodeError { what: "the animated PNG", message: "frames of different sizes".into() });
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
        // Level 9 (zlib-rs): 5 % fewer bytes than level 7 for 24 frames of 520 × 416, which the
        // report's budget needs (issue 25).
        enc.set_deflate_compression(png::DeflateCompression::Level(9));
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
