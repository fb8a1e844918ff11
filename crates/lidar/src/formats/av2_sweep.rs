//! Bulk decoding of an AV2 sweep's columns (the payload half of
//! [`super::av2::read_sweep`]): each column is written once, straight into the
//! cloud's own vector, and float16 coordinates go through `half`'s slice
//! conversion (F16C where the CPU has it) in blocks. A column of another type,
//! or with nulls, takes the general per-value path of `av2::column`, whose
//! errors name the row; both paths give the same bits.

use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float16Type, Int32Type, Int64Type, UInt16Type, UInt8Type};
use arrow_array::{Array, ArrowPrimitiveType, RecordBatch};
use glam::Vec3;
use half::slice::HalfFloatSliceExt;

use super::av2::column;
use crate::LidarError;

/// Points converted per block (three stack buffers of this many f32).
const BLOCK: usize = 512;

/// A column of type `A` without nulls in every batch, mapped by `f`; `None`
/// when a batch lacks it, has a null or another type (then the caller takes
/// the general path, which also reports what is wrong).
fn bulk<A: ArrowPrimitiveType, T>(
    batches: &[RecordBatch],
    name: &str,
    f: impl Fn(A::Native) -> T,
) -> Option<Vec<T>> {
    let mut out = Vec::with_capacity(batches.iter().map(|b| b.num_rows()).sum());
    for b in batches {
        let a = b.column_by_name(name)?;
        if a.null_count() != 0 || a.data_type() != &A::DATA_TYPE {
            return None;
        }
        out.extend(a.as_primitive::<A>().values().iter().map(|&v| f(v)));
    }
    Some(out)
}

/// The float16 x, y, z of every batch as points; `None` as for [`bulk`].
fn f16_points(batches: &[RecordBatch]) -> Option<Vec<Vec3>> {
    let mut out = Vec::with_capacity(batches.iter().map(|b| b.num_rows()).sum());
    let mut buf = [[0f32; BLOCK]; 3];
    for b in batches {
        let mut cols = [&[][..]; 3];
        for (c, name) in cols.iter_mut().zip(["x", "y", "z"]) {
            let a = b.column_by_name(name)?;
            if a.null_count() != 0 || a.data_type() != &Float16Type::DATA_TYPE {
                return None;
            }
            *c = a.as_primitive::<Float16Type>().values().as_ref();
        }
        let [x, y, z] = cols;
        for ((x, y), z) in x.chunks(BLOCK).zip(y.chunks(BLOCK)).zip(z.chunks(BLOCK)) {
            let m = x.len().min(y.len()).min(z.len());
            let [bx, by, bz] = &mut buf;
            x[..m].convert_to_f32_slice(&mut bx[..m]);
            y[..m].convert_to_f32_slice(&mut by[..m]);
            z[..m].convert_to_f32_slice(&mut bz[..m]);
            out.extend(
                bx[..m]
                    .iter()
                    .zip(&by[..m])
                    .zip(&bz[..m])
                    .map(|((&x, &y), &z)| Vec3::new(x, y, z)),
            );
        }
    }
    Some(out)
}

/// The decoded columns of a sweep, every vector one value a row (`ring` and
/// `time` empty when the file has no such column).
pub(super) struct Columns {
    pub xyz: Vec<Vec3>,
    pub intensity: Vec<f32>,
    pub ring: Vec<u16>,
    pub time: Vec<f32>,
}

