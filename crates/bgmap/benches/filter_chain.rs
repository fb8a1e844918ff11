//! The pipeline's per-frame chain with temporal filtering, on the ROI window
//! of the default scenario (450 × 450 cells at 0.2 m = 202 500 cells): binary
//! observations (mostly F and Θ, moving O blobs, some M and I) covering most
//! of the window, a map mostly P with some I, S and Θ.
//!
//! - `forward_step`: one [`ForwardFilter::step`];
//! - `forward_step_dense_obs`: the same with each observation handed over as
//!   a `MassGrid` of binary masses (an `Observation` that does not say
//!   `sets`);
//! - `forward_fuse_into`: one step + [`MapFusion::fuse_mass_into`] into a
//!   reused buffer;
//! - `forward_fuse_decisions_alloc`: one step + `fuse_mass` (allocating) +
//!   grid's `decisions` + a Bel(D) > 0.5 mask, what the root did per frame;
//! - `forward_fuse_decide_into`: one step + [`MapFusion::fuse_decide_into`];
//! - `forward_backward_50`: a whole [`filter_sequence`] forward + backward
//!   over 50 frames per iteration (time / 50 = per frame), emit does nothing.
//!
//! Each on the default rayon pool and on 1 thread.

use cogrid_bgmap::{filter_sequence, FilterMode, FilterParams, ForwardFilter, MapFusion};
use cogrid_dst_core::{decision, FocalSet, MapSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MapGrid, MassGrid, Raster};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

mod support;
use support::lcg;

const N: usize = 450;
const RES: f64 = 0.2;

fn window() -> GridGeometry {
    GridGeometry::new(0.0, 0.0, RES, N, N).unwrap()
}

/// Map: P with rectangles of I (buildings), S (parked cars) and Θ (never seen).
fn map() -> MapGrid {
    let g = window();
    let mut m = Raster::filled(g, MapSet::P);
    let mut s = 7u64;
    for (set, count, size) in [
        (MapSet::I, 40, 30),
        (MapSet::S, 60, 12),
        (MapSet::THETA, 20, 40),
    ] {
        for _ in 0..count {
            let (c0, r0) = (lcg(&mut s) as usize % N, lcg(&mut s) as usize % N);
            let (w, h) = (
                1 + lcg(&mut s) as usize % size,
                1 + lcg(&mut s) as usize % size,
            );
            for r in r0..(r0 + h).min(N) {
                for c in c0..(c0 + w).min(N) {
                    m[(c, r)] = set;
                }
            }
        }
    }
    m
}

/// Frame t: a 430 × 440 window (10 cells in from the south-west corner), F
/// within 40 m of a moving sensor and Θ beyond, 15 % Θ shadows, I on a few
/// walls, and moving O (cars) and M (parked) blobs.
fn frame(t: usize) -> CategoricalGrid {
    let (w, h) = (430usize, 440usize);
    let g = GridGeometry::new(10.0 * RES, 10.0 * RES, RES, w, h).unwrap();
    let mut s = 1000 + t as u64;
    let (sx, sy) = (100.0 + t as f64 * 0.5, 215.0);
    let mut cells = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            let (dx, dy) = (c as f64 - sx, r as f64 - sy);
            let d2 = dx * dx + dy * dy;
            let shadow = lcg(&mut s) % 100 < 15;
            cells.push(if d2 > 200.0 * 200.0 || shadow {
                FocalSet::THETA
            } else {
                FocalSet::F
            });
        }
    }
    let mut o = CategoricalGrid::from_vec(g, cells).unwrap();
    let mut blob = |c0: usize, r0: usize, bw: usize, bh: usize, a: FocalSet| {
        for r in r0..(r0 + bh).min(h) {
            for c in c0..(c0 + bw).min(w) {
                o[(c, r)] = a;
            }
        }
    };
    for k in 0..12 {
        blob((k * 37 + t * 2) % w, (k * 53) % h, 22, 10, FocalSet::O);
    }
    for k in 0..20 {
        blob((k * 71) % w, (k * 29 + 7) % h, 10, 20, FocalSet::M);
    }
    for k in 0..6 {
        blob((k * 97) % w, (k * 61) % h, 2, 60, FocalSet::I);
    }
    o
}

