//! Text on bitmaps, placed glyph by glyph as the font says.
//!
//! plotters' `ab_glyph` text drawing puts each glyph's ink at the pen position and ignores the
//! glyph's left side bearing, so a narrow glyph with a wide bearing (`1`, `.`, `i`) is drawn too far
//! left and leaves a gap after it ("-0.031 2", "30.1 0"). [`GlyphText`] wraps a bitmap backend and
//! draws text itself with the embedded DejaVu Sans: pen advances, kerning and each glyph's own
//! bounds, with plotters' anchors, rotation and vertical placement kept, so layouts do not move.

use ab_glyph::PxScale;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind};

/// A backend that draws text correctly and everything else as `B` does.
pub struct GlyphText<B>(pub B);

/// Every ink pixel of `text` at `size` px, with the pen starting at x = 0 and plotters' vertical
/// placement (the glyph's top at `size / 2 + bounds.min.y` below the origin): (x, y, coverage).
pub fn glyph_pixels(text: &str, size: f64) -> Vec<(i32, i32, f32)> {
    let mut out = Vec::new();
    for q in crate::picture::font::layout(text, PxScale::from(size as f32), (0.0, 0.0)) {
        let r = q.px_bounds();
        let (x0, y0) = (r.min.x as i32, (size as f32 / 2.0 + r.min.y) as i32);
        q.draw(|x, y, v| out.push((x0 + x as i32, y0 + y as i32, v)));
    }
    out
}

impl<B: DrawingBackend> DrawingBackend for GlyphText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }
    fn blit_bitmap(&mut self, pos: BackendCoord, (iw, ih): (u32, u32), src: &[u8]) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, (iw, ih), src)
    }

    /// plotters' own text placement (anchor from the layout box, then the rotation), with the
    /// glyphs drawn where the font puts them.
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style.layout_box(text).map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        for (x, y, v) in glyph_pixels(text, style.size()) {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                self.draw_pixel((x, y), BackendColor { alpha: color.alpha * v as f64, rgb: color.rgb })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ab_glyph::{Font, ScaleFont};

    /// The leftmost ink column of each glyph of `text` drawn alone at its pen position.
    fn ink_left(text: &str, size: f64) -> i32 {
        glyph_pixels(text, size).iter().filter(|p| p.2 > 0.5).map(|p| p.0).min().unwrap()
    }

    /// Draws `text` at (10, 10), anchored left/top, through the chart path; the leftmost ink column.
    fn drawn_ink_left(text: &str, size: f64) -> i32 {
        use plotters::prelude::*;
        crate::plot::style::ensure_font();
        let (w, h) = (200u32, 80u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = GlyphText(BitMapBackend::with_buffer(&mut buf, (w, h))).into_drawing_area();
            let style = TextStyle::from((crate::plot::style::FAMILY, size).into_font())
                .color(&BLACK)
                .pos(plotters::style::text_anchor::Pos::new(HPos::Left, VPos::Top));
            root.draw_text(text, &style, (10, 10)).unwrap();
        }
        (0..w as i32).find(|&x| (0..h as i32).any(|y| buf[((y as u32 * w + x as u32) * 3) as usize] < 128)).unwrap()
    }

    #[test]
    fn chart_text_starts_at_the_glyph_bearing() {
        // plotters alone draws the ink of '1' at the pen (x = 10): 4 px left of where the font puts it.
        let font = crate::picture::font::dejavu_sans();
        let bearing = font.as_scaled(PxScale::from(40.0)).h_side_bearing(font.glyph_id('1'));
        let left = drawn_ink_left("1", 40.0);
        assert!((left as f32 - (10.0 + bearing)).abs() <= 1.5, "ink of '1' at {left}, the font puts it at {}", 10.0 + bearing);
    }

    #[test]
    fn glyphs_sit_at_their_side_bearings() {
        // '1' in DejaVu Sans has a wide left bearing: its ink starts well right of the pen.
        let font = crate::picture::font::dejavu_sans();
        let scaled = font.as_scaled(PxScale::from(40.0));
        let id = font.glyph_id('1');
        let bearing = scaled.h_side_bearing(id);
        assert!(bearing > 3.0, "the test needs a glyph with a visible bearing ({bearing})");
        let left = ink_left("1", 40.0);
        assert!((left as f32 - bearing).abs() <= 1.5, "ink of '1' starts at {left}, its bearing is {bearing}");
        // In "10" the '0' starts one advance (plus kerning) after the pen, at its own bearing.
        let zero =
            glyph_pixels("10", 40.0).iter().filter(|p| p.2 > 0.5 && p.0 as f32 > scaled.h_advance(id) - 2.0).map(|p| p.0).min().unwrap();
        let expect = scaled.h_advance(id) + scaled.kern(id, font.glyph_id('0')) + scaled.h_side_bearing(font.glyph_id('0'));
        assert!((zero as f32 - expect).abs() <= 1.5, "'0' after '1' starts at {zero}, expected {expect}");
    }
}
