//! What every frame picture carries on its map: the frame number and time,
//! a scale bar, and the ENU coordinates of two opposite corners, each on a
//! white label so it reads over any cell colour.

use cogrid_grid::render::font::{draw_text, text_width, GLYPH_HEIGHT};
use cogrid_grid::GridGeometry;
use image::RgbImage;

/// Text and bar colour of the marks (not a legend colour: it means nothing).
pub const MARK_INK: [u8; 3] = [20, 20, 20];
const LABEL_BACK: [u8; 3] = [255, 255, 255];
const TEXT_SCALE: u32 = 2;

/// The length of the scale bar (m): the largest of 1, 2, 5 × 10ᵏ that is at
/// most a fifth of the map's width `width_m`.
///
/// ```
/// assert_eq!(cogrid::frame_marks::bar_length_m(180.0), 20.0);
/// assert_eq!(cogrid::frame_marks::bar_length_m(30.0), 5.0);
/// ```
pub fn bar_length_m(width_m: f64) -> f64 {
    let target = (width_m / 5.0).max(1e-3);
    let decade = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&l| l <= target)
        .unwrap_or(decade)
}

/// Draws the marks on `img`, whose top-left `width × height` cells ×
/// `scale` pixels are the map of geometry `g` (north up, as
/// [`cogrid_grid::render`] draws it): top left the frame and time (when
/// given) over a scale bar; bottom left the south-west corner's ENU
/// coordinates, top right the north-east corner's (metres).
///
/// ```
/// use cogrid_grid::GridGeometry;
/// let g = GridGeometry::new(-50.0, 20.0, 0.2, 500, 300).unwrap();
/// let mut img = image::RgbImage::new(500, 300);
/// cogrid::frame_marks::draw(&mut img, &g, 1, Some((12, 1.2)));
/// assert_eq!(img.get_pixel(2, 2).0, [255, 255, 255]); // a label's backing
/// ```
pub fn draw(img: &mut RgbImage, g: &GridGeometry, scale: u32, frame: Option<(usize, f64)>) {
    let s = scale.max(1) as f64;
    let (w, h) = ((g.width as f64 * s) as u32, (g.height as f64 * s) as u32);
    let line = (GLYPH_HEIGHT + 3) * TEXT_SCALE;
    let mut y = 2;
    let bar_m = bar_length_m(g.width as f64 * g.resolution);
    let bar_px = (bar_m / g.resolution * s).round() as u32;
    let bar_label = format!("{} M", trim(bar_m));
    let mut texts = Vec::new();
    if let Some((k, t)) = frame {
        texts.push(format!("FRAME {k}  T {t:.1} S"));
    }
    let text_w = texts
        .iter()
        .map(|t| text_width(t, TEXT_SCALE))
        .chain([bar_px + 6 + text_width(&bar_label, TEXT_SCALE)])
        .max()
        .unwrap_or(0);
    let block_h = line * texts.len() as u32 + line;
    backing(img, 0, 0, text_w + 6, block_h + 2, w, h);
    for t in &texts {
        draw_text(img, 3, y + TEXT_SCALE, t, MARK_INK, TEXT_SCALE);
        y += line;
    }
    let bar_y = y + line / 2 - TEXT_SCALE;
    for x in 3..3 + bar_px {
        for dy in 0..2 * TEXT_SCALE {
            put(img, x, bar_y + dy, w, h);
        }
    }
    for x in [3, 3 + bar_px.saturating_sub(1)] {
        for dy in 0..line / 2 {
            put(img, x, y + dy + TEXT_SCALE, w, h);
        }
    }
    draw_text(
        img,
        3 + bar_px + 6,
        y + TEXT_SCALE,
        &bar_label,
        MARK_INK,
        TEXT_SCALE,
    );
    // Corner coordinates: south-west at the bottom left, north-east at the top right.
    let (x0, y0) = (g.origin_x, g.origin_y);
    let (x1, y1) = (
        x0 + g.width as f64 * g.resolution,
        y0 + g.height as f64 * g.resolution,
    );
    let sw = format!("E {x0:.1} N {y0:.1}");
    let ne = format!("E {x1:.1} N {y1:.1}");
    let sw_w = text_width(&sw, TEXT_SCALE);
    backing(img, 0, h.saturating_sub(line + 2), sw_w + 6, line + 2, w, h);
    draw_text(
        img,
        3,
        h.saturating_sub(line) + TEXT_SCALE / 2,
        &sw,
        MARK_INK,
        TEXT_SCALE,
    );
    let ne_w = text_width(&ne, TEXT_SCALE);
    let nx = w.saturating_sub(ne_w + 6);
    backing(img, nx, 0, ne_w + 6, line + 2, w, h);
    draw_text(img, nx + 3, 2 + TEXT_SCALE, &ne, MARK_INK, TEXT_SCALE);
}

/// `20` for 20.0, `0.5` for 0.5.
fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn put(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32) {
    if x < w && y < h && x < img.width() && y < img.height() {
        img.put_pixel(x, y, image::Rgb(MARK_INK));
    }
}

/// A white label backing, clipped to the map (`w × h` pixels).
fn backing(img: &mut RgbImage, x: u32, y: u32, bw: u32, bh: u32, w: u32, h: u32) {
    for py in y..(y + bh).min(h).min(img.height()) {
        for px in x..(x + bw).min(w).min(img.width()) {
            img.put_pixel(px, py, image::Rgb(LABEL_BACK));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inked(img: &RgbImage, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0 == MARK_INK)
            .count()
    }

    /// All three marks are drawn where the doc says, inside the map only,
    /// and the frame number changes the picture.
    #[test]
    fn marks_sit_in_their_corners() {
        let g = GridGeometry::new(-50.0, 20.0, 0.2, 600, 400).unwrap();
        let green = image::Rgb([0, 170, 0]);
        let mut a = RgbImage::from_pixel(700, 400, green); // 100 px of legend
        draw(&mut a, &g, 1, Some((12, 1.2)));
        assert!(inked(&a, 0, 0, 200, 40) > 50, "frame, time, bar");
        assert!(inked(&a, 0, 370, 200, 400) > 50, "south-west corner");
        assert!(inked(&a, 400, 0, 600, 30) > 50, "north-east corner");
        assert_eq!(inked(&a, 600, 0, 700, 400), 0, "nothing on the legend");
        let mut b = RgbImage::from_pixel(700, 400, green);
        draw(&mut b, &g, 1, Some((13, 1.3)));
        assert_ne!(a, b);
        assert_eq!(bar_length_m(600.0 * 0.2), 20.0);
        assert_eq!(bar_length_m(0.4), 0.05);
    }
}
