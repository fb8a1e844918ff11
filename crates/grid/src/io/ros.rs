//! Export of a decision layer as a ROS `map_server` map: an 8-bit grey
//! image (PGM or PNG) and its YAML description.
//!
//! Occupancy of each label (image grey levels, with `negate: 0`, so the
//! occupancy probability read by map_server is `(255 − p) / 255`):
//!
//! | label | meaning | grey |
//! |---|---|---|
//! | F, P = {F,D} | free / passable | 254 |
//! | any non-empty set without F (I, S, D, M, O, {I,S}, ...) | occupied | 0 |
//! | Θ, ∅ (conflict), other sets with F and an obstacle class | unknown | 205 |
//!
//! The YAML uses `occupied_thresh: 0.65`, `free_thresh: 0.196` and
//! `mode: trinary`, so 254 reads free, 0 occupied and 205 unknown. The image's
//! first line is the north edge; `origin` is the south-west corner, as
//! map_server expects.

use std::io::Write;
use std::path::Path;

use dst::FocalSet;

use crate::{CategoricalGrid, GridError};

/// Grey level of a free cell.
pub const FREE: u8 = 254;
/// Grey level of an occupied cell.
pub const OCCUPIED: u8 = 0;
/// Grey level of an unknown cell.
pub const UNKNOWN: u8 = 205;

/// Image format of the exported map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RosImage {
    /// Binary PGM (`P5`), map_server's classic format.
    Pgm,
    /// 8-bit grey PNG.
    Png,
}

/// The grey level of a label (see the module table).
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::io::ros::{occupancy_grey, FREE, OCCUPIED, UNKNOWN};
/// assert_eq!(occupancy_grey(FocalSet::P), FREE);
/// assert_eq!(occupancy_grey(FocalSet::D), OCCUPIED);
/// assert_eq!(occupancy_grey(FocalSet::THETA), UNKNOWN);
/// ```
pub fn occupancy_grey(set: FocalSet) -> u8 {
    if set == FocalSet::F || set == FocalSet::P {
        FREE
    } else if !set.is_empty() && !set.contains(FocalSet::F) {
        OCCUPIED
    } else {
        UNKNOWN
    }
}

/// Writes `yaml_path` and, beside it with the same stem, the `.pgm` or `.png`
/// image of `grid`'s labels (both atomically). Returns the image's path.
///
/// # Errors
///
/// [`GridError::Io`] if a file cannot be written (each is atomic, so a failed
/// file is untouched).
pub fn save_ros_map(
    grid: &CategoricalGrid,
    yaml_path: &Path,
    format: RosImage,
) -> Result<std::path::PathBuf, GridError> {
    let (w, h) = (grid.width(), grid.height());
    let mut grey = Vec::with_capacity(w * h);
    for r in (0..h).rev() {
        grey.extend(grid.row(r).iter().map(|s| occupancy_grey(*s)));
    }
    let image_path = yaml_path.with_extension(match format {
        RosImage::Pgm => "pgm",
        RosImage::Png => "png",
    });
    super::atomic::write_atomic(&image_path, move |out| match format {
        RosImage::Pgm => {
            write!(out, "P5\n{w} {h}\n255\n")?;
            out.write_all(&grey)
        }
        RosImage::Png => {
            let img = image::GrayImage::from_raw(w as u32, h as u32, grey)
                .ok_or_else(|| std::io::Error::other("image size"))?;
            img.write_to(out, image::ImageFormat::Png)
                .map_err(std::io::Error::other)
        }
    })?;
    let g = grid.geometry();
    let name = image_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let yaml = format!(
        "image: {name}\nmode: trinary\nresolution: {:?}\norigin: [{:?}, {:?}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        g.resolution, g.origin_x, g.origin_y
    );
    super::atomic::write_atomic(yaml_path, |out| out.write_all(yaml.as_bytes()))?;
    Ok(image_path)
}
