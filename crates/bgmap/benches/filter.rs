//! Temporal filter speed: one forward step on a 500 × 500 state (100 m ×
//! 100 m at 0.2 m) with a full-window binary observation, both combinations.

use cogrid_bgmap::{FilterCombination, FilterParams, ForwardFilter};
use cogrid_dst_core::FocalSet;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

mod support;
use support::{pools, random_raster};

fn forward(c: &mut Criterion) {
    let g = GridGeometry::new(0.0, 0.0, 0.2, 500, 500).unwrap();
    let sets = [
        FocalSet::F,
        FocalSet::THETA,
        FocalSet::O,
        FocalSet::M,
        FocalSet::I,
    ];
    let mut s = 5u64;
    let frames: Vec<CategoricalGrid> = (0..4).map(|_| random_raster(g, &sets, &mut s)).collect();
    let mut group = c.benchmark_group("filter_forward_step_250k");
    group.throughput(Throughput::Elements(g.len() as u64));
    group.sample_size(20);
    for (name, comb) in [
        (
            "observation_priority",
            FilterCombination::ObservationPriority,
        ),
        ("conjunctive", FilterCombination::Conjunctive),
    ] {
        for (n, pool) in pools() {
            let p = FilterParams {
                combination: comb,
                ..FilterParams::default()
            };
            let mut f = ForwardFilter::new(g, p).unwrap();
            let mut t = 0;
            group.bench_with_input(
                BenchmarkId::new(format!("{name}_threads"), n),
                &n,
                |b, _| {
                    pool.install(|| {
                        b.iter(|| {
                            t += 1;
                            f.step(&frames[t % frames.len()]).unwrap().cells().len()
                        })
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, forward);
criterion_main!(benches);
