//! Image comparison for regression tests: the golden tests and `wishbone diff` share it.
//!
//! Two metrics:
//! - **FLIP** ([`compare`], the default): NVIDIA's perceptual difference (ꟻLIP, through the
//!   `nv-flip` crate, as wgpu's own image tests use it) gives every pixel an error in 0–1, from
//!   how visible the change is to a viewer at 67 pixels per degree. Two images match when the
//!   mean error and the error at a high percentile stay under a [`Tolerance`]. The mean catches
//!   changes spread over the picture (a background shifted by a few levels, dimmer lighting, a
//!   camera turned by a degree); the percentile catches small, strong ones (a missing ball joint
//!   of a hundred pixels), which barely move the mean.
//! - **pixel** ([`compare_pixels`]): a pixel differs when any RGBA channel differs by more than a
//!   threshold; at most a fraction of the pixels may differ ([`PixelTolerance`]).
//!
//! FLIP compares colour, not coverage: both images are composited over white (the renders' and
//! the charts' page) before the comparison, so a change in alpha shows as the change in colour
//! it makes on the page.

use image::{Rgba, RgbaImage};

/// Images of different sizes cannot be compared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the images differ in size: expected {expected:?}, actual {actual:?}")]
pub struct SizeMismatch {
    pub expected: (u32, u32),
    pub actual: (u32, u32),
}

fn same_size(expected: &RgbaImage, actual: &RgbaImage) -> Result<(), SizeMismatch> {
    if expected.dimensions() != actual.dimensions() {
        return Err(SizeMismatch { expected: expected.dimensions(), actual: actual.dimensions() });
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// FLIP
// ---------------------------------------------------------------------------------------------

/// How different two images may be under FLIP and still match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest mean FLIP error over all pixels (0–1).
    pub mean: f32,
    /// The percentile checked, as a fraction (0.9999: the error that all but the worst 0.01 % of
    /// the pixels stay under).
    pub percentile: f32,
    /// Largest FLIP error at `percentile` (0–1).
    pub at_percentile: f32,
}

impl Tolerance {
    /// Identical pictures only (every FLIP error 0).
    pub const EXACT: Tolerance = Tolerance { mean: 0.0, percentile: 1.0, at_percentile: 0.0 };

    /// Parses `mean=M,pQ=E`, e.g. `mean=0.0005,p99.99=0.2`: a mean error of at most M and an
    /// error of at most E at the Q-th percentile (Q in percent). Either part may come alone
    /// (the other is then unbounded).
    pub fn parse(s: &str) -> Result<Tolerance, String> {
        let mut tol = Tolerance { mean: 1.0, percentile: 1.0, at_percentile: 1.0 };
        let mut seen = (false, false);
        for part in s.split(',').map(str::trim) {
            let (key, value) = part
                .split_once('=')
                .ok_or_else(|| format!("`{part}`: expected mean=ERROR or pPERCENTILE=ERROR (e.g. mean=0.0005,p99.99=0.2)"))?;
            let value: f32 = value.trim().parse().map_err(|_| format!("`{value}`: a FLIP error is a number 0–1"))?;
            if !(0.0..=1.0).contains(&value) {
                return Err(format!("`{part}`: a FLIP error lies between 0 and 1"));
            }
            let key = key.trim();
            if key == "mean" {
                if seen.0 {
                    return Err("`mean` is given twice".into());
                }
                seen.0 = true;
                tol.mean = value;
            } else if let Some(q) = key.strip_prefix('p') {
                if seen.1 {
                    return Err("only one percentile may be given".into());
                }
                seen.1 = true;
                let q: f32 = q.parse().map_err(|_| format!("`{key}`: expected pPERCENTILE, e.g. p99.99"))?;
                if !(0.0..=100.0).contains(&q) {
                    return Err(format!("`{key}`: the percentile lies between 0 and 100"));
                }
                tol.percentile = q / 100.0;
                tol.at_percentile = value;
            } else {
                return Err(format!("`{key}`: expected mean or pPERCENTILE (e.g. p99.99)"));
            }
        }
        Ok(tol)
    }
}

/// `wishbone diff`'s FLIP tolerance when none is given: the renders' golden tolerance (see
/// `tests/it/render.rs` for what it was measured on).
pub const DEFAULT_FLIP: Tolerance = Tolerance { mean: 0.002, percentile: 0.9999, at_percentile: 0.1 };

impl std::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "mean={},p{}={}", self.mean, self.percentile * 100.0, self.at_percentile)
    }
}

