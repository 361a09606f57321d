//! wishbone used as a hostile user would: outputs through links, into devices, over its own inputs;
//! reports killed midway and written four at a time; closed pipes and full disks; huge, deep and
//! binary inputs under a memory limit; absurd geometry and grids. Each test asserts the exit status,
//! the message and that nothing was lost.

use crate::support::{root, sample_yaml, stderr, stdout};
use std::os::unix::fs::{symlink, FileTypeExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_wishbone")
}

/// The binary with `args`, run in `dir`, stdin closed, never under CI's rules (the tests decide).
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(exe())
        .args(args)
        .current_dir(dir)
        .env_remove("CI")
        .env("WGPU_BACKEND", std::env::var("WGPU_BACKEND").unwrap_or_else(|_| "vulkan".into()))
        .stdin(Stdio::null())
        .output()
        .expect("run wishbone")
}

/// A scratch folder holding a copy of the sample design as `d.yaml`.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let t = tempfile::Builder::new().prefix("wishbone-hostile-").tempdir().unwrap();
    let design = t.path().join("d.yaml");
    std::fs::write(&design, sample_yaml()).unwrap();
    (t, design)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

use crate::support::listing;

fn assert_code(o: &Output, code: i32, what: &str) {
    assert_eq!(o.status.code(), Some(code), "{what}: exit {:?}\n{}", o.status.code(), stderr(o));
    assert!(!stderr(o).contains("panicked"), "{what} panicked:\n{}", stderr(o));
}

// --- outputs ------------------------------------------------------------------------------------

#[test]
fn an_output_through_a_link_writes_the_file_it_names() {
    let (t, _) = scratch();
    let dir = t.path();
    symlink("real.csv", dir.join("link.csv")).unwrap();
    let o = run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "link.csv"]);
    assert_code(&o, 0, "sweep -o link");
    assert!(std::fs::symlink_metadata(dir.join("link.csv")).unwrap().file_type().is_symlink(), "the link is still a link");
    assert!(std::fs::read_to_string(dir.join("real.csv")).unwrap().starts_with("travel_mm,"));
    // A dangling link: the file it names is created, as a shell's `>` does.
    std::fs::create_dir(dir.join("sub")).unwrap();
    symlink("sub/new.csv", dir.join("dangling.csv")).unwrap();
    assert_code(&run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "dangling.csv"]), 0, "sweep -o dangling link");
    assert!(std::fs::read_to_string(dir.join("sub/new.csv")).unwrap().starts_with("travel_mm,"));
    assert!(std::fs::symlink_metadata(dir.join("dangling.csv")).unwrap().file_type().is_symlink());
    // An existing file keeps its permissions when replaced.
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(dir.join("real.csv"), std::fs::Permissions::from_mode(0o600)).unwrap();
    assert_code(&run_in(dir, &["sweep", "d.yaml", "--travel", "1", "-o", "link.csv"]), 0, "sweep again");
    assert_eq!(std::fs::metadata(dir.join("real.csv")).unwrap().permissions().mode() & 0o777, 0o600);
}

#[test]
fn an_output_into_a_pipe_or_device_writes_into_it() {
    let (t, _) = scratch();
    let dir = t.path();
    // stdout is a pipe here: /dev/stdout names it, and the bytes arrive in it.
    let o = run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "/dev/stdout"]);
    assert_code(&o, 0, "-o /dev/stdout");
    assert!(stdout(&o).starts_with("travel_mm,"), "{}", stdout(&o));
    // A FIFO of our own: written straight into, not replaced by a file.
    let fifo = dir.join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    assert_code(&run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "fifo"]), 0, "-o fifo");
    assert!(reader.join().unwrap().starts_with("travel_mm,"));
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO is still a FIFO");
    // A full device, through a link of ours: environment (3), the device and the link untouched.
    symlink("/dev/full", dir.join("full.csv")).unwrap();
    let o = run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "full.csv"]);
    assert_code(&o, 3, "-o /dev/full");
    assert!(stderr(&o).contains("No space left on device"), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(dir.join("full.csv")).unwrap().file_type().is_symlink());
    assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device());
    assert_eq!(names(dir), ["d.yaml", "fifo", "full.csv"], "no temporary file left behind");
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let (t, design) = scratch();
    let dir = t.path();
    let before = std::fs::read(&design).unwrap();
    symlink("d.yaml", dir.join("alias.yaml")).unwrap();
    std::fs::hard_link(&design, dir.join("hard.yaml")).unwrap();
    std::fs::hard_link(&design, dir.join("baseline.svg")).unwrap();
    std::fs::hard_link(&design, dir.join("hard.glb")).unwrap();
    for (args, what) in [
        (vec!["sweep", "d.yaml", "-o", "d.yaml"], "sweep -o DESIGN"),
        (vec!["sweep", "d.yaml", "-o", "alias.yaml"], "sweep -o a link to DESIGN"),
        (vec!["sweep", "d.yaml", "-o", "hard.yaml"], "sweep -o a hard link to DESIGN"),
        (vec!["surface", "d.yaml", "--lambda", "-1:1:3", "-o", "./d.yaml"], "surface -o DESIGN"),
        (vec!["plot", "d.yaml", "--chart", "camber", "--baseline", "baseline.svg", "-o", "baseline.svg"], "plot -o BASELINE"),
        (vec!["check", "d.yaml", "--junit", "alias.yaml"], "check --junit DESIGN"),
        (vec!["export", "d.yaml", "-o", "hard.glb"], "export -o a hard link to DESIGN"),
    ] {
        let o = run_in(dir, &args);
        assert_code(&o, 2, what);
        assert!(stderr(&o).contains("refusing to write over the input"), "{what}: {}", stderr(&o));
        assert_eq!(std::fs::read(&design).unwrap(), before, "{what} changed the design");
    }
    // diff never writes its diff image over one of the images it compares.
    let png = dir.join("a.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([0, 0, 0, 255])).save(&png).unwrap();
    image::RgbaImage::from_pixel(4, 4, image::Rgba([255, 255, 255, 255])).save(dir.join("b.png")).unwrap();
    let png_before = std::fs::read(&png).unwrap();
    let o = run_in(dir, &["diff", "a.png", "b.png", "--diff-out", "a.png"]);
    assert_code(&o, 2, "diff --diff-out EXPECTED");
    assert_eq!(std::fs::read(&png).unwrap(), png_before);
}

#[test]
fn a_report_folder_that_holds_its_design_is_not_replaced() {
    let (t, _) = scratch();
    let dir = t.path();
    let rep = dir.join("rep");
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "first report");
    std::fs::copy(dir.join("d.yaml"), rep.join("inside.yaml")).unwrap();
    let o = run_in(dir, &["report", "rep/inside.yaml", "--no-3d", "-q", "-o", "rep"]);
    assert_code(&o, 2, "report DESIGN -o DIR holding DESIGN");
    assert!(stderr(&o).contains("holds the input"), "{}", stderr(&o));
    assert!(rep.join("inside.yaml").is_file(), "the design survived");
    // The baseline counts too.
    let o = run_in(dir, &["report", "d.yaml", "--baseline", "rep/inside.yaml", "--no-3d", "-q", "-o", "rep"]);
    assert_code(&o, 2, "report --baseline inside DIR");
    assert!(rep.join("inside.yaml").is_file());
    // A link to a report folder: the folder it names is replaced, the link stays.
    std::fs::remove_file(rep.join("inside.yaml")).unwrap();
    symlink("rep", dir.join("rep-link")).unwrap();
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep-link"]), 0, "report -o link");
    assert!(std::fs::symlink_metadata(dir.join("rep-link")).unwrap().file_type().is_symlink());
    assert!(rep.join("index.html").is_file());
}

