//! The one look of every chart: palette, embedded font, sizes.
//!
//! The font is DejaVu Sans (`assets/fonts/`, Bitstream Vera licence), compiled into the binary and
//! rasterised by plotters' `ab_glyph` backend, so no system font is looked up and a PNG has the same
//! pixels on every machine.

use plotters::style::{register_font, FontStyle, RGBAColor, RGBColor};
use std::sync::Once;

use crate::picture::font::DEJAVU_SANS as FONT;

/// The family name charts ask plotters for.
pub const FAMILY: &str = "sans-serif";

static REGISTER: Once = Once::new();

/// Registers the embedded font with plotters (once per process; every draw calls it).
pub fn ensure_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font (a test checks it): failure here is a build defect.
        if register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("the embedded DejaVu Sans font could not be parsed");
        }
    });
}

/// Okabe–Ito, the colour-blind-safe palette.
pub mod okabe_ito {
    use plotters::style::RGBColor;
    pub const BLACK: RGBColor = RGBColor(0, 0, 0);
    pub const ORANGE: RGBColor = RGBColor(230, 159, 0);
    pub const SKY_BLUE: RGBColor = RGBColor(86, 180, 233);
    pub const GREEN: RGBColor = RGBColor(0, 158, 115);
    pub const YELLOW: RGBColor = RGBColor(240, 228, 66);
    pub const BLUE: RGBColor = RGBColor(0, 114, 178);
    pub const VERMILLION: RGBColor = RGBColor(213, 94, 0);
    pub const PURPLE: RGBColor = RGBColor(204, 121, 167);
}

/// The design being plotted.
pub const DESIGN: RGBColor = okabe_ito::BLUE;
/// The `--baseline` design.
pub const BASELINE: RGBColor = okabe_ito::VERMILLION;
/// A chart's second curve of one design (the geometric roll centre, the right wheel, the ride
/// rate), drawn dashed over the first: without a baseline, in a colour of its own, so a curve that
/// lies on the first still shows (issue 25: the geometric roll centre was lost under the
/// kinematic one). With a baseline the colours tell the designs apart and the dashes the curves.
pub const SECOND: RGBColor = okabe_ito::ORANGE;

/// The colour of curve `k` (0, 1, …) of a design drawn in `design_colour`; `several`: whether a
/// baseline is drawn too.
pub fn curve_colour(design_colour: RGBColor, several: bool, k: usize) -> RGBColor {
    if several || k == 0 {
        design_colour
    } else {
        SECOND
    }
}
/// Target bands: green, translucent, with a solid edge.
pub const TARGET_FILL: RGBAColor = RGBAColor(0, 158, 115, 0.16);
pub const TARGET_EDGE: RGBColor = okabe_ito::GREEN;

pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
pub const TEXT: RGBColor = RGBColor(20, 20, 20);
pub const SUBTLE_TEXT: RGBColor = RGBColor(90, 90, 90);
pub const GRID: RGBColor = RGBColor(222, 222, 222);
pub const AXIS: RGBColor = RGBColor(60, 60, 60);
/// Contour lines over a heat map.
pub const CONTOUR: RGBColor = RGBColor(35, 35, 35);

/// Default chart size, px: readable when printed at handout size (about 13 cm wide).
pub const DEFAULT_SIZE: (u32, u32) = (800, 560);

/// Font sizes, px, at the default size (scaled with the chart: see [`Sizes::for_chart`]).
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    pub title: f64,
    pub subtitle: f64,
    pub axis_desc: f64,
    pub tick: f64,
    pub legend: f64,
    pub line: u32,
    pub marker: u32,
    /// One device pixel of the final image, in drawing pixels (the supersampling factor).
    pub px: u32,
}

impl Sizes {
    /// Every size multiplied by `k` (drawing at `k`× for supersampling).
    pub fn scaled(self, k: u32) -> Sizes {
        let f = k as f64;
        Sizes {
            title: self.title * f,
            subtitle: self.subtitle * f,
            axis_desc: self.axis_desc * f,
            tick: self.tick * f,
            legend: self.legend * f,
            line: self.line * k,
            marker: self.marker * k,
            px: self.px * k,
        }
    }

    /// Sizes for a chart `w × h` px: the defaults at 800 × 560, scaled by the smaller ratio and
    /// clamped so small thumbnails stay legible and posters do not shout.
    pub fn for_chart(w: u32, h: u32) -> Sizes {
        let s = ((w as f64 / 800.0).min(h as f64 / 560.0)).clamp(0.6, 2.5);
        Sizes {
            title: (22.0 * s).round(),
            subtitle: (15.0 * s).round(),
            axis_desc: (17.0 * s).round(),
            tick: (15.0 * s).round(),
            legend: (15.0 * s).round(),
            line: (3.0 * s).round().max(1.0) as u32,
            marker: (6.0 * s).round().max(3.0) as u32,
            px: 1,
        }
    }
}