/// The FLIP error of every pixel, row by row from the top left, each 0–1.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipMap {
    pub width: u32,
    pub height: u32,
    pub errors: Vec<f32>,
}

impl FlipMap {
    /// The mean error over all pixels.
    pub fn mean(&self) -> f64 {
        self.errors.iter().map(|&e| e as f64).sum::<f64>() / self.errors.len().max(1) as f64
    }

    /// The error at fraction `q` (0–1) of the sorted errors, by nearest rank: the smallest error
    /// that at least `q` of the pixels do not exceed. (Unweighted, unlike FLIP's own pool.)
    pub fn percentile(&self, q: f32) -> f32 {
        if self.errors.is_empty() {
            return 0.0;
        }
        let n = self.errors.len();
        let rank = ((q.clamp(0.0, 1.0) as f64 * n as f64).ceil() as usize).clamp(1, n);
        // Most errors are 0 (where the pictures agree): only the others are ordered, and only as
        // far as the rank (a selection, not a sort).
        let mut rest: Vec<f32> = self.errors.iter().copied().filter(|&e| e != 0.0).collect();
        let zeros = n - rest.len();
        if rank <= zeros {
            return 0.0;
        }
        *rest.select_nth_unstable_by(rank - zeros - 1, f32::total_cmp).1
    }

    /// The largest error.
    pub fn max(&self) -> f32 {
        self.errors.iter().copied().fold(0.0, f32::max)
    }

    /// The map as a picture, FLIP's magma colours (black: no visible difference; yellow: the
    /// largest).
    pub fn to_image(&self) -> RgbaImage {
        let map = nv_flip::FlipImageFloat::with_data(self.width, self.height, &self.errors);
        let rgb = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
        RgbaImage::from_fn(self.width, self.height, |x, y| {
            let i = 3 * (y as usize * self.width as usize + x as usize);
            Rgba([rgb[i], rgb[i + 1], rgb[i + 2], 255])
        })
    }
}

/// RGB of `img` over a white page.
fn over_white(img: &RgbaImage) -> Vec<u8> {
    let mut out = vec![0u8; img.width() as usize * img.height() as usize * 3];
    for (o, p) in out.chunks_exact_mut(3).zip(img.as_raw().chunks_exact(4)) {
        // An opaque pixel (most of a render) is its own colour: the formula gives the same bytes.
        if p[3] == 255 {
            o.copy_from_slice(&p[..3]);
        } else {
            let a = p[3] as u32;
            for c in 0..3 {
                o[c] = ((p[c] as u32 * a + 255 * (255 - a) + 127) / 255) as u8;
            }
        }
    }
    out
}

