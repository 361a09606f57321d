//! `wishbone diff EXPECTED_DIR ACTUAL_DIR -o OUT` (issue 26): a prepared pair of folders (one
//! picture painted over, one deleted, one new, one re-encoded with equal pixels, one with faint
//! noise) gives exactly three failures, read back by Python's `junitparser`, and a page naming
//! each; the page loads in a real browser with nothing fetched; bad folders and pictures exit 2
//! naming the file; `--update` is refused under CI; the tiled FLIP is the whole picture's.

use crate::support::{on_ci, root, stderr, stdout, wishbone};
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use wishbone::picture::diff::{filter_radius, flip, flip_tiled, flip_tiled_with};

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-diff-folder-").tempdir().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn report_picture(rel: &str) -> PathBuf {
    root().join("reports/fsae-front").join(rel)
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to).unwrap();
}

/// A bright block painted over a sixth of the picture's width and an eighth of its height.
fn painted(img: &RgbaImage) -> RgbaImage {
    let mut out = img.clone();
    let (w, h) = img.dimensions();
    for y in h / 3..h / 3 + h / 8 {
        for x in w / 4..w / 4 + w / 6 {
            out.put_pixel(x, y, Rgba([255, 0, 200, 255]));
        }
    }
    out
}

/// One level more in one channel of one pixel in 97 (a deterministic pattern): invisible, and not
/// the same pixels. (FLIP's mean on front.png: 0.0062 with one pixel in 7, 0.0016 with one in 64,
/// against the default's 0.002.)
fn faint_noise(img: &RgbaImage) -> RgbaImage {
    let mut out = img.clone();
    for (i, p) in out.pixels_mut().enumerate() {
        if i % 97 == 0 {
            let c = &mut p.0[i % 3];
            *c = if *c == 255 { 254 } else { *c + 1 };
        }
    }
    out
}

/// The prepared folders: EXPECTED holds five report pictures (two in a sub-folder) and a text
/// file; ACTUAL has `views/iso.png` painted over, `charts/toe.png` deleted, `charts/new.png` new,
/// `charts/camber.png` re-encoded (other bytes, the same pixels), `views/front.png` with faint
/// noise, and `charts/kpi.png` the same file.
fn prepared(dir: &Path) -> (PathBuf, PathBuf) {
    let (e, a) = (dir.join("expected"), dir.join("actual"));
    for rel in ["views/iso.png", "views/front.png", "charts/camber.png", "charts/toe.png", "charts/kpi.png"] {
        copy(&report_picture(rel), &e.join(rel));
    }
    std::fs::write(e.join("notes.txt"), "not a picture").unwrap();
    std::fs::create_dir_all(a.join("views")).unwrap();
    copy(&report_picture("charts/kpi.png"), &a.join("charts/kpi.png"));
    let iso = image::open(report_picture("views/iso.png")).unwrap().to_rgba8();
    painted(&iso).save(a.join("views/iso.png")).unwrap();
    let front = image::open(report_picture("views/front.png")).unwrap().to_rgba8();
    faint_noise(&front).save(a.join("views/front.png")).unwrap();
    let camber = image::open(report_picture("charts/camber.png")).unwrap().to_rgba8();
    camber.save(a.join("charts/camber.png")).unwrap();
    assert_ne!(std::fs::read(a.join("charts/camber.png")).unwrap(), std::fs::read(e.join("charts/camber.png")).unwrap());
    copy(&report_picture("charts/trail.png"), &a.join("charts/new.png"));
    (e, a)
}

