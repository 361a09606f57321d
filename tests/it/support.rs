//! Shared helpers: the bundled designs, the reference adapter, running the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wishbone::design::{Axle, Design};
use wishbone::Corner;

use crate::reference::{RefDesign, RefVehicle};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Whether a file of `designs/` is a car file (docs/car.md), not a corner design: its name ends
/// in `-car.yaml`.
pub fn is_car_file(p: &Path) -> bool {
    p.file_name().is_some_and(|n| n.to_string_lossy().ends_with("-car.yaml"))
}

/// Every corner design in `designs/` (not the car files), sorted by name.
pub fn bundled_designs() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("designs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml") && !is_car_file(p))
        .collect();
    v.sort();
    assert!(v.len() >= 3, "designs/ should hold at least three designs");
    v
}

pub fn load(path: &Path) -> (Design, Corner) {
    wishbone::load(path).unwrap_or_else(|e| panic!("{e}"))
}

pub fn parse(yaml: &str) -> (Design, Corner) {
    let d = Design::parse(yaml, "test.yaml").unwrap_or_else(|e| panic!("{e}"));
    let c = Corner::new(&d).unwrap_or_else(|e| panic!("{e}"));
    (d, c)
}

/// The same design for the independent solver.
pub fn to_ref(d: &Design) -> RefDesign {
    let p = |p: wishbone::math::Point3| [p.x, p.y, p.z];
    let h = &d.hardpoints;
    RefDesign {
        front: d.axle == Axle::Front,
        upper_front: p(h.upper_front),
        upper_rear: p(h.upper_rear),
        upper_ball: p(h.upper_ball),
        lower_front: p(h.lower_front),
        lower_rear: p(h.lower_rear),
        lower_ball: p(h.lower_ball),
        tie_rod_inner: p(h.tie_rod_inner),
        tie_rod_outer: p(h.tie_rod_outer),
        wheel_center: p(d.wheel.center),
        radius: d.wheel.radius,
        rim_diameter: d.packaging.map(|p| p.rim_inner_diameter),
        camber_deg: d.wheel.camber_deg,
        toe_deg: d.wheel.toe_deg,
        vehicle: d.vehicle.map(|v| RefVehicle {
            wheelbase: v.wheelbase,
            cg_height: v.cg_height,
            brake_front_fraction: v.brake_front_fraction,
            drive_front_fraction: v.drive_front_fraction,
        }),
    }
}

/// The margin of every agreement tolerance over the worst disagreement measured on its grid: room
/// for another CPU's libm and for a reformulation that rounds differently, and still far below any
/// error that means something.
pub const AGREEMENT_MARGIN: f64 = 100.0;

/// What a column measured as exact may still move by: about an ulp of a 500 mm coordinate.
const AGREEMENT_FLOOR: f64 = 1e-15;

/// The tolerance of the row `name` of a table of measured worst disagreements:
/// [`AGREEMENT_MARGIN`] × the measured worst (at least an ulp-sized floor). A row missing from the
/// table is a failure: a new column gets measured before it is trusted.
pub fn agreement_tolerance(measured: &[(&str, f64)], name: &str) -> f64 {
    let worst = measured.iter().find(|m| m.0 == name).unwrap_or_else(|| panic!("no measured agreement for {name}")).1;
    AGREEMENT_MARGIN * worst.max(AGREEMENT_FLOOR)
}

/// Pins a child process to the adapter the goldens and committed reports were made with: the CPU
/// one (`WISHBONE_ADAPTER=cpu`) on Vulkan, unless the run was started with a `WGPU_BACKEND` of its
/// own. Through the child's environment only: the tests never write their own (see
/// `no_test_writes_the_process_environment`).
pub fn pin_adapter(c: &mut Command) -> &mut Command {
    c.env("WISHBONE_ADAPTER", "cpu");
    if std::env::var_os("WGPU_BACKEND").is_none() {
        c.env("WGPU_BACKEND", "vulkan");
    }
    c
}