/// The FLIP error map of `actual` against `expected` (both composited over white).
pub fn flip(expected: &RgbaImage, actual: &RgbaImage) -> Result<FlipMap, SizeMismatch> {
    same_size(expected, actual)?;
    let (w, h) = expected.dimensions();
    if w == 0 || h == 0 {
        return Ok(FlipMap { width: w, height: h, errors: Vec::new() });
    }
    let e = nv_flip::FlipImageRgb8::with_data(w, h, &over_white(expected));
    let a = nv_flip::FlipImageRgb8::with_data(w, h, &over_white(actual));
    let map = nv_flip::flip(e, a, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    Ok(FlipMap { width: w, height: h, errors: map.to_vec() })
}

/// How far FLIP looks around a pixel at `ppd` pixels per degree, in pixels: the larger of the
/// radii of its two filters, as FLIP computes them (`sharedflip.h`, `image.h`): the colour
/// filter's `ceil(3 √(b_max / 2π²) · ppd)`, b_max the largest Gaussian scale parameter (0.04, the
/// blue–yellow channel's), and the edge and point filter's `ceil(3 · ½ w · ppd)`, w = 0.082°. At
/// the default 67 pixels per degree: 10 and 9 pixels. A pixel's error depends on the two pictures
/// only within this distance of it (each filter is separable: a square of this radius).
pub fn filter_radius(ppd: f32) -> u32 {
    let pi_sq = (std::f64::consts::PI * std::f64::consts::PI) as f32;
    let b_max = [0.0047f32, 0.0053, 0.04, 1.0e-5, 1.0e-5, 0.025].into_iter().fold(0.0, f32::max);
    let colour = (3.0 * (b_max / (2.0 * pi_sq)).sqrt() * ppd).ceil();
    let feature = (3.0 * (0.5 * 0.082 * ppd)).ceil();
    colour.max(feature) as u32
}

/// The side of the tiles [`flip_tiled`] compares, pixels.
pub const FLIP_TILE: u32 = 64;

/// [`flip`], computed only where the pictures differ: the same map, value for value.
///
/// The picture is cut into [`FLIP_TILE`]-pixel tiles; a tile whose pixels (over white) are all
/// equal in both pictures is skipped. A pixel farther than [`filter_radius`] from every differing
/// pixel sees the same pixels in both pictures, so its colour and feature differences are 0 and
/// its error is 0. The others lie within the differing tiles grown by the radius; each run of
/// differing tiles along a row of tiles, grown by the radius, is computed by FLIP on a crop grown
/// by the radius once more, which holds every pixel those errors depend on (where the crop meets
/// the picture's edge, FLIP clamps at the same edge as it does on the whole picture). The runs are
/// computed in parallel.
pub fn flip_tiled(expected: &RgbaImage, actual: &RgbaImage) -> Result<FlipMap, SizeMismatch> {
    let ppd = nv_flip::DEFAULT_PIXELS_PER_DEGREE;
    flip_tiled_with(expected, actual, FLIP_TILE, filter_radius(ppd), ppd)
}

/// A rectangle of pixels: columns `x0..x1`, rows `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Rect {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Rect {
    /// Grown by `m` each way, within a `w` × `h` picture.
    fn grown(self, m: u32, w: u32, h: u32) -> Rect {
        Rect { x0: self.x0.saturating_sub(m), y0: self.y0.saturating_sub(m), x1: (self.x1 + m).min(w), y1: (self.y1 + m).min(h) }
    }
}

/// [`flip_tiled`] with its tile side and margin given (the test shows a margin under
/// [`filter_radius`] gives another map).
pub fn flip_tiled_with(expected: &RgbaImage, actual: &RgbaImage, tile: u32, margin: u32, ppd: f32) -> Result<FlipMap, SizeMismatch> {
    use rayon::prelude::*;
    same_size(expected, actual)?;
    let (w, h) = expected.dimensions();
    if w == 0 || h == 0 {
        return Ok(FlipMap { width: w, height: h, errors: Vec::new() });
    }
    let tile = tile.max(1);
    let (e, a) = rayon::join(|| over_white(expected), || over_white(actual));
    let (cols, rows) = (w.div_ceil(tile), h.div_ceil(tile));
    let row_bytes = 3 * w as usize;
    // Which tiles differ, a row of tiles at a time.
    let differs: Vec<Vec<bool>> = (0..rows)
        .into_par_iter()
        .map(|j| {
            let mut d = vec![false; cols as usize];
            for y in j * tile..((j + 1) * tile).min(h) {
                let (er, ar) = (&e[y as usize * row_bytes..][..row_bytes], &a[y as usize * row_bytes..][..row_bytes]);
                for (i, di) in d.iter_mut().enumerate() {
                    if !*di {
                        let x0 = 3 * i * tile as usize;
                        let x1 = (3 * (i + 1) * tile as usize).min(row_bytes);
                        *di = er[x0..x1] != ar[x0..x1];
                    }
                }
            }
            d
        })
        .collect();
    // Runs of differing tiles along each row of tiles.
    let mut runs = Vec::new();
    for (j, d) in differs.iter().enumerate() {
        let mut i = 0;
        while i < d.len() {
            if !d[i] {
                i += 1;
                continue;
            }
            let start = i;
            while i < d.len() && d[i] {
                i += 1;
            }
            let (j, start, end) = (j as u32, start as u32, i as u32);
            runs.push(Rect { x0: start * tile, y0: j * tile, x1: (end * tile).min(w), y1: ((j + 1) * tile).min(h) });
        }
    }
    let crop = |img: &[u8], r: Rect| -> Vec<u8> {
        let mut out = Vec::with_capacity(3 * ((r.x1 - r.x0) * (r.y1 - r.y0)) as usize);
        for y in r.y0..r.y1 {
            out.extend_from_slice(&img[y as usize * row_bytes + 3 * r.x0 as usize..y as usize * row_bytes + 3 * r.x1 as usize]);
        }
        out
    };
    // Each run's errors over the run grown by the margin, from a crop grown by it twice.
    let parts: Vec<(Rect, Rect, Vec<f32>)> = runs
        .par_iter()
        .map(|&run| {
            let out = run.grown(margin, w, h);
            let input = out.grown(margin, w, h);
            let (cw, ch) = (input.x1 - input.x0, input.y1 - input.y0);
            let ce = nv_flip::FlipImageRgb8::with_data(cw, ch, &crop(&e, input));
            let ca = nv_flip::FlipImageRgb8::with_data(cw, ch, &crop(&a, input));
            (out, input, nv_flip::flip(ce, ca, ppd).to_vec())
        })
        .collect();
    let mut errors = vec![0.0f32; w as usize * h as usize];
    for (out, input, map) in parts {
        let cw = (input.x1 - input.x0) as usize;
        for y in out.y0..out.y1 {
            let from = (y - input.y0) as usize * cw + (out.x0 - input.x0) as usize;
            let to = y as usize * w as usize + out.x0 as usize;
            let n = (out.x1 - out.x0) as usize;
            errors[to..to + n].copy_from_slice(&map[from..from + n]);
        }
    }
    Ok(FlipMap { width: w, height: h, errors })
}

