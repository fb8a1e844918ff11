//! `tracks.csv`, the pseudo ground truth on disk: one row per track and
//! frame, `frame,time,id,class,x,y,heading,length,width,vx,vy,cells,sources,hits,interpolated,known`
//! (ENU m, rad, m/s; `sources` the names of the sources that saw the object
//! at that frame, `;`-separated; `interpolated` and `known` are 0 or 1).

use std::io::Write;
use std::path::Path;

use crate::{ObjectClass, OrientedBox, TrackError, TrackRow};

/// The header line of `tracks.csv`.
pub const TRACKS_HEADER: &str =
    "frame,time,id,class,x,y,heading,length,width,vx,vy,cells,sources,hits,interpolated,known";

/// Writes `rows` as `tracks.csv`; bit `s` of a row's `sources` is named `sources[s]`.
///
/// # Errors
///
/// The writer's I/O error.
///
/// # Examples
///
/// ```
/// use cogrid_track::{read_tracks_csv, write_tracks_csv, ObjectClass, OrientedBox, TrackRow};
/// let row = TrackRow {
///     frame: 3, time: 0.3, id: 7, class: ObjectClass::Vehicle,
///     obox: OrientedBox::new(1.5, -2.25, 0.5, 4.5, 1.8), velocity: [8.0, 0.0],
///     cells: 40, sources: 0b101, hits: 52, interpolated: false, known: false,
/// };
/// let mut text = Vec::new();
/// write_tracks_csv(&mut text, &[row], &["car_a".into(), "car_b".into(), "rsu".into()]).unwrap();
/// let text = String::from_utf8(text).unwrap();
/// assert!(text.lines().nth(1).unwrap().contains(",car_a;rsu,"));
/// let (back, names) = read_tracks_csv(&text, "tracks.csv".as_ref()).unwrap();
/// assert_eq!(names, vec!["car_a".to_string(), "rsu".to_string()]);
/// assert_eq!((back[0].id, back[0].cells, back[0].sources.count_ones()), (7, 40, 2));
/// ```
pub fn write_tracks_csv(
    w: &mut impl Write,
    rows: &[TrackRow],
    sources: &[String],
) -> std::io::Result<()> {
    writeln!(w, "{TRACKS_HEADER}")?;
    for r in rows {
        let names: Vec<&str> = (0..32)
            .filter(|b| r.sources & (1 << b) != 0)
            .map(|b| sources.get(b).map_or("?", String::as_str))
            .collect();
        let b = &r.obox;
        writeln!(
            w,
            "{},{},{},{},{:.3},{:.3},{:.4},{:.3},{:.3},{:.3},{:.3},{},{},{},{},{}",
            r.frame,
            r.time,
            r.id,
            r.class.name(),
            b.x,
            b.y,
            b.heading,
            b.length,
            b.width,
            r.velocity[0],
            r.velocity[1],
            r.cells,
            names.join(";"),
            r.hits,
            r.interpolated as u8,
            r.known as u8,
        )?;
    }
    Ok(())
}

/// Reads `tracks.csv` text (`path` names it in errors); returns the rows and
/// the source names in order of first appearance (bit `s` of `sources` is
/// the `s`-th name). Columns are found by name, so extra columns are allowed.
///
/// # Errors
///
/// [`TrackError::File`] naming `path` and the line: a missing column or a
/// malformed field.
pub fn read_tracks_csv(
    text: &str,
    path: &Path,
) -> Result<(Vec<TrackRow>, Vec<String>), TrackError> {
    let err = |line: usize, m: String| TrackError::File {
        path: path.to_path_buf(),
        message: format!("line {line}: {m}"),
    };
    let mut lines = text.trim_start_matches('\u{feff}').lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(err(1, "empty file (no header)".into()));
    };
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let need = [
        "frame",
        "time",
        "id",
        "class",
        "x",
        "y",
        "heading",
        "length",
        "width",
        "vx",
        "vy",
        "cells",
        "sources",
        "hits",
        "interpolated",
    ];
    let mut at = std::collections::HashMap::new();
    for name in need.iter().chain(&["known"]) {
        if let Some(i) = cols.iter().position(|c| c == name) {
            at.insert(*name, i);
        }
    }
    if let Some(missing) = need.iter().find(|n| !at.contains_key(*n)) {
        return Err(err(1, format!("missing column {missing:?}")));
    }
    let mut names: Vec<String> = Vec::new();
    let mut rows = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != cols.len() {
            return Err(err(
                n,
                format!("{} fields, the header has {}", f.len(), cols.len()),
            ));
        }
        let get = |c: &str| f[at[c]];
        let num = |c: &str| -> Result<f64, TrackError> {
            let v: f64 = get(c)
                .parse()
                .map_err(|_| err(n, format!("{c} = {:?} is not a number", get(c))))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(n, format!("{c} = {v} is not finite")))
            }
        };
        let int = |c: &str| -> Result<u64, TrackError> {
            get(c)
                .parse()
                .map_err(|_| err(n, format!("{c} = {:?} is not a whole number", get(c))))
        };
        let flag = |c: &str| -> Result<bool, TrackError> {
            match at.get(c).map(|&i| f[i]) {
                None => Ok(false),
                Some("0") => Ok(false),
                Some("1") => Ok(true),
                Some(v) => Err(err(n, format!("{c} = {v:?} (must be 0 or 1)"))),
            }
        };
        let class = ObjectClass::parse(get("class")).ok_or_else(|| {
            err(
                n,
                format!(
                    "class {:?} is not vehicle, two_wheeler or pedestrian",
                    get("class")
                ),
            )
        })?;
        let mut sources = 0u32;
        for name in get("sources").split(';').filter(|s| !s.is_empty()) {
            let b = match names.iter().position(|x| x == name) {
                Some(b) => b,
                None => {
                    names.push(name.to_string());
                    names.len() - 1
                }
            };
            sources |= 1 << b.min(31);
        }
        let (length, width) = (num("length")?, num("width")?);
        if length < 0.0 || width < 0.0 {
            return Err(err(n, "negative length or width".into()));
        }
        rows.push(TrackRow {
            frame: int("frame")? as usize,
            time: num("time")?,
            id: int("id")?,
            class,
            obox: OrientedBox::new(num("x")?, num("y")?, num("heading")?, length, width),
            velocity: [num("vx")?, num("vy")?],
            cells: int("cells")? as usize,
            sources,
            hits: int("hits")? as u32,
            interpolated: flag("interpolated")?,
            known: flag("known")?,
        });
    }
    Ok((rows, names))
}

/// Reads a `tracks.csv` file (see [`read_tracks_csv`]).
///
/// # Errors
///
/// [`TrackError::File`] if the file cannot be read, then as [`read_tracks_csv`].
pub fn read_tracks_file(
    path: impl AsRef<Path>,
) -> Result<(Vec<TrackRow>, Vec<String>), TrackError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| TrackError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    read_tracks_csv(&text, path)
}
