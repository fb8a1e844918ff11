//! Argoverse 2 sensor logs (Apache Arrow IPC "feather" files), behind the
//! `av2` feature:
//!
//! ```text
//! <log>/sensors/lidar/<timestamp_ns>.feather         x, y, z (float16, ego frame), intensity,
//!                                                     laser_number, offset_ns (from the sweep time)
//! <log>/city_SE3_egovehicle.feather                  timestamp_ns, qw, qx, qy, qz, tx_m, ty_m, tz_m
//! <log>/calibration/egovehicle_SE3_sensor.feather    optional: sensor_name, qw..qz, tx_m..tz_m
//! ```
//!
//! AV2 merges its two roof LiDARs into one sweep in the **ego frame** (rear
//! axle, x forward, y left, z up). The reader expresses the points in the
//! `up_lidar` frame (from the calibration, else a nominal mount 1.35 m ahead
//! of and 1.64 m above the rear axle, with a warning), so rays start where the
//! sensor is; the pose is then `city_SE3_egovehicle(t) · egovehicle_SE3_sensor`.
//! Points can be motion-compensated to the sweep time with their `offset_ns`.

use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::{
    Float16Type, Float32Type, Float64Type, Int32Type, Int64Type, UInt16Type, UInt8Type,
};
use arrow_array::{Array, RecordBatch};
use arrow_schema::DataType;
use nalgebra::{Isometry3, Translation3};

use super::av2_sweep::Columns;
use super::checks::{check_poses_and_times, CheckParams, RecordingWarning};
use super::kitti::ReadReport;
use super::poses::isometry_from_quaternion;
use crate::deskew::{deskew, DeskewStats, PoseTrack};
use crate::{LidarError, PointCloud};

/// The nominal `up_lidar` mount in the ego frame (m), used without a calibration file.
pub const NOMINAL_UP_LIDAR: [f64; 3] = [1.35, 0.0, 1.64];

fn read_batches(path: &Path) -> Result<Vec<RecordBatch>, LidarError> {
    let file = std::fs::File::open(path).map_err(|e| LidarError::io(path, e))?;
    let reader = arrow_ipc::reader::FileReader::try_new(std::io::BufReader::new(file), None)
        .map_err(|e| LidarError::malformed(path, format!("not an Arrow IPC file: {e}")))?;
    reader
        .map(|b| b.map_err(|e| LidarError::malformed(path, format!("bad record batch: {e}"))))
        .collect()
}

/// What a numeric column is read into: f64, or f32 for coordinates and
/// intensities (half the memory; float16 and uint8 convert exactly either way).
pub(super) trait Num: Copy {
    fn from_f32(v: f32) -> Self;
    fn from_f64(v: f64) -> Self;
}

impl Num for f64 {
    fn from_f32(v: f32) -> Self {
        v as f64
    }
    fn from_f64(v: f64) -> Self {
        v
    }
}

impl Num for f32 {
    fn from_f32(v: f32) -> Self {
        v
    }
    fn from_f64(v: f64) -> Self {
        v as f32
    }
}

