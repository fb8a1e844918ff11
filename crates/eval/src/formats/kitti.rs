//! KITTI tracking labels: one object per line, space-separated,
//! `frame track_id type truncated occluded alpha left top right bottom
//! height width length x y z rotation_y [score]`.
//!
//! Written by cogrid (axes in [`super`]): `type` from the class (`vehicle` →
//! `Car`, `two_wheeler` → `Cyclist`, `pedestrian` → `Pedestrian`, anything
//! else → `Misc`), `truncated 0`, `occluded 0`, `alpha −10` (no camera), the
//! 2-D box `left top right bottom` is the bird's-eye axis-aligned bounds in
//! ENU metres (min x, min y, max x, max y), `height` a class default (1.5 m
//! vehicles, 1.7 m others: the grids have no height), `location (x_enu, 0,
//! y_enu)`, `rotation_y = −heading`; the score column only when the box has
//! one. Numbers are written in the shortest form that reads back exactly.
//!
//! Read: `Car`, `Van`, `Truck`, `Tram` → `vehicle`; `Cyclist` →
//! `two_wheeler`; `Pedestrian`, `Person_sitting` → `pedestrian`; other types
//! lower-cased; `DontCare` lines (and `track_id −1`) are skipped. Blank lines
//! and lines starting with `#` are skipped; errors name the file and line.

use std::io::Write;
use std::path::Path;

use super::{bad, number, whole, wrap, LabelBox};
use crate::EvalError;

/// KITTI's type name of a cogrid class.
pub fn kitti_type(class: &str) -> &'static str {
    match class {
        "vehicle" | "car" => "Car",
        "two_wheeler" | "cyclist" => "Cyclist",
        "pedestrian" => "Pedestrian",
        _ => "Misc",
    }
}

/// The cogrid class of a KITTI type name.
pub fn class_of(kitti: &str) -> String {
    match kitti {
        "Car" | "Van" | "Truck" | "Tram" => "vehicle".into(),
        "Cyclist" => "two_wheeler".into(),
        "Pedestrian" | "Person_sitting" => "pedestrian".into(),
        other => other.to_ascii_lowercase(),
    }
}

fn default_height(class: &str) -> f64 {
    match kitti_type(class) {
        "Car" | "Misc" => 1.5,
        _ => 1.7,
    }
}

/// Writes boxes as KITTI tracking label lines.
///
/// # Errors
///
/// The writer's I/O error.
///
/// # Examples
///
/// ```
/// use cogrid_eval::formats::{kitti, LabelBox};
/// let mut out = Vec::new();
/// kitti::write(&mut out, &[LabelBox::new(3, 7, "vehicle", 10.0, 5.0, 0.5, 4.0, 2.0)]).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.starts_with("3 7 Car 0 0 -10 "));
/// let back = kitti::parse(&text, "labels.txt".as_ref()).unwrap();
/// assert_eq!(back[0].heading, 0.5);
/// ```
pub fn write(w: &mut impl Write, boxes: &[LabelBox]) -> std::io::Result<()> {
    for b in boxes {
        let [l, t, r, bo] = b.aabb();
        write!(
            w,
            "{} {} {} 0 0 -10 {} {} {} {} {} {} {} {} 0 {} {}",
            b.frame,
            b.id,
            kitti_type(&b.class),
            l,
            t,
            r,
            bo,
            default_height(&b.class),
            b.width,
            b.length,
            b.x,
            b.y,
            -wrap(b.heading)
        )?;
        match b.score {
            Some(s) => writeln!(w, " {s}")?,
            None => writeln!(w)?,
        }
    }
    Ok(())
}

/// Parses KITTI tracking label text; `path` names the source in errors.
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
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 17 && f.len() != 18 {
            return Err(bad(
                path,
                n,
                format!(
                    "{} fields; a KITTI tracking label has 17 (18 with a score)",
                    f.len()
                ),
            ));
        }
        let frame = whole(path, n, "frame", f[0])?;
        let id = whole(path, n, "track_id", f[1])?;
        if f[2] == "DontCare" || id == -1 {
            continue;
        }
        if frame < 0 || id < 0 {
            return Err(bad(path, n, "frame and track_id must not be negative"));
        }
        let num = |k: usize, name: &str| number(path, n, name, f[k]);
        let (width, length) = (num(11, "width")?, num(12, "length")?);
        if width < 0.0 || length < 0.0 {
            return Err(bad(path, n, "negative box size"));
        }
        num(14, "y")?;
        out.push(LabelBox {
            frame: frame as u64,
            id: id as u64,
            class: class_of(f[2]),
            x: num(13, "x")?,
            y: num(15, "z")?,
            heading: wrap(-num(16, "rotation_y")?),
            length,
            width,
            score: match f.get(17) {
                Some(_) => Some(num(17, "score")?),
                None => None,
            },
        });
    }
    Ok(out)
}

/// Reads a KITTI tracking label file.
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

    fn label_box() -> impl Strategy<Value = LabelBox> {
        (
            0u64..100_000,
            0u64..1_000_000,
            prop::sample::select(vec!["vehicle", "two_wheeler", "pedestrian"]),
            (-1e4f64..1e4, -1e4f64..1e4, -3.1f64..3.1),
            (0f64..20.0, 0f64..5.0),
            prop::option::of(0f64..1.0),
        )
            .prop_map(|(frame, id, class, (x, y, h), (l, w), score)| LabelBox {
                score,
                ..LabelBox::new(frame, id, class, x, y, h, l, w)
            })
    }

    proptest! {
        #[test]
        fn round_trip(boxes in prop::collection::vec(label_box(), 0..20)) {
            let mut out = Vec::new();
            write(&mut out, &boxes).unwrap();
            let back = parse(std::str::from_utf8(&out).unwrap(), "t".as_ref()).unwrap();
            prop_assert_eq!(back, boxes);
        }
    }

    #[test]
    fn skips_dont_care_and_names_bad_lines() {
        let text = "0 -1 DontCare -1 -1 -10 1 1 2 2 -1000 -1000 -1000 -10 -1 -1 -10\n\
                    1 2 Van 0 0 -10 0 0 1 1 1.5 2 4 x 0 3 0\n";
        let e = parse(text, "l.txt".as_ref()).unwrap_err().to_string();
        assert_eq!(e, "l.txt:2: x `x` is not a number");
    }
}
