//! nuScenes v1.0 metadata tables (`sample_data.json`, `ego_pose.json`,
//! `calibrated_sensor.json`, `sensor.json`, and optionally `sample.json`,
//! `scene.json`), read with serde, and the LiDAR sweeps they describe.
//!
//! ```text
//! <dataroot>/v1.0-mini/*.json                  the tables (one JSON array each)
//! <dataroot>/samples/LIDAR_TOP/*.pcd.bin       key-frame sweeps
//! <dataroot>/sweeps/LIDAR_TOP/*.pcd.bin        the sweeps in between
//! ```
//!
//! A sweep's pose is sensor → global: `ego_pose · calibrated_sensor`
//! (quaternions `[w, x, y, z]`); its time is `timestamp` (µs) in seconds.
//! Unknown fields are ignored, so newer tables still read.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::de::DeserializeOwned;
use serde::Deserialize;

use super::poses::isometry_from_quaternion;
use crate::LidarError;

/// A row of `sample_data.json` (the fields used).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SampleData {
    /// Token.
    pub token: String,
    /// The sample (key frame) it belongs to.
    #[serde(default)]
    pub sample_token: String,
    /// Its ego pose.
    pub ego_pose_token: String,
    /// Its sensor mount.
    pub calibrated_sensor_token: String,
    /// Time (µs).
    pub timestamp: i64,
    /// `pcd` for LiDAR sweeps.
    #[serde(default)]
    pub fileformat: String,
    /// Whether it is a key frame (in `samples/`).
    #[serde(default)]
    pub is_key_frame: bool,
    /// File, relative to the dataroot.
    pub filename: String,
}

/// A row of `ego_pose.json`: ego → global.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct EgoPose {
    /// Token.
    pub token: String,
    /// Time (µs).
    #[serde(default)]
    pub timestamp: i64,
    /// `[w, x, y, z]`.
    pub rotation: [f64; 4],
    /// Metres.
    pub translation: [f64; 3],
}

/// A row of `calibrated_sensor.json`: sensor → ego.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CalibratedSensor {
    /// Token.
    pub token: String,
    /// The sensor.
    pub sensor_token: String,
    /// `[w, x, y, z]`.
    pub rotation: [f64; 4],
    /// Metres.
    pub translation: [f64; 3],
}

/// A row of `sensor.json`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Sensor {
    /// Token.
    pub token: String,
    /// `LIDAR_TOP`, `CAM_FRONT`, ...
    pub channel: String,
    /// `lidar`, `camera`, `radar`.
    #[serde(default)]
    pub modality: String,
}

/// A row of `sample.json`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Sample {
    /// Token.
    pub token: String,
    /// Its scene.
    pub scene_token: String,
}

/// A row of `scene.json`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Scene {
    /// Token.
    pub token: String,
    /// `scene-0061`, ...
    pub name: String,
}

/// The tables of one nuScenes version folder.
#[derive(Debug, Clone, Default)]
pub struct NuScenesTables {
    /// The folder the files are relative to.
    pub dataroot: PathBuf,
    /// The folder holding the tables.
    pub table_dir: PathBuf,
    /// `sample_data.json`.
    pub sample_data: Vec<SampleData>,
    /// `ego_pose.json`.
    pub ego_pose: Vec<EgoPose>,
    /// `calibrated_sensor.json`.
    pub calibrated_sensor: Vec<CalibratedSensor>,
    /// `sensor.json`.
    pub sensor: Vec<Sensor>,
    /// `sample.json` (empty if absent).
    pub sample: Vec<Sample>,
    /// `scene.json` (empty if absent).
    pub scene: Vec<Scene>,
}

/// One LiDAR sweep: its file, time and sensor → global pose.
#[derive(Debug, Clone, PartialEq)]
pub struct LidarSweep {
    /// `sample_data` token.
    pub token: String,
    /// The `.pcd.bin` file.
    pub file: PathBuf,
    /// Time (s).
    pub time: f64,
    /// Sensor → global.
    pub sensor_to_global: Isometry3<f64>,
    /// A key frame (annotated sample)?
    pub is_key_frame: bool,
}

