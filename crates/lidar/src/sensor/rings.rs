//! Ring (beam index) recovery when a file stores none: from each point's elevation
//! (nearest beam of a table) or from the scan order of files written ring after ring
//! (KITTI's HDL-64E scans: a new ring starts where the azimuth wraps around).

use crate::PointCloud;

/// Why rings could not be recovered from scan order.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RingError {
    /// The scan order showed a different number of rings than the sensor has beams.
    #[error("scan order shows {found} rings, expected {expected}")]
    CountMismatch {
        /// Rings found (azimuth wrap-arounds + 1).
        found: usize,
        /// Beams of the sensor.
        expected: usize,
    },
    /// An organised scan whose length is not a multiple of its beam count.
    #[error("{len} points do not fill whole columns of {beams} beams")]
    NotOrganised {
        /// Points in the scan.
        len: usize,
        /// Beams per column.
        beams: usize,
    },
}

/// Index of the table entry nearest to `elevation_deg` (table ascending).
/// NaN maps to ring 0.
pub(crate) fn nearest_beam(table: &[f32], elevation_deg: f32) -> u16 {
    if table.is_empty() || elevation_deg.is_nan() {
        return 0;
    }
    let i = table.partition_point(|&e| e < elevation_deg);
    let k = if i == 0 {
        0
    } else if i >= table.len() {
        table.len() - 1
    } else if elevation_deg - table[i - 1] <= table[i] - elevation_deg {
        i - 1
    } else {
        i
    };
    k as u16
}

/// Rings from each point's elevation, `atan2(z, hypot(x, y))`, as the nearest
/// beam of `table` (degrees, ascending; for example
/// [`SensorModel::elevation_table`](crate::SensorModel::elevation_table)).
///
/// Good for sensors whose beams leave from (nearly) one centre and whose table
/// matches the unit; points at the origin get ring 0.
///
/// ```
/// use cogrid_lidar::{sensor::rings_from_elevation, PointCloud, SensorModel};
/// use glam::Vec3;
/// let mut c = PointCloud::default();
/// let e = 1.0_f32.to_radians(); // 1° up, 10 m away
/// c.push(Vec3::new(10.0 * e.cos(), 0.0, 10.0 * e.sin()), 0.0);
/// let rings = rings_from_elevation(&c, SensorModel::Vlp16.elevation_table());
/// assert_eq!(rings, vec![8]); // VLP-16 beam at +1°
/// ```
pub fn rings_from_elevation(cloud: &PointCloud, table: &[f32]) -> Vec<u16> {
    cloud
        .xyz
        .iter()
        .map(|p| {
            let el = p.z.atan2((p.x * p.x + p.y * p.y).sqrt()).to_degrees();
            nearest_beam(table, el)
        })
        .collect()
}

/// Rings from scan order, for files written one ring after another with the
/// azimuth sweeping the same way each time (KITTI's `.bin`): a new ring starts
/// where the azimuth, measured in `[0°, 360°)` along the sweep, drops by more
/// than half a turn after the ring has covered at least half a turn (so jitter
/// around the seam does not split a ring).
///
/// `first_is_top`: the file's first ring is the highest beam (KITTI: yes). The
/// result follows the crate's convention, ring 0 = lowest beam.
///
/// # Errors
///
/// [`RingError`](crate::sensor::RingError) if the number of rings found differs from `beams`.
pub fn rings_from_scan_order(
    cloud: &PointCloud,
    beams: usize,
    first_is_top: bool,
) -> Result<Vec<u16>, RingError> {
    let n = cloud.len();
    let mut file_ring = Vec::with_capacity(n);
    let mut ring = 0usize;
    let mut prev = f32::NAN;
    let mut covered = 0.0f32;
    for p in &cloud.xyz {
        let mut az = p.y.atan2(p.x).to_degrees();
        if az < 0.0 {
            az += 360.0;
        }
        if !prev.is_nan() {
            if prev - az > 180.0 && covered > 180.0 {
                ring += 1;
                covered = 0.0;
            } else {
                // Net progress along the sweep, steps wrapped into (-180°, 180°].
                let mut step = az - prev;
                if step > 180.0 {
                    step -= 360.0;
                } else if step <= -180.0 {
                    step += 360.0;
                }
                covered += step;
            }
        }
        prev = az;
        file_ring.push(ring);
    }
    let found = if n == 0 { 0 } else { ring + 1 };
    if found != beams {
        return Err(RingError::CountMismatch {
            found,
            expected: beams,
        });
    }
    Ok(file_ring
        .into_iter()
        .map(|k| if first_is_top { beams - 1 - k } else { k } as u16)
        .collect())
}

