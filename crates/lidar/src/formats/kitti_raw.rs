//! A KITTI raw drive (the `*_sync` or `*_extract` folders of the raw data):
//!
//! ```text
//! <date>/calib_imu_to_velo.txt                 R (9), T (3): IMU → Velodyne
//! <date>/<drive>/oxts/data/NNNNNNNNNN.txt      GNSS/INS: lat lon alt roll pitch yaw … (30 values)
//! <date>/<drive>/oxts/timestamps.txt           optional: one time per OXTS record
//! <date>/<drive>/velodyne_points/data/NNNNNNNNNN.bin   scans (f32 x y z reflectance)
//! <date>/<drive>/velodyne_points/timestamps.txt        `YYYY-MM-DD HH:MM:SS.fffffffff` (UTC)
//! ```
//!
//! Poses follow the raw devkit's convention (`convertOxtsToPose`): the
//! position is Mercator with the scale `cos(lat₀)` of the first record,
//! `x = s·R·lon·π/180`, `y = s·R·ln tan(π/4 + lat/2)`, `z = alt` (R = 6 378 137
//! m), the rotation `Rz(yaw)·Ry(pitch)·Rx(roll)` of the IMU (x forward, y left,
//! z up; yaw 0 = east). Unlike the devkit, which re-expresses everything in the
//! first IMU frame, only the first position is subtracted: the world is a
//! local east-north-up frame (metres, right-handed) at the first record.
//! The LiDAR pose is `T_world_imu · T_velo_imu⁻¹`.
//!
//! With both timestamp files, each scan takes the OXTS track interpolated at
//! its time (warned when farther than 0.05 s from a record); otherwise scan
//! `k` takes record `k`, as in the synced data.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::checks::{check_poses_and_times, CheckParams, RecordingWarning};
use super::kitti;
use crate::deskew::PoseTrack;
use crate::{LidarError, PointCloud};

/// Earth radius of the devkit's Mercator projection (m).
const EARTH_RADIUS: f64 = 6_378_137.0;

/// One OXTS record: the six values poses need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oxts {
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Altitude (m).
    pub alt_m: f64,
    /// Roll, pitch, yaw (rad).
    pub rpy: [f64; 3],
}

/// Reads one `oxts/data/*.txt` (at least 6 numbers on its line).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`]
/// if one of its first 6 values is not a finite number or it has fewer than 6.
pub fn read_oxts(path: impl AsRef<Path>) -> Result<Oxts, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let v: Vec<f64> = text
        .split_whitespace()
        .take(6)
        .enumerate()
        .map(|(i, s)| {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    LidarError::malformed(path, format!("value {}: `{s}` is not a number", i + 1))
                })
        })
        .collect::<Result<_, _>>()?;
    if v.len() < 6 {
        return Err(LidarError::malformed(
            path,
            format!("{} values, expected lat lon alt roll pitch yaw …", v.len()),
        ));
    }
    Ok(Oxts {
        lat_deg: v[0],
        lon_deg: v[1],
        alt_m: v[2],
        rpy: [v[3], v[4], v[5]],
    })
}

/// The IMU pose of a record in the devkit's Mercator frame with scale `scale`.
///
/// ```
/// use cogrid_lidar::formats::kitti_raw::{oxts_pose, Oxts};
/// let o = Oxts { lat_deg: 0.0, lon_deg: 1.0, alt_m: 5.0, rpy: [0.0, 0.0, 0.0] };
/// let p = oxts_pose(1.0, &o);
/// // One degree of longitude on the equator: 111.32 km east.
/// assert!((p.translation.x - 111_319.49).abs() < 0.01 && p.translation.y.abs() < 1e-6);
/// ```
pub fn oxts_pose(scale: f64, o: &Oxts) -> Isometry3<f64> {
    let x = scale * o.lon_deg.to_radians() * EARTH_RADIUS;
    let y = scale
        * EARTH_RADIUS
        * (std::f64::consts::FRAC_PI_4 + o.lat_deg.to_radians() / 2.0)
            .tan()
            .ln();
    let [roll, pitch, yaw] = o.rpy;
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), pitch)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), roll);
    Isometry3::from_parts(
        Translation3::new(x, y, o.alt_m),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// Reads a KITTI raw `timestamps.txt` (`YYYY-MM-DD HH:MM:SS.fffffffff`, UTC)
/// as seconds since the Unix epoch.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file and line, on a non-empty line that is not such a time.
///
/// # Examples
///
/// ```no_run
/// let t = cogrid_lidar::formats::kitti_raw::read_timestamps("velodyne_points/timestamps.txt")?;
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_timestamps(path: impl AsRef<Path>) -> Result<Vec<f64>, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            parse_timestamp(l.trim()).ok_or_else(|| {
                LidarError::malformed(
                    path,
                    format!("line {}: `{l}` is not YYYY-MM-DD HH:MM:SS.fffffffff", i + 1),
                )
            })
        })
        .collect()
}

