//! Indexed-colour PNGs: a picture with at most 256 distinct colours written as a palette and one
//! byte a pixel, the same pixels (lossless) in a fraction of the RGB encoding's bytes.
//!
//! The palette is in order of first appearance (row by row), so the same picture gives the same
//! bytes. A picture with more colours gets `None` from [`encode`]; [`encode_reduced`] draws it in
//! the colours [`crate::picture::quantize`] chooses (the 3D pictures, line charts), and
//! [`encode_keeping`] (heat maps) keeps their colour map's [`Ramp`] and chooses the rest.

use image::RgbImage;
use rustc_hash::FxHashMap;

/// The palette PNG of `img`, or `None` when it has more than 256 colours.
pub fn encode(img: &RgbImage) -> Option<Vec<u8>> {
    let mut index: FxHashMap<[u8; 3], u8> = FxHashMap::default();
    let mut palette: Vec<u8> = Vec::with_capacity(768);
    // One byte a pixel; where memory cannot spare it, the RGB encoding (which needs none) is used.
    let mut indices: Vec<u8> = Vec::new();
    indices.try_reserve_exact(img.as_raw().len() / 3).ok()?;
    let mut last: Option<([u8; 3], u8)> = None;
    for px in img.as_raw().chunks_exact(3) {
        let rgb = [px[0], px[1], px[2]];
        // Runs of one colour are the rule in a chart: skip the hash for them.
        let i = match last {
            Some((c, i)) if c == rgb => i,
            _ => {
                let i = match index.get(&rgb) {
                    Some(&i) => i,
                    None => {
                        let n = index.len();
                        if n == 256 {
                            return None;
                        }
                        index.insert(rgb, n as u8);
                        palette.extend_from_slice(&rgb);
                        n as u8
                    }
                };
                last = Some((rgb, i));
                i
            }
        };
        indices.push(i);
    }
    write_indexed(img.width(), img.height(), &palette, &indices)
}

/// A palette PNG of `w × h` pixels: `palette` as packed RGB, one index a pixel.
fn write_indexed(w: u32, h: u32, palette: &[u8], indices: &[u8]) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Indexed);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_palette(palette.to_vec());
    enc.set_compression(png::Compression::Balanced);
    // No filter: on palette pictures the byte-difference filters only scramble the runs (measured
    // on fsae-front: 11 % fewer bytes than adaptive filtering for the charts, 17 % for the views).
    enc.set_filter(png::Filter::NoFilter);
    let mut w = enc.write_header().ok()?;
    w.write_image_data(indices).ok()?;
    w.finish().ok()?;
    Some(out)
}

/// A palette PNG of `img` in at most `colours` colours (1 ..= 256) that [`crate::picture::quantize`]
/// chooses for it: lossless when it has no more; else its shading within a few levels, its rare
/// far colours (legend swatches, inks) kept as entries of their own. The 3D views and the sheet
/// take 256 (about 40 % of the RGB encoding's bytes), line charts [`LINE_CHART_COLOURS`].
pub fn encode_reduced(img: &RgbImage, colours: usize) -> Option<Vec<u8>> {
    if colours == 256 {
        if let Some(png) = encode(img) {
            return Some(png);
        }
    }
    let q = crate::picture::quantize::quantize(img.as_raw(), colours);
    write_indexed(img.width(), img.height(), &q.palette.concat(), &q.index)
}

/// The colours of a line chart's PNG: its inks, its paper and their antialiasing blends. At the
/// size the page shows the charts, 64 look the same as the 256 of the supersampled drawing, and
/// the fsae-front charts take 349 kB instead of 400 kB (the heat maps keep their 256).
pub const LINE_CHART_COLOURS: usize = 64;

/// How many entries of a heat map's palette its colour map takes ([`Ramp::sample`]): evenly along
/// it, a step of under 1 % of the colour scale, the other 128 for the text, lines and their blends.
pub const RAMP_ENTRIES: usize = 128;

/// A colour map as a palette keeps it: entries evenly along the map, and how far (squared RGB
/// distance) any colour of the map is from its nearest entry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ramp {
    pub entries: Vec<[u8; 3]>,
    pub reach2: u32,
}

