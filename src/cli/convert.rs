//! `cogrid convert FORMAT INPUT --out RECORDING`: a public dataset's layout
//! (KITTI odometry, nuScenes, Argoverse 2) or a ROS 2 bag (MCAP) written as a
//! recording folder that `cogrid run` reads; the pose and time checks'
//! warnings are printed.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::CliError;
use crate::convert::{ConvertOptions, ConvertReport};

/// The input layouts `cogrid convert` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputFormat {
    /// KITTI odometry / SemanticKITTI: `velodyne/`, `poses.txt`, `calib.txt`, `times.txt`.
    Kitti,
    /// A KITTI raw drive: `oxts/data/`, `velodyne_points/data/`, timestamps, `calib_imu_to_velo.txt`.
    KittiRaw,
    /// nuScenes v1.0 tables (or one `.pcd.bin` with its `sample_info.json`).
    Nuscenes,
    /// An Argoverse 2 sensor log (Arrow IPC files).
    #[cfg(feature = "av2")]
    Av2,
    /// A ROS 2 bag (`.mcap`): PointCloud2 scans posed by tf, Odometry or NavSatFix.
    #[cfg(feature = "mcap")]
    Mcap,
}

/// Arguments of `cogrid convert`.
#[derive(Debug, Clone, Args)]
pub struct ConvertArgs {
    /// The input's layout.
    #[arg(value_enum)]
    pub format: InputFormat,
    /// The input folder (a sequence, a dataroot or a log), or a bag file.
    pub input: PathBuf,
    /// The recording folder to write (one source folder inside it).
    #[arg(long)]
    pub out: PathBuf,
    /// Name of the source folder (default: the format's name).
    #[arg(long)]
    pub source: Option<String>,
    /// Convert at most this many scans.
    #[arg(long)]
    pub max_scans: Option<usize>,
    /// Keep points where they were measured (no motion compensation).
    #[arg(long)]
    pub no_deskew: bool,
    /// nuScenes: the scene (name or token) when the tables hold several.
    #[arg(long)]
    pub scene: Option<String>,
    /// MCAP: a PointCloud2 topic to convert (repeat for several; default all).
    #[arg(long = "topic")]
    pub topics: Vec<String>,
    /// MCAP: `NAMESPACE=SOURCE` or `TOPIC=SOURCE`, the name of a source folder
    /// (repeat for several; default the namespace's name).
    #[arg(long = "name", value_parser = parse_name)]
    pub names: Vec<(String, String)>,
    /// MCAP: the world frame of the poses (default: map, world, odom or
    /// wgs84_enu, the first the sensor's frame chains to).
    #[arg(long)]
    pub world_frame: Option<String>,
    /// MCAP: the largest gap (s) between a scan and its nearest pose sample
    /// before a warning.
    #[arg(long, default_value_t = 0.05)]
    pub pose_tolerance: f64,
    /// MCAP: the sensor model of the sources (vlp16, vlp32c, hdl32e, hdl64e,
    /// vls128, os1_64, os1_128; default: guessed from the ring count, with a
    /// warning).
    #[arg(long, value_parser = parse_model)]
    pub sensor: Option<cogrid_lidar::SensorModel>,
}

fn parse_name(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}`: expected NAMESPACE=SOURCE or TOPIC=SOURCE"))?;
    Ok((k.to_string(), v.to_string()))
}

fn parse_model(s: &str) -> Result<cogrid_lidar::SensorModel, crate::convert::UnknownSensorModel> {
    crate::convert::sensor_model(s)
}

/// Runs `cogrid convert`; prints what was written and every warning. A bag
/// gives one report per source, the other formats one.
///
/// # Errors
///
/// [`CliError::Convert`] (naming the input) if the conversion fails (as
/// [`crate::convert`]'s readers: unreadable or malformed input, an output
/// that already holds scans, a recording that cannot be written).
///
/// # Examples
///
/// ```no_run
/// use cogrid::cli::convert::{convert, ConvertArgs, InputFormat};
/// let report = convert(&ConvertArgs {
///     format: InputFormat::Kitti,
///     input: "kitti/sequences/00".into(),
///     out: "rec".into(),
///     source: None,
///     max_scans: Some(10),
///     no_deskew: false,
///     scene: None,
///     topics: vec![],
///     names: vec![],
///     world_frame: None,
///     pose_tolerance: 0.05,
///     sensor: None,
/// })
/// .unwrap();
/// println!("{} scans", report[0].scans);
/// ```
pub fn convert(a: &ConvertArgs) -> Result<Vec<ConvertReport>, CliError> {
    let options = ConvertOptions {
        source_name: a.source.clone(),
        deskew: !a.no_deskew,
        max_scans: a.max_scans,
        nuscenes_scene: a.scene.clone(),
        sensor: a.sensor,
        #[cfg(feature = "mcap")]
        mcap: cogrid_lidar::formats::mcap::McapOptions {
            topics: a.topics.clone(),
            names: a.names.clone(),
            world_frame: a.world_frame.clone(),
            tolerance_s: a.pose_tolerance,
            ..Default::default()
        },
        ..ConvertOptions::default()
    };
    let reports = match a.format {
        InputFormat::Kitti => crate::convert::kitti(&a.input, &a.out, &options).map(|r| vec![r]),
        InputFormat::KittiRaw => {
            crate::convert::kitti_raw(&a.input, &a.out, &options).map(|r| vec![r])
        }
        InputFormat::Nuscenes => {
            crate::convert::nuscenes(&a.input, &a.out, &options).map(|r| vec![r])
        }
        #[cfg(feature = "av2")]
        InputFormat::Av2 => crate::convert::av2(&a.input, &a.out, &options).map(|r| vec![r]),
        #[cfg(feature = "mcap")]
        InputFormat::Mcap => crate::convert::mcap(&a.input, &a.out, &options),
    }
    .map_err(|e| CliError::Convert {
        input: a.input.clone(),
        source: e,
    })?;
    for r in &reports {
        print_report(r);
    }
    Ok(reports)
}

fn print_report(report: &ConvertReport) {
    println!(
        "{}: {} scans, {} points ({} non-finite dropped, {} scans with labels)",
        report.source_dir.display(),
        report.scans,
        report.points,
        report.non_finite_dropped,
        report.labelled_scans
    );
    if let Some(d) = &report.deskew {
        println!(
            "deskew: {} points moved, mean {:.4} m, max {:.4} m ({} outside the pose track)",
            d.points, d.mean_m, d.max_m, d.outside_track
        );
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
}