#[test]
fn a_folder_pair_gives_three_failures_a_page_a_junit_and_a_summary() {
    let dir = tmp();
    let (e, a) = prepared(dir.path());
    let out = dir.path().join("out");
    let o = wishbone(&["diff", s(&e), s(&a), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("3 of 6 pictures fail (1 changed, 1 new, 1 deleted)"), "{}", stdout(&o));

    // JUnit, by quick-xml here and by junitparser where it is installed.
    let xml = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    let j = crate::ci::parse_junit(&xml);
    let failed: Vec<&str> = j.cases.iter().filter(|c| c.failure.is_some()).map(|c| c.name.as_str()).collect();
    assert_eq!(failed, ["views/iso.png", "charts/new.png", "charts/toe.png"], "changed first, then new, then deleted");
    assert_eq!(j.cases.len(), 6);
    let iso = j.cases.iter().find(|c| c.name == "views/iso.png").unwrap();
    assert!(iso.failure.as_deref().unwrap().contains("FLIP mean"), "{:?}", iso.failure);
    if let Some((tests, failures, cases)) = crate::ci::junitparser(&out.join("junit.xml")) {
        assert_eq!((tests, failures), (6, 3));
        let mut failing: Vec<&str> = cases.iter().filter(|c| c.1.is_some()).map(|c| c.0.as_str()).collect();
        failing.sort();
        assert_eq!(failing, ["charts/new.png", "charts/toe.png", "views/iso.png"]);
        for passing in ["charts/camber.png", "views/front.png", "charts/kpi.png"] {
            assert!(cases.iter().any(|c| c.0 == passing && c.1.is_none()), "{passing} must pass: {cases:?}");
        }
        let msg = |name: &str| cases.iter().find(|c| c.0 == name).and_then(|c| c.1.clone()).unwrap();
        assert!(msg("views/iso.png").contains("changed: FLIP mean"), "{}", msg("views/iso.png"));
        assert!(msg("charts/toe.png").contains("deleted: only in EXPECTED"), "{}", msg("charts/toe.png"));
        assert!(msg("charts/new.png").contains("new: only in ACTUAL"), "{}", msg("charts/new.png"));
    }
    let figures = |name: &str| j.cases.iter().find(|c| c.name == name).unwrap().system_out.clone();
    assert!(figures("charts/camber.png").contains("the same pixels in another file"), "{}", figures("charts/camber.png"));
    assert!(figures("charts/kpi.png").contains("the same file"), "{}", figures("charts/kpi.png"));
    assert!(figures("views/front.png").contains("FLIP mean"), "the noisy one went through the metric: {}", figures("views/front.png"));

    // The page: each failing picture named, with its files beside it; the passing ones listed.
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let text = crate::support::html_text(&html);
    for name in ["views/iso.png", "charts/new.png", "charts/toe.png", "charts/camber.png", "views/front.png"] {
        assert!(text.contains(name), "the page names {name}");
    }
    let changed_at = text.find("views/iso.png").unwrap();
    assert!(changed_at < text.find("charts/new.png").unwrap() && changed_at < text.find("charts/camber.png").unwrap(), "changed first");
    for f in
        ["images/0001/expected.png", "images/0001/actual.png", "images/0001/diff.png", "images/0002/actual.png", "images/0003/expected.png"]
    {
        assert!(html.contains(&f.replace('/', "&#x2f;")) || html.contains(f), "the page shows {f}");
        image::open(out.join(f)).unwrap_or_else(|err| panic!("{f}: {err}"));
    }
    assert!(!out.join("images/0002/expected.png").exists() && !out.join("images/0004").exists(), "passing pictures are not copied");
    assert_eq!(std::fs::read(out.join("images/0001/actual.png")).unwrap(), std::fs::read(a.join("views/iso.png")).unwrap());
    assert!(!html.contains("http://") && !html.contains("https://"), "no network");

    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.starts_with("# wishbone diff: 3 of 6 pictures fail"), "{md}");
    assert!(md.contains("| views/iso\\.png | changed | FLIP mean"), "{md}");
    assert!(md.contains("1 other file (not `.png`) left alone"), "notes.txt is left alone: {md}");

    // The same folders give the same bytes; the inputs are untouched.
    let again = dir.path().join("again");
    assert_eq!(wishbone(&["diff", s(&e), s(&a), "-o", s(&again)]).status.code(), Some(1));
    for f in ["index.html", "junit.xml", "summary.md", "images/0001/diff.png"] {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(again.join(f)).unwrap(), "{f}");
    }
    assert_eq!(std::fs::read(e.join("views/iso.png")).unwrap(), std::fs::read(report_picture("views/iso.png")).unwrap());

    // A folder compared with itself passes; the pixel metric sees the same three.
    assert_eq!(wishbone(&["diff", s(&e), s(&e), "-o", s(&dir.path().join("same"))]).status.code(), Some(0));
    let o = wishbone(&["diff", s(&e), s(&a), "--metric", "pixel", "-o", s(&dir.path().join("pixel"))]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stdout(&o).contains("3 of 6 pictures fail"), "{}", stdout(&o));
}

