//! Converters from public dataset layouts to the project's recording folder
//! (`<out>/<source>/source.toml`, `velodyne/NNNNNN.bin`, `labels/`,
//! `poses.txt` sensor → world, `times.txt`), which [`crate::RecordingFrames`]
//! reads. One function per format: [`kitti`], [`kitti_raw`], [`nuscenes`], [`av2`] (with the
//! `av2` feature), [`mcap()`] (with the `mcap` feature; one source folder per
//! PointCloud2 topic).
//!
//! Each writes one source folder `<out>/<name>` (the name from
//! [`ConvertOptions::source_name`] or the format's default), refuses to write
//! into a source folder that already holds scans, and returns a
//! [`ConvertReport`] with the pose and time checks' warnings.

use std::path::{Path, PathBuf};

use cogrid_lidar::deskew::DeskewStats;
use cogrid_lidar::formats::checks::{CheckParams, RecordingWarning};
use cogrid_lidar::formats::recording::{
    parse_sensor_model, sensor_model_name, RecordingWriter, SourceInfo, SourceWriter,
};
use cogrid_lidar::{LidarError, SensorModel};
use serde::Serialize;

#[cfg(feature = "av2")]
mod av2;
mod kitti;
mod kitti_raw;
#[cfg(feature = "mcap")]
mod mcap;
mod nuscenes;

#[cfg(feature = "av2")]
pub use av2::av2;
pub use kitti::kitti;
pub use kitti_raw::kitti_raw;
#[cfg(feature = "mcap")]
pub use mcap::mcap;
pub use nuscenes::nuscenes;

/// What a converter may be told. The defaults suit every format.
///
/// ```
/// let o = cogrid::convert::ConvertOptions::default();
/// assert!(o.deskew && o.source_name.is_none());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConvertOptions {
    /// Folder name of the source in the output (default: `kitti`, `nuscenes`, `av2`).
    pub source_name: Option<String>,
    /// Motion-compensate points that carry time offsets (AV2); on by default.
    pub deskew: bool,
    /// Convert at most this many scans (from the first).
    pub max_scans: Option<usize>,
    /// Limits of the pose and time checks.
    pub checks: CheckParams,
    /// nuScenes: the LiDAR channel (default `LIDAR_TOP`).
    pub nuscenes_channel: String,
    /// nuScenes: the scene (name or token) when the tables hold several.
    pub nuscenes_scene: Option<String>,
    /// MCAP: the sensor model of every source; without one it is guessed from
    /// the ring count of each source's first scan, and the guess is warned
    /// about ([`sensor_model`] turns a name into one).
    pub sensor: Option<SensorModel>,
    /// MCAP: topics, names, world frame, match tolerance, ENU origin (its
    /// `checks` are replaced by [`ConvertOptions::checks`]).
    #[cfg(feature = "mcap")]
    pub mcap: cogrid_lidar::formats::mcap::McapOptions,
}

impl Default for ConvertOptions {
    fn default() -> Self {
        ConvertOptions {
            source_name: None,
            deskew: true,
            max_scans: None,
            checks: CheckParams::default(),
            nuscenes_channel: "LIDAR_TOP".into(),
            nuscenes_scene: None,
            sensor: None,
            #[cfg(feature = "mcap")]
            mcap: Default::default(),
        }
    }
}

/// What a conversion wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvertReport {
    /// The source folder written (`<out>/<name>`).
    pub source_dir: PathBuf,
    /// Scans written.
    pub scans: usize,
    /// Points written, over all scans.
    pub points: usize,
    /// Points dropped for a non-finite coordinate.
    pub non_finite_dropped: usize,
    /// Scans written with labels.
    pub labelled_scans: usize,
    /// Motion compensation over all scans, when done (mean over points, max over scans).
    pub deskew: Option<DeskewStats>,
    /// What the pose and time checks found, and what the reader assumed.
    pub warnings: Vec<RecordingWarning>,
}

