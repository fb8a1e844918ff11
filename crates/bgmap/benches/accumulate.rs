//! Accumulation speed: one observation into the run counters of a
//! 2000 × 2000 map (400 m × 400 m at 0.2 m). Cost follows the cells the
//! observation covers: a 100 m × 100 m vehicle window (250 k cells) and a
//! full-map observation (4 M cells); categorical and dense sources.

use cogrid_bgmap::{MapParams, RunAccumulator};
use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

mod support;
use support::{pools, random_raster};

fn observation(g: GridGeometry) -> CategoricalGrid {
    let sets = [
        FocalSet::F,
        FocalSet::F,
        FocalSet::THETA,
        FocalSet::O,
        FocalSet::M,
        FocalSet::I,
        FocalSet::D,
    ];
    random_raster(g, &sets, &mut 3)
}

fn accumulate(c: &mut Criterion) {
    let map = GridGeometry::new(-200.0, -200.0, 0.2, 2000, 2000).unwrap();
    let window = observation(GridGeometry::new(-30.0, 10.0, 0.2, 500, 500).unwrap());
    let full = observation(map);
    let dense_window = MassGrid::from_vec(
        *window.geometry(),
        window
            .cells()
            .iter()
            .map(|&a| Mass::categorical(a))
            .collect(),
    )
    .unwrap();
    for (name, brk) in [("keep", false), ("break", true)] {
        let params = MapParams {
            unknown_breaks_runs: brk,
            ..MapParams::default()
        };
        let mut acc = RunAccumulator::new(map, params).unwrap();
        let mut group = c.benchmark_group(format!("accumulate_unknown_{name}"));
        group.sample_size(20);
        for (n, pool) in pools() {
            group.throughput(Throughput::Elements(window.cells().len() as u64));
            group.bench_with_input(BenchmarkId::new("window_250k_threads", n), &n, |b, _| {
                pool.install(|| b.iter(|| acc.add(&window).unwrap()))
            });
            if !brk {
                group.bench_with_input(
                    BenchmarkId::new("dense_window_250k_threads", n),
                    &n,
                    |b, _| pool.install(|| b.iter(|| acc.add(&dense_window).unwrap())),
                );
                group.throughput(Throughput::Elements(full.cells().len() as u64));
                group.bench_with_input(BenchmarkId::new("full_4M_threads", n), &n, |b, _| {
                    pool.install(|| b.iter(|| acc.add(&full).unwrap()))
                });
            }
        }
        group.finish();
    }
}

fn classify(c: &mut Criterion) {
    let map = GridGeometry::new(-200.0, -200.0, 0.2, 2000, 2000).unwrap();
    let mut acc = RunAccumulator::new(map, MapParams::default()).unwrap();
    acc.add(&observation(map)).unwrap();
    let mut group = c.benchmark_group("classify_4M");
    group.throughput(Throughput::Elements(map.len() as u64));
    group.sample_size(20);
    for (n, pool) in pools() {
        group.bench_with_input(BenchmarkId::new("threads", n), &n, |b, _| {
            pool.install(|| b.iter(|| acc.classify()))
        });
    }
    group.finish();
}

criterion_group!(benches, accumulate, classify);
criterion_main!(benches);