/// What a FLIP comparison found.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub width: u32,
    pub height: u32,
    /// Mean FLIP error.
    pub mean: f64,
    /// The error at the tolerance's percentile.
    pub at_percentile: f32,
    /// The largest error.
    pub max: f32,
    /// Whether it is within the tolerance it was compared with.
    pub within: bool,
}

impl Comparison {
    /// One line for logs and the `diff` command.
    pub fn summary(&self, tol: &Tolerance) -> String {
        format!(
            "FLIP mean {:.6} (allowed {}), p{} {:.4} (allowed {}), max {:.4}, over {}×{} pixels",
            self.mean,
            tol.mean,
            tol.percentile * 100.0,
            self.at_percentile,
            tol.at_percentile,
            self.max,
            self.width,
            self.height
        )
    }
}

/// Bytes a FLIP comparison holds a pixel, about: both pictures decoded and their RGB copies, and
/// FLIP's own float images of each (colour, filtered colour, features) and its error maps.
/// Measured: 1.3 GB for two 4000 × 4000 pictures, 5.3 GB for 8000 × 8000 (81–83 bytes a pixel).
pub const FLIP_BYTES_PER_PIXEL: u64 = 90;

/// Bytes the pixel metric holds a pixel: both pictures decoded (4 bytes each), the difference
/// image and its encoding.
pub const PIXEL_BYTES_PER_PIXEL: u64 = 24;

/// Compares `actual` with `expected` under `tol`; also returns the error map.
/// The map is [`flip_tiled`]'s: FLIP's, computed only where the pictures differ.
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tol: &Tolerance) -> Result<(Comparison, FlipMap), SizeMismatch> {
    let map = flip_tiled(expected, actual)?;
    let (mean, at_percentile, max) = (map.mean(), map.percentile(tol.percentile), map.max());
    let within = mean <= tol.mean as f64 && at_percentile <= tol.at_percentile;
    Ok((Comparison { width: map.width, height: map.height, mean, at_percentile, max, within }, map))
}

// ---------------------------------------------------------------------------------------------
// Pixel counts
// ---------------------------------------------------------------------------------------------

/// How different two images may be, pixel by pixel, and still match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelTolerance {
    /// A channel difference above this makes the pixel count as differing (0–255).
    pub pixel_threshold: u8,
    /// Largest fraction of differing pixels that still matches (0–1).
    pub max_differing: f64,
}

impl PixelTolerance {
    /// Byte-exact.
    pub const EXACT: PixelTolerance = PixelTolerance { pixel_threshold: 0, max_differing: 0.0 };

