//! `PointCloud::digest` on a 90,000-point scan (the stalled-scan check runs it
//! on every scan), against the one-lane form it replaced (kept here as the
//! reference, same constants): the dependency chain of one lane is what the
//! four lanes remove.
//!
//! `cargo bench -p cogrid-lidar --bench digest -- --warm-up-time 1 --measurement-time 3`

use cogrid_lidar::PointCloud;
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec3;

/// The one-lane digest the crate used before.
fn one_lane(c: &PointCloud) -> u64 {
    const K: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut h = (c.len() as u64).wrapping_mul(K) ^ 0xA076_1D64_78BD_642F;
    let mut mix = |v: u64| {
        h = (h ^ v).wrapping_mul(K).rotate_left(29);
    };
    for p in &c.xyz {
        mix(u64::from(p.x.to_bits()) | (u64::from(p.y.to_bits()) << 32));
        mix(u64::from(p.z.to_bits()));
    }
    for i in &c.intensity {
        mix(u64::from(i.to_bits()));
    }
    h ^ (h >> 31)
}

fn digest(c: &mut Criterion) {
    let mut cloud = PointCloud::default();
    for k in 0..90_000u32 {
        let a = k as f32 * 0.001;
        cloud.push(
            Vec3::new(a.cos() * 20.0, a.sin() * 20.0, -1.7),
            (k % 255) as f32,
        );
    }
    let mut g = c.benchmark_group("digest_90k");
    g.throughput(Throughput::Elements(cloud.len() as u64));
    g.bench_function("four_lanes", |b| b.iter(|| black_box(&cloud).digest()));
    g.bench_function("one_lane_reference", |b| {
        b.iter(|| one_lane(black_box(&cloud)))
    });
    g.finish();
}

criterion_group!(benches, digest);
criterion_main!(benches);
