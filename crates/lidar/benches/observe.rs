//! Observation-grid speed on real data (KITTI odometry 00, HDL-64E, 124 668
//! points): scan 000000 → observation grid at 0.2 m with free-space rays
//! (segmentation by the crate's ground segmenter, precomputed outside the
//! timed loop), and a frame of four
//! sources (scans 0–3 at their poses, as four vehicles) projected and fused in
//! parallel.
//!
//! Two measurements of the same code: wall-clock time (criterion's default,
//! group `observe`) and CPU time (group `observe_cpu`: thread CPU time for the
//! single-scan cases, process CPU time — all threads — for the frame cases).
//! On a machine shared with other jobs, wall time includes waiting for a
//! core; CPU time is the cost on one core.
//!
//! Run: `cargo bench -p cogrid-lidar --bench observe -- --warm-up-time 1 --measurement-time 3`

use std::path::PathBuf;

use cogrid_lidar::classes::SemanticKittiClasses;
use cogrid_lidar::formats::{kitti, poses};
use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_lidar::observe::{
    fuse, observe_frame, FreeSpaceMode, MassModel, ObservationLattice, Projector, ScanInput,
    SensorConfig, SourceId,
};
use cogrid_lidar::{PointCloud, Segmentation};
use criterion::measurement::Measurement;
use criterion::{criterion_group, criterion_main, Criterion};

mod support;
use support::CpuTime;

struct Data {
    clouds: Vec<PointCloud>,
    segs: Vec<Segmentation>,
    poses: Vec<nalgebra::Isometry3<f64>>,
    classes: SemanticKittiClasses,
}

impl Data {
    fn load() -> Option<Data> {
        let d = PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/kitti-odom-00-first6"
        ));
        if !d.join("velodyne/000000.bin").exists() {
            eprintln!("SKIP: KITTI extract not found at {}", d.display());
            return None;
        }
        let poses = poses::read_poses(d.join("poses_velodyne.txt")).unwrap();
        let mut clouds = Vec::new();
        for i in 0..4 {
            let (mut cl, _) = kitti::read_bin(d.join(format!("velodyne/{i:06}.bin"))).unwrap();
            let lp = d.join(format!("labels/{i:06}.label"));
            if lp.exists() {
                cl.label = kitti::read_labels(lp).unwrap().0;
            }
            clouds.push(cl);
        }
        let mut segmenter = GroundSegmenter::new(GroundParams::default());
        let segs = clouds.iter().map(|c| segmenter.segment(c)).collect();
        Some(Data {
            clouds,
            segs,
            poses,
            classes: SemanticKittiClasses::default(),
        })
    }

    fn input(&self, i: usize) -> ScanInput<'_> {
        let s = ScanInput::new(
            0.0,
            SourceId(i as u32),
            &self.clouds[i],
            &self.segs[i],
            self.poses[i],
        );
        if self.clouds[i].has_labels() {
            s.with_classifier(&self.classes)
        } else {
            s
        }
    }
}

/// Scan 000000 → one observation grid at 0.2 m, in several configurations.
fn scan_cases<M: Measurement>(c: &mut Criterion<M>, group: &str, data: &Data) {
    let lattice = ObservationLattice::new(0.2).unwrap();
    let mut g = c.benchmark_group(group);
    for (name, cfg) in [
        ("scan0_0.2m_polar_binary", SensorConfig::default()),
        (
            "scan0_0.2m_polar_graded",
            SensorConfig {
                mass_model: MassModel::GRADED_DEFAULT,
                ..SensorConfig::default()
            },
        ),
        (
            "scan0_0.2m_no_rays",
            SensorConfig {
                free_space: FreeSpaceMode::Off,
                ..SensorConfig::default()
            },
        ),
        (
            "scan0_0.2m_per_return_reference",
            SensorConfig {
                free_space: FreeSpaceMode::PerPoint,
                ..SensorConfig::default()
            },
        ),
    ] {
        let p = Projector::new(cfg, lattice).unwrap();
        let s = data.input(0);
        g.bench_function(name, |b| b.iter(|| p.project(&s).unwrap()));
    }
    g.finish();
}

/// A frame of four sources (scans 0–3 at their poses): fusion alone, and
/// projection in parallel over sources followed by fusion.
fn frame_cases<M: Measurement>(c: &mut Criterion<M>, group: &str, data: &Data) {
    let lattice = ObservationLattice::new(0.2).unwrap();
    let p = Projector::new(SensorConfig::default(), lattice).unwrap();
    let observations: Vec<_> = (0..4).map(|i| p.project(&data.input(i)).unwrap()).collect();
    let jobs: Vec<_> = (0..4).map(|i| (&p, data.input(i))).collect();
    let mut g = c.benchmark_group(group);
    g.bench_function("fuse_4_sources_0.2m", |b| {
        b.iter(|| fuse(0.0, &observations).unwrap())
    });
    g.bench_function("frame_4_sources_project_and_fuse", |b| {
        b.iter(|| observe_frame(0.0, &jobs).unwrap())
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let Some(data) = Data::load() else { return };
    scan_cases(c, "observe", &data);
    frame_cases(c, "observe", &data);
    let mut thread_cpu = Criterion::default()
        .configure_from_args()
        .with_measurement(CpuTime { process: false });
    scan_cases(&mut thread_cpu, "observe_thread_cpu", &data);
    let mut process_cpu = Criterion::default()
        .configure_from_args()
        .with_measurement(CpuTime { process: true });
    frame_cases(&mut process_cpu, "observe_process_cpu", &data);
}

criterion_group!(benches, bench);
criterion_main!(benches);