/// A numeric column over all batches; `None` if absent. Errors name the
/// column and row of a null, or an unsupported type.
pub(super) fn column<T: Num>(
    path: &Path,
    batches: &[RecordBatch],
    name: &str,
) -> Result<Option<Vec<T>>, LidarError> {
    let mut out: Vec<T> = Vec::new();
    for b in batches {
        let Some(a) = b.column_by_name(name) else {
            return Ok(None);
        };
        let base = out.len();
        if let Some(i) = first_null(a.as_ref()) {
            return Err(LidarError::malformed(
                path,
                format!("row {}: `{name}` is null", base + i),
            ));
        }
        out.reserve(a.len());
        match a.data_type() {
            DataType::Float16 => out.extend(
                a.as_primitive::<Float16Type>()
                    .values()
                    .iter()
                    .map(|v| T::from_f32(v.to_f32())),
            ),
            DataType::Float32 => out.extend(
                a.as_primitive::<Float32Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f32(v)),
            ),
            DataType::Float64 => out.extend(
                a.as_primitive::<Float64Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f64(v)),
            ),
            DataType::UInt8 => out.extend(
                a.as_primitive::<UInt8Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f32(v as f32)),
            ),
            DataType::UInt16 => out.extend(
                a.as_primitive::<UInt16Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f32(v as f32)),
            ),
            DataType::Int32 => out.extend(
                a.as_primitive::<Int32Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f64(v as f64)),
            ),
            DataType::Int64 => out.extend(
                a.as_primitive::<Int64Type>()
                    .values()
                    .iter()
                    .map(|&v| T::from_f64(v as f64)),
            ),
            t => {
                return Err(LidarError::malformed(
                    path,
                    format!("column `{name}` has type {t}, not a number"),
                ))
            }
        }
    }
    Ok(Some(out))
}

fn column_f64(
    path: &Path,
    batches: &[RecordBatch],
    name: &str,
) -> Result<Option<Vec<f64>>, LidarError> {
    column::<f64>(path, batches, name)
}

/// An integer column (int64 or int32) over all batches, exact; errors if absent.
fn column_i64(path: &Path, batches: &[RecordBatch], name: &str) -> Result<Vec<i64>, LidarError> {
    let mut out = Vec::new();
    for b in batches {
        let a = b
            .column_by_name(name)
            .ok_or_else(|| LidarError::malformed(path, format!("no column `{name}`")))?;
        if let Some(i) = first_null(a.as_ref()) {
            return Err(LidarError::malformed(
                path,
                format!("row {}: `{name}` is null", out.len() + i),
            ));
        }
        match a.data_type() {
            DataType::Int64 => out.extend(a.as_primitive::<Int64Type>().values().iter().copied()),
            DataType::Int32 => out.extend(
                a.as_primitive::<Int32Type>()
                    .values()
                    .iter()
                    .map(|&v| v as i64),
            ),
            t => {
                return Err(LidarError::malformed(
                    path,
                    format!("column `{name}` has type {t}, not int64"),
                ))
            }
        }
    }
    Ok(out)
}

/// The first null row of a column; the null count is looked at first, since
/// asking every row through the `dyn Array` was a fifth of a sweep's reading.
fn first_null(a: &dyn Array) -> Option<usize> {
    if a.null_count() == 0 {
        return None;
    }
    (0..a.len()).find(|&i| a.is_null(i))
}

fn required(path: &Path, b: &[RecordBatch], name: &str) -> Result<Vec<f64>, LidarError> {
    column_f64(path, b, name)?
        .ok_or_else(|| LidarError::malformed(path, format!("no column `{name}`")))
}

/// Reads one sweep in the ego frame: `x, y, z` → positions, `intensity`,
/// `laser_number` → `ring`, `offset_ns` → `time` (s after the sweep time).
/// Optional columns may be absent; points with a non-finite coordinate are
/// dropped (with their other fields) and counted.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be opened; [`LidarError::Malformed`]
/// (naming the file) if it is not an Arrow IPC file, has a bad record batch,
/// lacks a coordinate column, or has a column of an unsupported type or a
/// `laser_number` out of `0..=65535`.
///
/// # Examples
///
/// ```no_run
/// let (c, r) = cogrid_lidar::formats::av2::read_sweep("sensors/lidar/315973157959879000.feather")?;
/// println!("{} points, {} dropped", c.len(), r.non_finite_dropped);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_sweep(path: impl AsRef<Path>) -> Result<(PointCloud, ReadReport), LidarError> {
    let path = path.as_ref();
    let b = read_batches(path)?;
    let Columns {
        xyz,
        intensity,
        ring,
        time,
    } = super::av2_sweep::columns(path, &b)?;
    let n = xyz.len();
    let mut report = ReadReport {
        points_in_file: n,
        non_finite_dropped: 0,
    };
    if xyz.iter().all(|p| p.is_finite()) {
        // Every point kept (the usual case): the columns become the cloud's.
        let c = PointCloud {
            xyz,
            intensity,
            ring,
            time,
            ..PointCloud::default()
        };
        return Ok((c, report));
    }
    let mut c = PointCloud::default();
    for (i, &p) in xyz.iter().enumerate() {
        if !p.is_finite() {
            report.non_finite_dropped += 1;
            continue;
        }
        c.xyz.push(p);
        c.intensity.push(intensity[i]);
        if let Some(&r) = ring.get(i) {
            c.ring.push(r);
        }
        if let Some(&t) = time.get(i) {
            c.time.push(t);
        }
    }
    Ok((c, report))
}

