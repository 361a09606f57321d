//! `report.pdf`: the handout as a vector PDF for print (issue 26), A4 or US Letter (`--paper`).
//!
//! Written with `pdf-writer` (a step-by-step PDF object writer: no layout engine, no SVG tree) and
//! `subsetter` (only the glyphs of DejaVu Sans the handout uses are embedded). Text is real PDF
//! text in the embedded font (a Type 0 font with a ToUnicode map, so it is selectable and
//! searchable), the charts are drawn by the same plotters code as the PNGs through a plotters
//! backend that writes PDF paths ([`ChartBackend`]), and the 3D view is a 300 dpi picture. No
//! date, no random document ID: the same inputs give the same bytes.
//!
//! The writer is page by page: [`Doc::page`] starts a page and the [`Page`] painter draws text,
//! rules, tables, pictures and charts on it in points from the top left; [`design_pages`] adds a
//! design's pages (a car report calls it for each corner, or draws its own pages with [`Doc::page`])
//! and [`Doc::finish`] writes the file with its metadata.

use super::{display, fixed, range_text, Analysis, ReportError, VERSION};
use crate::format::span;
use crate::plot::{self, style, Figure};
use pdf_writer::types::{CidFontType, FontFlags, LineCapStyle, LineJoinStyle, Predictor, SystemInfo, UnicodeCmap};
use pdf_writer::writers::WMode;
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, Str, TextStr};
use plotters::prelude::IntoDrawingArea;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind, FontTransform};
use std::collections::BTreeMap;

/// The smallest type on the handout, pt (an em): legible in print (issue 26: the PNG's tick labels
/// printed at about 5 pt). `tests/it/pdf.rs` reads every text size back from the file.
pub const MIN_TEXT_PT: f32 = 7.0;

/// The sheet of paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Paper {
    /// ISO A4, 210 × 297 mm.
    #[default]
    A4,
    /// US Letter, 8.5 × 11 in.
    Letter,
}

impl Paper {
    /// Width and height, pt (1/72 in).
    pub fn size(self) -> (f32, f32) {
        match self {
            Paper::A4 => (595.276, 841.89),
            Paper::Letter => (612.0, 792.0),
        }
    }
}

/// The margin on every side, pt (half an inch: inside every office printer's unprintable edge).
pub const MARGIN: f32 = 36.0;
/// The resolution of the 3D view on paper.
pub const PICTURE_DPI: f32 = 300.0;
/// The 3D view's picture, px: the content's width on A4 at [`PICTURE_DPI`], and tall enough that the
/// renders' overlay type (key, scale note, labels) is drawn at its third scale (1680 px and up,
/// `render::overlay::scale_for`): a 36 px em, 8.6 pt on paper.
pub const PRINT_ISO_SIZE: (u32, u32) = (2180, 1680);

const PASS: (u8, u8, u8) = (0, 122, 77);
const FAIL: (u8, u8, u8) = (190, 30, 30);
const TEXT: (u8, u8, u8) = (20, 20, 20);
const SUBTLE: (u8, u8, u8) = (90, 90, 90);
const RULE: (u8, u8, u8) = (200, 200, 200);
const STRIPE: (u8, u8, u8) = (244, 245, 247);
const WHITE: (u8, u8, u8) = (255, 255, 255);

/// Text sizes, pt (an em).
const BODY: f32 = 8.0;
const SMALL: f32 = MIN_TEXT_PT;
const HEAD: f32 = 11.0;
/// One table row, pt.
const ROW: f32 = 11.0;

/// Where text is anchored on its baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Center,
    Right,
}

/// The embedded font as the document uses it: the glyphs seen (renumbered for the subset) and the
/// character each one shows (for the ToUnicode map).
struct FontUse {
    remap: subsetter::GlyphRemapper,
    chars: BTreeMap<u16, char>,
}

impl FontUse {
    fn font() -> &'static ab_glyph::FontRef<'static> {
        crate::picture::font::dejavu_sans()
    }

    fn upem() -> f32 {
        use ab_glyph::Font;
        Self::font().units_per_em().unwrap_or(2048.0)
    }

    /// The font size (em) whose ascent-to-descent height is `px` (ab_glyph's and plotters' scale).
    fn em_of_scale(px: f32) -> f32 {
        use ab_glyph::Font;
        px * Self::upem() / Self::font().height_unscaled()
    }

    /// The advance of `s` at 1 em, kerning included (as [`crate::picture::font::width`] lays it out).
    fn width(s: &str) -> f32 {
        use ab_glyph::Font;
        let f = Self::font();
        let mut w = 0.0;
        let mut prev = None;
        for ch in s.chars() {
            let id = f.glyph_id(ch);
            if let Some(p) = prev {
                w += f.kern_unscaled(p, id);
            }
            w += f.h_advance_unscaled(id);
            prev = Some(id);
        }
        w / Self::upem()
    }

    /// Shows `s` at the current text position: each glyph by its subset number, kerning as
    /// adjustments (thousandths of an em).
    fn show(&mut self, content: &mut Content, s: &str) {
        use ab_glyph::Font;
        let f = Self::font();
        let upem = Self::upem();
        let mut shown = content.show_positioned();
        let mut items = shown.items();
        let mut run: Vec<u8> = Vec::new();
        let mut prev = None;
        for ch in s.chars() {
            let id = f.glyph_id(ch);
            if let Some(p) = prev {
                let k = f.kern_unscaled(p, id);
                if k != 0.0 {
                    items.show(Str(&run));
                    run.clear();
                    items.adjust(-k / upem * 1000.0);
                }
            }
            prev = Some(id);
            let new = self.remap.remap(id.0);
            self.chars.entry(new).or_insert(ch);
            run.extend_from_slice(&new.to_be_bytes());
        }
        items.show(Str(&run));
    }
}

