//! Pose and time checks shared by every reader: times out of order, gaps,
//! pose jumps beyond a plausible speed or turn rate, and notes on what a reader
//! had to assume. They are warnings, not errors: a reader returns them as a
//! typed list ([`RecordingWarning`]) that a pipeline can put into its report.

use std::fmt;

use nalgebra::Isometry3;
use serde::Serialize;

/// What looks wrong (or was assumed) in a source's poses and times.
///
/// Serialises with a `kind` tag (`time_not_increasing`, `time_gap`, ...), so a
/// report can list them as JSON; [`fmt::Display`] gives one plain sentence.
///
/// ```
/// use cogrid_lidar::formats::checks::RecordingWarning;
/// let w = RecordingWarning::TimeGap { source: "car".into(), scan: 7, gap_s: 0.5, period_s: 0.1 };
/// assert!(w.to_string().contains("scan 7"));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RecordingWarning {
    /// Scan `scan`'s time is not after the previous scan's.
    TimeNotIncreasing {
        /// Source name.
        source: String,
        /// Scan index (0-based, in reading order).
        scan: usize,
        /// Its time (s).
        time: f64,
        /// The previous scan's time (s).
        previous: f64,
    },
    /// More than the allowed multiple of the usual period between scan `scan - 1` and `scan`.
    TimeGap {
        /// Source name.
        source: String,
        /// Scan index after the gap.
        scan: usize,
        /// Time between the two scans (s).
        gap_s: f64,
        /// The usual period (median of the steps, s).
        period_s: f64,
    },
    /// The pose moved faster than a plausible speed between scan `scan - 1` and `scan`.
    PoseJump {
        /// Source name.
        source: String,
        /// Scan index after the jump.
        scan: usize,
        /// Distance moved (m).
        distance_m: f64,
        /// Time between the scans (s).
        dt_s: f64,
        /// The limit that was passed (m/s).
        max_speed_mps: f64,
    },
    /// The pose turned faster than a plausible rate between scan `scan - 1` and `scan`.
    PoseTurn {
        /// Source name.
        source: String,
        /// Scan index after the turn.
        scan: usize,
        /// Angle turned (rad).
        angle_rad: f64,
        /// Time between the scans (s).
        dt_s: f64,
        /// The limit that was passed (rad/s).
        max_turn_rate_rad_s: f64,
    },
    /// A scan's pose had to be taken from a pose farther in time than the tolerance
    /// (outside the pose track: the nearest end was used).
    PoseOutsideTrack {
        /// Source name.
        source: String,
        /// Scan index.
        scan: usize,
        /// Distance in time to the nearest pose (s).
        offset_s: f64,
    },
    /// A scan's stamp lies farther than the tolerance from the nearest pose
    /// sample (the pose was interpolated across a gap, or held at an end).
    PoseTimeResidual {
        /// Source name.
        source: String,
        /// Scan index.
        scan: usize,
        /// Time from the scan to the nearest pose sample (s).
        residual_s: f64,
        /// The tolerance (s).
        tolerance_s: f64,
    },
    /// A file holds more lines or rows than the scans use (the rest is ignored).
    UnusedEntries {
        /// Source name.
        source: String,
        /// The file.
        file: String,
        /// Entries in the file.
        entries: usize,
        /// Entries used.
        used: usize,
    },
    /// Something the reader assumed because the input did not say it.
    Assumed {
        /// Source name.
        source: String,
        /// What was assumed, in plain words.
        what: String,
    },
    /// A sub-folder of the recording was not read as a source (no
    /// `source.toml`: a renamed or missing file drops the whole source).
    SkippedFolder {
        /// The folder.
        folder: String,
        /// Why it was skipped, and what it holds.
        reason: String,
    },
    /// Several source folders give the same `name` in their `source.toml`.
    DuplicateSourceName {
        /// The name.
        name: String,
        /// The folders that give it.
        folders: Vec<String>,
    },
    /// `source.toml` names a sensor model this library does not know (nothing
    /// in the pipeline depends on it; the name is kept as written).
    UnknownSensor {
        /// Source name.
        source: String,
        /// The sensor name as written.
        sensor: String,
        /// The names known.
        known: Vec<String>,
    },
    /// Consecutive scans identical to the one before (a stalled driver repeats
    /// its last scan: the same object seen again counts twice).
    StalledScans {
        /// Source name.
        source: String,
        /// The first repeated scan (index in the source).
        first_scan: usize,
        /// How many scans in a row repeat scan `first_scan - 1`.
        repeats: usize,
    },
}

