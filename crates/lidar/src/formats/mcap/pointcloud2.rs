//! `sensor_msgs/msg/PointCloud2`: any field layout.
//!
//! Point `(row, col)` starts at byte `row · row_step + col · point_step` of
//! `data` (rows and points may be padded). Fields are found by name:
//!
//! | field | types | becomes |
//! |---|---|---|
//! | `x`, `y`, `z` | float32 or float64 | positions (m, the message's `frame_id`) |
//! | `intensity`, else `reflectivity` | any number | `intensity`, as stored |
//! | `ring`, else `line` (Livox), else `channel` | any integer | `ring` |
//! | `time` (Velodyne) | float32/64, s after the stamp | `time` |
//! | `t` (Ouster), `offset_time` (Livox) | integer, ns after the stamp | `time` |
//! | `timestamp` (Livox, Hesai) | float64, absolute: ns when > 10¹⁵, else s | `time` (minus the stamp) |
//!
//! `time` holds offsets in seconds from the message stamp, the scan's
//! reference time. Points with a non-finite coordinate, or exactly at the
//! origin (no return, as Ouster drivers write them), are dropped with their
//! other fields and counted. `is_bigendian` is honoured for every field.

mod decode;

use super::cdr::{Cdr, CdrError};
use super::{read_header, Header};

/// The numeric types of `sensor_msgs/msg/PointField`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Kind {
    fn from_code(c: u8) -> Option<Kind> {
        Some(match c {
            1 => Kind::I8,
            2 => Kind::U8,
            3 => Kind::I16,
            4 => Kind::U16,
            5 => Kind::I32,
            6 => Kind::U32,
            7 => Kind::F32,
            8 => Kind::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Kind::I8 | Kind::U8 => 1,
            Kind::I16 | Kind::U16 => 2,
            Kind::I32 | Kind::U32 | Kind::F32 => 4,
            Kind::F64 => 8,
        }
    }
    fn is_float(self) -> bool {
        matches!(self, Kind::F32 | Kind::F64)
    }
}

/// One field as the message declares it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FieldDecl {
    pub name: String,
    pub offset: usize,
    pub kind: Option<Kind>,
    pub code: u8,
}

/// A parsed message: header, shape, fields; the point bytes borrowed.
pub(crate) struct CloudMsg<'a> {
    pub header: Header<'a>,
    pub height: usize,
    pub width: usize,
    pub fields: Vec<FieldDecl>,
    pub big_endian: bool,
    pub point_step: usize,
    pub row_step: usize,
    pub data: &'a [u8],
}

/// Parses the message (not the points).
pub(crate) fn parse(msg: &[u8]) -> Result<CloudMsg<'_>, CdrError> {
    let mut r = Cdr::new(msg)?;
    let header = read_header(&mut r)?;
    let height = r.u32("height")? as usize;
    let width = r.u32("width")? as usize;
    let n = r.count("fields", 13)?;
    let mut fields = Vec::with_capacity(n);
    for _ in 0..n {
        let name = r.string("field name")?.to_string();
        let offset = r.u32("field offset")? as usize;
        let code = r.u8("field datatype")?;
        let _count = r.u32("field count")?;
        fields.push(FieldDecl {
            name,
            offset,
            kind: Kind::from_code(code),
            code,
        });
    }
    let big_endian = r.bool("is_bigendian")?;
    let point_step = r.u32("point_step")? as usize;
    let row_step = r.u32("row_step")? as usize;
    let data = r.bytes("data")?;
    let _dense = r.bool("is_dense")?;
    Ok(CloudMsg {
        header,
        height,
        width,
        fields,
        big_endian,
        point_step,
        row_step,
        data,
    })
}

#[derive(Debug, Clone, Copy)]
struct Field {
    offset: usize,
    kind: Kind,
}

/// How the per-point time field is to be read.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TimeRule {
    /// Seconds after the stamp.
    Seconds,
    /// Nanoseconds after the stamp.
    Nanos,
    /// Absolute time, ns or s by magnitude.
    Absolute,
}

/// Where each wanted value sits in a point; checked against `point_step`.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    xyz: [Field; 3],
    intensity: Option<Field>,
    ring: Option<Field>,
    time: Option<(Field, TimeRule)>,
    big: bool,
    point_step: usize,
    row_step: usize,
    width: usize,
    height: usize,
}