/// A picture ready to embed: the PNG's own zlib stream (PDF's Flate with PNG predictors is PNG's
/// IDAT) and its colours.
struct Picture {
    w: u32,
    h: u32,
    bits: u8,
    /// `Some(palette)` for an indexed PNG, `None` for RGB.
    palette: Option<Vec<u8>>,
    data: Vec<u8>,
}

impl Picture {
    /// Reads an 8-bit-or-less indexed or RGB, non-interlaced PNG (what [`super::encode_render_png`] writes).
    fn from_png(png: &[u8]) -> Result<Picture, String> {
        if png.len() < 8 || &png[..8] != b"\x89PNG\r\n\x1a\n" {
            return Err("not a PNG".into());
        }
        let (mut at, mut head, mut palette, mut data) = (8, None, None, Vec::new());
        while at + 12 <= png.len() {
            let len = u32::from_be_bytes(png[at..at + 4].try_into().expect("4 bytes")) as usize;
            let kind = &png[at + 4..at + 8];
            let body = png.get(at + 8..at + 8 + len).ok_or("a truncated PNG chunk")?;
            match kind {
                b"IHDR" if len == 13 => head = Some(body.to_vec()),
                b"PLTE" => palette = Some(body.to_vec()),
                b"IDAT" => data.extend_from_slice(body),
                _ => {}
            }
            at += 12 + len;
        }
        let head = head.ok_or("a PNG without IHDR")?;
        let w = u32::from_be_bytes(head[0..4].try_into().expect("4 bytes"));
        let h = u32::from_be_bytes(head[4..8].try_into().expect("4 bytes"));
        let (bits, colour, interlace) = (head[8], head[9], head[12]);
        if interlace != 0 || bits > 8 {
            return Err(format!("an interlaced or {bits}-bit PNG"));
        }
        match colour {
            3 => Ok(Picture { w, h, bits, palette: Some(palette.ok_or("an indexed PNG without a palette")?), data }),
            2 => Ok(Picture { w, h, bits, palette: None, data }),
            c => Err(format!("a PNG of colour type {c}")),
        }
    }
}

/// A PDF document being written: its pages, the font's glyphs and the pictures.
pub struct Doc {
    paper: Paper,
    pages: Vec<Content>,
    /// The pictures each page shows, by document index.
    page_pictures: Vec<Vec<usize>>,
    pictures: Vec<Picture>,
    font: FontUse,
    /// Constant-alpha graphics states by the alpha's bits (the charts' target bands).
    alphas: BTreeMap<u32, usize>,
}

/// What the document says about itself (its Info dictionary): no dates.
pub struct Meta<'a> {
    pub title: &'a str,
    /// The design file(s), as given.
    pub subject: &'a str,
    /// The designs' SHA-256.
    pub keywords: &'a str,
}

impl Doc {
    pub fn new(paper: Paper) -> Doc {
        Doc {
            paper,
            pages: Vec::new(),
            page_pictures: Vec::new(),
            pictures: Vec::new(),
            font: FontUse { remap: subsetter::GlyphRemapper::new(), chars: BTreeMap::new() },
            alphas: BTreeMap::new(),
        }
    }

    pub fn paper(&self) -> Paper {
        self.paper
    }

    /// How many pages so far.
    pub fn page_count(&self) -> usize {
        self.pages.len()
    }