impl RecordingWarning {
    /// The source the warning is about (`None` for warnings about the
    /// recording folder as a whole: skipped folders, duplicate names).
    ///
    /// ```
    /// use cogrid_lidar::formats::checks::RecordingWarning;
    /// let w = RecordingWarning::Assumed { source: "car".into(), what: "a mount".into() };
    /// assert_eq!(w.source(), Some("car"));
    /// ```
    pub fn source(&self) -> Option<&str> {
        use RecordingWarning::*;
        match self {
            TimeNotIncreasing { source, .. }
            | TimeGap { source, .. }
            | PoseJump { source, .. }
            | PoseTurn { source, .. }
            | PoseOutsideTrack { source, .. }
            | PoseTimeResidual { source, .. }
            | UnusedEntries { source, .. }
            | Assumed { source, .. }
            | UnknownSensor { source, .. }
            | StalledScans { source, .. } => Some(source),
            SkippedFolder { .. } | DuplicateSourceName { .. } => None,
        }
    }
}

impl fmt::Display for RecordingWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use RecordingWarning::*;
        match self {
            TimeNotIncreasing {
                source,
                scan,
                time,
                previous,
            } => write!(
                f,
                "{source}: scan {scan} at t = {time:.6} s is not after the previous scan (t = {previous:.6} s)"
            ),
            TimeGap {
                source,
                scan,
                gap_s,
                period_s,
            } => write!(
                f,
                "{source}: {gap_s:.3} s gap before scan {scan} (usual period {period_s:.3} s)"
            ),
            PoseJump {
                source,
                scan,
                distance_m,
                dt_s,
                max_speed_mps,
            } => write!(
                f,
                "{source}: pose jumps {distance_m:.2} m in {dt_s:.3} s before scan {scan} (more than {max_speed_mps} m/s)"
            ),
            PoseTurn {
                source,
                scan,
                angle_rad,
                dt_s,
                max_turn_rate_rad_s,
            } => write!(
                f,
                "{source}: pose turns {:.1}° in {dt_s:.3} s before scan {scan} (more than {:.0}°/s)",
                angle_rad.to_degrees(),
                max_turn_rate_rad_s.to_degrees()
            ),
            PoseOutsideTrack {
                source,
                scan,
                offset_s,
            } => write!(
                f,
                "{source}: scan {scan} is {offset_s:.3} s outside the pose track; the nearest pose was used"
            ),
            PoseTimeResidual {
                source,
                scan,
                residual_s,
                tolerance_s,
            } => write!(
                f,
                "{source}: scan {scan} is {residual_s:.3} s from the nearest pose sample (tolerance {tolerance_s:.3} s)"
            ),
            UnusedEntries {
                source,
                file,
                entries,
                used,
            } => write!(f, "{source}: {file} has {entries} entries, {used} used"),
            Assumed { source, what } => write!(f, "{source}: assumed {what}"),
            SkippedFolder { folder, reason } => {
                write!(f, "folder {folder} skipped: {reason}")
            }
            DuplicateSourceName { name, folders } => write!(
                f,
                "source name {name:?} is given by {} folders ({}); rename all but one",
                folders.len(),
                folders.join(", ")
            ),
            UnknownSensor {
                source,
                sensor,
                known,
            } => write!(
                f,
                "{source}: unknown sensor {sensor:?} (known: {}); kept as written",
                known.join(", ")
            ),
            StalledScans {
                source,
                first_scan,
                repeats,
            } => write!(
                f,
                "{source}: {repeats} scan(s) from {first_scan} to {} repeat scan {} exactly (a stalled driver?); what they show counts again in every repeat",
                first_scan + repeats - 1,
                first_scan.saturating_sub(1)
            ),
        }
    }
}

/// Limits of the checks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CheckParams {
    /// Highest plausible speed (m/s); default 70 (252 km/h).
    pub max_speed_mps: f64,
    /// Highest plausible turn rate (rad/s); default π (180°/s).
    pub max_turn_rate_rad_s: f64,
    /// A step longer than this multiple of the median step is a gap; default 1.5.
    pub gap_factor: f64,
}

impl Default for CheckParams {
    fn default() -> Self {
        CheckParams {
            max_speed_mps: 70.0,
            max_turn_rate_rad_s: std::f64::consts::PI,
            gap_factor: 1.5,
        }
    }
}