fn pools() -> Vec<(String, rayon::ThreadPool)> {
    let n = rayon::current_num_threads();
    let mut v = vec![(
        format!("threads_{n}"),
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap(),
    )];
    if n != 1 {
        v.push((
            "threads_1".into(),
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap(),
        ));
    }
    v
}

fn forward_params() -> FilterParams {
    FilterParams {
        mode: FilterMode::Forward,
        ..FilterParams::default()
    }
}

/// A filter warmed by 20 frames, so its state is mixed.
fn warmed() -> ForwardFilter {
    let mut f = ForwardFilter::new(window(), forward_params()).unwrap();
    for t in 0..20 {
        f.step(&frame(t)).unwrap();
    }
    f
}

fn chain(c: &mut Criterion) {
    let frames: Vec<CategoricalGrid> = (0..50).map(frame).collect();
    let dense: Vec<MassGrid> = frames[..8]
        .iter()
        .map(|g| g.map(|&a| Mass::categorical(a)))
        .collect();
    let fusion = MapFusion::new(&map());
    let mut group = c.benchmark_group("filter_chain_450x450");
    group.throughput(Throughput::Elements((N * N) as u64));
    group.sample_size(10);
    for (name, pool) in pools() {
        let mut f = warmed();
        let mut t = 0;
        group.bench_function(BenchmarkId::new("forward_step", &name), |b| {
            pool.install(|| {
                b.iter(|| {
                    t += 1;
                    f.step(&frames[t % frames.len()]).unwrap().cells().len()
                })
            })
        });
        group.bench_function(BenchmarkId::new("forward_step_dense_obs", &name), |b| {
            pool.install(|| {
                b.iter(|| {
                    t += 1;
                    f.step(&dense[t % dense.len()]).unwrap().cells().len()
                })
            })
        });
        let mut buf = Raster::filled(window(), Mass::vacuous());
        group.bench_function(BenchmarkId::new("forward_fuse_into", &name), |b| {
            pool.install(|| {
                b.iter(|| {
                    t += 1;
                    let s = f.step(&frames[t % frames.len()]).unwrap();
                    fusion.fuse_mass_into(s, &mut buf).unwrap();
                    buf.cells().len()
                })
            })
        });
        group.bench_function(
            BenchmarkId::new("forward_fuse_decisions_alloc", &name),
            |b| {
                pool.install(|| {
                    b.iter(|| {
                        t += 1;
                        let s = f.step(&frames[t % frames.len()]).unwrap();
                        let fin = fusion.fuse_mass(s).unwrap();
                        let dec = cogrid_grid::decision::decisions(&fin);
                        let dynamic = fin
                            .cells()
                            .iter()
                            .filter(|m| decision::mostly(m, FocalSet::D))
                            .count();
                        dec.cells().len() + dynamic
                    })
                })
            },
        );
        let mut decided = Raster::filled(window(), FocalSet::EMPTY);
        let mut dynamic = Raster::filled(window(), false);
        group.bench_function(BenchmarkId::new("forward_fuse_decide_into", &name), |b| {
            pool.install(|| {
                b.iter(|| {
                    t += 1;
                    let s = f.step(&frames[t % frames.len()]).unwrap();
                    fusion
                        .fuse_decide_into(s, &mut decided, &mut dynamic)
                        .unwrap();
                    dynamic.cells().len()
                })
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("filter_chain_450x450_fb");
    group.throughput(Throughput::Elements(frames.len() as u64));
    group.sample_size(10);
    let params = FilterParams {
        mode: FilterMode::ForwardBackward,
        ..FilterParams::default()
    };
    for (name, pool) in pools() {
        group.bench_function(BenchmarkId::new("forward_backward_50", &name), |b| {
            pool.install(|| {
                b.iter(|| {
                    let mut sum = 0.0f32;
                    filter_sequence(
                        window(),
                        &params,
                        frames.len(),
                        |t| Ok::<_, cogrid_bgmap::BgmapError>(&frames[t]),
                        |_, s| {
                            sum += s.cells()[0].get(FocalSet::F);
                            Ok(())
                        },
                    )
                    .unwrap();
                    sum
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, chain);
criterion_main!(benches);