    /// Starts a new page and returns its painter.
    pub fn page(&mut self) -> Page<'_> {
        self.pages.push(Content::new());
        self.page_pictures.push(Vec::new());
        let (w, h) = self.paper.size();
        Page { doc: self, w, h }
    }

    /// The painter of the last page (a new one if there is none).
    pub fn last_page(&mut self) -> Page<'_> {
        if self.pages.is_empty() {
            return self.page();
        }
        let (w, h) = self.paper.size();
        Page { doc: self, w, h }
    }

    /// The file: pages, the font subset with its widths and ToUnicode map, the pictures, the
    /// metadata.
    pub fn finish(self, meta: &Meta) -> Result<Vec<u8>, String> {
        let mut ids = 0;
        let mut next = || {
            ids += 1;
            Ref::new(ids)
        };
        let (catalog, tree, info) = (next(), next(), next());
        let (type0, cid, descriptor, cmap, file) = (next(), next(), next(), next(), next());
        let page_ids: Vec<(Ref, Ref)> = self.pages.iter().map(|_| (next(), next())).collect();
        let picture_ids: Vec<Ref> = self.pictures.iter().map(|_| next()).collect();
        let alpha_ids: Vec<Ref> = self.alphas.iter().map(|_| next()).collect();

        let mut pdf = Pdf::new();
        pdf.catalog(catalog).pages(tree);
        let (w, h) = self.paper.size();
        pdf.pages(tree).kids(page_ids.iter().map(|p| p.0)).count(page_ids.len() as i32).media_box(Rect::new(0.0, 0.0, w, h));
        {
            let mut di = pdf.document_info(info);
            di.title(TextStr(meta.title));
            di.subject(TextStr(meta.subject));
            di.keywords(TextStr(meta.keywords));
            let made = format!("wishbone {VERSION}");
            di.creator(TextStr(&made));
            di.producer(TextStr(&made));
        }
        let deflate = |b: &[u8]| -> Vec<u8> {
            use std::io::Write;
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
            z.write_all(b).expect("writing to memory");
            z.finish().expect("writing to memory")
        };
        let alpha_names: Vec<String> = (0..self.alphas.len()).map(|i| format!("A{i}")).collect();
        for (i, (content, &(page_id, content_id))) in self.pages.into_iter().zip(&page_ids).enumerate() {
            {
                let mut page = pdf.page(page_id);
                page.parent(tree).contents(content_id);
                let mut res = page.resources();
                res.fonts().pair(Name(b"F"), type0);
                let mut x = res.x_objects();
                for &p in &self.page_pictures[i] {
                    x.pair(Name(format!("P{p}").as_bytes()), picture_ids[p]);
                }
                x.finish();
                let mut gs = res.ext_g_states();
                for (name, id) in alpha_names.iter().zip(&alpha_ids) {
                    gs.pair(Name(name.as_bytes()), *id);
                }
            }
            pdf.stream(content_id, &deflate(&content.finish())).filter(Filter::FlateDecode);
        }
        // Each state by the number the content streams call it by (the order alphas were first used).
        for (&bits, &i) in &self.alphas {
            let a = f32::from_bits(bits);
            pdf.ext_graphics(alpha_ids[i]).non_stroking_alpha(a).stroking_alpha(a);
        }
        for (p, &id) in self.pictures.iter().zip(&picture_ids) {
            let colors = if p.palette.is_some() { 1 } else { 3 };
            let mut x = pdf.image_xobject(id, &p.data);
            x.filter(Filter::FlateDecode);
            x.width(p.w as i32).height(p.h as i32).bits_per_component(p.bits as i32);
            match &p.palette {
                Some(pal) => x.color_space().indexed(Name(b"DeviceRGB"), (pal.len() / 3) as i32 - 1, pal),
                None => x.color_space().device_rgb(),
            }
            x.decode_parms().predictor(Predictor::PngOptimum).colors(colors).bits_per_component(p.bits as i32).columns(p.w as i32);
        }

        // The font: DejaVu Sans cut to the glyphs used, as a CID-keyed TrueType font.
        let font = FontUse::font();
        let subset =
            subsetter::subset(crate::picture::font::DEJAVU_SANS, 0, &self.font.remap).map_err(|e| format!("subsetting the font: {e}"))?;
        let base = Name(b"WISHBO+DejaVuSans");
        let system = SystemInfo { registry: Str(b"Adobe"), ordering: Str(b"Identity"), supplement: 0 };
        pdf.type0_font(type0).base_font(base).encoding_predefined(Name(b"Identity-H")).descendant_font(cid).to_unicode(cmap);
        let upem = FontUse::upem();
        let to_pdf = |v: f32| v / upem * 1000.0;
        let widths: Vec<f32> = {
            use ab_glyph::Font;
            self.font.remap.remapped_gids().map(|old| to_pdf(font.h_advance_unscaled(ab_glyph::GlyphId(old)))).collect()
        };
        {
            let mut c = pdf.cid_font(cid);
            c.subtype(CidFontType::Type2).base_font(base).system_info(system).font_descriptor(descriptor).default_width(0.0);
            c.cid_to_gid_map_predefined(Name(b"Identity"));
            c.widths().consecutive(0, widths);
        }
        {
            use ab_glyph::Font;
            let (asc, desc) = (to_pdf(font.ascent_unscaled()), to_pdf(font.descent_unscaled()));
            pdf.font_descriptor(descriptor)
                .name(base)
                .flags(FontFlags::NON_SYMBOLIC)
                .bbox(Rect::new(-1021.0, desc - 200.0, 1681.0, asc + 300.0))
                .italic_angle(0.0)
                .ascent(asc)
                .descent(desc)
                .cap_height(to_pdf(1493.0))
                .stem_v(80.0)
                .font_file2(file);
        }
        let mut map = UnicodeCmap::new(Name(b"Custom"), system);
        for (&g, &ch) in &self.font.chars {
            map.pair(g, ch);
        }
        pdf.cmap(cmap, &map.finish()).name(Name(b"Custom")).system_info(system).writing_mode(WMode::Horizontal);
        pdf.stream(file, &deflate(&subset)).filter(Filter::FlateDecode).pair(Name(b"Length1"), subset.len() as i32);
        Ok(pdf.finish())
    }
}

/// The painter of one page: points from the page's top left, y down.
pub struct Page<'a> {
    doc: &'a mut Doc,
    pub w: f32,
    pub h: f32,
}

fn rgb((r, g, b): (u8, u8, u8)) -> [f32; 3] {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0]
}