/// Rings of an organised scan (every column holds one return per beam, invalid
/// returns kept as placeholders), from the point index alone.
///
/// `column_major`: points are stored column after column (RELLIS-3D's Ouster
/// scans: index = column × beams + beam); otherwise row after row (index =
/// beam × columns + column). `first_is_top`: beam 0 of the file is the highest.
///
/// # Errors
///
/// [`RingError`](crate::sensor::RingError) if `len` is not a multiple of `beams`.
///
/// # Examples
///
/// ```
/// use cogrid_lidar::sensor::rings_from_organised;
/// let r = rings_from_organised(6, 3, true, true).unwrap();
/// assert_eq!(r, vec![2, 1, 0, 2, 1, 0]);
/// ```
pub fn rings_from_organised(
    len: usize,
    beams: usize,
    column_major: bool,
    first_is_top: bool,
) -> Result<Vec<u16>, RingError> {
    if beams == 0 || !len.is_multiple_of(beams) {
        return Err(RingError::NotOrganised { len, beams });
    }
    let columns = len / beams;
    Ok((0..len)
        .map(|i| {
            let b = if column_major { i % beams } else { i / columns };
            (if first_is_top { beams - 1 - b } else { b }) as u16
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A synthetic scan written ring after ring, top ring first, starting at azimuth 0.
    fn synthetic(beams: usize, per_ring: usize) -> PointCloud {
        let mut c = PointCloud::default();
        for k in 0..beams {
            let el = (2.0 - k as f32 * 0.4).to_radians();
            for j in 0..per_ring {
                let az = (j as f32 + 0.5) / per_ring as f32 * std::f32::consts::TAU;
                let r = 20.0;
                c.push(
                    Vec3::new(
                        r * el.cos() * az.cos(),
                        r * el.cos() * az.sin(),
                        r * el.sin(),
                    ),
                    0.0,
                );
            }
        }
        c
    }

    #[test]
    fn scan_order_recovers_synthetic_rings() {
        let c = synthetic(8, 100);
        let rings = rings_from_scan_order(&c, 8, true).unwrap();
        for (i, &r) in rings.iter().enumerate() {
            assert_eq!(r as usize, 7 - i / 100);
        }
        let rings = rings_from_scan_order(&c, 8, false).unwrap();
        assert_eq!(rings[0], 0);
        assert_eq!(rings[799], 7);
    }

    #[test]
    fn scan_order_reports_wrong_count() {
        let c = synthetic(8, 100);
        assert_eq!(
            rings_from_scan_order(&c, 64, true),
            Err(RingError::CountMismatch {
                found: 8,
                expected: 64
            })
        );
        assert!(rings_from_scan_order(&PointCloud::default(), 0, true).is_ok());
        assert_eq!(
            rings_from_organised(10, 3, true, true),
            Err(RingError::NotOrganised { len: 10, beams: 3 })
        );
        assert_eq!(
            rings_from_organised(6, 2, false, false).unwrap(),
            vec![0, 0, 0, 1, 1, 1]
        );
    }

    #[test]
    fn seam_jitter_does_not_split_rings() {
        let mut c = synthetic(2, 50);
        // A point just before the seam after one just past it, early in ring 0.
        c.xyz.insert(1, Vec3::new(20.0, -0.01, 0.0));
        c.intensity.push(0.0);
        let rings = rings_from_scan_order(&c, 2, true).unwrap();
        assert_eq!(rings.iter().filter(|&&r| r == 1).count(), 51);
    }
}
