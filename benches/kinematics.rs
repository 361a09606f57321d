//! Criterion benchmarks of the closed form: the (λ, rack) surface per point (one and two threads
//! and rayon), a 61-point travel sweep with every metric, and CSV and Parquet of a large surface.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use std::path::Path;
use wishbone::sweep::{linspace, write_csv, write_parquet, Surface, Sweep, SweepStream, Table};

fn corner() -> (wishbone::Design, wishbone::Corner) {
    wishbone::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/fsae-front.yaml")).unwrap()
}

/// The calling thread's time on a CPU so far, ns (the first field of Linux's schedstat).
fn on_cpu_ns() -> Option<u64> {
    // The kernel brings the running thread's total up to date when it yields (otherwise it is as
    // of the last tick, and a short sample reads zero).
    std::thread::yield_now();
    std::fs::read_to_string("/proc/thread-self/schedstat").ok()?.split_whitespace().next()?.parse().ok()
}

fn surface(c: &mut Criterion) {
    let (_, corner) = corner();
    let (lo, hi) = corner.lambda_range(0.0).unwrap();
    let l0 = corner.design_pose().lambda;
    let lambdas = linspace((l0 - 0.15).max(lo).to_degrees(), (l0 + 0.15).min(hi).to_degrees(), 1000);
    let racks = linspace(-30.0, 30.0, 1000);

    let mut g = c.benchmark_group("surface");
    g.throughput(Throughput::Elements(1));
    // One point: the seed's two stages at (λ, rack), on one core.
    g.bench_function("point (arms + knuckle + angles)", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % 1000;
            let p = corner.pose(black_box(lambdas[i].to_radians()), black_box(racks[999 - i])).unwrap();
            black_box(wishbone::kinematics::camber_deg(&p.spin_axis) + wishbone::kinematics::toe_deg(&p.spin_axis))
        })
    });
    g.sample_size(10);
    g.throughput(Throughput::Elements(1_000_000));
    // A million points: the time in ms is the time a point in ns (issue 13: ≤ 40 on one core, ≥ 1.9×
    // faster on two).
    g.bench_function("1000x1000 grid (rayon)", |b| b.iter(|| Surface::compute(&corner, &lambdas, &racks).unwrap()));
    // Fresh cells (Surface::compute), then the same into a surface of the same size reusing its
    // 72 MB of cells (Surface::recompute): the solve without the page faults of fresh memory.
    let mut reused = Surface::compute(&corner, &lambdas, &racks).unwrap();
    for (cells, suffix) in [(false, ""), (true, ", cells reused")] {
        let mut solve = || {
            if cells {
                reused.recompute(&corner, &lambdas, &racks).unwrap();
            } else {
                black_box(Surface::compute(&corner, &lambdas, &racks).unwrap());
            }
        };
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let name = format!("1000x1000 grid ({threads} thread{}{suffix})", if threads == 1 { "" } else { "s" });
            g.bench_function(name, |b| b.iter(|| pool.install(&mut solve)));
        }
        // On one thread, timed by the thread's own time on a CPU (Linux's schedstat) rather than
        // the wall clock, so that the figure holds on a machine shared with other work.
        if on_cpu_ns().is_some() {
            let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
            g.bench_function(format!("1000x1000 grid (1 thread, on-CPU time{suffix})"), |b| {
                b.iter_custom(|iters| {
                    one.install(|| {
                        let start = on_cpu_ns().unwrap();
                        for _ in 0..iters {
                            solve();
                        }
                        std::time::Duration::from_nanos(on_cpu_ns().unwrap() - start)
                    })
                })
            });
        }
    }
    let s = Surface::compute(&corner, &lambdas, &racks).unwrap();
    g.bench_function("1000x1000 grid to CSV (rayon)", |b| {
        b.iter_batched(|| Vec::with_capacity(300 << 20), |mut out| write_csv(&s, &mut out).unwrap(), BatchSize::LargeInput)
    });
    g.bench_function("1000x1000 grid to Parquet (rayon)", |b| {
        b.iter_batched(|| Vec::with_capacity(150 << 20), |mut out| write_parquet(&s, &[], &mut out).unwrap(), BatchSize::LargeInput)
    });
    g.finish();
}

