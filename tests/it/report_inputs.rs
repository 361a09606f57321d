//! The report for a reader (issue 25): every input of the design file on the page with its line,
//! each quantity at full droop, design and full bump (and at the rack's ends) rather than a bare
//! range, and one number policy across the page, the sheet, `summary.md` and `targets.xml`.

use crate::support::html_text;
use std::path::Path;
use std::process::Command;
use wishbone::design::{BarRate, Design, Drive};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `wishbone report DESIGN --no-3d` into a fresh folder.
fn report(design: &str) -> tempfile::TempDir {
    let t = tempfile::Builder::new().prefix("wishbone-inputs-test-").tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_wishbone"))
        .args(["report", design, "--no-3d", "--quiet", "-o"])
        .arg(t.path().join("r"))
        .current_dir(root())
        .env_remove("CI")
        .output()
        .unwrap();
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&o.stderr));
    t
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The text between `<section id="ID"` and its `</section>`.
fn section<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<section id=\"{id}\"")).unwrap_or_else(|| panic!("no section {id}"));
    let end = html[start..].find("</section>").unwrap() + start;
    &html[start..end]
}

/// A table row's cells, their tags stripped and `&#x2f;`-style entities read back.
fn cells(row: &str) -> Vec<String> {
    row.split("<td")
        .skip(1)
        .map(|c| {
            let c = &c[c.find('>').unwrap() + 1..];
            html_text(c.split("</td>").next().unwrap())
        })
        .collect()
}

/// Every number in `s`, as read.
fn numbers(s: &str) -> Vec<f64> {
    s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e')).filter_map(|t| t.parse().ok()).collect()
}

/// The 1-based line of the dotted `key` in `src`, found here without the product's locator: each
/// part of the key is looked for inside the block (or on the flow line) of the part before it.
fn line_in(src: &str, key: &str) -> Option<usize> {
    let lines: Vec<&str> =
        src.lines().map(|l| if l.trim_start().starts_with('#') { "" } else { l.split(" #").next().unwrap_or(l) }).collect();
    let has_key = |text: &str, k: &str| {
        text.match_indices(k).any(|(i, _)| {
            let before = text[..i].chars().last();
            let after = text[i + k.len()..].trim_start().chars().next();
            matches!(before, None | Some(' ' | '{' | ',')) && after == Some(':')
        })
    };
    let indent = |l: &str| l.len() - l.trim_start().len();
    let (mut from, mut to) = (0, lines.len());
    let mut found = None;
    for part in key.split('.') {
        let at = (from..to).find(|&i| {
            let text = lines[i];
            // Inside the parent's block: its own line (flow) or a deeper-indented one.
            has_key(if found == Some(i) { &text[indent(text)..] } else { text }, part)
                && match found {
                    None => indent(text) == 0,
                    Some(f) => f == i || indent(text) > indent(lines[f]),
                }
        })?;
        let parent_indent = indent(lines[at]);
        let end = (at + 1..lines.len()).find(|&i| !lines[i].trim().is_empty() && indent(lines[i]) <= parent_indent).unwrap_or(lines.len());
        found = Some(at);
        (from, to) = (at, end);
    }
    found.map(|i| i + 1)
}