/// Reads `city_SE3_egovehicle.feather`: `(timestamp_ns, ego → city)` per row.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be opened; [`LidarError::Malformed`]
/// (naming the file, and the row where it helps) if it is not an Arrow IPC
/// file, lacks `timestamp_ns` or a pose column (`qw`…`qz`, `tx_m`…`tz_m`),
/// has a null or non-numeric value in one, or a row's quaternion is not a
/// rotation.
pub fn read_city_poses(path: impl AsRef<Path>) -> Result<Vec<(i64, Isometry3<f64>)>, LidarError> {
    let path = path.as_ref();
    let b = read_batches(path)?;
    let ts = column_i64(path, &b, "timestamp_ns")?;
    rows_of_poses(path, &b)?
        .into_iter()
        .zip(ts)
        .map(|(p, t)| Ok((t, p)))
        .collect()
}

fn rows_of_poses(path: &Path, b: &[RecordBatch]) -> Result<Vec<Isometry3<f64>>, LidarError> {
    let c: Vec<Vec<f64>> = ["qw", "qx", "qy", "qz", "tx_m", "ty_m", "tz_m"]
        .iter()
        .map(|n| required(path, b, n))
        .collect::<Result<_, _>>()?;
    (0..c[0].len())
        .map(|i| {
            isometry_from_quaternion(
                [c[0][i], c[1][i], c[2][i], c[3][i]],
                [c[4][i], c[5][i], c[6][i]],
            )
            .map_err(|e| LidarError::malformed(path, format!("row {i}: {e}")))
        })
        .collect()
}

/// Reads `egovehicle_SE3_sensor.feather`: `(sensor_name, sensor → ego)` per row.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be opened; [`LidarError::Malformed`]
/// (naming the file, and the row where it helps) if it is not an Arrow IPC
/// file, lacks `sensor_name` (or it is not text) or a pose column, or a
/// row's quaternion is not a rotation.
pub fn read_calibration(
    path: impl AsRef<Path>,
) -> Result<Vec<(String, Isometry3<f64>)>, LidarError> {
    let path = path.as_ref();
    let b = read_batches(path)?;
    let mut names = Vec::new();
    for batch in &b {
        let a = batch
            .column_by_name("sensor_name")
            .ok_or_else(|| LidarError::malformed(path, "no column `sensor_name`"))?;
        let text: Vec<String> = match a.data_type() {
            DataType::Utf8 => a
                .as_string::<i32>()
                .iter()
                .map(|s| s.unwrap_or("").to_string())
                .collect(),
            DataType::LargeUtf8 => a
                .as_string::<i64>()
                .iter()
                .map(|s| s.unwrap_or("").to_string())
                .collect(),
            t => {
                return Err(LidarError::malformed(
                    path,
                    format!("column `sensor_name` has type {t}, not text"),
                ))
            }
        };
        names.extend(text);
    }
    Ok(names.into_iter().zip(rows_of_poses(path, &b)?).collect())
}

/// Options of [`open_av2_log`].
#[derive(Debug, Clone, PartialEq)]
pub struct Av2Options {
    /// The calibration row whose frame the points are written in (default `up_lidar`).
    pub sensor: String,
    /// Limits of the pose and time checks.
    pub checks: CheckParams,
}

