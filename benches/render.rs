//! Milliseconds per 1600 × 1200 frame (drawn at 3200 × 2400 and averaged down): device set-up, the
//! first frame (Mesa compiles the shaders on first use), and warm frames, each including
//! tessellation, drawing and readback; PNG encoding is timed apart. Run:
//! `WGPU_BACKEND=vulkan cargo bench --bench render` (lavapipe, for the CI figure).
//!
//! Besides wall time it prints the process's CPU time per frame (Linux): on a software rasteriser
//! that is the work itself, steady even when other jobs share the cores and inflate wall time.

use std::time::Instant;
use wishbone::picture::{encode_png, to_rgb};
use wishbone::render::Renderer;
use wishbone::scene::{Camera, Scene, SceneOptions, View};

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// User + system CPU time of this process so far, ms (0 where /proc is missing).
fn cpu_ms() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // The fields after the command name (which may hold spaces) start after the last ')'.
    let fields: Vec<&str> = stat.rsplit_once(')').map_or("", |(_, r)| r).split_whitespace().collect();
    let tick = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // utime and stime are fields 14 and 15 (1-based), in clock ticks of 10 ms on Linux.
    (tick(11) + tick(12)) * 10.0
}

fn warm(renderer: &Renderer, scene: &Scene, view: View, frames: usize) -> (f64, f64, f64) {
    let (w, h) = (1600, 1200);
    let cam = Camera::for_scene(view, scene, w, h);
    let _ = renderer.render(scene, &cam, w, h).expect("a frame");
    let cpu0 = cpu_ms();
    let mut times: Vec<f64> = (0..frames)
        .map(|_| {
            let t = Instant::now();
            let _ = renderer.render(scene, &cam, w, h).expect("a frame");
            ms(t)
        })
        .collect();
    let cpu = (cpu_ms() - cpu0) / frames as f64;
    times.sort_by(f64::total_cmp);
    (times[frames / 2], times[0], cpu)
}

fn main() {
    let (w, h) = (1600, 1200);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-front.yaml");
    let (design, corner) = wishbone::load(&path).expect("the sample design loads");
    let plain = Scene::from_pose(&design, &corner, corner.design_pose(), SceneOptions::default());
    let ghosted = Scene::ghosted(&design, &corner, corner.design_pose(), SceneOptions::default()).expect("ghost poses");

    let t = Instant::now();
    let renderer = Renderer::new().unwrap_or_else(|e| panic!("{e}"));
    let setup = ms(t);
    let info = renderer.info();
    let ss = wishbone::render::SUPERSAMPLE;
    println!("adapter: {} ({}, {}), {w}x{h} drawn at {}x{}", info.name, info.backend, info.device_type, w * ss, h * ss);
    println!("device set-up: {setup:.1} ms");

    let cam = Camera::for_scene(View::Iso, &plain, w, h);
    let t = Instant::now();
    let img = renderer.render(&plain, &cam, w, h).expect("a frame");
    println!("first frame (iso): {:.1} ms", ms(t));

    for (name, scene) in [("design pose", &plain), ("ghosted", &ghosted)] {
        for view in View::ALL {
            let (median, min, cpu) = warm(&renderer, scene, view, 11);
            println!("warm frame ({name}, {}): median {median:.1} ms, min {min:.1} ms, CPU {cpu:.0} ms", view.name());
        }
    }
    let t = Instant::now();
    let png = encode_png(&to_rgb(&img)).expect("png");
    println!("PNG encoding: {:.1} ms ({} KiB)", ms(t), png.len() / 1024);
}