/// Temporary names of wishbone's own left in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    names(dir).into_iter().filter(|n| n.contains(".wishbone-")).collect()
}

#[test]
fn a_report_killed_at_any_moment_leaves_a_complete_report_and_the_next_run_cleans_up() {
    let (t, _) = scratch();
    let dir = t.path();
    let rep = dir.join("rep");
    let started = Instant::now();
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "first report");
    let full = started.elapsed();
    let complete = listing(&rep);
    let page = std::fs::read(rep.join("index.html")).unwrap();
    // Kills spread over the whole run: early (reading), midway (charts), late (writing, swapping).
    let mut killed_with_leftovers = 0;
    for k in 0..10u32 {
        let delay = full.mul_f64(0.1 + 0.1 * k as f64);
        let mut child = Command::new(exe())
            .args(["report", "d.yaml", "--no-3d", "-q", "-o", "rep"])
            .current_dir(dir)
            .env_remove("CI")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = child.kill();
        let _ = child.wait();
        assert_eq!(listing(&rep), complete, "after a kill at {delay:?} the report is complete");
        assert_eq!(std::fs::read(rep.join("index.html")).unwrap(), page);
        killed_with_leftovers += usize::from(!leftovers(dir).is_empty());
    }
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "a run after the kills");
    assert_eq!(leftovers(dir), Vec::<String>::new(), "stale temporaries removed ({killed_with_leftovers} kills left some)");
    assert_eq!(listing(&rep), complete);
}

#[test]
fn four_reports_at_once_into_one_folder_all_succeed() {
    let (t, _) = scratch();
    let dir = t.path();
    for round in 0..2 {
        // Round 0: the folder does not exist yet; round 1: it does.
        let children: Vec<_> = (0..4)
            .map(|_| {
                Command::new(exe())
                    .args(["report", "d.yaml", "--no-3d", "-q", "-o", "rep"])
                    .current_dir(dir)
                    .env_remove("CI")
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert_code(&o, 0, &format!("concurrent report, round {round}"));
        }
        assert!(dir.join("rep/index.html").is_file() && dir.join("rep/summary.json").is_file());
        assert_eq!(leftovers(dir), Vec::<String>::new());
    }
}

/// Only what carries wishbone's mark is removed as a leftover (issue 27: any unlocked
/// `.wishbone-*.tmp` or `.NAME.wishbone-*` went, recursively, a user's folder with it). The marked
/// ones a killed run leaves are removed: `a_report_killed_at_any_moment…` above, and
/// `output::tests::the_cleaner_removes_only_what_wishbone_left` with every kind of look-alike.
#[test]
fn files_that_only_look_like_temporaries_are_kept() {
    let (t, _) = scratch();
    let dir = t.path();
    std::fs::write(dir.join(".wishbone-dead1.tmp"), "someone's").unwrap();
    for d in [".rep.wishbone-dead2", ".rep.wishbone-old", ".out.csv.wishbone-x"] {
        std::fs::create_dir(dir.join(d)).unwrap();
        std::fs::write(dir.join(d).join("index.html"), "someone's, not a report").unwrap();
    }
    // One held by a live writer (this test holds its lock).
    let live = dir.join(".wishbone-live.tmp");
    let held = std::fs::File::create(&live).unwrap();
    rustix::fs::flock(&held, rustix::fs::FlockOperation::NonBlockingLockExclusive).unwrap();
    std::fs::write(dir.join("notes.wishbone-keep.tmp"), "mine").unwrap();
    let before = names(dir);
    assert_code(&run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "out.csv"]), 0, "sweep");
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "report");
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "report again");
    let left = names(dir);
    for n in &before {
        assert!(left.contains(n), "{n} was removed: {left:?}");
    }
    for d in [".rep.wishbone-dead2", ".rep.wishbone-old"] {
        assert!(dir.join(d).join("index.html").is_file(), "{d}'s file");
    }
    assert_eq!(left.len(), before.len() + 2, "and out.csv and rep, no temporary left: {left:?}");
    drop(held);
}

/// A folder is replaced only when its manifest lists every file in it (issue 27: `report -o site`
/// deleted the user's NOTES.txt and data/ beside an index.html and a summary.json). Otherwise the
/// run is refused, exit 2, naming what wishbone did not write, and nothing in it changes.
#[test]
fn a_folder_with_files_wishbone_did_not_write_is_never_replaced() {
    let (t, _) = scratch();
    let dir = t.path();
    let site = dir.join("site");
    std::fs::create_dir_all(site.join("data")).unwrap();
    for (f, text) in [("index.html", "my site"), ("summary.json", "{}"), ("NOTES.txt", "mine"), ("data/runs.csv", "1,2")] {
        std::fs::write(site.join(f), text).unwrap();
    }
    let before = crate::support::listing(&site);
    let o = run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "site"]);
    assert_code(&o, 2, "a folder wishbone did not write");
    let err = stderr(&o);
    assert!(err.contains("NOTES.txt") && err.contains("data/") && err.contains("no .wishbone-manifest"), "{err}");
    assert_eq!(crate::support::listing(&site), before);
    assert_eq!(std::fs::read_to_string(site.join("index.html")).unwrap(), "my site");
    // A report of its own is replaced, until someone adds a file to it; then it is refused too,
    // naming that file, which stays.
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "a new folder");
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "its own report, replaced");
    std::fs::write(dir.join("rep/charts/my-notes.md"), "mine").unwrap();
    let o = run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]);
    assert_code(&o, 2, "a report with a file added");
    assert!(stderr(&o).contains("holds files this report did not write: charts/my-notes.md"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("rep/charts/my-notes.md")).unwrap(), "mine");
    std::fs::remove_file(dir.join("rep/charts/my-notes.md")).unwrap();
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rep"]), 0, "replaced again once it is only wishbone's");
}