/// A zero pixel tolerance fails the noisy picture (it did go through the metric) and still passes
/// the re-encoded one (equal decoded pixels pass before any metric) and the identical file.
#[test]
fn a_strict_tolerance_fails_the_noisy_picture_but_never_the_re_encoded_one() {
    let dir = tmp();
    let (e, a) = prepared(dir.path());
    let out = dir.path().join("out");
    let o = wishbone(&["diff", s(&e), s(&a), "--metric", "pixel", "--tolerance", "0/0", "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    let j = crate::ci::parse_junit(&std::fs::read_to_string(out.join("junit.xml")).unwrap());
    let failed = |name: &str| j.cases.iter().find(|c| c.name == name).unwrap().failure.is_some();
    assert!(failed("views/front.png") && !failed("charts/camber.png") && !failed("charts/kpi.png"));
}

#[test]
fn the_page_loads_in_a_real_browser_without_the_network() {
    let Some(exe) = crate::report::chromium() else {
        assert!(!on_ci(), "chromium is not installed: under CI the browser test must run");
        return crate::support::skip("no chromium (Debian: apt-get install chromium)");
    };
    let dir = tmp();
    let (e, a) = prepared(dir.path());
    let out = dir.path().join("out");
    assert_eq!(wishbone(&["diff", s(&e), s(&a), "-o", s(&out)]).status.code(), Some(1));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let probe = out.join("probe.html");
    std::fs::write(&probe, html.replacen("<head>", &format!("<head>\n{}", crate::report::PROBE), 1)).unwrap();
    let (dom, log) = crate::report::run_chromium(&exe, &probe, &["--virtual-time-budget=10000", "--window-size=1280,2000", "--dump-dom"]);
    let start = dom.find("<pre id=\"wishbone-check\">").unwrap_or_else(|| panic!("the probe did not run; chromium said:\n{log}"));
    let body = &dom[start + "<pre id=\"wishbone-check\">".len()..];
    let found: serde_json::Value =
        serde_json::from_str(&body[..body.find("</pre>").unwrap()].replace("&quot;", "\"").replace("&amp;", "&")).unwrap();
    assert_eq!(found["images"].as_u64(), Some(5), "iso's three and one each for new and deleted: {found}");
    assert_eq!(found["broken"].as_array().unwrap().len(), 0, "{found}");
    assert_eq!(found["errors"].as_array().unwrap().len(), 0, "{found}");
    let base = format!("file://{}/", out.display());
    for f in found["fetched"].as_array().unwrap() {
        let f = f.as_str().unwrap();
        assert!(f.starts_with(&base), "only files inside OUT are loaded: {f}");
    }
}

/// A CRC-32 (PNG's), for the forged header below.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
        }
    }
    !c
}

