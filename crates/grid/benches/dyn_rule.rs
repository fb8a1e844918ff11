//! A rule passed as `&dyn Rule` against the same rule by concrete type, on
//! 1000 × 1000 categorical grids (`combine_into`, one rayon thread so the two
//! are measured alike on a shared machine). Grid fusion calls the rule's batch
//! methods once per row, so both should run the same kernel: the issue's
//! target is `dyn` within 1.2× of the concrete type.
//!
//! - Conjunctive and MapPriority: dst-core's byte kernels (overridden batch methods);
//! - HitPriority: the default per-cell loop of `Rule::combine_categorical_slice`.
//!
//! Run: `cargo bench -p cogrid-grid --bench dyn_rule -- --warm-up-time 1 --measurement-time 3`

use cogrid_dst_core::rules::{Conjunctive, HitPriority, MapPriority, Rule};
use cogrid_dst_core::FocalSet;
use cogrid_grid::combine::combine_into;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

const N: usize = 1000;

/// A cheap deterministic pseudo-random grid of focal sets (xorshift).
fn grid(seed: u64) -> CategoricalGrid {
    let g = GridGeometry::new(0.0, 0.0, 0.2, N, N).unwrap();
    let mut s = seed;
    let cells = (0..N * N)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            FocalSet::from_bits_retain((s % 16) as u8)
        })
        .collect();
    CategoricalGrid::from_vec(g, cells).unwrap()
}

fn run<R: Rule + ?Sized>(
    out: &mut CategoricalGrid,
    a: &CategoricalGrid,
    b: &CategoricalGrid,
    rule: &R,
) {
    combine_into(out, a, b, rule).unwrap();
}

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (a, b) = (grid(1), grid(2));
    let mut out = a.clone();
    let mut group = c.benchmark_group("categorical_combine_into_1000x1000");
    group.throughput(Throughput::Elements((N * N) as u64));
    let rules: [(&str, &dyn Rule); 3] = [
        ("conjunctive", &Conjunctive),
        ("map_priority", &MapPriority),
        ("hit_priority", &HitPriority),
    ];
    for (name, dyn_rule) in rules {
        group.bench_function(BenchmarkId::new("concrete", name), |bn| {
            pool.install(|| match name {
                "conjunctive" => bn.iter(|| run(&mut out, &a, &b, &Conjunctive)),
                "map_priority" => bn.iter(|| run(&mut out, &a, &b, &MapPriority)),
                _ => bn.iter(|| run(&mut out, &a, &b, &HitPriority)),
            })
        });
        group.bench_function(BenchmarkId::new("dyn", name), |bn| {
            pool.install(|| bn.iter(|| run(&mut out, &a, &b, dyn_rule)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