#[test]
fn a_closed_pipe_or_a_full_disk_is_never_a_panic() {
    let (t, _) = scratch();
    let dir = t.path();
    // Two pictures for `diff` (issue 27: it printed with println!, which panics on a closed pipe).
    let a = image::RgbImage::from_fn(64, 48, |x, y| image::Rgb([x as u8 * 4, y as u8 * 5, 90]));
    let mut b = a.clone();
    b.put_pixel(10, 10, image::Rgb([255, 0, 0]));
    a.save(dir.join("a.png")).unwrap();
    b.save(dir.join("b.png")).unwrap();
    for (args, code) in [
        (vec!["check", "d.yaml"], 0),
        (vec!["plot", "--list"], 0),
        (vec!["sweep", "d.yaml", "--travel", "-30:30:20001"], 0),
        (vec!["loads", "d.yaml"], 0),
        (vec!["diff", "a.png", "a.png"], 0),
        (vec!["diff", "a.png", "b.png", "--metric", "pixel", "--tolerance", "0/0", "--diff-out", "d.png"], 1),
        // -o into the pipe itself (issue 27: `sweep -o /dev/stdout | head -1` was exit 3).
        (vec!["sweep", "d.yaml", "--travel", "-30:30:20001", "-o", "/dev/stdout"], 0),
    ] {
        // The reader goes away at once: a quiet end, not a panic (exit 0 as with `head`).
        let mut child = Command::new(exe()).args(&args).current_dir(dir).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        assert_code(&o, code, &format!("{args:?} into a closed pipe"));
        assert!(stderr(&o).is_empty(), "{args:?} into a closed pipe said: {}", stderr(&o));
        // stdout on a full disk: the environment, exit 3, with the reason.
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(exe()).args(&args).current_dir(dir).stdout(full).output().unwrap();
        assert_code(&o, 3, &format!("{args:?} into /dev/full"));
        assert!(stderr(&o).contains("No space left on device"), "{}", stderr(&o));
    }
    // tune writes its file before its table (documented): on a full stdout the file is there,
    // whole, and the exit status is 3; into a closed pipe it is written and the run succeeds.
    std::fs::copy(root().join("tests/data/fsae-front-bumpsteer.yaml"), dir.join("bs.yaml")).unwrap();
    let tune = ["tune", "bs.yaml", "--free", "tie_rod_inner.z", "-o", "tuned.yaml"];
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = Command::new(exe()).args(tune).current_dir(dir).stdout(full).output().unwrap();
    assert_code(&o, 3, "tune into /dev/full");
    let tuned = std::fs::read_to_string(dir.join("tuned.yaml")).unwrap();
    assert!(wishbone::Design::parse(&tuned, "tuned.yaml").is_ok(), "the tuned file is whole");
    std::fs::remove_file(dir.join("tuned.yaml")).unwrap();
    let mut child = Command::new(exe()).args(tune).current_dir(dir).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    assert_code(&child.wait_with_output().unwrap(), 0, "tune into a closed pipe");
    assert!(dir.join("tuned.yaml").is_file());
    // An error message that cannot be written (stderr on a full disk) leaves the exit status to
    // say it: 2, not a panic's 101; the same for a report's progress lines.
    for (args, code) in [(vec!["check", "missing.yaml"], 2), (vec!["report", "d.yaml", "--no-3d", "-o", "rep"], 0)] {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(exe()).args(&args).current_dir(dir).stderr(full).output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{args:?} with stderr on /dev/full");
    }
}

/// A mapping of a hundred thousand keys (aliases make them a few bytes each) is read in linear
/// time: its duplicate check was a scan of the keys so far (issue 23's review: 150 000 load cases
/// took 45 s to be refused).
#[test]
fn a_mapping_of_many_keys_is_refused_quickly() {
    let (t, _) = scratch();
    let dir = t.path();
    let n = 100_000;
    for section in ["targets", "loads"] {
        let first = if section == "targets" { "[0, 1]" } else { "{ force: [0, 0, 3000] }" };
        // The sample's linkage alone (its targets, actuation and loads come after it).
        let head = sample_yaml().split("\ntargets:").next().unwrap().to_string();
        let mut big = format!("{head}\n{section}:\n  k0: &a {first}\n");
        for i in 1..n {
            big.push_str(&format!("  k{i}: *a\n"));
        }
        std::fs::write(dir.join("many.yaml"), &big).unwrap();
        let started = std::time::Instant::now();
        let o = bounded(dir, 2048, Duration::from_secs(30), &["check", "many.yaml"]);
        assert_code(&o, 2, &format!("{n} {section}"));
        assert!(started.elapsed() < Duration::from_secs(8), "{section}: {:?}", started.elapsed());
    }
}

/// Numbers a user gave are echoed short (issue 27: `--roll 1e300` printed 300 digits), and the
/// bounds of a refused value are printed with digits enough to show it outside them (`7.379° is
/// outside −7.3790° … 7.3790°` read as a contradiction).
#[test]
fn messages_echo_numbers_short_and_show_the_value_outside_its_bounds() {
    let (t, _) = scratch();
    let dir = t.path();
    for args in [
        vec!["roll", "d.yaml", "--roll", "1e300"],
        vec!["sweep", "d.yaml", "--travel", "1e300"],
        vec!["sweep", "d.yaml", "--travel", "0", "--rack", "-1e300"],
        vec!["surface", "d.yaml", "--lambda", "1e300"],
        vec!["sweep", "d.yaml", "--travel", "1e300:2e300:2"],
    ] {
        let o = run_in(dir, &args);
        assert_code(&o, 2, &format!("{args:?}"));
        let err = stderr(&o);
        assert!(err.len() < 400 && !err.contains("00000000000"), "{args:?}: {err}");
        assert!(err.contains("e300"), "{args:?} echoes the number as given: {err}");
    }
    std::fs::write(dir.join("huge.yaml"), sample_yaml().replacen("upper_front:   [130, 250, 300]", "upper_front:   [1e300, 250, 300]", 1))
        .unwrap();
    std::fs::write(dir.join("empty.yaml"), sample_yaml().replacen("scrub_radius_mm: [0, 40]", "scrub_radius_mm: [1e300, -1e300]", 1))
        .unwrap();
    for f in ["huge.yaml", "empty.yaml"] {
        let o = run_in(dir, &["check", f]);
        assert_code(&o, 2, f);
        assert!(stderr(&o).contains("1e300") && stderr(&o).len() < 300, "{f}: {}", stderr(&o));
    }
    // Just past the reach, the printed bound lies on the near side of the value.
    let (_, corner) = crate::support::load(&dir.join("d.yaml"));
    let (_, bump) = corner.at_rack(0.0).unwrap().travel_range();
    let (_, roll_hi) = corner.roll_at_rack(0.0).unwrap().roll_range_deg().unwrap();
    let rack_hi = corner.rack_range_at_travel(0.0).unwrap().1;
    let bounds = |err: &str, unit: &str| -> (f64, f64) {
        let r = err.split("reachable ").nth(1).unwrap();
        let r = r.split_once("range ").unwrap().1;
        let (lo, rest) = r.split_once(" … ").unwrap();
        let hi: String = rest.chars().take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == 'e').collect();
        (lo.trim_end_matches(unit).parse().unwrap(), hi.parse().unwrap())
    };
    for (args, value, unit) in [
        (vec!["sweep".to_string(), "d.yaml".into(), "--travel".into(), format!("{}", bump + 1e-4)], bump + 1e-4, ""),
        (vec!["roll".to_string(), "d.yaml".into(), "--roll".into(), format!("{}", roll_hi + 1e-5)], roll_hi + 1e-5, "°"),
        (
            vec!["sweep".to_string(), "d.yaml".into(), "--travel".into(), "0".into(), "--rack".into(), format!("{}", rack_hi + 1e-4)],
            rack_hi + 1e-4,
            "",
        ),
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run_in(dir, &args);
        assert_code(&o, 2, &format!("{args:?}"));
        let (lo, hi) = bounds(&stderr(&o), unit);
        assert!(value > hi && lo < hi, "{args:?}: {value} shown outside {lo} … {hi}? {}", stderr(&o));
    }
    // A backend name wgpu does not know is named.
    let o = Command::new(exe()).args(["render", "d.yaml", "-o", "x.png"]).current_dir(dir).env("WGPU_BACKEND", "garbage").output().unwrap();
    assert_code(&o, 3, "WGPU_BACKEND=garbage");
    assert!(stderr(&o).contains("`garbage` is not a backend"), "{}", stderr(&o));
}