impl Page<'_> {
    fn content(&mut self) -> &mut Content {
        self.doc.pages.last_mut().expect("a page was started")
    }

    /// The width of `s` at `size` pt.
    pub fn text_width(s: &str, size: f32) -> f32 {
        FontUse::width(s) * size
    }

    /// `s` at `size` pt (never below [`MIN_TEXT_PT`]) with its baseline at `y`, anchored at `x`.
    pub fn text(&mut self, s: &str, x: f32, y: f32, size: f32, color: (u8, u8, u8), align: Align) {
        let size = size.max(MIN_TEXT_PT);
        let x = match align {
            Align::Left => x,
            Align::Center => x - Self::text_width(s, size) / 2.0,
            Align::Right => x - Self::text_width(s, size),
        };
        let h = self.h;
        let Doc { pages, font, .. } = &mut *self.doc;
        let c = pages.last_mut().expect("a page was started");
        let [r, g, b] = rgb(color);
        c.set_fill_rgb(r, g, b);
        c.begin_text();
        c.set_font(Name(b"F"), size);
        c.set_text_matrix([1.0, 0.0, 0.0, 1.0, x, h - y]);
        font.show(c, s);
        c.end_text();
    }

    /// `s` cut to `width` pt with an ellipsis.
    pub fn fit(s: &str, size: f32, width: f32) -> String {
        if Self::text_width(s, size) <= width {
            return s.to_string();
        }
        let mut t: String = s.to_string();
        while !t.is_empty() && Self::text_width(&format!("{t}…"), size) > width {
            t.pop();
        }
        format!("{t}…")
    }

    /// A filled rectangle, top left (x, y), `w` × `h` pt.
    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, color: (u8, u8, u8)) {
        let ph = self.h;
        let c = self.content();
        let [r, g, b] = rgb(color);
        c.set_fill_rgb(r, g, b);
        c.rect(x, ph - y - h, w, h);
        c.fill_nonzero();
    }

    /// A PNG (as [`super::encode_render_png`] writes it) placed at (x, y), `w` × `h` pt.
    pub fn picture(&mut self, png: &[u8], x: f32, y: f32, w: f32, h: f32) -> Result<(), String> {
        let pic = Picture::from_png(png)?;
        let index = self.doc.pictures.len();
        self.doc.pictures.push(pic);
        self.doc.page_pictures.last_mut().expect("a page was started").push(index);
        let ph = self.h;
        let c = self.content();
        c.save_state();
        c.transform([w, 0.0, 0.0, h, x, ph - y - h]);
        c.x_object(Name(format!("P{index}").as_bytes()));
        c.restore_state();
        Ok(())
    }

    /// `fig` drawn as vectors into the box at (x, y), `w` × `h` pt, its type at `sizes` (pt).
    pub fn chart(&mut self, fig: &Figure, x: f32, y: f32, w: f32, h: f32, sizes: ChartType) -> Result<(), String> {
        let size = ((w * UNITS) as u32, (h * UNITS) as u32);
        let ph = self.h;
        let k = 1.0 / UNITS;
        {
            let c = self.content();
            c.save_state();
            c.rect(x, ph - y - h, w, h);
            c.clip_nonzero();
            c.end_path();
            // Backend units (y down) to points (y up).
            c.transform([k, 0.0, 0.0, -k, x, ph - y]);
        }
        let Doc { pages, font, alphas, .. } = &mut *self.doc;
        let content = pages.last_mut().expect("a page was started");
        let backend = ChartBackend { content, font, alphas, size };
        let root = backend.into_drawing_area();
        let drawn = plot::paint_vector(&root, fig, sizes.units());
        drop(root);
        self.content().restore_state();
        drawn.map_err(|e| e.to_string())
    }
}

/// Chart backend units a point: plotters draws in whole units, so a quarter point.
const UNITS: f32 = 4.0;

/// The charts' type and lines, pt.
#[derive(Debug, Clone, Copy)]
pub struct ChartType {
    pub title: f32,
    pub subtitle: f32,
    pub axis_desc: f32,
    pub tick: f32,
    pub legend: f32,
    pub line: f32,
}

impl ChartType {
    /// The handout's: every size an em of at least [`MIN_TEXT_PT`].
    pub const HANDOUT: ChartType = ChartType { title: 9.5, subtitle: 7.5, axis_desc: 7.5, tick: 7.0, legend: 7.0, line: 1.0 };

    /// As plotters' sizes: ab_glyph's scale (ascent to descent) in backend units.
    fn units(self) -> style::Sizes {
        use ab_glyph::Font;
        let f = FontUse::font();
        let scale = |em: f32| (em * f.height_unscaled() / FontUse::upem() * UNITS) as f64;
        style::Sizes {
            title: scale(self.title),
            subtitle: scale(self.subtitle),
            axis_desc: scale(self.axis_desc),
            tick: scale(self.tick),
            legend: scale(self.legend),
            line: (self.line * UNITS).round() as u32,
            marker: (2.2 * UNITS).round() as u32,
            px: 2,
        }
    }
}

/// A drawing error of the PDF backend.
#[derive(Debug)]
pub struct PdfDrawError(String);

impl std::fmt::Display for PdfDrawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PdfDrawError {}

/// plotters drawing into a page's content stream: lines, rectangles, polygons and circles as PDF
/// paths, text as PDF text in the embedded font, translucent colours through constant-alpha states.
pub struct ChartBackend<'a> {
    content: &'a mut Content,
    font: &'a mut FontUse,
    alphas: &'a mut BTreeMap<u32, usize>,
    size: (u32, u32),
}

