//! A KITTI odometry (or SemanticKITTI) sequence folder:
//!
//! ```text
//! <seq>/velodyne/NNNNNN.bin   scans (f32 x y z remission), Velodyne frame
//! <seq>/labels/NNNNNN.label   optional SemanticKITTI labels
//! <seq>/poses.txt             T_world_cam0 per scan (KITTI ground truth, camera-0 frame)
//! <seq>/calib.txt             Tr = velodyne → camera 0
//! <seq>/times.txt             one time (s) per scan
//! ```
//!
//! Scan `NNNNNN` takes line `NNNNNN` of `poses.txt` and `times.txt`. Camera
//! poses become LiDAR poses `Tr⁻¹ · T_world_cam0 · Tr`, whose world is the
//! Velodyne frame of scan 0 (x forward, y left, z up): a local frame, not
//! geo-referenced ENU.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;

use super::checks::{check_poses_and_times, CheckParams, RecordingWarning};
use super::{calib, kitti, poses, times};
use crate::{LidarError, PointCloud};

/// The frame of the poses file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum KittiPoseFrame {
    /// KITTI ground truth: camera-0 poses, turned into LiDAR poses with `calib.txt`'s `Tr`.
    #[default]
    Camera0,
    /// Poses of the LiDAR already (as `poses_velodyne.txt`, or SuMa's).
    Lidar,
}

/// Where the files of a sequence are, when not in their usual places.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KittiSequenceOptions {
    /// The poses file (default `<seq>/poses.txt`; KITTI's own layout keeps it as `poses/NN.txt`).
    pub poses: Option<PathBuf>,
    /// What frame the poses are in.
    pub pose_frame: KittiPoseFrame,
    /// The calibration (default `<seq>/calib.txt`); unused for LiDAR poses.
    pub calib: Option<PathBuf>,
    /// Limits of the pose and time checks.
    pub checks: CheckParams,
}

/// An opened sequence: scan files, LiDAR poses, times and the checks' warnings.
#[derive(Debug, Clone)]
pub struct KittiSequence {
    /// Scan files in order (`velodyne/NNNNNN.bin`).
    pub scans: Vec<PathBuf>,
    /// Label file of each scan, when present.
    pub labels: Vec<Option<PathBuf>>,
    /// LiDAR → world pose of each scan.
    pub poses: Vec<Isometry3<f64>>,
    /// Time of each scan (s).
    pub times: Vec<f64>,
    /// What the checks found.
    pub warnings: Vec<RecordingWarning>,
}

/// The scan number of `velodyne/NNNNNN.bin`, if the name is one.
fn scan_number(path: &Path) -> Option<usize> {
    (path.extension()? == "bin")
        .then(|| path.file_stem()?.to_str()?.parse().ok())
        .flatten()
}

/// Opens a sequence folder.
///
/// # Errors
///
/// Errors name the file: [`LidarError::Io`] if `velodyne/`, `poses.txt`,
/// `times.txt` or (for camera poses) `calib.txt` cannot be read;
/// [`LidarError::Malformed`] if `velodyne/` holds no `NNNNNN.bin` scan, a
/// scan's number has no line in `poses.txt` or `times.txt`, or one of these
/// files is malformed.
///
/// # Examples
///
/// ```no_run
/// use cogrid_lidar::formats::kitti_sequence::{open_kitti_sequence, KittiSequenceOptions};
/// let seq = open_kitti_sequence("sequences/00", &KittiSequenceOptions::default())?;
/// let cloud = seq.read_scan(0)?;
/// println!("{} scans, first has {} points, {} warnings", seq.len(), cloud.len(), seq.warnings.len());
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn open_kitti_sequence(
    dir: impl AsRef<Path>,
    options: &KittiSequenceOptions,
) -> Result<KittiSequence, LidarError> {
    let dir = dir.as_ref();
    let vdir = dir.join("velodyne");
    let entries = std::fs::read_dir(&vdir).map_err(|e| LidarError::io(&vdir, e))?;
    let mut numbered = Vec::new();
    for e in entries {
        let p = e.map_err(|e| LidarError::io(&vdir, e))?.path();
        if let Some(k) = scan_number(&p) {
            numbered.push((k, p));
        }
    }
    numbered.sort();
    if numbered.is_empty() {
        return Err(LidarError::malformed(&vdir, "no NNNNNN.bin scan"));
    }
    let poses_path = options
        .poses
        .clone()
        .unwrap_or_else(|| dir.join("poses.txt"));
    let raw = poses::read_poses(&poses_path)?;
    let all_poses = match options.pose_frame {
        KittiPoseFrame::Lidar => raw,
        KittiPoseFrame::Camera0 => {
            let cpath = options
                .calib
                .clone()
                .unwrap_or_else(|| dir.join("calib.txt"));
            let cal = calib::read_calib(&cpath)?;
            calib::lidar_poses_from_camera(&raw, &cal.velo_to_cam)
        }
    };
    let times_path = dir.join("times.txt");
    let all_times = times::read_times(&times_path)?;
    let source = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "kitti".into());
    let mut seq = KittiSequence {
        scans: Vec::new(),
        labels: Vec::new(),
        poses: Vec::new(),
        times: Vec::new(),
        warnings: Vec::new(),
    };
    for (k, p) in numbered {
        let pose = all_poses.get(k).ok_or_else(|| {
            LidarError::malformed(
                &poses_path,
                format!(
                    "scan {} has no pose: the file has {} lines",
                    p.display(),
                    all_poses.len()
                ),
            )
        })?;
        let t = all_times.get(k).ok_or_else(|| {
            LidarError::malformed(
                &times_path,
                format!(
                    "scan {} has no time: the file has {} lines",
                    p.display(),
                    all_times.len()
                ),
            )
        })?;
        let label = dir.join("labels").join(format!("{k:06}.label"));
        seq.labels.push(label.is_file().then_some(label));
        seq.scans.push(p);
        seq.poses.push(*pose);
        seq.times.push(*t);
    }
    for (file, entries) in [
        (&poses_path, all_poses.len()),
        (&times_path, all_times.len()),
    ] {
        if entries > seq.len() {
            seq.warnings.push(RecordingWarning::UnusedEntries {
                source: source.clone(),
                file: file.display().to_string(),
                entries,
                used: seq.len(),
            });
        }
    }
    seq.warnings.extend(check_poses_and_times(
        &source,
        &seq.times,
        &seq.poses,
        &options.checks,
    ));
    Ok(seq)
}

impl KittiSequence {
    /// Number of scans.
    pub fn len(&self) -> usize {
        self.scans.len()
    }

    /// `true` without scans (an opened sequence always has one).
    pub fn is_empty(&self) -> bool {
        self.scans.is_empty()
    }

    /// Reads scan `k` in the LiDAR frame, with its labels when present (kept
    /// aligned: a non-finite point is dropped with its label).
    ///
    /// # Errors
    ///
    /// [`LidarError::Malformed`] if `k` is not below [`KittiSequence::len`];
    /// else as [`kitti::read_bin`] or, with labels,
    /// [`kitti::read_bin_labelled`].
    pub fn read_scan(&self, k: usize) -> Result<PointCloud, LidarError> {
        let Some(bin) = self.scans.get(k) else {
            return Err(LidarError::malformed(
                self.scans
                    .first()
                    .map(|p| p.as_path())
                    .unwrap_or(Path::new("")),
                format!("scan {k} requested but the sequence has {}", self.len()),
            ));
        };
        Ok(match &self.labels[k] {
            Some(l) => kitti::read_bin_labelled(bin, l)?.0,
            None => kitti::read_bin(bin)?.0,
        })
    }
}