/// What the parsed design holds, walked field by field: (key, the numbers or the text).
fn design_values(d: &Design) -> Vec<(String, Result<Vec<f64>, String>)> {
    let p = |v: &wishbone::math::Point3| Ok(vec![v.x, v.y, v.z]);
    let mut out: Vec<(String, Result<Vec<f64>, String>)> =
        vec![("name".into(), Err(d.name.clone())), ("axle".into(), Err(d.axle.as_str().into()))];
    for (name, v) in d.hardpoints.named() {
        out.push((format!("hardpoints.{name}"), p(&v)));
    }
    let w = &d.wheel;
    out.push(("wheel.center".into(), p(&w.center)));
    for (k, v) in [("radius", w.radius), ("width", w.width), ("camber_deg", w.camber_deg), ("toe_deg", w.toe_deg)] {
        out.push((format!("wheel.{k}"), Ok(vec![v])));
    }
    out.push(("travel.bump".into(), Ok(vec![d.travel.bump])));
    out.push(("travel.droop".into(), Ok(vec![d.travel.droop])));
    if let Some(r) = d.rack {
        out.push(("rack.travel".into(), Ok(vec![r.min, r.max])));
    }
    if let Some(v) = d.vehicle {
        out.push(("vehicle.wheelbase".into(), Ok(vec![v.wheelbase])));
        out.push(("vehicle.cg_height".into(), Ok(vec![v.cg_height])));
        // A rear corner may leave it out (then it has no use, and the page does not list it).
        if d.axle == wishbone::design::Axle::Front || line_in(d.source(), "vehicle.brake_front_fraction").is_some() {
            out.push(("vehicle.brake_front_fraction".into(), Ok(vec![v.brake_front_fraction])));
        }
        if let Some(d) = v.drive_front_fraction {
            out.push(("vehicle.drive_front_fraction".into(), Ok(vec![d])));
        }
    }
    if let Some(a) = &d.actuation {
        out.push(("actuation.driven_by".into(), Err(a.driven_by.as_str().into())));
        match a.drive {
            Drive::Rocker(r) => {
                out.push(("actuation.kind".into(), Err("rocker".into())));
                out.push(("actuation.rod_outer".into(), p(&r.rod_outer)));
                let (a0, a1) = (r.axis[0], r.axis[1]);
                out.push(("actuation.rocker_axis".into(), Ok(vec![a0.x, a0.y, a0.z, a1.x, a1.y, a1.z])));
                out.push(("actuation.rocker_rod".into(), p(&r.rocker_rod)));
                out.push(("actuation.rocker_damper".into(), p(&r.rocker_damper)));
            }
            Drive::Direct { damper_outer } => {
                out.push(("actuation.kind".into(), Err("direct".into())));
                out.push(("actuation.damper_outer".into(), p(&damper_outer)));
            }
        }
        out.push(("actuation.damper_chassis".into(), p(&a.damper_chassis)));
        for (k, v) in [
            ("spring_rate_n_per_mm", a.spring_rate_n_per_mm),
            ("sprung_mass_kg", a.sprung_mass_kg),
            ("tyre_rate_n_per_mm", a.tyre_rate_n_per_mm),
        ] {
            if let Some(v) = v {
                out.push((format!("actuation.{k}"), Ok(vec![v])));
            }
        }
        if let Some((lo, hi)) = a.damper_length {
            out.push(("actuation.damper_length".into(), Ok(vec![lo, hi])));
        }
        if let Some(b) = &a.anti_roll_bar {
            let key = |k: &str| format!("actuation.anti_roll_bar.{k}");
            out.push((key("driven_by"), Err(b.driven_by.as_str().into())));
            out.push((key("link_outer"), p(&b.link_outer)));
            let (a0, a1) = (b.lever_axis[0], b.lever_axis[1]);
            out.push((key("lever_axis"), Ok(vec![a0.x, a0.y, a0.z, a1.x, a1.y, a1.z])));
            out.push((key("lever_end"), p(&b.lever_end)));
            match b.rate {
                BarRate::Given { nm_per_deg } => out.push((key("rate_nm_per_deg"), Ok(vec![nm_per_deg]))),
                BarRate::Shaft(s) => {
                    for (k, v) in [
                        ("outer_diameter", s.outer_diameter),
                        ("inner_diameter", s.inner_diameter),
                        ("length", s.length),
                        ("shear_modulus_gpa", s.shear_modulus_gpa),
                    ] {
                        out.push((key(&format!("shaft.{k}")), Ok(vec![v])));
                    }
                }
            }
        }
    }
    for t in &d.targets {
        let key = format!("targets.{}", t.quantity);
        // The damper's stroke target comes from `actuation.damper_length`, not from `targets`.
        if line_in(d.source(), &key).is_some() {
            out.push((key, Ok(vec![t.min, t.max])));
        }
    }
    if let Some(pk) = &d.packaging {
        for (k, v) in [
            ("rim_inner_diameter", pk.rim_inner_diameter),
            ("tyre.diameter", pk.tyre_diameter),
            ("tyre.width", pk.tyre_width),
            ("tubes", pk.tubes),
            ("ball_joints", pk.ball_joints),
        ] {
            out.push((format!("packaging.{k}"), Ok(vec![v])));
        }
    }
    for c in &d.loads {
        let (f, m) = (c.force, c.moment_nm);
        out.push((format!("loads.{}.force", c.name), Ok(vec![f.x, f.y, f.z])));
        out.push((format!("loads.{}.moment", c.name), Ok(vec![m.x, m.y, m.z])));
        out.push((format!("loads.{}.travel", c.name), Ok(vec![c.travel])));
        if d.axle == wishbone::design::Axle::Front {
            out.push((format!("loads.{}.rack", c.name), Ok(vec![c.rack])));
        }
    }
    out
}

