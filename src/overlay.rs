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

const MATCHED: [u8; 3] = [0, 0, 0];
const MISSED: [u8; 3] = [230, 190, 0];
const TRACK: [u8; 3] = [130, 0, 200];
const FALSE_POSITIVE: [u8; 3] = [255, 0, 255];
const DONT_CARE: [u8; 3] = [128, 128, 128];
const DETECTED: [u8; 3] = [255, 255, 255];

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

/// Draws `grid` (`scale` pixels per cell, north up) with the truth boxes
/// (outline black when matched, yellow when missed), don't-care boxes (grey),
/// clusters (white square when matched, magenta cross when a false positive,
/// grey square when matched to don't-care truth) and tracks (violet oriented
/// boxes with their ids), the frame and time, and a 10 m scale bar.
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
    let entries = [
        LegendEntry::new(MATCHED, "TRUTH, MATCHED"),
        LegendEntry::new(MISSED, "TRUTH, MISSED"),
        LegendEntry::new(DONT_CARE, "TRUTH, IGNORED"),
        LegendEntry::new(DETECTED, "CLUSTER, TRUE"),
        LegendEntry::new(FALSE_POSITIVE, "CLUSTER, FALSE"),
        LegendEntry::new(TRACK, "TRACK (ID)"),
    ];
    let opts = RenderOptions {
        scale,
        ..RenderOptions::default()
    };
    let mut img = render_raster_with(grid, |&s| colour_of(s), &entries, None, &opts);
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
    // Frame, time and a 10 m scale bar, top left.
    cogrid_grid::render::font::draw_text(
        &mut img,
        4,
        4,
        &format!("FRAME {frame}  T {time:.1} S"),
        MATCHED,
        2,
    );
    let bar = 10.0 / g.resolution * s;
    if bar + 8.0 < w {
        for x in 0..bar as u32 {
            for dy in 0..3 {
                put(&mut img, 4.0 + x as f64, 24.0 + dy as f64, MATCHED);
            }
        }
        cogrid_grid::render::font::draw_text(&mut img, 4, 30, "10 M", MATCHED, 1);
    }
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