/// Reads one table: a JSON array of objects.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be opened; [`LidarError::Malformed`]
/// if it is not a JSON array (with the line and column of a syntax error) or
/// a row does not fit `T` (with its index and token).
pub fn read_table<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, LidarError> {
    let file = std::fs::File::open(path).map_err(|e| LidarError::io(path, e))?;
    let rows: Vec<serde_json::Value> = serde_json::from_reader(std::io::BufReader::new(file))
        .map_err(|e| LidarError::malformed(path, format!("not a JSON array of rows: {e}")))?;
    rows.into_iter()
        .enumerate()
        .map(|(i, v)| {
            let token = v.get("token").and_then(|t| t.as_str()).map(str::to_owned);
            serde_json::from_value(v).map_err(|e| {
                let token = token.map(|t| format!(" (token {t})")).unwrap_or_default();
                LidarError::malformed(path, format!("row {i}{token}: {e}"))
            })
        })
        .collect()
}

impl NuScenesTables {
    /// Opens the tables: `dir` is either the version folder (holding
    /// `sample_data.json`; the dataroot is its parent) or a dataroot with exactly
    /// one `v1.0-*` folder. `sample.json` and `scene.json` are optional.
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if `dir` or a required table (`sample_data.json`,
    /// `ego_pose.json`, `calibrated_sensor.json`, `sensor.json`) cannot be
    /// read; [`LidarError::Malformed`] if no folder or several folders hold
    /// `sample_data.json`, or a table is malformed ([`read_table`]).
    ///
    /// # Examples
    ///
    /// ```no_run
    /// use cogrid_lidar::formats::nuscenes_tables::NuScenesTables;
    /// let t = NuScenesTables::open("/data/nuscenes")?;
    /// let sweeps = t.lidar_sweeps("LIDAR_TOP", Some("scene-0061"))?;
    /// println!("{} sweeps", sweeps.len());
    /// # Ok::<(), cogrid_lidar::LidarError>(())
    /// ```
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, LidarError> {
        let dir = dir.as_ref();
        let table_dir = if dir.join("sample_data.json").is_file() {
            dir.to_path_buf()
        } else {
            let entries = std::fs::read_dir(dir).map_err(|e| LidarError::io(dir, e))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.join("sample_data.json").is_file())
                .collect();
            found.sort();
            match found.len() {
                1 => found.remove(0),
                0 => {
                    return Err(LidarError::malformed(
                        dir,
                        "no sample_data.json here nor in a sub-folder (v1.0-mini, ...)",
                    ))
                }
                n => {
                    return Err(LidarError::malformed(
                        dir,
                        format!("{n} table folders; give the one to read"),
                    ))
                }
            }
        };
        let dataroot = table_dir.parent().unwrap_or(Path::new(".")).to_path_buf();
        fn optional<T: DeserializeOwned>(dir: &Path, name: &str) -> Result<Vec<T>, LidarError> {
            let p = dir.join(name);
            if p.is_file() {
                read_table(&p)
            } else {
                Ok(Vec::new())
            }
        }
        Ok(NuScenesTables {
            sample_data: read_table(&table_dir.join("sample_data.json"))?,
            ego_pose: read_table(&table_dir.join("ego_pose.json"))?,
            calibrated_sensor: read_table(&table_dir.join("calibrated_sensor.json"))?,
            sensor: read_table(&table_dir.join("sensor.json"))?,
            sample: optional(&table_dir, "sample.json")?,
            scene: optional(&table_dir, "scene.json")?,
            dataroot,
            table_dir,
        })
    }

