//! Indexed-colour PNGs: a picture with at most 256 distinct colours written as a palette and one
//! byte a pixel, the same pixels (lossless) in a fraction of the RGB encoding's bytes.
//!
//! The palette is in order of first appearance (row by row), so the same picture gives the same
//! bytes. A picture with more colours gets `None` from [`encode`]; [`encode_reduced`] draws it in
//! the colours [`crate::picture::quantize`] chooses (the 3D pictures, line charts), and [`encode_quantized`]
//! (heat maps) keeps the 256 commonest colours, greys first, and draws the rest as their nearest.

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

/// How many palette entries [`encode_quantized`] keeps for greys (r = g = b) before any other
/// colour: the text and its antialiasing on white are greys, and on a heat map at the size the
/// page shows it they are rarer than the colour ramp's shades, which took every entry and drew
/// the tick labels green.
pub const GREYS: usize = 64;

/// A palette PNG of a picture with at most 256 colours: the [`GREYS`] most frequent greys and then
/// the most frequent other colours kept (the inks, the paper and the commonest antialiasing
/// blends), every other colour — a rare edge blend, a fine step of a shade — drawn as its nearest
/// kept colour (squared RGB distance; ties to the more frequent). Deterministic: the palette is
/// ordered by count, then by colour.
pub fn encode_quantized(img: &RgbImage) -> Option<Vec<u8>> {
    if let Some(png) = encode(img) {
        return Some(png);
    }
    let counts = crate::picture::quantize::colour_counts(img.as_raw());
    let mut out = img.clone();
    let mut last: Option<([u8; 3], [u8; 3])> = None;
    let mut by_count = counts;
    by_count.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let grey = |c: &[u8; 3]| c[0] == c[1] && c[1] == c[2];
    let greys: Vec<[u8; 3]> = by_count.iter().map(|c| c.0).filter(grey).take(GREYS).collect();
    let others = by_count.iter().map(|c| c.0).filter(|c| !greys.contains(c)).take(256 - greys.len());
    let kept_set: rustc_hash::FxHashSet<[u8; 3]> = greys.iter().copied().chain(others).collect();
    // In count order, so `min_by_key` below breaks ties to the more frequent.
    let kept: Vec<[u8; 3]> = by_count.iter().map(|c| c.0).filter(|c| kept_set.contains(c)).collect();
    let nearest = |c: [u8; 3]| -> [u8; 3] {
        let d = |k: &[u8; 3]| (0..3).map(|i| (c[i] as i32 - k[i] as i32).pow(2)).sum::<i32>();
        // `min_by_key` keeps the first of equals: the more frequent colour.
        *kept.iter().min_by_key(|k| d(k)).expect("a colour")
    };
    let map: FxHashMap<[u8; 3], [u8; 3]> = by_count.iter().filter(|(c, _)| !kept_set.contains(c)).map(|&(c, _)| (c, nearest(c))).collect();
    for px in out.chunks_exact_mut(3) {
        let rgb = [px[0], px[1], px[2]];
        let k = match last {
            Some((c, k)) if c == rgb => k,
            _ => {
                let k = map.get(&rgb).copied().unwrap_or(rgb);
                last = Some((rgb, k));
                k
            }
        };
        px.copy_from_slice(&k);
    }
    encode(&out)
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
        // Quantized: at most 256 colours, each pixel drawn in the nearest of them.
        let q = image::load_from_memory(&encode_quantized(&many).unwrap()).unwrap().to_rgb8();
        let kept: std::collections::HashSet<[u8; 3]> = q.pixels().map(|p| p.0).collect();
        assert!(kept.len() <= 256 && kept.len() > 200, "{} colours", kept.len());
        let d = |a: [u8; 3], b: [u8; 3]| (0..3).map(|i| (a[i] as i32 - b[i] as i32).pow(2)).sum::<i32>();
        for (a, b) in q.pixels().zip(many.pixels()) {
            assert!(kept.iter().all(|&k| d(a.0, b.0) <= d(k, b.0)), "{a:?} for {b:?}");
            if kept.contains(&b.0) {
                assert_eq!(a, b, "a kept colour stays");
            }
        }
    }

    /// Rare greys (text on a colour ramp) keep their shade rather than turning into the ramp's.
    #[test]
    fn greys_are_kept_before_commoner_colours() {
        // 4096 shades of green, 4 pixels each, and 32 greys of 1 pixel each.
        let img = RgbImage::from_fn(128, 129, |x, y| match (x, y) {
            (x, 128) if x < 32 => image::Rgb([(x * 8) as u8; 3]),
            (_, 128) => image::Rgb([0, 100, 30]),
            _ => image::Rgb([(x / 2 * 4) as u8, 100 + (y / 2) as u8, 30]),
        });
        let q = image::load_from_memory(&encode_quantized(&img).unwrap()).unwrap().to_rgb8();
        for x in 0..32 {
            assert_eq!(q.get_pixel(x, 128), img.get_pixel(x, 128), "grey {x}");
        }
    }
}