/// Why a conversion failed. Reading errors name the input file and row or line.
#[derive(Debug, thiserror::Error)]
pub enum ConvertError {
    /// Reading the input failed.
    #[error("reading the input")]
    Read(#[source] LidarError),
    /// Writing the recording failed.
    #[error("writing the recording")]
    Write(#[source] LidarError),
    /// The output source folder already holds scans.
    #[error("{}: already holds scans; choose another output or source name", .0.display())]
    OutputExists(PathBuf),
    /// The input holds nothing to convert.
    #[error("{}: {what}", path.display())]
    Empty {
        /// The input.
        path: PathBuf,
        /// What is missing.
        what: String,
    },
}

/// A sensor model name that is none of [`SensorModel::ALL`]'s (as written in
/// `source.toml`: `vlp16`, `hdl64e`, …; case-insensitive).
///
/// ```
/// let e = cogrid::convert::sensor_model("lidar9000").unwrap_err();
/// assert_eq!(e.name, "lidar9000");
/// assert!(e.to_string().contains("vlp16"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown sensor model `{name}`: not one of {}", known.join(", "))]
pub struct UnknownSensorModel {
    /// The name given.
    pub name: String,
    /// The names known.
    pub known: Vec<String>,
}

/// The sensor model called `name` ([`ConvertOptions::sensor`] from a name, as
/// `cogrid convert --sensor NAME` does).
///
/// # Errors
///
/// [`UnknownSensorModel`] (with the names known) if `name` is none of
/// [`SensorModel::ALL`]'s.
pub fn sensor_model(name: &str) -> Result<SensorModel, UnknownSensorModel> {
    parse_sensor_model(name).ok_or_else(|| UnknownSensorModel {
        name: name.to_string(),
        known: SensorModel::ALL
            .iter()
            .map(|m| sensor_model_name(*m))
            .collect(),
    })
}

/// A source folder being written, with the running report.
pub(crate) struct Output {
    writer: SourceWriter,
    report: ConvertReport,
    deskew_sum: f64,
}

impl Output {
    pub(crate) fn create(
        out: &Path,
        mut info: SourceInfo,
        warnings: Vec<RecordingWarning>,
    ) -> Result<Self, ConvertError> {
        // What `cogrid run` cannot find again from the files goes into
        // source.toml's notes (the pose and time checks it redoes itself).
        info.notes = warnings
            .iter()
            .filter(|w| {
                matches!(
                    w,
                    RecordingWarning::Assumed { .. }
                        | RecordingWarning::UnusedEntries { .. }
                        | RecordingWarning::PoseOutsideTrack { .. }
                        | RecordingWarning::PoseTimeResidual { .. }
                )
            })
            .map(|w| w.to_string())
            .collect();
        let dir = out.join(&info.name);
        if dir.join("velodyne").join("000000.bin").exists() {
            return Err(ConvertError::OutputExists(dir));
        }
        let mut rec = RecordingWriter::create(out).map_err(ConvertError::Write)?;
        let writer = rec.add_source(info).map_err(ConvertError::Write)?;
        Ok(Output {
            writer,
            report: ConvertReport {
                source_dir: dir,
                scans: 0,
                points: 0,
                non_finite_dropped: 0,
                labelled_scans: 0,
                deskew: None,
                warnings,
            },
            deskew_sum: 0.0,
        })
    }

    pub(crate) fn write(
        &mut self,
        cloud: &cogrid_lidar::PointCloud,
        pose: &nalgebra::Isometry3<f64>,
        time: f64,
        dropped: usize,
        deskew: Option<DeskewStats>,
    ) -> Result<(), ConvertError> {
        self.writer
            .write_scan(cloud, pose, time)
            .map_err(ConvertError::Write)?;
        let r = &mut self.report;
        r.scans += 1;
        r.points += cloud.len();
        r.non_finite_dropped += dropped;
        r.labelled_scans += cloud.has_labels() as usize;
        if let Some(s) = deskew {
            let d = r.deskew.get_or_insert_with(DeskewStats::default);
            self.deskew_sum += s.mean_m * s.points as f64;
            d.points += s.points;
            d.max_m = d.max_m.max(s.max_m);
            d.outside_track += s.outside_track;
            d.mean_m = self.deskew_sum / d.points.max(1) as f64;
        }
        Ok(())
    }

    pub(crate) fn finish(self) -> Result<ConvertReport, ConvertError> {
        self.writer.finish().map_err(ConvertError::Write)?;
        Ok(self.report)
    }
}

/// How many scans to convert of `n`.
pub(crate) fn limit(n: usize, options: &ConvertOptions) -> usize {
    options.max_scans.map_or(n, |m| m.min(n))
}