impl ChartBackend<'_> {
    fn alpha(&mut self, a: f64) {
        let a = (a.clamp(0.0, 1.0) * 1000.0).round() as f32 / 1000.0;
        let n = self.alphas.len();
        let i = *self.alphas.entry(a.to_bits()).or_insert(n);
        self.content.set_parameters(Name(format!("A{i}").as_bytes()));
    }

    fn fill(&mut self, c: BackendColor) {
        let (r, g, b) = c.rgb;
        self.alpha(c.alpha);
        let [r, g, b] = rgb((r, g, b));
        self.content.set_fill_rgb(r, g, b);
    }

    fn stroke<S: BackendStyle>(&mut self, s: &S) {
        let c = s.color();
        let (r, g, b) = c.rgb;
        self.alpha(c.alpha);
        let [r, g, b] = rgb((r, g, b));
        self.content.set_stroke_rgb(r, g, b);
        self.content.set_line_width(s.stroke_width().max(1) as f32);
        self.content.set_line_cap(LineCapStyle::RoundCap);
        self.content.set_line_join(LineJoinStyle::RoundJoin);
    }

    /// Moves to the first point and draws lines through the rest; whether there was a point.
    fn trace<I: IntoIterator<Item = BackendCoord>>(&mut self, points: I) -> bool {
        let mut first = true;
        for (x, y) in points {
            if first {
                self.content.move_to(x as f32, y as f32);
                first = false;
            } else {
                self.content.line_to(x as f32, y as f32);
            }
        }
        !first
    }
}

type DrawErr = DrawingErrorKind<PdfDrawError>;

impl DrawingBackend for ChartBackend<'_> {
    type ErrorType = PdfDrawError;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawErr> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), DrawErr> {
        Ok(())
    }
    fn draw_pixel(&mut self, (x, y): BackendCoord, color: BackendColor) -> Result<(), DrawErr> {
        if color.alpha > 0.0 {
            self.fill(color);
            self.content.rect(x as f32, y as f32, 1.0, 1.0);
            self.content.fill_nonzero();
        }
        Ok(())
    }
    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Result<(), DrawErr> {
        if style.color().alpha > 0.0 {
            self.stroke(style);
            self.content.move_to(from.0 as f32, from.1 as f32);
            self.content.line_to(to.0 as f32, to.1 as f32);
            self.content.stroke();
        }
        Ok(())
    }
    fn draw_rect<S: BackendStyle>(&mut self, ul: BackendCoord, br: BackendCoord, style: &S, fill: bool) -> Result<(), DrawErr> {
        if style.color().alpha <= 0.0 {
            return Ok(());
        }
        let (x0, y0, x1, y1) = (ul.0.min(br.0) as f32, ul.1.min(br.1) as f32, ul.0.max(br.0) as f32, ul.1.max(br.1) as f32);
        if fill {
            self.fill(style.color());
            // plotters' rectangles include their last pixel.
            self.content.rect(x0, y0, x1 - x0 + 1.0, y1 - y0 + 1.0);
            self.content.fill_nonzero();
        } else {
            self.stroke(style);
            self.content.rect(x0, y0, x1 - x0, y1 - y0);
            self.content.stroke();
        }
        Ok(())
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, path: I, style: &S) -> Result<(), DrawErr> {
        if style.color().alpha <= 0.0 {
            return Ok(());
        }
        self.stroke(style);
        if self.trace(path) {
            self.content.stroke();
        }
        Ok(())
    }
    fn draw_circle<S: BackendStyle>(&mut self, center: BackendCoord, radius: u32, style: &S, fill: bool) -> Result<(), DrawErr> {
        if style.color().alpha <= 0.0 {
            return Ok(());
        }
        if fill {
            self.fill(style.color());
        } else {
            self.stroke(style);
        }
        // Four cubic arcs (the usual 0.5523 control distance).
        let (cx, cy, r) = (center.0 as f32, center.1 as f32, radius as f32);
        let k = 0.552_284_8 * r;
        let c = &mut *self.content;
        c.move_to(cx + r, cy);
        c.cubic_to(cx + r, cy + k, cx + k, cy + r, cx, cy + r);
        c.cubic_to(cx - k, cy + r, cx - r, cy + k, cx - r, cy);
        c.cubic_to(cx - r, cy - k, cx - k, cy - r, cx, cy - r);
        c.cubic_to(cx + k, cy - r, cx + r, cy - k, cx + r, cy);
        c.close_path();
        if fill {
            c.fill_nonzero();
        } else {
            c.stroke();
        }
        Ok(())
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, vert: I, style: &S) -> Result<(), DrawErr> {
        if style.color().alpha <= 0.0 {
            return Ok(());
        }
        self.fill(style.color());
        if self.trace(vert) {
            self.content.close_path();
            self.content.fill_nonzero();
        }
        Ok(())
    }
    fn blit_bitmap(&mut self, _pos: BackendCoord, _size: (u32, u32), _src: &[u8]) -> Result<(), DrawErr> {
        Err(DrawingErrorKind::DrawingError(PdfDrawError("a bitmap in a vector chart (draw heat maps as rectangles)".into())))
    }

    /// plotters' placement, as [`crate::plot::text::GlyphText`] draws it on bitmaps: the anchor
    /// from the layout box, the baseline half the scale below the box's top, then the rotation.
    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, pos: BackendCoord) -> Result<(), DrawErr> {
        let color = style.color();
        if color.alpha <= 0.0 || text.is_empty() {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style.layout_box(text).map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = ((max_x - min_x) as f32, (max_y - min_y) as f32);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Right => -width,
            HPos::Center => -width / 2.0,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let size = style.size() as f32;
        let (lx, ly) = (dx, dy + size / 2.0);
        // The rotation as plotters' FontTransform turns (x, y) on the screen (y down).
        let turn = |x: f32, y: f32| -> (f32, f32) {
            match style.transform() {
                FontTransform::None => (x, y),
                FontTransform::Rotate90 => (-y, x),
                FontTransform::Rotate180 => (-x, -y),
                FontTransform::Rotate270 => (y, -x),
            }
        };
        let (ox, oy) = turn(lx, ly);
        let (ax, ay) = turn(1.0, 0.0);
        let (ux, uy) = turn(0.0, -1.0);
        self.fill(color);
        let c = &mut *self.content;
        c.begin_text();
        c.set_font(Name(b"F"), FontUse::em_of_scale(size));
        c.set_text_matrix([ax, ay, ux, uy, pos.0 as f32 + ox, pos.1 as f32 + oy]);
        self.font.show(c, text);
        c.end_text();
        Ok(())
    }
}