impl Layout {
    /// The layout of `m`, or what is wrong with it.
    pub(crate) fn of(m: &CloudMsg<'_>) -> Result<Layout, String> {
        let find = |names: &[&str]| {
            names
                .iter()
                .find_map(|n| m.fields.iter().find(|f| f.name == *n))
        };
        let field = |f: &FieldDecl| -> Result<Field, String> {
            let kind = f
                .kind
                .ok_or_else(|| format!("field `{}` has datatype {}, not 1..=8", f.name, f.code))?;
            if f.offset + kind.size() > m.point_step {
                return Err(format!(
                    "field `{}` (offset {}, {} bytes) does not fit in point_step {}",
                    f.name,
                    f.offset,
                    kind.size(),
                    m.point_step
                ));
            }
            Ok(Field {
                offset: f.offset,
                kind,
            })
        };
        let mut xyz = [Field {
            offset: 0,
            kind: Kind::F32,
        }; 3];
        for (i, n) in ["x", "y", "z"].iter().enumerate() {
            let f = find(&[n]).ok_or_else(|| {
                let names: Vec<&str> = m.fields.iter().map(|f| f.name.as_str()).collect();
                format!("no field `{n}` (fields: {names:?})")
            })?;
            xyz[i] = field(f)?;
            if !xyz[i].kind.is_float() {
                return Err(format!("field `{n}` is not float32 or float64"));
            }
        }
        let intensity = find(&["intensity", "reflectivity"])
            .map(field)
            .transpose()?;
        let ring = find(&["ring", "line", "channel"]).map(field).transpose()?;
        if let Some(r) = ring {
            if r.kind.is_float() {
                return Err("the ring field is a float, not an integer".into());
            }
        }
        let time = if let Some(f) = find(&["time"]) {
            Some((field(f)?, TimeRule::Seconds))
        } else if let Some(f) = find(&["t", "offset_time"]) {
            Some((field(f)?, TimeRule::Nanos))
        } else if let Some(f) = find(&["timestamp"]) {
            Some((field(f)?, TimeRule::Absolute))
        } else {
            None
        };
        let n = m.width * m.height;
        if n > 0 {
            if m.width * m.point_step > m.row_step && m.height > 1 {
                return Err(format!(
                    "row_step {} is shorter than width {} × point_step {}",
                    m.row_step, m.width, m.point_step
                ));
            }
            let need = (m.height - 1) * m.row_step + m.width * m.point_step;
            if m.data.len() < need {
                return Err(format!(
                    "data has {} bytes, {}×{} points of step {} (row_step {}) need {need}",
                    m.data.len(),
                    m.height,
                    m.width,
                    m.point_step,
                    m.row_step
                ));
            }
        }
        Ok(Layout {
            xyz,
            intensity,
            ring,
            time,
            big: m.big_endian,
            point_step: m.point_step,
            row_step: m.row_step,
            width: m.width,
            height: m.height,
        })
    }

    /// Points in the message (`width × height`).
    pub(crate) fn points(&self) -> usize {
        self.width * self.height
    }

    /// `true` if points carry a time.
    pub(crate) fn has_time(&self) -> bool {
        self.time.is_some()
    }

    /// An empty cloud with room for the message's points in the fields it carries.
    pub(crate) fn empty_cloud(&self) -> crate::PointCloud {
        let n = self.width * self.height;
        let mut c = crate::PointCloud::default();
        c.xyz.reserve(n);
        c.intensity.reserve(n);
        if self.ring.is_some() {
            c.ring.reserve(n);
        }
        if self.time.is_some() {
            c.time.reserve(n);
        }
        c
    }
}

#[cfg(test)]
impl Layout {
    /// The per-point decoding [`Layout::decode`] replaced, kept as its reference.
    pub(crate) fn decode_per_point(&self, data: &[u8], stamp_s: f64) -> (crate::PointCloud, usize) {
        let mut c = self.empty_cloud();
        let fast = !self.big && self.xyz.iter().all(|f| f.kind == Kind::F32);
        let mut dropped = 0;
        for r in 0..self.height {
            let row = &data[r * self.row_step..];
            for p in row.chunks_exact(self.point_step).take(self.width) {
                let v = if fast {
                    glam::Vec3::new(
                        f32_le(p, self.xyz[0].offset),
                        f32_le(p, self.xyz[1].offset),
                        f32_le(p, self.xyz[2].offset),
                    )
                } else {
                    glam::Vec3::new(
                        get(p, self.xyz[0], self.big) as f32,
                        get(p, self.xyz[1], self.big) as f32,
                        get(p, self.xyz[2], self.big) as f32,
                    )
                };
                if !v.is_finite() || v == glam::Vec3::ZERO {
                    dropped += 1;
                    continue;
                }
                c.xyz.push(v);
                c.intensity
                    .push(self.intensity.map_or(0.0, |f| get(p, f, self.big) as f32));
                if let Some(f) = self.ring {
                    c.ring.push(get(p, f, self.big).clamp(0.0, 65535.0) as u16);
                }
                if let Some((f, rule)) = self.time {
                    let t = get(p, f, self.big);
                    c.time.push(match rule {
                        TimeRule::Seconds => t as f32,
                        TimeRule::Nanos => (t * 1e-9) as f32,
                        TimeRule::Absolute if t > 1e15 => (t * 1e-9 - stamp_s) as f32,
                        TimeRule::Absolute => (t - stamp_s) as f32,
                    });
                }
            }
        }
        (c, dropped)
    }
}

