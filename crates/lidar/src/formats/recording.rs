//! The recording layout: one folder per source (scans, labels, poses, times) and a truth folder.
//!
//! ```text
//! <dir>/<source>/source.toml        kind (vehicle | roadside), sensor model, vehicle body
//! <dir>/<source>/velodyne/NNNNNN.bin   KITTI scans (f32 x y z intensity), sensor frame
//! <dir>/<source>/labels/NNNNNN.label   SemanticKITTI labels (optional, per scan)
//! <dir>/<source>/poses.txt          sensor → ENU, one KITTI 3×4 row-major matrix per scan
//! <dir>/<source>/times.txt          one timestamp (s) per scan
//! <dir>/truth/...                   ground truth (not a source: it has no source.toml)
//! ```
//!
//! Scans are numbered from `000000` without gaps; `poses.txt` and `times.txt`
//! have one line per scan. Any sub-folder holding a `source.toml` is a source;
//! sources are listed in name order. Real recordings arranged this way and
//! simulated ones are read by the same [`Recording::open`].

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use crate::formats::checks::RecordingWarning;
use crate::formats::{kitti, poses, times};
use crate::{LidarError, PointCloud, SensorModel};

/// The file describing a source inside its folder.
pub const SOURCE_FILE: &str = "source.toml";

/// What carries a source's sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SourceKind {
    /// A moving, equipped vehicle (roof LiDAR).
    Vehicle,
    /// A fixed roadside unit.
    Roadside,
}

/// The body of an equipped vehicle, for its footprint and for cropping its own returns.
///
/// The vehicle frame has its origin at the centre of the box footprint on the
/// ground, x forward, y left, z up (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleBody {
    /// Box length along x (m).
    pub length: f64,
    /// Box width along y (m).
    pub width: f64,
    /// Box height (m).
    pub height: f64,
    /// Sensor position in the vehicle frame (m); the sensor axes are the vehicle's.
    pub mount: [f64; 3],
}

/// What `source.toml` holds.
///
/// ```
/// use cogrid_lidar::formats::recording::{SourceInfo, SourceKind};
/// use cogrid_lidar::SensorModel;
/// let info = SourceInfo::roadside("rsu", SensorModel::Vls128);
/// assert_eq!(info.kind, SourceKind::Roadside);
/// assert_eq!(info.sensor, "vls128");
/// assert_eq!(info.sensor_model(), Some(SensorModel::Vls128));
/// let back = SourceInfo::from_toml_str(&info.to_toml_string()).unwrap();
/// assert_eq!(back, info);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceInfo {
    /// Source name; also its folder name.
    pub name: String,
    /// Vehicle or roadside unit.
    pub kind: SourceKind,
    /// Sensor model name (lower case, e.g. `vlp32c`, `vls128`); see [`sensor_model_name`].
    pub sensor: String,
    /// The vehicle body, for vehicles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleBody>,
    /// What the converter that wrote this source noted about its input and
    /// could not say in the files (assumptions, unused entries, poses taken
    /// from outside the pose track), in words; a run repeats them as warnings.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// The lower-case name of a sensor model as written in `source.toml` (`Vlp32c` → `vlp32c`).
pub fn sensor_model_name(model: SensorModel) -> String {
    format!("{model:?}").to_lowercase()
}

/// The sensor model of a name written by [`sensor_model_name`] (case-insensitive).
pub fn parse_sensor_model(name: &str) -> Option<SensorModel> {
    SensorModel::ALL
        .into_iter()
        .find(|m| sensor_model_name(*m).eq_ignore_ascii_case(name.trim()))
}

impl SourceInfo {
    /// A vehicle source.
    pub fn vehicle(name: impl Into<String>, model: SensorModel, body: VehicleBody) -> Self {
        SourceInfo {
            name: name.into(),
            kind: SourceKind::Vehicle,
            sensor: sensor_model_name(model),
            vehicle: Some(body),
            notes: Vec::new(),
        }
    }

    /// A roadside source.
    pub fn roadside(name: impl Into<String>, model: SensorModel) -> Self {
        SourceInfo {
            name: name.into(),
            kind: SourceKind::Roadside,
            sensor: sensor_model_name(model),
            vehicle: None,
            notes: Vec::new(),
        }
    }

    /// The sensor model, if its name is known.
    pub fn sensor_model(&self) -> Option<SensorModel> {
        parse_sensor_model(&self.sensor)
    }

    /// Parses `source.toml` text.
    ///
    /// # Errors
    ///
    /// The parser's [`toml::de::Error`] (no file name) on bad TOML, an unknown
    /// source kind, or a missing or mistyped field.
    pub fn from_toml_str(text: &str) -> Result<Self, toml::de::Error> {
        toml::from_str(text)
    }

