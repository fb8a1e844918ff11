//! Free space along the rays: the polar approximation and the per-return
//! reference, both by 2-D lattice traversal.
//!
//! **Reference** ([`FreeSpaceMode::PerPoint`](crate::observe::FreeSpaceMode)):
//! every ray-giving return (ground, in-band obstacle, or below-band point)
//! traces its 2-D segment from `min_range` along the ray to the return, and
//! every cell it crosses before the return's own cell gets free evidence.
//! A dense scan (124 k returns × hundreds of cells) makes that slow.
//!
//! **Polar approximation** ([`FreeSpaceMode::Polar`](super::FreeSpaceMode::Polar), the default): the
//! returns are binned by azimuth (`B` equal bins around the sensor); per bin,
//! one return's segment is traced, with the very same start, end and
//! traversal as the reference: the bin's *nearest in-band obstacle* return if
//! it has one, else its *farthest* ray-giving return (ground or below-band).
//! Free space stops at the first obstacle of its azimuth: a beam that passes
//! over a parked car and lands on the ground behind it says nothing about the
//! car's cells inside the height band, and a 2-D traversal cannot tell the
//! heights apart (the ground return itself still gives its own cell F). So:
//!
//! * the polar free set is a **subset** of the reference free set (it traces
//!   some of the reference's rays, exactly) — it never invents free space, and
//!   hits are identical in both modes;
//! * what it misses are (a) cells beyond a bin's first obstacle that the
//!   reference marks free along rays passing over the obstacle — on purpose,
//!   see above — and (b) cells crossed only by a nearer return's ray of a bin
//!   and by no bin's traced ray. Rays of one bin fan out by at most
//!   `range · 2π/B`; with the default `B = ⌈2π · max_range / r⌉` that is at most
//!   one cell at full reach, so (b) is confined to the one-cell fringe of the
//!   traced rays. The tests bound the loss on real KITTI scans and check
//!   equality where each bin holds one return.
//!
//! Cost: one traversal per bin (≤ `B`, a few thousand) instead of one per return.

use std::f32::consts::PI;

/// The traced return of each azimuth bin (the one with the largest key: see
/// the module doc and the caller's key), as its offset from the sensor
/// (window-local cell units).
pub(crate) struct PolarBins {
    bins: Vec<BinRay>,
    scale: f32,
}

#[derive(Clone, Copy)]
pub(crate) struct BinRay {
    /// Rank of the return (largest is traced); 0 = empty bin. Ground and
    /// below-band returns: squared range clipped at the reach (cell units²);
    /// in-band obstacles: `2·reach² + 1 − range²`, above every ground key, the
    /// nearer obstacle the larger.
    pub key: f32,
    /// Offset of the return from the sensor, x (cell units).
    pub dx: f32,
    /// Offset of the return from the sensor, y (cell units).
    pub dy: f32,
}

impl PolarBins {
    pub(crate) fn new(n: usize) -> Self {
        let n = n.max(1);
        PolarBins {
            bins: vec![
                BinRay {
                    key: 0.0,
                    dx: 0.0,
                    dy: 0.0
                };
                n
            ],
            scale: n as f32 / (2.0 * PI),
        }
    }

    /// Offers every `[dx, dy, key]` in turn (each bin keeps the largest `key`, its squared range clipped at the reach), in a
    /// loop of its own (the point pass stays short; this one has no
    /// unpredictable branch).
    #[inline(never)]
    pub(crate) fn offer_all(&mut self, rays: &[[f32; 3]]) {
        let last = self.bins.len() as i32 - 1;
        for &[dx, dy, key] in rays {
            let a = fast_atan2(dy, dx) + PI;
            let b = ((a * self.scale) as i32).clamp(0, last) as usize;
            let slot = &mut self.bins[b];
            // Branch-free keep-the-farther: which return of a bin is farther
            // is unpredictable, and a mispredicted branch costs more than the
            // blend of three words.
            let mask = 0u32.wrapping_sub((key > slot.key) as u32);
            let blend = |new: f32, old: f32| {
                f32::from_bits((new.to_bits() & mask) | (old.to_bits() & !mask))
            };
            *slot = BinRay {
                key: blend(key, slot.key),
                dx: blend(dx, slot.dx),
                dy: blend(dy, slot.dy),
            };
        }
    }

    /// The non-empty bins' rays.
    pub(crate) fn rays(&self) -> impl Iterator<Item = &BinRay> {
        self.bins.iter().filter(|b| b.key > 0.0)
    }
}

/// `atan2(y, x)` to within about 1e-5 rad (a degree-11 odd minimax polynomial
/// of `atan` on [−1, 1] with octant reduction), branch-free so that a loop of
/// it vectorises. Binning only picks which ray of a bin is traced, so this
/// error moves no free cell off a traced ray. `atan2(0, 0)` gives 0.
#[inline(always)]
pub(crate) fn fast_atan2(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = (ax.min(ay), ax.max(ay));
    let z = num / den.max(f32::MIN_POSITIVE);
    let z2 = z * z;
    let p = z
        * (0.999_977_26
            + z2 * (-0.332_623_47
                + z2 * (0.193_543_46
                    + z2 * (-0.116_432_87 + z2 * (0.052_653_32 + z2 * -0.011_721_2)))));
    let r = if ay > ax { PI / 2.0 - p } else { p };
    let r = if x < 0.0 { PI - r } else { r };
    if y < 0.0 {
        -r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn fast_atan2_is_close(y in -100.0f32..100.0, x in -100.0f32..100.0) {
            prop_assume!(x != 0.0 || y != 0.0);
            let e = (fast_atan2(y, x) - y.atan2(x)).abs();
            prop_assert!(e < 2e-5, "error {e}");
        }
    }

    #[test]
    fn bins_keep_the_farthest() {
        let mut b = PolarBins::new(8);
        b.offer_all(&[[1.0, 0.1, 1.0], [3.0, 0.3, 9.0], [2.0, 0.2, 4.0]]);
        let rays: Vec<_> = b.rays().collect();
        assert_eq!(rays.len(), 1);
        assert_eq!((rays[0].dx, rays[0].key), (3.0, 9.0));
    }
}