/// Outputs named oddly are what they name (issue 27): `x/.` is a folder (a report goes there; a
/// table is refused saying so, not "No such file"), and a 250-byte name is written, its
/// temporary's name kept within the file system's 255 bytes.
#[test]
fn outputs_named_oddly_are_what_they_name() {
    let (t, _) = scratch();
    let dir = t.path();
    let o = run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", "rsd/."]);
    assert_code(&o, 2, "-o rsd/. for a table");
    assert!(stderr(&o).contains("names a folder"), "{}", stderr(&o));
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", "rsd/."]), 0, "-o rsd/. for a report");
    assert!(dir.join("rsd/index.html").is_file());
    let long = "a".repeat(250);
    assert_code(&run_in(dir, &["sweep", "d.yaml", "--travel", "0", "-o", &format!("{long}.csv")]), 0, "a 254-byte file name");
    assert!(dir.join(format!("{long}.csv")).is_file());
    assert_code(&run_in(dir, &["report", "d.yaml", "--no-3d", "-q", "-o", &long]), 0, "a 250-byte folder name");
    assert!(dir.join(&long).join("index.html").is_file());
}

#[test]
fn a_folder_that_cannot_be_written_is_the_environment() {
    let (t, _) = scratch();
    // Even root cannot create files in sysfs: permission denied is exit 3, not bad input.
    let o = run_in(t.path(), &["sweep", "d.yaml", "--travel", "0", "-o", "/sys/wishbone.csv"]);
    assert_code(&o, 3, "-o /sys/…");
    assert!(!stderr(&o).contains(".wishbone-"), "the message names no temporary file: {}", stderr(&o));
    // A folder that does not exist is the user's slip: 2, naming it.
    let o = run_in(t.path(), &["sweep", "d.yaml", "--travel", "0", "-o", "no/such/folder/x.csv"]);
    assert_code(&o, 2, "-o into a missing folder");
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
}

// --- inputs ------------------------------------------------------------------------------------

/// Runs `args` with the address space limited to `mib` MiB and a wall-clock limit: a bounded run
/// ends well inside both.
fn bounded(dir: &Path, mib: u64, limit: Duration, args: &[&str]) -> Output {
    bounded_with(dir, mib, limit, args, &[])
}

/// [`bounded`] with the variables `env` set.
fn bounded_with(dir: &Path, mib: u64, limit: Duration, args: &[&str], env: &[(&str, &str)]) -> Output {
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    let script = format!("ulimit -v {}; exec '{}' {}", mib * 1024, exe(), quoted.join(" "));
    let start = Instant::now();
    let o = Command::new("sh").arg("-c").arg(script).current_dir(dir).env_remove("CI").envs(env.iter().copied()).output().unwrap();
    assert!(start.elapsed() < limit, "{args:?} took {:?}", start.elapsed());
    o
}

#[test]
fn huge_endless_and_binary_inputs_are_refused_within_bounds() {
    let (t, _) = scratch();
    let dir = t.path();
    // 40 MB of valid-looking YAML (a long comment), a binary file, endless devices.
    let mut big = sample_yaml();
    big.push('#');
    big.push_str(&"x".repeat(40 << 20));
    std::fs::write(dir.join("big.yaml"), big).unwrap();
    std::fs::write(dir.join("binary.yaml"), (0..=255u8).cycle().take(10_000).collect::<Vec<u8>>()).unwrap();
    for (file, phrase) in
        [("/dev/zero", "larger than 4 MiB"), ("/dev/urandom", ""), ("big.yaml", "larger than 4 MiB"), ("binary.yaml", "not UTF-8 text")]
    {
        for cmd in ["check", "sweep"] {
            let o = bounded(dir, 512, Duration::from_secs(20), &[cmd, file]);
            assert_code(&o, 2, &format!("{cmd} {file}"));
            let err = stderr(&o);
            assert!(err.starts_with(&format!("wishbone: {file}: ")), "{err}");
            assert!(err.contains(phrase), "{cmd} {file}: {err}");
        }
    }
}

#[test]
fn deep_nesting_is_refused_in_linear_time() {
    let (t, _) = scratch();
    let dir = t.path();
    let n = 100_000;
    std::fs::write(dir.join("deep.yaml"), format!("name: {}{}\n", "[".repeat(n), "]".repeat(n))).unwrap();
    std::fs::write(dir.join("deep-map.yaml"), format!("name: x\ntargets: {}{}\n", "{a: ".repeat(n), "}".repeat(n))).unwrap();
    for f in ["deep.yaml", "deep-map.yaml"] {
        let o = bounded(dir, 512, Duration::from_secs(5), &["check", f]);
        assert_code(&o, 2, f);
        assert!(stderr(&o).contains("nested deeper than 32"), "{}", stderr(&o));
        assert!(stderr(&o).contains(&format!("{f}:")), "names the position: {}", stderr(&o));
    }
    // Brackets in quotes and comments are text, not nesting.
    let mut ok = sample_yaml().replacen("name: ", &format!("name: \"{}\" # {}\nx_: ", "[".repeat(50), "{".repeat(50)), 1);
    ok = ok.replacen("\nx_: ", "\n# ", 1);
    std::fs::write(dir.join("quoted.yaml"), ok).unwrap();
    assert_code(&run_in(dir, &["check", "quoted.yaml"]), 0, "brackets in quotes");
}

/// The sample with `from` replaced by `to` (which must occur).
fn edited(from: &str, to: &str) -> String {
    let s = sample_yaml();
    assert!(s.contains(from), "{from}");
    s.replacen(from, to, 1)
}