    /// The `source.toml` text of this source.
    #[allow(
        clippy::missing_panics_doc,
        reason = "strings, an enum, numbers and one optional table: TOML writes them all"
    )]
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a SourceInfo always serialises")
    }

    fn check(&self, path: &Path) -> Result<(), LidarError> {
        if self.name.is_empty() || self.name.contains(['/', '\\']) || self.name == "truth" {
            return Err(LidarError::malformed(
                path,
                format!("source name {:?} is not a valid folder name", self.name),
            ));
        }
        match (self.kind, &self.vehicle) {
            (SourceKind::Vehicle, None) => Err(LidarError::malformed(
                path,
                "a vehicle source needs a [vehicle] table (length, width, height, mount)",
            )),
            (_, Some(v))
                if !(v.length > 0.0 && v.width > 0.0 && v.height > 0.0)
                    || v.mount.iter().any(|x| !x.is_finite()) =>
            {
                Err(LidarError::malformed(
                    path,
                    "vehicle length, width and height must be > 0 and the mount finite",
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The path of scan `k` inside a source folder (`velodyne/NNNNNN.bin`).
pub fn scan_path(source_dir: &Path, k: usize) -> PathBuf {
    source_dir.join("velodyne").join(format!("{k:06}.bin"))
}

/// The path of the labels of scan `k` inside a source folder (`labels/NNNNNN.label`).
pub fn label_path(source_dir: &Path, k: usize) -> PathBuf {
    source_dir.join("labels").join(format!("{k:06}.label"))
}

/// A recording on disk: its sources, each with poses, times and scans.
///
/// ```
/// use cogrid_lidar::formats::recording::{Recording, RecordingWriter, SourceInfo};
/// use cogrid_lidar::{PointCloud, SensorModel};
/// use nalgebra::Isometry3;
/// let dir = std::env::temp_dir().join(format!("cogrid-rec-doc-{}", std::process::id()));
/// let mut w = RecordingWriter::create(&dir).unwrap();
/// let mut src = w.add_source(SourceInfo::roadside("rsu", SensorModel::Vls128)).unwrap();
/// let mut cloud = PointCloud::default();
/// cloud.push(glam::Vec3::new(5.0, 0.0, -1.0), 0.3);
/// src.write_scan(&cloud, &Isometry3::identity(), 0.0).unwrap();
/// src.finish().unwrap();
/// let rec = Recording::open(&dir).unwrap();
/// assert_eq!(rec.sources().len(), 1);
/// let s = &rec.sources()[0];
/// assert_eq!(s.scan_count(), 1);
/// assert_eq!(s.read_scan(0).unwrap().xyz, cloud.xyz);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug, Clone)]
pub struct Recording {
    dir: PathBuf,
    sources: Vec<RecordingSource>,
    warnings: Vec<RecordingWarning>,
}

/// One source of a [`Recording`]: its info, poses, times and scan files.
#[derive(Debug, Clone)]
pub struct RecordingSource {
    dir: PathBuf,
    info: SourceInfo,
    poses: Vec<Isometry3<f64>>,
    times: Vec<f64>,
}

impl Recording {
    /// Opens a recording folder: every sub-folder with a `source.toml` is a source.
    ///
    /// Checks, per source, that `poses.txt` and `times.txt` have one line per
    /// scan and that scans `000000.bin ..` exist without gaps.
    ///
    /// # Errors
    ///
    /// Errors name the file: [`LidarError::Io`] if `dir` cannot be listed; and
    /// the first error of [`RecordingSource::open`] on a source folder.
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, LidarError> {
        let dir = dir.as_ref().to_path_buf();
        let entries = std::fs::read_dir(&dir).map_err(|e| LidarError::io(&dir, e))?;
        let mut folders = Vec::new();
        let mut warnings = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| LidarError::io(&dir, e))?;
            let path = entry.path();
            if !path.is_dir() {
                continue;
            }
            if path.join(SOURCE_FILE).is_file() {
                folders.push(path);
            } else if let Some(reason) = skip_reason(&path) {
                warnings.push(RecordingWarning::SkippedFolder {
                    folder: path.display().to_string(),
                    reason,
                });
            }
        }
        folders.sort();
        let sources = folders
            .into_iter()
            .map(|d| RecordingSource::open(&d))
            .collect::<Result<Vec<_>, _>>()?;
        let mut by_name: std::collections::BTreeMap<&str, Vec<String>> = Default::default();
        for s in &sources {
            by_name
                .entry(&s.info.name)
                .or_default()
                .push(s.dir.display().to_string());
            if s.info.sensor_model().is_none() {
                warnings.push(RecordingWarning::UnknownSensor {
                    source: s.info.name.clone(),
                    sensor: s.info.sensor.clone(),
                    known: SensorModel::ALL
                        .iter()
                        .map(|&m| sensor_model_name(m))
                        .collect(),
                });
            }
        }
        for (name, folders) in by_name {
            if folders.len() > 1 {
                warnings.push(RecordingWarning::DuplicateSourceName {
                    name: name.to_string(),
                    folders,
                });
            }
        }
        Ok(Recording {
            dir,
            sources,
            warnings,
        })
    }

    /// What opening found doubtful but not wrong: sub-folders skipped (no
    /// `source.toml`), source names given twice, sensor names not known.
    /// The per-scan pose and time checks are
    /// [`check_poses_and_times`](crate::formats::checks::check_poses_and_times).
    ///
    /// ```
    /// use cogrid_lidar::formats::recording::Recording;
    /// let dir = std::env::temp_dir().join(format!("cogrid-rec-warn-{}", std::process::id()));
    /// std::fs::create_dir_all(dir.join("car/velodyne")).unwrap(); // no source.toml
    /// let rec = Recording::open(&dir).unwrap();
    /// assert!(rec.sources().is_empty());
    /// assert!(rec.warnings()[0].to_string().contains("no source.toml"));
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn warnings(&self) -> &[RecordingWarning] {
        &self.warnings
    }

    /// The recording folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The sources, in name order.
    pub fn sources(&self) -> &[RecordingSource] {
        &self.sources
    }

    /// The source of that name.
    pub fn source(&self, name: &str) -> Option<&RecordingSource> {
        self.sources.iter().find(|s| s.info.name == name)
    }

    /// The truth folder (`<dir>/truth`), if present.
    pub fn truth_dir(&self) -> Option<PathBuf> {
        let t = self.dir.join("truth");
        t.is_dir().then_some(t)
    }
}

impl RecordingSource {
    /// Opens one source folder (see [`Recording::open`] for the checks).
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if `source.toml`, `poses.txt` or `times.txt` cannot
    /// be read; [`LidarError::Malformed`], naming the file, if `source.toml` is
    /// bad TOML, its name is not a valid folder name (empty, with a slash, or
    /// `truth`), a vehicle source lacks a valid `[vehicle]` table, `poses.txt`
    /// or `times.txt` is malformed, or poses, times and scans
    /// `000000.bin ..` are not equally many.
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, LidarError> {
        let dir = dir.as_ref().to_path_buf();
        let info_path = dir.join(SOURCE_FILE);
        let text =
            std::fs::read_to_string(&info_path).map_err(|e| LidarError::io(&info_path, e))?;
        let info = SourceInfo::from_toml_str(&text)
            .map_err(|e| LidarError::malformed(&info_path, e.to_string()))?;
        info.check(&info_path)?;
        let poses = poses::read_poses(dir.join("poses.txt"))?;
        let times = times::read_times(dir.join("times.txt"))?;
        if poses.len() != times.len() {
            return Err(LidarError::malformed(
                dir.join("times.txt"),
                format!(
                    "{} times but {} poses in poses.txt",
                    times.len(),
                    poses.len()
                ),
            ));
        }
        let scans = count_scans(&dir);
        if scans != poses.len() {
            return Err(LidarError::malformed(
                dir.join("poses.txt"),
                format!(
                    "{} poses but {} scans 000000.bin.. without gaps in velodyne/",
                    poses.len(),
                    scans
                ),
            ));
        }
        Ok(RecordingSource {
            dir,
            info,
            poses,
            times,
        })
    }

    /// The source folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// What `source.toml` says.
    pub fn info(&self) -> &SourceInfo {
        &self.info
    }

    /// Number of scans.
    pub fn scan_count(&self) -> usize {
        self.poses.len()
    }

    /// Sensor → ENU pose of every scan.
    pub fn poses(&self) -> &[Isometry3<f64>] {
        &self.poses
    }

    /// Timestamp (s) of every scan.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Reads scan `k` (sensor frame) with its labels and instances when
    /// `labels/NNNNNN.label` exists. Non-finite points are an error here, since
    /// dropping them would misalign the labels.
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`] if `k` is not below the scan count, the scan
    /// is malformed or holds a non-finite point, or its `.label` file holds
    /// another count of labels; [`LidarError::Io`] if a file cannot be read.
    pub fn read_scan(&self, k: usize) -> Result<PointCloud, LidarError> {
        let path = scan_path(&self.dir, k);
        if k >= self.scan_count() {
            return Err(LidarError::malformed(
                &path,
                format!(
                    "scan {k} requested but the source has {}",
                    self.scan_count()
                ),
            ));
        }
        let (mut cloud, report) = kitti::read_bin(&path)?;
        if report.non_finite_dropped > 0 {
            return Err(LidarError::malformed(
                &path,
                format!("{} non-finite points", report.non_finite_dropped),
            ));
        }
        let lpath = label_path(&self.dir, k);
        if lpath.is_file() {
            let (label, instance) = kitti::read_labels(&lpath)?;
            if label.len() != cloud.len() {
                // An empty scan is the scan's fault, not its labels'.
                return Err(if cloud.is_empty() {
                    LidarError::malformed(
                        &path,
                        format!(
                            "the scan holds no points, but {} holds {} labels",
                            lpath.display(),
                            label.len()
                        ),
                    )
                } else {
                    LidarError::malformed(
                        &lpath,
                        format!(
                            "{} labels for the {} points of {}",
                            label.len(),
                            cloud.len(),
                            path.display()
                        ),
                    )
                });
            }
            cloud.label = label;
            cloud.instance = instance;
        }
        Ok(cloud)
    }
}

/// Why a sub-folder without `source.toml` is worth a warning (`None` for the
/// truth folder and hidden folders).
fn skip_reason(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_string_lossy();
    if name == "truth" || name.starts_with('.') {
        return None;
    }
    let looks: Vec<&str> = ["velodyne", "poses.txt", "times.txt"]
        .into_iter()
        .filter(|f| path.join(f).exists())
        .collect();
    Some(if looks.is_empty() {
        format!("no {SOURCE_FILE}")
    } else {
        format!(
            "no {SOURCE_FILE}, though it holds {} (renamed?); its scans are not used",
            looks.join(", ")
        )
    })
}

/// Scans `000000.bin, 000001.bin, ..` present without a gap in `<source_dir>/velodyne`.
fn count_scans(source_dir: &Path) -> usize {
    let mut k = 0;
    while scan_path(source_dir, k).is_file() {
        k += 1;
    }
    k
}

/// Writes a recording folder, one [`SourceWriter`] per source.
#[derive(Debug)]
pub struct RecordingWriter {
    dir: PathBuf,
}

impl RecordingWriter {
    /// Creates the recording folder (and its parents) if needed.
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if the folder cannot be created.
    pub fn create(dir: impl AsRef<Path>) -> Result<Self, LidarError> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(|e| LidarError::io(&dir, e))?;
        Ok(RecordingWriter { dir })
    }

    /// The recording folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Creates `<dir>/<name>/` with its `source.toml`, `velodyne/` and `labels/`.
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`] if `info`'s name is not a valid folder name
    /// or a vehicle source lacks a valid body; [`LidarError::Io`] if a folder
    /// or `source.toml` cannot be written.
    pub fn add_source(&mut self, info: SourceInfo) -> Result<SourceWriter, LidarError> {
        let dir = self.dir.join(&info.name);
        let info_path = dir.join(SOURCE_FILE);
        info.check(&info_path)?;
        for d in [dir.join("velodyne"), dir.join("labels")] {
            std::fs::create_dir_all(&d).map_err(|e| LidarError::io(&d, e))?;
        }
        std::fs::write(&info_path, info.to_toml_string())
            .map_err(|e| LidarError::io(&info_path, e))?;
        Ok(SourceWriter {
            dir,
            poses: Vec::new(),
            times: Vec::new(),
        })
    }
}

/// Writes the scans of one source in order; [`SourceWriter::finish`] writes poses and times.
#[derive(Debug)]
pub struct SourceWriter {
    dir: PathBuf,
    poses: Vec<Isometry3<f64>>,
    times: Vec<f64>,
}

impl SourceWriter {
    /// Writes the next scan (its `.bin`, and its `.label` when the cloud has
    /// labels) and records its pose and time. Returns the scan's index.
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if the `.bin` or `.label` file cannot be written.
    pub fn write_scan(
        &mut self,
        cloud: &PointCloud,
        pose: &Isometry3<f64>,
        time: f64,
    ) -> Result<usize, LidarError> {
        let k = self.poses.len();
        kitti::write_bin(scan_path(&self.dir, k), cloud)?;
        if cloud.has_labels() {
            let zeros;
            let inst: &[u16] = if cloud.instance.len() == cloud.len() {
                &cloud.instance
            } else {
                zeros = vec![0; cloud.len()];
                &zeros
            };
            kitti::write_labels(label_path(&self.dir, k), &cloud.label, inst)?;
        }
        self.poses.push(*pose);
        self.times.push(time);
        Ok(k)
    }

    /// Number of scans written so far.
    pub fn scan_count(&self) -> usize {
        self.poses.len()
    }

    /// Writes `poses.txt` and `times.txt`.
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if either file cannot be written.
    pub fn finish(self) -> Result<(), LidarError> {
        poses::write_poses(self.dir.join("poses.txt"), &self.poses)?;
        times::write_times(self.dir.join("times.txt"), &self.times)
    }
}
