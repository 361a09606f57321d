//! The contract in the project (issue 25, item 7): every column the tables write is documented in
//! docs/columns.md and defined in the registry (`wishbone columns`); the README is a guide of at
//! most 450 lines; every link of the README and docs/ resolves; the picture of the hardpoints is
//! current; and no reference in src/, tests/ or the README points outside the project.

use crate::support::{on_ci, root, skip, stderr, stdout, wishbone};
use std::collections::BTreeSet;
use std::path::Path;

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The header of a CSV that `wishbone args…` writes.
fn header(args: &[&str]) -> Vec<String> {
    let o = wishbone(args);
    assert_eq!(o.status.code(), Some(0), "wishbone {args:?}: {}", stderr(&o));
    stdout(&o).lines().next().unwrap_or_default().split(',').map(str::to_string).collect()
}

/// Every column every table writes, from the tables themselves (not from the registry): the sweep
/// of each bundled design (with a rack sweep on the front ones, which adds Ackermann), the surface,
/// the roll, the loads and the sensitivity tables, and `check`'s design-position table.
fn written_columns() -> BTreeSet<String> {
    let mut all = BTreeSet::new();
    let bundled = crate::support::bundled_designs().into_iter().map(|d| format!("designs/{}", d.file_name().unwrap().to_string_lossy()));
    // And the car's example front corner (a bar on its rocker, as the bundled corners have).
    for rel in bundled.chain([crate::reference_arb::CAR_FRONT.to_string()]) {
        let front = read(&rel).contains("axle: front");
        let rack = if front { vec!["--rack", "-5,0,5"] } else { vec![] };
        all.extend(header(&[&["sweep", rel.as_str(), "--travel", "-5,0,5"], &rack[..]].concat()));
        all.extend(header(&[&["roll", rel.as_str(), "--roll", "-1,1"], &rack[..]].concat()));
        all.extend(header(&["surface", &rel, "--lambda", "-1,0,1"]));
        all.extend(header(&["sensitivity", &rel]));
        if read(&rel).contains("\nloads:") {
            all.extend(header(&["loads", &rel]));
        }
        let check = stdout(&wishbone(&["check", &rel]));
        let table = check.lines().skip_while(|l| *l != "Design position").skip(1).take_while(|l| !l.is_empty());
        all.extend(table.filter_map(|l| l.split_whitespace().next().map(str::to_string)));
    }
    // The car's table: its columns and the quantities its rows name.
    let car = stdout(&wishbone(&["car", "designs/fsae-car.yaml"]));
    all.extend(car.lines().next().unwrap_or_default().split(',').map(str::to_string));
    all.extend(car.lines().skip(1).filter_map(|l| l.split(',').next().map(str::to_string)));
    all
}

/// The columns docs/columns.md defines: the names in backticks in the first cell of a table row
/// whose last cell (the definition) is not empty.
fn documented(page: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in page.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").map(str::trim).collect();
        if cells.len() < 2 || cells.last().is_none_or(|d| d.len() < 3) {
            continue;
        }
        out.extend(cells[0].split('`').skip(1).step_by(2).map(str::to_string));
    }
    out
}

