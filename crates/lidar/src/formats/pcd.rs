//! PCD files (ASCII, binary, binary-compressed), read and written with `pcd-rs`.
//!
//! Fields read: `x y z` (required, any numeric type), intensity from the first of
//! `intensity`, `reflectivity`, `remission`, `i`; `ring`; time from `time` or
//! `timestamp` (seconds) or Ouster's integer `t` (nanoseconds); `label` (class in
//! the low 16 bits, instance in the high 16, as SemanticKITTI). Others are ignored.

use std::path::Path;

use glam::Vec3;
use pcd_rs::{DataKind, DynReader, DynRecord, DynWriter, Field, Schema, ValueKind, WriterInit};

use super::kitti::ReadReport;
use crate::{LidarError, PointCloud};

/// How [`write_pcd`] encodes the data section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PcdEncoding {
    /// Human-readable text.
    Ascii,
    /// Raw little-endian binary.
    Binary,
}

fn first_value(f: &Field) -> Option<f64> {
    Some(match f {
        Field::I8(v) => *v.first()? as f64,
        Field::I16(v) => *v.first()? as f64,
        Field::I32(v) => *v.first()? as f64,
        Field::I64(v) => *v.first()? as f64,
        Field::U8(v) => *v.first()? as f64,
        Field::U16(v) => *v.first()? as f64,
        Field::U32(v) => *v.first()? as f64,
        Field::U64(v) => *v.first()? as f64,
        Field::F32(v) => *v.first()? as f64,
        Field::F64(v) => *v.first()?,
    })
}

fn pcd_err(path: &Path, e: pcd_rs::Error) -> LidarError {
    match e {
        pcd_rs::Error::IoError(source) => LidarError::io(path, source),
        other => LidarError::malformed(path, other.to_string()),
    }
}

/// Reads a PCD file into a cloud; points with a non-finite coordinate are
/// dropped and counted (organised PCDs mark missing returns with NaN).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be opened or read;
/// [`LidarError::Malformed`], naming the file, if it is not valid PCD, lacks
/// `x`, `y` or `z`, or a point has an empty coordinate.
///
/// # Examples
///
/// ```
/// use cogrid_lidar::formats::pcd::{read_pcd, write_pcd, PcdEncoding};
/// use cogrid_lidar::PointCloud;
/// use glam::Vec3;
/// let mut c = PointCloud::default();
/// c.push(Vec3::new(1.0, 2.0, -1.5), 0.25);
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("scan.pcd");
/// write_pcd(&path, &c, PcdEncoding::Ascii)?;
/// let (back, report) = read_pcd(&path)?;
/// assert_eq!(back, c);
/// assert_eq!(report.non_finite_dropped, 0);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_pcd(path: impl AsRef<Path>) -> Result<(PointCloud, ReadReport), LidarError> {
    let path = path.as_ref();
    let reader = DynReader::open(path).map_err(|e| pcd_err(path, e))?;
    let names: Vec<String> = reader
        .meta()
        .field_defs
        .iter()
        .map(|f| f.name.to_ascii_lowercase())
        .collect();
    let kinds: Vec<ValueKind> = reader.meta().field_defs.iter().map(|f| f.kind).collect();
    let find = |cands: &[&str]| cands.iter().find_map(|c| names.iter().position(|n| n == c));
    let (ix, iy, iz) = match (find(&["x"]), find(&["y"]), find(&["z"])) {
        (Some(x), Some(y), Some(z)) => (x, y, z),
        _ => {
            return Err(LidarError::malformed(
                path,
                format!("no x, y, z fields (fields: {})", names.join(" ")),
            ))
        }
    };
    let ii = find(&["intensity", "reflectivity", "remission", "i"]);
    let iring = find(&["ring"]);
    let (itime, time_scale) = match find(&["time", "timestamp"]) {
        Some(i) => (Some(i), 1.0),
        None => match find(&["t"]) {
            Some(i) if !matches!(kinds[i], ValueKind::F32 | ValueKind::F64) => (Some(i), 1e-9),
            Some(i) => (Some(i), 1.0),
            None => (None, 1.0),
        },
    };
    let ilabel = find(&["label"]);
    let n_hint = reader.meta().num_points as usize;
    let mut cloud = PointCloud {
        xyz: Vec::with_capacity(n_hint),
        intensity: Vec::with_capacity(n_hint),
        ..Default::default()
    };
    let mut report = ReadReport::default();
    for rec in reader {
        let rec = rec.map_err(|e| pcd_err(path, e))?;
        report.points_in_file += 1;
        let get = |i: usize| rec.0.get(i).and_then(first_value);
        let p = match (get(ix), get(iy), get(iz)) {
            (Some(x), Some(y), Some(z)) => Vec3::new(x as f32, y as f32, z as f32),
            _ => {
                return Err(LidarError::malformed(
                    path,
                    format!("point {}: empty x, y or z", report.points_in_file - 1),
                ))
            }
        };
        if !p.is_finite() {
            report.non_finite_dropped += 1;
            continue;
        }
        cloud.xyz.push(p);
        cloud.intensity.push(ii.and_then(get).unwrap_or(0.0) as f32);
        if let Some(i) = iring {
            cloud.ring.push(get(i).unwrap_or(0.0) as u16);
        }
        if let Some(i) = itime {
            cloud.time.push((get(i).unwrap_or(0.0) * time_scale) as f32);
        }
        if let Some(i) = ilabel {
            let v = get(i).unwrap_or(0.0) as u32;
            cloud.label.push((v & 0xFFFF) as u16);
            cloud.instance.push((v >> 16) as u16);
        }
    }
    Ok((cloud, report))
}

