//! The point decoder of a PointCloud2 [`Layout`]: blocks of points that stay
//! in the cache, each decoded one column at a time with the field type and
//! byte order chosen once per column (not per point), and a fast path for
//! little-endian float32 `x, y, z` (at offsets 0, 4, 8 the most common
//! layout). Points at the origin or with a non-finite coordinate are removed
//! afterwards, only when there are any. The values are those of the
//! per-point reading in the tests, bit for bit (NaN payloads aside).

use glam::Vec3;

use super::{Field, Kind, Layout, TimeRule};
use crate::PointCloud;

/// Points decoded per block (a block's bytes stay in the L1/L2 cache while
/// every column is read from them).
const BLOCK: usize = 512;

/// `N` bytes at `o` of a point (in bounds: `Layout::of` checked every field
/// against `point_step`; a short slice reads zeros rather than panicking).
#[inline(always)]
fn bytes<const N: usize>(p: &[u8], o: usize) -> [u8; N] {
    p.get(o..o + N)
        .and_then(|b| b.try_into().ok())
        .unwrap_or([0; N])
}

/// Field `f` of every point of `block` (points of `step` bytes), as f64
/// (exact for every type), mapped by `map` into `out`; one loop per type and
/// byte order.
fn column<T>(
    block: &[u8],
    step: usize,
    f: Field,
    big: bool,
    out: &mut Vec<T>,
    map: impl Fn(f64) -> T,
) {
    let o = f.offset;
    let points = block.chunks_exact(step);
    macro_rules! run {
        ($t:ty, $n:expr) => {
            if big {
                out.extend(points.map(|p| map(<$t>::from_be_bytes(bytes::<$n>(p, o)) as f64)))
            } else {
                out.extend(points.map(|p| map(<$t>::from_le_bytes(bytes::<$n>(p, o)) as f64)))
            }
        };
    }
    match f.kind {
        Kind::I8 => run!(i8, 1),
        Kind::U8 => run!(u8, 1),
        Kind::I16 => run!(i16, 2),
        Kind::U16 => run!(u16, 2),
        Kind::I32 => run!(i32, 4),
        Kind::U32 => run!(u32, 4),
        Kind::F32 => run!(f32, 4),
        Kind::F64 => run!(f64, 8),
    }
}

/// Positions of every point of `block`.
fn positions(l: &Layout, block: &[u8], step: usize, out: &mut Vec<Vec3>) {
    let [x, y, z] = l.xyz;
    let points = block.chunks_exact(step);
    if !l.big && l.xyz.iter().all(|f| f.kind == Kind::F32) {
        let f = |p: &[u8], o| f32::from_le_bytes(bytes::<4>(p, o));
        let (ox, oy, oz) = (x.offset, y.offset, z.offset);
        if [ox, oy, oz] == [0, 4, 8] {
            out.extend(points.map(|p| Vec3::new(f(p, 0), f(p, 4), f(p, 8))));
        } else {
            out.extend(points.map(|p| Vec3::new(f(p, ox), f(p, oy), f(p, oz))));
        }
        return;
    }
    let mut a = [0f32; BLOCK];
    let read = |f: Field, a: &mut [f32; BLOCK]| {
        let mut v = Vec::with_capacity(BLOCK);
        column(block, step, f, l.big, &mut v, |v| v as f32);
        a[..v.len()].copy_from_slice(&v);
        v.len()
    };
    let (mut b, mut c) = ([0f32; BLOCK], [0f32; BLOCK]);
    let m = read(x, &mut a).min(read(y, &mut b)).min(read(z, &mut c));
    out.extend((0..m).map(|i| Vec3::new(a[i], b[i], c[i])));
}

/// Keeps the values whose flag is set (flags in point order).
fn keep<T>(v: &mut Vec<T>, flags: &[bool]) {
    let mut k = flags.iter();
    v.retain(|_| k.next().copied().unwrap_or(false));
}