    /// The sweeps of the LiDAR `channel` (`LIDAR_TOP`), in time order: all of
    /// them, or those of one scene (by name or token; needs `sample.json` and
    /// `scene.json`). Without a scene and with several in `scene.json`, an
    /// error asks for one (sweeps of different drives do not share a map).
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`], naming the table (and row of a broken
    /// reference), if no sensor has `channel`, `scene` is not in `scene.json`,
    /// no scene is given while `scene.json` has several, a sweep refers to an
    /// ego pose or calibrated sensor that is missing, or such a pose is not a
    /// rigid transform.
    pub fn lidar_sweeps(
        &self,
        channel: &str,
        scene: Option<&str>,
    ) -> Result<Vec<LidarSweep>, LidarError> {
        let table = |name: &str| self.table_dir.join(name);
        let sensors: Vec<&str> = self
            .sensor
            .iter()
            .filter(|s| s.channel == channel)
            .map(|s| s.token.as_str())
            .collect();
        if sensors.is_empty() {
            let known: Vec<&str> = self.sensor.iter().map(|s| s.channel.as_str()).collect();
            return Err(LidarError::malformed(
                table("sensor.json"),
                format!(
                    "no sensor with channel {channel} (channels: {})",
                    known.join(", ")
                ),
            ));
        }
        let calib: HashMap<&str, &CalibratedSensor> = self
            .calibrated_sensor
            .iter()
            .filter(|c| sensors.contains(&c.sensor_token.as_str()))
            .map(|c| (c.token.as_str(), c))
            .collect();
        let samples: Option<Vec<&str>> = match scene {
            Some(name) => {
                let sc = self
                    .scene
                    .iter()
                    .find(|s| s.name == name || s.token == name)
                    .ok_or_else(|| {
                        LidarError::malformed(table("scene.json"), format!("no scene {name}"))
                    })?;
                Some(
                    self.sample
                        .iter()
                        .filter(|s| s.scene_token == sc.token)
                        .map(|s| s.token.as_str())
                        .collect(),
                )
            }
            None if self.scene.len() > 1 => {
                let names: Vec<&str> = self.scene.iter().map(|s| s.name.as_str()).collect();
                return Err(LidarError::malformed(
                    table("scene.json"),
                    format!("{} scenes; choose one of {}", names.len(), names.join(", ")),
                ));
            }
            None => None,
        };
        let poses: HashMap<&str, &EgoPose> = self
            .ego_pose
            .iter()
            .map(|p| (p.token.as_str(), p))
            .collect();
        let sd_path = table("sample_data.json");
        let mut out = Vec::new();
        for (i, sd) in self.sample_data.iter().enumerate() {
            let Some(cs) = calib.get(sd.calibrated_sensor_token.as_str()) else {
                continue;
            };
            if sd.fileformat != "pcd" && !sd.filename.ends_with(".pcd.bin") {
                continue;
            }
            if let Some(s) = &samples {
                if !s.contains(&sd.sample_token.as_str()) {
                    continue;
                }
            }
            let bad = |what: String| {
                LidarError::malformed(&sd_path, format!("row {i} (token {}): {what}", sd.token))
            };
            let ep = poses.get(sd.ego_pose_token.as_str()).ok_or_else(|| {
                bad(format!(
                    "ego_pose_token {} is not in ego_pose.json",
                    sd.ego_pose_token
                ))
            })?;
            let ego = isometry_from_quaternion(ep.rotation, ep.translation)
                .map_err(|e| bad(format!("its ego pose {}: {e}", ep.token)))?;
            let mount = isometry_from_quaternion(cs.rotation, cs.translation)
                .map_err(|e| bad(format!("its calibrated sensor {}: {e}", cs.token)))?;
            out.push(LidarSweep {
                token: sd.token.clone(),
                file: self.dataroot.join(&sd.filename),
                time: sd.timestamp as f64 / 1e6,
                sensor_to_global: ego * mount,
                is_key_frame: sd.is_key_frame,
            });
        }
        out.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(out)
    }
}
