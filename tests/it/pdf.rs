//! `report.pdf` (issue 26) read back by real readers: poppler's `pdfinfo`, `pdffonts` and
//! `pdftotext`, and `qpdf --check` (Debian: poppler-utils, qpdf; `.ci/run` installs them). The
//! page count and size, the metadata, the embedded font, the design's name, every target and the
//! key values as text, every text size at least 7 pt, byte-identical reruns; and `report.png`'s
//! stored resolution (pHYs: A4 at the sheet's pixel size).

use crate::support::{on_ci, root, skip, stderr};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wishbone::report::pdf::MIN_TEXT_PT;

fn report(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.arg("report").args(args).current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    c.output().expect("run wishbone")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs a reader; `None` (a visible skip, a failure under CI) when it is not installed.
fn reader(exe: &str, args: &[&str]) -> Option<Output> {
    match Command::new(exe).args(args).output() {
        Ok(o) => Some(o),
        Err(e) => {
            skip(&format!("{exe} is not installed ({e}; Debian: apt-get install poppler-utils qpdf)"));
            None
        }
    }
}

fn text_of(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A report of `design` in `dir` with `extra` flags; with the views when an adapter is there,
/// else with `--no-3d` (returns whether the views were drawn).
fn make(design: &str, dir: &Path, extra: &[&str]) -> bool {
    let mut args = vec![design, "--quiet", "-o", s(dir)];
    args.extend_from_slice(extra);
    let o = report(&args);
    if o.status.code() == Some(3) && !extra.contains(&"--no-3d") {
        assert!(!on_ci(), "no graphics adapter under CI: {}", stderr(&o));
        skip("no graphics adapter: report.pdf checked without its 3D view (Debian: apt-get install mesa-vulkan-drivers)");
        args.push("--no-3d");
        let o = report(&args);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
        return false;
    }
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    true
}

/// pdfinfo's `Key: value` lines.
fn info(pdf: &Path) -> Option<Vec<(String, String)>> {
    let o = reader("pdfinfo", &[s(pdf)])?;
    assert!(o.status.success(), "pdfinfo rejects {}: {}", pdf.display(), stderr(&o));
    Some(text_of(&o).lines().filter_map(|l| l.split_once(':')).map(|(k, v)| (k.trim().to_string(), v.trim().to_string())).collect())
}

fn get<'a>(info: &'a [(String, String)], key: &str) -> &'a str {
    info.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str()).unwrap_or_else(|| panic!("pdfinfo has no {key}: {info:?}"))
}

fn analysis(file: &str) -> wishbone::report::Analysis {
    let (design, corner) = crate::support::load(&root().join(file));
    let travel = wishbone::sweep::Sweep::travel(&corner, &design).unwrap();
    let rack = wishbone::sweep::Sweep::rack(&corner, &design).transpose().unwrap();
    wishbone::report::analyse(&design, &corner, &travel, rack.as_ref()).unwrap()
}

