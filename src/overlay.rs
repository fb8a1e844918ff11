//! The evaluation picture of one frame: its final grid on the ROI's box, with
//! the truth boxes and the extracted objects drawn on top, coloured by how the
//! gated assignment scored them (matched, missed, false positive, don't care),
//! the tracks' oriented boxes with their ids, the frame, its time and a scale bar.

use cogrid_eval::truth::TruthBox;
use cogrid_eval::{assign, Gate, Object};
use cogrid_grid::render::{colour_of, render_raster_with, LegendEntry, RenderOptions};
use cogrid_grid::CategoricalGrid;
use image::RgbImage;

use crate::PipelineError;

// Overlay colours: dark or saturated, so none is near a cell colour of the
// lightened grid beneath (every channel of those is at least 153); see the
// test `overlay_colours_have_one_meaning`.
const MATCHED: [u8; 3] = [0, 0, 0];
const MISSED: [u8; 3] = [255, 0, 255];
const DONT_CARE: [u8; 3] = [80, 80, 80];
const DETECTED: [u8; 3] = [0, 0, 150];
const FALSE_POSITIVE: [u8; 3] = [190, 0, 0];
const TRACK: [u8; 3] = [0, 120, 40];
/// The overlay symbols, in legend order.
pub const OVERLAY: [([u8; 3], &str); 6] = [
    (MATCHED, "TRUTH, MATCHED"),
    (MISSED, "TRUTH, MISSED"),
    (DONT_CARE, "TRUTH, IGNORED"),
    (DETECTED, "CLUSTER, TRUE"),
    (FALSE_POSITIVE, "CLUSTER, FALSE (X)"),
    (TRACK, "TRACK (ID)"),
];
/// How far the grid's cell colours move toward white under the overlays.
const LIGHTEN: f64 = 0.6;

/// A cell colour lightened for the evaluation picture.
pub fn lightened(c: [u8; 3]) -> [u8; 3] {
    c.map(|v| (v as f64 + (255.0 - v as f64) * LIGHTEN).round() as u8)
}

/// What is drawn over the grid of frame `frame`.
pub struct Layers<'a> {
    /// Frame index.
    pub frame: usize,
    /// Frame time (s).
    pub time: f64,
    /// The frame's clusters.
    pub objects: &'a [Object],
    /// The frame's track rows.
    pub tracks: &'a [cogrid_track::TrackRow],
    /// Truth scored.
    pub truth: &'a [TruthBox],
    /// Don't-care truth.
    pub ignored: &'a [TruthBox],
}