/// What a design's pages show: the analysis (and a baseline's), the charts' figures and the 3D
/// view's PNG at [`PRINT_ISO_SIZE`] (`None`: renders were skipped).
pub struct DesignPages<'a> {
    pub main: &'a Analysis,
    pub baseline: Option<&'a Analysis>,
    pub charts: &'a [Figure],
    pub iso_png: Option<&'a [u8]>,
}

/// A page flow: a y cursor that starts a new page when a block does not fit (the car's pages,
/// [`crate::report::car`], add their own blocks to it).
pub(crate) struct Flow {
    pub(crate) y: f32,
}

impl Flow {
    pub(crate) fn need(&mut self, doc: &mut Doc, h: f32) {
        let (_, ph) = doc.paper().size();
        if self.y + h > ph - MARGIN {
            doc.page();
            self.y = MARGIN;
        }
    }
}

/// Adds a design's pages to `doc`: the title block and verdict, the targets, the key metrics at
/// droop, design and bump (and the rack's ends), the charts, then the 3D view, the hardpoints, the
/// loads' worst case and every input in brief. Blocks flow onto new pages as the paper needs.
pub fn design_pages(doc: &mut Doc, d: &DesignPages) -> Result<(), String> {
    doc.page();
    let (pw, _) = doc.paper().size();
    let right = pw - MARGIN;
    let mut flow = Flow { y: MARGIN };
    title_block(doc, d, &mut flow, right);
    targets_table(doc, d.main, &mut flow, right);
    metrics_table(doc, d.main, d.baseline, &mut flow, right);

    // The charts, two a row.
    let gap = 12.0;
    let cw = (right - MARGIN - gap) / 2.0;
    let ch = (cw * 0.70).round();
    for (i, fig) in d.charts.iter().enumerate() {
        if i % 2 == 0 {
            flow.need(doc, ch + 6.0);
        }
        let x = MARGIN + (i % 2) as f32 * (cw + gap);
        doc.last_page().chart(fig, x, flow.y, cw, ch, ChartType::HANDOUT)?;
        if i % 2 == 1 || i + 1 == d.charts.len() {
            flow.y += ch + 6.0;
        }
    }

    // The 3D view, at 300 dpi.
    let (iw, ih) = (PRINT_ISO_SIZE.0 as f32 * 72.0 / PICTURE_DPI, PRINT_ISO_SIZE.1 as f32 * 72.0 / PICTURE_DPI);
    flow.need(doc, ih + 2.0 * ROW);
    heading(doc, &mut flow, "3D view (iso, design position)");
    match d.iso_png {
        Some(png) => {
            let x = MARGIN + ((right - MARGIN) - iw).max(0.0) / 2.0;
            doc.last_page().picture(png, x, flow.y, iw.min(right - MARGIN), ih * (iw.min(right - MARGIN) / iw))?;
            flow.y += ih + 8.0;
        }
        None => {
            let mut p = doc.last_page();
            p.rect(MARGIN, flow.y, right - MARGIN, 40.0, STRIPE);
            p.text("3D views not rendered (report made with --no-3d)", pw / 2.0, flow.y + 24.0, BODY, SUBTLE, Align::Center);
            flow.y += 48.0;
        }
    }

    hardpoints_table(doc, d.main, &mut flow, right);
    if !d.main.loads.is_empty() {
        loads_table(doc, d.main, &mut flow, right);
    }
    inputs_block(doc, d.main, &mut flow, right);
    Ok(())
}

fn heading(doc: &mut Doc, flow: &mut Flow, s: &str) {
    flow.need(doc, HEAD + 2.0 * ROW);
    doc.last_page().text(s, MARGIN, flow.y + HEAD, HEAD, TEXT, Align::Left);
    flow.y += HEAD + 6.0;
}

fn title_block(doc: &mut Doc, d: &DesignPages, flow: &mut Flow, right: f32) {
    let main = d.main;
    let id = &main.identity;
    let (met, total) = (main.targets_met(), main.targets.len());
    let (verdict, color) = match total {
        0 => ("no targets".to_string(), SUBTLE),
        _ if met == total => (format!("{met} of {total} targets met"), PASS),
        _ => (format!("{met} of {total} targets met"), FAIL),
    };
    let y = flow.y;
    let mut p = doc.last_page();
    let bw = 150.0;
    p.rect(right - bw, y, bw, 26.0, color);
    p.text(&verdict, right - bw / 2.0, y + 17.0, 11.0, WHITE, Align::Center);
    let name_w = right - bw - MARGIN - 10.0;
    p.text(&Page::fit(&id.name, 18.0, name_w), MARGIN, y + 16.0, 18.0, TEXT, Align::Left);
    let line = format!("{}  ·  {} axle  ·  wishbone {VERSION}", id.file, id.axle.as_str());
    p.text(&Page::fit(&line, BODY, name_w), MARGIN, y + 30.0, BODY, SUBTLE, Align::Left);
    p.text(&format!("sha256 {}", id.sha256), MARGIN, y + 41.0, SMALL, SUBTLE, Align::Left);
    let mut bottom = y + 46.0;
    if let Some(b) = d.baseline {
        let line = format!("baseline: {} ({}, sha256 {})", b.identity.name, b.identity.file, b.identity.sha256);
        p.text(&Page::fit(&line, SMALL, right - MARGIN), MARGIN, y + 52.0, SMALL, SUBTLE, Align::Left);
        bottom = y + 57.0;
    }
    p.rect(MARGIN, bottom, right - MARGIN, 1.0, RULE);
    flow.y = bottom + 8.0;
}

