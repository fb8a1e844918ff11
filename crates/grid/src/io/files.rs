//! `.npy` + JSON sidecar save and load (feature `io`); see the [parent module](super).

use std::io::Write;
use std::path::Path;

use dst::{FocalSet, Mass};

use super::atomic;
use super::npy::{self, Dtype};
use super::sidecar::{sidecar_path, GridKind, RowOrder, Sidecar};
use crate::{convert, CategoricalGrid, GridError, GridGeometry, MapGrid, MassGrid, Raster};

/// Grid row of numpy row `i` under `order`.
fn grid_row(i: usize, height: usize, order: RowOrder) -> usize {
    match order {
        RowOrder::NorthUp => height - 1 - i,
        RowOrder::SouthUp => i,
    }
}

fn save_bytes(grid: &CategoricalGrid, path: &Path, kind: GridKind) -> Result<(), GridError> {
    let g = grid.geometry();
    atomic::write_atomic(path, |w| {
        npy::write_header(w, Dtype::U8, &[g.height, g.width])?;
        let mut line = vec![0u8; g.width];
        for r in (0..g.height).rev() {
            for (b, s) in line.iter_mut().zip(grid.row(r)) {
                *b = s.bits();
            }
            w.write_all(&line)?;
        }
        Ok(())
    })?;
    Sidecar::new(kind, g).write(&sidecar_path(path))
}

/// Saves a categorical grid to `path` (`.npy`, `H×W` uint8) and its sidecar.
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be written (naming it); `path` is then
/// untouched (the write is atomic).
pub fn save_categorical(grid: &CategoricalGrid, path: impl AsRef<Path>) -> Result<(), GridError> {
    save_bytes(grid, path.as_ref(), GridKind::Categorical)
}

/// Saves a map grid as its refined sets (`H×W` uint8, P stored as 9 = {F,D}).
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be written (naming it); `path` is then
/// untouched (the write is atomic).
pub fn save_map(grid: &MapGrid, path: impl AsRef<Path>) -> Result<(), GridError> {
    save_bytes(&convert::refine_map(grid), path.as_ref(), GridKind::Map)
}

/// Saves a dense grid to `path` (`.npy`, `H×W×16` float32) and its sidecar.
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be written (naming it); `path` is then
/// untouched (the write is atomic).
pub fn save_dense(grid: &MassGrid, path: impl AsRef<Path>) -> Result<(), GridError> {
    let path = path.as_ref();
    let g = grid.geometry();
    atomic::write_atomic(path, |w| {
        npy::write_header(w, Dtype::F32, &[g.height, g.width, 16])?;
        let mut line = Vec::with_capacity(g.width * 64);
        for r in (0..g.height).rev() {
            line.clear();
            for m in grid.row(r) {
                for v in m.as_array() {
                    line.extend_from_slice(&v.to_le_bytes());
                }
            }
            w.write_all(&line)?;
        }
        Ok(())
    })?;
    Sidecar::new(GridKind::Dense, g).write(&sidecar_path(path))
}

/// Reads the sidecar and array of `path`, checking kind, dtype and shape.
fn open(path: &Path, kind: GridKind) -> Result<(Sidecar, npy::NpyArray), GridError> {
    // A missing array is named as such (not as its missing sidecar).
    std::fs::metadata(path).map_err(|e| GridError::io(path, e))?;
    let side_path = sidecar_path(path);
    let side = Sidecar::read(&side_path)?;
    if side.kind != kind {
        return Err(GridError::bad_file(
            &side_path,
            format!("holds a {:?} grid, expected {kind:?}", side.kind),
        ));
    }
    let arr = npy::read(path)?;
    let (dtype, shape) = match kind {
        GridKind::Dense => (Dtype::F32, vec![side.height, side.width, 16]),
        _ => (Dtype::U8, vec![side.height, side.width]),
    };
    if arr.dtype != dtype {
        return Err(GridError::bad_file(
            path,
            format!(
                "dtype {:?}, expected {dtype:?} for a {kind:?} grid",
                arr.dtype
            ),
        ));
    }
    if arr.shape != shape {
        return Err(GridError::bad_file(
            path,
            format!(
                "shape {:?}, expected {shape:?} (from the sidecar)",
                arr.shape
            ),
        ));
    }
    Ok((side, arr))
}