/// Collapses runs of white space (pdftotext lays words out with the page's gaps).
fn words(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn report_pdf_is_read_back_by_poppler_and_qpdf() {
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("fsae-front");
    let with_views = make("designs/fsae-front.yaml", &dir, &[]);
    let pdf = dir.join("report.pdf");
    assert!(pdf.is_file(), "no report.pdf");

    let Some(check) = reader("qpdf", &["--check", s(&pdf)]) else { return };
    assert!(check.status.success(), "qpdf --check: {}{}", text_of(&check), stderr(&check));
    assert!(!text_of(&check).contains("WARNING"), "qpdf warns: {}", text_of(&check));

    let Some(info) = info(&pdf) else { return };
    let a = analysis("designs/fsae-front.yaml");
    let pages: usize = get(&info, "Pages").parse().unwrap();
    assert!((2..=4).contains(&pages), "{pages} pages");
    assert!(get(&info, "Page size").starts_with("595.276 x 841.89 pts (A4)"), "{info:?}");
    assert!(get(&info, "Title").contains(&a.identity.name), "{info:?}");
    assert_eq!(get(&info, "Subject"), "designs/fsae-front.yaml");
    assert!(get(&info, "Keywords").contains(&a.identity.sha256), "{info:?}");
    assert_eq!(get(&info, "Producer"), format!("wishbone {}", wishbone::VERSION));
    // No dates: the same inputs give the same bytes.
    assert!(!info.iter().any(|(k, _)| k == "CreationDate" || k == "ModDate"), "{info:?}");

    // Every font embedded (and a subset).
    let Some(fonts) = reader("pdffonts", &[s(&pdf)]) else { return };
    let fonts = text_of(&fonts);
    let rows: Vec<&str> = fonts.lines().skip(2).collect();
    assert!(!rows.is_empty(), "no fonts: {fonts}");
    for row in &rows {
        let cols: Vec<&str> = row.split_whitespace().collect();
        // name type [type…] encoding emb sub uni object ID
        let n = cols.len();
        assert_eq!(&cols[n - 5..n - 2], ["yes", "yes", "yes"], "a font not embedded, subset and mapped to Unicode: {row}");
        assert!(cols[0].ends_with("+DejaVuSans"), "{row}");
    }

    // The text, as a reader extracts it (selectable and searchable).
    let Some(text) = reader("pdftotext", &["-layout", s(&pdf), "-"]) else { return };
    let text = words(&text_of(&text));
    assert!(text.contains(&a.identity.name), "the design's name: {text}");
    assert!(text.contains(&a.identity.sha256), "the design's SHA-256");
    assert!(text.contains(&format!("{} of {} targets met", a.targets_met(), a.targets.len())), "the verdict: {text}");
    let targets = wishbone::report::pdf::target_rows(&a);
    assert_eq!(targets.len(), a.targets.len());
    for (pass, what, value, range) in &targets {
        let row = words(&format!("{} {what} {value} {range}", if *pass { "PASS" } else { "FAIL" }));
        assert!(text.contains(&row), "the target row {row:?} is not in the text:\n{text}");
    }
    let (heads, rows) = wishbone::report::sheet::metric_cells(&a, None);
    assert!(text.contains(&words(&heads.join(" "))), "the key metrics' heads {heads:?}");
    assert!(rows.len() >= 10, "{} key metrics", rows.len());
    for (label, cells) in &rows {
        let row = words(&format!("{label} {}", cells.join(" ")));
        assert!(text.contains(&row), "the key-metric row {row:?} is not in the text:\n{text}");
    }
    for (name, _) in &a.hardpoints {
        assert!(text.contains(name), "the hardpoint {name}");
    }
    for heading in ["Targets", "Key metrics", "Hardpoints", "Inputs", "Loads"] {
        assert!(text.contains(heading), "{heading}");
    }
    // The charts' words are text too (vectors, not pictures): their titles and axis words.
    assert!(text.contains("Camber") && text.contains("Toe"), "the charts' text: {text}");

    let pictures = reader("pdfimages", &["-list", s(&pdf)]).map(|o| text_of(&o)).unwrap_or_default();
    if with_views {
        // One picture, the 3D view, at 300 dpi.
        let listed: Vec<&str> = pictures.lines().skip(2).collect();
        assert_eq!(listed.len(), 1, "{pictures}");
        let cols: Vec<&str> = listed[0].split_whitespace().collect();
        assert_eq!((cols[3], cols[4]), ("2180", "1680"), "{pictures}");
        assert_eq!((cols[12], cols[13]), ("300", "300"), "x-ppi, y-ppi: {pictures}");
    }
}

#[test]
fn report_pdf_on_letter_and_byte_identical_reruns() {
    let t = tempfile::tempdir().unwrap();
    let (one, two, a4) = (t.path().join("one"), t.path().join("two"), t.path().join("a4"));
    make("designs/road-front.yaml", &one, &["--no-3d", "--paper", "letter"]);
    make("designs/road-front.yaml", &two, &["--no-3d", "--paper", "letter"]);
    make("designs/road-front.yaml", &a4, &["--no-3d"]);
    let (b1, b2, b3) = (
        std::fs::read(one.join("report.pdf")).unwrap(),
        std::fs::read(two.join("report.pdf")).unwrap(),
        std::fs::read(a4.join("report.pdf")).unwrap(),
    );
    assert!(b1 == b2, "two runs gave different report.pdf bytes");
    assert!(b1 != b3, "--paper letter gave A4's bytes");
    let Some(info) = info(&one.join("report.pdf")) else { return };
    assert!(get(&info, "Page size").starts_with("612 x 792 pts (letter)"), "{info:?}");
    let Some(check) = reader("qpdf", &["--check", s(&one.join("report.pdf"))]) else { return };
    assert!(check.status.success(), "qpdf --check: {}", text_of(&check));
    // Bad --paper is a usage error.
    let o = report(&["designs/road-front.yaml", "--no-3d", "--paper", "a5", "-o", s(&t.path().join("x"))]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a4") && stderr(&o).contains("letter"), "{}", stderr(&o));
}

// --- text sizes, from the content streams -----------------------------------------------------

/// One token of a content stream.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Op(String),
    Other,
}

/// Tokenizes a (decompressed) content stream: numbers, operators, and names, strings and arrays
/// as [`Tok::Other`] (literal strings with their escapes and nested parentheses).
fn tokens(b: &[u8]) -> Vec<Tok> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        match c {
            b' ' | b'\n' | b'\r' | b'\t' | b'\x0c' | b'\0' => i += 1,
            b'%' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'(' => {
                let mut depth = 0;
                while i < b.len() {
                    match b[i] {
                        b'\\' => i += 1,
                        b'(' => depth += 1,
                        b')' => {
                            depth -= 1;
                            if depth == 0 {
                                i += 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
                out.push(Tok::Other);
            }
            b'<' => {
                while i < b.len() && b[i] != b'>' {
                    i += 1;
                }
                i += 1;
                out.push(Tok::Other);
            }
            b'[' | b']' => {
                i += 1;
                out.push(Tok::Other);
            }
            b'/' => {
                i += 1;
                while i < b.len() && !b" \n\r\t/[]()<>".contains(&b[i]) {
                    i += 1;
                }
                out.push(Tok::Other);
            }
            _ => {
                let start = i;
                while i < b.len() && !b" \n\r\t/[]()<>%".contains(&b[i]) {
                    i += 1;
                }
                let w = std::str::from_utf8(&b[start..i]).unwrap_or("?");
                out.push(w.parse::<f64>().map(Tok::Num).unwrap_or_else(|_| Tok::Op(w.to_string())));
            }
        }
    }
    out
}

type M = [f64; 6];

fn mul(a: &M, b: &M) -> M {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
        a[4] * b[0] + a[5] * b[2] + b[4],
        a[4] * b[1] + a[5] * b[3] + b[5],
    ]
}

/// The size on paper (pt, an em) of every text shown in `content`: `Tf`'s size through the text
/// matrix and the current transformation (`q`, `Q`, `cm`, `BT`, `Tm`).
fn text_sizes(content: &[u8]) -> Vec<f64> {
    const I: M = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
    let (mut ctm, mut stack, mut tm, mut size) = (I, Vec::new(), I, 0.0);
    let mut args: Vec<f64> = Vec::new();
    let mut out = Vec::new();
    for t in tokens(content) {
        match t {
            Tok::Num(v) => args.push(v),
            Tok::Other => {}
            Tok::Op(op) => {
                match op.as_str() {
                    "q" => stack.push(ctm),
                    "Q" => ctm = stack.pop().expect("Q without q"),
                    "cm" if args.len() >= 6 => ctm = mul(&args[args.len() - 6..].try_into().unwrap(), &ctm),
                    "BT" => tm = I,
                    "Tm" if args.len() >= 6 => tm = args[args.len() - 6..].try_into().unwrap(),
                    "Tf" if !args.is_empty() => size = *args.last().unwrap(),
                    "Tj" | "TJ" | "'" | "\"" => {
                        let m = mul(&tm, &ctm);
                        out.push(size * (m[0] * m[3] - m[1] * m[2]).abs().sqrt());
                    }
                    _ => {}
                }
                args.clear();
            }
        }
    }
    out
}

/// The page content streams of `pdf`, decompressed by qpdf (`--qdf` marks each page's).
fn page_contents(pdf: &Path, scratch: &Path) -> Option<Vec<Vec<u8>>> {
    let qdf = scratch.join("qdf.pdf");
    let o = reader("qpdf", &["--qdf", "--object-streams=disable", s(pdf), s(&qdf)])?;
    assert!(o.status.success(), "qpdf --qdf: {}", stderr(&o));
    let b = std::fs::read(&qdf).unwrap();
    let find = |hay: &[u8], needle: &[u8], from: usize| hay[from..].windows(needle.len()).position(|w| w == needle).map(|p| p + from);
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(p) = find(&b, b"%% Contents for page", at) {
        let start = find(&b, b"stream\n", p).unwrap() + 7;
        let end = find(&b, b"endstream", start).unwrap();
        out.push(b[start..end].to_vec());
        at = end;
    }
    Some(out)
}

#[test]
fn every_text_of_report_pdf_is_at_least_7_pt() {
    let t = tempfile::tempdir().unwrap();
    // With a baseline (its own title line and key-metric columns) and with load cases (fsae-front).
    for (design, extra) in [
        ("designs/fsae-front.yaml", vec!["--no-3d"]),
        ("designs/road-front.yaml", vec!["--no-3d", "--baseline", "designs/fsae-front.yaml", "--paper", "letter"]),
    ] {
        let dir = t.path().join(Path::new(design).file_stem().unwrap());
        make(design, &dir, &extra);
        let Some(pages) = page_contents(&dir.join("report.pdf"), t.path()) else { return };
        assert!(pages.len() >= 2, "{design}: {} pages", pages.len());
        let sizes: Vec<f64> = pages.iter().flat_map(|c| text_sizes(c)).collect();
        assert!(sizes.len() > 200, "{design}: only {} texts found", sizes.len());
        let smallest = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(smallest >= MIN_TEXT_PT as f64 - 1e-3, "{design}: text at {smallest:.2} pt (at least {MIN_TEXT_PT} pt)");
        // The charts' text is counted: it is drawn at a quarter-point scale.
        assert!(sizes.iter().any(|&v| (v - 7.0).abs() < 0.05), "{design}: no tick label at 7 pt: {sizes:?}");
    }
}

#[test]
fn text_sizes_read_through_the_transformations() {
    // The parser itself: a 28-unit font at a quarter-point scale is 7 pt; flipped, still 7; q/Q restore.
    let c = b"q 0.25 0 0 -0.25 10 800 cm BT /F 28 Tf 1 0 0 -1 5 5 Tm (a\\)b) Tj ET Q BT /F 9 Tf 1 0 0 1 0 0 Tm [(x) 20 (y)] TJ ET";
    let sizes = text_sizes(c);
    assert_eq!(sizes.len(), 2);
    assert!((sizes[0] - 7.0).abs() < 1e-9 && (sizes[1] - 9.0).abs() < 1e-9, "{sizes:?}");
}

// --- report.png's resolution ------------------------------------------------------------------

#[test]
fn report_png_stores_its_resolution_a4_at_its_pixel_size() {
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("r");
    make("designs/fsae-rear.yaml", &dir, &["--no-3d"]);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(dir.join("report.png")).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    let dims = info.pixel_dims.expect("report.png has a pHYs chunk");
    assert_eq!(dims.unit, png::Unit::Meter);
    assert_eq!(dims.xppu, dims.yppu);
    let mm = |px: u32| px as f64 / dims.xppu as f64 * 1000.0;
    let (w, h) = (mm(info.width), mm(info.height));
    assert!((w - 210.0).abs() < 0.5 && (h - 297.0).abs() < 0.5, "report.png prints at {w:.1} × {h:.1} mm, not A4");
    // The committed sheets too.
    for stem in ["fsae-front", "fsae-rear", "road-front"] {
        let p: PathBuf = root().join("reports").join(stem).join("report.png");
        let d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&p).unwrap())).read_info().unwrap();
        assert_eq!(d.info().pixel_dims.map(|p| p.xppu), Some(dims.xppu), "{}", p.display());
    }
}