impl Layout {
    /// The blocks of at most [`BLOCK`] points of `data`, row by row (sizes
    /// checked in [`Layout::of`]; a short row is empty rather than a panic).
    fn blocks<'a>(&self, data: &'a [u8], step: usize) -> impl Iterator<Item = &'a [u8]> {
        let (width, row_step) = (self.width, self.row_step);
        (0..self.height).flat_map(move |r| {
            let start = r * row_step;
            let row = data.get(start..start + width * step).unwrap_or_default();
            row.chunks(BLOCK * step)
        })
    }

    /// Decodes the points of `data` (the message the layout was made from);
    /// returns the cloud and the number of points dropped. `stamp_s` is the
    /// message stamp (s), for absolute per-point times.
    pub(crate) fn decode(&self, data: &[u8], stamp_s: f64) -> (PointCloud, usize) {
        let (step, big) = (self.point_step.max(1), self.big);
        let mut c = self.empty_cloud();
        for b in self.blocks(data, step) {
            positions(self, b, step, &mut c.xyz);
            if let Some(f) = self.intensity {
                column(b, step, f, big, &mut c.intensity, |v| v as f32);
            }
            if let Some(f) = self.ring {
                column(b, step, f, big, &mut c.ring, |v| {
                    v.clamp(0.0, 65535.0) as u16
                });
            }
            let Some((f, rule)) = self.time else {
                continue;
            };
            let t = &mut c.time;
            match rule {
                TimeRule::Seconds => column(b, step, f, big, t, |t| t as f32),
                TimeRule::Nanos => column(b, step, f, big, t, |t| (t * 1e-9) as f32),
                TimeRule::Absolute => column(b, step, f, big, t, |t| {
                    if t > 1e15 {
                        (t * 1e-9 - stamp_s) as f32
                    } else {
                        (t - stamp_s) as f32
                    }
                }),
            }
        }
        if self.intensity.is_none() {
            c.intensity = vec![0.0; c.xyz.len()];
        }
        let good = |v: &Vec3| v.is_finite() && *v != Vec3::ZERO;
        let dropped = c.xyz.iter().filter(|v| !good(v)).count();
        if dropped > 0 {
            let flags: Vec<bool> = c.xyz.iter().map(good).collect();
            keep(&mut c.xyz, &flags);
            keep(&mut c.intensity, &flags);
            keep(&mut c.ring, &flags);
            keep(&mut c.time, &flags);
        }
        (c, dropped)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::message;
    use super::super::{parse, Layout};
    use proptest::prelude::*;

    /// Every vector of a cloud as bits, every NaN as one pattern: whether a
    /// signalling NaN read as float32 comes out quieted (through f64) is the
    /// compiler's choice in either decoder.
    fn bits(c: &crate::PointCloud) -> Vec<Vec<u32>> {
        let f = |v: &[f32]| {
            v.iter()
                .map(|x| if x.is_nan() { u32::MAX } else { x.to_bits() })
                .collect::<Vec<u32>>()
        };
        let xyz: Vec<f32> = c.xyz.iter().flat_map(|p| p.to_array()).collect();
        vec![
            f(&xyz),
            f(&c.intensity),
            c.ring.iter().map(|&r| r as u32).collect(),
            f(&c.time),
        ]
    }

    const SIZES: [u32; 9] = [0, 1, 1, 2, 2, 4, 4, 4, 8];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// Any layout (float32/64 xyz at any offsets, optional intensity,
        /// ring and time of any type, either byte order, padded points and
        /// rows), any bytes, points at the origin: the column decoder gives
        /// the per-point decoder's cloud, bit for bit.
        #[test]
        fn column_decoding_matches_per_point_decoding(
            xyz in proptest::collection::vec(7u8..=8, 3),
            extra in proptest::collection::vec(proptest::option::of(1u8..=8), 3),
            time_name in 0usize..3,
            order in Just(()).prop_perturb(|_, mut r| {
                let mut o = [0usize, 1, 2, 3, 4, 5];
                for i in (1..6).rev() { o.swap(i, r.random_range(0..=i)); }
                o
            }),
            pad in 0u32..5,
            big in any::<bool>(),
            (width, height, row_pad) in (0u32..7, 1u32..4, 0u32..9),
            seed in proptest::collection::vec(any::<u8>(), 64..600),
            zeros in proptest::collection::vec(any::<bool>(), 30),
        ) {
            let ring = extra[1].map(|k| if k >= 7 { 5 } else { k });
            let names = ["x", "y", "z", "intensity", "ring", ["time", "t", "timestamp"][time_name]];
            let kinds = [Some(xyz[0]), Some(xyz[1]), Some(xyz[2]), extra[0], ring, extra[2]];
            let mut fields = Vec::new();
            let mut at = 0;
            for &i in &order {
                if let Some(k) = kinds[i] {
                    fields.push((names[i], at, k));
                    at += SIZES[k as usize] + pad;
                }
            }
            let (step, row_step) = (at, at * width + row_pad);
            let len = (row_step * height) as usize;
            let mut data: Vec<u8> = seed.iter().cycle().take(len).copied().collect();
            // Some points at the origin (every xyz byte zero).
            for (k, p) in data.chunks_mut(step.max(1) as usize).enumerate() {
                if zeros[k % zeros.len()] {
                    for &(n, o, c) in &fields {
                        if ["x", "y", "z"].contains(&n) {
                            if let Some(b) = p.get_mut(o as usize..(o + SIZES[c as usize]) as usize) {
                                b.fill(0);
                            }
                        }
                    }
                }
            }
            let msg = message(&fields, big, step, width, height, row_step, &data);
            let m = parse(&msg).unwrap();
            let l = Layout::of(&m).unwrap();
            let (a, da) = l.decode(m.data, 1.5e9);
            let (b, db) = l.decode_per_point(m.data, 1.5e9);
            prop_assert_eq!(da, db);
            prop_assert_eq!(bits(&a), bits(&b));
        }
    }
}
