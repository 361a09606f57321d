//! Reports (`wishbone report`): the folder's files and their form, exit statuses, byte-identical
//! reruns, the baseline comparison, all-or-nothing writing, a real browser, and the committed
//! `reports/` being current.
//!
//! The 3D views need a graphics adapter (Mesa's lavapipe without a GPU; Debian:
//! `mesa-vulkan-drivers`). Tests that render pin `WGPU_BACKEND=vulkan` unless it is set.

use base64::Engine;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wishbone::columns;
use wishbone::picture::diff::{compare, Tolerance};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

use crate::support::on_ci;

/// Runs `wishbone report ARGS` from the repository root, with the Vulkan backend pinned (as the
/// committed reports were made) and Mesa's device-select layer quiet.
fn report(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.arg("report").args(args).current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
    // The CPU adapter, as the committed reports were made (reports/regenerate.sh).
    crate::support::pin_adapter(&mut c);
    c.output().expect("run wishbone")
}

/// Whether a run that renders could: without a graphics adapter (exit 3) a test that needs the
/// views is skipped locally with a visible `SKIPPED` line (see `support::skip`), and fails under
/// CI, which installs lavapipe.
fn rendered(o: &Output) -> bool {
    if o.status.code() == Some(3) {
        assert!(!on_ci(), "no graphics adapter under CI: {}", stderr(o));
        crate::support::skip("no graphics adapter (Debian: apt-get install mesa-vulkan-drivers libvulkan1)");
        return false;
    }
    true
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-report-test-").tempdir().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

use crate::support::listing;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&read(p)).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The PNG data URIs of a page, decoded, in page order.
fn embedded_pngs(html: &str) -> Vec<Vec<u8>> {
    let prefix = "src=\"data:image/png;base64,";
    html.match_indices(prefix)
        .map(|(i, _)| {
            let rest = &html[i + prefix.len()..];
            let end = rest.find('"').expect("closing quote");
            base64::engine::general_purpose::STANDARD.decode(&rest[..end]).expect("valid base64")
        })
        .collect()
}

/// The page with every data URI replaced by a placeholder (for comparing text across machines
/// whose renders differ by a few pixels).
pub fn without_images(html: &str) -> String {
    let mut out = String::with_capacity(html.len() / 8);
    let mut rest = html;
    while let Some(i) = rest.find("data:image/png;base64,").or_else(|| rest.find("data:image/apng;base64,")) {
        out.push_str(&rest[..i]);
        out.push_str("data:…");
        let after = &rest[i..];
        rest = &after[after.find('"').unwrap_or(after.len())..];
    }
    out.push_str(rest);
    out
}

/// What the shipped page must never do: fetch from the network or need a script.
fn assert_self_contained(html: &str) {
    for bad in ["http://", "https://", "<script", "<link", "@import", "url("] {
        assert!(!html.contains(bad), "index.html contains `{bad}`");
    }
    for tag in ["<img ", "<source ", "<iframe", "<object", "<embed"] {
        for (i, _) in html.match_indices(tag) {
            let tail = &html[i..(i + 200).min(html.len())];
            let inlined = tail.contains("src=\"data:image/png;base64,") || tail.contains("src=\"data:image/apng;base64,");
            assert!(tag != "<img " || inlined, "an image not inlined: {tail}");
            assert!(tag == "<img ", "index.html contains {tag}");
        }
    }
}

