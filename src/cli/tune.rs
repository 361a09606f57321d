//! `wishbone sensitivity` and `wishbone tune` (docs/sensitivity.md) at the edge: flags to a job, tables out.

use super::{bad_input, environment, load, output_failure, print_out, Failure, Format, Outcome, SensitivityArgs, TuneArgs};
use anyhow::Context;
use std::fmt::Write as _;
use std::io::Write;
use wishbone::format::display;
use wishbone::format::span;
use wishbone::kinematics::sensitivity;
use wishbone::output::{self, Inputs};

pub fn sensitivity(a: &SensitivityArgs) -> Result<Outcome, Failure> {
    let (design, _corner) = load(&a.design)?;
    let rows = sensitivity::sensitivities(&design);
    let write = |w: &mut dyn Write| match a.out.format {
        Format::Csv => wishbone::sweep::write_csv(&wishbone::sweep::SensitivityTable::new(&rows), w),
        Format::Json => wishbone::sweep::write_json(&wishbone::sweep::SensitivityTable::new(&rows), w),
    };
    match &a.out.output {
        Some(path) => output::write_file(path, &Inputs::new([&a.design]), write).map_err(output_failure)?,
        None => {
            let mut buf = Vec::new();
            write(&mut buf).context("cannot format the table").map_err(environment)?;
            print_out(&String::from_utf8_lossy(&buf))?;
        }
    }
    Ok(Outcome::Ok)
}

pub fn tune(a: &TuneArgs) -> Result<Outcome, Failure> {
    let (design, _corner) = load(&a.design)?;
    let job = wishbone::tune::job(&design, &a.free, a.limit, a.minimize.as_deref())
        .map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
    if let Some(w) = wishbone::tune::limit_warning(&design, job.limit_mm) {
        // As main prints errors: an unwritable stderr is no reason to fail.
        let _ = writeln!(std::io::stderr().lock(), "wishbone: warning: {w}");
    }
    // A design error already names the file; the others get it in front.
    let t = wishbone::tune::tune(&design, &job).map_err(|e| match e {
        wishbone::tune::TuneError::Design(d) => bad_input(d),
        e => bad_input(anyhow::anyhow!("{}: {e}", design.file)),
    })?;
    output::write_bytes(&a.output, &Inputs::new([&a.design]), t.text.as_bytes()).map_err(output_failure)?;

    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} — tuned {} → {} (each coordinate within ±{} mm)",
        design.name,
        a.design.display(),
        a.output.display(),
        wishbone::format::shortest(a.limit)
    );
    let _ = writeln!(out, "\nMoved coordinates\n  {:<28} {:>12} {:>12} {:>10}", "coordinate", "before", "after", "change");
    for (c, before, after) in &t.moves {
        let _ = writeln!(out, "  {:<28} {:>12} {:>12} {:>10}", c.label(), display(*before), display(*after), display(after - before));
    }
    if t.after.targets.is_empty() {
        let _ = writeln!(out, "\nNo targets.");
    } else {
        let _ = writeln!(out, "\nTargets\n  {:<28} {:<28} {:<30} after", "quantity", "range", "before");
        let span = |min, max| span(min, max, display);
        for (b, f) in t.before.targets.iter().zip(&t.after.targets) {
            let tg = &f.target;
            let pass = |p: bool| if p { "PASS" } else { "FAIL" };
            // The cells are composed first so that each pads as one.
            #[allow(clippy::format_in_format_args)]
            let _ = writeln!(
                out,
                "  {:<28} {:<28} {:<30} {}",
                tg.quantity,
                format!("[{}, {}] over {}", display(tg.min), display(tg.max), tg.scope.as_str()),
                format!("{} {}", pass(b.pass), span(b.min, b.max)),
                format!("{} {}", pass(f.pass), span(f.min, f.max)),
            );
        }
    }
    if let (Some(c), Some(b), Some(f)) = (job.minimize, t.before.column_range(), t.after.column_range()) {
        let ratio = if f > 0.0 { format!(" ({}× smaller)", display(b / f)) } else { String::new() };
        let _ = writeln!(out, "\nMinimized {} over travel: range {} → {} {}{}", c.name, display(b), display(f), c.unit, ratio);
    }
    out.push_str(&wishbone::tune::outcome_text(&design, &job, &t));
    let met = t.after.all_met();
    print_out(&out)?;
    Ok(if met { Outcome::Ok } else { Outcome::CheckFailed })
}
