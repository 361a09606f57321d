//! `wishbone`: a thin edge over the library. Parses flags, runs the command, maps the result to
//! docs/commands.md's exit status.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    quiet_vulkan_probe();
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
            // An unwritable stderr (a full disk behind 2>) leaves the exit status to say it.
            use std::io::Write;
            let _ = writeln!(std::io::stderr().lock(), "wishbone: {}", message(&f.source));
            ExitCode::from(f.code)
        }
    }
}

/// The error and its causes, joined by ": ". Each error type either quotes its cause in its own
/// text or exposes it as its source, never both (issue 27), so the chain says each thing once.
fn message(e: &anyhow::Error) -> String {
    e.chain().map(|cause| cause.to_string()).collect::<Vec<_>>().join(": ")
}

/// Mesa's Vulkan device-select layer prints "XDG_RUNTIME_DIR is invalid or not set" on every start
/// where that variable is missing (CI, containers, cron); it only orders devices, so without a
/// session directory it is turned off. Set before any thread exists.
fn quiet_vulkan_probe() {
    let runtime_dir_ok = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
    if !runtime_dir_ok && std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}