/// `wishbone columns`: name → (unit, definition) for every line that has both a name and a
/// definition.
fn registry() -> std::collections::BTreeMap<String, String> {
    let o = wishbone(&["columns"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut out = std::collections::BTreeMap::new();
    for line in stdout(&o).lines().filter(|l| l.starts_with("  ") && !l.starts_with("   ")) {
        let mut words = line.split_whitespace();
        let name = words.next().unwrap().to_string();
        // Name, unit (may be empty: then two spaces only), applies, definition: the definition is
        // what follows the applies column (character 62 on).
        let definition = line.chars().skip(62).collect::<String>().trim().to_string();
        out.insert(name, definition);
    }
    out
}

#[test]
fn every_written_column_is_documented_and_defined() {
    let written = written_columns();
    assert!(written.len() > 70, "{} columns found: {written:?}", written.len());
    let documented = documented(&read("docs/columns.md"));
    let registry = registry();
    let undocumented: Vec<&String> = written.iter().filter(|c| !documented.contains(*c)).collect();
    assert!(undocumented.is_empty(), "columns written but not defined in docs/columns.md: {undocumented:?}");
    let undefined: Vec<&String> = written.iter().filter(|c| registry.get(*c).is_none_or(|d| d.len() < 3)).collect();
    assert!(undefined.is_empty(), "columns written but without a definition in `wishbone columns`: {undefined:?}");
    // And the other way: nothing documented or listed that no table writes (a stale name).
    let stale: Vec<&String> = registry.keys().chain(&documented).filter(|c| !written.contains(*c)).collect();
    assert!(stale.is_empty(), "documented or listed, but no table writes them: {stale:?}");
}

/// `wishbone columns` gives each car quantity its unit and definition, as the car's table and
/// docs/columns.md have them (issue 22): the listing's car lines, not the sweep's of the same name.
#[test]
fn the_listing_gives_each_car_quantity_its_unit() {
    let o = wishbone(&["columns"]);
    let text = stdout(&o);
    let car = text.split("\nwishbone car").nth(1).expect("a car section in `wishbone columns`");
    let table = stdout(&wishbone(&["car", "designs/fsae-car.yaml"]));
    let page = read("docs/columns.md");
    let page = page.split("## `wishbone car`").nth(1).expect("a car section in docs/columns.md");
    for q in wishbone::car::Quantity::ALL {
        let lines: Vec<&str> = car.lines().filter(|l| l.split_whitespace().next() == Some(q.name())).collect();
        assert!(!lines.is_empty(), "{} is not in the listing's car section", q.name());
        let unit: String = lines[0].chars().skip(37).take(8).collect();
        assert!(lines.iter().any(|l| l.ends_with(q.definition())), "{}: {lines:?}", q.name());
        assert_eq!(unit.trim(), q.unit(), "{}", lines[0]);
        // The table's rows carry the same unit.
        let row = table.lines().find(|l| l.starts_with(&format!("{},", q.name()))).unwrap();
        assert!(row.ends_with(&format!(",{}", q.unit())), "{row}");
        // And the page documents it in its car section, with that unit.
        let doc = page
            .lines()
            .find(|l| l.starts_with("| `") && l.contains(&format!("`{}`", q.name())))
            .unwrap_or_else(|| panic!("{} undocumented", q.name()));
        let unit_cell = doc.trim_matches('|').split(" | ").nth(1).unwrap().trim();
        assert_eq!(unit_cell, q.unit(), "{doc}");
    }
}

/// `wishbone columns` gives each sweep column the unit the Parquet files carry.
#[test]
fn the_listing_gives_each_column_its_unit() {
    let o = wishbone(&["columns"]);
    let text = stdout(&o);
    for c in wishbone::columns::ALL {
        let line = text.lines().find(|l| l.split_whitespace().next() == Some(c.name)).unwrap_or_else(|| panic!("{}", c.name));
        assert_eq!(line.get(37..45).map(str::trim), Some(c.unit), "{line}");
        assert!(line.ends_with(c.definition), "{line}");
    }
}

#[test]
fn the_readme_is_a_guide_of_at_most_450_lines() {
    let readme = read("README.md");
    let n = readme.lines().count();
    assert!(n <= 450, "README.md has {n} lines: the reference belongs in docs/, the measurements in benches/README.md");
    // The guide points to every page of the reference.
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name.ends_with(".md") && name != "README.md" {
            assert!(readme.contains(&format!("(docs/{name})")), "the README does not link docs/{name}");
        }
    }
}

/// GitHub's anchor for a heading: lower case, links reduced to their text, punctuation dropped,
/// spaces to hyphens.
fn slug(heading: &str) -> String {
    let mut text = String::new();
    let mut rest = heading;
    while let Some(i) = rest.find("](") {
        text.push_str(&rest[..i]);
        rest = rest[i..].find(')').map(|j| &rest[i + j + 1..]).unwrap_or("");
    }
    text.push_str(rest);
    text.to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

#[test]
fn every_link_of_the_readme_and_docs_resolves() {
    let mut pages = vec!["README.md".to_string(), "benches/README.md".to_string()];
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name.ends_with(".md") {
            pages.push(format!("docs/{name}"));
        }
    }
    let mut broken = Vec::new();
    for page in &pages {
        let text = read(page);
        let dir = Path::new(page).parent().unwrap();
        let mut rest = text.as_str();
        while let Some(i) = rest.find("](") {
            rest = &rest[i + 2..];
            let target = &rest[..rest.find(')').unwrap_or(0)];
            if target.starts_with("http") || target.is_empty() {
                continue;
            }
            let (file, anchor) = target.split_once('#').unwrap_or((target, ""));
            let path = if file.is_empty() { root().join(page) } else { root().join(dir).join(file) };
            if !path.exists() {
                broken.push(format!("{page}: {target} (no such file)"));
                continue;
            }
            if !anchor.is_empty() {
                let heads: Vec<String> = std::fs::read_to_string(&path)
                    .unwrap()
                    .lines()
                    .filter(|l| l.starts_with('#'))
                    .map(|l| slug(l.trim_start_matches('#').trim()))
                    .collect();
                if !heads.iter().any(|h| h == anchor) {
                    broken.push(format!("{page}: {target} (no such heading: {heads:?})"));
                }
            }
        }
    }
    assert!(broken.is_empty(), "broken links:\n  {}", broken.join("\n  "));
}

/// The `wishbone render … --labels …` line of reports/regenerate.sh, as arguments (the picture's
/// path last, after `-o`).
fn labels_command() -> Vec<String> {
    let script = read("reports/regenerate.sh");
    let line =
        script.lines().find(|l| l.contains("render") && l.contains("--labels")).expect("reports/regenerate.sh draws the labelled picture");
    let words: Vec<String> = line.split_whitespace().skip_while(|w| !w.ends_with("wishbone")).skip(1).map(str::to_string).collect();
    assert_eq!(words[words.len() - 2], "-o", "{line}");
    words
}

#[test]
fn the_hardpoints_picture_is_current() {
    let args = labels_command();
    let committed = root().join(args.last().unwrap());
    assert!(committed.is_file(), "{} is missing (run reports/regenerate.sh)", committed.display());
    let t = tempfile::tempdir().unwrap();
    let fresh = t.path().join("hardpoints.png");
    let mut a: Vec<&str> = args[..args.len() - 1].iter().map(String::as_str).collect();
    a.push(fresh.to_str().unwrap());
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.args(&a).current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
    let o = crate::support::pin_adapter(&mut c).output().unwrap();
    if o.status.code() == Some(3) {
        assert!(!on_ci(), "no graphics adapter under CI: {}", stderr(&o));
        skip("no graphics adapter: docs/hardpoints.png was not compared (Debian: apt-get install mesa-vulkan-drivers)");
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (a, b) = (image::open(&committed).unwrap().to_rgba8(), image::open(&fresh).unwrap().to_rgba8());
    let tol = crate::render::TOLERANCE;
    let (c, _) = wishbone::picture::diff::compare(&a, &b, &tol).unwrap_or_else(|e| panic!("{}: {e}", committed.display()));
    assert!(c.within, "{} is not current (run reports/regenerate.sh): {}", committed.display(), c.summary(&tol));
}

/// `render --labels` draws over the picture, the same pixels every time, and is refused where
/// there are no hardpoints to name.
#[test]
fn labels_name_every_hardpoint() {
    let t = tempfile::tempdir().unwrap();
    let draw = |extra: &[&str], name: &str| {
        let out = t.path().join(name);
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_wishbone"));
        c.args(["render", "designs/fsae-front.yaml", "--view", "front", "--size", "640x480", "-o", out.to_str().unwrap()]).args(extra);
        c.current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
        let o = crate::support::pin_adapter(&mut c).output().unwrap();
        (o.status.code() != Some(3)).then(|| {
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            image::open(&out).unwrap().to_rgba8()
        })
    };
    let (Some(plain), Some(labelled), Some(again)) = (draw(&[], "plain.png"), draw(&["--labels"], "l.png"), draw(&["--labels"], "l2.png"))
    else {
        assert!(!on_ci(), "no graphics adapter under CI");
        skip("no graphics adapter: the labels were not drawn");
        return;
    };
    assert_eq!(labelled, again, "the same labels give the same pixels");
    // Nine names and the axes: thousands of pixels changed (the unit tests in src/render/labels.rs
    // check each label's place and ink).
    let changed = plain.pixels().zip(labelled.pixels()).filter(|(p, l)| p != l).count();
    assert!(changed > 9 * 200, "{changed} pixels changed by the labels");
    // `--labels` with the surface view is refused (exit 2): the surface has no hardpoints.
    let o = wishbone(&["render", "designs/fsae-front.yaml", "--surface", "camber", "--labels", "-o", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// The README's first session runs as written: each line of its `sh` block, in a folder holding a
/// copy of the FSAE corner as `my-corner.yaml`, exits 0 (the report: 0, or 3 without a graphics
/// adapter, outside CI), and `report/index.html` is there to open.
#[test]
fn the_readme_first_session_runs() {
    let readme = read("README.md");
    let at = readme.find("## A first session").expect("the README has a first session");
    let block = &readme[at..];
    let start = block.find("```sh\n").expect("an sh block") + "```sh\n".len();
    let end = start + block[start..].find("```").unwrap();
    let t = tempfile::tempdir().unwrap();
    std::fs::copy(root().join("designs/fsae-front.yaml"), t.path().join("my-corner.yaml")).unwrap();
    let mut ran = 0;
    for line in block[start..end].lines() {
        let command = line.split(" # ").next().unwrap().trim();
        let args: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(args.first(), Some(&"wishbone"), "{line}");
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_wishbone"));
        c.args(&args[1..]).current_dir(t.path()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
        let o = crate::support::pin_adapter(&mut c).output().unwrap();
        if o.status.code() == Some(3) && args[1] == "report" && !on_ci() {
            skip("no graphics adapter: the README's report line was not run with its views");
            continue;
        }
        assert_eq!(o.status.code(), Some(0), "`{command}`: {}", stderr(&o));
        ran += 1;
    }
    assert!(ran >= 4, "{ran} commands ran");
    if t.path().join("report").exists() {
        assert!(t.path().join("report/index.html").is_file());
    }
}

/// Every reference to the contract in src/, tests/ and the README points to a page of the project
/// (tools/respec.py rewrote the old references to the contract's sections): none is left, and
/// every equation the code cites by the seed's number is in docs/method.md under that number.
#[test]
fn every_reference_points_into_the_project() {
    let needle = concat!("SPEC ", "§");
    let method = read("docs/method.md");
    let mut stale = Vec::new();
    let mut files = vec![root().join("README.md"), root().join("benches/README.md")];
    let mut dirs = vec![root().join("src"), root().join("tests"), root().join("docs")];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| ["rs", "md", "html", "yaml", "sh"].iter().any(|k| x == *k)) {
                files.push(p);
            }
        }
    }
    files.sort();
    for p in &files {
        let Ok(text) = std::fs::read_to_string(p) else { continue };
        let rel = p.strip_prefix(root()).unwrap().display().to_string();
        for (i, line) in text.lines().enumerate() {
            if line.contains(needle) {
                stale.push(format!("{rel}:{}: {}", i + 1, line.trim()));
            }
            // An equation cited by the seed's number names docs/method.md, which must hold it.
            let eq = concat!("eq", ". 3.");
            let mut rest = line;
            while let Some(at) = rest.find(eq) {
                let before = &rest[..at];
                let number: String = rest[at + 4..].chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
                let number = number.trim_end_matches('.');
                if !before.ends_with("docs/method.md ") && !rel.starts_with("docs/") {
                    stale.push(format!("{rel}:{}: eq. {number} does not name docs/method.md", i + 1));
                }
                if !method.contains(&format!("({number})")) {
                    stale.push(format!("{rel}:{}: eq. {number} is not in docs/method.md", i + 1));
                }
                rest = &rest[at + 6..];
            }
        }
    }
    assert!(files.len() > 100, "{} files read", files.len());
    assert!(stale.is_empty(), "references outside the project (run tools/respec.py):\n  {}", stale.join("\n  "));
}