#[test]
fn absurd_magnitudes_name_their_key() {
    let (t, _) = scratch();
    let dir = t.path();
    for (from, to, key) in [
        ("radius: 228", "radius: 1e9", "wheel.radius"),
        ("width: 180", "width: 1e7", "wheel.width"),
        ("lower_ball:    [0, 565, 120]", "lower_ball:    [0, 5.65e8, 120]", "hardpoints.lower_ball[1]"),
        ("center: [0, 600, 228]", "center: [-1e300, 600, 228]", "wheel.center[0]"),
        ("bump: 30", "bump: 1e12", "travel.bump"),
        ("wheelbase: 1550", "wheelbase: 1e40", "vehicle.wheelbase"),
        ("travel: [-30, 30]", "travel: [-30, 3e9]", "rack.travel[1]"),
    ] {
        std::fs::write(dir.join("x.yaml"), edited(from, to)).unwrap();
        for cmd in ["check", "report"] {
            let args: Vec<&str> = if cmd == "report" { vec![cmd, "x.yaml", "--no-3d", "-q", "-o", "rep"] } else { vec![cmd, "x.yaml"] };
            let o = bounded(dir, 4096, Duration::from_secs(30), &args);
            assert_code(&o, 2, &format!("{cmd} {to}"));
            assert!(stderr(&o).contains(&format!(": {key}: ")), "{cmd} {to}: {}", stderr(&o));
        }
    }
    // Large but legal geometry still works, within bounds.
    std::fs::write(dir.join("big.yaml"), edited("radius: 228", "radius: 99999")).unwrap();
    let o = bounded(dir, 4096, Duration::from_secs(60), &["report", "big.yaml", "--no-3d", "-q", "-o", "rep"]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
}

#[test]
fn grids_too_large_are_refused_before_any_work() {
    let (t, _) = scratch();
    let dir = t.path();
    for args in [
        vec!["sweep", "d.yaml", "--travel", "-30:30:10000000", "--rack", "-20:20:10000000"],
        vec!["sweep", "d.yaml", "--travel", "-30:30:1000000", "--rack", "-20:20:11"],
        vec!["surface", "d.yaml", "--lambda", "-10:10:10000000", "--rack", "-20:20:10000000"],
        vec!["sweep", "d.yaml", "--travel", "-30:30:100000000000000"],
    ] {
        let o = bounded(dir, 2048, Duration::from_secs(10), &args);
        assert_code(&o, 2, &format!("{args:?}"));
        assert!(stderr(&o).contains("at most") || stderr(&o).contains("more than 10,000,000"), "{args:?}: {}", stderr(&o));
    }
    // A large legal sweep streams: 1,000,000 poses in bounded memory.
    let o = bounded(
        dir,
        1024,
        Duration::from_secs(120),
        &["sweep", "d.yaml", "--travel", "-30:30:100000", "--rack", "-20:20:10", "-o", "big.csv"],
    );
    assert_code(&o, 0, "a million-pose sweep");
    let lines = std::io::BufRead::lines(std::io::BufReader::new(std::fs::File::open(dir.join("big.csv")).unwrap())).count();
    assert_eq!(lines, 1_000_001);
}

// --- what is written -----------------------------------------------------------------------------

/// Every cell of a CSV: a finite number, or empty only in a column that may be undefined.
fn assert_all_finite_csv(text: &str, what: &str) {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for (n, line) in lines.enumerate() {
        for (h, cell) in header.iter().zip(line.split(',')) {
            // A part's name (docs/columns.md): never empty where its number is written.
            if crate::packaging::TEXT_COLUMNS.contains(h) {
                assert!(!cell.is_empty(), "{what}: row {n}: {h} is empty");
                continue;
            }
            if cell.is_empty() {
                let col = wishbone::columns::by_name(h);
                assert!(
                    col.is_some_and(|c| c.kind == wishbone::columns::Kind::Derivative),
                    "{what}: row {n}: {h} is empty but is always defined"
                );
                continue;
            }
            let v: f64 = cell.parse().unwrap_or_else(|_| panic!("{what}: row {n}: {h} = {cell:?} is not a number"));
            assert!(v.is_finite(), "{what}: row {n}: {h} = {cell}");
        }
    }
}

#[test]
fn every_number_written_is_finite_even_at_the_edges_of_reach() {
    for design in crate::support::bundled_designs() {
        let (d, corner) = crate::support::load(&design);
        let (tmin, tmax) = corner.at_rack(0.0).unwrap().travel_range();
        let name = design.file_name().unwrap().to_string_lossy().into_owned();
        let path = design.to_string_lossy().into_owned();
        let travel = format!("{tmin},{},0,{},{tmax}", tmin / 2.0, tmax / 2.0);
        let mut runs = vec![vec!["sweep".to_string(), path.clone(), "--travel".into(), travel.clone()]];
        if let Some(r) = d.rack {
            runs.push(vec!["sweep".into(), path.clone(), "--rack".into(), format!("{},0,{}", r.min, r.max)]);
        }
        let (l0, l1) = corner.lambda_range(0.0).unwrap();
        let lambda = format!("{}:{}:41", l0.to_degrees(), l1.to_degrees());
        runs.push(vec!["surface".into(), path.clone(), "--lambda".into(), lambda]);
        for args in runs {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = run_in(&root(), &args);
            assert_code(&o, 0, &format!("{name}: {args:?}"));
            assert_all_finite_csv(&stdout(&o), &format!("{name}: {args:?}"));
            let mut json_args = args.clone();
            json_args.extend(["--format", "json"]);
            let o = run_in(&root(), &json_args);
            let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{name}: JSON: {e}"));
            for row in v.as_array().unwrap() {
                for (k, x) in row.as_object().unwrap() {
                    if crate::packaging::TEXT_COLUMNS.contains(&k.as_str()) {
                        assert!(x.as_str().is_some_and(|s| !s.is_empty()), "{name}: {k} = {x}");
                        continue;
                    }
                    assert!(x.is_null() || x.as_f64().is_some_and(f64::is_finite), "{name}: {k} = {x}");
                }
            }
        }
        let o = run_in(&root(), &["check", &path]);
        assert!(matches!(o.status.code(), Some(0 | 1)));
        let out = stdout(&o).to_lowercase();
        assert!(!out.contains("nan") && !out.contains("inf "), "{name}: check prints a non-finite value:\n{out}");
    }
}

#[test]
fn travel_is_written_as_requested() {
    let o = run_in(&root(), &["sweep", "designs/fsae-front.yaml", "--travel", "-30:30:7", "--rack", "-20,20"]);
    assert_code(&o, 0, "sweep");
    let travels: Vec<String> = stdout(&o).lines().skip(1).map(|l| l.split(',').next().unwrap().to_string()).collect();
    assert_eq!(travels, ["-30", "-20", "-10", "0", "10", "20", "30", "-30", "-20", "-10", "0", "10", "20", "30"]);
}

// --- agreement between commands, messages ------------------------------------------------------

#[test]
fn check_refuses_what_report_and_plot_refuse() {
    let (t, _) = scratch();
    let dir = t.path();
    let (_, corner) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let (_, tmax) = corner.at_rack(0.0).unwrap().travel_range();
    let (_, rmax) = corner.rack_range_at(corner.design_pose().lambda).unwrap();
    let bump = (tmax + 20.0).ceil();
    let rack = (rmax + 20.0).ceil();
    for (text, key) in [
        (edited("bump: 30", &format!("bump: {bump}")), "travel.bump"),
        (edited("travel: [-30, 30]", &format!("travel: [-30, {rack}]")), "rack.travel"),
    ] {
        std::fs::write(dir.join("x.yaml"), text).unwrap();
        let mut messages = Vec::new();
        for args in [
            vec!["check", "x.yaml"],
            vec!["sweep", "x.yaml", "--travel", "0"],
            vec!["plot", "x.yaml", "--chart", "camber", "-o", "c.png"],
            vec!["report", "x.yaml", "--no-3d", "-q", "-o", "rep"],
        ] {
            let o = run_in(dir, &args);
            assert_code(&o, 2, &format!("{args:?} ({key})"));
            messages.push(stderr(&o));
        }
        assert!(messages[0].contains(&format!(": {key}: ")) && messages[0].contains("reachable"), "{}", messages[0]);
        assert!(messages.iter().all(|m| *m == messages[0]), "every command says the same: {messages:#?}");
    }
}

#[test]
fn each_error_is_said_once() {
    let (t, _) = scratch();
    let dir = t.path();
    std::fs::write(dir.join("bad.yaml"), edited("radius: 228", "radius: -5")).unwrap();
    for args in [
        vec!["report", "bad.yaml", "--no-3d", "-q", "-o", "rep"],
        vec!["plot", "bad.yaml", "--chart", "camber"],
        vec!["check", "bad.yaml"],
        vec!["render", "bad.yaml", "-o", "x.png"],
        vec!["check", "bad.yaml", "--junit", "t.xml"],
        vec!["export", "bad.yaml", "-o", "x.glb"],
        vec!["animate", "bad.yaml", "--motion", "bump", "-o", "x.png"],
    ] {
        let o = run_in(dir, &args);
        assert_code(&o, 2, &format!("{args:?}"));
        let err = stderr(&o);
        assert_eq!(err.matches("must be greater than 0").count(), 1, "{args:?} says it twice: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    }
    // A pose error inside the report says the file once too.
    let o = run_in(dir, &["render", "d.yaml", "--travel", "500", "-o", "x.png"]);
    assert_code(&o, 2, "render beyond reach");
    assert_eq!(stderr(&o).matches("d.yaml").count(), 1, "{}", stderr(&o));
}

#[test]
fn a_rear_vehicle_needs_no_brake_balance_but_a_front_one_does() {
    let (t, _) = scratch();
    let dir = t.path();
    let rear = std::fs::read_to_string(root().join("designs/fsae-rear.yaml")).unwrap();
    let without: String = rear.lines().filter(|l| !l.contains("brake_front_fraction")).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("rear.yaml"), &without).unwrap();
    let o = run_in(dir, &["check", "rear.yaml"]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    assert!(stdout(&o).contains("anti_squat_pct"));
    let front: String = sample_yaml().lines().filter(|l| !l.contains("brake_front_fraction")).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("front.yaml"), front).unwrap();
    let o = run_in(dir, &["check", "front.yaml"]);
    assert_code(&o, 2, "front without brake_front_fraction");
    assert!(stderr(&o).contains("vehicle: missing field `brake_front_fraction`"), "{}", stderr(&o));
}

// --- the graphics device -------------------------------------------------------------------------

/// Whether the machine can render (exit 3 without an adapter); under CI it must.
fn can_render(o: &Output) -> bool {
    let on_ci = std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0");
    if o.status.code() == Some(3) && stderr(o).contains("no usable graphics adapter") {
        assert!(!on_ci, "no graphics adapter under CI: {}", stderr(o));
        return false;
    }
    true
}

/// `wishbone render` in `dir` with `args` on the CPU adapter, its address space limited to 2 GiB
/// ([`bounded`]): on lavapipe the render targets are host memory, so this is a device of that size.
fn render_in_2_gib(dir: &Path, args: &[&str]) -> Output {
    let args: Vec<&str> = ["render"].into_iter().chain(args.iter().copied()).collect();
    bounded_with(dir, 2 << 10, Duration::from_secs(60), &args, &[("WGPU_BACKEND", "vulkan"), ("WISHBONE_ADAPTER", "cpu")])
}

/// A picture whose supersampled targets the device cannot hold is drawn at its own size, and one
/// it cannot hold at all is exit 3 naming its size — never a panic, and the memory stays within the
/// limit. On lavapipe with 2 GiB of address space: 8192 × 8192 would need 3 GiB of targets drawn
/// at 16384 × 16384, and gets 0.75 GiB at its own size; 16384 × 16384 needs 3 GiB at its own size.
/// Fails when the fallback is missing (exit 3 at 8192) or the allocation failure is not caught.
#[test]
fn a_picture_the_device_cannot_hold_is_drawn_smaller_or_exit_3_with_its_size() {
    let (t, _) = scratch();
    let dir = t.path();
    let o = render_in_2_gib(dir, &["d.yaml", "--size", "8192x8192", "-o", "big.png"]);
    if !can_render(&o) {
        return;
    }
    assert_code(&o, 0, "an 8192 px picture in 2 GiB");
    let (w, h) = image::image_dimensions(dir.join("big.png")).unwrap();
    assert_eq!((w, h), (8192, 8192));
    let o = render_in_2_gib(dir, &["d.yaml", "--size", "16384x16384", "-o", "huge.png"]);
    assert_code(&o, 3, "a 16384 px picture in 2 GiB");
    assert!(stderr(&o).contains("16384×16384") && stderr(&o).contains("MiB"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked") && !dir.join("huge.png").exists());
    // Huge but legal geometry renders within bounds, and the Vulkan probe prints nothing.
    std::fs::write(dir.join("big.yaml"), edited("width: 180", "width: 99999")).unwrap();
    let mut c = Command::new("sh");
    c.arg("-c").arg(format!("ulimit -v {}; exec '{}' render big.yaml -o big.png", 8 << 20, exe())).current_dir(dir);
    c.env_remove("XDG_RUNTIME_DIR").env_remove("NODEVICE_SELECT").env_remove("CI");
    let o = c.output().unwrap();
    assert_code(&o, 0, "render a 100 m wide tyre");
    assert_eq!(stderr(&o), "", "a render prints nothing on stderr");
}

/// Sizes within the command line's own limits that pass the machine's memory end as exit 3 naming
/// the size and what is available, checked before the work, never as the allocator's abort
/// (issue 27: exit 134 "memory allocation of N bytes failed" for each of these).
#[test]
fn requests_past_the_memory_are_exit_3_not_an_abort() {
    let (t, _) = scratch();
    let dir = t.path();
    // 10,000,000 λ at one rack: 3.6 GB of arm poses and cells, in a 2 GiB address space.
    let o = bounded(dir, 2048, Duration::from_secs(30), &["surface", "d.yaml", "--lambda", "-10:10:10000000", "-o", "s.csv"]);
    assert_code(&o, 3, "a 10,000,000-point surface in 2 GiB");
    assert!(stderr(&o).contains("10000000 λ") && stderr(&o).contains("MiB are available"), "{}", stderr(&o));
    assert!(!dir.join("s.csv").exists());
    // 240 frames of 1600 × 1200 (4 GB held at once) in 3 GiB: refused before the first frame.
    let o = bounded(
        dir,
        3072,
        Duration::from_secs(30),
        &["animate", "d.yaml", "--motion", "bump", "--frames", "240", "--size", "1600x1200", "-o", "a.png"],
    );
    if can_render(&o) {
        assert_code(&o, 3, "240 frames of 1600×1200 in 3 GiB");
        assert!(stderr(&o).contains("240 frames of 1600×1200"), "{}", stderr(&o));
    }
    // Two 8000 × 8000 pictures (small files: one grey each): FLIP would take 5.5 GB, refused from
    // their headers before decoding (it segfaulted in 4 GiB); the pixel metric takes 1.5 GB and runs.
    for (name, grey) in [("e.png", 200u8), ("a.png", 201)] {
        image::RgbImage::from_pixel(8000, 8000, image::Rgb([grey, grey, grey])).save(dir.join(name)).unwrap();
    }
    let o = bounded(dir, 4096, Duration::from_secs(30), &["diff", "e.png", "a.png"]);
    assert_code(&o, 3, "FLIP of two 8000² pictures in 4 GiB");
    assert!(stderr(&o).contains("8000×8000") && stderr(&o).contains("FLIP"), "{}", stderr(&o));
    let o = bounded(dir, 4096, Duration::from_secs(30), &["diff", "e.png", "a.png", "--metric", "pixel"]);
    assert_code(&o, 0, "the pixel metric on two 8000² pictures in 4 GiB");
    // An 8192 px picture in 4 GiB: drawn (at its own size, the doubled targets do not fit), where
    // its buffers aborted before.
    let o = bounded(dir, 4096, Duration::from_secs(120), &["render", "d.yaml", "--size", "8192x8192", "-o", "big.png"]);
    if can_render(&o) {
        assert_code(&o, 0, "an 8192 px picture in 4 GiB");
        assert_eq!(image::image_dimensions(dir.join("big.png")).unwrap(), (8192, 8192));
    }
}

// --- whole design files through the binary --------------------------------------------------------

mod whole_files {
    use super::{assert_all_finite_csv, exe};
    use crate::support::sample_yaml;
    use proptest::prelude::*;
    use serde_yaml::Value;
    use std::process::{Command, Stdio};
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A value a hostile file might hold anywhere: numbers of every magnitude and sign, non-finite
    /// spellings, wrong types, nesting.
    fn value() -> impl Strategy<Value = Value> {
        let leaf = prop_oneof![
            (-1e6..1e6f64).prop_map(Value::from),
            prop::sample::select(vec![0.0, -0.0, 1e-300, -1e-300, 1e5, 1e6, 1e9, 1e300, -1e300, f64::MAX, f64::MIN_POSITIVE])
                .prop_map(Value::from),
            prop::sample::select(vec![".nan", ".inf", "-.inf", "1e999", "0x10", "", "~", "front", "rear", "travel", "rack"])
                .prop_map(|s| Value::String(s.to_string())),
            any::<i64>().prop_map(Value::from),
            Just(Value::Null),
            any::<bool>().prop_map(Value::Bool),
        ];
        leaf.prop_recursive(3, 12, 4, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..5).prop_map(Value::Sequence),
                prop::collection::vec(("[a-z_]{1,12}", inner), 0..4)
                    .prop_map(|kv| Value::Mapping(kv.into_iter().map(|(k, v)| (Value::String(k), v)).collect())),
            ]
        })
    }

    /// One change to the parsed sample: a value replaced, a key removed or added, a number scaled.
    #[derive(Debug, Clone)]
    enum Change {
        Replace(usize, Value),
        Remove(usize),
        Add(usize, String, Value),
        Scale(usize, f64),
    }

    fn change() -> impl Strategy<Value = Change> {
        let key = prop_oneof![
            prop::sample::select(vec![
                "actuation",
                "targets",
                "vehicle",
                "rack",
                "travel",
                "wheel",
                "hardpoints",
                "camber_deg",
                "radius",
                "upper_ball",
                "toe_deg",
                "over",
                "range",
                "brake_front_fraction",
                "bump",
                "droop",
            ])
            .prop_map(str::to_string),
            "[a-z_]{1,10}",
        ];
        prop_oneof![
            (any::<usize>(), value()).prop_map(|(i, v)| Change::Replace(i, v)),
            any::<usize>().prop_map(Change::Remove),
            (any::<usize>(), key, value()).prop_map(|(i, k, v)| Change::Add(i, k, v)),
            (any::<usize>(), prop::sample::select(vec![-1.0, 0.0, 1e-9, 0.5, 1.01, 2.0, 100.0, 1e4, 1e8]))
                .prop_map(|(i, f)| Change::Scale(i, f)),
        ]
    }

    /// Every node of `v`, depth first: the nth is changed.
    fn visit<'a>(v: &'a mut Value, n: &mut usize, f: &mut dyn FnMut(&mut Value) -> bool) -> bool {
        if *n == 0 {
            return f(v);
        }
        *n -= 1;
        match v {
            Value::Mapping(m) => m.iter_mut().any(|(_, c)| visit(c, n, f)),
            Value::Sequence(s) => s.iter_mut().any(|c| visit(c, n, f)),
            _ => false,
        }
    }

    fn count(v: &Value) -> usize {
        1 + match v {
            Value::Mapping(m) => m.iter().map(|(_, c)| count(c)).sum(),
            Value::Sequence(s) => s.iter().map(count).sum(),
            _ => 0,
        }
    }

    fn apply(changes: &[Change]) -> String {
        let mut doc: Value = serde_yaml::from_str(&sample_yaml()).unwrap();
        for c in changes {
            let mut n = match c {
                Change::Replace(i, _) | Change::Remove(i) | Change::Add(i, _, _) | Change::Scale(i, _) => i % count(&doc),
            };
            visit(&mut doc, &mut n, &mut |node| {
                match c {
                    Change::Replace(_, v) => *node = v.clone(),
                    Change::Scale(_, f) => {
                        if let Some(x) = node.as_f64() {
                            *node = Value::from(x * f);
                        }
                    }
                    Change::Remove(_) | Change::Add(..) => {
                        if let Value::Mapping(m) = node {
                            match c {
                                Change::Add(_, k, v) => {
                                    m.insert(Value::String(k.clone()), v.clone());
                                }
                                _ => {
                                    if let Some(k) = m.keys().next().cloned() {
                                        m.remove(k);
                                    }
                                }
                            }
                        }
                    }
                }
                true
            });
        }
        serde_yaml::to_string(&doc).unwrap()
    }

    static CASES: AtomicUsize = AtomicUsize::new(0);
    static ACCEPTED: AtomicUsize = AtomicUsize::new(0);

    fn run(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
        Command::new(exe()).args(args).current_dir(dir).env_remove("CI").stdin(Stdio::null()).output().unwrap()
    }

    fn exercise(text: &str, report: bool) -> Result<(), TestCaseError> {
        let t = tempfile::Builder::new().prefix("wishbone-fuzz-").tempdir().unwrap();
        std::fs::write(t.path().join("f.yaml"), text).unwrap();
        if !report {
            CASES.fetch_add(1, Ordering::Relaxed);
        }
        let check = run(t.path(), &["check", "f.yaml"]);
        let code = check.status.code();
        let err = String::from_utf8_lossy(&check.stderr).into_owned();
        prop_assert!(matches!(code, Some(0..=2)), "check: exit {code:?}\n{err}\n--- file:\n{text}");
        if code == Some(2) {
            prop_assert!(err.starts_with("wishbone: f.yaml"), "a bad file is named: {err}");
            return Ok(());
        }
        if !report {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
        }
        let sweep = run(t.path(), &["sweep", "f.yaml"]);
        prop_assert_eq!(sweep.status.code(), Some(0), "check accepted it, sweep must too: {}", String::from_utf8_lossy(&sweep.stderr));
        assert_all_finite_csv(&String::from_utf8_lossy(&sweep.stdout), "fuzzed sweep");
        if report {
            let r = run(t.path(), &["report", "f.yaml", "--no-3d", "-q", "-o", "rep"]);
            prop_assert!(
                matches!(r.status.code(), Some(0 | 1)),
                "check accepted it, so report must: exit {:?} {}\n--- file:\n{text}",
                r.status.code(),
                String::from_utf8_lossy(&r.stderr)
            );
            let summary = std::fs::read_to_string(t.path().join("rep/summary.json")).unwrap();
            let v: serde_json::Value = serde_json::from_str(&summary).unwrap();
            fn finite(v: &serde_json::Value) -> bool {
                match v {
                    serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
                    serde_json::Value::Array(a) => a.iter().all(finite),
                    serde_json::Value::Object(o) => o.values().all(finite),
                    _ => true,
                }
            }
            prop_assert!(finite(&v), "summary.json holds a non-finite number");
        }
        Ok(())
    }

    /// Random keys, values and magnitudes anywhere in the file, through `check` and `sweep`: exit
    /// 0, 1 or 2, a named file when refused, finite numbers when accepted. The counts are bounded
    /// both ways, so the fuzzer cannot pass by testing only the parser (or only the solver).
    #[test]
    fn hostile_design_files_through_check_and_sweep() {
        use proptest::test_runner::{Config, TestRunner};
        let mut runner = TestRunner::new(Config { cases: 160, ..Config::default() });
        runner.run(&prop::collection::vec(change(), 1..4), |changes| exercise(&apply(&changes), false)).unwrap();
        let (cases, accepted) = (CASES.load(Ordering::Relaxed), ACCEPTED.load(Ordering::Relaxed));
        println!("hostile files: {cases} cases, {accepted} accepted by check and swept, {} refused with exit 2", cases - accepted);
        assert!(cases >= 160, "{cases} cases ran");
        assert!(accepted * 20 >= cases, "only {accepted} of {cases} fuzzed files reached the solver");
        assert!(accepted < cases, "every fuzzed file was accepted: the fuzzer never tried a bad one");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

        /// Small changes (that mostly still assemble) through `report --no-3d` as well.
        #[test]
        fn hostile_design_files_through_report(changes in prop::collection::vec(
            (any::<usize>(), prop::sample::select(vec![0.9, 0.99, 1.01, 1.1, -1.0])).prop_map(|(i, f)| Change::Scale(i, f)), 1..3)) {
            exercise(&apply(&changes), true)?;
        }
    }

    /// The fuzzers above must exercise both sides: enough files accepted to reach the sweep.
    #[test]
    fn hostile_fuzzing_reaches_the_solver() {
        let mut accepted = 0;
        for seed in 0..40usize {
            let changes = [Change::Scale(seed * 7 + 3, 1.01)];
            let text = apply(&changes);
            let t = tempfile::Builder::new().prefix("wishbone-fuzz-").tempdir().unwrap();
            std::fs::write(t.path().join("f.yaml"), text).unwrap();
            accepted += usize::from(run(t.path(), &["check", "f.yaml"]).status.code() != Some(2));
        }
        assert!(accepted >= 10, "only {accepted} of 40 mildly scaled designs were accepted: the fuzzer would test nothing but the parser");
    }
}