#[cfg(test)]
#[inline(always)]
fn f32_le(p: &[u8], o: usize) -> f32 {
    f32::from_le_bytes([p[o], p[o + 1], p[o + 2], p[o + 3]])
}

#[cfg(test)]
#[inline(always)]
fn get(p: &[u8], f: Field, big: bool) -> f64 {
    let o = f.offset;
    macro_rules! rd {
        ($t:ty, $n:expr) => {{
            let b: [u8; $n] = p[o..o + $n].try_into().expect("checked in Layout::of");
            if big {
                <$t>::from_be_bytes(b) as f64
            } else {
                <$t>::from_le_bytes(b) as f64
            }
        }};
    }
    match f.kind {
        Kind::I8 => p[o] as i8 as f64,
        Kind::U8 => p[o] as f64,
        Kind::I16 => rd!(i16, 2),
        Kind::U16 => rd!(u16, 2),
        Kind::I32 => rd!(i32, 4),
        Kind::U32 => rd!(u32, 4),
        Kind::F32 => rd!(f32, 4),
        Kind::F64 => rd!(f64, 8),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A message by hand: little-endian CDR, `fields` as (name, offset, code).
    pub(crate) fn message(
        fields: &[(&str, u32, u8)],
        big: bool,
        point_step: u32,
        width: u32,
        height: u32,
        row_step: u32,
        data: &[u8],
    ) -> Vec<u8> {
        let mut m = vec![0u8, 1, 0, 0];
        let align = |m: &mut Vec<u8>, a: usize| {
            while !(m.len() - 4).is_multiple_of(a) {
                m.push(0)
            }
        };
        let u32_ = |m: &mut Vec<u8>, v: u32| {
            align(m, 4);
            m.extend_from_slice(&v.to_le_bytes());
        };
        let string = |m: &mut Vec<u8>, s: &str| {
            u32_(m, s.len() as u32 + 1);
            m.extend_from_slice(s.as_bytes());
            m.push(0);
        };
        u32_(&mut m, 5); // sec
        u32_(&mut m, 500_000_000); // nanosec
        string(&mut m, "lidar");
        u32_(&mut m, height);
        u32_(&mut m, width);
        u32_(&mut m, fields.len() as u32);
        for (n, o, c) in fields {
            string(&mut m, n);
            u32_(&mut m, *o);
            m.push(*c);
            u32_(&mut m, 1);
        }
        m.push(big as u8);
        u32_(&mut m, point_step);
        u32_(&mut m, row_step);
        u32_(&mut m, data.len() as u32);
        m.extend_from_slice(data);
        m.push(1);
        m
    }

    #[test]
    fn big_endian_doubles_padding_and_bad_layouts() {
        // Two rows of two points, float64 big-endian xyz, a u16 ring, 4 bytes of
        // padding per point and 8 per row.
        let pts = [
            [1.0, 2.0, 3.0],
            [0.0, 0.0, 0.0],
            [f64::NAN, 0.0, 1.0],
            [-4.5, 5.0, 6.25],
        ];
        let mut data = Vec::new();
        for (i, p) in pts.iter().enumerate() {
            for v in p {
                data.extend_from_slice(&v.to_be_bytes());
            }
            data.extend_from_slice(&(i as u16 + 7).to_be_bytes());
            data.extend_from_slice(&[0xAA; 4]);
            if i % 2 == 1 {
                data.extend_from_slice(&[0xBB; 8]);
            }
        }
        let fields = [("x", 0, 8), ("y", 8, 8), ("z", 16, 8), ("ring", 24, 4)];
        let msg = message(&fields, true, 30, 2, 2, 68, &data);
        let m = parse(&msg).unwrap();
        assert_eq!(
            (m.header.stamp_ns, m.header.frame_id),
            (5_500_000_000, "lidar")
        );
        let l = Layout::of(&m).unwrap();
        let (c, dropped) = l.decode(m.data, 5.5);
        assert_eq!(dropped, 2, "the origin and the NaN point");
        assert_eq!(
            c.xyz,
            vec![
                glam::Vec3::new(1.0, 2.0, 3.0),
                glam::Vec3::new(-4.5, 5.0, 6.25)
            ]
        );
        assert_eq!(c.ring, vec![7, 10]);
        assert!(c.time.is_empty());
        // Too little data, a field past point_step, no z: errors that say so.
        let short = message(&fields, true, 30, 2, 2, 68, &data[..100]);
        assert!(Layout::of(&parse(&short).unwrap())
            .unwrap_err()
            .contains("need 128"));
        let wide = message(
            &[("x", 0, 8), ("y", 8, 8), ("z", 28, 8)],
            true,
            30,
            2,
            2,
            68,
            &data,
        );
        assert!(Layout::of(&parse(&wide).unwrap())
            .unwrap_err()
            .contains("does not fit"));
        let noz = message(&fields[..2], true, 30, 2, 2, 68, &data);
        assert!(Layout::of(&parse(&noz).unwrap())
            .unwrap_err()
            .contains("no field `z`"));
    }
}