/// The test threads run beside Mesa's and wgpu's, which read the environment (`getenv`): writing
/// it from a test (`set_var`, `remove_var`) is a data race with them, and `unsafe` from edition
/// 2024. What a child process needs goes to its `Command` (`.env`, `.env_remove`, [`pin_adapter`]);
/// what a renderer needs, to its constructor (`Renderer::with_backends`).
#[test]
fn no_test_writes_the_process_environment() {
    let banned = [concat!("env::set", "_var"), concat!("env::remove", "_var"), concat!("set", "_var("), concat!("remove", "_var(")];
    let mut found = Vec::new();
    for entry in std::fs::read_dir(root().join("tests/it")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for (i, line) in text.lines().enumerate() {
            if banned.iter().any(|b| line.contains(b)) {
                found.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "tests write the process environment:\n{}", found.join("\n"));
}

/// Runs the `wishbone` binary with `args` from the repository root.
pub fn wishbone(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wishbone")).args(args).current_dir(root()).env_remove("CI").output().expect("run wishbone")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The docs/design-file.md sample, as text, for tests that edit it.
pub fn sample_yaml() -> String {
    std::fs::read_to_string(root().join("designs/fsae-front.yaml")).unwrap()
}

/// A design's text before its `actuation` section, without the load and clearance targets that need
/// the `loads` and `packaging` sections after it: the linkage and its other targets, to add an
/// actuation of one's own to.
pub fn before_actuation(yaml: &str) -> String {
    let head = yaml.split("actuation:").next().unwrap_or(yaml);
    head.lines()
        .filter(|l| {
            !["max_member_force_n", "max_pickup_force_n", "wheel_clearance_mm", "link_clearance_mm"]
                .contains(&l.trim_start().split(':').next().unwrap_or(""))
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

/// A design's text without its `loads` section and the load targets (for tests that move the
/// geometry so far that a case's pose would leave the reachable range).
pub fn without_loads(yaml: &str) -> String {
    without_sections(yaml, &["loads"], &["max_member_force_n", "max_pickup_force_n"])
}

/// `yaml` without the top-level `sections` and without the target lines (indented) that start
/// with one of `targets`.
fn without_sections(yaml: &str, sections: &[&str], targets: &[&str]) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in yaml.lines() {
        if line.starts_with("  ") && targets.iter().any(|c| line.trim_start().starts_with(c)) {
            continue;
        }
        if sections.iter().any(|s| line.strip_prefix(s).is_some_and(|rest| rest.starts_with(':'))) {
            skipping = true;
            continue;
        }
        if skipping && !line.starts_with(' ') && !line.starts_with('#') && !line.is_empty() {
            skipping = false;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Whether this run is under CI (`CI` set, and not `false` or `0`).
pub fn on_ci() -> bool {
    std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// Skips the calling test for `reason`, visibly: a `SKIPPED <test>: <reason>` line in the plain
/// `cargo test` output. Under CI a skip is a failure.
///
/// Why a direct write: libtest captures what `println!`/`eprintln!` print in a passing test (it
/// swaps the macros' output), and it has no run-time "ignored"; a write to the process's stderr
/// handle is not captured, so the line shows in every run, beside the `ok` the harness reports.
pub fn skip(reason: &str) {
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("a test");
    assert!(!on_ci(), "{test} cannot run under CI: {reason}");
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "SKIPPED {test}: {reason}");
}

/// A design's text without its `actuation` section, the `loads` it carries, and the targets on
/// either.
pub fn without_actuation(yaml: &str) -> String {
    const ACTUATION_TARGETS: [&str; 9] = [
        "rocker_deg",
        "damper_length",
        "damper_compression",
        "motion_ratio",
        "wheel_rate",
        "ride_rate",
        "ride_frequency",
        "max_member_force_n",
        "max_pickup_force_n",
    ];
    without_sections(yaml, &["actuation", "loads"], &ACTUATION_TARGETS)
}

/// Every bundled design's linkage without its spring and damper (for the tests whose reference
/// solves the arms, knuckle and tie rod alone; `actuation.rs` checks the rocker's own edges): the
/// path it came from, the design and its corner.
pub fn bundled_linkages() -> Vec<(PathBuf, Design, Corner)> {
    bundled_designs()
        .into_iter()
        .map(|p| {
            let text = without_actuation(&std::fs::read_to_string(&p).unwrap());
            let d = Design::parse(&text, &p.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
            let c = Corner::new(&d).unwrap_or_else(|e| panic!("{e}"));
            (p, d, c)
        })
        .collect()
}

/// Every file under `dir`, relative, sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    fn walk(base: &Path, d: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                out.push(p.strip_prefix(base).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// The text of an HTML fragment with its tags dropped and the entities the page's escaper writes
/// read back (`&amp;` last, so an escaped entity stays as written).
pub fn html_text(html: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in html.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.replace("&#x2f;", "/")
        .replace("&#x27;", "'")
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}