/// Draws `grid` (`scale` pixels per cell, north up, its colours lightened)
/// with the truth boxes (outline black when matched, magenta when missed),
/// don't-care boxes (dark grey), clusters (navy square when matched, red cross
/// when a false positive, dark grey square when matched to don't-care truth)
/// and tracks (dark green oriented boxes with their ids), the frame marks
/// ([`crate::frame_marks`]) and one legend for cells and symbols.
pub fn evaluation_picture(
    grid: &CategoricalGrid,
    layers: &Layers<'_>,
    gate: Gate,
    scale: u32,
) -> Result<RgbImage, PipelineError> {
    let Layers {
        frame,
        time,
        objects,
        tracks,
        truth,
        ignored,
    } = *layers;
    // One legend: the grid's cell colours (lightened, as drawn), then the symbols.
    let counts = cogrid_grid::decision::ClassCounts::of(grid);
    let mut entries: Vec<LegendEntry> =
        cogrid_grid::render::legend_entries(&counts, cogrid_grid::render::Legend::Named)
            .into_iter()
            .map(|e| LegendEntry::new(lightened(e.colour), e.label))
            .collect();
    entries.extend(OVERLAY.iter().map(|&(c, l)| LegendEntry::new(c, l)));
    let opts = RenderOptions {
        scale,
        ..RenderOptions::default()
    };
    let footer = Some(format!("CELL {} M, NORTH UP", grid.geometry().resolution));
    let mut img = render_raster_with(grid, |&s| lightened(colour_of(s)), &entries, footer, &opts);
    let g = *grid.geometry();
    let s = scale.max(1) as f64;
    let to_px = |x: f64, y: f64| {
        (
            (x - g.origin_x) / g.resolution * s,
            (g.height as f64 - (y - g.origin_y) / g.resolution) * s,
        )
    };
    let (w, h) = (g.width as f64 * s, g.height as f64 * s);
    let put = |img: &mut RgbImage, x: f64, y: f64, c: [u8; 3]| {
        if x >= 0.0 && y >= 0.0 && x < w && y < h {
            img.put_pixel(x as u32, y as u32, image::Rgb(c));
        }
    };

    let all: Vec<[f64; 2]> = truth.iter().chain(ignored).map(|b| [b.x, b.y]).collect();
    let centres: Vec<[f64; 2]> = objects.iter().map(|o| [o.x, o.y]).collect();
    let a = assign(&all, &centres, gate)?;
    let mut truth_matched = vec![false; all.len()];
    let mut object_to = vec![None; objects.len()];
    for m in &a.matches {
        truth_matched[m.truth] = true;
        object_to[m.detection] = Some(m.truth);
    }
    // An oriented outline; `second` offsets its second pixel (thickness),
    // `tick` marks the front face's middle toward the heading.
    let draw_box = |img: &mut RgbImage,
                    [x, y, heading, len, wid]: [f64; 5],
                    colour: [u8; 3],
                    second: (f64, f64),
                    tick: bool| {
        let (sn, cs) = heading.sin_cos();
        let corner = |u: f64, v: f64| {
            to_px(
                x + cs * u * len / 2.0 - sn * v * wid / 2.0,
                y + sn * u * len / 2.0 + cs * v * wid / 2.0,
            )
        };
        let c = [
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
        ];
        for k in 0..4 {
            let (p, q) = (c[k], c[(k + 1) % 4]);
            let n = ((q.0 - p.0).abs().max((q.1 - p.1).abs()).ceil() as usize).max(1);
            for t in 0..=n {
                let f = t as f64 / n as f64;
                let (px, py) = (p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1));
                put(img, px, py, colour);
                put(img, px + second.0, py + second.1, colour);
            }
        }
        if !tick {
            return;
        }
        let (fx, fy) = corner(1.0, 0.0);
        let (tx, ty) = corner(1.0 + 2.0 / len.max(0.5), 0.0);
        for t in 0..=4 {
            let f = t as f64 / 4.0;
            put(img, fx + f * (tx - fx), fy + f * (ty - fy), colour);
        }
    };
    for (i, b) in truth.iter().chain(ignored).enumerate() {
        let colour = if i >= truth.len() {
            DONT_CARE
        } else if truth_matched[i] {
            MATCHED
        } else {
            MISSED
        };
        // A parked car's truth has no size: draw a 4.5 m × 1.8 m box.
        let (len, wid) = if b.length > 0.0 {
            (b.length, b.width)
        } else {
            (4.5, 1.8)
        };
        draw_box(
            &mut img,
            [b.x, b.y, b.heading, len, wid],
            colour,
            (1.0, 0.0),
            false,
        );
    }
    for t in tracks {
        let b = &t.obox;
        draw_box(
            &mut img,
            [b.x, b.y, b.heading, b.length, b.width],
            TRACK,
            (1.0, 1.0),
            true,
        );
        // the id beside the box's right-most corner, outside the box
        let (px, py) =
            b.corners()
                .iter()
                .map(|c| to_px(c[0], c[1]))
                .fold(
                    (f64::NEG_INFINITY, 0.0),
                    |a, p| if p.0 > a.0 { p } else { a },
                );
        let label = t.id.to_string();
        if px >= 0.0 && py >= 0.0 && px < w && py < h {
            cogrid_grid::render::font::draw_text(
                &mut img,
                (px as u32).saturating_add(3),
                (py as u32).saturating_sub(3),
                &label,
                TRACK,
                1,
            );
        }
    }
    crate::frame_marks::draw(&mut img, &g, scale, Some((frame, time)));
    let r = (2.0 * s).max(3.0);
    for (o, to) in objects.iter().zip(object_to) {
        let (x, y) = to_px(o.x, o.y);
        match to {
            None => {
                for t in -(r as i32 * 2)..=(r as i32 * 2) {
                    let t = t as f64 / 2.0;
                    for d in [0.0, 1.0] {
                        put(&mut img, x + t + d, y + t, FALSE_POSITIVE);
                        put(&mut img, x + t + d, y - t, FALSE_POSITIVE);
                    }
                }
            }
            Some(i) => {
                let fill = if i >= truth.len() {
                    DONT_CARE
                } else {
                    DETECTED
                };
                for dy in -(r as i32)..=(r as i32) {
                    for dx in -(r as i32)..=(r as i32) {
                        let edge = dx.abs() == r as i32 || dy.abs() == r as i32;
                        put(
                            &mut img,
                            x + dx as f64,
                            y + dy as f64,
                            if edge { MATCHED } else { fill },
                        );
                    }
                }
            }
        }
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_grid::render::PALETTE;

    fn dist(a: [u8; 3], b: [u8; 3]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(&x, y)| (x as f64 - y as f64).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// No overlay colour is near a cell colour as drawn (lightened) or near
    /// another overlay colour: in RGB distance, at least 100 and 90.
    #[test]
    fn overlay_colours_have_one_meaning() {
        for (c, label) in OVERLAY {
            for (bits, &p) in PALETTE.iter().enumerate() {
                let d = dist(c, lightened(p));
                assert!(d >= 100.0, "{label} vs set {bits:04b}: {d:.0}");
            }
        }
        for (i, (a, la)) in OVERLAY.iter().enumerate() {
            for (b, lb) in &OVERLAY[i + 1..] {
                let d = dist(*a, *b);
                assert!(d >= 90.0, "{la} vs {lb}: {d:.0}");
            }
        }
        // the lightened cells stay apart from each other too
        for (i, &a) in PALETTE.iter().enumerate() {
            for &b in &PALETTE[i + 1..] {
                assert!(dist(lightened(a), lightened(b)) >= 15.0, "{a:?} {b:?}");
            }
        }
    }
}
