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
    between(&STOPS, if t.is_finite() { t } else { 0.0 })
}

/// The colour at `t` (clamped to 0–1) of a scale linear between evenly spaced `stops`.
fn between(stops: &[[f32; 3]], t: f32) -> Rgba {
    let t = t.clamp(0.0, 1.0);
    let x = t * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, 1.0]
}

/// [`colormap`] in 8-bit display RGB, for the charts.
pub fn colormap_rgb8(t: f64) -> [u8; 3] {
    let c = colormap(t as f32);
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [b(c[0]), b(c[1]), b(c[2])]
}

/// Moreland's diverging "cool to warm" map at t = 0, 1/8, …, 1 (his published 8-bit table, the
/// map ParaView uses): blue through a light grey to red, even in lightness either side, and made
/// for shaded 3D surfaces. t = 0.5 is zero.
const COOL_WARM: [[f32; 3]; 9] = {
    const B: [[u8; 3]; 9] = [
        [59, 76, 192],
        [98, 130, 234],
        [141, 176, 254],
        [184, 208, 249],
        [221, 221, 221],
        [245, 196, 173],
        [244, 154, 123],
        [222, 96, 77],
        [180, 4, 38],
    ];
    let mut out = [[0.0; 3]; 9];
    let mut i = 0;
    while i < 9 {
        out[i] = [B[i][0] as f32 / 255.0, B[i][1] as f32 / 255.0, B[i][2] as f32 / 255.0];
        i += 1;
    }
    out
};

/// A diverging colour scale for signed values, `t` in 0–1 (clamped; NaN is the middle): 0 blue,
/// 0.5 grey (zero), 1 red; display RGB with alpha 1. The loads views map compression to blue and
/// tension to red.
pub fn diverging(t: f32) -> Rgba {
    between(&COOL_WARM, if t.is_finite() { t } else { 0.5 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diverging_is_blue_grey_red_and_even_either_side() {
        // CIELAB lightness L* of a display colour.
        let lightness = |c: Rgba| {
            let lin = |v: f32| if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) };
            let y = 0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2]);
            if y > 0.008856 {
                116.0 * y.cbrt() - 16.0
            } else {
                903.3 * y
            }
        };
        assert!(diverging(0.0)[2] > diverging(0.0)[0] && diverging(1.0)[0] > diverging(1.0)[2]);
        let mid = diverging(0.5);
        assert!(mid[0] == mid[1] && mid[1] == mid[2], "{mid:?}");
        // Lighter towards zero from either side, and a force and its opposite equally light: the
        // lightness says how large, the hue which sign.
        for k in 0..32 {
            let (t0, t1) = (k as f32 / 64.0, (k + 1) as f32 / 64.0);
            assert!(lightness(diverging(t1)) > lightness(diverging(t0)), "{t0}");
            assert!(lightness(diverging(1.0 - t1)) > lightness(diverging(1.0 - t0)), "{t0}");
            // Equal at the stops; the sRGB interpolation between them strays by up to 1.5 L*.
            assert!((lightness(diverging(t0)) - lightness(diverging(1.0 - t0))).abs() < 2.0, "{t0}");
        }
        assert_eq!(diverging(f32::NAN), mid);
    }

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