/// At the very edges of the reachable travel (where W_z turns or the linkage reaches a dead centre)
/// the pose returned is the one asked for, never another root or the design pose.
#[test]
fn poses_at_the_edges_of_reach_are_the_poses_asked_for() {
    for design in crate::support::bundled_designs() {
        let (d, corner) = crate::support::load(&design);
        let racks = match d.rack {
            Some(r) => vec![r.min, 0.0, r.max],
            None => vec![0.0],
        };
        for rack in racks {
            let slice = corner.at_rack(rack).unwrap();
            let (lo, hi) = slice.travel_range();
            for t in [lo, hi] {
                let p = slice.pose_at_travel(t).unwrap_or_else(|e| panic!("{}: travel {t} at rack {rack}: {e}", design.display()));
                let got = p.wheel_center.z - corner.design_wheel_z();
                assert!((got - t).abs() < 1e-6, "{}: asked travel {t} at rack {rack}, got {got}", design.display());
            }
        }
    }
    // The sample reaches its extreme droop a hair before the dead centre: the edge is that extreme.
    let (_, corner) = crate::support::load(&root().join("designs/fsae-front.yaml"));
    let (lo, _) = corner.at_rack(0.0).unwrap().travel_range();
    let (l0, _) = corner.lambda_range(0.0).unwrap();
    let scan = (0..=20000).map(|i| l0 + 0.02_f64.to_radians() * i as f64 / 20000.0);
    let lowest =
        scan.filter_map(|l| corner.pose(l, 0.0).ok()).map(|p| p.wheel_center.z - corner.design_wheel_z()).fold(f64::INFINITY, f64::min);
    assert!(lo <= lowest + 1e-9, "the reachable travel starts at {lo}, but λ near the edge reaches {lowest}");
}