/// Every key of the file itself that holds a value (a scalar or a sequence), read as plain YAML:
/// `travel.bump`, `actuation.anti_roll_bar.shaft.length`, `targets.toe_deg.range`. What the file
/// says, apart from what the parsed design (or [`design_values`]) thinks it holds.
fn file_keys(src: &str) -> Vec<String> {
    fn walk(v: &serde_yaml::Value, key: &str, out: &mut Vec<String>) {
        match v {
            serde_yaml::Value::Mapping(m) => {
                for (k, v) in m {
                    let k = k.as_str().unwrap_or_else(|| panic!("{key}: a key that is not text"));
                    walk(v, &if key.is_empty() { k.to_string() } else { format!("{key}.{k}") }, out);
                }
            }
            _ => out.push(key.to_string()),
        }
    }
    let mut out = Vec::new();
    walk(&serde_yaml::from_str(src).unwrap(), "", &mut out);
    out
}

/// Issue 25, item 2: each value of the parsed design is on the page, in the Inputs section, on the
/// row of its key, with the line the key is on in the file (or `default` where the file leaves it
/// out), and the section has no row the design does not account for.
#[test]
fn every_input_of_the_design_is_on_the_page_with_its_line() {
    for file in ["designs/fsae-front.yaml", "designs/fsae-rear.yaml", "designs/road-front.yaml"] {
        let t = report(file);
        let html = read(&t.path().join("r/index.html"));
        let inputs = section(&html, "inputs");
        let rows: Vec<Vec<String>> = inputs.split("<tr>").skip(1).map(cells).filter(|c| !c.is_empty()).collect();
        let (d, _) = crate::support::load(&root().join(file));
        let expected = design_values(&d);
        for (key, want) in &expected {
            let row = rows.iter().find(|r| r[0] == *key).unwrap_or_else(|| panic!("{file}: no Inputs row for {key}"));
            match want {
                Ok(nums) => assert_eq!(&numbers(&row[1]), nums, "{file}: {key} shows {:?}", row[1]),
                Err(text) => assert_eq!(&row[1], text, "{file}: {key}"),
            }
            let line = line_in(d.source(), key).map_or_else(|| "default".to_string(), |l| l.to_string());
            assert_eq!(row[3], line, "{file}: {key}'s line");
        }
        assert_eq!(rows.len(), expected.len(), "{file}: rows {:?}", rows.iter().map(|r| &r[0]).collect::<Vec<_>>());
        // And each key of the file has its row (or, inside a target, its target's row): a section
        // the page and the walk above both leave out (the anti-roll bar's, the packaging's, once)
        // fails here.
        for key in file_keys(d.source()) {
            let covered = rows.iter().any(|r| r[0] == key || (key.starts_with("targets.") && key.starts_with(&format!("{}.", r[0]))));
            assert!(covered, "{file}: the file's {key} has no Inputs row");
        }
        // The units of the numbers people check against a drawing.
        let unit = |k: &str| rows.iter().find(|r| r[0] == k).map(|r| r[2].clone());
        assert_eq!(unit("hardpoints.upper_ball").as_deref(), Some("mm"));
        assert_eq!(unit("wheel.camber_deg").as_deref(), Some("deg"));
    }
}

