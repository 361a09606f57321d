//! The car report (`wishbone report CAR.yaml`, docs/car.md): the car page's numbers are
//! `wishbone car`'s, the baseline's deltas are value − baseline, the views show the car with its
//! roll centres where the car's solution puts them, the PDF carries the car's pages, bad car files
//! are exit 2 and a failing car target fails targets.xml (exit 1, the report still written).

use crate::support::{root, stderr, stdout, wishbone};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("wishbone-car-report-").tempdir().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn report(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wishbone"));
    c.arg("report").args(args).current_dir(root()).env_remove("CI").env("XDG_RUNTIME_DIR", std::env::temp_dir());
    crate::support::pin_adapter(&mut c);
    c.output().expect("run wishbone")
}

const CAR: &str = "designs/fsae-car.yaml";

/// A car file in `dir` with the bundled corners (absolute paths) and `mass`/`targets` as given.
fn car_file(dir: &Path, name: &str, total_kg: f64, targets: &str) -> PathBuf {
    let d = root().join("designs");
    let yaml = format!(
        "name: {name}\nfront: {}\nrear: {}\nmass:\n  total_kg: {total_kg}\n  cg: [-760, 0, 280]\n  unsprung_front_kg: 9\n  unsprung_rear_kg: 10\nlateral_g: [0.5, 1.0, 1.5]\n{targets}",
        d.join("fsae-front.yaml").display(),
        d.join("fsae-rear.yaml").display()
    );
    let p = dir.join(format!("{name}.yaml"));
    std::fs::write(&p, yaml).unwrap();
    p
}

/// `wishbone car FILE`'s rows: (quantity, axle, lateral_g) → value (the CSV's text parsed).
fn car_rows(file: &str) -> BTreeMap<(String, String, String), Option<f64>> {
    let o = wishbone(&["car", file]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    stdout(&o)
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            ((f[0].to_string(), f[1].to_string(), f[2].to_string()), f[3].parse::<f64>().ok())
        })
        .collect()
}

/// The rows of the page's table `id`: each `data-quantity` with its cells' `data-value`s.
fn page_table(html: &str, id: &str) -> Vec<(String, Vec<Option<f64>>)> {
    let start = html.find(&format!("<table id=\"{id}\">")).unwrap_or_else(|| panic!("no table {id}"));
    let table = &html[start..start + html[start..].find("</table>").unwrap()];
    table
        .split("<tr data-quantity=\"")
        .skip(1)
        .map(|row| {
            let name = row[..row.find('"').unwrap()].to_string();
            let values = row
                .split("data-value=\"")
                .skip(1)
                .map(|c| {
                    let v = &c[..c.find('"').unwrap()];
                    (!v.is_empty()).then(|| v.parse::<f64>().unwrap_or_else(|e| panic!("{name}: {v:?}: {e}")))
                })
                .collect();
            (name, values)
        })
        .collect()
}