/// Every failure says each thing once (issue 27, item 12: error types printed their cause and
/// exposed it as their source, and `main` removed the repeats by substring): across every bad
/// design, poses out of reach in each command that poses, and outputs that cannot be written, no
/// part of the message between ": " is said twice.
#[test]
fn every_failure_message_says_each_thing_once() {
    let (t, _) = scratch();
    let dir = t.path();
    std::fs::create_dir(dir.join("ro")).unwrap();
    let mut runs: Vec<Vec<String>> = Vec::new();
    for e in std::fs::read_dir(root().join("tests/data/bad")).unwrap() {
        let p = e.unwrap().path();
        runs.push(vec!["check".into(), p.display().to_string()]);
    }
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    runs.extend([
        s(&["sweep", "d.yaml", "--travel", "-500:500:3"]),
        s(&["sweep", "d.yaml", "--rack", "900"]),
        s(&["surface", "d.yaml", "--lambda", "-80:80:5"]),
        s(&["roll", "d.yaml", "--roll", "80"]),
        s(&["plot", "d.yaml", "--chart", "camber", "-o", "/dev/full/x.png"]),
        s(&["sweep", "d.yaml", "-o", "/proc/version"]),
        s(&["sweep", "d.yaml", "-o", "no/such/dir/x.csv"]),
        s(&["report", "d.yaml", "--no-3d", "-o", "/proc/self/x"]),
        s(&["diff", "d.yaml", "d.yaml"]),
        s(&["export", "d.yaml", "-o", "/dev/full"]),
    ]);
    let mut checked = 0;
    for args in &runs {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run_in(dir, &a);
        if o.status.success() {
            continue;
        }
        let err = stderr(&o);
        for line in err.lines().filter(|l| l.starts_with("wishbone: ")) {
            let parts: Vec<&str> = line["wishbone: ".len()..].split(": ").map(str::trim).filter(|p| p.len() >= 8).collect();
            for (i, p) in parts.iter().enumerate() {
                assert!(!parts[i + 1..].iter().any(|q| q == p || q.contains(p)), "{a:?} says {p:?} twice: {line}");
            }
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} failure messages seen");
}

/// Legal but huge target bounds (`[-1e308, 1e308]`, and a sweep target of ±1e300): the report
/// drew its chart on an axis from −∞ to ∞ and aborted ("capacity overflow" counting its ticks).
/// Now the charts keep their curves' axis (the band clipped, the legend says so: the plot unit
/// tests), and every text shows the bounds in a few digits, not 309.
#[test]
fn huge_target_bounds_are_drawn_clipped_and_printed_short() {
    let (t, design) = scratch();
    let sample = sample_yaml();
    let at = sample.find("\ntargets:").expect("the sample has a targets section");
    let line_end = at + 1 + sample[at + 1..].find('\n').unwrap();
    let text = format!(
        "{}\n  kpi_deg: [-1e308, 1e308]\n  caster_deg: {{ over: travel, range: [-1e300, 1e300] }}{}",
        &sample[..line_end],
        &sample[line_end..]
    );
    assert!(text.contains("kpi_deg: [-1e308"), "the sample has a targets section");
    std::fs::write(&design, text).unwrap();
    let o = run_in(t.path(), &["report", "d.yaml", "-o", "r", "--no-3d", "--quiet"]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "exit {:?}: {}", o.status.code(), stderr(&o));
    let o2 = run_in(t.path(), &["check", "d.yaml", "--junit", "j.xml"]);
    assert!(matches!(o2.status.code(), Some(0 | 1)), "{}", stderr(&o2));
    for f in ["r/index.html", "r/summary.md", "r/targets.xml", "j.xml"] {
        let s = std::fs::read_to_string(t.path().join(f)).unwrap();
        assert!(!has_long_number(&s), "{f} prints a number of 40 digits or more");
    }
    assert!(!has_long_number(&stdout(&o2)), "check prints a number of 40 digits or more");
}

/// Whether `s` holds a run of 40 or more digits.
fn has_long_number(s: &str) -> bool {
    let mut run = 0;
    s.chars().any(|c| {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        run >= 40
    })
}