/// Issue 25, item 3: the key metrics at full droop, design and full bump and at the rack's two
/// ends, the same digits on the page, in `summary.md` and on the sheet; the targets' found and
/// required text the same in `targets.xml`, `summary.md` and on the page, with the worst value's pose;
/// no `-0` and no exponent noise in any of them.
#[test]
fn one_number_policy_across_page_sheet_markdown_and_junit() {
    let file = "designs/fsae-front.yaml";
    let t = report(file);
    let dir = t.path().join("r");
    let (html, md, xml) = (read(&dir.join("index.html")), read(&dir.join("summary.md")), read(&dir.join("targets.xml")));
    let (design, corner) = crate::support::load(&root().join(file));
    let travel = wishbone::sweep::Sweep::travel(&corner, &design).unwrap();
    let rack = wishbone::sweep::Sweep::rack(&corner, &design).unwrap().unwrap();
    let a = wishbone::report::analyse(&design, &corner, &travel, Some(&rack)).unwrap();

    // The poses are the sweeps' ends, and each value is the library's at that pose.
    let camber = a.quantity(wishbone::columns::Col::Camber).unwrap();
    let at = |tr: f64, r: f64| corner.metrics_at(tr, r).unwrap().camber_deg;
    assert_eq!(camber.droop, Some(at(-design.travel.droop, 0.0)));
    assert_eq!(camber.bump, Some(at(design.travel.bump, 0.0)));
    let (r0, r1) = (design.rack.unwrap().min, design.rack.unwrap().max);
    assert!((camber.rack_min.unwrap() - at(0.0, r0)).abs() < 1e-12 && (camber.rack_max.unwrap() - at(0.0, r1)).abs() < 1e-12);
    assert!(camber.droop != camber.bump, "camber changes over travel on this design");

    // The sheet's cells, the page's key-metric row and summary.md's row hold the same text.
    let (heads, sheet_rows) = wishbone::report::sheet::metric_cells(&a, None);
    assert_eq!(heads, ["droop -30", "design", "bump +30", "rack -30", "rack +30"]);
    let metrics = section(&html, "metrics");
    // The section holds the key metrics alone (every quantity is in the appendix).
    let key_table = metrics;
    let page_rows: Vec<Vec<String>> = key_table.split("<tr>").skip(1).map(cells).filter(|c| !c.is_empty()).collect();
    let md_rows: Vec<Vec<String>> = md
        .lines()
        .skip_while(|l| !l.starts_with("## Key metrics"))
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .filter(|l| l.starts_with("| ") && l.contains("(`"))
        .map(|l| l.trim_matches('|').split(" | ").map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(sheet_rows.len(), page_rows.len());
    assert_eq!(md_rows.len(), page_rows.len());
    for ((sheet, page), md) in sheet_rows.iter().zip(&page_rows).zip(&md_rows) {
        // Page: label, unit, droop, design, bump, travel range, rack −, rack +, rack range.
        let page_cells = [&page[2], &page[3], &page[4], &page[6], &page[7]];
        assert_eq!(sheet.1.iter().collect::<Vec<_>>(), page_cells, "{}: sheet vs page", sheet.0);
        let md_cells: Vec<&String> = md[1..6].iter().collect();
        assert_eq!(md_cells, page_cells, "{}: summary.md vs page", sheet.0);
    }

    // Targets: the JUnit text is the page's and summary.md's.
    let j = crate::ci::parse_junit(&xml);
    let targets = section(&html, "targets");
    for c in &j.cases {
        let out = c.system_out.strip_prefix("PASS: found ").or_else(|| c.system_out.strip_prefix("FAIL: found ")).unwrap();
        let (found, rest) = out.split_once("; required ").unwrap();
        let (required, worst) = rest.split_once("; worst ").unwrap_or((rest, ""));
        let quantity = c.name.split(" over ").next().unwrap();
        // Per-unit precision, the unit's decimals on every number (the page's policy, not six
        // significant digits).
        let unit = found.rsplit(' ').next().unwrap();
        let want = match unit {
            "mm" => 2,
            "deg" => 3,
            "deg/mm" => 4,
            "N" => 1,
            u => panic!("a target in {u}"),
        };
        for n in format!("{found} {required}").split([' ', '…']).filter(|t| t.parse::<f64>().is_ok()) {
            assert_eq!(n.split_once('.').map_or(0, |(_, d)| d.len()), want, "{quantity}: `{n}` in {out}");
        }
        let page = targets.split("<tr").find(|r| r.contains(&format!("<code>{quantity}</code>"))).map(cells).unwrap();
        assert!(page.contains(&found.to_string()) && page.contains(&required.to_string()), "{quantity}: {page:?} vs {out}");
        let md_row = md.lines().find(|l| l.contains(&format!("`{quantity}`")) && l.contains("pass")).unwrap();
        let unescape = |s: &str| s.replace('\\', "");
        assert!(unescape(md_row).contains(found) && unescape(md_row).contains(required), "{md_row} vs {out}");
        assert!(!worst.is_empty(), "{quantity}: the worst value and its pose");
        if c.name.ends_with("over travel") {
            assert!(worst.contains(" at travel ") && worst.ends_with(" mm"), "{worst}");
            // The pose is the sweep's row with the worst value.
            let tr: f64 = worst.split(" at travel ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
            assert!(tr >= -design.travel.droop && tr <= design.travel.bump, "{worst}");
        }
    }
    assert!(xml.contains("toe_deg over travel") && xml.contains("in case "), "a load target names its case:\n{xml}");

    // No −0 and no exponent noise in any number for people.
    for (what, text) in [("index.html", crate::report::without_images(&html)), ("summary.md", md.clone()), ("targets.xml", xml.clone())] {
        for tok in text.split(|c: char| c.is_whitespace() || "|<>,;()[]\"=:".contains(c)) {
            if let Ok(v) = tok.parse::<f64>() {
                assert!(!(tok.starts_with('-') && v == 0.0), "{what}: `{tok}` is a negative zero");
                assert!(!tok.contains('e'), "{what}: `{tok}` in exponent form");
            }
        }
    }
}