impl Default for Av2Options {
    fn default() -> Self {
        Av2Options {
            sensor: "up_lidar".into(),
            checks: CheckParams::default(),
        }
    }
}

/// An opened log: sweep files, the ego pose track, the sensor mount, warnings.
#[derive(Debug, Clone)]
pub struct Av2Log {
    /// Sweep time (ns) and file, in time order.
    pub sweeps: Vec<(i64, PathBuf)>,
    /// Ego → city poses; track times are seconds after `track_origin_ns`.
    pub track: PoseTrack,
    /// The time (ns) of the track's zero.
    pub track_origin_ns: i64,
    /// Sensor → ego: the frame the points are written in.
    pub sensor_to_ego: Isometry3<f64>,
    /// Whether `sensor_to_ego` comes from a calibration file (else nominal).
    pub calibrated: bool,
    /// What the checks found, and what was assumed.
    pub warnings: Vec<RecordingWarning>,
}

/// Opens an AV2 log folder.
///
/// # Errors
///
/// Errors name the file and row: [`LidarError::Io`] if `sensors/lidar` or a
/// pose or calibration file cannot be read; [`LidarError::Malformed`] if
/// `sensors/lidar` holds no `<timestamp_ns>.feather` sweep, a file is
/// malformed (as [`read_city_poses`], [`read_calibration`]), the poses do not
/// make a track, or the calibration has no row for `options.sensor`.
///
/// # Examples
///
/// ```no_run
/// use cogrid_lidar::formats::av2::{open_av2_log, Av2Options};
/// let log = open_av2_log("adcf7d18-0510-35b0-a2fa-b4cea13a6d76", &Av2Options::default())?;
/// let (cloud, _, stats) = log.read_sweep(0, true)?;
/// println!("{} points, moved up to {:.3} m", cloud.len(), stats.map_or(0.0, |s| s.max_m));
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn open_av2_log(dir: impl AsRef<Path>, options: &Av2Options) -> Result<Av2Log, LidarError> {
    let dir = dir.as_ref();
    let source = dir
        .file_name()
        .map_or("av2".into(), |n| n.to_string_lossy().into_owned());
    let ldir = dir.join("sensors").join("lidar");
    let mut sweeps = Vec::new();
    for e in std::fs::read_dir(&ldir).map_err(|e| LidarError::io(&ldir, e))? {
        let p = e.map_err(|e| LidarError::io(&ldir, e))?.path();
        if p.extension().is_some_and(|x| x == "feather") {
            if let Some(t) = p
                .file_stem()
                .and_then(|s| s.to_str())
                .and_then(|s| s.parse::<i64>().ok())
            {
                sweeps.push((t, p));
            }
        }
    }
    sweeps.sort();
    if sweeps.is_empty() {
        return Err(LidarError::malformed(
            &ldir,
            "no <timestamp_ns>.feather sweep",
        ));
    }
    let ppath = dir.join("city_SE3_egovehicle.feather");
    let mut rows = read_city_poses(&ppath)?;
    let mut warnings = Vec::new();
    let before = rows.len();
    let sorted = rows.windows(2).all(|w| w[0].0 < w[1].0);
    if !sorted {
        rows.sort_by_key(|r| r.0);
        rows.dedup_by_key(|r| r.0);
        warnings.push(RecordingWarning::Assumed {
            source: source.clone(),
            what: format!(
                "{}: rows out of time order or repeated; sorted, {} repeats dropped",
                ppath.display(),
                before - rows.len()
            ),
        });
    }
    let origin = rows.first().map_or(0, |r| r.0);
    let track = PoseTrack::new(
        rows.iter().map(|r| (r.0 - origin) as f64 / 1e9).collect(),
        rows.iter().map(|r| r.1).collect(),
    )
    .map_err(|e| LidarError::malformed(&ppath, e))?;
    let cpath = dir
        .join("calibration")
        .join("egovehicle_SE3_sensor.feather");
    let (sensor_to_ego, calibrated) = if cpath.is_file() {
        let cal = read_calibration(&cpath)?;
        let row = cal
            .iter()
            .find(|(n, _)| *n == options.sensor)
            .ok_or_else(|| {
                LidarError::malformed(&cpath, format!("no row for sensor `{}`", options.sensor))
            })?;
        (row.1, true)
    } else {
        warnings.push(RecordingWarning::Assumed {
            source: source.clone(),
            what: format!(
                "no {}: points written in a nominal up_lidar frame {NOMINAL_UP_LIDAR:?} m from the ego origin (rays start there)",
                cpath.display()
            ),
        });
        let [x, y, z] = NOMINAL_UP_LIDAR;
        (
            Isometry3::from_parts(Translation3::new(x, y, z), Default::default()),
            false,
        )
    };
    let mut log = Av2Log {
        sweeps,
        track,
        track_origin_ns: origin,
        sensor_to_ego,
        calibrated,
        warnings,
    };
    let mut times = Vec::new();
    let mut poses = Vec::new();
    for k in 0..log.len() {
        let (pose, outside) = log.track.at(log.track_time(k));
        if outside > 0.05 {
            log.warnings.push(RecordingWarning::PoseOutsideTrack {
                source: source.clone(),
                scan: k,
                offset_s: outside,
            });
        }
        times.push(log.sweep_time(k));
        poses.push(pose);
    }
    log.warnings.extend(check_poses_and_times(
        &source,
        &times,
        &poses,
        &options.checks,
    ));
    Ok(log)
}

