//! A scan's output written in place: the clouds get room for every ray up
//! front, each chunk of azimuth columns fills its own slice of them (in
//! parallel), and the gaps left by rays without a point are closed afterwards.
//!
//! Against chunks returning their own clouds that are then joined, this skips
//! an allocation per chunk and a copy of every point into fresh pages (page
//! faults were a fifth of a frame's time).

use glam::Vec3;

use cogrid_lidar::PointCloud;

/// One chunk's slice of a scan's buffers: room for each of its rays.
pub(crate) struct ChunkOut<'a> {
    pub xyz: &'a mut [Vec3],
    pub intensity: &'a mut [f32],
    pub ring: &'a mut [u16],
    pub label: &'a mut [u16],
    pub instance: &'a mut [u16],
}

impl ChunkOut<'_> {
    /// Writes point `k` of the chunk.
    #[inline]
    pub(crate) fn set(
        &mut self,
        k: usize,
        xyz: Vec3,
        intensity: f32,
        ring: u16,
        label: u16,
        instance: u16,
    ) {
        self.xyz[k] = xyz;
        self.intensity[k] = intensity;
        self.ring[k] = ring;
        self.label[k] = label;
        self.instance[k] = instance;
    }
}

/// A cloud of `n` zeroed points in the fields a scan fills.
pub(crate) fn zeroed(n: usize) -> PointCloud {
    PointCloud {
        xyz: vec![Vec3::ZERO; n],
        intensity: vec![0.0; n],
        ring: vec![0; n],
        label: vec![0; n],
        instance: vec![0; n],
        ..Default::default()
    }
}

/// Splits `cloud` (from [`zeroed`]) into consecutive slices of `per_chunk` points
/// (the last may be shorter).
pub(crate) fn split(cloud: &mut PointCloud, per_chunk: usize) -> Vec<ChunkOut<'_>> {
    let per_chunk = per_chunk.max(1);
    cloud
        .xyz
        .chunks_mut(per_chunk)
        .zip(cloud.intensity.chunks_mut(per_chunk))
        .zip(cloud.ring.chunks_mut(per_chunk))
        .zip(cloud.label.chunks_mut(per_chunk))
        .zip(cloud.instance.chunks_mut(per_chunk))
        .map(|((((xyz, intensity), ring), label), instance)| ChunkOut {
            xyz,
            intensity,
            ring,
            label,
            instance,
        })
        .collect()
}

/// Keeps the first `filled[c]` points of each slice `c` of `per_chunk` points, in order.
pub(crate) fn compact(cloud: &mut PointCloud, per_chunk: usize, filled: &[usize]) {
    fn close<T: Copy>(v: &mut Vec<T>, per_chunk: usize, filled: &[usize]) {
        let mut end = 0;
        for (c, &n) in filled.iter().enumerate() {
            let start = c * per_chunk;
            if start != end {
                v.copy_within(start..start + n, end);
            }
            end += n;
        }
        v.truncate(end);
    }
    close(&mut cloud.xyz, per_chunk, filled);
    close(&mut cloud.intensity, per_chunk, filled);
    close(&mut cloud.ring, per_chunk, filled);
    close(&mut cloud.label, per_chunk, filled);
    close(&mut cloud.instance, per_chunk, filled);
}