/// Writes a cloud as PCD 0.7: `x y z intensity` (f32), then `ring` (u16), `time`
/// (f32, s) and `label` (u32, instance in the high 16 bits) where the cloud has them.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be created or written;
/// [`LidarError::Malformed`] if the PCD writer rejects the schema or a record.
pub fn write_pcd(
    path: impl AsRef<Path>,
    cloud: &PointCloud,
    encoding: PcdEncoding,
) -> Result<(), LidarError> {
    let path = path.as_ref();
    let n = cloud.len();
    let has = |len: usize| len == n && n > 0;
    let mut schema: Vec<(&str, ValueKind, u64)> = vec![
        ("x", ValueKind::F32, 1),
        ("y", ValueKind::F32, 1),
        ("z", ValueKind::F32, 1),
        ("intensity", ValueKind::F32, 1),
    ];
    if has(cloud.ring.len()) {
        schema.push(("ring", ValueKind::U16, 1));
    }
    if has(cloud.time.len()) {
        schema.push(("time", ValueKind::F32, 1));
    }
    let labels = has(cloud.label.len());
    if labels {
        schema.push(("label", ValueKind::U32, 1));
    }
    let mut writer: DynWriter<_> = WriterInit {
        width: n as u64,
        height: 1,
        viewpoint: Default::default(),
        data_kind: match encoding {
            PcdEncoding::Ascii => DataKind::Ascii,
            PcdEncoding::Binary => DataKind::Binary,
        },
        schema: Some(Schema::from_iter(schema)),
        version: None,
    }
    .create(path)
    .map_err(|e| pcd_err(path, e))?;
    for (i, p) in cloud.xyz.iter().enumerate() {
        let mut f = vec![
            Field::F32(vec![p.x]),
            Field::F32(vec![p.y]),
            Field::F32(vec![p.z]),
            Field::F32(vec![cloud.intensity.get(i).copied().unwrap_or(0.0)]),
        ];
        if has(cloud.ring.len()) {
            f.push(Field::U16(vec![cloud.ring[i]]));
        }
        if has(cloud.time.len()) {
            f.push(Field::F32(vec![cloud.time[i]]));
        }
        if labels {
            let inst = cloud.instance.get(i).copied().unwrap_or(0) as u32;
            f.push(Field::U32(vec![cloud.label[i] as u32 | (inst << 16)]));
        }
        writer.push(&DynRecord(f)).map_err(|e| pcd_err(path, e))?;
    }
    writer.finish().map_err(|e| pcd_err(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_hand_written_ascii_with_nan_and_ouster_time() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("h.pcd");
        std::fs::write(
            &p,
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z reflectivity ring t\nSIZE 4 4 4 2 1 4\n\
             TYPE F F F U U U\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n\
             POINTS 3\nDATA ascii\n1 2 3 100 5 1000000\nnan nan nan 0 0 0\n-1 0.5 2 7 63 2000000\n",
        )
        .unwrap();
        let (c, r) = read_pcd(&p).unwrap();
        assert_eq!((r.points_in_file, r.non_finite_dropped), (3, 1));
        assert_eq!(c.len(), 2);
        assert_eq!(c.intensity, vec![100.0, 7.0]);
        assert_eq!(c.ring, vec![5, 63]);
        assert!((c.time[1] - 0.002).abs() < 1e-9);
    }

    #[test]
    fn missing_xyz_and_garbage_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.pcd");
        std::fs::write(
            &p,
            "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n\
             VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n",
        )
        .unwrap();
        let e = read_pcd(&p).unwrap_err().to_string();
        assert!(e.contains("bad.pcd") && e.contains("no x, y, z"), "{e}");
        std::fs::write(&p, "not a pcd file\n").unwrap();
        assert!(read_pcd(&p).unwrap_err().to_string().contains("bad.pcd"));
    }
}
