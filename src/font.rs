//! The one font every picture uses: DejaVu Sans (`assets/fonts/`, Bitstream Vera licence),
//! compiled into the binary so no system font is looked up and text has the same pixels everywhere.

/// DejaVu Sans, as committed in `assets/fonts/DejaVuSans.ttf`.
pub static DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The parsed font, for drawing text straight onto an image (the renders' captions).
pub fn dejavu_sans() -> &'static ab_glyph::FontRef<'static> {
    static FONT: std::sync::OnceLock<ab_glyph::FontRef<'static>> = std::sync::OnceLock::new();
    // The bytes are a valid TrueType font (a test checks it): failure here is a build defect.
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVu Sans font parses"))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_parses() {
        use ab_glyph::Font;
        assert!(super::dejavu_sans().glyph_id('W').0 != 0);
    }
}
