//! Uncertain borders on a 1000 × 1000 map (200 m at 0.2 m, 1 % S and 1 % I
//! cells): the cost must not grow with the radius (`map_border_cells`).

use cogrid_bgmap::uncertain_borders;
use cogrid_dst_core::MapSet;
use cogrid_grid::GridGeometry;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

mod support;
use support::random_raster;

fn borders(c: &mut Criterion) {
    let g = GridGeometry::new(0.0, 0.0, 0.2, 1000, 1000).unwrap();
    let mut sets = vec![MapSet::P; 98];
    sets.extend([MapSet::S, MapSet::I]);
    let map = random_raster(g, &sets, &mut 7);
    let mut group = c.benchmark_group("uncertain_borders");
    group.throughput(Throughput::Elements(g.len() as u64));
    group.sample_size(10);
    for r in [2usize, 20, 2000] {
        group.bench_with_input(BenchmarkId::from_parameter(r), &r, |b, &r| {
            b.iter(|| uncertain_borders(&map, r))
        });
    }
    group.finish();
}

criterion_group!(benches, borders);
criterion_main!(benches);
