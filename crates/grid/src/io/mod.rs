//! Grid files: `.npy` arrays with a JSON sidecar, ROS map export (feature
//! `io`), atomic writes (features `io` or `render`).
//!
//! A grid saved to `NAME.npy` gets its sidecar at `NAME.json`
//! ([`sidecar`] documents it). In Python, one line opens it:
//! `np.load("NAME.npy")` — `H×W` uint8 of focal-set bits for categorical and
//! map grids, `H×W×16` float32 masses for dense grids (layer `k` = the set
//! with bits `k`, F = 1, I = 2, S = 4, D = 8). Files are written **north up**:
//! numpy row 0 is the northernmost grid row, like the PNG pictures and the
//! ROS export; `np.flipud` gives grid row order (row 0 south).
//!
//! Loading checks everything: a wrong dtype or shape, a truncated array, a
//! value outside 0..16, an invalid mass, an unknown sidecar field or a sidecar
//! that does not match the array is a [`GridError::BadFile`](crate::GridError::BadFile) naming the file.
//! Every write is atomic ([`atomic`]).
//!
//! ```
//! use cogrid_dst_core::FocalSet;
//! use cogrid_grid::{io, CategoricalGrid, GridGeometry};
//! let dir = std::env::temp_dir().join(format!("cogrid-io-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let mut g = CategoricalGrid::filled(GridGeometry::new(2.0, -1.0, 0.5, 3, 2).unwrap(), FocalSet::F);
//! g[(2, 1)] = FocalSet::D;
//! io::save_categorical(&g, dir.join("obs.npy")).unwrap();
//! assert_eq!(io::load_categorical(dir.join("obs.npy")).unwrap(), g);
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

pub mod atomic;
#[cfg(feature = "io")]
mod files;
#[cfg(feature = "io")]
pub mod npy;
#[cfg(feature = "io")]
pub mod ros;
#[cfg(feature = "io")]
pub mod sidecar;

#[cfg(feature = "io")]
pub use files::*;