/// One row of the targets' table as the handout writes it: PASS/FAIL, what is measured and over
/// what, the value found and the range required.
pub fn target_rows(main: &Analysis) -> Vec<(bool, String, String, String)> {
    main.targets_failures_first()
        .into_iter()
        .map(|t| {
            let (label, unit) = (t.target.measure.label(), t.target.measure.unit());
            let value = if !t.min.is_finite() { "no value".to_string() } else { span(t.min, t.max, |v| fixed(v, unit)) };
            (t.pass, format!("{label} {}", t.target.scope.text()), value, format!("in {}", range_text(t)))
        })
        .collect()
}

fn targets_table(doc: &mut Doc, main: &Analysis, flow: &mut Flow, right: f32) {
    heading(doc, flow, "Targets");
    let rows = target_rows(main);
    if rows.is_empty() {
        doc.last_page().text("The design sets no targets.", MARGIN, flow.y + 8.0, BODY, SUBTLE, Align::Left);
        flow.y += ROW + 6.0;
        return;
    }
    let value_x = MARGIN + 330.0;
    for (pass, what, value, range) in rows {
        flow.need(doc, ROW);
        let y = flow.y;
        let (mark, color) = if pass { ("PASS", PASS) } else { ("FAIL", FAIL) };
        let mut p = doc.last_page();
        p.rect(MARGIN, y, 28.0, ROW - 1.5, color);
        p.text(mark, MARGIN + 14.0, y + 7.8, SMALL, WHITE, Align::Center);
        let value_w = Page::text_width(&value, BODY);
        p.text(&Page::fit(&what, BODY, value_x - value_w - MARGIN - 44.0), MARGIN + 34.0, y + 7.8, BODY, TEXT, Align::Left);
        p.text(&value, value_x, y + 7.8, BODY, color, Align::Right);
        p.text(&Page::fit(&range, SMALL, right - value_x - 8.0), value_x + 8.0, y + 7.8, SMALL, SUBTLE, Align::Left);
        flow.y += ROW;
    }
    flow.y += 6.0;
}

fn metrics_table(doc: &mut Doc, main: &Analysis, baseline: Option<&Analysis>, flow: &mut Flow, right: f32) {
    let (heads, rows) = super::sheet::metric_cells(main, baseline);
    if rows.is_empty() {
        return;
    }
    heading(doc, flow, "Key metrics");
    let step = if heads.len() == 3 { 80.0 } else { 56.0 };
    let col = |i: usize| right - step * (heads.len() - 1 - i) as f32;
    flow.need(doc, 2.0 * ROW);
    {
        let y = flow.y;
        let mut p = doc.last_page();
        for (i, h) in heads.iter().enumerate() {
            p.text(h, col(i), y + 7.8, SMALL, SUBTLE, Align::Right);
        }
    }
    flow.y += ROW;
    for (i, (label, cells)) in rows.iter().enumerate() {
        flow.need(doc, ROW);
        let y = flow.y;
        let mut p = doc.last_page();
        if i % 2 == 0 {
            p.rect(MARGIN - 2.0, y, right - MARGIN + 4.0, ROW, STRIPE);
        }
        p.text(&Page::fit(label, BODY, col(0) - step - MARGIN), MARGIN, y + 7.8, BODY, TEXT, Align::Left);
        for (c, s) in cells.iter().enumerate() {
            p.text(s, col(c), y + 7.8, BODY, TEXT, Align::Right);
        }
        flow.y += ROW;
    }
    flow.y += 8.0;
}

/// The hardpoints in two halves side by side (name, x, y, z).
fn hardpoints_table(doc: &mut Doc, main: &Analysis, flow: &mut Flow, right: f32) {
    let half = main.hardpoints.len().div_ceil(2);
    flow.need(doc, HEAD + (half as f32 + 2.0) * ROW);
    heading(doc, flow, "Hardpoints (mm, vehicle axes)");
    let hw = (right - MARGIN) / 2.0;
    let xs = |ox: f32| [ox + 160.0, ox + 205.0, ox + 250.0];
    {
        let y = flow.y;
        let mut p = doc.last_page();
        for ox in [MARGIN, MARGIN + hw] {
            for (x, h) in xs(ox).iter().zip(["x", "y", "z"]) {
                p.text(h, *x, y + 7.8, SMALL, SUBTLE, Align::Right);
            }
        }
    }
    flow.y += ROW;
    let mut p = doc.last_page();
    for (i, (name, pt)) in main.hardpoints.iter().enumerate() {
        let (ox, row) = if i < half { (MARGIN, i) } else { (MARGIN + hw, i - half) };
        let y = flow.y + row as f32 * ROW;
        if row % 2 == 0 {
            p.rect(ox - 2.0, y, hw - 6.0, ROW, STRIPE);
        }
        p.text(name, ox, y + 7.8, BODY, TEXT, Align::Left);
        for (x, v) in xs(ox).iter().zip([pt.x, pt.y, pt.z]) {
            p.text(&display(v), *x, y + 7.8, BODY, TEXT, Align::Right);
        }
    }
    flow.y += half as f32 * ROW + 8.0;
}

