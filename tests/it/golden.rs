//! Golden-image checks shared by the render and chart tests.
//!
//! `tests/golden/<name>.png` is the expected image, compared with NVIDIA's FLIP under each test's
//! [`Tolerance`] (a bound on the mean FLIP error and on a high percentile of it; see
//! `wishbone::picture::diff`). On a mismatch the test writes `<name>.new.png` and `<name>.diff.png` (the
//! FLIP error map) beside it and prints the command that blesses it.
//! `UPDATE_GOLDEN=1` blesses failing or missing goldens, `UPDATE_GOLDEN=force` all of them; any
//! other value is an error. Under `CI` nothing is ever written to the goldens: a mismatch or a
//! missing golden fails.

use image::RgbaImage;
use std::path::PathBuf;
use wishbone::picture::diff::{compare, Comparison, Tolerance};

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

#[derive(PartialEq)]
enum Update {
    No,
    Failing,
    Force,
}

fn update_mode() -> Update {
    let on_ci = std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0");
    let mode = match std::env::var("UPDATE_GOLDEN").as_deref() {
        Err(_) | Ok("") | Ok("0") => Update::No,
        Ok("1") => Update::Failing,
        Ok("force") => Update::Force,
        Ok(other) => panic!("UPDATE_GOLDEN={other}: expected 1 (bless failing or missing goldens) or force (bless all)"),
    };
    if on_ci && mode != Update::No {
        panic!("UPDATE_GOLDEN is set under CI: goldens are never blessed in CI; bless locally and commit them");
    }
    mode
}

/// Compares `actual` with the golden `name` under `tol` (see the module docs).
pub fn check(name: &str, actual: &RgbaImage, tol: Tolerance) {
    let dir = golden_dir();
    let path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    let mode = update_mode();
    let bless = format!("UPDATE_GOLDEN=1 cargo test --release --test it -- {name}");
    let save = |p: &PathBuf, img: &RgbaImage| img.save(p).unwrap_or_else(|e| panic!("cannot write {}: {e}", p.display()));
    if mode == Update::Force {
        std::fs::create_dir_all(&dir).unwrap();
        save(&path, actual);
        return;
    }
    let expected = match image::open(&path) {
        Ok(img) => img.to_rgba8(),
        Err(_) if mode == Update::Failing => {
            std::fs::create_dir_all(&dir).unwrap();
            save(&path, actual);
            eprintln!("blessed new golden {}", path.display());
            return;
        }
        Err(e) => {
            save(&new_path, actual);
            panic!(
                "golden {} is missing or unreadable ({e}); the actual image is at {}. To bless: {bless}",
                path.display(),
                new_path.display()
            );
        }
    };
    let outcome = compare(&expected, actual, &tol);
    match outcome {
        Ok((c, _)) if c.within => {
            let _ = std::fs::remove_file(&new_path);
            let _ = std::fs::remove_file(&diff_path);
        }
        _ if mode == Update::Failing => {
            save(&path, actual);
            eprintln!("blessed {}", path.display());
        }
        Ok((c, map)) => {
            save(&new_path, actual);
            save(&diff_path, &map.to_image());
            panic!("{name}: {}\n  actual: {}\n  diff:   {}\n  to bless: {bless}", c.summary(&tol), new_path.display(), diff_path.display());
        }
        Err(e) => {
            save(&new_path, actual);
            panic!("{name}: {e}\n  actual: {}\n  to bless: {bless}", new_path.display());
        }
    }
}

/// The FLIP comparison of `actual` with the golden `name` under `tol`, without writing anything:
/// for the tests that prove a tolerance by breaking a picture.
pub fn compare_with(name: &str, actual: &RgbaImage, tol: Tolerance) -> Comparison {
    let path = golden_dir().join(format!("{name}.png"));
    let expected = image::open(&path).unwrap_or_else(|e| panic!("golden {}: {e}", path.display())).to_rgba8();
    compare(&expected, actual, &tol).unwrap_or_else(|e| panic!("{name}: {e}")).0
}
