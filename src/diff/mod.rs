//! `wishbone diff EXPECTED_DIR ACTUAL_DIR -o OUT`: image regression over two folders of pictures.
//! (A module of its own, not under `picture`: it writes the report's JUnit and Markdown escapes,
//! and `report` uses `picture`.)
//!
//! Every PNG in either folder (recursively, links followed) is matched with the one at the same
//! relative path in the other and judged: **changed** (both there, outside the tolerance or of
//! different sizes), **new** (only in ACTUAL), **deleted** (only in EXPECTED) or **passed**. Two
//! files with the same bytes pass unread; two whose decoded pixels are equal pass without the
//! metric (a re-encoded picture); the others go to the metric ([`crate::picture::diff`]: FLIP over the
//! differing tiles only, or the pixel count). Pairs are judged in parallel (rayon), each pair's two
//! pictures decoded at once.
//!
//! What is written ([`write`], one folder whole or not at all, [`crate::output::write_folder`]):
//! `index.html` (the page: changed first, then new, deleted and passed, each failing one with its
//! pictures and figures; no script, no network: its pictures are files beside it under `images/`),
//! `junit.xml` (a test case a picture, a failing one with its figures in the message) and
//! `summary.md` (for a CI job summary). The same folders give the same bytes.
//!
//! Bad input (a folder that cannot be read, a link loop, a file named `.png` that is not one, a
//! picture larger than the decoder takes) is an error naming the file; a picture that fits the
//! decoder but not this machine's memory is [`FolderError::Memory`].

use crate::output::{self, Inputs, OutputError};
use crate::picture::diff::{self, PixelTolerance, Tolerance};
use image::RgbaImage;
use minijinja::Environment;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How the pairs are judged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Metric {
    Flip(Tolerance),
    Pixel(PixelTolerance),
}

impl Metric {
    fn name(&self) -> &'static str {
        match self {
            Metric::Flip(_) => "FLIP",
            Metric::Pixel(_) => "pixel",
        }
    }

    fn tolerance(&self) -> String {
        match self {
            Metric::Flip(t) => t.to_string(),
            Metric::Pixel(t) => format!("{}/{}", t.pixel_threshold, t.max_differing),
        }
    }

    fn bytes_per_pixel(&self) -> u64 {
        match self {
            Metric::Flip(_) => diff::FLIP_BYTES_PER_PIXEL,
            Metric::Pixel(_) => diff::PIXEL_BYTES_PER_PIXEL,
        }
    }
}

/// What became of one picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    Changed,
    New,
    Deleted,
    Passed,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Changed => "changed",
            Verdict::New => "new",
            Verdict::Deleted => "deleted",
            Verdict::Passed => "passed",
        }
    }

    pub fn fails(self) -> bool {
        self != Verdict::Passed
    }
}

/// One picture's result.
#[derive(Debug, Clone)]
pub struct Item {
    /// Its path relative to the folders.
    pub rel: PathBuf,
    /// The same, `/`-separated, for people (lossy where the name is not UTF-8).
    pub name: String,
    pub verdict: Verdict,
    /// What was found, one line.
    pub figures: String,
    /// Width and height of the expected and of the actual picture, where there is one.
    pub expected_size: Option<(u32, u32)>,
    pub actual_size: Option<(u32, u32)>,
    /// The files' bytes, kept for the page where the picture fails.
    pub expected_png: Option<Vec<u8>>,
    pub actual_png: Option<Vec<u8>>,
    /// The difference picture (FLIP's error map or the pixel map), PNG, for a changed pair of one size.
    pub diff_png: Option<Vec<u8>>,
}

/// Both folders' verdicts, failing ones first (changed, new, deleted), then passed, each by path.
#[derive(Debug, Clone)]
pub struct FolderDiff {
    pub expected: PathBuf,
    pub actual: PathBuf,
    pub metric: Metric,
    pub items: Vec<Item>,
    /// Files in either folder that are not pictures (not `.png`), left alone.
    pub ignored: usize,
}

impl FolderDiff {
    pub fn count(&self, v: Verdict) -> usize {
        self.items.iter().filter(|i| i.verdict == v).count()
    }

    pub fn failures(&self) -> usize {
        self.items.iter().filter(|i| i.verdict.fails()).count()
    }
}

/// Why the folders could not be compared.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    /// A folder, a link or a picture that is bad input (exit 2).
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
    /// A picture too large for this machine's memory (exit 3).
    #[error("{}: {error}", path.display())]
    Memory { path: PathBuf, error: crate::memory::MemoryError },
}

