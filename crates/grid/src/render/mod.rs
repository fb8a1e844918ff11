//! Pictures of grids: PNG in the paper's colours with a legend, north up.
//!
//! Row 0 of a grid (south) is the bottom of the picture and column 0 (west)
//! its left edge, so +y (north) points up. Each cell is a `scale × scale`
//! block of pixels; the legend panel sits to the right of the map, on a light
//! grey background, with one swatch per set and a footer giving the cell size.
//! Colours: [`colours`] (Θ white, F green, I red, S orange, D blue, P cyan,
//! ∅ black, and a documented colour for every other set). Dense grids are
//! drawn by their [`label`](crate::decision::label) label; map grids by
//! their refinement (P as {F,D}, cyan).
//!
//! [`render_raster`] draws any raster through a colour function, for callers'
//! own rasters (truth, errors); [`contact_sheet`] tiles many pictures.

pub mod colours;
pub mod font;
mod legend;

use std::path::Path;

use dst::FocalSet;
use image::RgbImage;

pub use colours::{colour_of, label_of, Rgb, PALETTE};
pub use legend::{LegendEntry, INK, PANEL_BACKGROUND};

use crate::decision::{decisions, ClassCounts};
use crate::{convert, CategoricalGrid, GridError, MapGrid, MassGrid, Raster};
use colours::LEGEND_ORDER;
use legend::Panel;

/// Which sets a categorical picture's legend lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// No legend panel.
    None,
    /// The sets present in the grid (default).
    #[default]
    Present,
    /// The nine named sets (Θ, F, I, S, D, P, M, O, ∅) plus any other set present:
    /// the same legend for every frame of a sequence.
    Named,
}

/// How to draw a grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// Pixels per cell side (≥ 1).
    pub scale: u32,
    /// Legend contents.
    pub legend: Legend,
    /// Font pixel size of the legend text (≥ 1).
    pub text_scale: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            scale: 1,
            legend: Legend::Present,
            text_scale: 2,
        }
    }
}

/// Draws `raster` north up, each cell coloured by `colour`, with a legend of
/// `entries` on the right (none if `entries` is empty and `footer` is `None`).
///
/// ```
/// use cogrid_grid::render::{render_raster, LegendEntry};
/// use cogrid_grid::{GridGeometry, Raster};
/// let g = GridGeometry::new(0.0, 0.0, 1.0, 2, 2).unwrap();
/// let mut truth = Raster::filled(g, false);
/// truth[(0, 0)] = true; // south-west cell
/// let img = render_raster(&truth, |&t| if t { [255, 0, 0] } else { [0, 0, 0] }, &[], None, 3);
/// assert_eq!((img.width(), img.height()), (6, 6));
/// assert_eq!(img.get_pixel(0, 5).0, [255, 0, 0]); // bottom-left pixel
/// ```
pub fn render_raster<T, F: Fn(&T) -> Rgb>(
    raster: &Raster<T>,
    colour: F,
    entries: &[LegendEntry],
    footer: Option<String>,
    scale: u32,
) -> RgbImage {
    render_with_text_scale(raster, colour, entries, footer, scale, 2)
}

/// [`render_raster`] with every option: `opts.scale` pixels per cell and
/// `opts.text_scale` for the legend text (`opts.legend` is not used: the
/// caller gives the entries).
pub fn render_raster_with<T, F: Fn(&T) -> Rgb>(
    raster: &Raster<T>,
    colour: F,
    entries: &[LegendEntry],
    footer: Option<String>,
    opts: &RenderOptions,
) -> RgbImage {
    render_with_text_scale(raster, colour, entries, footer, opts.scale, opts.text_scale)
}

fn render_with_text_scale<T, F: Fn(&T) -> Rgb>(
    raster: &Raster<T>,
    colour: F,
    entries: &[LegendEntry],
    footer: Option<String>,
    scale: u32,
    text_scale: u32,
) -> RgbImage {
    let scale = scale.max(1);
    let panel = Panel::new(entries, footer, text_scale);
    let (mw, mh) = (
        raster.width() as u32 * scale,
        raster.height() as u32 * scale,
    );
    let (w, h) = (mw + panel.width(), mh.max(panel.height()));
    let mut img = RgbImage::from_pixel(w.max(1), h.max(1), image::Rgb(PANEL_BACKGROUND));
    if mw > 0 {
        let stride = w as usize * 3;
        let buf: &mut [u8] = &mut img;
        let mut line = vec![0u8; mw as usize * 3];
        for (r, row) in raster.rows().enumerate().take(raster.height()) {
            for (c, cell) in row.iter().enumerate() {
                let rgb = colour(cell);
                for k in 0..scale as usize {
                    let p = (c * scale as usize + k) * 3;
                    line[p..p + 3].copy_from_slice(&rgb);
                }
            }
            // Row 0 is south: the bottom block of pixel lines.
            let top = (raster.height() - 1 - r) * scale as usize;
            for k in 0..scale as usize {
                let s = (top + k) * stride;
                buf[s..s + line.len()].copy_from_slice(&line);
            }
        }
    }
    panel.draw(&mut img, mw);
    img
}

