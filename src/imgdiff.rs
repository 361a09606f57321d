//! Image comparison for regression tests: the golden tests and `wishbone diff` share it.
//!
//! A pixel *differs* when any of its RGBA channels differs by more than `pixel_threshold`; two
//! images match when at most `max_differing` of their pixels (a fraction, 0..1) differ. The
//! threshold absorbs the last-bit noise of anti-aliasing; the fraction bounds how much of the
//! picture may change (an edge that moves by a pixel, a glyph hinted differently).

use image::{Rgba, RgbaImage};

/// How different two images may be and still match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// A channel difference above this makes the pixel count as differing (0–255).
    pub pixel_threshold: u8,
    /// Largest fraction of differing pixels that still matches (0–1).
    pub max_differing: f64,
}

impl Tolerance {
    /// Byte-exact.
    pub const EXACT: Tolerance = Tolerance { pixel_threshold: 0, max_differing: 0.0 };

    /// Parses `THRESHOLD` or `THRESHOLD/FRACTION`, e.g. `8/0.001` (fraction of pixels, or a
    /// percentage with `%`: `8/0.1%`).
    pub fn parse(s: &str) -> Result<Tolerance, String> {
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
        Ok(Tolerance { pixel_threshold, max_differing })
    }
}

/// What a comparison found.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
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

impl Comparison {
    /// Differing pixels as a fraction of all.
    pub fn differing_fraction(&self) -> f64 {
        self.differing as f64 / (self.width as f64 * self.height as f64).max(1.0)
    }

    /// One line for logs and the `diff` command.
    pub fn summary(&self, tol: &Tolerance) -> String {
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

/// Images of different sizes cannot be compared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the images differ in size: expected {expected:?}, actual {actual:?}")]
pub struct SizeMismatch {
    pub expected: (u32, u32),
    pub actual: (u32, u32),
}

/// Compares `actual` with `expected` under `tol`.
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tol: &Tolerance) -> Result<Comparison, SizeMismatch> {
    if expected.dimensions() != actual.dimensions() {
        return Err(SizeMismatch { expected: expected.dimensions(), actual: actual.dimensions() });
    }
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
    Ok(Comparison {
        width: w,
        height: h,
        differing,
        max_channel_diff: max,
        mean_abs_diff: sum as f64 / (4 * n.max(1)) as f64,
        within: differing <= limit,
    })
}

/// A picture of where two images differ: the expected image faded to grey, differing pixels in
/// red (over the threshold) or amber (under it but not equal).
pub fn diff_image(expected: &RgbaImage, actual: &RgbaImage, tol: &Tolerance) -> Result<RgbaImage, SizeMismatch> {
    if expected.dimensions() != actual.dimensions() {
        return Err(SizeMismatch { expected: expected.dimensions(), actual: actual.dimensions() });
    }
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
    fn counts_pixels_over_the_threshold() {
        let a = RgbaImage::from_pixel(10, 10, Rgba([100, 100, 100, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, Rgba([110, 100, 100, 255]));
        b.put_pixel(1, 0, Rgba([103, 100, 100, 255]));
        let tol = Tolerance { pixel_threshold: 4, max_differing: 0.01 };
        let c = compare(&a, &b, &tol).unwrap();
        assert_eq!((c.differing, c.max_channel_diff, c.within), (1, 10, true));
        let strict = Tolerance { pixel_threshold: 4, max_differing: 0.0 };
        assert!(!compare(&a, &b, &strict).unwrap().within);
        assert!(compare(&a, &RgbaImage::new(9, 10), &tol).is_err());
    }

    #[test]
    fn parses_tolerances() {
        assert_eq!(Tolerance::parse("8/0.001").unwrap(), Tolerance { pixel_threshold: 8, max_differing: 0.001 });
        assert_eq!(Tolerance::parse("8/0.1%").unwrap().max_differing, 0.001);
        assert_eq!(Tolerance::parse("0").unwrap(), Tolerance::EXACT);
        assert!(Tolerance::parse("300").is_err());
        assert!(Tolerance::parse("3/2").is_err());
    }
}
