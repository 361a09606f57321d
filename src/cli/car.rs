//! `wishbone car CAR.yaml` (docs/car.md): the whole car's quantities and cornering states.

use super::{bad_input, environment, ignore_broken_pipe, output_failure, parse_range, DataFormat, DataOut, Failure, Outcome, Values};
use anyhow::Context;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;
use wishbone::car::{self, Car};
use wishbone::output::{self, Inputs};

#[derive(Debug, Args)]
pub struct CarArgs {
    /// The car file (YAML, docs/car.md): a front and a rear corner design, the mass, the lateral accelerations.
    pub car: PathBuf,
    /// The steady lateral accelerations to evaluate, g (+ turning left): MIN:MAX:N or a comma list. Default: the car file's `lateral_g` (or 0.5,1,1.5).
    #[arg(long, value_name = "G,G…", allow_hyphen_values = true, value_parser = parse_range)]
    pub lateral: Option<Values>,
    #[command(flatten)]
    pub out: DataOut,
}

/// Loads a car file and both its corners; a bad one is exit 2.
pub fn load(path: &std::path::Path) -> Result<Car, Failure> {
    Car::load(path).map_err(bad_input)
}

pub fn run(a: &CarArgs) -> Result<Outcome, Failure> {
    a.out.check()?;
    let car = load(&a.car)?;
    let lateral = match &a.lateral {
        Some(v) => {
            car::check_lateral(&v.0).map_err(|(_, m)| bad_input(anyhow::anyhow!("--lateral: {m}")))?;
            v.0.clone()
        }
        None => car.lateral_g.clone(),
    };
    let values = car::solve(&car, &lateral).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", car.file)))?;
    let rows = car::rows(&values);
    let mut notes: Vec<String> = car.warnings.iter().map(|w| format!("warning: {w}")).collect();
    for s in &values.states {
        for (axle, st) in [("front", &s.front), ("rear", &s.rear)] {
            if st.wheel_lift() {
                notes.push(format!(
                    "wheel lift: at {} g the {axle} inner wheel's load is {} N (the state is still reported)",
                    wishbone::format::shortest(s.lateral_g),
                    wishbone::format::decimals(st.load_inner_n, 1)
                ));
            }
        }
    }
    let results = car::check_targets(&car, &rows);
    for r in &results {
        notes.push(format!("target {}", r.line()));
    }
    let inputs = Inputs::new([&a.car, &car.front.path, &car.rear.path]);
    let metadata = [("wishbone.car.name", car.name.clone()), ("wishbone.car.sha256", car.content_hash())];
    let write = |w: &mut dyn Write| match a.out.format {
        DataFormat::Csv => car::table::write_csv(&rows, w),
        DataFormat::Json => car::table::write_json(&rows, w),
        DataFormat::Parquet => car::table::write_parquet(&rows, &metadata, w),
    };
    match &a.out.output {
        Some(path) => output::write_file(path, &inputs, write).map_err(output_failure)?,
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            write(&mut lock)
                .and_then(|_| lock.flush())
                .or_else(ignore_broken_pipe)
                .context("cannot write to stdout")
                .map_err(environment)?
        }
    }
    if !notes.is_empty() {
        let mut err = std::io::stderr().lock();
        for n in &notes {
            let _ = writeln!(err, "{n}");
        }
    }
    Ok(if results.iter().all(|r| r.met()) { Outcome::Ok } else { Outcome::CheckFailed })
}
