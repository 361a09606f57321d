//! The one font every picture uses: DejaVu Sans (`assets/fonts/`, Bitstream Vera licence),
//! compiled into the binary so no system font is looked up and text has the same pixels everywhere.

/// DejaVu Sans, as committed in `assets/fonts/DejaVuSans.ttf`.
pub static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The parsed font, for drawing text straight onto an image (the renders' captions).
pub fn dejavu_sans() -> &'static ab_glyph::FontRef<'static> {
    static FONT: std::sync::OnceLock<ab_glyph::FontRef<'static>> = std::sync::OnceLock::new();
    // The bytes are a valid TrueType font (a test checks it): failure here is a build defect.
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVu Sans font parses"))
}

/// The outlined glyphs of `text` on one line: the pen starts at `origin.0`, the baseline is at
/// `origin.1`, each glyph placed by its advance and the kerning before it (a glyph without an
/// outline, a space, only moves the pen). Each glyph's `px_bounds` place its ink.
pub fn layout(text: &str, scale: ab_glyph::PxScale, origin: (f32, f32)) -> Vec<ab_glyph::OutlinedGlyph> {
    let font = dejavu_sans();
    let mut out = Vec::new();
    pen(text, scale, origin.0, |id, caret| {
        out.extend(ab_glyph::Font::outline_glyph(font, id.with_scale_and_position(scale, ab_glyph::point(caret, origin.1))))
    });
    out
}

/// The advance width of `text` on one line, as [`layout`] places it (kerning included).
pub fn width(text: &str, scale: ab_glyph::PxScale) -> f32 {
    pen(text, scale, 0.0, |_, _| {})
}

/// Walks the pen over `text` from `start`: calls `glyph(id, caret)` where each glyph starts (after
/// the kerning before it) and returns where the pen ends.
fn pen(text: &str, scale: ab_glyph::PxScale, start: f32, mut glyph: impl FnMut(ab_glyph::GlyphId, f32)) -> f32 {
    use ab_glyph::{Font, ScaleFont};
    let f = dejavu_sans().as_scaled(scale);
    let mut caret = start;
    let mut prev = None;
    for ch in text.chars() {
        let id = f.glyph_id(ch);
        if let Some(p) = prev {
            caret += f.kern(p, id);
        }
        prev = Some(id);
        glyph(id, caret);
        caret += f.h_advance(id);
    }
    caret
}

/// Blends `text` (laid out as [`layout`]) into `img` in `color`, anti-aliased by coverage.
pub fn draw_text(img: &mut image::RgbaImage, text: &str, scale: ab_glyph::PxScale, origin: (f32, f32), color: [u8; 3]) {
    let (w, h) = (img.width() as i64, img.height() as i64);
    for outline in layout(text, scale, origin) {
        let b = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let (x, y) = (b.min.x as i64 + gx as i64, b.min.y as i64 + gy as i64);
            if x < 0 || y < 0 || x >= w || y >= h || coverage <= 0.0 {
                return;
            }
            let p = img.get_pixel_mut(x as u32, y as u32);
            let a = coverage.min(1.0);
            for k in 0..3 {
                p[k] = (p[k] as f32 * (1.0 - a) + color[k] as f32 * a).round() as u8;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_parses() {
        use ab_glyph::Font;
        assert!(super::dejavu_sans().glyph_id('W').0 != 0);
    }
}