/// A small PNG whose header says `w` × `h`.
fn forged_png(w: u32, h: u32) -> Vec<u8> {
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(&[0, 0, 0], 1, 1, image::ExtendedColorType::Rgb8).unwrap();
    // IHDR's data starts at 16 (8 signature, 4 length, 4 type), its CRC at 29.
    png[16..20].copy_from_slice(&w.to_be_bytes());
    png[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    png
}

#[test]
fn bad_folders_and_pictures_exit_2_naming_the_file() {
    let dir = tmp();
    let (e, a) = prepared(dir.path());
    let out = dir.path().join("out");
    let code2 = |o: &std::process::Output, needle: &str, what: &str| {
        assert_eq!(o.status.code(), Some(2), "{what}: {}", stderr(o));
        assert!(stderr(o).contains(needle), "{what}: {}", stderr(o));
        assert!(!stderr(o).contains("panicked"), "{what}: {}", stderr(o));
    };
    // A folder and a picture; no OUT; OUT inside an input; OUT an input.
    code2(&wishbone(&["diff", s(&e), s(&a.join("views/iso.png")), "-o", s(&out)]), "not a folder", "a folder and a file");
    code2(&wishbone(&["diff", s(&e), s(&a)]), "-o OUT", "no OUT");
    code2(&wishbone(&["diff", s(&e), s(&a), "-o", s(&a.join("report"))]), "inside the compared folder", "OUT inside ACTUAL");
    code2(&wishbone(&["diff", s(&e), s(&a), "-o", s(&e)]), "refusing", "OUT is EXPECTED");
    assert!(!a.join("report").exists());
    code2(
        &wishbone(&["diff", s(&e.join("views/iso.png")), s(&a.join("views/iso.png")), "-o", s(&out)]),
        "for two folders",
        "-o with pictures",
    );

    // A file named .png that is not one; a picture whose header is too large; a link loop.
    let broken = dir.path().join("broken");
    copy(&report_picture("charts/kpi.png"), &broken.join("charts/kpi.png"));
    std::fs::write(broken.join("charts/zz.png"), b"not a png at all").unwrap();
    code2(&wishbone(&["diff", s(&e), s(&broken), "-o", s(&out)]), "zz.png", "a corrupt PNG");
    std::fs::write(broken.join("charts/zz.png"), forged_png(30000, 30000)).unwrap();
    code2(&wishbone(&["diff", s(&e), s(&broken), "-o", s(&out)]), "30000×30000", "a huge PNG");
    std::fs::remove_file(broken.join("charts/zz.png")).unwrap();
    std::os::unix::fs::symlink("..", broken.join("charts/up")).unwrap();
    code2(&wishbone(&["diff", s(&e), s(&broken), "-o", s(&out)]), "link loop", "a link loop");
    assert!(!out.exists(), "nothing written on bad input");

    // The same path a file on one side and a folder on the other: deleted and new, said so.
    let other = dir.path().join("other");
    copy(&report_picture("charts/kpi.png"), &other.join("charts/toe.png/inside.png"));
    let o = wishbone(&["diff", s(&e), s(&other), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("charts/toe\\.png | deleted | only in EXPECTED") && md.contains("ACTUAL has a folder at this path"), "{md}");
    assert!(md.contains("charts/toe\\.png/inside\\.png | new"), "{md}");
}

#[test]
fn update_makes_expected_what_actual_is_and_is_refused_under_ci() {
    let dir = tmp();
    let (e, a) = prepared(dir.path());
    let before = std::fs::read(e.join("views/iso.png")).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wishbone"))
        .args(["diff", s(&e), s(&a), "-o", s(&dir.path().join("out")), "--update"])
        .env("CI", "true")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--update is refused under CI"), "{}", stderr(&o));
    assert_eq!(std::fs::read(e.join("views/iso.png")).unwrap(), before, "nothing updated under CI");

    let o = wishbone(&["diff", s(&e), s(&a), "-o", s(&dir.path().join("out")), "--update"]);
    assert_eq!(o.status.code(), Some(1), "the run found failures: {}", stderr(&o));
    assert!(stdout(&o).contains("updated 3 pictures"), "{}", stdout(&o));
    assert_eq!(std::fs::read(e.join("views/iso.png")).unwrap(), std::fs::read(a.join("views/iso.png")).unwrap());
    assert!(e.join("charts/new.png").is_file() && !e.join("charts/toe.png").exists());
    // The noisy picture passed, so it was left as it was.
    assert_eq!(std::fs::read(e.join("views/front.png")).unwrap(), std::fs::read(report_picture("views/front.png")).unwrap());
    let o = wishbone(&["diff", s(&e), s(&a), "-o", s(&dir.path().join("out"))]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
}

/// FLIP over the differing tiles (grown by FLIP's filter radius) is FLIP over the whole picture,
/// bit for bit, on a real render painted over and one with faint noise; one pixel less of margin
/// is not (the mutation the margin must survive).
#[test]
fn tiled_flip_equals_the_whole_pictures_flip_on_a_render() {
    let iso = image::open(report_picture("views/iso.png")).unwrap().to_rgba8();
    let ppd = nv_flip::DEFAULT_PIXELS_PER_DEGREE;
    let r = filter_radius(ppd);
    for (what, actual) in [("painted", painted(&iso)), ("noise", faint_noise(&iso))] {
        let full = flip(&iso, &actual).unwrap();
        let tiled = flip_tiled(&iso, &actual).unwrap();
        let bits = |m: &wishbone::picture::diff::FlipMap| m.errors.iter().map(|e| e.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&tiled), bits(&full), "{what}");
        if what == "painted" {
            // The block's last column (215) is the last of an 8-pixel tile: with a margin of 9 the
            // error 10 pixels past it is left out.
            assert_eq!(bits(&flip_tiled_with(&iso, &actual, 8, r, ppd).unwrap()), bits(&full), "{what}, 8-pixel tiles");
            let short = flip_tiled_with(&iso, &actual, 8, r - 1, ppd).unwrap();
            assert_ne!(bits(&short), bits(&full), "{what}: a margin of {} must give another map", r - 1);
        }
    }
}