    /// Parses `THRESHOLD` or `THRESHOLD/FRACTION`, e.g. `8/0.001` (fraction of pixels, or a
    /// percentage with `%`: `8/0.1%`).
    pub fn parse(s: &str) -> Result<PixelTolerance, String> {
        let (t, f) = s.split_once('/').unwrap_or((s, "0"));
        let pixel_threshold: u8 = t.trim().parse().map_err(|_| format!("`{t}`: the per-pixel threshold is a whole number 0–255"))?;
        let f = f.trim();
        let max_differing = match f.strip_suffix('%') {
            Some(p) => p.trim().parse::<f64>().map(|v| v / 100.0),
            None => f.parse::<f64>(),
        }
        .map_err(|_| format!("`{f}`: the differing-pixel bound is a fraction (0.001) or a percentage (0.1%)"))?;
        if !(0.0..=1.0).contains(&max_differing) {
            return Err(format!("`{f}`: the differing-pixel bound must lie between 0 and 1 (0% and 100%)"));
        }
        Ok(PixelTolerance { pixel_threshold, max_differing })
    }
}

/// What a pixel comparison found.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelComparison {
    pub width: u32,
    pub height: u32,
    /// Pixels over the threshold.
    pub differing: u64,
    /// The largest channel difference anywhere.
    pub max_channel_diff: u8,
    /// Mean absolute channel difference over all pixels and channels.
    pub mean_abs_diff: f64,
    /// Whether it is within the tolerance it was compared with.
    pub within: bool,
}

impl PixelComparison {
    /// Differing pixels as a fraction of all.
    pub fn differing_fraction(&self) -> f64 {
        self.differing as f64 / (self.width as f64 * self.height as f64).max(1.0)
    }

    /// One line for logs and the `diff` command.
    pub fn summary(&self, tol: &PixelTolerance) -> String {
        format!(
            "{} of {} pixels differ ({:.4}%; allowed {:.4}% over a channel threshold of {}); max channel difference {}, mean {:.4}",
            self.differing,
            self.width as u64 * self.height as u64,
            100.0 * self.differing_fraction(),
            100.0 * tol.max_differing,
            tol.pixel_threshold,
            self.max_channel_diff,
            self.mean_abs_diff
        )
    }
}

/// Compares `actual` with `expected` pixel by pixel under `tol`.
pub fn compare_pixels(expected: &RgbaImage, actual: &RgbaImage, tol: &PixelTolerance) -> Result<PixelComparison, SizeMismatch> {
    same_size(expected, actual)?;
    let (mut differing, mut max, mut sum) = (0u64, 0u8, 0u64);
    for (e, a) in expected.pixels().zip(actual.pixels()) {
        let mut worst = 0u8;
        for c in 0..4 {
            let d = e[c].abs_diff(a[c]);
            worst = worst.max(d);
            sum += d as u64;
        }
        max = max.max(worst);
        if worst > tol.pixel_threshold {
            differing += 1;
        }
    }
    let (w, h) = expected.dimensions();
    let n = w as u64 * h as u64;
    let limit = (tol.max_differing * n as f64).floor() as u64;
    Ok(PixelComparison {
        width: w,
        height: h,
        differing,
        max_channel_diff: max,
        mean_abs_diff: sum as f64 / (4 * n.max(1)) as f64,
        within: differing <= limit,
    })
}