fn parse_timestamp(s: &str) -> Option<f64> {
    let (date, time) = s.split_once(' ')?;
    let d: Vec<i64> = date
        .split('-')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    let (hms, frac) = time.split_once('.').unwrap_or((time, "0"));
    let t: Vec<i64> = hms
        .split(':')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    if d.len() != 3 || t.len() != 3 || !(1..=12).contains(&d[1]) || !(1..=31).contains(&d[2]) {
        return None;
    }
    if !frac.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let frac: f64 = format!("0.{frac}").parse().ok()?;
    // Days from the civil date (proleptic Gregorian), Howard Hinnant's method.
    let (y, m) = if d[1] <= 2 {
        (d[0] - 1, d[1] + 9)
    } else {
        (d[0], d[1] - 3)
    };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * m + 2) / 5 + d[2] - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some((days * 86_400 + t[0] * 3600 + t[1] * 60 + t[2]) as f64 + frac)
}

/// Reads `calib_imu_to_velo.txt`: `R:` (9 values, row-major) and `T:` (3).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file and line, if the `R:` or `T:` line is missing, holds a
/// value that is not a finite number, or has not 9 (resp. 3) values.
pub fn read_imu_to_velo(path: impl AsRef<Path>) -> Result<Isometry3<f64>, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let get = |key: &str, n: usize| -> Result<Vec<f64>, LidarError> {
        let (i, line) = text
            .lines()
            .enumerate()
            .find(|(_, l)| l.starts_with(key))
            .ok_or_else(|| LidarError::malformed(path, format!("no `{key}` line")))?;
        let v: Vec<f64> = line[key.len()..]
            .split_whitespace()
            .map(|s| s.parse().ok().filter(|x: &f64| x.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| LidarError::malformed(path, format!("line {}: not numbers", i + 1)))?;
        if v.len() != n {
            return Err(LidarError::malformed(
                path,
                format!("line {}: {} values, expected {n}", i + 1, v.len()),
            ));
        }
        Ok(v)
    };
    let r = get("R:", 9)?;
    let t = get("T:", 3)?;
    let m = Matrix3::from_row_slice(&r);
    let rot = Rotation3::from_matrix(&m);
    Ok(Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_rotation_matrix(&rot),
    ))
}

/// Options of [`open_kitti_raw`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KittiRawOptions {
    /// `calib_imu_to_velo.txt` (default: in the drive folder, else its parent).
    pub calib: Option<PathBuf>,
    /// Limits of the pose and time checks.
    pub checks: CheckParams,
}

/// An opened raw drive: scans, LiDAR poses in the local ENU, times, warnings.
#[derive(Debug, Clone)]
pub struct KittiRaw {
    /// Scan files in order.
    pub scans: Vec<PathBuf>,
    /// Velodyne → world (local ENU at the first OXTS record) of each scan.
    pub poses: Vec<Isometry3<f64>>,
    /// Scan times (s since the Unix epoch, or the scan index × 0.1 s without timestamps).
    pub times: Vec<f64>,
    /// The first OXTS record: the origin of the world frame.
    pub origin: Oxts,
    /// What the checks found, and what was assumed.
    pub warnings: Vec<RecordingWarning>,
}

fn numbered(dir: &Path, ext: &str) -> Result<Vec<PathBuf>, LidarError> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).map_err(|e| LidarError::io(dir, e))? {
        let p = e.map_err(|e| LidarError::io(dir, e))?.path();
        let is_number = p
            .file_stem()
            .and_then(|s| s.to_str())
            .is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
        if is_number && p.extension().is_some_and(|x| x == ext) {
            v.push(p);
        }
    }
    v.sort();
    if v.is_empty() {
        return Err(LidarError::malformed(
            dir,
            format!("no NNNNNNNNNN.{ext} file"),
        ));
    }
    Ok(v)
}

