//! `wishbone`: a thin edge over the library. Parses flags, runs the command, maps the result to
//! SPEC §4's exit status.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            // Help and version are successes; every other parse failure is usage: 2.
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli::run(cli) {
        Ok(cli::Outcome::Ok) => ExitCode::SUCCESS,
        Ok(cli::Outcome::CheckFailed) => ExitCode::from(1),
        Err(f) => {
            eprintln!("wishbone: {:#}", f.source);
            ExitCode::from(f.code)
        }
    }
}