fn loads_table(doc: &mut Doc, main: &Analysis, flow: &mut Flow, right: f32) {
    use super::loads::{member_label, newtons, worst_members, worst_pickups};
    heading(doc, flow, "Loads: worst over every case (N; tension +, compression −)");
    let cases: Vec<&str> = main.loads.iter().map(|c| c.case.as_str()).collect();
    let line = format!("cases: {}", cases.join(", "));
    doc.last_page().text(&Page::fit(&line, SMALL, right - MARGIN), MARGIN, flow.y + 7.8, SMALL, SUBTLE, Align::Left);
    flow.y += ROW;
    let cell = |v: &Option<(f64, String)>| v.as_ref().map_or("—".to_string(), |(f, c)| format!("{} {c}", newtons(*f)));
    let (c1, c2, c3) = (MARGIN + 250.0, MARGIN + 340.0, right);
    flow.need(doc, 2.0 * ROW);
    {
        let y = flow.y;
        let mut p = doc.last_page();
        p.text("largest tension", c1, y + 7.8, SMALL, SUBTLE, Align::Right);
        p.text("largest compression", c2, y + 7.8, SMALL, SUBTLE, Align::Right);
        p.text("largest force at the chassis", c3, y + 7.8, SMALL, SUBTLE, Align::Right);
    }
    flow.y += ROW;
    let members = worst_members(&main.loads);
    let pickups = worst_pickups(&main.loads);
    for i in 0..members.len().max(pickups.len()) {
        flow.need(doc, ROW);
        let y = flow.y;
        let mut p = doc.last_page();
        if i % 2 == 0 {
            p.rect(MARGIN - 2.0, y, right - MARGIN + 4.0, ROW, STRIPE);
        }
        if let Some(w) = members.get(i) {
            p.text(member_label(w.name), MARGIN, y + 7.8, BODY, TEXT, Align::Left);
            p.text(&Page::fit(&cell(&w.tension), BODY, 90.0), c1, y + 7.8, BODY, TEXT, Align::Right);
            p.text(&Page::fit(&cell(&w.compression), BODY, 85.0), c2, y + 7.8, BODY, TEXT, Align::Right);
        }
        if let Some((name, f, case)) = pickups.get(i) {
            let value = format!("{} {case}", newtons(*f));
            p.text(name, c2 + 20.0, y + 7.8, BODY, TEXT, Align::Left);
            p.text(&Page::fit(&value, BODY, c3 - c2 - 20.0 - Page::text_width(name, BODY) - 6.0), c3, y + 7.8, BODY, TEXT, Align::Right);
        }
        flow.y += ROW;
    }
    flow.y += 8.0;
}

fn inputs_block(doc: &mut Doc, main: &Analysis, flow: &mut Flow, right: f32) {
    heading(doc, flow, "Inputs: every other value the design file gave (mm, deg; each with its line in index.html)");
    // The hardpoints' lines are the table above.
    let is_hardpoint = |l: &str| l.split_once(' ').is_some_and(|(name, _)| main.hardpoints.iter().any(|(h, _)| *h == name));
    let lines: Vec<String> = super::inputs::brief(&main.inputs).into_iter().filter(|l| !is_hardpoint(l)).collect();
    let width = (right - MARGIN) / 2.0;
    let per_column = lines.len().div_ceil(2).max(1);
    let line_h = 9.5;
    // The two columns flow together: a page holds as many rows of both as fit.
    let mut row = 0;
    while row < per_column {
        flow.need(doc, line_h);
        let (_, ph) = doc.paper().size();
        let fits = (((ph - MARGIN - flow.y) / line_h).floor() as usize).max(1).min(per_column - row);
        let mut p = doc.last_page();
        for col in 0..2 {
            for r in row..row + fits {
                if let Some(line) = lines.get(col * per_column + r) {
                    let y = flow.y + (r - row) as f32 * line_h + 7.0;
                    p.text(&Page::fit(line, SMALL, width - 8.0), MARGIN + col as f32 * width, y, SMALL, TEXT, Align::Left);
                }
            }
        }
        flow.y += fits as f32 * line_h;
        row += fits;
    }
    flow.y += 6.0;
}

/// `report.pdf` of one design: [`design_pages`] on `paper`, with the design's metadata.
pub fn design_pdf(paper: Paper, d: &DesignPages) -> Result<Vec<u8>, ReportError> {
    let err = |message: String| ReportError::Encode { what: "report.pdf".into(), message };
    let mut doc = Doc::new(paper);
    design_pages(&mut doc, d).map_err(err)?;
    let id = &d.main.identity;
    let mut keywords = format!("sha256 {}", id.sha256);
    if let Some(b) = d.baseline {
        keywords.push_str(&format!("; baseline {} sha256 {}", b.identity.file, b.identity.sha256));
    }
    let title = format!("{}: wishbone design report", id.name);
    doc.finish(&Meta { title: &title, subject: &id.file, keywords: &keywords }).map_err(err)
}