/// Legend entries for the sets a categorical grid holds, per `legend`.
pub fn legend_entries(counts: &ClassCounts, legend: Legend) -> Vec<LegendEntry> {
    let named = |b: u8| FocalSet::from_bits_retain(b).name().is_some();
    LEGEND_ORDER
        .iter()
        .filter(|&&b| match legend {
            Legend::None => false,
            Legend::Present => counts.get(FocalSet::from_bits_retain(b)) > 0,
            Legend::Named => named(b) || counts.get(FocalSet::from_bits_retain(b)) > 0,
        })
        .map(|&b| {
            let s = FocalSet::from_bits_retain(b);
            LegendEntry::new(colour_of(s), label_of(s))
        })
        .collect()
}

fn footer(resolution: f64, legend: Legend) -> Option<String> {
    (legend != Legend::None).then(|| format!("CELL {resolution} M"))
}

/// Draws a categorical grid in the paper's colours, north up, with a legend.
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::render::{render_categorical, RenderOptions, Legend};
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// let mut g = CategoricalGrid::filled(GridGeometry::new(0.0, 0.0, 1.0, 2, 2).unwrap(), FocalSet::F);
/// g[(1, 1)] = FocalSet::D; // north-east cell
/// let opts = RenderOptions { scale: 4, legend: Legend::None, ..Default::default() };
/// let img = render_categorical(&g, &opts);
/// assert_eq!(img.get_pixel(7, 0).0, [0, 60, 255]); // top-right: D, blue
/// assert_eq!(img.get_pixel(0, 7).0, [0, 170, 0]); // bottom-left: F, green
/// ```
pub fn render_categorical(grid: &CategoricalGrid, opts: &RenderOptions) -> RgbImage {
    let entries = legend_entries(&ClassCounts::of(grid), opts.legend);
    render_with_text_scale(
        grid,
        |s| colour_of(*s),
        &entries,
        footer(grid.geometry().resolution, opts.legend),
        opts.scale,
        opts.text_scale,
    )
}

/// Draws a dense grid by its decision layer.
pub fn render_mass(grid: &MassGrid, opts: &RenderOptions) -> RgbImage {
    render_categorical(&decisions(grid), opts)
}

/// Draws a map grid (Θ_M) by its refinement: P cyan, I red, S orange, Θ_M white.
pub fn render_map(grid: &MapGrid, opts: &RenderOptions) -> RgbImage {
    render_categorical(&convert::refine_map(grid), opts)
}

/// Tiles pictures `columns` to a row, in order, `gap` pixels apart, each in a
/// cell as large as the largest picture; `captions[i]` (if given and not
/// empty) is written above picture `i`.
pub fn contact_sheet(
    images: &[RgbImage],
    captions: &[String],
    columns: usize,
    gap: u32,
    text_scale: u32,
) -> RgbImage {
    let columns = columns.max(1);
    let ts = text_scale.max(1);
    let cap_h = if captions.iter().any(|c| !c.is_empty()) {
        (font::GLYPH_HEIGHT + 2) * ts
    } else {
        0
    };
    let tw = images.iter().map(|i| i.width()).max().unwrap_or(0);
    let th = images.iter().map(|i| i.height()).max().unwrap_or(0) + cap_h;
    let rows = images.len().div_ceil(columns) as u32;
    let cols = columns.min(images.len()) as u32;
    let w = gap + cols * (tw + gap);
    let h = gap + rows * (th + gap);
    let mut sheet = RgbImage::from_pixel(w.max(1), h.max(1), image::Rgb(PANEL_BACKGROUND));
    for (i, im) in images.iter().enumerate() {
        let x = gap + (i % columns) as u32 * (tw + gap);
        let y = gap + (i / columns) as u32 * (th + gap);
        if let Some(c) = captions.get(i) {
            font::draw_text(&mut sheet, x, y + ts, c, INK, ts);
        }
        image::imageops::replace(&mut sheet, im, x as i64, (y + cap_h) as i64);
    }
    sheet
}

/// Writes a picture as PNG, atomically (temporary file in the same directory,
/// then rename).
///
/// # Errors
///
/// [`GridError::Io`] if the file cannot be written or encoded; `path` is then
/// untouched.
pub fn save_png(img: &RgbImage, path: impl AsRef<Path>) -> Result<(), GridError> {
    let path = path.as_ref();
    crate::io::atomic::write_atomic(path, |w| {
        img.write_to(w, image::ImageFormat::Png)
            .map_err(|e| std::io::Error::other(e.to_string()))
    })
}