impl Ramp {
    /// `map` (t in 0 ..= 1 to a colour) in `n` entries (2 ..= 256) at t = 0, 1/(n − 1), …, 1; the
    /// reach measured at 4096 steps of t.
    pub fn sample(map: impl Fn(f64) -> [u8; 3], n: usize) -> Ramp {
        let n = n.clamp(2, 256);
        let entries: Vec<[u8; 3]> = (0..n).map(|i| map(i as f64 / (n - 1) as f64)).collect();
        let d2 = |a: [u8; 3], b: [u8; 3]| (0..3).map(|k| (a[k] as i32 - b[k] as i32).pow(2) as u32).sum::<u32>();
        let reach2 = (0..=4096)
            .map(|i| map(i as f64 / 4096.0))
            .map(|c| entries.iter().map(|&e| d2(e, c)).min().expect("entries"))
            .max()
            .unwrap_or(0);
        Ramp { entries, reach2 }
    }
}

/// A palette PNG of a heat map: lossless with at most 256 colours; else its colour map's
/// [`Ramp`] as entries of their own, whatever their pixel counts, and the rest of the 256 chosen
/// for the other colours (the text, the lines, their antialiasing) by
/// [`crate::picture::quantize::quantize_keeping`]; every pixel in its nearest entry. So every
/// value keeps its colour, the rare ends of the map too (issue 25: a keep-the-commonest palette
/// drew the top of viridis grey).
pub fn encode_keeping(img: &RgbImage, ramp: &Ramp) -> Option<Vec<u8>> {
    if let Some(png) = encode(img) {
        return Some(png);
    }
    let q = crate::picture::quantize::quantize_keeping(img.as_raw(), 256, &ramp.entries, ramp.reach2);
    write_indexed(img.width(), img.height(), &q.palette.concat(), &q.index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_colours_round_trip_exactly_and_many_do_not_qualify() {
        let img = RgbImage::from_fn(64, 40, |x, y| image::Rgb([(x % 4 * 60) as u8, (y % 3 * 80) as u8, 200]));
        let png = encode(&img).expect("12 colours");
        let back = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!(back.as_raw(), img.as_raw());
        assert_eq!(encode(&img), Some(png), "the same bytes again");
        let many = RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8 * 4, y as u8 * 4, 0]));
        assert_eq!(encode(&many), None, "4096 colours");
    }

    /// A ramp's rare end keeps its colours: a picture mostly of a ramp's low quarter, one pixel
    /// each of 400 steps of its top tenth, and 600 colours of text blends (greys in three tints).
    /// Every pixel of the ramp is drawn within the ramp's reach of its colour, the text within 5
    /// levels a channel. The commonest colours (the old heat-map palette) drew the rare top as
    /// the nearest common colour; the median cut over all pixels (`quantize`) draws it as the
    /// means of wide boxes: the test checks that it fails there.
    #[test]
    fn a_ramp_keeps_its_rare_end_and_the_text_its_shades() {
        let map = |t: f64| [(40.0 + 200.0 * t) as u8, (200.0 - 150.0 * t) as u8, (60.0 + 180.0 * t * t) as u8];
        let ramp = Ramp::sample(map, RAMP_ENTRIES);
        let (w, h) = (400u32, 300u32);
        let text = |i: u32| [(i % 200 + 10 * (i / 200)) as u8, (i % 200) as u8, (i % 200) as u8];
        let img = RgbImage::from_fn(w, h, |x, y| {
            // t on the 4096 steps the reach is measured at.
            let at = |k: u32| image::Rgb(map(k as f64 / 4096.0));
            if y == 299 {
                // The ramp's top tenth, one pixel a step.
                at(3687 + x)
            } else if y >= 200 {
                image::Rgb(text((x * 7 + y * 13) % 600))
            } else {
                // The low quarter, smooth: 80 pixels a step.
                at((x + w * y) / 80)
            }
        });
        let q = image::load_from_memory(&encode_keeping(&img, &ramp).unwrap()).unwrap().to_rgb8();
        let d2 = |a: [u8; 3], b: [u8; 3]| (0..3).map(|k| (a[k] as i32 - b[k] as i32).pow(2) as u32).sum::<u32>();
        for (x, y, p) in img.enumerate_pixels() {
            let got = q.get_pixel(x, y).0;
            let bound = if (200..299).contains(&y) { 75 } else { ramp.reach2 };
            assert!(d2(got, p.0) <= bound, "({x}, {y}): {:?} drawn as {got:?} (reach² {})", p.0, ramp.reach2);
        }
        let all = crate::picture::quantize::quantize(img.as_raw(), 256);
        let off =
            (0..w).filter(|&x| d2(all.palette[all.index[(299 * w + x) as usize] as usize], img.get_pixel(x, 299).0) > ramp.reach2).count();
        assert!(off > 40, "the median cut over all pixels drew only {off} of the ramp's top 400 off its colour");
        assert_eq!(encode_keeping(&img, &ramp), encode_keeping(&img, &ramp), "the same bytes");
    }
}
