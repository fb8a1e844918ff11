//! A small reader and writer of NumPy `.npy` files (format 1.0–3.0, C order,
//! dtypes `u1` and little-endian `f4`), so `numpy.load(path)` opens grids.

use std::io::Write;
use std::path::Path;

use crate::GridError;

/// The magic bytes opening every `.npy` file.
const MAGIC: &[u8; 6] = b"\x93NUMPY";

/// Element type of an array.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dtype {
    /// Unsigned byte, `|u1` (numpy `uint8`).
    U8,
    /// Little-endian 32-bit float, `<f4` (numpy `float32`).
    F32,
}

impl Dtype {
    fn descr(self) -> &'static str {
        match self {
            Dtype::U8 => "|u1",
            Dtype::F32 => "<f4",
        }
    }

    /// Bytes per element.
    pub fn size(self) -> usize {
        match self {
            Dtype::U8 => 1,
            Dtype::F32 => 4,
        }
    }

    fn parse(descr: &str) -> Option<Dtype> {
        match descr {
            "|u1" | "<u1" | "=u1" | "u1" => Some(Dtype::U8),
            "<f4" => Some(Dtype::F32),
            _ => None,
        }
    }
}

/// A decoded array: its dtype, shape (C order) and raw little-endian bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// Element type.
    pub dtype: Dtype,
    /// Shape, outermost first.
    pub shape: Vec<usize>,
    /// Element bytes, C order, little-endian.
    pub data: Vec<u8>,
}

impl NpyArray {
    /// The elements as `f32` (`None` unless the dtype is [`Dtype::F32`]).
    pub fn to_f32(&self) -> Option<Vec<f32>> {
        (self.dtype == Dtype::F32).then(|| {
            self.data
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect()
        })
    }
}

/// Writes the header of a C-order array of `dtype` and `shape` (format 1.0).
///
/// # Errors
///
/// The writer's I/O error.
pub fn write_header<W: Write>(w: &mut W, dtype: Dtype, shape: &[usize]) -> std::io::Result<()> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_txt = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut dict = format!(
        "{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}",
        dtype.descr(),
        shape_txt
    );
    // Pad so that magic + version + length + header is a multiple of 64.
    let total = MAGIC.len() + 2 + 2 + dict.len() + 1;
    dict.push_str(&" ".repeat((64 - total % 64) % 64));
    dict.push('\n');
    let len =
        u16::try_from(dict.len()).map_err(|_| std::io::Error::other("npy header too long"))?;
    w.write_all(MAGIC)?;
    w.write_all(&[1, 0])?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(dict.as_bytes())
}

/// Reads an `.npy` file.
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be read, [`GridError::BadFile`] naming
/// `path` for the rest.
pub fn read(path: &Path) -> Result<NpyArray, GridError> {
    let bytes = std::fs::read(path).map_err(|e| GridError::io(path, e))?;
    parse(&bytes).map_err(|r| GridError::bad_file(path, r))
}

/// Decodes `.npy` bytes.
///
/// # Errors
///
/// What is wrong, as text (the caller names the file): bad magic, a malformed
/// header, an unsupported dtype or Fortran order, a truncated or over-long data
/// section.
pub fn parse(bytes: &[u8]) -> Result<NpyArray, String> {
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err("not an .npy file (bad magic or shorter than its preamble)".into());
    }
    let (hlen, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(format!("unsupported .npy version {v}")),
    };
    let header = bytes
        .get(start..start + hlen)
        .ok_or("truncated .npy header")?;
    let header = std::str::from_utf8(header).map_err(|_| "npy header is not text")?;
    let descr = dict_value(header, "descr")?;
    let descr = descr.trim_matches(|c| c == '\'' || c == '"');
    let dtype = Dtype::parse(descr).ok_or_else(|| {
        format!("unsupported dtype '{descr}' (expected '|u1' uint8 or '<f4' float32)")
    })?;
    match dict_value(header, "fortran_order")? {
        "False" => {}
        "True" => return Err("Fortran-order arrays are not supported".into()),
        v => return Err(format!("bad fortran_order '{v}'")),
    }
    let shape_txt = dict_value(header, "shape")?;
    let inner = shape_txt
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
        .ok_or_else(|| format!("bad shape '{shape_txt}'"))?;
    let shape = inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>()
                .map_err(|_| format!("bad shape '{shape_txt}'"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let count = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .and_then(|n| n.checked_mul(dtype.size()))
        .ok_or("shape overflows")?;
    let data = &bytes[start + hlen..];
    if data.len() < count {
        return Err(format!(
            "truncated: shape {shape:?} needs {count} data bytes, file has {}",
            data.len()
        ));
    }
    if data.len() > count {
        return Err(format!(
            "{} trailing bytes after the data of shape {shape:?}",
            data.len() - count
        ));
    }
    Ok(NpyArray {
        dtype,
        shape,
        data: data.to_vec(),
    })
}

/// The raw text of `key`'s value in a Python dict literal header.
fn dict_value<'a>(header: &'a str, key: &str) -> Result<&'a str, String> {
    let pat_a = format!("'{key}'");
    let pat_b = format!("\"{key}\"");
    let at = header
        .find(&pat_a)
        .or_else(|| header.find(&pat_b))
        .ok_or_else(|| format!("npy header lacks '{key}'"))?;
    let rest = header[at + pat_a.len()..].trim_start();
    let rest = rest
        .strip_prefix(':')
        .ok_or_else(|| format!("npy header: no ':' after '{key}'"))?
        .trim_start();
    let end = if rest.starts_with('(') {
        rest.find(')').map(|i| i + 1)
    } else if let Some(q) = rest.chars().next().filter(|c| *c == '\'' || *c == '"') {
        rest[1..].find(q).map(|i| i + 2)
    } else {
        rest.find([',', '}'])
    }
    .ok_or_else(|| format!("npy header: unterminated value of '{key}'"))?;
    Ok(rest[..end].trim())
}

/// Writes a whole array atomically: header then `data` (already C order, LE).
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be written; `path` is then untouched.
pub fn write(path: &Path, dtype: Dtype, shape: &[usize], data: &[u8]) -> Result<(), GridError> {
    super::atomic::write_atomic(path, |w| {
        write_header(w, dtype, shape)?;
        w.write_all(data)
    })
}