fn load_bytes(path: &Path, kind: GridKind) -> Result<CategoricalGrid, GridError> {
    let (side, arr) = open(path, kind)?;
    let (w, h) = (side.width, side.height);
    let mut cells = vec![FocalSet::THETA; w * h];
    for (i, line) in arr.data.chunks_exact(w.max(1)).enumerate().take(h) {
        let r = grid_row(i, h, side.row_order);
        for (c, &b) in line.iter().enumerate() {
            cells[r * w + c] = FocalSet::from_index(b as usize).ok_or_else(|| {
                GridError::bad_file(
                    path,
                    format!("value {b} at numpy [{i}, {c}] is not a set of Θ (0..16)"),
                )
            })?;
        }
    }
    Ok(Raster::from_vec(side.geometry()?, cells).expect("size checked"))
}

/// Loads a categorical grid saved by [`save_categorical`] (or any tool
/// writing the same format).
///
/// # Errors
///
/// [`GridError::Io`] if a file cannot be read, [`GridError::BadFile`] (naming the
/// file) on a malformed array or sidecar (wrong
/// dtype or shape, a byte that is not a set of Θ).
pub fn load_categorical(path: impl AsRef<Path>) -> Result<CategoricalGrid, GridError> {
    load_bytes(path.as_ref(), GridKind::Categorical)
}

/// Loads a map grid saved by [`save_map`]; a value that is not a refined map
/// set is an error naming the file.
///
/// # Errors
///
/// [`GridError::Io`] if a file cannot be read, [`GridError::BadFile`] (naming the
/// file) on a malformed array or sidecar or a
/// value that is not a refined map set.
pub fn load_map(path: impl AsRef<Path>) -> Result<MapGrid, GridError> {
    let path = path.as_ref();
    let refined = load_bytes(path, GridKind::Map)?;
    convert::coarsen_to_map(&refined).map_err(|e| GridError::bad_file(path, e.to_string()))
}

/// Loads a dense grid saved by [`save_dense`]; every cell is validated as a
/// mass (finite, ≥ 0, summing to 1).
///
/// # Errors
///
/// [`GridError::Io`] if a file cannot be read, [`GridError::BadFile`] (naming the
/// file) on a malformed array or sidecar or a
/// cell that is not a valid mass.
#[allow(
    clippy::missing_panics_doc,
    reason = "the array's shape was checked against the sidecar's geometry"
)]
pub fn load_dense(path: impl AsRef<Path>) -> Result<MassGrid, GridError> {
    let path = path.as_ref();
    let (side, arr) = open(path, GridKind::Dense)?;
    let (w, h) = (side.width, side.height);
    let mut cells = vec![Mass::vacuous(); w * h];
    for (k, cell) in arr.data.chunks_exact(64).enumerate() {
        let (i, c) = (k / w, k % w);
        let mut m = [0f32; 16];
        for (v, b) in m.iter_mut().zip(cell.chunks_exact(4)) {
            *v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        let r = grid_row(i, h, side.row_order);
        cells[r * w + c] = Mass::from_array(m)
            .map_err(|e| GridError::bad_file(path, format!("cell at numpy [{i}, {c}]: {e}")))?;
    }
    Ok(Raster::from_vec(side.geometry()?, cells).expect("size checked"))
}

/// The geometry recorded in the sidecar of `path` (without reading the array).
///
/// # Errors
///
/// [`GridError::Io`] if the sidecar cannot be read, [`GridError::BadFile`] if it
/// is malformed or describes a bad geometry.
pub fn read_geometry(path: impl AsRef<Path>) -> Result<GridGeometry, GridError> {
    Sidecar::read(&sidecar_path(path.as_ref()))?.geometry()
}
