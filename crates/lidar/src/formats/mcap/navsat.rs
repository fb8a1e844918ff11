//! `sensor_msgs/msg/NavSatFix` and WGS84 → local ENU.
//!
//! A fix (latitude, longitude in degrees, altitude in metres above the WGS84
//! ellipsoid) becomes a point in a local east-north-up frame (metres,
//! right-handed) tangent to the ellipsoid at an origin: the first valid fix
//! of the bag unless one is given, shared by every vehicle of the bag so that
//! their poses share a frame. The conversion is exact (through ECEF), not a
//! flat-earth approximation. A fix gives no orientation: the reader takes the
//! heading from the direction of travel (see [`super`]).

use super::cdr::{Cdr, CdrError};
use super::read_header;
use super::tf::strip;

/// WGS84 semi-major axis (m).
const A: f64 = 6_378_137.0;
/// WGS84 flattening.
const F: f64 = 1.0 / 298.257_223_563;

/// The origin of a local ENU frame, in WGS84.
///
/// ```
/// use cogrid_lidar::formats::mcap::EnuOrigin;
/// let o = EnuOrigin { lat_deg: 49.0, lon_deg: 8.4, alt_m: 110.0 };
/// // One arc-second north is about 30.9 m.
/// let [e, n, u] = o.to_enu(49.0 + 1.0 / 3600.0, 8.4, 110.0);
/// assert!(e.abs() < 1e-6 && (n - 30.9).abs() < 0.1 && u.abs() < 1e-3);
/// let [lat, lon, alt] = o.to_wgs84([e, n, u]);
/// assert!((lat - (49.0 + 1.0 / 3600.0)).abs() < 1e-11 && (lon - 8.4).abs() < 1e-11);
/// # let _ = alt;
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnuOrigin {
    /// Latitude (degrees, north positive).
    pub lat_deg: f64,
    /// Longitude (degrees, east positive).
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid (m).
    pub alt_m: f64,
}

fn ecef(lat_deg: f64, lon_deg: f64, alt: f64) -> [f64; 3] {
    let e2 = F * (2.0 - F);
    let (sl, cl) = lat_deg.to_radians().sin_cos();
    let (so, co) = lon_deg.to_radians().sin_cos();
    let n = A / (1.0 - e2 * sl * sl).sqrt();
    [
        (n + alt) * cl * co,
        (n + alt) * cl * so,
        (n * (1.0 - e2) + alt) * sl,
    ]
}

/// ECEF → (lat°, lon°, alt m), by Bowring's start and Newton steps on the latitude.
fn geodetic(p: [f64; 3]) -> [f64; 3] {
    let e2 = F * (2.0 - F);
    let lon = p[1].atan2(p[0]);
    let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let mut lat = p[2].atan2(r * (1.0 - e2));
    let mut alt = 0.0;
    for _ in 0..6 {
        let s = lat.sin();
        let n = A / (1.0 - e2 * s * s).sqrt();
        alt = if lat.cos().abs() > 1e-9 {
            r / lat.cos() - n
        } else {
            p[2].abs() - n * (1.0 - e2)
        };
        lat = p[2].atan2(r * (1.0 - e2 * n / (n + alt)));
    }
    [lat.to_degrees(), lon.to_degrees(), alt]
}

impl EnuOrigin {
    fn basis(&self) -> ([f64; 3], [[f64; 3]; 3]) {
        let (sl, cl) = self.lat_deg.to_radians().sin_cos();
        let (so, co) = self.lon_deg.to_radians().sin_cos();
        let east = [-so, co, 0.0];
        let north = [-sl * co, -sl * so, cl];
        let up = [cl * co, cl * so, sl];
        (
            ecef(self.lat_deg, self.lon_deg, self.alt_m),
            [east, north, up],
        )
    }

    /// A WGS84 position → `[east, north, up]` (m) about this origin.
    pub fn to_enu(&self, lat_deg: f64, lon_deg: f64, alt_m: f64) -> [f64; 3] {
        let (o, b) = self.basis();
        let p = ecef(lat_deg, lon_deg, alt_m);
        let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        b.map(|axis| axis[0] * d[0] + axis[1] * d[1] + axis[2] * d[2])
    }

    /// `[east, north, up]` (m) about this origin → `[lat°, lon°, alt m]`.
    pub fn to_wgs84(&self, enu: [f64; 3]) -> [f64; 3] {
        let (o, [e, n, u]) = self.basis();
        let p: [f64; 3] =
            std::array::from_fn(|i| o[i] + e[i] * enu[0] + n[i] * enu[1] + u[i] * enu[2]);
        geodetic(p)
    }
}

/// A fix as read.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fix {
    pub stamp_ns: i64,
    pub frame: String,
    /// −1 = no fix.
    pub status: i8,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub alt_m: f64,
}

/// Parses a NavSatFix.
pub(crate) fn parse(msg: &[u8]) -> Result<Fix, CdrError> {
    let mut r = Cdr::new(msg)?;
    let h = read_header(&mut r)?;
    let status = r.i8("status.status")?;
    let _service = r.u16("status.service")?;
    let [lat_deg, lon_deg, alt_m] = r.f64s::<3>("latitude, longitude, altitude")?;
    Ok(Fix {
        stamp_ns: h.stamp_ns,
        frame: strip(h.frame_id).to_string(),
        status,
        lat_deg,
        lon_deg,
        alt_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// WGS84 → ENU → WGS84 returns the position (within 1e-9° and 1 mm)
        /// anywhere short of the poles, up to 20 km from the origin.
        #[test]
        fn wgs84_enu_round_trip(
            lat in -85.0f64..85.0, lon in -180.0f64..180.0, alt in -100.0f64..3000.0,
            de in -20_000.0f64..20_000.0, dn in -20_000.0f64..20_000.0, du in -200.0f64..200.0,
        ) {
            let o = EnuOrigin { lat_deg: lat, lon_deg: lon, alt_m: alt };
            let [la, lo, al] = o.to_wgs84([de, dn, du]);
            let back = o.to_enu(la, lo, al);
            prop_assert!((back[0] - de).abs() < 1e-3 && (back[1] - dn).abs() < 1e-3 && (back[2] - du).abs() < 1e-3,
                "{back:?} vs {:?}", [de, dn, du]);
            let [la2, lo2, al2] = o.to_wgs84(o.to_enu(la, lo, al));
            prop_assert!((la2 - la).abs() < 1e-9 && (lo2 - lo).abs() < 1e-9 && (al2 - al).abs() < 1e-3);
            // The origin maps to zero.
            let z = o.to_enu(lat, lon, alt);
            prop_assert!(z.iter().all(|v| v.abs() < 1e-6), "{z:?}");
        }
    }

    #[test]
    fn east_is_east() {
        // At the equator, 0.001° of longitude east is 111.32 m east.
        let o = EnuOrigin {
            lat_deg: 0.0,
            lon_deg: 0.0,
            alt_m: 0.0,
        };
        let [e, n, u] = o.to_enu(0.0, 0.001, 0.0);
        assert!(
            (e - 111.319_49).abs() < 1e-3 && n.abs() < 1e-9 && u.abs() < 1e-2,
            "{e} {n} {u}"
        );
    }
}
