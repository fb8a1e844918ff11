//! Ground-truth boxes: the bird's-eye box type and its CSV / JSON readers.
//!
//! CSV (the format the simulator writes, `truth/boxes.csv` and
//! `truth/keyframes.csv`): a header line
//! `frame,time,id,class,x,y,heading,length,width,moving`, then one box per line.
//! `frame` and `id` are unsigned integers, `time` seconds, `x, y` the box
//! centre in ENU metres, `heading` radians from +x (counter-clockwise),
//! `length` along the heading and `width` across it in metres, `moving` one of
//! `0`, `1`, `true`, `false`. Columns may come in any order (the header names
//! them), extra columns are ignored, blank lines and lines starting with `#`
//! are skipped, fields are trimmed. `class` must not contain a comma.
//!
//! Static objects (`truth/static_objects.csv`, parked cars present over a time
//! interval) are read by [`read_static_csv`] into [`StaticTruth`].
//!
//! JSON: an array of objects with the same field names, or
//! `{"boxes": [...]}`. `moving` is a JSON boolean there.
//!
//! Every number is checked finite and sizes non-negative; errors name the file
//! and line (for JSON, the box's index, frame and id, and the field). A leading
//! UTF-8 byte-order mark is skipped.

use std::path::Path;

use crate::error::{read_text, strip_bom};
use crate::EvalError;

/// A bird's-eye ground-truth box at one frame.
///
/// ```
/// use cogrid_eval::truth::TruthBox;
/// let b = TruthBox { frame: 3, time: 0.3, id: 7, class: "car".into(), x: 1.0, y: 2.0,
///                    heading: 0.0, length: 4.5, width: 1.8, moving: true };
/// assert!(b.contains(3.2, 2.5));
/// assert!(!b.contains(3.3, 2.0));
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TruthBox {
    /// Frame index.
    pub frame: u64,
    /// Time of the frame (s).
    pub time: f64,
    /// Object id, stable over the sequence.
    pub id: u64,
    /// Class name (free text, e.g. "car", "pedestrian").
    pub class: String,
    /// ENU x of the centre (m).
    pub x: f64,
    /// ENU y of the centre (m).
    pub y: f64,
    /// Heading, radians from +x, counter-clockwise.
    pub heading: f64,
    /// Length along the heading (m).
    pub length: f64,
    /// Width across the heading (m).
    pub width: f64,
    /// `true` if the object is moving at this frame.
    pub moving: bool,
}

impl TruthBox {
    /// `true` if ENU point (x, y) lies inside the box (edges included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (s, c) = self.heading.sin_cos();
        let (dx, dy) = (x - self.x, y - self.y);
        let along = c * dx + s * dy;
        let across = -s * dx + c * dy;
        along.abs() <= self.length / 2.0 && across.abs() <= self.width / 2.0
    }

    fn check(&self, path: &Path, line: usize) -> Result<(), EvalError> {
        let fields = [
            ("time", self.time),
            ("x", self.x),
            ("y", self.y),
            ("heading", self.heading),
            ("length", self.length),
            ("width", self.width),
        ];
        check_box_fields(path, line, &fields, self.length, self.width)
    }
}

/// Checks that every named field is finite (in order), then that the box size
/// is not negative.
fn check_box_fields(
    path: &Path,
    line: usize,
    fields: &[(&str, f64)],
    length: f64,
    width: f64,
) -> Result<(), EvalError> {
    for &(name, v) in fields {
        if !v.is_finite() {
            return Err(parse_err(path, line, format!("{name} is not finite ({v})")));
        }
    }
    if length < 0.0 || width < 0.0 {
        return Err(parse_err(path, line, "negative box size"));
    }
    Ok(())
}

