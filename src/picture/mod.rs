//! Pictures as files, whatever drew them (the 3D views, the charts, the sheet, the animations):
//! one PNG encoder ([`encode_png`]), the palette PNGs and the colour quantizer behind the small
//! files ([`palette`], [`quantize`]), the animated PNG ([`apng`]), the image comparison of
//! `wishbone diff` and the golden tests ([`diff`]; its folder mode is the top-level `diff` module), and the embedded font every picture's text is
//! drawn in ([`font`]).

pub mod apng;
pub mod diff;
pub mod font;
pub mod palette;
pub mod quantize;

use image::{RgbImage, RgbaImage};

/// A picture that could not be encoded (the encoder's own message).
#[derive(Debug, thiserror::Error)]
#[error("encoding {what} failed: {message}")]
pub struct EncodeError {
    pub what: &'static str,
    pub message: String,
}

/// PNG bytes of an RGB image, no timestamp or other metadata: the same pixels give the same bytes.
/// A picture of at most 256 colours (most charts) is written as a palette PNG ([`palette::encode`]):
/// the same pixels in fewer bytes. Otherwise RGB, adaptive filtering at the default deflate level
/// (measured on fsae-front's report, the best level saved 2 % of the bytes and cost 0.75 s of its
/// 3 s budget).
pub fn encode_png(img: &RgbImage) -> Result<Vec<u8>, EncodeError> {
    if let Some(png) = palette::encode(img) {
        return Ok(png);
    }
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Default, FilterType::Adaptive)
        .write_image(img.as_raw(), img.width(), img.height(), image::ExtendedColorType::Rgb8)
        .map_err(|e| EncodeError { what: "a PNG", message: e.to_string() })?;
    Ok(out)
}

/// Drops the alpha channel of an opaque picture (the renders, charts and diff images are opaque),
/// in place: no second buffer, so a picture as large as memory allows is still written (issue 27:
/// converting a copy of an 8192² render aborted under a 2 GiB address space).
pub fn into_rgb(img: RgbaImage) -> RgbImage {
    let (w, h) = img.dimensions();
    let mut raw = img.into_raw();
    let n = raw.len() / 4;
    // Pixel i moves from 4i to 3i: never over a pixel not yet moved.
    for i in 0..n {
        raw.copy_within(4 * i..4 * i + 3, 3 * i);
    }
    raw.truncate(3 * n);
    raw.shrink_to_fit();
    RgbImage::from_raw(w, h, raw).expect("3 bytes a pixel")
}

/// [`into_rgb`] of a copy, for a picture still needed as it is.
pub fn to_rgb(img: &RgbaImage) -> RgbImage {
    into_rgb(img.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_few_colours_make_a_palette_png_and_many_an_rgb_one_and_both_decode_to_the_same_pixels() {
        let few = RgbImage::from_fn(40, 30, |x, y| image::Rgb([(x % 4) as u8 * 60, (y % 3) as u8 * 90, 7]));
        let many = RgbImage::from_fn(40, 30, |x, y| image::Rgb([(x * 6) as u8, (y * 8) as u8, ((x + y) * 3) as u8]));
        for (img, indexed) in [(&few, true), (&many, false)] {
            let png = encode_png(img).unwrap();
            let decoder = png::Decoder::new(std::io::Cursor::new(&png));
            let reader = decoder.read_info().unwrap();
            assert_eq!(reader.info().color_type == png::ColorType::Indexed, indexed);
            let back = image::load_from_memory(&png).unwrap().to_rgb8();
            assert_eq!(back.as_raw(), img.as_raw());
            assert_eq!(encode_png(img).unwrap(), png, "the same pixels give the same bytes");
        }
    }

    #[test]
    fn dropping_alpha_in_place_keeps_every_colour() {
        let rgba = RgbaImage::from_fn(13, 7, |x, y| image::Rgba([x as u8 * 19, y as u8 * 31, (x * y) as u8, 255]));
        let want = image::DynamicImage::ImageRgba8(rgba.clone()).to_rgb8();
        assert_eq!(into_rgb(rgba), want);
    }
}