/// Decodes `x, y, z`, `intensity` (zeros if absent), `laser_number` and
/// `offset_ns` (ns → s as f32, through f64). Errors name the file and the
/// column (and row) at fault.
pub(super) fn columns(path: &Path, b: &[RecordBatch]) -> Result<Columns, LidarError> {
    let xyz = match f16_points(b) {
        Some(p) => p,
        None => {
            let coord = |name: &str| {
                column::<f32>(path, b, name)?
                    .ok_or_else(|| LidarError::malformed(path, format!("no column `{name}`")))
            };
            let (x, y, z) = (coord("x")?, coord("y")?, coord("z")?);
            x.iter()
                .zip(&y)
                .zip(&z)
                .map(|((&x, &y), &z)| Vec3::new(x, y, z))
                .collect()
        }
    };
    let n = xyz.len();
    let intensity = match bulk::<UInt8Type, _>(b, "intensity", |v| v as f32) {
        Some(v) => v,
        None => column::<f32>(path, b, "intensity")?.unwrap_or_else(|| vec![0.0; n]),
    };
    let ring = match bulk::<UInt8Type, _>(b, "laser_number", u16::from)
        .or_else(|| bulk::<UInt16Type, _>(b, "laser_number", |v| v))
    {
        Some(r) => r,
        None => {
            let r = column::<f32>(path, b, "laser_number")?.unwrap_or_default();
            if let Some(i) = r.iter().position(|r| !(0.0..=65535.0).contains(r)) {
                return Err(LidarError::malformed(
                    path,
                    format!("row {i}: laser_number out of 0..=65535"),
                ));
            }
            r.into_iter().map(|v| v as u16).collect()
        }
    };
    let seconds = |v: f64| (v * 1e-9) as f32;
    let time = match bulk::<Int32Type, _>(b, "offset_ns", |v| seconds(v as f64))
        .or_else(|| bulk::<Int64Type, _>(b, "offset_ns", |v| seconds(v as f64)))
    {
        Some(t) => t,
        None => column::<f64>(path, b, "offset_ns")?
            .unwrap_or_default()
            .into_iter()
            .map(seconds)
            .collect(),
    };
    Ok(Columns {
        xyz,
        intensity,
        ring,
        time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{ArrayRef, Float16Array, Int32Array, RecordBatch, UInt8Array};
    use half::f16;
    use std::sync::Arc;

    /// Every float16 bit pattern (in x, and shifted in y and z), over two
    /// batches of odd lengths, so blocks end mid-batch.
    fn batches() -> Vec<RecordBatch> {
        let all: Vec<u16> = (0..=u16::MAX).collect();
        let shifted = |k: usize| -> Vec<f16> {
            all.iter()
                .cycle()
                .skip(k)
                .take(all.len())
                .map(|&b| f16::from_bits(b))
                .collect()
        };
        let (x, y, z) = (shifted(0), shifted(12345), shifted(40000));
        let cut = 30001;
        [(0, cut), (cut, all.len())]
            .iter()
            .map(|&(a, e)| {
                let col = |v: &[f16]| Arc::new(Float16Array::from(v[a..e].to_vec())) as ArrayRef;
                let n = (e - a) as i32;
                RecordBatch::try_from_iter([
                    ("x", col(&x)),
                    ("y", col(&y)),
                    ("z", col(&z)),
                    (
                        "intensity",
                        Arc::new(UInt8Array::from_iter_values((0..n).map(|i| i as u8))) as _,
                    ),
                    (
                        "laser_number",
                        Arc::new(UInt8Array::from_iter_values((0..n).map(|i| (i % 64) as u8))) as _,
                    ),
                    (
                        "offset_ns",
                        Arc::new(Int32Array::from_iter_values((0..n).map(|i| i * 997 - 5))) as _,
                    ),
                ])
                .unwrap()
            })
            .collect()
    }

    #[test]
    fn bulk_columns_have_the_bits_of_the_general_path() {
        let (p, b) = (Path::new("sweep.feather"), batches());
        let c = columns(p, &b).unwrap();
        let general = |name| column::<f32>(p, &b, name).unwrap().unwrap();
        let (x, y, z) = (general("x"), general("y"), general("z"));
        assert_eq!(c.xyz.len(), 65536);
        for (i, q) in c.xyz.iter().enumerate() {
            for (got, want) in [(q.x, x[i]), (q.y, y[i]), (q.z, z[i])] {
                // NaN payloads may differ between F16C and software; NaN
                // points are dropped by the reader either way.
                assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()));
            }
        }
        assert_eq!(c.intensity, general("intensity"));
        let ring: Vec<u16> = general("laser_number").iter().map(|&v| v as u16).collect();
        assert_eq!(c.ring, ring);
        let time: Vec<f32> = column::<f64>(p, &b, "offset_ns")
            .unwrap()
            .unwrap()
            .iter()
            .map(|&v| (v * 1e-9) as f32)
            .collect();
        assert_eq!(c.time, time);
    }
}
