//! Every chart of one design as PNG, from the design file to the encoded bytes, timed.
//!
//! `cargo bench --bench plot` prints the total for a cold run (the sweeps and the surface solved
//! on first use, as `wishbone report` does) and the best of a few warm runs (drawing and
//! encoding only). The target: the cold total under 1 s in a release build.

use std::path::Path;
use std::time::{Duration, Instant};
use wishbone::plot::{self, Chart, Format, PlotInput, Subject};

fn all_charts(input: &PlotInput) -> (usize, usize) {
    let (mut n, mut bytes) = (0, 0);
    for chart in Chart::all().filter(|c| c.not_applicable(&input.main.design).is_none()) {
        let png = plot::draw(chart, input, plot::style::DEFAULT_SIZE, Format::Png).expect("chart draws");
        n += 1;
        bytes += png.len();
    }
    (n, bytes)
}

fn main() {
    // `cargo test --benches` runs this too; keep that quick.
    let quick = std::env::args().any(|a| a == "--test");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-front.yaml");
    let t0 = Instant::now();
    let input = PlotInput::new(Subject::load(&path).expect("design loads"), None::<Subject>);
    let (n, bytes) = all_charts(&input);
    let cold = t0.elapsed();
    let mut warm = Duration::MAX;
    for _ in 0..if quick { 1 } else { 5 } {
        let t = Instant::now();
        all_charts(&input);
        warm = warm.min(t.elapsed());
    }
    println!(
        "plot: {n} charts of {} as {}x{} PNG ({:.1} MB): cold {:.0} ms (load, sweeps, surface, draw, encode), warm {:.0} ms (draw, encode)",
        path.file_name().unwrap().to_string_lossy(),
        plot::style::DEFAULT_SIZE.0,
        plot::style::DEFAULT_SIZE.1,
        bytes as f64 / 1e6,
        cold.as_secs_f64() * 1e3,
        warm.as_secs_f64() * 1e3
    );
}