impl Av2Log {
    /// Number of sweeps.
    pub fn len(&self) -> usize {
        self.sweeps.len()
    }

    /// `true` without sweeps (an opened log always has one).
    pub fn is_empty(&self) -> bool {
        self.sweeps.is_empty()
    }

    /// Sweep `k`'s time (s, AV2's clock).
    pub fn sweep_time(&self, k: usize) -> f64 {
        self.sweeps[k].0 as f64 / 1e9
    }

    fn track_time(&self, k: usize) -> f64 {
        (self.sweeps[k].0 - self.track_origin_ns) as f64 / 1e9
    }

    /// Sweep `k`'s pose, sensor → city, at the sweep time (interpolated).
    pub fn sweep_pose(&self, k: usize) -> Isometry3<f64> {
        self.track.at(self.track_time(k)).0 * self.sensor_to_ego
    }

    /// Reads sweep `k` in the sensor frame (see [`Av2Log::sensor_to_ego`]),
    /// motion-compensated to the sweep time when `compensate` and the sweep has
    /// `offset_ns` (then the stats say how far points moved). `cloud.time` keeps
    /// the offsets; the report counts the points dropped as non-finite.
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`] if `k` is not below [`Av2Log::len`]; else as
    /// [`read_sweep`].
    pub fn read_sweep(
        &self,
        k: usize,
        compensate: bool,
    ) -> Result<(PointCloud, ReadReport, Option<DeskewStats>), LidarError> {
        let Some((_, path)) = self.sweeps.get(k) else {
            return Err(LidarError::malformed(
                self.sweeps.first().map_or(Path::new(""), |s| s.1.as_path()),
                format!("sweep {k} requested but the log has {}", self.len()),
            ));
        };
        let (mut cloud, report) = read_sweep(path)?;
        let stats = (compensate && cloud.time.len() == cloud.len()).then(|| {
            deskew(
                &mut cloud,
                self.track_time(k),
                &self.track,
                &Isometry3::identity(),
            )
        });
        let to_sensor = self.sensor_to_ego.inverse();
        for p in &mut cloud.xyz {
            let q = to_sensor * nalgebra::Point3::new(p.x as f64, p.y as f64, p.z as f64);
            *p = glam::Vec3::new(q.x as f32, q.y as f32, q.z as f32);
        }
        Ok((cloud, report, stats))
    }
}
