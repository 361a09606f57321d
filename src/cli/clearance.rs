//! `wishbone clearance` (docs/packaging.md) at the edge: the domain from the flags, the table out.

use super::{bad_input, environment, load, output_failure, print_out, ClearanceArgs, Failure, Format, Outcome};
use anyhow::Context;
use std::io::Write;
use wishbone::kinematics::packaging::{self, Domain};
use wishbone::output::{self, Inputs};

pub fn clearance(a: &ClearanceArgs) -> Result<Outcome, Failure> {
    let (design, corner) = load(&a.design)?;
    let Some(solids) = corner.packaging else {
        return Err(bad_input(anyhow::anyhow!(
            "{}: the design has no `packaging` section (docs/packaging.md: rim_inner_diameter, tyre, tubes, ball_joints)",
            design.file
        )));
    };
    let span = |v: &[f64]| (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let mut domain = Domain::of(&design);
    if let Some(t) = &a.travel {
        domain.travel = span(&t.0);
    }
    if let Some(r) = &a.rack {
        if design.rack.is_none() && r.0.iter().any(|&v| v != 0.0) {
            return Err(bad_input(anyhow::anyhow!("{}: --rack: a rear corner has no rack", design.file)));
        }
        domain.rack = span(&r.0);
    }
    let worst = packaging::worst_over(&corner, &solids, &domain).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", design.file)))?;
    let write = |w: &mut dyn Write| match a.format {
        Format::Csv => packaging::table::write_csv(&worst, w),
        Format::Json => packaging::table::write_json(&worst, w),
    };
    match &a.output {
        Some(path) => output::write_file(path, &Inputs::new([&a.design]), write).map_err(output_failure)?,
        None => {
            let mut buf = Vec::new();
            write(&mut buf).context("cannot format the table").map_err(environment)?;
            print_out(&String::from_utf8_lossy(&buf))?;
        }
    }
    Ok(Outcome::Ok)
}