fn parse_err(path: &Path, line: usize, message: impl Into<String>) -> EvalError {
    EvalError::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

pub(crate) const COLUMNS: [&str; 10] = [
    "frame", "time", "id", "class", "x", "y", "heading", "length", "width", "moving",
];

/// Reads boxes from a CSV file (format in the module doc).
///
/// # Errors
///
/// [`EvalError::Io`] if the file cannot be read, then as [`parse_csv`].
pub fn read_csv(path: impl AsRef<Path>) -> Result<Vec<TruthBox>, EvalError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_csv(&text, path)
}

/// Parses CSV text; `path` only names the source in errors.
///
/// # Errors
///
/// [`EvalError::Parse`] naming `path` and the line (a bad header, a missing or
/// non-numeric field, a non-finite number).
///
/// # Examples
///
/// ```
/// use cogrid_eval::truth::parse_csv;
/// let text = "frame,time,id,class,x,y,heading,length,width,moving\n\
///             0,0.0,1,car,10.0,5.0,0.0,4.5,1.8,1\n";
/// let boxes = parse_csv(text, "boxes.csv".as_ref()).unwrap();
/// assert_eq!(boxes[0].id, 1);
/// assert!(boxes[0].moving);
/// ```
pub fn parse_csv(text: &str, path: &Path) -> Result<Vec<TruthBox>, EvalError> {
    let mut out = Vec::new();
    for rec in records(text, path, &COLUMNS)? {
        let b = TruthBox {
            frame: rec.int(0)?,
            time: rec.num(1)?,
            id: rec.int(2)?,
            class: rec.get(3).to_string(),
            x: rec.num(4)?,
            y: rec.num(5)?,
            heading: rec.num(6)?,
            length: rec.num(7)?,
            width: rec.num(8)?,
            moving: rec.flag(9)?,
        };
        b.check(path, rec.line)?;
        out.push(b);
    }
    Ok(out)
}

/// One data line of a CSV file, its fields in the order of the wanted columns.
struct Record<'a> {
    path: &'a Path,
    line: usize,
    names: &'a [&'a str],
    fields: Vec<&'a str>,
}

impl<'a> Record<'a> {
    fn get(&self, k: usize) -> &'a str {
        self.fields[k]
    }

    fn int(&self, k: usize) -> Result<u64, EvalError> {
        self.get(k).parse::<u64>().map_err(|_| {
            parse_err(
                self.path,
                self.line,
                format!(
                    "{} `{}` is not an unsigned integer",
                    self.names[k],
                    self.get(k)
                ),
            )
        })
    }

    fn num(&self, k: usize) -> Result<f64, EvalError> {
        self.get(k).parse::<f64>().map_err(|_| {
            parse_err(
                self.path,
                self.line,
                format!("{} `{}` is not a number", self.names[k], self.get(k)),
            )
        })
    }

    fn flag(&self, k: usize) -> Result<bool, EvalError> {
        match self.get(k).to_ascii_lowercase().as_str() {
            "1" | "true" => Ok(true),
            "0" | "false" => Ok(false),
            other => Err(parse_err(
                self.path,
                self.line,
                format!("{} `{other}` is not 0, 1, true or false", self.names[k]),
            )),
        }
    }
}

/// Splits CSV text into records holding the `wanted` columns (found by header name).
fn records<'a>(
    text: &'a str,
    path: &'a Path,
    wanted: &'a [&'a str],
) -> Result<Vec<Record<'a>>, EvalError> {
    let mut lines = strip_bom(text)
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err(parse_err(path, 0, "empty file: no header line"));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut col = Vec::with_capacity(wanted.len());
    for want in wanted {
        col.push(
            names
                .iter()
                .position(|n| n.eq_ignore_ascii_case(want))
                .ok_or_else(|| parse_err(path, hline, format!("header lacks column `{want}`")))?,
        );
    }
    let mut out = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() < names.len() {
            return Err(parse_err(
                path,
                line,
                format!("{} fields, header has {}", fields.len(), names.len()),
            ));
        }
        out.push(Record {
            path,
            line,
            names: wanted,
            fields: col.iter().map(|&c| fields[c]).collect(),
        });
    }
    Ok(out)
}

