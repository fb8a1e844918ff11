//! The point cloud type: structure of arrays, sensor frame, metres.

use glam::Vec3;

/// A LiDAR scan in its sensor frame (metres, x forward, y left, z up).
///
/// Structure of arrays, so per-point passes touch only the fields they need.
/// Optional fields are either empty or exactly `len()` long.
///
/// ```
/// use cogrid_lidar::PointCloud;
/// use glam::Vec3;
/// let mut c = PointCloud::default();
/// c.push(Vec3::new(1.0, 0.0, -1.7), 0.5);
/// assert_eq!(c.len(), 1);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Positions (m, sensor frame).
    pub xyz: Vec<Vec3>,
    /// Intensity or reflectance, as the file gives it.
    pub intensity: Vec<f32>,
    /// Beam index (0 = lowest beam), when known.
    pub ring: Vec<u16>,
    /// Time offset within the sweep (s), when known.
    pub time: Vec<f32>,
    /// SemanticKITTI class id, when known.
    pub label: Vec<u16>,
    /// Instance id, when known.
    pub instance: Vec<u16>,
}

impl PointCloud {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.xyz.len()
    }

    /// `true` if the scan has no point.
    pub fn is_empty(&self) -> bool {
        self.xyz.is_empty()
    }

    /// Appends a point with its intensity (optional fields untouched).
    pub fn push(&mut self, p: Vec3, intensity: f32) {
        self.xyz.push(p);
        self.intensity.push(intensity);
    }

    /// A 64-bit digest of the positions and intensities, in order: equal for
    /// identical scans, different (but for a 2⁻⁶⁴ chance) otherwise. Finds a
    /// scan repeated by a stalled driver without keeping the scan.
    ///
    /// ```
    /// use cogrid_lidar::PointCloud;
    /// use glam::Vec3;
    /// let mut a = PointCloud::default();
    /// a.push(Vec3::new(1.0, 2.0, 3.0), 0.5);
    /// let mut b = a.clone();
    /// assert_eq!(a.digest(), b.digest());
    /// b.xyz[0].z = 3.001;
    /// assert_ne!(a.digest(), b.digest());
    /// ```
    pub fn digest(&self) -> u64 {
        // A multiply–rotate mix (wyhash-like constants) over the raw bits, in
        // four independent lanes (two points' coordinates give three words,
        // two intensities one) so the multiplies overlap instead of waiting
        // on one another; the lanes are folded at the end.
        const K: u64 = 0x9E37_79B9_7F4A_7C15;
        let seed = (self.len() as u64).wrapping_mul(K) ^ 0xA076_1D64_78BD_642F;
        let mix = |h: u64, v: u64| (h ^ v).wrapping_mul(K).rotate_left(29);
        let word = |lo: f32, hi: f32| u64::from(lo.to_bits()) | (u64::from(hi.to_bits()) << 32);
        let mut h = [seed, seed ^ 1, seed ^ 2, seed ^ 3];
        let pairs = self.xyz.chunks_exact(2);
        let last = pairs.remainder().first().copied();
        for p in pairs {
            h[0] = mix(h[0], word(p[0].x, p[0].y));
            h[1] = mix(h[1], word(p[0].z, p[1].x));
            h[2] = mix(h[2], word(p[1].y, p[1].z));
        }
        if let Some(p) = last {
            h[0] = mix(h[0], word(p.x, p.y));
            h[1] = mix(h[1], u64::from(p.z.to_bits()));
        }
        let pairs = self.intensity.chunks_exact(2);
        let last = pairs.remainder().first().copied();
        for i in pairs {
            h[3] = mix(h[3], word(i[0], i[1]));
        }
        if let Some(i) = last {
            h[3] = mix(h[3], u64::from(i.to_bits()));
        }
        let h = h.iter().fold(seed, |acc, &l| mix(acc, l));
        h ^ (h >> 31)
    }

    /// `true` if per-point semantic labels are present.
    pub fn has_labels(&self) -> bool {
        !self.label.is_empty() && self.label.len() == self.len()
    }

    /// Keeps the points where `keep[i]` is true, in every per-point field that is
    /// present; returns how many were removed.
    ///
    /// # Errors
    ///
    /// `Err(len)` with `keep`'s length if it does not have one entry per point (the
    /// cloud is then unchanged).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_lidar::PointCloud;
    /// use glam::Vec3;
    /// let mut c = PointCloud::default();
    /// c.push(Vec3::ZERO, 0.0);
    /// c.push(Vec3::X, 1.0);
    /// let origin: Vec<bool> = c.xyz.iter().map(|p| *p != Vec3::ZERO).collect();
    /// assert_eq!(c.retain_mask(&origin), Ok(1));
    /// assert_eq!(c.intensity, vec![1.0]);
    /// ```
    pub fn retain_mask(&mut self, keep: &[bool]) -> Result<usize, usize> {
        let n = self.len();
        if keep.len() != n {
            return Err(keep.len());
        }
        fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            if v.len() == keep.len() {
                let mut k = keep.iter();
                v.retain(|_| *k.next().unwrap_or(&false));
            }
        }
        filter(&mut self.xyz, keep);
        filter(&mut self.intensity, keep);
        filter(&mut self.ring, keep);
        filter(&mut self.time, keep);
        filter(&mut self.label, keep);
        filter(&mut self.instance, keep);
        Ok(n - self.len())
    }

    /// `true` if per-point rings are present.
    pub fn has_rings(&self) -> bool {
        !self.ring.is_empty() && self.ring.len() == self.len()
    }
}