/// Two numbers of summary.json equal to the last bit but one: serde_json's parser (without its
/// `float_roundtrip` feature) may land one unit in the last place off the written digits.
fn json_same(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a == b || (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs()),
        (a, b) => a == b,
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every number of the car page's quantities and cornering states is `wishbone car`'s, exactly
/// (its full-precision value); the rounded text beside it is that value at the unit's decimals;
/// and summary.json holds the same rows.
#[test]
fn the_car_pages_numbers_are_wishbone_cars() {
    let t = tmp();
    let dir = t.path().join("car");
    let o = report(&[CAR, "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = car_rows(CAR);
    let html = read(&dir.join("index.html"));
    let quantities = page_table(&html, "car-quantities");
    assert_eq!(quantities.len(), 23, "{quantities:?}");
    let mut compared = 0;
    for (name, cells) in &quantities {
        assert_eq!(cells.len(), 3, "{name}");
        for (axle, v) in ["front", "rear", "car"].iter().zip(cells) {
            let want = rows.get(&(name.clone(), axle.to_string(), String::new()));
            match want {
                Some(w) => {
                    assert_eq!(v, w, "{name} ({axle})");
                    compared += 1;
                }
                None => assert!(v.is_none(), "{name} ({axle}): the page has {v:?}, wishbone car nothing"),
            }
        }
    }
    assert_eq!(compared, 10 + 2 * 13);
    // The cornering states: a column per (g, axle), body roll in the front column.
    let states = page_table(&html, "car-states");
    let gs = ["0.5", "1", "1.5"];
    for (name, cells) in &states {
        assert_eq!(cells.len(), 6, "{name}");
        for (k, g) in gs.iter().enumerate() {
            for (j, axle) in ["front", "rear"].iter().enumerate() {
                let key = |a: &str| (name.clone(), a.to_string(), g.to_string());
                let want = rows.get(&key(axle)).or_else(|| rows.get(&key("car")).filter(|_| j == 0));
                assert_eq!(cells[2 * k + j], want.copied().flatten(), "{name} at {g} g ({axle})");
            }
        }
    }
    assert_eq!(states.len(), 9);
    // The shown text is the value rounded: the roll gradient at deg/g's three decimals.
    let rg = rows[&("roll_gradient_deg_per_g".into(), "car".into(), String::new())].unwrap();
    assert!(html.contains(&format!("\">{:.3}</td>", rg)), "roll gradient {rg}");
    // summary.json: every row of `wishbone car`, at full precision.
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    let q = json["quantities"].as_array().unwrap();
    assert_eq!(q.len(), rows.len());
    for r in q {
        let g = r["lateral_g"].as_f64().map_or(String::new(), |g| format!("{g}"));
        let key = (r["quantity"].as_str().unwrap().to_string(), r["axle"].as_str().unwrap().to_string(), g);
        assert!(json_same(r["value"].as_f64(), rows[&key]), "{key:?}: {} vs {:?}", r["value"], rows[&key]);
    }
}

/// With `--baseline`, every quantity has the baseline car's value (its own `wishbone car`'s) and
/// the delta value − baseline, on the page and in summary.json.
#[test]
fn baseline_deltas_are_value_minus_baseline() {
    let t = tmp();
    let heavy = car_file(t.path(), "heavy", 320.0, "");
    let dir = t.path().join("compare");
    let o = report(&[CAR, "--baseline", s(&heavy), "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (main, base) = (car_rows(CAR), car_rows(s(&heavy)));
    let html = read(&dir.join("index.html"));
    assert!(html.contains("heavy"), "the page names the baseline");
    let mut differ = 0;
    for (name, cells) in page_table(&html, "car-quantities") {
        assert_eq!(cells.len(), 9, "{name}");
        for (k, axle) in ["front", "rear", "car"].iter().enumerate() {
            let key = (name.clone(), axle.to_string(), String::new());
            let (v, b, d) = (cells[3 * k], cells[3 * k + 1], cells[3 * k + 2]);
            assert_eq!(v, main.get(&key).copied().flatten(), "{key:?}");
            assert_eq!(b, base.get(&key).copied().flatten(), "{key:?} baseline");
            match (v, b) {
                (Some(v), Some(b)) => {
                    assert_eq!(d, Some(v - b), "{key:?}: delta");
                    differ += usize::from(v != b);
                }
                _ => assert_eq!(d, None, "{key:?}"),
            }
        }
    }
    assert!(differ >= 10, "a heavier car changes many quantities: {differ}");
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    assert_eq!(json["baseline"]["name"], "heavy");
    for r in json["quantities"].as_array().unwrap().iter().filter(|r| r["lateral_g"].is_null()) {
        let (v, b, d) = (r["value"].as_f64(), r["baseline"].as_f64(), r["delta"].as_f64());
        // Each of the three parsed to within an ulp: the delta to within a few of the operands'.
        match (v, b, d) {
            (Some(v), Some(b), Some(d)) => assert!((d - (v - b)).abs() <= 4.0 * f64::EPSILON * v.abs().max(b.abs()), "{r}"),
            (v, b, d) => assert!(d.is_none() && (v.is_none() || b.is_none()), "{r}"),
        }
    }
}

/// The views are there, not blank, the side view as wide as the page's slot; each roll centre of
/// the car's solution, projected with the view's camera, lands on the roll centres' colour; the
/// corner reports are under front/ and rear/, linked relatively.
#[test]
fn the_views_show_the_roll_centres_where_the_car_puts_them() {
    use wishbone::report::car::{self, views};
    use wishbone::scene::{palette, View};
    let t = tmp();
    let dir = t.path().join("car");
    let o = report(&[CAR, "--quiet", "-o", s(&dir)]);
    if o.status.code() == Some(3) {
        assert!(!crate::support::on_ci(), "no graphics adapter under CI: {}", stderr(&o));
        crate::support::skip("no graphics adapter (Debian: apt-get install mesa-vulkan-drivers libvulkan1)");
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let analysis = car::analyse(wishbone::car::Car::load(&root().join(CAR)).unwrap()).unwrap();
    let scene = views::scene(&analysis).unwrap();
    // The car's solution's roll centres: at each axle's x, on the centre line, roll_center_height_mm above z_g.
    let v = &analysis.values;
    let rc_at = |a: &wishbone::car::AxleValues| wishbone::math::Point3::new(a.x_mm, 0.0, v.ground_z_mm + a.roll_center_height_mm);
    let rc = palette::ROLL_CENTER.map(|c| (c * 255.0).round() as i32);
    for (view, file, size) in [(View::Front, views::FRONT, views::PAGE_FRONT_SIZE), (View::Side, views::SIDE, views::PAGE_SIDE_SIZE)] {
        let img = image::open(dir.join(format!("views/{file}.png"))).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), size, "{file}");
        let colours: std::collections::BTreeSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 50, "{file}: {} colours, blank?", colours.len());
        let cam = views::camera(&scene, view, size);
        for (name, p) in [("front", rc_at(&v.front)), ("rear", rc_at(&v.rear))] {
            let q = cam.project(&p);
            let (x, y) = (((q.x + 1.0) / 2.0 * size.0 as f64) as i32, ((1.0 - q.y) / 2.0 * size.1 as f64) as i32);
            // The front view: the front roll centre is nearer the camera; the rear one is behind it
            // on the same vertical (the roll axis joins them), so both lie on the colour.
            let near = (-4..=4)
                .flat_map(|dy| (-4..=4).map(move |dx| (x + dx, y + dy)))
                .filter(|&(px, py)| px >= 0 && py >= 0 && px < size.0 as i32 && py < size.1 as i32)
                .any(|(px, py)| {
                    let c = img.get_pixel(px as u32, py as u32).0;
                    (0..3).all(|i| (c[i] as i32 - rc[i]).abs() <= 40)
                });
            assert!(near, "{file}: no roll-centre colour within 4 px of the {name} roll centre at ({x}, {y})");
        }
    }
    let html = read(&dir.join("index.html"));
    // (minijinja writes `/` in an attribute as `&#x2f;`, which a browser reads as `/`.)
    let html = html.replace("&#x2f;", "/");
    for link in ["href=\"front/index.html\"", "href=\"rear/index.html\"", "href=\"views/car-side.png\""] {
        assert!(html.contains(link), "{link}");
    }
    assert!(!html.contains("href=\"/") && !html.contains("file:"), "links stay inside the folder");
    for f in ["front/index.html", "rear/index.html", "front/report.pdf", "rear/summary.json", "report.png", "charts/car-loads.png"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    // The sheet is A4 at 150 dpi, with its resolution stored.
    let png = std::fs::read(dir.join("report.png")).unwrap();
    assert!(wishbone::report::sheet::chunk_types(&png).any(|c| c == b"pHYs"));
    assert_eq!(image::load_from_memory(&png).unwrap().to_rgb8().dimensions(), wishbone::report::sheet::SIZE);
    // Same inputs, same bytes.
    let again = t.path().join("again");
    assert_eq!(report(&[CAR, "--quiet", "-o", s(&again)]).status.code(), Some(0));
    for f in crate::support::listing(&dir) {
        assert!(std::fs::read(dir.join(&f)).unwrap() == std::fs::read(again.join(&f)).unwrap(), "{f} differs between two runs");
    }
}

/// report.pdf: the car's page first (its name, the quantities, the cornering states), then each
/// axle's pages.
#[test]
fn the_pdf_has_the_car_pages_then_the_axles() {
    let t = tmp();
    let dir = t.path().join("car");
    let o = report(&[CAR, "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let Ok(out) = Command::new("pdftotext").args(["-layout", s(&dir.join("report.pdf")), "-"]).output() else {
        crate::support::skip("pdftotext is not installed (Debian: poppler-utils)");
        return;
    };
    let text = String::from_utf8_lossy(&out.stdout).split_whitespace().collect::<Vec<_>>().join(" ");
    let at = |s: &str| text.find(s).unwrap_or_else(|| panic!("the PDF lacks {s:?}: {text}"));
    let order = [
        "Sample FSAE car",
        "The car's quantities at design",
        "roll_gradient_deg_per_g [deg/g]",
        "lltd_front_pct [%]",
        "Cornering states",
        "Sample FSAE front left",
        "Sample FSAE rear left",
    ];
    let places: Vec<usize> = order.iter().map(|s| at(s)).collect();
    assert!(places.windows(2).all(|w| w[0] < w[1]), "out of order: {order:?} at {places:?}");
    let rows = car_rows(CAR);
    let lltd = rows[&("lltd_front_pct".into(), "car".into(), String::new())].unwrap();
    at(&format!("lltd_front_pct [%] {lltd:.1}"));
}

/// Bad input is exit 2 with the file and the key: a car file with an unknown key, a corner
/// baseline for a car, a car baseline for a corner; and nothing is written.
#[test]
fn bad_car_files_are_exit_2() {
    let t = tmp();
    let good = car_file(t.path(), "good", 290.0, "");
    let bad = t.path().join("bad.yaml");
    std::fs::write(&bad, read(&good).replace("lateral_g:", "spoiler: 3\nlateral_g:")).unwrap();
    let dir = t.path().join("out");
    let o = report(&[s(&bad), "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("bad.yaml") && stderr(&o).contains("spoiler"), "{}", stderr(&o));
    let o = report(&[s(&good), "--baseline", "designs/fsae-front.yaml", "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("fsae-front.yaml") && stderr(&o).contains("car file"), "{}", stderr(&o));
    let o = report(&["designs/fsae-front.yaml", "--baseline", s(&good), "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("good.yaml") && stderr(&o).contains("car file"), "{}", stderr(&o));
    assert!(!dir.exists(), "nothing written on bad input");
}

/// A car target that fails: exit 1, the report written, targets.xml has the car's suite with the
/// failing case (and the corners' suites beside it), summary.json says so.
#[test]
fn a_failing_car_target_fails_targets_xml() {
    let t = tmp();
    let car = car_file(t.path(), "strict", 290.0, "targets:\n  lltd_front_pct: [30, 45]\n  ride_frequency_hz: [2.5, 3.5]\n");
    let dir = t.path().join("out");
    let o = report(&[s(&car), "--no-3d", "--quiet", "-o", s(&dir)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let xml = read(&dir.join("targets.xml"));
    let car_suite = &xml[xml.find("<testsuite name=\"strict car targets\"").expect("the car's suite")..];
    let car_suite = &car_suite[..car_suite.find("</testsuite>").unwrap()];
    assert!(car_suite.contains("tests=\"3\" failures=\"1\""), "{car_suite}");
    let lltd = &car_suite[car_suite.find("name=\"lltd_front_pct (car)\"").expect("the lltd case")..];
    assert!(lltd[..lltd.find("</testcase>").unwrap()].contains("<failure"), "{lltd}");
    let ride = &car_suite[car_suite.find("name=\"ride_frequency_hz (front)\"").unwrap()..];
    assert!(!ride[..ride.find("</testcase>").unwrap()].contains("<failure"), "{ride}");
    assert_eq!(xml.matches("<testsuite ").count(), 3, "the car's and each corner's");
    assert!(xml.contains("<testsuites name=\"wishbone targets\" tests=\"14\" failures=\"1\""), "{}", &xml[..200]);
    let json: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    let failing: Vec<&str> =
        json["targets"].as_array().unwrap().iter().filter(|t| t["pass"] == false).map(|t| t["quantity"].as_str().unwrap()).collect();
    assert_eq!(failing, ["lltd_front_pct"]);
    assert!(read(&dir.join("index.html")).contains("FAIL"));
}