/// Opens a raw drive folder.
///
/// # Errors
///
/// Errors name the file and line: [`LidarError::Io`] if a folder or file
/// cannot be read; [`LidarError::Malformed`] if `velodyne_points/data` or
/// `oxts/data` holds no numbered file, an OXTS record, the calibration
/// ([`read_imu_to_velo`]) or a `timestamps.txt` is malformed, there are fewer
/// timestamps than scans or OXTS records (or, without timestamps, fewer OXTS
/// records than scans), or the OXTS times do not make a pose track.
///
/// # Examples
///
/// ```no_run
/// use cogrid_lidar::formats::kitti_raw::{open_kitti_raw, KittiRawOptions};
/// let d = open_kitti_raw("2011_09_26/2011_09_26_drive_0005_sync", &KittiRawOptions::default())?;
/// println!("{} scans, first at {:?}", d.scans.len(), d.poses[0].translation);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn open_kitti_raw(
    dir: impl AsRef<Path>,
    options: &KittiRawOptions,
) -> Result<KittiRaw, LidarError> {
    let dir = dir.as_ref();
    let source = dir
        .file_name()
        .map_or("kitti_raw".into(), |n| n.to_string_lossy().into_owned());
    let scans = numbered(&dir.join("velodyne_points").join("data"), "bin")?;
    let oxts_files = numbered(&dir.join("oxts").join("data"), "txt")?;
    let oxts: Vec<Oxts> = oxts_files.iter().map(read_oxts).collect::<Result<_, _>>()?;
    let calib = match &options.calib {
        Some(p) => p.clone(),
        None => {
            let here = dir.join("calib_imu_to_velo.txt");
            if here.is_file() {
                here
            } else {
                dir.parent().unwrap_or(dir).join("calib_imu_to_velo.txt")
            }
        }
    };
    let velo_imu = read_imu_to_velo(&calib)?;
    let origin = oxts[0];
    let scale = origin.lat_deg.to_radians().cos();
    let t0 = oxts_pose(scale, &origin).translation.vector;
    let imu_poses: Vec<Isometry3<f64>> = oxts
        .iter()
        .map(|o| {
            let mut p = oxts_pose(scale, o);
            p.translation.vector -= t0;
            p
        })
        .collect();
    let mut warnings = Vec::new();
    let vts = dir.join("velodyne_points").join("timestamps.txt");
    let ots = dir.join("oxts").join("timestamps.txt");
    let (times, world_imu): (Vec<f64>, Vec<Isometry3<f64>>) = if vts.is_file() && ots.is_file() {
        let st = read_timestamps(&vts)?;
        let ot = read_timestamps(&ots)?;
        if st.len() < scans.len() || ot.len() < oxts.len() {
            return Err(LidarError::malformed(
                if st.len() < scans.len() { &vts } else { &ots },
                format!(
                    "{} scan and {} OXTS timestamps for {} scans and {} records",
                    st.len(),
                    ot.len(),
                    scans.len(),
                    oxts.len()
                ),
            ));
        }
        let o0 = ot[0];
        let track = PoseTrack::new(
            ot[..oxts.len()].iter().map(|t| t - o0).collect(),
            imu_poses.clone(),
        )
        .map_err(|e| LidarError::malformed(&ots, e))?;
        let mut poses = Vec::new();
        for (k, &t) in st[..scans.len()].iter().enumerate() {
            let near = ot
                .iter()
                .map(|x| (x - t).abs())
                .fold(f64::INFINITY, f64::min);
            if near > 0.05 {
                warnings.push(RecordingWarning::PoseTimeResidual {
                    source: source.clone(),
                    scan: k,
                    residual_s: near,
                    tolerance_s: 0.05,
                });
            }
            poses.push(track.at(t - o0).0);
        }
        (st[..scans.len()].to_vec(), poses)
    } else {
        if oxts.len() < scans.len() {
            return Err(LidarError::malformed(
                dir.join("oxts").join("data"),
                format!("{} OXTS records for {} scans", oxts.len(), scans.len()),
            ));
        }
        warnings.push(RecordingWarning::Assumed {
            source: source.clone(),
            what: "no timestamps.txt: scan k takes OXTS record k and time 0.1·k s".into(),
        });
        (
            (0..scans.len()).map(|k| k as f64 * 0.1).collect(),
            imu_poses[..scans.len()].to_vec(),
        )
    };
    let imu_velo = velo_imu.inverse();
    let poses: Vec<Isometry3<f64>> = world_imu.iter().map(|p| p * imu_velo).collect();
    warnings.extend(check_poses_and_times(
        &source,
        &times,
        &poses,
        &options.checks,
    ));
    Ok(KittiRaw {
        scans,
        poses,
        times,
        origin,
        warnings,
    })
}

impl KittiRaw {
    /// Number of scans.
    pub fn len(&self) -> usize {
        self.scans.len()
    }

    /// `true` without scans (an opened drive always has one).
    pub fn is_empty(&self) -> bool {
        self.scans.is_empty()
    }

    /// Reads scan `k` in the Velodyne frame, and the number of points dropped.
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`] if `k` is not below [`KittiRaw::len`]; else
    /// as [`kitti::read_bin`].
    pub fn read_scan(&self, k: usize) -> Result<(PointCloud, usize), LidarError> {
        let Some(p) = self.scans.get(k) else {
            return Err(LidarError::malformed(
                self.scans.first().map_or(Path::new(""), |p| p.as_path()),
                format!("scan {k} requested but the drive has {}", self.len()),
            ));
        };
        let (c, r) = kitti::read_bin(p)?;
        Ok((c, r.non_finite_dropped))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_parse_to_unix_seconds() {
        // 2011-09-26 13:02:25.964389445 UTC = 1317042145.964389445
        let t = parse_timestamp("2011-09-26 13:02:25.964389445").unwrap();
        assert!((t - 1_317_042_145.964_389_4).abs() < 1e-6, "{t}");
        assert_eq!(parse_timestamp("1970-01-01 00:00:00.0"), Some(0.0));
        assert_eq!(parse_timestamp("2000-03-01 00:00:00"), Some(951_868_800.0));
        assert!(parse_timestamp("2011-13-01 00:00:00.0").is_none());
        assert!(parse_timestamp("yesterday").is_none());
    }
}
