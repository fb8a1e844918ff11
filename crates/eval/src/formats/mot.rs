//! MOTChallenge-style CSV: one object per line,
//! `frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z` (the MOT15
//! layout, which py-motmetrics reads as `mot15-2D`).
//!
//! Written by cogrid (axes in [`super`]): `frame` counts from 1 (cogrid's
//! frame + 1), the box is the bird's-eye axis-aligned bounds in ENU metres
//! (`bb_left` = min x, `bb_top` = min y, `bb_width` along x, `bb_height`
//! along y), `conf` the score or 1, and `x, y` the centre in ENU metres,
//! `z` 0. Numbers are written in the shortest form that reads back exactly.
//!
//! Read: `frame ≥ 1`; the centre is `(x, y)` when the line has those
//! columns and they are not both −1 (MOTChallenge's "unused"), else the box
//! centre. The heading is lost (0), `length = bb_width`, `width =
//! bb_height`. Lines may have 6 to 10 fields (more are ignored); blank lines
//! and lines starting with `#` are skipped; errors name the file and line.

use std::io::Write;
use std::path::Path;

use super::{bad, number, whole, LabelBox};
use crate::EvalError;

/// Writes boxes as MOTChallenge-style CSV lines.
///
/// # Errors
///
/// The writer's I/O error.
///
/// # Examples
///
/// ```
/// use cogrid_eval::formats::{mot, LabelBox};
/// let mut out = Vec::new();
/// mot::write(&mut out, &[LabelBox::new(0, 7, "vehicle", 10.0, 5.0, 0.0, 4.0, 2.0)]).unwrap();
/// assert_eq!(String::from_utf8(out.clone()).unwrap(), "1,7,8,4,4,2,1,10,5,0\n");
/// let back = mot::parse(std::str::from_utf8(&out).unwrap(), "t.txt".as_ref()).unwrap();
/// assert_eq!((back[0].frame, back[0].x, back[0].y), (0, 10.0, 5.0));
/// ```
pub fn write(w: &mut impl Write, boxes: &[LabelBox]) -> std::io::Result<()> {
    for b in boxes {
        let [l, t, r, bo] = b.aabb();
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},0",
            b.frame + 1,
            b.id,
            l,
            t,
            r - l,
            bo - t,
            b.score.unwrap_or(1.0),
            b.x,
            b.y
        )?;
    }
    Ok(())
}

/// Parses MOTChallenge-style CSV text; `path` names the source in errors.
///
/// # Errors
///
/// [`EvalError::Parse`] naming `path` and the line of a malformed line.
pub fn parse(text: &str, path: &Path) -> Result<Vec<LabelBox>, EvalError> {
    let mut out = Vec::new();
    for (i, line) in crate::error::strip_bom(text).lines().enumerate() {
        let n = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() < 6 {
            return Err(bad(
                path,
                n,
                format!(
                    "{} fields; a MOTChallenge line has at least 6 (frame,id,bb_left,bb_top,bb_width,bb_height)",
                    f.len()
                ),
            ));
        }
        let frame = whole(path, n, "frame", f[0])?;
        if frame < 1 {
            return Err(bad(
                path,
                n,
                format!("frame {frame}: MOTChallenge frames count from 1"),
            ));
        }
        let id = whole(path, n, "id", f[1])?;
        if id < 0 {
            return Err(bad(path, n, format!("id {id} is negative")));
        }
        let num = |k: usize, name: &str| number(path, n, name, f[k]);
        let (l, t, w, h) = (
            num(2, "bb_left")?,
            num(3, "bb_top")?,
            num(4, "bb_width")?,
            num(5, "bb_height")?,
        );
        if w < 0.0 || h < 0.0 {
            return Err(bad(path, n, "negative box size"));
        }
        let score = match f.get(6) {
            Some(_) => Some(num(6, "conf")?),
            None => None,
        };
        let world = match (f.get(7), f.get(8)) {
            (Some(_), Some(_)) => Some((num(7, "x")?, num(8, "y")?)),
            _ => None,
        };
        let (x, y) = match world {
            Some((x, y)) if !(x == -1.0 && y == -1.0) => (x, y),
            _ => (l + w / 2.0, t + h / 2.0),
        };
        out.push(LabelBox {
            frame: frame as u64 - 1,
            id: id as u64,
            class: String::new(),
            x,
            y,
            heading: 0.0,
            length: w,
            width: h,
            score,
        });
    }
    Ok(out)
}

/// Reads a MOTChallenge-style CSV file.
///
/// # Errors
///
/// [`EvalError::Io`] if the file cannot be read, then as [`parse`].
pub fn read(path: impl AsRef<Path>) -> Result<Vec<LabelBox>, EvalError> {
    let path = path.as_ref();
    parse(&crate::error::read_text(path)?, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn round_trip(
            rows in prop::collection::vec(
                (0u64..100_000, 0u64..1_000_000, -1e4f64..1e4, -1e4f64..1e4,
                 -3.1f64..3.1, 0f64..20.0, 0f64..5.0, prop::option::of(0f64..1.0)),
                0..20)
        ) {
            let boxes: Vec<LabelBox> = rows.iter().map(|&(f, id, x, y, h, l, w, s)| LabelBox {
                score: s,
                ..LabelBox::new(f, id, "vehicle", x, y, h, l, w)
            }).collect();
            let mut out = Vec::new();
            write(&mut out, &boxes).unwrap();
            let back = parse(std::str::from_utf8(&out).unwrap(), "t".as_ref()).unwrap();
            prop_assert_eq!(back.len(), boxes.len());
            for (a, b) in back.iter().zip(&boxes) {
                prop_assert_eq!((a.frame, a.id, a.x, a.y), (b.frame, b.id, b.x, b.y));
                prop_assert_eq!(a.score, Some(b.score.unwrap_or(1.0)));
                let (ea, eb) = (a.aabb(), b.aabb());
                for k in 0..4 {
                    prop_assert!((ea[k] - eb[k]).abs() < 1e-6 * (1.0 + eb[k].abs()));
                }
            }
        }
    }

    #[test]
    fn names_file_and_line() {
        let e = parse("1,2,0,0,1,1\n0,2,0,0,1,1\n", "t.txt".as_ref())
            .unwrap_err()
            .to_string();
        assert_eq!(e, "t.txt:2: frame 0: MOTChallenge frames count from 1");
        let e = parse("1,2,0,0,oops,1\n", "t.txt".as_ref())
            .unwrap_err()
            .to_string();
        assert_eq!(e, "t.txt:1: bb_width `oops` is not a number");
    }
}