/// A static object of the truth (a parked car), present over a time interval.
///
/// CSV (the simulator's `truth/static_objects.csv`): header
/// `id,class,x,y,heading,length,width,present_from,present_to`; times in
/// seconds, the interval `[present_from, present_to)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StaticTruth {
    /// Object id.
    pub id: u64,
    /// Class name.
    pub class: String,
    /// ENU x of the centre (m).
    pub x: f64,
    /// ENU y of the centre (m).
    pub y: f64,
    /// Heading, radians from +x.
    pub heading: f64,
    /// Length along the heading (m).
    pub length: f64,
    /// Width across the heading (m).
    pub width: f64,
    /// Present from this time (s).
    pub present_from: f64,
    /// Present until this time (s, exclusive).
    pub present_to: f64,
}

impl StaticTruth {
    /// How long the object is present (s).
    pub fn duration(&self) -> f64 {
        (self.present_to - self.present_from).max(0.0)
    }
}

const STATIC_COLUMNS: [&str; 9] = [
    "id",
    "class",
    "x",
    "y",
    "heading",
    "length",
    "width",
    "present_from",
    "present_to",
];

/// Parses static-object CSV text; `path` only names the source in errors.
///
/// # Errors
///
/// [`EvalError::Parse`] naming `path` and the line.
///
/// # Examples
///
/// ```
/// use cogrid_eval::truth::parse_static_csv;
/// let text = "id,class,x,y,heading,length,width,present_from,present_to\n\
///             9,car,3.0,4.0,0.0,4.5,1.8,0.0,50.0\n";
/// let s = parse_static_csv(text, "static_objects.csv".as_ref()).unwrap();
/// assert_eq!(s[0].duration(), 50.0);
/// ```
pub fn parse_static_csv(text: &str, path: &Path) -> Result<Vec<StaticTruth>, EvalError> {
    let mut out = Vec::new();
    for rec in records(text, path, &STATIC_COLUMNS)? {
        let o = StaticTruth {
            id: rec.int(0)?,
            class: rec.get(1).to_string(),
            x: rec.num(2)?,
            y: rec.num(3)?,
            heading: rec.num(4)?,
            length: rec.num(5)?,
            width: rec.num(6)?,
            present_from: rec.num(7)?,
            present_to: rec.num(8)?,
        };
        let fields = [
            ("x", o.x),
            ("y", o.y),
            ("heading", o.heading),
            ("length", o.length),
            ("width", o.width),
            ("present_from", o.present_from),
            ("present_to", o.present_to),
        ];
        check_box_fields(path, rec.line, &fields, o.length, o.width)?;
        out.push(o);
    }
    Ok(out)
}

/// Reads static objects from a CSV file (format in [`StaticTruth`]).
///
/// # Errors
///
/// [`EvalError::Io`] if the file cannot be read, then as [`parse_static_csv`].
pub fn read_static_csv(path: impl AsRef<Path>) -> Result<Vec<StaticTruth>, EvalError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_static_csv(&text, path)
}

#[derive(serde::Deserialize)]
#[serde(untagged)]
enum JsonBoxes {
    List(Vec<TruthBox>),
    Wrapped { boxes: Vec<TruthBox> },
}

/// Reads boxes from a JSON file (an array of boxes, or `{"boxes": [...]}`).
///
/// # Errors
///
/// [`EvalError::Io`] if the file cannot be read, then as [`parse_json`].
pub fn read_json(path: impl AsRef<Path>) -> Result<Vec<TruthBox>, EvalError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_json(&text, path)
}

