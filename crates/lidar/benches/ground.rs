//! Ground segmentation speed on a real KITTI scan (000000, 124,668 points), one
//! core: wall-clock time (group `ground`) and the benchmarking thread's CPU time
//! (group `ground_cpu`), which other processes on a shared machine disturb less.
//!
//! `cargo bench -p cogrid-lidar --bench ground -- --warm-up-time 1 --measurement-time 3`

use std::time::Duration;

use cogrid_lidar::formats::kitti::read_bin;
use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_lidar::PointCloud;
use criterion::measurement::Measurement;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

mod support;
use support::CpuTime;

fn scan() -> Option<PointCloud> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/kitti-odom-00-first6/velodyne/000000.bin"
    );
    match read_bin(path) {
        Ok((cloud, _)) => Some(cloud),
        Err(e) => {
            eprintln!("skipping the ground bench: {e}");
            None
        }
    }
}

fn cases<M: Measurement>(c: &mut Criterion<M>, group: &str, cloud: &PointCloud) {
    let mut g = c.benchmark_group(group);
    let mut seg = GroundSegmenter::new(GroundParams::default());
    g.bench_function("segment/kitti-000000", |b| {
        b.iter(|| black_box(seg.segment(black_box(cloud))))
    });
    let mut out = Default::default();
    g.bench_function("segment_into/kitti-000000", |b| {
        b.iter(|| seg.segment_into(black_box(cloud), &mut out))
    });
    g.finish();
}

fn wall(c: &mut Criterion) {
    if let Some(cloud) = scan() {
        cases(c, "ground", &cloud);
    }
}

fn cpu(_: &mut Criterion) {
    if let Some(cloud) = scan() {
        let mut c = Criterion::default()
            .with_measurement(CpuTime { process: false })
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(3))
            .configure_from_args();
        cases(&mut c, "ground_cpu", &cloud);
    }
}

criterion_group!(benches, wall, cpu);
criterion_main!(benches);