fn sweep(c: &mut Criterion) {
    let (design, corner) = corner();
    let travel = linspace(-design.travel.droop, design.travel.bump, 61);
    let mut g = c.benchmark_group("sweep");
    g.bench_function("61-point travel sweep, every metric", |b| b.iter(|| Sweep::run(&corner, black_box(&travel), &[0.0]).unwrap()));
    g.bench_function("61-point rack sweep, every metric", |b| {
        let racks = linspace(-30.0, 30.0, 61);
        b.iter(|| Sweep::run(&corner, &[0.0], black_box(&racks)).unwrap())
    });
    // One pose with every column (exact derivatives; Ackermann's partner poses included), on one
    // core: the per-pose cost of a sweep.
    g.throughput(Throughput::Elements(1));
    g.bench_function("one pose, every column (rack 10)", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % travel.len();
            corner.metrics_at(black_box(travel[i] * 0.1), black_box(10.0)).unwrap()
        })
    });
    g.bench_function("one pose, every column (rack 0)", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % travel.len();
            corner.metrics_at(black_box(travel[i] * 0.1), black_box(0.0)).unwrap()
        })
    });
    g.sample_size(10);
    let (tt, rr) = (linspace(-30.0, 30.0, 10001), linspace(-20.0, 20.0, 11));
    g.throughput(Throughput::Elements((tt.len() * rr.len()) as u64));
    g.bench_function("110011-pose sweep, every column (rayon)", |b| b.iter(|| Sweep::run(&corner, black_box(&tt), &rr).unwrap()));
    // The same poses as `wishbone sweep` computes them, streamed (Ackermann's partner table solved
    // up front, then each row's columns into one reused buffer), on one thread and without the
    // text: the per-pose cost of a steered sweep, as the throughput's time per element.
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    g.bench_function("110011-pose sweep streamed, every column (1 thread, no text)", |b| {
        b.iter(|| {
            one.install(|| {
                let stream = SweepStream::new(&corner, black_box(&tt), &rr).unwrap();
                let (mut row, mut sum) = (Vec::new(), 0.0);
                for i in 0..stream.len() {
                    row.clear();
                    stream.row(i, &mut row);
                    sum += row.iter().flatten().sum::<f64>();
                }
                black_box(sum)
            })
        })
    });
    g.finish();
}

/// One load case (SPEC §9, issue 23: ≤ 5 µs): the case's pose at its travel and rack, then the
/// statics, each of the bundled FSAE corner's three cases in turn; and the statics alone at a
/// pose already solved.
fn loads(c: &mut Criterion) {
    let (design, corner) = corner();
    let mut g = c.benchmark_group("loads");
    g.throughput(Throughput::Elements(1));
    g.bench_function("one case (pose + statics)", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % design.loads.len();
            black_box(wishbone::kinematics::statics::solve(&design, &corner, black_box(&design.loads[i])).unwrap())
        })
    });
    let case = &design.loads[1];
    let pose = corner.pose_at_travel(case.travel, case.rack).unwrap();
    g.bench_function("statics alone (a solved pose)", |b| {
        b.iter(|| {
            black_box(
                wishbone::kinematics::statics::solve_at(
                    &design,
                    &corner,
                    black_box(&pose),
                    &case.name,
                    case.force,
                    case.moment_nm,
                    case.travel,
                )
                .unwrap(),
            )
        })
    });
    g.finish();
}

/// Packaging (docs/packaging.md) on docs/packaging.md's worked example: both clearances at one solved pose
/// (the budget: 2 µs), and the worst of each over the whole travel × rack domain on one
/// core (budget: 20 ms).
fn packaging(c: &mut Criterion) {
    use wishbone::kinematics::packaging::{worst_over, Domain};
    let (design, corner) = wishbone::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/packaging-front.yaml")).unwrap();
    let solids = corner.packaging.unwrap();
    let mut g = c.benchmark_group("packaging");
    let poses: Vec<_> =
        [(0.0, 0.0), (-30.0, 30.0), (12.0, -10.0), (25.0, 20.0)].iter().map(|&(t, r)| corner.pose_at_travel(t, r).unwrap()).collect();
    g.throughput(Throughput::Elements(1));
    g.bench_function("both clearances at one pose (a solved pose)", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % poses.len();
            black_box(solids.clearance(black_box(&poses[i])))
        })
    });
    // The same by the thread's own time on a CPU (a machine shared with other work inflates the
    // wall clock, not this).
    if on_cpu_ns().is_some() {
        g.bench_function("both clearances at one pose (a solved pose, on-CPU time)", |b| {
            b.iter_custom(|iters| {
                let start = on_cpu_ns().unwrap();
                for i in 0..iters {
                    black_box(solids.clearance(black_box(&poses[i as usize % poses.len()])));
                }
                std::time::Duration::from_nanos(on_cpu_ns().unwrap() - start)
            })
        });
    }
    let domain = Domain::of(&design);
    g.sample_size(10);
    // The search runs on the calling thread alone: one core. A fresh corner each time, so that
    // its rack slices are found again (as `wishbone clearance` finds them).
    g.bench_function("worst over travel x rack (one thread, fresh corner)", |b| {
        b.iter_batched(
            || wishbone::Corner::new(&design).unwrap(),
            |corner| black_box(worst_over(&corner, &solids, &domain).unwrap()),
            BatchSize::SmallInput,
        )
    });
    if on_cpu_ns().is_some() {
        g.bench_function("worst over travel x rack (one thread, on-CPU time, fresh corner)", |b| {
            b.iter_custom(|iters| {
                let mut total = 0;
                for _ in 0..iters {
                    let corner = wishbone::Corner::new(&design).unwrap();
                    let start = on_cpu_ns().unwrap();
                    black_box(worst_over(&corner, &solids, &domain).unwrap());
                    total += on_cpu_ns().unwrap() - start;
                }
                std::time::Duration::from_nanos(total)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, surface, sweep, loads, packaging);
criterion_main!(benches);
