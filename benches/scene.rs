//! Criterion benchmarks of the scene builders (pure geometry, no GPU): a corner at its design pose
//! with its markers, the same with ghosts, and the surface picture; beside them what the roll-centre
//! marker costs: the full metrics (what it used to run, Ackermann's root solves included) against
//! the contact velocity alone (what it runs now). Run: `cargo bench --bench scene`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::path::Path;
use wishbone::scene::{default_surface, Scene, SceneOptions, SurfaceMetric};

fn scene(c: &mut Criterion) {
    let (design, corner) = wishbone::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-front.yaml")).unwrap();
    let pose = corner.pose_at_travel(12.0, 8.0).unwrap();
    let mut g = c.benchmark_group("scene");
    g.bench_function("from_pose with markers", |b| {
        b.iter(|| Scene::from_pose(&design, &corner, black_box(&pose), SceneOptions::default()))
    });
    g.bench_function("from_pose without markers", |b| {
        b.iter(|| Scene::from_pose(&design, &corner, black_box(&pose), SceneOptions { markers: false, ..Default::default() }))
    });
    g.bench_function("ghosted", |b| b.iter(|| Scene::ghosted(&design, &corner, black_box(&pose), SceneOptions::default()).unwrap()));
    g.bench_function("roll centre by the full metrics", |b| b.iter(|| corner.metrics(black_box(&pose)).roll_center_z_mm));
    g.bench_function("roll centre by the contact velocity", |b| b.iter(|| corner.contact_velocity(black_box(&pose))));
    let surface = default_surface(&design, &corner).unwrap();
    g.bench_function("surface (41 x 21)", |b| b.iter(|| Scene::surface(&design, &corner, black_box(&surface), SurfaceMetric::Camber)));
    g.finish();
}

criterion_group!(benches, scene);
criterion_main!(benches);
