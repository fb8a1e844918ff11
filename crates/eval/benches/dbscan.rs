//! DBSCAN on 100,000 cells (target: median ≤ 20 ms on one core).
//!
//! Layouts on a 0.1 m lattice: 125 car-sized blobs (4.5 m × 1.8 m, 810 cells
//! each) listed column by column (so the input needs sorting) and row by row,
//! at eps 0.5 m and 1.0 m; and 100,000 cells scattered at random over half of
//! a 448 × 448 window. Each case is measured twice: wall-clock time (criterion's
//! default) and the CPU time of the benchmark thread, which is what "on one
//! core" means and which stays meaningful while other processes load the machine.

use std::time::Duration;

use cogrid_eval::Dbscan;
use cogrid_grid::GridGeometry;
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};

/// CPU time of the calling thread (`CLOCK_THREAD_CPUTIME_ID`).
struct ThreadCpu;

#[allow(unsafe_code)] // one FFI call to the CPU clock (the workspace denies unsafe)
fn thread_cpu_now() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into the pointer we own.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, _typical: f64, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (thread CPU)"
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _t: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        values.iter_mut().for_each(|v| *v /= 1e6);
        "ms (thread CPU)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for ThreadCpu {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        thread_cpu_now()
    }
    fn end(&self, i: Duration) -> Duration {
        thread_cpu_now().saturating_sub(i)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

fn blobs() -> (GridGeometry, Vec<(usize, usize)>) {
    let g = GridGeometry::new(0.0, 0.0, 0.1, 2000, 2000).unwrap();
    let mut cells = Vec::with_capacity(101_250);
    for k in 0..125 {
        let (c0, r0) = (20 + (k % 25) * 75, 20 + (k / 25) * 300);
        for dc in 0..45 {
            for dr in 0..18 {
                cells.push((c0 + dc, r0 + dr));
            }
        }
    }
    (g, cells)
}

fn scattered() -> (GridGeometry, Vec<(usize, usize)>) {
    let g = GridGeometry::new(0.0, 0.0, 0.1, 448, 448).unwrap();
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut seen = vec![false; 448 * 448];
    let mut cells = Vec::with_capacity(100_000);
    while cells.len() < 100_000 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let k = (s % (448 * 448)) as usize;
        if !seen[k] {
            seen[k] = true;
            cells.push((k % 448, k / 448));
        }
    }
    (g, cells)
}

fn cases<M: Measurement>(group: &mut BenchmarkGroup<'_, M>) {
    let (g, cells) = blobs();
    let mut sorted = cells.clone();
    sorted.sort_unstable_by_key(|&(c, r)| (r, c));
    for eps in [0.5, 1.0] {
        let d = Dbscan { eps, min_points: 5 };
        group.bench_with_input(
            BenchmarkId::new("blobs_unsorted", eps),
            &cells,
            |b, cells| b.iter(|| d.cluster(&g, cells).unwrap()),
        );
        group.bench_with_input(
            BenchmarkId::new("blobs_sorted", eps),
            &sorted,
            |b, cells| b.iter(|| d.cluster(&g, cells).unwrap()),
        );
    }
    let (g, cells) = scattered();
    let d = Dbscan {
        eps: 0.5,
        min_points: 5,
    };
    group.bench_with_input(BenchmarkId::new("scattered", 0.5), &cells, |b, cells| {
        b.iter(|| d.cluster(&g, cells).unwrap())
    });
}

fn wall(c: &mut Criterion) {
    let mut group = c.benchmark_group("dbscan_100k_wall");
    cases(&mut group);
    group.finish();
}

fn cpu(c: &mut Criterion<ThreadCpu>) {
    let mut group = c.benchmark_group("dbscan_100k_cpu");
    cases(&mut group);
    group.finish();
}

criterion_group!(wall_benches, wall);
criterion_group! {
    name = cpu_benches;
    config = Criterion::default().with_measurement(ThreadCpu);
    targets = cpu
}
criterion_main!(wall_benches, cpu_benches);
