//! Pipeline configuration (TOML, serde), with defaults a user can print.

use std::path::Path;

use cogrid_bgmap::{FilterMode, FilterParams, MapParams};
use cogrid_lidar::ground::GroundParams;
use cogrid_lidar::observe::{FrameClock, SensorConfig};
use cogrid_track::TrackConfig;
use serde::{Deserialize, Serialize};

use crate::PipelineError;

/// Everything the pipeline needs to know, with the paper's defaults.
///
/// ```
/// let c = cogrid::PipelineConfig::default();
/// let text = c.to_toml_string();
/// assert_eq!(cogrid::PipelineConfig::from_toml_str(&text).unwrap(), c);
/// assert_eq!(c.map.t_f, 30);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PipelineConfig {
    /// Grid resolution (m per cell). Default 0.2.
    pub resolution: f64,
    /// Refine obstacle points by their per-point SemanticKITTI labels when present. Default true.
    pub use_labels: bool,
    /// Ground segmentation (`[ground]`, see [`GroundParams`]); values out of
    /// range are errors.
    pub ground: GroundParams,
    /// Observation settings of vehicle sources (footprint and crop box come from `source.toml`).
    pub vehicle: SensorConfig,
    /// Observation settings of roadside sources. In TOML, an absent
    /// `crop_box` or `footprint` means none (a roadside unit has neither).
    #[serde(deserialize_with = "roadside_config")]
    pub roadside: SensorConfig,
    /// How scans of several sources are grouped into frames (recordings on disk).
    pub frames: FrameClock,
    /// Background map thresholds and run rules.
    pub map: MapParams,
    /// Passable map cells within this many cells of static or immovable cells
    /// become {P,S} or {P,I} (see [`crate::uncertain_borders`]). Default 2 (0.4 m).
    pub map_border_cells: usize,
    /// Temporal filtering of observations before the fusion with the map.
    pub filter: FilterParams,
    /// Also score the other filter modes (off / forward / forward + backward), side by side.
    pub compare_filters: bool,
    /// Object extraction and scoring.
    pub eval: EvalConfig,
    /// Pictures.
    pub output: OutputConfig,
    /// Report, skip and count a bad frame instead of stopping on it. Default false.
    pub skip_bad_frames: bool,
    /// Pass 1's per-frame observations go to `<out>/.spill/` in a compact
    /// binary form and are read back by the later passes, so peak memory does
    /// not grow with the run's length; the folder is deleted at the end.
    /// `false` keeps them in memory: a little faster, memory grows with the
    /// frames (about 1–3 MB per frame for the default rig). Default true.
    pub stream_to_disk: bool,
    /// The object level (`[track]`): tracked, box-shaped, smoothed objects
    /// above the final grids of the configured filter mode (see [`TrackConfig`]).
    pub track: TrackConfig,
}

/// Object extraction (DBSCAN) and the object-wise protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvalConfig {
    /// DBSCAN radius (m, inclusive). Default 1.0: the sides of one car, seen as separate strips, join.
    pub dbscan_eps: f64,
    /// DBSCAN minimum points (the point itself included). Default 3.
    pub dbscan_min_points: usize,
    /// Association gate (m). Default 2 (the paper's protocol).
    pub gate: f64,
    /// The gate admits pairs at exactly `gate` metres. Default true.
    pub gate_inclusive: bool,
    /// The ROI filters objects only (true) or objects and truth (false, default).
    pub roi_objects_only: bool,
    /// Score cells against the truth raster every this many frames (0: never). Default 10.
    pub cell_score_every: usize,
    /// Observable truth: an object counts as observable at frame t when some
    /// source got at least this many returns on it within ±`track.bridge_max_s`
    /// of t (needs instance labels in the scans). Default 1.
    pub observable_min_returns: u64,
}

/// Which pictures to write.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OutputConfig {
    /// Frames whose fused observation and final grid are drawn (indices; out-of-range ones are skipped).
    pub frames: Vec<usize>,
    /// A contact sheet of final grids every this many frames (0: none). Default 50.
    pub contact_sheet_every: usize,
    /// Pixels per cell of single pictures. Default 1.
    pub scale: u32,
}

/// Reads a roadside [`SensorConfig`]: keys absent from the table keep the
/// roadside defaults, so a missing `crop_box` or `footprint` stays `None`
/// (TOML cannot write `None`, and `SensorConfig`'s own defaults are a car's).
fn roadside_config<'de, D: serde::Deserializer<'de>>(d: D) -> Result<SensorConfig, D::Error> {
    use serde::de::Error;
    let value = toml::Value::deserialize(d)?;
    let table = value
        .as_table()
        .ok_or_else(|| D::Error::custom("roadside: expected a table"))?;
    let (has_crop, has_footprint) = (
        table.contains_key("crop_box"),
        table.contains_key("footprint"),
    );
    let mut c: SensorConfig = value.try_into().map_err(D::Error::custom)?;
    if !has_crop {
        c.crop_box = None;
    }
    if !has_footprint {
        c.footprint = None;
    }
    Ok(c)
}