/// Parses JSON text; `path` only names the source in errors.
///
/// A box that cannot be read is named by its index in the list, its frame and
/// id when it has them, and the field at fault:
///
/// # Errors
///
/// [`EvalError::BadBox`] naming the box and the field at fault (see below),
/// [`EvalError::Parse`] on text that is not JSON.
///
/// # Examples
///
/// ```
/// use cogrid_eval::truth::parse_json;
/// let text = r#"[{"frame": 4, "id": 2, "class": "car", "x": 1, "y": 2,
///                 "heading": 0, "length": 4, "width": 2, "moving": true}]"#;
/// let e = parse_json(text, "keyframes.json".as_ref()).unwrap_err();
/// assert_eq!(e.to_string(), "keyframes.json: box 0 (frame 4, id 2): missing field `time`");
/// ```
pub fn parse_json(text: &str, path: &Path) -> Result<Vec<TruthBox>, EvalError> {
    let text = strip_bom(text);
    let boxes = match serde_json::from_str::<JsonBoxes>(text) {
        Ok(JsonBoxes::List(b) | JsonBoxes::Wrapped { boxes: b }) => b,
        Err(e) => return Err(crate::json_box::diagnose(text, path, e)),
    };
    for (i, b) in boxes.iter().enumerate() {
        b.check(path, 0).map_err(|e| match e {
            EvalError::Parse { path, message, .. } => EvalError::BadBox {
                path,
                index: i,
                frame: Some(b.frame),
                id: Some(b.id),
                problem: message,
            },
            other => other,
        })?;
    }
    Ok(boxes)
}

/// Reads boxes from a file, choosing the format by extension (`.json`, else CSV).
///
/// # Errors
///
/// As [`read_json`] or [`read_csv`].
pub fn read(path: impl AsRef<Path>) -> Result<Vec<TruthBox>, EvalError> {
    let path = path.as_ref();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        read_json(path)
    } else {
        read_csv(path)
    }
}

/// Ground truth per frame: the boxes present at each frame, sorted by id.
///
/// ```
/// use cogrid_eval::truth::{parse_csv, TruthSequence};
/// let text = "frame,time,id,class,x,y,heading,length,width,moving\n\
///             0,0.0,2,car,1,1,0,4,2,1\n0,0.0,1,car,5,5,0,4,2,0\n1,0.1,1,car,5,5,0,4,2,0\n";
/// let seq = TruthSequence::from_boxes(parse_csv(text, "b.csv".as_ref()).unwrap()).unwrap();
/// assert_eq!(seq.at(0).len(), 2);
/// assert_eq!(seq.at(0)[0].id, 1);
/// assert!(seq.at(7).is_empty());
/// ```
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct TruthSequence {
    frames: std::collections::BTreeMap<u64, Vec<TruthBox>>,
}

impl TruthSequence {
    /// Groups boxes by frame.
    ///
    /// # Errors
    ///
    /// [`EvalError::DuplicateId`] if one id has two boxes in a frame.
    pub fn from_boxes(boxes: impl IntoIterator<Item = TruthBox>) -> Result<Self, EvalError> {
        let mut frames: std::collections::BTreeMap<u64, Vec<TruthBox>> = Default::default();
        for b in boxes {
            frames.entry(b.frame).or_default().push(b);
        }
        for (&frame, v) in frames.iter_mut() {
            v.sort_by_key(|b| b.id);
            if let Some(w) = v.windows(2).find(|w| w[0].id == w[1].id) {
                return Err(EvalError::DuplicateBox { id: w[0].id, frame });
            }
        }
        Ok(TruthSequence { frames })
    }

    /// The boxes at `frame` (empty if none).
    pub fn at(&self, frame: u64) -> &[TruthBox] {
        self.frames.get(&frame).map(Vec::as_slice).unwrap_or(&[])
    }

    /// Frames that hold at least one box, in increasing order, with their boxes.
    pub fn frames(&self) -> impl Iterator<Item = (u64, &[TruthBox])> + '_ {
        self.frames.iter().map(|(&f, v)| (f, v.as_slice()))
    }

    /// Total number of boxes.
    pub fn len(&self) -> usize {
        self.frames.values().map(Vec::len).sum()
    }

    /// `true` if there is no box at all.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }
}
