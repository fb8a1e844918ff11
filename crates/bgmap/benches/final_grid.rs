//! Final grid speed: one full-map final grid for a 400 m × 400 m map at 0.2 m
//! (2000 × 2000 = 4 M cells), binary masses, on 1 and 2 threads; and the dense
//! path on a smaller map.

use cogrid_bgmap::MapFusion;
use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MapGrid, MassGrid};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

mod support;
use support::{lcg, pools, random_raster};

fn scene(n: usize) -> (MapGrid, CategoricalGrid) {
    let g = GridGeometry::new(-200.0, -200.0, 400.0 / n as f64, n, n).unwrap();
    let mut s = 1u64;
    let map_sets = [MapSet::P, MapSet::P, MapSet::I, MapSet::S, MapSet::THETA];
    let obs_sets = [
        FocalSet::F,
        FocalSet::O,
        FocalSet::THETA,
        FocalSet::M,
        FocalSet::I,
        FocalSet::D,
    ];
    let map = random_raster(g, &map_sets, &mut s);
    let obs = random_raster(g, &obs_sets, &mut s);
    (map, obs)
}

fn categorical(c: &mut Criterion) {
    let (map, obs) = scene(2000);
    let fusion = MapFusion::new(&map);
    let mut out = CategoricalGrid::filled(*map.geometry(), FocalSet::THETA);
    let mut group = c.benchmark_group("final_grid_categorical_4M");
    group.throughput(Throughput::Elements(map.cells().len() as u64));
    group.sample_size(30);
    for (n, pool) in pools() {
        group.bench_with_input(BenchmarkId::new("into_threads", n), &n, |b, _| {
            pool.install(|| b.iter(|| fusion.fuse_categorical_into(&obs, &mut out).unwrap()))
        });
        group.bench_with_input(BenchmarkId::new("alloc_threads", n), &n, |b, _| {
            pool.install(|| b.iter(|| fusion.fuse_categorical(&obs).unwrap()))
        });
    }
    // A typical vehicle window (100 m × 100 m) fused into the full map.
    let w = CategoricalGrid::from_vec(
        GridGeometry::new(-50.0, -50.0, 0.2, 500, 500).unwrap(),
        obs.cells()[..250_000].to_vec(),
    )
    .unwrap();
    for (n, pool) in pools() {
        group.bench_with_input(
            BenchmarkId::new("window_500x500_into_threads", n),
            &n,
            |b, _| pool.install(|| b.iter(|| fusion.fuse_categorical_into(&w, &mut out).unwrap())),
        );
    }
    group.finish();
}

fn dense(c: &mut Criterion) {
    let (map, obs) = scene(500);
    let fusion = MapFusion::new(&map);
    let dense_obs = MassGrid::from_vec(
        *obs.geometry(),
        obs.cells().iter().map(|&a| Mass::categorical(a)).collect(),
    )
    .unwrap();
    let mut out = MassGrid::filled(*map.geometry(), Mass::vacuous());
    let mut group = c.benchmark_group("final_grid_dense_250k");
    group.throughput(Throughput::Elements(map.cells().len() as u64));
    group.sample_size(20);
    for (n, pool) in pools() {
        group.bench_with_input(BenchmarkId::new("binary_masses_threads", n), &n, |b, _| {
            pool.install(|| b.iter(|| fusion.fuse_mass_into(&dense_obs, &mut out).unwrap()))
        });
    }
    group.finish();
}

/// The scatter form of the kernel, for comparison only.
fn scatter(map: FocalSet, obs: &Mass) -> Mass {
    let b = map.bits();
    let v = obs.as_array();
    let mut out = [0.0f32; 16];
    for (c, &x) in v.iter().enumerate() {
        let z = b & c as u8;
        out[if z == 0 { b } else { z } as usize] += x;
    }
    Mass::from_array_unchecked(out)
}

/// Per-cell kernels on 4096 cells (in cache): the crate's specialised kernel,
/// a scatter, and dst-core's general `MapPriority` rule.
fn kernel(c: &mut Criterion) {
    use cogrid_bgmap::map_priority_categorical_map;
    use cogrid_dst_core::rules::{MapPriority, Rule};
    let mut s = 9u64;
    let maps: Vec<FocalSet> = (0..4096)
        .map(|_| MapSet::from_bits_retain((lcg(&mut s) % 8) as u8).refine())
        .collect();
    let obs: Vec<Mass> = (0..4096)
        .map(|_| {
            let mut a = [0.0f32; 16];
            for _ in 0..3 {
                a[(lcg(&mut s) % 16) as usize] += 1.0 / 3.0;
            }
            Mass::from_array_unchecked(a)
        })
        .collect();
    let mut out = vec![Mass::vacuous(); 4096];
    let mut group = c.benchmark_group("dense_kernel_4096");
    group.throughput(Throughput::Elements(4096));
    group.bench_function("fold", |b| {
        b.iter(|| {
            for ((o, &m), z) in out.iter_mut().zip(&maps).zip(&obs) {
                *o = map_priority_categorical_map(m, z);
            }
        })
    });
    group.bench_function("scatter", |b| {
        b.iter(|| {
            for ((o, &m), z) in out.iter_mut().zip(&maps).zip(&obs) {
                *o = scatter(m, z);
            }
        })
    });
    group.bench_function("dst_core_map_priority", |b| {
        b.iter(|| {
            for ((o, &m), z) in out.iter_mut().zip(&maps).zip(&obs) {
                *o = MapPriority.combine(&Mass::categorical(m), z).unwrap();
            }
        })
    });
    group.finish();
}

criterion_group!(benches, categorical, dense, kernel);
criterion_main!(benches);