impl Default for PipelineConfig {
    fn default() -> Self {
        PipelineConfig {
            resolution: 0.2,
            use_labels: true,
            ground: GroundParams::default(),
            vehicle: SensorConfig::default(),
            roadside: SensorConfig::roadside(),
            frames: FrameClock::default(),
            map: MapParams::default(),
            map_border_cells: 2,
            filter: FilterParams::default(),
            compare_filters: true,
            eval: EvalConfig::default(),
            output: OutputConfig::default(),
            skip_bad_frames: false,
            stream_to_disk: true,
            track: TrackConfig::default(),
        }
    }
}

impl Default for EvalConfig {
    fn default() -> Self {
        EvalConfig {
            dbscan_eps: 1.0,
            dbscan_min_points: 3,
            gate: 2.0,
            gate_inclusive: true,
            roi_objects_only: false,
            cell_score_every: 10,
            observable_min_returns: 1,
        }
    }
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            frames: vec![100, 250],
            contact_sheet_every: 50,
            scale: 1,
        }
    }
}

impl PipelineConfig {
    /// Parses TOML; unknown keys are errors.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Config`] with the parser's message on bad TOML, an
    /// unknown key or a mistyped value.
    pub fn from_toml_str(text: &str) -> Result<Self, PipelineError> {
        toml::from_str(text).map_err(|e| PipelineError::Config(e.to_string()))
    }

    /// Reads a TOML file.
    ///
    /// # Errors
    ///
    /// Errors name the file: [`PipelineError::Io`] if it cannot be read;
    /// [`PipelineError::ConfigFile`] on bad TOML, an unknown key or a mistyped
    /// value.
    pub fn from_file(path: &Path) -> Result<Self, PipelineError> {
        let text = std::fs::read_to_string(path).map_err(|e| PipelineError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        toml::from_str(&text).map_err(|e| PipelineError::ConfigFile {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// The configuration as TOML (what `--print-config` shows). Settings held
    /// as `f32` print as written (`0.2`, not `0.20000000298023224`): a float
    /// that an `f32` holds exactly is printed by its shortest `f32` decimal,
    /// which reads back to the same `f32`.
    ///
    /// # Examples
    ///
    /// ```
    /// let text = cogrid::PipelineConfig::default().to_toml_string();
    /// assert!(text.contains("max_step = 0.2\n"), "{text}");
    /// let back: cogrid::PipelineConfig = toml::from_str(&text).unwrap();
    /// assert_eq!(back.to_toml_string(), text);
    /// ```
    #[allow(
        clippy::missing_panics_doc,
        reason = "the configuration is tables of strings, numbers and booleans, which TOML writes"
    )]
    pub fn to_toml_string(&self) -> String {
        let mut v = toml::Value::try_from(self).expect("the configuration always serialises");
        as_written(&mut v);
        toml::to_string_pretty(&v).expect("a TOML value always serialises")
    }

    /// The filter modes to score: the configured one first, then the others if comparing.
    pub fn filter_modes(&self) -> Vec<FilterMode> {
        let mut modes = vec![self.filter.mode];
        if self.compare_filters {
            for m in [
                FilterMode::Off,
                FilterMode::Forward,
                FilterMode::ForwardBackward,
            ] {
                if !modes.contains(&m) {
                    modes.push(m);
                }
            }
        }
        modes
    }

    /// Checks values the crates do not check themselves.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Config`] if `resolution` or `eval.dbscan_eps` is not
    /// finite and > 0, `eval.dbscan_min_points` is 0, or the ground or track
    /// parameters are invalid; [`PipelineError::Observe`] if the vehicle or
    /// roadside observation parameters are invalid; [`PipelineError::Bgmap`]
    /// if the map or filter parameters are invalid.
    pub fn validate(&self) -> Result<(), PipelineError> {
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(PipelineError::Config(format!(
                "resolution {} must be > 0",
                self.resolution
            )));
        }
        if !(self.eval.dbscan_eps.is_finite() && self.eval.dbscan_eps > 0.0) {
            return Err(PipelineError::Config(format!(
                "dbscan_eps {} must be > 0",
                self.eval.dbscan_eps
            )));
        }
        if self.eval.dbscan_min_points == 0 {
            return Err(PipelineError::Config(
                "dbscan_min_points must be ≥ 1".into(),
            ));
        }
        self.ground
            .validate()
            .map_err(|e| PipelineError::Config(e.to_string()))?;
        self.vehicle.validate()?;
        self.roadside.validate()?;
        self.map.validate()?;
        self.filter.validate()?;
        self.track
            .validate()
            .map_err(|e| PipelineError::Config(e.to_string()))?;
        Ok(())
    }
}

/// Replaces every float that is exactly an `f32` by the shortest decimal of that `f32`.
fn as_written(v: &mut toml::Value) {
    match v {
        toml::Value::Float(x) => {
            let f = *x as f32;
            if f64::from(f) == *x {
                if let Ok(short) = f.to_string().parse::<f64>() {
                    *x = short;
                }
            }
        }
        toml::Value::Array(a) => a.iter_mut().for_each(as_written),
        toml::Value::Table(t) => t.iter_mut().for_each(|(_, v)| as_written(v)),
        _ => {}
    }
}
