//! CI-native outputs (issue 14): `targets.xml` (JUnit) read back by real JUnit readers (quick-xml
//! here, Python's `junitparser` where `.ci/run` installed it), `summary.md` parsed as GitHub-flavoured
//! Markdown (pulldown-cmark) and snapshotted, `check --junit` agreeing with the report's file.

use crate::support::{on_ci, root, skip, stderr, wishbone};
use quick_xml::events::Event;
use std::collections::BTreeMap;
use std::path::Path;

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-ci-test-").tempdir().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A JUnit document as a reader sees it.
#[derive(Debug, Default)]
pub struct Junit {
    /// Attributes of the root `testsuites`.
    pub root: BTreeMap<String, String>,
    /// Attributes of each `testsuite`.
    pub suites: Vec<BTreeMap<String, String>>,
    pub properties: BTreeMap<String, String>,
    pub cases: Vec<Case>,
}

#[derive(Debug, Default, Clone)]
pub struct Case {
    pub name: String,
    pub classname: String,
    /// The `failure` element's `message`, when there is one.
    pub failure: Option<String>,
    pub failure_text: String,
    pub system_out: String,
}

/// Parses JUnit XML with quick-xml (a well-formedness error is a panic naming it).
pub fn parse_junit(xml: &str) -> Junit {
    let mut r = quick_xml::Reader::from_str(xml);
    r.config_mut().check_end_names = true;
    let mut j = Junit::default();
    let mut stack: Vec<String> = Vec::new();
    let attrs = |e: &quick_xml::events::BytesStart| -> BTreeMap<String, String> {
        e.attributes()
            .map(|a| {
                let a = a.expect("a well-formed attribute");
                (String::from_utf8(a.key.as_ref().to_vec()).unwrap(), a.unescape_value().expect("an escaped value").into_owned())
            })
            .collect()
    };
    loop {
        let ev = r.read_event().unwrap_or_else(|e| panic!("targets.xml is not well-formed at {}: {e}", r.buffer_position()));
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                let a = attrs(e);
                match name.as_str() {
                    "testsuites" => j.root = a,
                    "testsuite" => j.suites.push(a),
                    "property" => {
                        j.properties.insert(a["name"].clone(), a["value"].clone());
                    }
                    "testcase" => j.cases.push(Case {
                        name: a.get("name").cloned().unwrap_or_default(),
                        classname: a.get("classname").cloned().unwrap_or_default(),
                        ..Default::default()
                    }),
                    "failure" => j.cases.last_mut().expect("a failure inside a testcase").failure = Some(a["message"].clone()),
                    _ => {}
                }
                if matches!(ev, Event::Start(_)) {
                    stack.push(name);
                }
            }
            Event::Text(t) => {
                let text = t.unescape().unwrap().into_owned();
                match stack.last().map(String::as_str) {
                    Some("failure") => j.cases.last_mut().unwrap().failure_text.push_str(&text),
                    Some("system-out") => j.cases.last_mut().unwrap().system_out.push_str(&text),
                    _ => assert!(text.trim().is_empty(), "stray text {text:?}"),
                }
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
    j
}

#[test]
fn check_junit_is_read_back_with_the_counts_and_the_failure() {
    let t = tmp();
    let xml_path = t.path().join("targets.xml");
    let o = wishbone(&["check", "tests/data/impossible-target.yaml", "--junit", s(&xml_path)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let xml = std::fs::read_to_string(&xml_path).unwrap();
    let j = parse_junit(&xml);
    assert_eq!(j.root["tests"], "3");
    assert_eq!(j.root["failures"], "1");
    assert_eq!(j.suites.len(), 1);
    assert_eq!((j.suites[0]["tests"].as_str(), j.suites[0]["failures"].as_str()), ("3", "1"));
    assert_eq!(j.properties["file"], "tests/data/impossible-target.yaml");
    assert_eq!(j.properties["sha256"].len(), 64);
    // One test case per target, in file order.
    let names: Vec<&str> = j.cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["camber_gain_deg_per_mm over design", "toe_deg over travel", "camber_deg over design"]);
    assert_eq!(j.cases[1].classname, "wishbone.impossible-target.travel");
    assert!(j.cases[..2].iter().all(|c| c.failure.is_none()));
    let msg = j.cases[2].failure.as_deref().expect("the camber target fails");
    // The library's own number, to the displayed digits: camber at design is −1.5 deg.
    let (d, c) = crate::support::load(&root().join("tests/data/impossible-target.yaml"));
    let camber = c.metrics_at(0.0, 0.0).unwrap().camber_deg;
    // At the report's digits for degrees (three decimals), the same as the page and summary.md.
    assert!(msg.starts_with(&format!("camber_deg over design: found {camber:.3} deg, required 5.000 … 6.000 deg")), "{msg}");
    assert!(msg.contains(&format!("{:.3} deg below the minimum", 5.0 - camber)), "{msg}");
    assert!(msg.contains(&format!("; worst {camber:.3} deg at design")), "{msg}");
    assert_eq!(j.cases[2].failure_text, msg);
    assert!(j.cases[1].system_out.starts_with("PASS: found "), "{}", j.cases[1].system_out);
    // A travel target names the pose of its worst value: a pose of the travel sweep, rack 0.
    let out = &j.cases[1].system_out;
    assert!(out.contains("; required -0.100 … 0.100 deg; worst "), "{out}");
    let travel = d.default_travel();
    let at: f64 = out
        .split(" at travel ")
        .nth(1)
        .and_then(|t| t.strip_suffix(" mm, rack 0.00 mm"))
        .unwrap_or_else(|| panic!("{out}"))
        .parse()
        .unwrap();
    let toe: Vec<f64> = travel.iter().map(|&t| c.metrics_at(t, 0.0).unwrap().toe_deg).collect();
    let worst = toe.iter().copied().fold(f64::NAN, |w, v| if w.is_nan() || (v.abs() > w.abs()) { v } else { w });
    let i = toe.iter().position(|&v| v == worst).unwrap();
    assert!((travel[i] - at).abs() < 0.005, "the worst toe is at travel {}: {out}", travel[i]);
    assert_eq!(j.properties["design"], d.name);

    // Same inputs, same bytes; a passing design writes no failure.
    let again = t.path().join("again.xml");
    wishbone(&["check", "tests/data/impossible-target.yaml", "--junit", s(&again)]);
    assert_eq!(std::fs::read(&again).unwrap(), xml.as_bytes());
    let ok = t.path().join("ok.xml");
    let o = wishbone(&["check", "designs/fsae-front.yaml", "--junit", s(&ok)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = parse_junit(&std::fs::read_to_string(&ok).unwrap());
    let (fd, fc) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let n = wishbone::sweep::evaluate_targets(&fd, &fc).unwrap().len();
    assert!(n >= 3);
    assert_eq!((j.root["tests"].clone(), j.root["failures"].as_str()), (n.to_string(), "0"));
    assert_eq!(j.cases.len(), n);
    assert!(j.cases.iter().all(|c| c.failure.is_none()));

    // Never over the input; a bad path is exit 2 with the path named.
    let o = wishbone(&["check", "designs/fsae-front.yaml", "--junit", "designs/fsae-front.yaml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("refusing to write over the input"), "{}", stderr(&o));
    let o = wishbone(&["check", "designs/fsae-front.yaml", "--junit", s(&t.path().join("no/such/dir/t.xml"))]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn junit_escapes_what_a_design_name_holds() {
    let t = tmp();
    let yaml = crate::support::sample_yaml().replacen("name:", "name: \"<b>&'x\\u0001\" #", 1);
    let design = t.path().join("odd.yaml");
    std::fs::write(&design, yaml).unwrap();
    let out = t.path().join("t.xml");
    let o = wishbone(&["check", s(&design), "--junit", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = parse_junit(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(j.properties["design"], "<b>&'x", "escaped, and the control character left out");
}

/// What `junitparser` read: (tests, failures, [(case name, failure message)]).
pub(crate) type JunitCounts = (usize, usize, Vec<(String, Option<String>)>);

/// Runs Python's `junitparser` (installed by `.ci/run`) on `path`.
pub(crate) fn junitparser(path: &Path) -> Option<JunitCounts> {
    let script = r#"
import json, sys
from junitparser import JUnitXml, Failure
xml = JUnitXml.fromfile(sys.argv[1])
cases = []
for suite in xml:
    for case in suite:
        msgs = [r.message for r in case.result if isinstance(r, Failure)]
        cases.append([case.name, msgs[0] if msgs else None])
print(json.dumps({"tests": xml.tests, "failures": xml.failures, "cases": cases}))
"#;
    let have = std::process::Command::new("python3").args(["-c", "import junitparser"]).output();
    if !have.is_ok_and(|o| o.status.success()) {
        skip("Python's junitparser is not installed (.ci/run installs it: python3 -m pip install junitparser)");
        return None;
    }
    let o = std::process::Command::new("python3").args(["-c", script, s(path)]).output().unwrap();
    assert!(o.status.success(), "junitparser: {}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cases =
        v["cases"].as_array().unwrap().iter().map(|c| (c[0].as_str().unwrap().to_string(), c[1].as_str().map(str::to_string))).collect();
    Some((v["tests"].as_u64().unwrap() as usize, v["failures"].as_u64().unwrap() as usize, cases))
}

#[test]
fn report_targets_xml_is_read_by_junitparser_and_matches_check() {
    let t = tmp();
    let dir = t.path().join("r");
    let o = wishbone(&["report", "tests/data/impossible-target.yaml", "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let xml_path = dir.join("targets.xml");
    let check_xml = t.path().join("check.xml");
    wishbone(&["check", "tests/data/impossible-target.yaml", "--junit", s(&check_xml)]);
    assert_eq!(std::fs::read(&xml_path).unwrap(), std::fs::read(&check_xml).unwrap(), "report and check write the same JUnit");
    let j = parse_junit(&std::fs::read_to_string(&xml_path).unwrap());
    let Some((tests, failures, cases)) = junitparser(&xml_path) else { return };
    assert_eq!((tests, failures), (3, 1));
    assert_eq!(cases.len(), j.cases.len());
    for ((name, msg), c) in cases.iter().zip(&j.cases) {
        assert_eq!(name, &c.name);
        assert_eq!(msg, &c.failure);
    }
}

/// A Markdown document's structure as a reader sees it: headings, paragraphs' text, tables (rows of
/// cells) and links, one line each.
pub fn markdown_outline(md: &str) -> String {
    use pulldown_cmark::{Event as E, Options, Parser, Tag, TagEnd};
    let mut out = String::new();
    let mut text = String::new();
    let mut row: Vec<String> = Vec::new();
    for ev in Parser::new_ext(md, Options::ENABLE_TABLES) {
        match ev {
            E::Start(Tag::Link { dest_url, .. }) => {
                out.push_str(&format!("link {dest_url}\n"));
            }
            E::Text(t) => text.push_str(&t),
            E::Code(t) => text.push_str(&format!("`{t}`")),
            E::SoftBreak | E::HardBreak => text.push(' '),
            E::End(TagEnd::Heading(level)) => out.push_str(&format!("{level:?} {}\n", std::mem::take(&mut text))),
            E::End(TagEnd::Paragraph) => out.push_str(&format!("p {}\n", std::mem::take(&mut text))),
            E::End(TagEnd::Item) => out.push_str(&format!("item {}\n", std::mem::take(&mut text))),
            E::End(TagEnd::TableCell) => row.push(std::mem::take(&mut text)),
            E::End(TagEnd::TableHead) | E::End(TagEnd::TableRow) => {
                out.push_str(&format!("row {}\n", std::mem::take(&mut row).join(" | ")))
            }
            E::Start(Tag::Table(align)) => out.push_str(&format!("table {} columns\n", align.len())),
            E::Html(h) | E::InlineHtml(h) => panic!("summary.md holds raw HTML: {h}"),
            _ => {}
        }
    }
    out
}

#[test]
fn summary_md_parses_as_gfm_and_matches_its_snapshot() {
    let t = tmp();
    let dir = t.path().join("r");
    let o = wishbone(&["report", "designs/fsae-front.yaml", "--baseline", "designs/road-front.yaml", "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    let outline = markdown_outline(&md);
    // A job summary cannot follow a link into the artifact: without --link-base, no links; the
    // files are named, and each one named is in the folder.
    assert!(!outline.contains("\nlink "), "summary.md links without --link-base:\n{outline}");
    let named = files_named(&outline);
    assert!(
        ["index.html", "report.png", "summary.json", "sweep.csv", "targets.xml", "corner.glb"]
            .iter()
            .all(|f| named.contains(&f.to_string())),
        "{named:?}"
    );
    for f in &named {
        assert!(dir.join(f).is_file(), "summary.md names {f}, which the folder lacks");
    }
    // The targets table: a header and one row per target, each with its mark.
    let rows: Vec<&str> = outline.lines().filter(|l| l.starts_with("row ✅") || l.starts_with("row ❌")).collect();
    let (fd, fc) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    assert_eq!(rows.len(), wishbone::sweep::evaluate_targets(&fd, &fc).unwrap().len(), "{outline}");
    // The key metrics with the baseline and the delta: camber's delta is the difference of the two designs'.
    let (_, a) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let (_, b) = crate::support::load(&root().join("designs/road-front.yaml"));
    let (ca, cb) = (a.metrics_at(0.0, 0.0).unwrap().camber_deg, b.metrics_at(0.0, 0.0).unwrap().camber_deg);
    let camber_row = outline.lines().find(|l| l.contains("`camber_deg`")).expect("a camber row");
    let cells: Vec<&str> = camber_row.trim_start_matches("row ").split(" | ").collect();
    let num = |c: &str| c.parse::<f64>().unwrap();
    assert!((num(cells[1]) - ca).abs() <= 0.0005 && (num(cells[2]) - cb).abs() <= 0.0005, "{camber_row}");
    assert!((num(cells[3]) - (ca - cb)).abs() <= 0.0011, "{camber_row}");

    // The snapshot: the document's structure; UPDATE_SNAPSHOTS=1 rewrites it.
    let snap = root().join("tests/data/summary-md-fsae-front-vs-road-front.txt");
    let outline = outline.replace(&crate::support::load(&root().join("designs/fsae-front.yaml")).0.content_hash(), "SHA256");
    let outline = outline.replace(env!("CARGO_PKG_VERSION"), "VERSION");
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&snap, &outline).unwrap();
    }
    let want = std::fs::read_to_string(&snap).unwrap_or_default();
    assert_eq!(outline, want, "summary.md's structure changed (UPDATE_SNAPSHOTS=1 to accept):\n{outline}");

    // Without a baseline: no baseline columns.
    let dir2 = t.path().join("r2");
    let o = wishbone(&["report", "designs/fsae-front.yaml", "--no-3d", "--quiet", "-o", s(&dir2)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let plain = markdown_outline(&std::fs::read_to_string(dir2.join("summary.md")).unwrap());
    assert!(plain.contains("row Quantity | Full droop -30 mm | Design | Full bump +30 mm | Rack -30 mm | Rack +30 mm | Unit\n"), "{plain}");
    assert!(!plain.contains("Baseline"));
}

/// The files the Files section names: each item's leading `FILE`.
fn files_named(outline: &str) -> Vec<String> {
    let files = &outline[outline.find("H2 Files\n").expect("a Files section")..];
    files.lines().filter_map(|l| l.strip_prefix("item `")).map(|l| l[..l.find('`').unwrap()].to_string()).collect()
}

/// `--link-base URL`: each file of the Files section is a link to `URL/FILE` (one `/` between,
/// whether or not the URL ends in one), and only those; a base that cannot take a file name is
/// refused with exit 2, naming the flag, before anything is written.
#[test]
fn summary_md_links_its_files_under_link_base_only() {
    let t = tmp();
    let dir = t.path().join("r");
    let o = wishbone(&[
        "report",
        "designs/fsae-rear.yaml",
        "--no-3d",
        "--quiet",
        "--link-base",
        "https://ci.example.org/runs/7/report/",
        "-o",
        s(&dir),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let outline = markdown_outline(&std::fs::read_to_string(dir.join("summary.md")).unwrap());
    let links: Vec<&str> = outline.lines().filter_map(|l| l.strip_prefix("link ")).collect();
    let named = files_named(&outline);
    let want: Vec<String> = named.iter().map(|f| format!("https://ci.example.org/runs/7/report/{f}")).collect();
    assert_eq!(links, want, "{outline}");
    assert_eq!(named.len(), 7, "{outline}");
    for f in &named {
        assert!(dir.join(f).is_file(), "summary.md links {f}, which the folder lacks");
    }
    // The rest of the document is the same as without the flag.
    let plain_dir = t.path().join("plain");
    let o = wishbone(&["report", "designs/fsae-rear.yaml", "--no-3d", "--quiet", "-o", s(&plain_dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let plain = markdown_outline(&std::fs::read_to_string(plain_dir.join("summary.md")).unwrap());
    let strip = |o: &str| {
        o.lines()
            .filter(|l| !l.starts_with("link ") && !l.starts_with("p The report folder") && !l.starts_with("p In the report folder"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&outline), strip(&plain));

    for bad in ["report", "ftp://h/x", "https://h/a b", "https://h/x?run=7", "https://h/(x)"] {
        let out = t.path().join("bad");
        let o = wishbone(&["report", "designs/fsae-rear.yaml", "--no-3d", "--quiet", "--link-base", bad, "-o", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "--link-base {bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--link-base"), "{}", stderr(&o));
        assert!(!out.exists(), "a report was written with --link-base {bad}");
    }
}

/// A table row of the outline whose first cell is `label`, its cells.
fn md_row<'a>(outline: &'a str, label: &str) -> Vec<&'a str> {
    let line = outline
        .lines()
        .find(|l| l.strip_prefix("row ").is_some_and(|r| r.starts_with(&format!("{label} |"))))
        .unwrap_or_else(|| panic!("no row `{label}` in\n{outline}"));
    line["row ".len()..].split(" | ").collect()
}

/// summary.md's spring and roll numbers are the library's: the motion ratio, wheel rate and ride
/// frequency at design (the travel sweep's pose 0), the roll camber and roll-centre migration from
/// the axle's roll points at 0 and ±3°, the roll centre's height at design; at the report's digits
/// (src/format.rs). A design without an actuation has no spring table.
#[test]
fn summary_md_carries_the_spring_and_roll_numbers() {
    use wishbone::format::fixed;
    let t = tmp();
    for (file, spring) in [("designs/fsae-front.yaml", true), ("designs/road-front.yaml", true), ("designs/fsae-rear.yaml", true)] {
        let dir = t.path().join(file.replace('/', "-"));
        let o = wishbone(&["report", file, "--no-3d", "--quiet", "-o", s(&dir)]);
        assert!(o.status.code().is_some_and(|c| c <= 1), "{}", stderr(&o));
        let outline = markdown_outline(&std::fs::read_to_string(dir.join("summary.md")).unwrap());
        let (_, corner) = crate::support::load(&root().join(file));
        // The design pose, as `wishbone sweep` writes its row at travel 0, rack 0.
        let at = &corner.metrics_at(0.0, 0.0).unwrap();
        assert!(outline.contains("H2 Spring at design\n") == spring, "{file}: {outline}");
        if spring {
            let a = at.actuation.unwrap();
            assert_eq!(md_row(&outline, "Motion ratio (damper / wheel)")[1], fixed(a.motion_ratio, ""), "{file}");
            assert_eq!(md_row(&outline, "Wheel rate")[1], fixed(a.wheel_rate_n_per_mm.unwrap(), "N/mm"), "{file}");
            // The rear corner has no sprung mass of its own (its car gives it): no ride frequency.
            if let Some(f) = a.ride_frequency_hz {
                assert_eq!(md_row(&outline, "Ride frequency")[1], fixed(f, "Hz"), "{file}");
            }
            assert_eq!(md_row(&outline, "Wheel rate")[2], "N/mm");
        }
        assert!(outline.contains("H2 Axle in roll\n"), "{file}");
        let p0 = corner.roll_point(0.0, 0.0).unwrap();
        let (up, down) = (corner.roll_point(3.0, 0.0).unwrap(), corner.roll_point(-3.0, 0.0).unwrap());
        let cell = |label: &str| md_row(&outline, label)[1].to_string();
        assert_eq!(cell("Roll camber, outer wheel"), fixed(p0.roll_camber_right_deg_per_deg, "deg/deg"), "{file}");
        assert_eq!(cell("Roll camber, inner wheel"), fixed(p0.roll_camber_left_deg_per_deg, "deg/deg"), "{file}");
        let lateral = (up.roll_center_y_mm().unwrap() - down.roll_center_y_mm().unwrap()) / 6.0;
        let vertical = (up.roll_center_height_mm.unwrap() - p0.roll_center_height_mm.unwrap()) / 3.0;
        assert_eq!(cell("Roll-centre migration, lateral"), fixed(lateral, "mm/deg"), "{file}");
        assert_eq!(cell("Roll-centre migration, vertical"), fixed(vertical, "mm/deg"), "{file}");
        assert_eq!(cell("Roll-centre height at design (kinematic)"), fixed(at.roll_center_z_mm, "mm"), "{file}");
    }
}

/// The fenced ```yaml block that follows the line `marker` in the README, parsed.
fn readme_yaml(marker: &str) -> serde_yaml::Value {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let at = readme.find(marker).unwrap_or_else(|| panic!("the README has no `{marker}`"));
    let rest = &readme[at..];
    let start = rest.find("```yaml\n").expect("a yaml block after the marker") + "```yaml\n".len();
    let end = rest[start..].find("```").unwrap() + start;
    serde_yaml::from_str(&rest[start..end]).unwrap_or_else(|e| panic!("the README's {marker} snippet is not YAML: {e}"))
}

/// A scratch checkout for a recipe: `designs/` (fsae-front.yaml replaced by `design`), and a `bin/`
/// with the binary under test as `wishbone`.
fn checkout(design: &str) -> tempfile::TempDir {
    let t = tmp();
    std::fs::create_dir_all(t.path().join("designs")).unwrap();
    for e in std::fs::read_dir(root().join("designs")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, t.path().join("designs").join(p.file_name().unwrap())).unwrap();
    }
    std::fs::copy(root().join(design), t.path().join("designs/fsae-front.yaml")).unwrap();
    std::fs::create_dir(t.path().join("bin")).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_wishbone"), t.path().join("bin/wishbone")).unwrap();
    t
}

/// The lines of a script that a test can run: `apt-get update` is left out, each `apt-get install`
/// is checked (its packages must be installed: `.ci/run` installs them) and left out, and
/// `cargo install … wishbone` is left out (the binary under test is on PATH).
fn runnable(script: &str) -> String {
    let mut out = String::new();
    for line in script.lines() {
        let l = line.trim().trim_start_matches("sudo ");
        if l.starts_with("apt-get update") {
            continue;
        }
        if let Some(args) = l.strip_prefix("apt-get install") {
            let packages: Vec<&str> = args.split_whitespace().filter(|a| !a.starts_with('-')).collect();
            assert_eq!(packages, ["mesa-vulkan-drivers", "libvulkan1"], "the recipe installs the two Debian packages");
            let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
            for p in packages {
                assert!(ci.contains(p), ".ci/run does not install {p}, which the README's recipe needs");
                let o = std::process::Command::new("dpkg").args(["-s", p]).output();
                if !o.is_ok_and(|o| o.status.success()) {
                    skip(&format!("the Debian package {p} is not installed"));
                }
            }
            continue;
        }
        // The install, bare or behind the cache's test (`test -x … || cargo install …`).
        if let Some(i) = l.find("cargo install") {
            assert!(l.ends_with(" wishbone"), "{l}");
            assert!(i == 0 || l[..i].trim_end().ends_with("||"), "only a cache test may come before the install: {l}");
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// Runs `script` as a CI runner's bash does (`-eo pipefail`) in `dir`: the exit status and stdout.
fn sh(dir: &Path, script: &str, env: &[(&str, &Path)]) -> (i32, String) {
    let path = format!("{}:{}", dir.join("bin").display(), std::env::var("PATH").unwrap_or_default());
    let mut c = std::process::Command::new("bash");
    c.args(["--noprofile", "--norc", "-eo", "pipefail", "-c", script]).current_dir(dir).env("PATH", path).env_remove("CI");
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr))
}

/// Plays the README's GitHub Actions job: (the job's exit status, the job summary written).
fn github_job(dir: &Path) -> Option<(i32, String)> {
    let wf = readme_yaml("GitHub Actions (");
    let steps = wf["jobs"]["report"]["steps"].as_sequence().expect("jobs.report.steps");
    let summary = dir.join("step-summary.md");
    std::fs::write(&summary, "").unwrap();
    let mut failed = 0;
    let (mut uploaded, mut reported) = (false, false);
    for step in steps {
        let always = step["if"].as_str() == Some("always()");
        if failed != 0 && !always {
            continue;
        }
        if let Some(uses) = step["uses"].as_str() {
            if uses.starts_with("actions/checkout") {
                continue;
            }
            let with = &step["with"];
            if uses.starts_with("actions/upload-artifact") {
                let p = dir.join(with["path"].as_str().unwrap());
                assert!(p.join("index.html").is_file() && p.join("summary.md").is_file(), "the artifact's folder is a report");
                uploaded = true;
            } else if uses.starts_with("actions/cache") {
                assert_eq!(with["path"].as_str(), Some("~/.cargo/bin/wishbone"), "the cache keeps the installed binary");
                assert!(with["key"].as_str().is_some_and(|k| k.starts_with("wishbone-")));
            } else if uses.starts_with("mikepenz/action-junit-report") {
                let p = dir.join(with["report_paths"].as_str().unwrap());
                let j = parse_junit(&std::fs::read_to_string(&p).unwrap());
                assert!(!j.cases.is_empty());
                reported = true;
            } else {
                panic!("the recipe uses {uses}, which this test does not know");
            }
            continue;
        }
        let script = runnable(step["run"].as_str().expect("a run step"));
        let (code, out) = sh(dir, &script, &[("GITHUB_STEP_SUMMARY", &summary)]);
        if step["name"].as_str() == Some("Report") && std::fs::read_to_string(dir.join("report-status")).is_ok_and(|s| s.trim() == "3") {
            assert!(!on_ci(), "no graphics adapter under CI: {out}");
            skip("no graphics adapter (Debian: apt-get install mesa-vulkan-drivers libvulkan1)");
            return None;
        }
        if code != 0 {
            failed = code;
        }
    }
    assert!(uploaded && reported, "the artifact and the test report are always published");
    Some((failed, std::fs::read_to_string(&summary).unwrap()))
}

/// Plays the README's GitLab CI job: (its exit status, its log).
fn gitlab_job(dir: &Path) -> (i32, String) {
    let ci = readme_yaml("GitLab CI (");
    let job = &ci["suspension-report"];
    let lines = |k: &str| job[k].as_sequence().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect::<Vec<_>>().join("\n");
    let script = runnable(&format!("{}\n{}", lines("before_script"), lines("script")));
    let (code, log) = sh(dir, &script, &[]);
    assert_eq!(job["artifacts"]["when"].as_str(), Some("always"));
    for p in job["artifacts"]["paths"].as_sequence().unwrap() {
        assert!(dir.join(p.as_str().unwrap()).join("index.html").is_file(), "the artifact's folder is a report");
    }
    let junit = dir.join(job["artifacts"]["reports"]["junit"].as_str().unwrap());
    assert!(!parse_junit(&std::fs::read_to_string(junit).unwrap()).cases.is_empty());
    (code, log)
}

#[test]
fn the_readme_ci_recipes_run() {
    // A design that meets its targets: the jobs pass and the summary is the report's summary.md.
    let t = checkout("designs/fsae-front.yaml");
    let Some((code, summary)) = github_job(t.path()) else { return };
    assert_eq!(code, 0, "{summary}");
    assert_eq!(summary, std::fs::read_to_string(t.path().join("report/summary.md")).unwrap());
    assert!(t.path().join("report/views/iso.png").is_file(), "the recipe's report has its 3D views");
    let t = checkout("designs/fsae-front.yaml");
    let (code, log) = gitlab_job(t.path());
    assert_eq!(code, 0, "{log}");
    assert!(log.contains("# wishbone report: "), "the job's log shows the summary: {log}");

    // One that misses a target: both jobs fail with 1, after publishing the report and its summary.
    let t = checkout("tests/data/impossible-target.yaml");
    let (code, summary) = github_job(t.path()).unwrap();
    assert_eq!(code, 1);
    assert!(summary.contains("❌ **2 of 3 targets met**"), "{summary}");
    let t = checkout("tests/data/impossible-target.yaml");
    let (code, log) = gitlab_job(t.path());
    assert_eq!(code, 1, "{log}");
    assert!(log.contains("❌ fail"), "{log}");
}