#[test]
fn report_writes_every_file_well_formed() {
    let t = tmp();
    let dir = t.path().join("fsae-front");
    let o = report(&["designs/fsae-front.yaml", "-o", s(&dir)]);
    if !rendered(&o) {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let files = listing(&dir);
    for f in [
        "index.html",
        "report.png",
        "report.pdf",
        "summary.json",
        "sweep.csv",
        "targets.xml",
        "summary.md",
        "corner.glb",
        "animations/bump.png",
        "animations/steer.png",
        "views/iso.png",
        "views/ghosted.png",
        "views/surface.png",
        "charts/camber.png",
        "charts/ackermann.png",
    ] {
        assert!(files.contains(&f.to_string()), "{f} missing from {files:?}");
    }

    // summary.json: every §3 column that applies, with design, travel and rack extremes; targets.
    let j = json(&dir.join("summary.json"));
    assert_eq!(j["wishbone_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(j["design"]["file"], "designs/fsae-front.yaml");
    assert_eq!(j["design"]["sha256"].as_str().unwrap().len(), 64);
    let q = j["quantities"].as_object().unwrap();
    let (sample, _) = crate::support::load(&crate::support::root().join("designs/fsae-front.yaml"));
    let expected: Vec<&str> = columns::for_features(wishbone::design::Axle::Front, sample.features()).iter().map(|c| c.name).collect();
    assert_eq!(q.keys().map(String::as_str).collect::<Vec<_>>().len(), expected.len());
    for name in &expected {
        let v = &q[*name];
        assert!(v["design"].is_number(), "{name} has no design value");
        assert!(v["travel"]["min"].as_f64().unwrap() <= v["travel"]["max"].as_f64().unwrap(), "{name}");
        assert!(v["rack"]["min"].is_number(), "{name} has no rack extremes");
    }
    assert!((q["camber_deg"]["design"].as_f64().unwrap() + 1.5).abs() < 1e-9, "static camber at design");
    assert_eq!(j["design"]["hardpoints"]["upper_ball"], serde_json::json!({"x": -10.0, "y": 545.0, "z": 340.0}));
    assert!(j["gains_at_design"]["camber_gain_deg_per_mm"].is_number());
    let targets = &j["targets"];
    // The file's three on columns, its load target (docs/loads.md), the damper's stroke limits
    // (docs/actuation.md) and its two clearances over the surface (docs/packaging.md).
    assert_eq!(targets["total"], 7);
    assert_eq!(targets["met"], 7);
    let load_target = targets["results"].as_array().unwrap().iter().find(|r| r["quantity"] == "max_member_force_n").unwrap();
    assert_eq!((load_target["over"].as_str(), load_target["unit"].as_str()), (Some("loads"), Some("N")));
    // Every load case with every row of `wishbone loads`, at full precision.
    let cases = j["loads"].as_array().unwrap();
    assert_eq!(cases.iter().map(|c| c["case"].as_str().unwrap()).collect::<Vec<_>>(), ["bump", "braking", "corner"]);
    let spring = cases[0]["items"].as_array().unwrap().iter().find(|i| i["item"] == "spring").unwrap();
    assert!((spring["axial_n"].as_f64().unwrap() - 3390.504).abs() < 1e-3, "{spring}");
    for r in targets["results"].as_array().unwrap() {
        assert!(r["pass"].is_boolean() && r["value"].is_number() && r["quantity"].is_string(), "{r}");
    }

    // sweep.csv is the design's default travel sweep, exactly as `wishbone sweep` writes it.
    let sweep =
        Command::new(env!("CARGO_BIN_EXE_wishbone")).args(["sweep", "designs/fsae-front.yaml"]).current_dir(root()).output().unwrap();
    assert_eq!(std::fs::read(dir.join("sweep.csv")).unwrap(), sweep.stdout);

    // index.html: self-contained, every image a PNG that is also its own file, in page order.
    let html = read(&dir.join("index.html"));
    assert_self_contained(&html);
    let pngs = embedded_pngs(&html);
    let files_shown: Vec<String> = files.iter().filter(|f| f.starts_with("views/") || f.starts_with("charts/")).cloned().collect();
    assert_eq!(pngs.len(), files_shown.len(), "one embedded image per file under views/ and charts/");
    for png in &pngs {
        let img = image::load_from_memory_with_format(png, image::ImageFormat::Png).expect("a PNG");
        assert!(img.width() > 100 && img.height() > 100);
        assert!(files_shown.iter().any(|f| std::fs::read(dir.join(f)).unwrap() == *png), "an embedded image is not also a file");
    }
    for needle in [
        "Sample FSAE front left",
        "designs&#x2f;fsae-front.yaml",
        "7 of 7 targets met",
        "Hardpoints",
        "Ride and bump",
        "Steering",
        "Roll centre and anti-geometry",
        "Axle in roll",
        "Appendix: every quantity",
        "Kinematic surface",
        "Spring and damper",
        "Ghosted extremes",
        "@media print",
    ] {
        assert!(html.contains(needle), "index.html lacks `{needle}`");
    }
    assert!(html.contains(j["design"]["sha256"].as_str().unwrap()), "the title block names the content hash");

    // report.png: one A4 page at 150 dpi.
    let sheet = image::open(dir.join("report.png")).unwrap();
    assert_eq!((sheet.width(), sheet.height()), (1240, 1754));
    // Lean: 3.7 MB for the FSAE corner, every picture in the page and as a file, since the charts
    // are drawn at the size the page shows them (4.2 MB before; issue 13 asks for 2 MB); its
    // Packaging section (issue 24) took 215 kB of it. report.pdf is held to its own allowance
    // (`committed_reports_fit_their_budget`).
    let total: u64 = files.iter().filter(|f| f.as_str() != "report.pdf").map(|f| std::fs::metadata(dir.join(f)).unwrap().len()).sum();
    assert!(total < 3_850_000, "the report is {total} bytes, report.pdf aside");
}

#[test]
fn a_failing_target_exits_1_with_the_report_written_failure_first() {
    let t = tmp();
    let dir = t.path().join("r");
    let o = report(&["tests/data/impossible-target.yaml", "--no-3d", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let j = json(&dir.join("summary.json"));
    assert_eq!(j["targets"]["all_met"], false);
    assert_eq!(j["targets"]["met"], 2);
    let results = j["targets"]["results"].as_array().unwrap();
    assert_eq!(results[0]["pass"], false, "failures first");
    assert_eq!(results[0]["quantity"], "camber_deg");
    let html = read(&dir.join("index.html"));
    assert!(html.contains("2 of 3 targets met"));
    let fail = html.find(">FAIL<").expect("a FAIL badge");
    let pass = html.find(">PASS<").expect("a PASS badge");
    assert!(fail < pass, "the failure comes first");
    assert!(html.contains("verdict fail"));
    // --no-3d: the page says the renders were skipped, and there are no view files.
    assert!(html.contains("3D views were not rendered"));
    assert!(!dir.join("views").exists());
    assert!(!dir.join("animations").exists(), "no animations without the 3D renders");
    assert!(stderr(&o).contains("wishbone report:"), "plain progress lines when stderr is not a terminal");
}

#[test]
fn quiet_prints_nothing_and_bad_input_is_2() {
    let t = tmp();
    let dir = t.path().join("r");
    let o = report(&["designs/fsae-rear.yaml", "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
    assert!(dir.join("index.html").is_file());

    let o = report(&["tests/data/no-such-design.yaml", "--no-3d", "-o", s(&t.path().join("x"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!t.path().join("x").exists());
    let o = report(&["designs/fsae-front.yaml", "--baseline", "tests/data/no-such-design.yaml", "--no-3d", "-o", s(&t.path().join("x"))]);
    assert_eq!(o.status.code(), Some(2));

    // An existing folder that is not a report is never replaced.
    let mine = t.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep me").unwrap();
    let o = report(&["designs/fsae-front.yaml", "--no-3d", "-o", s(&mine)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not a folder wishbone wrote") && stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    assert_eq!(listing(&mine), vec!["notes.txt"]);
}

#[test]
fn no_adapter_is_3_unless_no_3d() {
    // An adapter of a backend this machine lacks: Metal is never there on Linux.
    if !cfg!(target_os = "linux") {
        return;
    }
    let t = tmp();
    let dir = t.path().join("r");
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    let o = c.args(["report", "designs/fsae-front.yaml", "-o", s(&dir)]).current_dir(root()).env("WGPU_BACKEND", "metal").output().unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("--no-3d"), "the message names the way out: {}", stderr(&o));
    assert!(!dir.exists(), "nothing written");
    let o = Command::new(env!("CARGO_BIN_EXE_wishbone"))
        .args(["report", "designs/fsae-front.yaml", "--no-3d", "-o", s(&dir)])
        .current_dir(root())
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(read(&dir.join("index.html")).contains("3D views were not rendered"));
}

#[test]
fn two_runs_give_byte_identical_folders() {
    let t = tmp();
    let (a, b) = (t.path().join("a"), t.path().join("b"));
    for d in [&a, &b] {
        let o = report(&["designs/road-front.yaml", "-o", s(d)]);
        if !rendered(&o) {
            return;
        }
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let files = listing(&a);
    assert_eq!(files, listing(&b));
    for f in &files {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs between two runs");
    }
}

#[test]
fn baseline_comparison_overlays_and_highlights_moved_hardpoints() {
    // The sample with only the upper ball joint moved: exactly one highlighted row.
    let t = tmp();
    let yaml = read(&root().join("designs/fsae-front.yaml")).replace("upper_ball:    [-10, 545, 340]", "upper_ball:    [-10, 545, 352]");
    let base = t.path().join("moved.yaml");
    std::fs::write(&base, yaml).unwrap();
    let dir = t.path().join("r");
    let o = report(&["designs/fsae-front.yaml", "--baseline", s(&base), "--no-3d", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = read(&dir.join("index.html"));
    assert_eq!(html.matches("<tr class=\"moved\">").count(), 1, "one moved hardpoint");
    let row = &html[html.find("<tr class=\"moved\">").unwrap()..];
    let row = &row[..row.find("</tr>").unwrap()];
    assert!(row.contains("upper_ball") && row.contains("-12.00") && row.contains("12.00"), "{row}");
    assert!(html.contains("1 of 9 points moved"));
    assert!(html.contains("Baseline SHA-256"));
    let j = json(&dir.join("summary.json"));
    assert_eq!(j["baseline"]["hardpoints_moved"], serde_json::json!(["upper_ball"]));
    assert!(j["baseline"]["quantities"]["camber_gain_deg_per_mm"]["design"].is_number());

    // Against another design every point moved, and the metric table shows both and the delta.
    let dir2 = t.path().join("r2");
    let o = report(&["designs/fsae-front.yaml", "--baseline", "designs/road-front.yaml", "--no-3d", "-o", s(&dir2)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html2 = read(&dir2.join("index.html"));
    assert_eq!(html2.matches("<tr class=\"moved\">").count(), 9);
    assert!(html2.contains("Road car front left (17 in)"));
    assert!(html2.contains("delta changed"), "changed metrics marked");
    // The baseline is judged by the same targets, with units: the road car's damper (333–447 mm)
    // is far outside the sample's 170–240 mm limits, and its 40.55 mm scrub just beyond 0 … 40 mm.
    let targets = &html2[html2.find("<section id=\"targets\"").unwrap()..];
    let targets = &targets[..targets.find("</section>").unwrap()];
    let row =
        |q: &str| targets.lines().find(|l| l.contains(&format!("<code>{q}</code>"))).unwrap_or_else(|| panic!("no {q} row")).to_string();
    let damper = row("damper_length_mm");
    assert!(damper.contains("col-baseline\"><span class=\"badge fail\">FAIL</span>") && damper.contains(" mm</td></tr>"), "{damper}");
    let scrub = row("scrub_radius_mm");
    assert!(scrub.contains("col-baseline\"><span class=\"badge fail\">FAIL</span> 40.55 mm</td></tr>"), "{scrub}");
    // The nearly identical baseline of the first comparison passes them.
    assert!(html.contains("col-baseline\"><span class=\"badge pass\">PASS</span>"), "a baseline pass is marked too");
    // Every chart overlays both designs: the charts differ from the report without a baseline.
    let plain = t.path().join("plain");
    let o = report(&["designs/fsae-front.yaml", "--no-3d", "-o", s(&plain)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // (What moves what is the design's own sensitivities, and the clearance maps its packaging
    // (road-front has no packaging section): they have no baseline to overlay.)
    for f in listing(&plain)
        .iter()
        .filter(|f| f.starts_with("charts/") && *f != wishbone::report::sensitivity::CHART_FILE && !f.starts_with("charts/clearance-"))
    {
        assert!(std::fs::read(plain.join(f)).unwrap() != std::fs::read(dir2.join(f)).unwrap(), "{f} shows no baseline");
    }
}

#[test]
fn a_failure_midway_leaves_the_old_report_untouched() {
    let t = tmp();
    let dir = t.path().join("report");
    let files: [(&str, &[u8]); 3] = [("index.html", b"old page"), ("summary.json", b"{}"), ("charts/a.png", b"old chart")];
    wishbone::report::write_entries(&dir, files.iter().map(|&(p, b)| Ok((p, b)))).unwrap();
    let before = listing(&dir);

    // The third file fails after two were written into the temporary folder.
    let new: Vec<std::io::Result<(&str, &[u8])>> = vec![
        Ok(("index.html", b"new page")),
        Ok(("summary.json", b"{\"new\": true}")),
        Err(std::io::Error::other("injected failure")),
        Ok(("sweep.csv", b"never")),
    ];
    let e = wishbone::report::write_entries(&dir, new).unwrap_err();
    assert!(e.to_string().contains("injected failure"), "{e}");
    assert_eq!(listing(&dir), before);
    assert_eq!(read(&dir.join("index.html")), "old page");
    let leftovers: Vec<_> = std::fs::read_dir(t.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers, vec![std::ffi::OsString::from("report")], "no temporary folder left behind");

    // A complete new report replaces the old one whole: no stale files survive.
    let new: [(&str, &[u8]); 2] = [("index.html", b"new page"), ("summary.json", b"{}")];
    wishbone::report::write_entries(&dir, new.iter().map(|&(p, b)| Ok((p, b)))).unwrap();
    assert_eq!(listing(&dir), vec![".wishbone-manifest", "index.html", "summary.json"]);
    assert_eq!(read(&dir.join("index.html")), "new page");
    let leftovers: Vec<_> = std::fs::read_dir(t.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

/// A folder of more files than one flush batch (64) comes back whole, every file with its own
/// bytes, in subfolders as named: a batch boundary closes no file early and loses none. (That
/// each file is on disk before the exchange cannot be seen from here; `output::tests` holds every
/// file to one flush.)
#[test]
fn a_folder_of_many_files_is_written_whole() {
    let t = tmp();
    let dir = t.path().join("report");
    let entries: Vec<(String, Vec<u8>)> = (0..150)
        .map(|i| {
            (
                if i < 2 { ["index.html", "summary.json"][i].to_string() } else { format!("charts/{i:03}.png") },
                format!("file {i}").repeat(i + 1).into_bytes(),
            )
        })
        .collect();
    wishbone::report::write_entries(&dir, entries.iter().map(|(p, b)| Ok((p.as_str(), b.as_slice())))).unwrap();
    // Every file, and the manifest listing them.
    assert_eq!(listing(&dir).len(), entries.len() + 1);
    let manifest = read(&dir.join(".wishbone-manifest"));
    assert_eq!(manifest.lines().count(), entries.len() + 1, "a header and a line a file");
    for (p, b) in &entries {
        assert!(manifest.lines().any(|l| l == p), "{p} is in the manifest");
        assert_eq!(&std::fs::read(dir.join(p)).unwrap(), b, "{p}");
    }
}

// --- reports/ -------------------------------------------------------------------------------

/// Renders and charts may differ by a few anti-aliased pixels on another CPU or Mesa build: the
/// render goldens' FLIP tolerance (see tests/it/render.rs for the measurement behind it).
const REPORT_TOLERANCE: Tolerance = crate::render::TOLERANCE;

fn committed_reports() -> Vec<(String, PathBuf)> {
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("designs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml") && !crate::support::is_car_file(p))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), p))
        .collect();
    v.sort();
    v
}

/// The committed car reports (docs/car.md: `reports/<car>/`, each axle's corner report under
/// `front/` and `rear/`), one per car file in `designs/`.
fn committed_car_reports() -> Vec<(String, PathBuf)> {
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("designs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| crate::support::is_car_file(p))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), p))
        .collect();
    v.sort();
    v
}

/// A car report's own files are within a corner report's budget (its PDF holds both axles' pages,
/// each with its 300 dpi picture: three corner PDFs' allowance); its `front/` and `rear/` are the
/// committed corner reports of its corners, byte for byte (so the repository holds them once).
#[test]
fn committed_car_reports_are_within_budget_and_hold_the_corner_reports() {
    let cars = committed_car_reports();
    assert!(!cars.is_empty(), "designs/ has a car");
    for (stem, car) in cars {
        let dir = root().join("reports").join(&stem);
        let files = listing(&dir);
        let own: Vec<&String> = files.iter().filter(|f| !f.starts_with("front/") && !f.starts_with("rear/")).collect();
        let size = |f: &String| std::fs::metadata(dir.join(f)).unwrap().len();
        let pdf = size(&"report.pdf".to_string());
        assert!(pdf <= 900_000, "reports/{stem}/report.pdf takes {pdf} bytes");
        let bytes: u64 = own.iter().map(|f| size(f)).sum::<u64>() - pdf;
        assert!((100_000..=3_025_000).contains(&bytes), "reports/{stem}: its own files take {bytes} bytes beside report.pdf");
        let yaml: serde_yaml::Value = serde_yaml::from_str(&read(&car)).unwrap();
        for axle in ["front", "rear"] {
            let corner = Path::new(yaml[axle].as_str().unwrap()).file_stem().unwrap().to_string_lossy().into_owned();
            let (sub, committed) = (dir.join(axle), root().join("reports").join(&corner));
            // (The corner's own folder has its write's manifest; a sub-folder has none.)
            let files = |d: &Path| listing(d).into_iter().filter(|f| f != ".wishbone-manifest").collect::<Vec<_>>();
            assert_eq!(files(&sub), files(&committed), "reports/{stem}/{axle} vs reports/{corner}");
            for f in files(&sub) {
                assert!(
                    std::fs::read(sub.join(&f)).unwrap() == std::fs::read(committed.join(&f)).unwrap(),
                    "reports/{stem}/{axle}/{f} is not reports/{corner}/{f}"
                );
            }
        }
    }
}

/// Numbers in `summary.json` may differ in their last bits on another platform's libm: the
/// committed and the fresh summary must have the same shape (keys, strings, nulls, lengths) and
/// numbers that agree to 1e-9 relative (or 1e-9 absolute near zero), as insta would have them
/// rounded before a snapshot. Every difference is listed, at its JSON path.
fn json_differences(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() > 1e-9 * x.abs().max(y.abs()).max(1.0) {
                out.push(format!("{path}: committed {x}, fresh {y}"));
            }
        }
        (Object(x), Object(y)) => {
            let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
            if kx != ky {
                out.push(format!("{path}: committed keys {kx:?}, fresh keys {ky:?}"));
            }
            for (k, v) in x {
                if let Some(w) = y.get(k) {
                    json_differences(&format!("{path}.{k}"), v, w, out);
                }
            }
        }
        (Array(x), Array(y)) => {
            if x.len() != y.len() {
                out.push(format!("{path}: committed {} items, fresh {}", x.len(), y.len()));
            }
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                json_differences(&format!("{path}[{i}]"), v, w, out);
            }
        }
        _ if a == b => {}
        _ => out.push(format!("{path}: committed {a}, fresh {b}")),
    }
}

#[test]
fn summary_differences_are_numeric_within_1e_9_and_all_listed() {
    let a: serde_json::Value = serde_json::from_str(r#"{"x": 1.0, "y": [0.1, 2.0], "s": "a", "n": null, "k": {"z": 5e-12}}"#).unwrap();
    let mut out = Vec::new();
    json_differences("$", &a, &a.clone(), &mut out);
    assert!(out.is_empty(), "{out:?}");
    let close: serde_json::Value =
        serde_json::from_str(r#"{"x": 1.0000000000001, "y": [0.1, 2.0], "s": "a", "n": null, "k": {"z": 0}}"#).unwrap();
    json_differences("$", &a, &close, &mut out);
    assert!(out.is_empty(), "{out:?}");
    let far: serde_json::Value = serde_json::from_str(r#"{"x": 1.001, "y": [0.1], "s": "b", "n": 0, "k": {"w": 1}}"#).unwrap();
    json_differences("$", &a, &far, &mut out);
    // The keys differ, a null became 0, a string changed, a number moved, an item went.
    assert_eq!(out.len(), 5, "{out:#?}");
    assert!(out.contains(&"$.x: committed 1, fresh 1.001".to_string()), "{out:#?}");
}

/// Issue 25 item 5's charts and rows: ackermann-inner, trail-steer, scrub-steer, wheel-lift-steer,
/// fvsa, svsa, ic-height, roll-centre-lateral and (with `vehicle.drive_front_fraction`) anti-lift, nine palette PNGs of
/// 520 × 390 at about 10 kB each, each in `charts/` and again in the page as base64 (× 1.33), some
/// 24 kB a chart; and the steering table in the page, `summary.md` and `summary.json` (2 kB).
/// Measured: road-front's eight and its table took it from 3 248 823 to 3 442 680 bytes (+194 kB),
/// fsae-front's seven from 3 236 879 to 3 400 560 (+164 kB); roll-centre-lateral, the ninth, added
/// 11 kB to each folder's `charts/` and its base64 to the page (road-front to 3 452 886).
const ITEM5_CHARTS: u64 = 9 * 24_500 + 2_000;

/// Issue 13's budget: each committed report folder (every file of it) is at most 3 MB, so the
/// repository and a CI artifact stay light; and each load case (issue 23) at most 75 kB more: its
/// coloured view in the page (base64) and in `views/` (some 24 kB a view in 256 colours), its two
/// tables and its rows in `summary.json`. It was 2 MB; issue 25 gave the smooth animations (24
/// frames of 520 × 416 instead of 12 of 320 × 240) up to 1 MB: they took fsae-front from 2.17 to
/// 3.13 MB (bump 359 kB, steer 196 kB, in `animations/` and again in the page as base64). Issue 25
/// item 5's eight sweep columns (instant centres, swing arms, toe_mm, anti-lift) add 25 kB: some
/// 15 kB on road-front, in `sweep.csv`, `summary.json` and the page's quantity table.
/// [`ITEM5_CHARTS`]: the charts and rows of the same item. An anti-roll bar 30 kB (below).
/// `report.pdf` (issue 26) is held to an allowance of its own, 300 kB.
#[test]
fn committed_reports_are_at_most_3_mb_each() {
    for (stem, design) in committed_reports() {
        let dir = root().join("reports").join(&stem);
        let bytes: u64 = listing(&dir).iter().map(|f| std::fs::metadata(dir.join(f)).unwrap().len()).sum();
        let cases = wishbone::Design::load(&design).unwrap().loads.len() as u64;
        // report.pdf (issue 26) has its own allowance, on top: some 250 kB for its 300 dpi iso view
        // (2180 × 1680 px in 256 colours, about 7 % of its raw bytes), 20 kB of font subset and some
        // 15 kB of pages; 300 kB leaves room for a car report's pages, never for a second picture.
        let pdf = std::fs::metadata(dir.join("report.pdf")).map_or(0, |m| m.len());
        assert!(pdf <= 300_000, "reports/{stem}/report.pdf takes {pdf} bytes, over its 300 kB allowance");
        let bytes = bytes - pdf;
        // An anti-roll bar (issue 22) adds its two sweep columns, its Inputs rows, its rows of the
        // sensitivity table and chart, and its parts in the views: 22 kB on fsae-front; 30 kB.
        let bar = wishbone::Design::load(&design).unwrap().actuation.is_some_and(|a| a.anti_roll_bar.is_some());
        // A packaging section (issue 24 item 4) adds the Packaging section: two views at the
        // worst poses and two clearance maps, 97 kB as files on fsae-front and again as base64 in
        // the page (129 kB), and its table; 240 kB.
        let packaging = wishbone::Design::load(&design).unwrap().packaging.is_some();
        let budget = 3_025_000 + 75_000 * cases + ITEM5_CHARTS + if bar { 30_000 } else { 0 } + if packaging { 240_000 } else { 0 };
        assert!(bytes > 100_000, "reports/{stem}: only {bytes} bytes");
        assert!(bytes <= budget, "reports/{stem} takes {bytes} bytes beside report.pdf, over its budget of {budget} (3 MB, 25 kB for the columns of issue 25 item 5 and 75 kB a load case)");
    }
}

#[test]
fn committed_reports_are_current() {
    let regenerate = "reports/regenerate.sh";
    // Every difference of every report, not just the first one found.
    let mut stale: Vec<String> = Vec::new();
    let (mut checked, mut views_skipped) = (0, false);
    for (stem, design) in committed_reports().into_iter().chain(committed_car_reports()) {
        let committed = root().join("reports").join(&stem);
        if !committed.join("index.html").is_file() {
            stale.push(format!("reports/{stem} is missing"));
            continue;
        }
        let t = tmp();
        let fresh = t.path().join(&stem);
        let rel = format!("designs/{}", design.file_name().unwrap().to_string_lossy());
        let mut o = report(&[&rel, "--quiet", "-o", s(&fresh)]);
        // Without an adapter the rest of the report is still checked: all but the views, the
        // sheet (it shows the iso view) and the page (it says the views were skipped).
        let with_views = rendered(&o);
        if !with_views {
            views_skipped = true;
            o = report(&[&rel, "--quiet", "--no-3d", "-o", s(&fresh)]);
        }
        assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
        // (A car report's corner reports are under front/ and rear/.)
        let needs_views = |f: &str| {
            let f = f.strip_prefix("front/").or_else(|| f.strip_prefix("rear/")).unwrap_or(f);
            f.starts_with("views/") || f == "report.png" || f == "report.pdf" || f == "index.html"
        };
        let files: Vec<String> = listing(&fresh).into_iter().filter(|f| with_views || !needs_views(f)).collect();
        let committed_files: Vec<String> = listing(&committed).into_iter().filter(|f| with_views || !needs_views(f)).collect();
        if committed_files != files {
            stale.push(format!("reports/{stem} has other files than a fresh report: {committed_files:?} vs {files:?}"));
        }
        for f in files.iter().filter(|f| committed.join(f).is_file()) {
            let (a, b) = (committed.join(f), fresh.join(f));
            checked += 1;
            if f.ends_with(".png") {
                let (ea, eb) = (image::open(&a).unwrap().to_rgba8(), image::open(&b).unwrap().to_rgba8());
                match compare(&ea, &eb, &REPORT_TOLERANCE) {
                    Ok((c, _)) if c.within => {}
                    Ok((c, _)) => stale.push(format!("reports/{stem}/{f}: {}", c.summary(&REPORT_TOLERANCE))),
                    Err(e) => stale.push(format!("reports/{stem}/{f}: {e}")),
                }
            } else if f == "index.html" {
                if without_images(&read(&a)) != without_images(&read(&b)) {
                    stale.push(format!("reports/{stem}/index.html differs (beside its images)"));
                }
            } else if f.ends_with(".json") {
                let parse =
                    |p: &Path| serde_json::from_str::<serde_json::Value>(&read(p)).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                let mut out = Vec::new();
                json_differences("$", &parse(&a), &parse(&b), &mut out);
                stale.extend(out.into_iter().map(|d| format!("reports/{stem}/{f}: {d}")));
            } else if f.ends_with(".csv") {
                let (ta, tb) = (read(&a), read(&b));
                let (la, lb): (Vec<&str>, Vec<&str>) = (ta.lines().collect(), tb.lines().collect());
                if la.len() != lb.len() {
                    stale.push(format!("reports/{stem}/{f}: committed {} lines, fresh {}", la.len(), lb.len()));
                }
                for (i, (x, y)) in la.iter().zip(&lb).enumerate() {
                    let cell = |c: &str| c.parse::<f64>().map(|v| serde_json::json!(v)).unwrap_or_else(|_| serde_json::json!(c));
                    let row = |l: &str| serde_json::Value::Array(l.split(',').map(cell).collect());
                    let mut out = Vec::new();
                    json_differences(&format!("line {}", i + 1), &row(x), &row(y), &mut out);
                    stale.extend(out.into_iter().map(|d| format!("reports/{stem}/{f}: {d}")));
                }
            } else if f.ends_with(".pdf") {
                // Its 3D view is a render (the same within the image tolerance, not in bytes): the
                // text and the layout as poppler reads them (tests/it/pdf.rs checks the rest).
                let text = |p: &Path| Command::new("pdftotext").args(["-layout", p.to_str().unwrap(), "-"]).output().map(|o| o.stdout);
                match (text(&a), text(&b)) {
                    (Ok(x), Ok(y)) if x != y => stale.push(format!("reports/{stem}/{f}: its text differs")),
                    (Ok(_), Ok(_)) => {}
                    (Err(e), _) | (_, Err(e)) => crate::support::skip(&format!("pdftotext: {e}: {f} not compared (Debian: poppler-utils)")),
                }
            } else if f.ends_with(".glb") {
                if std::fs::read(&a).unwrap() != std::fs::read(&b).unwrap() {
                    stale.push(format!("reports/{stem}/{f} differs"));
                }
            } else if read(&a) != read(&b) {
                stale.push(format!("reports/{stem}/{f} differs"));
            }
        }
    }
    assert!(stale.is_empty(), "the committed reports are not current (run {regenerate}):\n  {}", stale.join("\n  "));
    assert!(checked >= 3 * 3, "only {checked} files compared");
    if views_skipped {
        crate::support::skip(
            "no graphics adapter: the reports' views, sheets and pages were not compared (Debian: apt-get install mesa-vulkan-drivers)",
        );
    }
}

// --- a real browser ---------------------------------------------------------------------------

pub(crate) fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"].iter().map(PathBuf::from).find(|p| p.is_file())
}

/// Runs headless chromium on `page` with `extra` flags; returns (stdout, stderr).
pub(crate) fn run_chromium(exe: &Path, page: &Path, extra: &[&str]) -> (String, String) {
    let profile = tmp();
    let o = Command::new(exe)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("run chromium");
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// The test page's probe (the shipped page has no script): records console errors and failed
/// loads from the start, and on load writes what it found into `<pre id="wishbone-check">`.
pub(crate) const PROBE: &str = r#"<script>
(function () {
  var errors = [];
  var err = console.error;
  console.error = function () { errors.push([].join.call(arguments, " ")); err.apply(console, arguments); };
  window.addEventListener("error", function (e) { errors.push("load error: " + (e.target && e.target.tagName || e.message)); }, true);
  window.addEventListener("load", function () {
    var imgs = [].slice.call(document.images);
    var broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; }).map(function (i) { return i.alt; });
    var fetched = performance.getEntriesByType("resource").map(function (r) { return r.name; });
    var pre = document.createElement("pre");
    pre.id = "wishbone-check";
    // Each picture's pixel width and the CSS px it is shown at, its border left out (the type's
    // size on screen).
    var shown = imgs.map(function (i) { return [i.alt, i.naturalWidth, i.clientWidth]; });
    pre.textContent = JSON.stringify({ images: imgs.length, broken: broken, errors: errors, fetched: fetched, shown: shown });
    document.body.appendChild(pre);
  });
})();
</script>"#;

/// The largest `/Count` of a PDF's page tree: its number of pages.
fn pdf_page_count(pdf: &[u8]) -> usize {
    let key = b"/Count ";
    (0..pdf.len().saturating_sub(key.len()))
        .filter(|&i| &pdf[i..i + key.len()] == key)
        .filter_map(|i| {
            let digits: Vec<u8> = pdf[i + key.len()..].iter().take_while(|b| b.is_ascii_digit()).copied().collect();
            std::str::from_utf8(&digits).ok()?.parse().ok()
        })
        .max()
        .unwrap_or(0)
}

#[test]
fn the_page_loads_in_a_real_browser() {
    let Some(exe) = chromium() else {
        assert!(!on_ci(), "chromium is not installed: under CI the browser test must run (apt-get install chromium)");
        return crate::support::skip("no chromium (Debian: apt-get install chromium)");
    };
    let shots = root().join("target").join("report-browser");
    std::fs::create_dir_all(&shots).unwrap();
    for (stem, design) in committed_reports() {
        let page = root().join("reports").join(&stem).join("index.html");
        let html = read(&page);
        assert_self_contained(&html);

        // Probe a copy in a folder of its own: the page must need nothing beside it.
        let alone = tmp();
        let probe_page = alone.path().join("index.html");
        std::fs::write(&probe_page, html.replacen("<head>", &format!("<head>\n{PROBE}"), 1)).unwrap();
        // At 100 % zoom in a 1280 px window, a normal desktop screen.
        let (dom, log) = run_chromium(
            &exe,
            &probe_page,
            &["--virtual-time-budget=10000", "--window-size=1280,2000", "--force-device-scale-factor=1", "--dump-dom"],
        );
        let start = dom
            .find("<pre id=\"wishbone-check\">")
            .unwrap_or_else(|| panic!("reports/{stem}: the probe did not run; chromium said:\n{log}"));
        let body = &dom[start + "<pre id=\"wishbone-check\">".len()..];
        let found: serde_json::Value =
            serde_json::from_str(&body[..body.find("</pre>").unwrap()].replace("&quot;", "\"").replace("&amp;", "&")).unwrap();
        assert!(found["images"].as_u64().unwrap() >= 10, "reports/{stem}: {found}");
        assert_eq!(found["broken"], serde_json::json!([]), "reports/{stem}: images that did not load");
        assert_eq!(found["errors"], serde_json::json!([]), "reports/{stem}: errors on the page");
        assert_eq!(found["fetched"], serde_json::json!([]), "reports/{stem}: the page fetched something");
        assert!(!log.contains("Uncaught"), "reports/{stem}: {log}");

        // Issue 12: the text of the charts and the views reads at the page's small-print size on
        // screen. Each is shown at no less than its own pixel size (a 2× picture at half size put
        // the chart ticks at 10 px, 7 px digits), so its type is the size it was drawn at: the
        // charts' ticks at `chart_sizes().tick`, the heat map's rows at 0.72 × its tick.
        let ticks = wishbone::report::chart_sizes().tick;
        let heat_rows = 0.72 * wishbone::report::sensitivity::chart_sizes().tick;
        assert!(ticks >= 14.0 && heat_rows >= 11.0, "chart type {ticks} px, heat-map rows {heat_rows} px");
        let shown = found["shown"].as_array().unwrap();
        assert!(shown.len() == found["images"].as_u64().unwrap() as usize, "reports/{stem}: {found}");
        for img in shown {
            let (alt, natural, css) = (img[0].as_str().unwrap(), img[1].as_f64().unwrap(), img[2].as_f64().unwrap());
            let scale = css / natural;
            assert!(scale >= 0.98, "reports/{stem}: `{alt}` ({natural} px) is shown at {css:.0} CSS px: its text at {scale:.2}× its size");
            // Issue 13: every picture, the animations too, at the size it was drawn; one scaled,
            // even by a few pixels, is resampled by the browser, its lines and text blurred.
            assert!((css - natural).abs() < 0.5, "reports/{stem}: `{alt}` ({natural} px) is shown at {css} CSS px, resampled");
            if alt.starts_with("chart ") {
                let px = scale * if alt == "chart what-moves-what" { heat_rows } else { ticks };
                assert!(px >= 11.0, "reports/{stem}: `{alt}`'s labels at {px:.1} px on screen");
            }
        }

        // The shipped page itself, as a reviewer sees it.
        let shot = shots.join(format!("{stem}.png"));
        let _ = std::fs::remove_file(&shot);
        let (_, log) = run_chromium(&exe, &page, &[&format!("--screenshot={}", shot.display()), "--window-size=1280,2000"]);
        assert!(!log.contains("Uncaught") && !log.contains(":CONSOLE"), "reports/{stem}: the page logged: {log}");
        let img = image::open(&shot).unwrap_or_else(|e| panic!("no screenshot of reports/{stem} ({e}); chromium said:\n{log}")).to_rgb8();
        assert_eq!(img.width(), 1280);
        let inked = img.pixels().filter(|p| p.0.iter().any(|&c| c < 128)).count();
        assert!(inked > 10_000, "reports/{stem}: the screenshot is blank");

        // Printed: a handful of pages, not one figure a page (a screen-only layout rule leaking
        // into print once made it 32); each load case's tables and view add about a page.
        let pdf = alone.path().join("print.pdf");
        let (_, log) = run_chromium(&exe, &page, &["--no-pdf-header-footer", &format!("--print-to-pdf={}", pdf.display())]);
        let bytes = std::fs::read(&pdf).unwrap_or_else(|e| panic!("reports/{stem}: no PDF ({e}); chromium said:\n{log}"));
        let pages = pdf_page_count(&bytes);
        let cases = wishbone::Design::load(&design).unwrap().loads.len();
        assert!((3..=20 + cases).contains(&pages), "reports/{stem} prints on {pages} pages ({cases} load cases)");
    }
}
