//! The single-source pipeline on a KITTI odometry / SemanticKITTI sequence
//! (`velodyne/*.bin`, optional `labels/*.label`, `poses.txt` with `calib.txt`,
//! `times.txt`), read by the project's KITTI converter: the sequence becomes
//! a recording folder (`OUT/recording`, LiDAR poses `Tr⁻¹ · T · Tr`), which
//! [`RecordingFrames`] reads. Writes observation, map and final-grid pictures.
//!
//! Run: `cargo run --release --example kitti_sequence -- [DIR] [OUT]`
//! (default DIR: `../shared/data/kitti-odom-00-first6`, OUT: `out/kitti_sequence`).
//!
//! Your own data: `cogrid convert FORMAT INPUT --out RECORDING` (or
//! `cogrid::convert`) writes the formats it knows as a recording; for others,
//! implement [`cogrid::FrameSource`].

use std::path::{Path, PathBuf};

use cogrid::convert::{kitti, ConvertOptions};
use cogrid::{FrameSource, Pipeline, PipelineConfig, RecordingFrames};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = args.next().map(PathBuf::from).unwrap_or_else(|| {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/kitti-odom-00-first6")
    });
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out/kitti_sequence"));
    // The converter refuses to write over scans: start the recording afresh.
    let rec = out.join("recording");
    if rec.exists() {
        std::fs::remove_dir_all(&rec)?;
    }
    let converted = kitti(&dir, &rec, &ConvertOptions::default())?;
    for w in &converted.warnings {
        eprintln!("warning: {w}");
    }
    // Six frames only: thresholds scaled down from the paper's 30/5 (at 10 Hz) so the map forms.
    let mut config = PipelineConfig {
        compare_filters: false,
        ..PipelineConfig::default()
    };
    // Frames on KITTI's own clock: its Velodyne turns at ~9.64 Hz (times.txt steps ~0.1037 s).
    config.frames.period = 0.1037;
    let frames = RecordingFrames::open(&rec, &config.frames)?;
    let n = frames.frame_count();
    config.map.t_f = 3;
    config.map.t_o = 2;
    config.output.frames = vec![0, n.saturating_sub(1)];
    config.output.contact_sheet_every = 1;
    let report = Pipeline::new(config)?.run(&frames, None, &out)?;
    println!("{}", report.table());
    println!("pictures in {}", out.display());
    Ok(())
}
