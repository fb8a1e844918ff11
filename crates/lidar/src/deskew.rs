//! Motion compensation ("deskew"): a rotating LiDAR measures its points over a
//! sweep while the vehicle moves; each point is moved to the scan's reference
//! time by the pose interpolated at its own time (translation linearly,
//! rotation by slerp).
//!
//! A point `p` measured at time `t` in the sensor frame becomes
//! `T(t_ref)⁻¹ · T(t) · p`, where `T(t)` is the sensor → world pose at `t`.

use nalgebra::Isometry3;

use crate::PointCloud;

/// Poses at increasing times, interpolated in between.
///
/// ```
/// use cogrid_lidar::deskew::PoseTrack;
/// use nalgebra::Isometry3;
/// let track = PoseTrack::new(
///     vec![0.0, 1.0],
///     vec![Isometry3::identity(), Isometry3::translation(2.0, 0.0, 0.0)],
/// ).unwrap();
/// let (p, outside) = track.at(0.25);
/// assert!((p.translation.x - 0.5).abs() < 1e-12 && outside == 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PoseTrack {
    times: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
}

impl PoseTrack {
    /// A track from times (s, strictly increasing, finite) and poses of the same
    /// length.
    ///
    /// # Errors
    ///
    /// What is wrong, as text (the caller names the file): lengths that differ, no
    /// pose, a time that is not finite or not after the one before.
    pub fn new(times: Vec<f64>, poses: Vec<Isometry3<f64>>) -> Result<Self, String> {
        if times.len() != poses.len() {
            return Err(format!("{} times but {} poses", times.len(), poses.len()));
        }
        if times.is_empty() {
            return Err("no pose".into());
        }
        if let Some(i) = times.iter().position(|t| !t.is_finite()) {
            return Err(format!("row {i}: time is not finite"));
        }
        if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "row {}: time {} is not after the previous row's {}",
                i + 1,
                times[i + 1],
                times[i]
            ));
        }
        Ok(PoseTrack { times, poses })
    }

    /// Times of the poses (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The poses.
    pub fn poses(&self) -> &[Isometry3<f64>] {
        &self.poses
    }

    /// The pose at `t`, and how far (s) `t` lies outside the track (0 inside;
    /// outside, the nearest end pose is returned).
    pub fn at(&self, t: f64) -> (Isometry3<f64>, f64) {
        let (first, last) = (self.times[0], self.times[self.times.len() - 1]);
        if t <= first {
            return (self.poses[0], first - t);
        }
        if t >= last {
            return (self.poses[self.poses.len() - 1], t - last);
        }
        let j = self.times.partition_point(|&x| x <= t);
        let (t0, t1) = (self.times[j - 1], self.times[j]);
        let s = (t - t0) / (t1 - t0);
        let (a, b) = (&self.poses[j - 1], &self.poses[j]);
        (a.lerp_slerp(b, s), 0.0)
    }
}

/// What a deskew did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct DeskewStats {
    /// Points moved.
    pub points: usize,
    /// Mean displacement (m).
    pub mean_m: f64,
    /// Largest displacement (m).
    pub max_m: f64,
    /// Points whose time fell outside the pose track (the nearest end pose was used).
    pub outside_track: usize,
}

/// Moves every point of `cloud` to the reference time `t_ref` (s). A point's
/// time is `t_ref + cloud.time[i]` (`cloud.time` holds offsets from the
/// reference, as AV2's `offset_ns`); `sensor_to_track` is the fixed sensor pose
/// in the frame the track's poses are given for (identity when the track is the
/// sensor's own). A cloud without per-point times is left as is (0 points moved).
///
/// ```
/// use cogrid_lidar::deskew::{deskew, PoseTrack};
/// use cogrid_lidar::PointCloud;
/// use nalgebra::Isometry3;
/// // Driving +x at 10 m/s: a point seen 0.1 s after the reference, 5 m ahead,
/// // was 6 m ahead of where the sensor stood at the reference time.
/// let track = PoseTrack::new(
///     vec![0.0, 1.0],
///     vec![Isometry3::identity(), Isometry3::translation(10.0, 0.0, 0.0)],
/// ).unwrap();
/// let mut c = PointCloud::default();
/// c.push(glam::Vec3::new(5.0, 0.0, 0.0), 0.0);
/// c.time = vec![0.1];
/// let s = deskew(&mut c, 0.0, &track, &Isometry3::identity());
/// assert!((c.xyz[0].x - 6.0).abs() < 1e-5 && (s.max_m - 1.0).abs() < 1e-5);
/// ```
pub fn deskew(
    cloud: &mut PointCloud,
    t_ref: f64,
    track: &PoseTrack,
    sensor_to_track: &Isometry3<f64>,
) -> DeskewStats {
    let mut stats = DeskewStats::default();
    if cloud.time.len() != cloud.len() || cloud.is_empty() {
        return stats;
    }
    let (ref_pose, _) = track.at(t_ref);
    let ref_inv = (ref_pose * sensor_to_track).inverse();
    let mut sum = 0.0;
    // Points share their times in runs (one firing of all beams): reuse the transform.
    let mut cached: Option<(f32, Isometry3<f64>)> = None;
    for (p, &dt) in cloud.xyz.iter_mut().zip(&cloud.time) {
        let m = match cached {
            Some((t, m)) if t == dt => m,
            _ => {
                let (pose, outside) = track.at(t_ref + dt as f64);
                if outside > 0.0 {
                    stats.outside_track += 1;
                }
                let m = ref_inv * pose * sensor_to_track;
                cached = Some((dt, m));
                m
            }
        };
        let q = m * nalgebra::Point3::new(p.x as f64, p.y as f64, p.z as f64);
        let moved = glam::Vec3::new(q.x as f32, q.y as f32, q.z as f32);
        let d = (moved - *p).length() as f64;
        sum += d;
        stats.max_m = stats.max_m.max(d);
        *p = moved;
    }
    stats.points = cloud.len();
    stats.mean_m = sum / cloud.len() as f64;
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn rotation_and_bad_tracks() {
        // Turning at 1 rad/s about z: a point 10 m ahead seen 0.1 s later is
        // rotated by 0.1 rad into the reference frame.
        let track = PoseTrack::new(
            vec![0.0, 1.0],
            vec![
                Isometry3::identity(),
                Isometry3::new(Vector3::zeros(), Vector3::z()),
            ],
        )
        .unwrap();
        let mut c = PointCloud::default();
        c.push(glam::Vec3::new(10.0, 0.0, 0.0), 0.0);
        c.push(glam::Vec3::new(10.0, 0.0, 0.0), 0.0);
        c.time = vec![0.1, 2.0];
        let s = deskew(&mut c, 0.0, &track, &Isometry3::identity());
        assert!(
            (c.xyz[0].y - 10.0 * 0.1f32.sin()).abs() < 1e-4,
            "{:?}",
            c.xyz
        );
        assert_eq!(s.outside_track, 1);
        assert!(PoseTrack::new(vec![0.0, 0.0], vec![Isometry3::identity(); 2]).is_err());
        assert!(PoseTrack::new(vec![], vec![]).is_err());
        assert!(PoseTrack::new(vec![f64::NAN], vec![Isometry3::identity()]).is_err());
        // No times: untouched.
        let mut c = PointCloud::default();
        c.push(glam::Vec3::X, 0.0);
        assert_eq!(
            deskew(&mut c, 0.0, &track, &Isometry3::identity()).points,
            0
        );
    }
}
