//! Point-payload throughput of the recording readers, in bytes of point
//! payload per second: KITTI `.bin` (the file: 16 bytes a point), the AV2
//! feather sweep (the file as stored, lz4-compressed Arrow IPC, read to a
//! cloud: float16 x, y, z, intensity, laser_number, offset_ns), and ROS 2
//! bags (the PointCloud2 `data` of every scan as decompressed, 32 bytes a
//! point, read through the whole bag: MCAP records, chunk CRCs and
//! decompression, CDR, field decoding), uncompressed and zstd.
//!
//! Criterion prints MiB/s (2²⁰ bytes); the target of issue 16, 500 MB/s
//! (10⁶ bytes), is 476.8 MiB/s.
//!
//! The full-size bags come from `scripts/make_mcap_fixtures.sh`
//! (`target/mcap-fixtures/`); without them the repository's small bag is used.
//!
//! `cargo bench -p cogrid-lidar --bench payload -- --warm-up-time 1 --measurement-time 5`

use std::path::{Path, PathBuf};

use cogrid_lidar::formats::mcap::{open_mcap, McapOptions};
use cogrid_lidar::formats::{av2, kitti};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn size(p: &Path) -> u64 {
    std::fs::metadata(p).map_or(0, |m| m.len())
}

fn payload(c: &mut Criterion) {
    let mut g = c.benchmark_group("payload");
    let data = root().join("../shared/data");
    let bin = data.join("kitti-odom-00-first6/velodyne/000000.bin");
    if bin.is_file() {
        g.throughput(Throughput::Bytes(size(&bin)));
        g.bench_function("kitti_bin", |b| {
            b.iter(|| black_box(kitti::read_bin(&bin).unwrap()))
        });
    } else {
        eprintln!("skipping kitti_bin: {} is absent", bin.display());
    }
    let sweep = data.join(
        "av2-sensor-log-adcf7d18/adcf7d18-0510-35b0-a2fa-b4cea13a6d76/sensors/lidar/315973157959879000.feather",
    );
    if sweep.is_file() {
        g.throughput(Throughput::Bytes(size(&sweep)));
        g.bench_function("av2_feather", |b| {
            b.iter(|| black_box(av2::read_sweep(&sweep).unwrap()))
        });
    } else {
        eprintln!("skipping av2_feather: {} is absent", sweep.display());
    }
    let full = root().join("target/mcap-fixtures");
    let mut bags = vec![
        (
            "mcap_uncompressed",
            full.join("kitti-odom-00-first6-uncompressed.mcap"),
        ),
        ("mcap_zstd", full.join("kitti-odom-00-first6.mcap")),
    ];
    bags.retain(|(_, p)| p.is_file());
    if bags.is_empty() {
        eprintln!(
            "no full-size bag in {} (scripts/make_mcap_fixtures.sh): the small repository bag instead",
            full.display()
        );
        bags.push((
            "mcap_small_zstd",
            root().join("crates/lidar/tests/data/mcap/velodyne_tf.mcap"),
        ));
    }
    for (name, path) in bags {
        let bag = open_mcap(&path, &McapOptions::default()).unwrap();
        let bytes: u64 = bag
            .scans(false)
            .unwrap()
            .map(|s| s.unwrap().report.points_in_file as u64 * 32)
            .sum();
        g.throughput(Throughput::Bytes(bytes));
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut n = 0;
                for s in bag.scans(false).unwrap() {
                    n += black_box(s.unwrap().cloud.len());
                }
                n
            })
        });
    }
    g.finish();
}

criterion_group!(benches, payload);
criterion_main!(benches);