impl FolderError {
    pub fn exit_code(&self) -> u8 {
        match self {
            FolderError::Input { .. } => 2,
            FolderError::Memory { .. } => 3,
        }
    }
}

fn input_error(path: &Path, message: impl std::fmt::Display) -> FolderError {
    FolderError::Input { path: path.to_path_buf(), message: message.to_string() }
}

/// Whether `path` names a picture this command compares (`.png`, any case).
fn is_picture(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

/// The pictures under `root` by relative path, and the number of other files. Links are followed;
/// a link back to a folder above it is an error naming it (walkdir's loop check).
fn pictures(root: &Path) -> Result<(BTreeMap<PathBuf, PathBuf>, usize), FolderError> {
    let mut found = BTreeMap::new();
    let mut ignored = 0;
    for entry in walkdir::WalkDir::new(root).follow_links(true).sort_by_file_name() {
        let entry = entry.map_err(|e| {
            let path = e.path().unwrap_or(root).to_path_buf();
            let message = match (e.loop_ancestor(), e.io_error()) {
                (Some(a), _) => format!("a link loop: it leads back to {}", a.display()),
                (None, Some(io)) if io.kind() == std::io::ErrorKind::NotFound => "a link to nothing (or the file went away)".to_string(),
                (None, Some(io)) => format!("cannot be read: {io}"),
                (None, None) => e.to_string(),
            };
            FolderError::Input { path, message }
        })?;
        if entry.file_type().is_dir() {
            continue;
        }
        if entry.file_type().is_file() && is_picture(entry.path()) {
            let rel = entry.path().strip_prefix(root).unwrap_or(entry.path()).to_path_buf();
            found.insert(rel, entry.path().to_path_buf());
        } else {
            ignored += 1;
        }
    }
    Ok((found, ignored))
}

/// The most pixels a picture may have: what the PNG decoder allocates at most (image's default
/// limit, 512 MiB of RGBA).
const MAX_PIXELS: u64 = (512 << 20) / 4;

/// The largest PNG file read.
const MAX_FILE_BYTES: u64 = 1 << 30;

/// A picture's size from its header, checked against the decoder's limit and the memory its
/// comparison takes, before anything is decoded (issue 27); then its bytes.
fn open(path: &Path, metric: &Metric) -> Result<((u32, u32), Vec<u8>), FolderError> {
    let (w, h) = image::image_dimensions(path).map_err(|e| input_error(path, format!("not a PNG picture: {e}")))?;
    let pixels = w as u64 * h as u64;
    if pixels > MAX_PIXELS {
        return Err(input_error(path, format!("{w}×{h} pixels is more than a picture may have here ({MAX_PIXELS} pixels)")));
    }
    crate::memory::check(pixels.saturating_mul(metric.bytes_per_pixel()), || {
        format!("comparing {w}×{h} pictures with {}", if metric.name() == "FLIP" { "FLIP" } else { "the pixel metric" })
    })
    .map_err(|error| FolderError::Memory { path: path.to_path_buf(), error })?;
    // The file itself is read whole: bounded too (a small header can front a huge file).
    let len = std::fs::metadata(path).map_err(|e| input_error(path, format!("cannot be read: {e}")))?.len();
    if len > MAX_FILE_BYTES {
        return Err(input_error(path, format!("a file of {} MiB is more than a picture may be here (1 GiB)", len >> 20)));
    }
    let bytes = std::fs::read(path).map_err(|e| input_error(path, format!("cannot be read: {e}")))?;
    Ok(((w, h), bytes))
}

fn decode(path: &Path, bytes: &[u8]) -> Result<RgbaImage, FolderError> {
    image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map(|i| i.to_rgba8())
        .map_err(|e| input_error(path, format!("not a readable PNG picture: {e}")))
}

fn size_text((w, h): (u32, u32)) -> String {
    format!("{w}×{h}")
}

/// Judges one relative path.
fn judge(rel: &Path, expected: Option<&Path>, actual: Option<&Path>, other: (&Path, &Path), metric: &Metric) -> Result<Item, FolderError> {
    let name = rel.to_string_lossy().into_owned();
    let mut item = Item {
        rel: rel.to_path_buf(),
        name,
        verdict: Verdict::Passed,
        figures: String::new(),
        expected_size: None,
        actual_size: None,
        expected_png: None,
        actual_png: None,
        diff_png: None,
    };
    // The same path as a folder on the other side (a file in one, a folder in the other).
    let folder_there = |root: &Path, side: &str| {
        if root.join(rel).is_dir() {
            format!("; {side} has a folder at this path")
        } else {
            String::new()
        }
    };
    match (expected, actual) {
        (Some(e), None) => {
            let (size, bytes) = open(e, metric)?;
            item.verdict = Verdict::Deleted;
            item.figures = format!("only in EXPECTED ({}){}", size_text(size), folder_there(other.1, "ACTUAL"));
            item.expected_size = Some(size);
            item.expected_png = Some(bytes);
        }
        (None, Some(a)) => {
            let (size, bytes) = open(a, metric)?;
            item.verdict = Verdict::New;
            item.figures = format!("only in ACTUAL ({}){}", size_text(size), folder_there(other.0, "EXPECTED"));
            item.actual_size = Some(size);
            item.actual_png = Some(bytes);
        }
        (Some(e), Some(a)) => {
            let (opened_e, opened_a) = rayon::join(|| open(e, metric), || open(a, metric));
            let ((es, eb), (as_, ab)) = (opened_e?, opened_a?);
            item.expected_size = Some(es);
            item.actual_size = Some(as_);
            if eb == ab {
                item.figures = "the same file".into();
                return Ok(item);
            }
            let (ei, ai) = rayon::join(|| decode(e, &eb), || decode(a, &ab));
            let (ei, ai) = (ei?, ai?);
            let keep = |item: &mut Item, eb: Vec<u8>, ab: Vec<u8>| {
                item.verdict = Verdict::Changed;
                item.expected_png = Some(eb);
                item.actual_png = Some(ab);
            };
            if es != as_ {
                item.figures = format!("the sizes differ: expected {}, actual {}", size_text(es), size_text(as_));
                keep(&mut item, eb, ab);
                return Ok(item);
            }
            if ei.as_raw() == ai.as_raw() {
                item.figures = format!("the same pixels in another file ({})", size_text(es));
                return Ok(item);
            }
            let mismatch = |err: diff::SizeMismatch| input_error(a, err);
            let (within, figures, map) = match metric {
                Metric::Flip(t) => {
                    let (c, map) = diff::compare(&ei, &ai, t).map_err(mismatch)?;
                    (c.within, c.summary(t), if c.within { None } else { Some(map.to_image()) })
                }
                Metric::Pixel(t) => {
                    let c = diff::compare_pixels(&ei, &ai, t).map_err(mismatch)?;
                    let img = if c.within { None } else { Some(diff::pixel_diff_image(&ei, &ai, t).map_err(mismatch)?) };
                    (c.within, c.summary(t), img)
                }
            };
            item.figures = figures;
            if !within {
                keep(&mut item, eb, ab);
                if let Some(img) = map {
                    let png = crate::picture::encode_png(&crate::picture::into_rgb(img)).map_err(|err| input_error(a, err))?;
                    item.diff_png = Some(png);
                }
            }
        }
        (None, None) => unreachable!("a path comes from one of the folders"),
    }
    Ok(item)
}

/// Compares the folders `expected` and `actual` under `metric`.
pub fn compare(expected: &Path, actual: &Path, metric: Metric) -> Result<FolderDiff, FolderError> {
    for root in [expected, actual] {
        if !root.is_dir() {
            return Err(input_error(root, "is not a folder"));
        }
    }
    let (e, a) = rayon::join(|| pictures(expected), || pictures(actual));
    let ((e, ei), (a, ai)) = (e?, a?);
    let mut paths: Vec<&PathBuf> = e.keys().chain(a.keys()).collect();
    paths.sort();
    paths.dedup();
    let judged: Vec<Result<Item, FolderError>> = paths
        .par_iter()
        .map(|rel| judge(rel, e.get(*rel).map(PathBuf::as_path), a.get(*rel).map(PathBuf::as_path), (expected, actual), &metric))
        .collect();
    // The first error by path: the same folders give the same message.
    let mut items = judged.into_iter().collect::<Result<Vec<_>, _>>()?;
    items.sort_by(|x, y| (x.verdict, &x.rel).cmp(&(y.verdict, &y.rel)));
    Ok(FolderDiff { expected: expected.to_path_buf(), actual: actual.to_path_buf(), metric, items, ignored: ei + ai })
}

// ---------------------------------------------------------------------------------------------
// What is written
// ---------------------------------------------------------------------------------------------

const TEMPLATE: &str = include_str!("folder-diff.html");

#[derive(Serialize)]
struct Page {
    version: &'static str,
    expected: String,
    actual: String,
    metric: &'static str,
    tolerance: String,
    pass: bool,
    headline: String,
    counts: Vec<Count>,
    ignored: usize,
    failing: Vec<Row>,
    passed: Vec<Row>,
}

#[derive(Serialize)]
struct Count {
    verdict: Verdict,
    n: usize,
}

#[derive(Serialize)]
struct Row {
    /// A number for the element ids (the toggles).
    id: usize,
    name: String,
    verdict: Verdict,
    figures: String,
    expected: Option<Picture>,
    actual: Option<Picture>,
    diff: Option<Picture>,
}

#[derive(Serialize)]
struct Picture {
    src: String,
    width: u32,
    height: u32,
}

/// The folder's files for the failing item at `index` (0-based, in page order).
fn picture_dir(index: usize) -> String {
    format!("images/{:04}", index + 1)
}

/// One line: `3 of 12 pictures fail (1 changed, 1 new, 1 deleted)` or `all 12 pictures pass`.
pub fn headline(d: &FolderDiff) -> String {
    let n = d.items.len();
    let plural = |k: usize| if k == 1 { "picture" } else { "pictures" };
    if d.failures() == 0 {
        return if n == 1 { "the 1 picture passes".into() } else { format!("all {n} {} pass", plural(n)) };
    }
    format!(
        "{} of {n} {} {} ({} changed, {} new, {} deleted)",
        d.failures(),
        plural(n),
        if d.failures() == 1 { "fails" } else { "fail" },
        d.count(Verdict::Changed),
        d.count(Verdict::New),
        d.count(Verdict::Deleted)
    )
}

/// `index.html`.
pub fn page(d: &FolderDiff) -> Result<String, minijinja::Error> {
    let pic = |index: usize, file: &str, size: Option<(u32, u32)>| {
        size.map(|(width, height)| Picture { src: format!("{}/{file}", picture_dir(index)), width, height })
    };
    let mut failing = Vec::new();
    let mut passed = Vec::new();
    for (index, i) in d.items.iter().enumerate() {
        let row = Row {
            id: index + 1,
            name: i.name.clone(),
            verdict: i.verdict,
            figures: i.figures.clone(),
            expected: i.expected_png.as_ref().and_then(|_| pic(index, "expected.png", i.expected_size)),
            actual: i.actual_png.as_ref().and_then(|_| pic(index, "actual.png", i.actual_size)),
            diff: i.diff_png.as_ref().and_then(|_| pic(index, "diff.png", i.actual_size)),
        };
        if i.verdict.fails() {
            failing.push(row);
        } else {
            passed.push(row);
        }
    }
    let page = Page {
        version: crate::VERSION,
        expected: d.expected.display().to_string(),
        actual: d.actual.display().to_string(),
        metric: d.metric.name(),
        tolerance: d.metric.tolerance(),
        pass: d.failures() == 0,
        headline: headline(d),
        counts: [Verdict::Changed, Verdict::New, Verdict::Deleted, Verdict::Passed]
            .into_iter()
            .map(|verdict| Count { verdict, n: d.count(verdict) })
            .collect(),
        ignored: d.ignored,
        failing,
        passed,
    };
    let mut env = Environment::new();
    env.add_template("folder-diff.html", TEMPLATE)?;
    env.get_template("folder-diff.html")?.render(&page)
}

/// `junit.xml`: one test case a picture, in page order; a changed, new or deleted one fails with
/// its figures in the message. No times or host names.
pub fn junit(d: &FolderDiff) -> String {
    use crate::report::junit::escape;
    let (tests, failures) = (d.items.len(), d.failures());
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(x, "<testsuites name=\"wishbone diff\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">");
    let _ = writeln!(
        x,
        "  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">",
        escape(&format!("{} against {}", d.actual.display(), d.expected.display()))
    );
    x.push_str("    <properties>\n");
    for (k, v) in [
        ("expected", d.expected.display().to_string()),
        ("actual", d.actual.display().to_string()),
        ("metric", d.metric.name().to_string()),
        ("tolerance", d.metric.tolerance()),
        ("wishbone_version", crate::VERSION.to_string()),
    ] {
        let _ = writeln!(x, "      <property name=\"{k}\" value=\"{}\"/>", escape(&v));
    }
    x.push_str("    </properties>\n");
    for i in &d.items {
        let _ = writeln!(x, "    <testcase name=\"{}\" classname=\"wishbone.diff\">", escape(&i.name));
        if i.verdict.fails() {
            let _ = writeln!(
                x,
                "      <failure message=\"{}\" type=\"{}\"/>",
                escape(&format!("{} {}: {}", i.name, i.verdict.as_str(), i.figures)),
                i.verdict.as_str()
            );
        }
        let _ = writeln!(x, "      <system-out>{}: {}</system-out>", i.verdict.as_str(), escape(&i.figures));
        x.push_str("    </testcase>\n");
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

/// `summary.md`: the headline and a table of the failing pictures, for a CI job summary.
pub fn summary(d: &FolderDiff) -> String {
    use crate::report::markdown::escape;
    let code = |p: &Path| format!("`{}`", p.display().to_string().replace('`', "'"));
    let mut m = format!("# wishbone diff: {}\n\n", escape(&headline(d)));
    let _ = writeln!(
        m,
        "{} against {}, metric {} (tolerance `{}`): {} changed, {} new, {} deleted, {} passed.",
        code(&d.actual),
        code(&d.expected),
        d.metric.name(),
        d.metric.tolerance(),
        d.count(Verdict::Changed),
        d.count(Verdict::New),
        d.count(Verdict::Deleted),
        d.count(Verdict::Passed)
    );
    if d.failures() > 0 {
        m.push_str("\n| Picture | Verdict | Figures |\n|---|---|---|\n");
        for i in d.items.iter().filter(|i| i.verdict.fails()) {
            let _ = writeln!(m, "| {} | {} | {} |", escape(&i.name), i.verdict.as_str(), escape(&i.figures));
        }
    }
    if d.ignored > 0 {
        let files = if d.ignored == 1 { "file" } else { "files" };
        let _ = writeln!(m, "\n{} other {files} (not `.png`) left alone.", d.ignored);
    }
    m.push_str("\nThe pictures of every failing one are in the folder's `index.html`.\n");
    m
}

/// Writes the folder `out` (whole or not at all): `index.html`, `junit.xml`, `summary.md` and each
/// failing picture's files under `images/NNNN/` (`expected.png`, `actual.png`, `diff.png`).
pub fn write(out: &Path, d: &FolderDiff) -> Result<(), OutputError> {
    let encode = |e: minijinja::Error| OutputError::Unusable { output: out.join("index.html"), message: format!("{e:#}") };
    let html = page(d).map_err(encode)?;
    let (xml, md) = (junit(d), summary(d));
    let mut files: Vec<(String, &[u8])> =
        vec![("index.html".into(), html.as_bytes()), ("junit.xml".into(), xml.as_bytes()), ("summary.md".into(), md.as_bytes())];
    for (index, i) in d.items.iter().enumerate() {
        for (file, bytes) in [("expected.png", &i.expected_png), ("actual.png", &i.actual_png), ("diff.png", &i.diff_png)] {
            if let Some(b) = bytes {
                files.push((format!("{}/{file}", picture_dir(index)), b.as_slice()));
            }
        }
    }
    output::write_folder(out, &Inputs::new([&d.expected, &d.actual]), files.iter().map(|(n, b)| Ok((n.as_str(), *b))))
}

/// `--update`: makes EXPECTED what ACTUAL is for every failing picture (a changed or new one copied
/// over, a deleted one removed), each file written whole. Returns how many were updated. Refused
/// (nothing changed) where a new picture's path is a folder, or under a file, in EXPECTED.
pub fn update(d: &FolderDiff) -> Result<usize, FolderError> {
    let failing: Vec<&Item> = d.items.iter().filter(|i| i.verdict.fails()).collect();
    for i in &failing {
        let target = d.expected.join(&i.rel);
        if i.verdict == Verdict::New && target.is_dir() {
            return Err(input_error(&target, "--update cannot copy ACTUAL's picture here: EXPECTED has a folder at this path"));
        }
        if let Some(blocked) =
            target.ancestors().skip(1).take_while(|p| p.starts_with(&d.expected) && *p != d.expected).find(|p| p.is_file())
        {
            return Err(input_error(blocked, format!("--update cannot create {}: this is a file in EXPECTED", target.display())));
        }
    }
    let fail = |path: &Path, e: &dyn std::fmt::Display| input_error(path, format!("--update: {e}"));
    for i in &failing {
        let target = d.expected.join(&i.rel);
        match i.verdict {
            Verdict::Deleted => std::fs::remove_file(&target).map_err(|e| fail(&target, &e))?,
            _ => {
                if let Some(parent) = target.parent() {
                    std::fs::create_dir_all(parent).map_err(|e| fail(parent, &e))?;
                }
                let bytes = i.actual_png.as_deref().unwrap_or_default();
                output::write_bytes_atomic(&target, bytes).map_err(|e| fail(&target, &e))?;
            }
        }
    }
    Ok(failing.len())
}