/// A picture of where two images differ pixel by pixel: the expected image faded to grey,
/// differing pixels in red (over the threshold) or amber (under it but not equal).
pub fn pixel_diff_image(expected: &RgbaImage, actual: &RgbaImage, tol: &PixelTolerance) -> Result<RgbaImage, SizeMismatch> {
    same_size(expected, actual)?;
    let mut out = RgbaImage::new(expected.width(), expected.height());
    for ((o, e), a) in out.pixels_mut().zip(expected.pixels()).zip(actual.pixels()) {
        let worst = (0..4).map(|c| e[c].abs_diff(a[c])).max().unwrap_or(0);
        *o = if worst > tol.pixel_threshold {
            Rgba([230, 20, 20, 255])
        } else if worst > 0 {
            Rgba([240, 170, 0, 255])
        } else {
            let l = (0.299 * e[0] as f64 + 0.587 * e[1] as f64 + 0.114 * e[2] as f64) as u8;
            let faded = 255 - (255 - l) / 4;
            Rgba([faded, faded, faded, 255])
        };
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn over_white_composites_every_alpha() {
        // Every alpha against the exact rounding of c·a/255 + 255·(1 − a/255), the opaque fast
        // path included (alpha 255 keeps the colour; alpha 0 is white).
        let img = RgbaImage::from_fn(256, 3, |x, y| Rgba([(7 * x + 50 * y) as u8, (y * 90) as u8, 255 - x as u8, x as u8]));
        let out = over_white(&img);
        for (i, p) in img.pixels().enumerate() {
            let a = f64::from(p[3]) / 255.0;
            for c in 0..3 {
                let want = (f64::from(p[c]) * a + 255.0 * (1.0 - a)).round();
                assert!((f64::from(out[3 * i + c]) - want).abs() <= 0.5, "pixel {i} channel {c}: {} against {want}", out[3 * i + c]);
            }
        }
        assert_eq!(&out[3 * 255..3 * 256], &img.get_pixel(255, 0).0[..3]);
        assert_eq!(&out[..3], &[255, 255, 255]);
    }

    #[test]
    fn counts_pixels_over_the_threshold() {
        let a = RgbaImage::from_pixel(10, 10, Rgba([100, 100, 100, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, Rgba([110, 100, 100, 255]));
        b.put_pixel(1, 0, Rgba([103, 100, 100, 255]));
        let tol = PixelTolerance { pixel_threshold: 4, max_differing: 0.01 };
        let c = compare_pixels(&a, &b, &tol).unwrap();
        assert_eq!((c.differing, c.max_channel_diff, c.within), (1, 10, true));
        let strict = PixelTolerance { pixel_threshold: 4, max_differing: 0.0 };
        assert!(!compare_pixels(&a, &b, &strict).unwrap().within);
        assert!(compare_pixels(&a, &RgbaImage::new(9, 10), &tol).is_err());
    }

    #[test]
    fn parses_pixel_tolerances() {
        assert_eq!(PixelTolerance::parse("8/0.001").unwrap(), PixelTolerance { pixel_threshold: 8, max_differing: 0.001 });
        assert_eq!(PixelTolerance::parse("8/0.1%").unwrap().max_differing, 0.001);
        assert_eq!(PixelTolerance::parse("0").unwrap(), PixelTolerance::EXACT);
        assert!(PixelTolerance::parse("300").is_err());
        assert!(PixelTolerance::parse("3/2").is_err());
    }

    #[test]
    fn parses_flip_tolerances() {
        let t = Tolerance::parse("mean=0.0005,p99.99=0.2").unwrap();
        assert_eq!(t, Tolerance { mean: 0.0005, percentile: 0.9999, at_percentile: 0.2 });
        assert_eq!(Tolerance::parse(&t.to_string()).unwrap(), t);
        assert_eq!(Tolerance::parse("mean=0.01").unwrap(), Tolerance { mean: 0.01, percentile: 1.0, at_percentile: 1.0 });
        assert_eq!(Tolerance::parse("p50 = 0.1").unwrap().percentile, 0.5);
        for bad in ["", "0.1", "mean=2", "p101=0.1", "px=0.1", "max=0.1", "mean=0.1,mean=0.2", "p99=0.1,p98=0.1", "mean=x"] {
            assert!(Tolerance::parse(bad).is_err(), "{bad}");
        }
    }

    fn checker(w: u32, h: u32) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| if (x / 4 + y / 4) % 2 == 0 { Rgba([250, 250, 250, 255]) } else { Rgba([40, 60, 90, 255]) })
    }

    #[test]
    fn identical_images_have_no_flip_error() {
        let a = checker(64, 48);
        let (c, map) = compare(&a, &a.clone(), &Tolerance::EXACT).unwrap();
        assert!(c.within, "{}", c.summary(&Tolerance::EXACT));
        assert_eq!((c.mean, c.max), (0.0, 0.0));
        assert_eq!(map.errors.len(), 64 * 48);
        assert!(compare(&a, &checker(64, 47), &Tolerance::EXACT).is_err());
    }

    #[test]
    fn flip_sees_a_small_spot_in_the_percentile_and_a_shift_in_the_mean() {
        let a = RgbaImage::from_pixel(200, 100, Rgba([255, 255, 255, 255]));
        // A 12 × 12 dark spot (144 px): strong, local.
        let mut spot = a.clone();
        for y in 40..52 {
            for x in 90..102 {
                spot.put_pixel(x, y, Rgba([30, 30, 30, 255]));
            }
        }
        let m = flip(&a, &spot).unwrap();
        assert!(m.max() > 0.5, "{}", m.max());
        assert!(m.percentile(0.999) > 0.5, "{}", m.percentile(0.999));
        assert!(m.mean() < 0.02, "{}", m.mean());
        assert_eq!(m.percentile(0.5), 0.0);
        // The whole page 20 levels darker: weak, everywhere.
        let grey = RgbaImage::from_pixel(200, 100, Rgba([235, 235, 235, 255]));
        let g = flip(&a, &grey).unwrap();
        assert!(g.percentile(0.5) > 0.0 && g.mean() > 0.01, "{} {}", g.percentile(0.5), g.mean());
        // Transparent over white is white.
        let clear = RgbaImage::from_pixel(200, 100, Rgba([0, 0, 0, 0]));
        assert_eq!(flip(&a, &clear).unwrap().max(), 0.0);
        // The map's picture: dark where equal, bright where the spot was.
        let img = m.to_image();
        assert_eq!(img.dimensions(), (200, 100));
        assert!(img.get_pixel(0, 0).0[..3].iter().all(|&c| c < 16), "{:?}", img.get_pixel(0, 0));
        assert_ne!(img.get_pixel(95, 45), img.get_pixel(0, 0));
    }

    /// A picture with edges everywhere (a checker over a gradient), so that every filter sees
    /// something.
    fn busy(w: u32, h: u32) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| {
            let c = if (x / 5 + y / 3) % 2 == 0 { 60 } else { 0 };
            Rgba([(x * 255 / w) as u8 / 2 + c, (y * 255 / h) as u8 / 2 + c, 128, 255])
        })
    }

    fn bits(m: &FlipMap) -> Vec<u32> {
        m.errors.iter().map(|e| e.to_bits()).collect()
    }

    #[test]
    fn flip_looks_ten_pixels_around_a_pixel_at_67_pixels_per_degree() {
        assert_eq!(filter_radius(nv_flip::DEFAULT_PIXELS_PER_DEGREE), 10);
        assert_eq!(filter_radius(20.0), 3);
    }

    /// The tiled map equals the whole picture's bit for bit, with changes at a corner, across a
    /// tile's edge, at a run's last column and at the picture's edge; with a margin one pixel short of FLIP's radius it
    /// does not (fails when the margin or the crop is too small, or a run is placed wrong).
    #[test]
    fn tiled_flip_is_the_whole_pictures_flip() {
        let ppd = nv_flip::DEFAULT_PIXELS_PER_DEGREE;
        let r = filter_radius(ppd);
        let a = busy(150, 110);
        let mut b = a.clone();
        for (x, y) in [(0, 0), (1, 0), (63, 40), (64, 40), (79, 41), (149, 70), (100, 109)] {
            b.put_pixel(x, y, Rgba([250, 10, 10, 255]));
        }
        let full = flip(&a, &b).unwrap();
        for tile in [8, 16, 64, 1000] {
            let tiled = flip_tiled_with(&a, &b, tile, r, ppd).unwrap();
            assert_eq!(bits(&tiled), bits(&full), "tile {tile}");
        }
        assert_eq!(bits(&flip_tiled(&a, &b).unwrap()), bits(&full));
        // (79, 41) is the last column of a run of 16-pixel tiles: its error reaches 10 pixels past
        // it, one more than a margin of 9 computes.
        let short = flip_tiled_with(&a, &b, 16, r - 1, ppd).unwrap();
        assert_ne!(bits(&short), bits(&full), "a margin of {} is too small, and the test must see it", r - 1);
        // Identical pictures: nothing computed, all zero.
        assert!(flip_tiled(&a, &a).unwrap().errors.iter().all(|&e| e == 0.0));
    }

    #[test]
    fn percentile_is_nearest_rank() {
        let m = FlipMap { width: 10, height: 1, errors: (0..10).map(|i| i as f32 / 10.0).rev().collect() };
        assert_eq!(m.percentile(1.0), 0.9);
        assert_eq!(m.percentile(0.9), 0.8);
        assert_eq!(m.percentile(0.91), 0.9);
        assert_eq!(m.percentile(0.0), 0.0);
        assert!((m.mean() - 0.45).abs() < 1e-6);
    }
}