/// Checks one source's scan times and poses (same length; extra entries of the
/// longer one are ignored): times out of order, gaps, jumps and turns beyond
/// `params`. Steps that do not go forward in time are only reported as out of
/// order (no speed can be computed over them).
///
/// ```
/// use cogrid_lidar::formats::checks::{check_poses_and_times, CheckParams, RecordingWarning};
/// use nalgebra::{Isometry3, Vector3};
/// let times = [0.0, 0.1, 0.2, 0.6, 0.5];
/// let poses: Vec<_> = [0.0, 1.0, 2.0, 3.0, 200.0]
///     .iter()
///     .map(|&x| Isometry3::translation(x, 0.0, 0.0))
///     .collect();
/// let w = check_poses_and_times("car", &times, &poses, &CheckParams::default());
/// assert!(matches!(w[0], RecordingWarning::TimeGap { scan: 3, .. }));
/// assert!(matches!(w[1], RecordingWarning::TimeNotIncreasing { scan: 4, .. }));
/// assert_eq!(w.len(), 2);
/// ```
pub fn check_poses_and_times(
    source: &str,
    times: &[f64],
    poses: &[Isometry3<f64>],
    params: &CheckParams,
) -> Vec<RecordingWarning> {
    let n = times.len().min(poses.len());
    let mut steps: Vec<f64> = times[..n]
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    steps.sort_by(f64::total_cmp);
    let period = steps.get(steps.len() / 2).copied();
    let mut out = Vec::new();
    for k in 1..n {
        let dt = times[k] - times[k - 1];
        if dt.is_nan() || dt <= 0.0 {
            out.push(RecordingWarning::TimeNotIncreasing {
                source: source.to_string(),
                scan: k,
                time: times[k],
                previous: times[k - 1],
            });
            continue;
        }
        if let Some(p) = period {
            if dt > params.gap_factor * p {
                out.push(RecordingWarning::TimeGap {
                    source: source.to_string(),
                    scan: k,
                    gap_s: dt,
                    period_s: p,
                });
            }
        }
        let d = (poses[k].translation.vector - poses[k - 1].translation.vector).norm();
        if d > params.max_speed_mps * dt {
            out.push(RecordingWarning::PoseJump {
                source: source.to_string(),
                scan: k,
                distance_m: d,
                dt_s: dt,
                max_speed_mps: params.max_speed_mps,
            });
        }
        let a = poses[k].rotation.angle_to(&poses[k - 1].rotation);
        if a > params.max_turn_rate_rad_s * dt {
            out.push(RecordingWarning::PoseTurn {
                source: source.to_string(),
                scan: k,
                angle_rad: a,
                dt_s: dt,
                max_turn_rate_rad_s: params.max_turn_rate_rad_s,
            });
        }
    }
    out
}

/// Runs of scans identical to the scan before them, from each scan's
/// [`PointCloud::digest`](crate::PointCloud::digest) in the source's order
/// (`None`: the scan was not read or is empty; it breaks a run and is never
/// part of one).
///
/// ```
/// use cogrid_lidar::formats::checks::{stalled_scans, RecordingWarning};
/// let d = [Some(1), Some(2), Some(2), Some(2), Some(3), None, None];
/// let w = stalled_scans("car", &d);
/// assert_eq!(w, vec![RecordingWarning::StalledScans { source: "car".into(), first_scan: 2, repeats: 2 }]);
/// ```
pub fn stalled_scans(source: &str, digests: &[Option<u64>]) -> Vec<RecordingWarning> {
    let mut out = Vec::new();
    let mut k = 1;
    while k < digests.len() {
        let prev = digests[k - 1];
        if prev.is_some() && digests[k] == prev {
            let first = k;
            while k < digests.len() && digests[k] == prev {
                k += 1;
            }
            out.push(RecordingWarning::StalledScans {
                source: source.to_string(),
                first_scan: first,
                repeats: k - first,
            });
        } else {
            k += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn jumps_turns_and_clean_tracks() {
        let p = |x: f64, yaw: f64| Isometry3::new(Vector3::new(x, 0.0, 0.0), Vector3::z() * yaw);
        let times = [0.0, 0.1, 0.2, 0.3];
        let clean = [p(0.0, 0.0), p(1.0, 0.01), p(2.0, 0.02), p(3.0, 0.03)];
        assert!(check_poses_and_times("a", &times, &clean, &CheckParams::default()).is_empty());
        let bad = [p(0.0, 0.0), p(10.0, 0.0), p(11.0, 1.0), p(12.0, 1.0)];
        let w = check_poses_and_times("a", &times, &bad, &CheckParams::default());
        assert!(
            matches!(w[0], RecordingWarning::PoseJump { scan: 1, .. }),
            "{w:?}"
        );
        assert!(
            matches!(w[1], RecordingWarning::PoseTurn { scan: 2, .. }),
            "{w:?}"
        );
        assert_eq!(w.len(), 2);
        let json = serde_json::to_string(&w[0]).unwrap();
        assert!(json.contains("\"kind\":\"pose_jump\""), "{json}");
        // Nothing to compare: no warning, no panic.
        assert!(check_poses_and_times("a", &[], &[], &CheckParams::default()).is_empty());
        assert!(
            check_poses_and_times("a", &[f64::NAN, 0.0], &clean, &CheckParams::default())
                .iter()
                .all(|w| matches!(w, RecordingWarning::TimeNotIncreasing { .. }))
        );
    }
}
