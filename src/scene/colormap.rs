//! The one colour scale of the surface pictures and the heat maps: viridis.
//!
//! plotters ships viridis too (`ViridisRGB`, behind its `colormaps` feature), but from eight
//! control points of its own, so its colours differ from these by up to 8 levels; this table is the
//! one the renders were drawn with, and the charts take it too.

use super::Rgba;

/// Viridis at t = 0, 1/8, …, 1 (van der Walt and Smith's published values, three decimals).
const STOPS: [[f32; 3]; 9] = [
    [0.267, 0.005, 0.329],
    [0.279, 0.175, 0.483],
    [0.230, 0.322, 0.546],
    [0.173, 0.449, 0.558],
    [0.128, 0.567, 0.551],
    [0.153, 0.681, 0.504],
    [0.361, 0.785, 0.388],
    [0.667, 0.862, 0.196],
    [0.993, 0.906, 0.144],
];

/// A perceptually even colour scale (viridis, linear between its stops), `t` in 0–1 (clamped; NaN
/// is 0), display RGB with alpha 1.
pub fn colormap(t: f32) -> Rgba {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, 1.0]
}

/// [`colormap`] in 8-bit display RGB, for the charts.
pub fn colormap_rgb8(t: f64) -> [u8; 3] {
    let c = colormap(t as f32);
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [b(c[0]), b(c[1]), b(c[2])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_runs_dark_to_light() {
        let lum = |c: Rgba| 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
        let mut last = -1.0;
        for k in 0..=64 {
            let l = lum(colormap(k as f32 / 64.0));
            assert!(l > last, "luminance falls at {k}/64");
            last = l;
        }
        assert_eq!(colormap(f32::NAN), colormap(0.0));
        assert_eq!(colormap(-1.0), colormap(0.0));
        assert_eq!(colormap(2.0), colormap(1.0));
    }

    /// Pinned values, and the stops within one level of viridis' published 8-bit colours
    /// (matplotlib's `viridis`, R's `viridisLite::viridis(9)`: #440154 … #FDE725).
    #[test]
    fn colormap_is_viridis() {
        assert_eq!(colormap_rgb8(0.0), [68, 1, 84]);
        assert_eq!(colormap_rgb8(1.0), [253, 231, 37]);
        assert_eq!(colormap_rgb8(0.25), [59, 82, 139]);
        assert_eq!(colormap_rgb8(0.5625), [36, 159, 135]);
        let published: [u32; 9] = [0x440154, 0x472D7B, 0x3B528B, 0x2C728E, 0x21908C, 0x27AD81, 0x5DC863, 0xAADC32, 0xFDE725];
        for (k, hex) in published.iter().enumerate() {
            let want = [(hex >> 16) as u8, (hex >> 8) as u8, *hex as u8];
            let got = colormap_rgb8(k as f64 / 8.0);
            for c in 0..3 {
                assert!(got[c].abs_diff(want[c]) <= 1, "stop {k}: {got:?} against #{hex:06X}");
            }
        }
    }
}
