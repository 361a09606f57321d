//! `wishbone diff EXPECTED_DIR ACTUAL_DIR -o OUT` (wishbone::diff).

use super::{bad_input, output_failure, print_out, DiffArgs, Failure, MetricArg, Outcome};
use std::path::{Path, PathBuf};
use wishbone::diff::{self as folder, Metric};
use wishbone::picture::diff::{PixelTolerance, Tolerance, DEFAULT_FLIP};

/// `path` with its links resolved as far as it exists (an output folder need not exist yet).
fn resolved(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut rest = Vec::new();
    let mut p = abs.as_path();
    loop {
        if let Ok(c) = std::fs::canonicalize(p) {
            return rest.iter().rev().fold(c, |acc: PathBuf, n| acc.join(n));
        }
        match (p.parent(), p.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                p = parent;
            }
            _ => return abs,
        }
    }
}

/// Whether `CI` is set (and not `false` or `0`), as CI systems set it.
fn on_ci() -> bool {
    std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0")
}

pub fn diff_folders(a: &DiffArgs) -> Result<Outcome, Failure> {
    let (e, act) = (&a.expected, &a.actual);
    for (p, other) in [(e, act), (act, e)] {
        if !p.is_dir() {
            return Err(bad_input(anyhow::anyhow!(
                "{}: not a folder, but {} is: give two pictures or two folders",
                p.display(),
                other.display()
            )));
        }
    }
    if a.diff_out.is_some() {
        return Err(bad_input(anyhow::anyhow!("--diff-out is for two pictures; with two folders each difference image goes into -o OUT")));
    }
    let bad_tolerance = |e: String| bad_input(anyhow::anyhow!("--tolerance: {e}"));
    let metric = match (a.metric, a.tolerance.as_deref()) {
        (MetricArg::Flip, None) => Metric::Flip(DEFAULT_FLIP),
        (MetricArg::Flip, Some(t)) => Metric::Flip(Tolerance::parse(t).map_err(bad_tolerance)?),
        (MetricArg::Pixel, None) => Metric::Pixel(PixelTolerance { pixel_threshold: 8, max_differing: 0.001 }),
        (MetricArg::Pixel, Some(t)) => Metric::Pixel(PixelTolerance::parse(t).map_err(bad_tolerance)?),
    };
    let Some(out) = &a.output else {
        return Err(bad_input(anyhow::anyhow!("two folders need -o OUT, the folder the page, junit.xml and summary.md go into")));
    };
    if a.update && on_ci() {
        return Err(bad_input(anyhow::anyhow!(
            "--update is refused under CI (CI is set): it would make the failing pictures the expected ones; run it on your own machine"
        )));
    }
    // OUT inside an input folder would be compared by the next run; OUT holding one is refused
    // by the folder writer.
    let real_out = resolved(out);
    for root in [e, act] {
        if real_out.starts_with(resolved(root)) {
            return Err(bad_input(anyhow::anyhow!(
                "{}: refusing to write inside the compared folder {} (the next run would compare its pictures too)",
                out.display(),
                root.display()
            )));
        }
    }
    let d = folder::compare(e, act, metric).map_err(|err| Failure { code: err.exit_code(), source: err.into() })?;
    folder::write(out, &d).map_err(output_failure)?;
    let mut text = format!("{}; {} written\n", folder::headline(&d), out.join("index.html").display());
    if a.update && d.failures() > 0 {
        let n = folder::update(&d).map_err(|err| Failure { code: err.exit_code(), source: err.into() })?;
        text.push_str(&format!("updated {n} pictures in {}\n", e.display()));
    }
    print_out(&text)?;
    Ok(if d.failures() > 0 { Outcome::CheckFailed } else { Outcome::Ok })
}
