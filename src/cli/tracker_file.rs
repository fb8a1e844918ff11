//! Reading a tracker's output: KITTI tracking labels, MOTChallenge CSV, or
//! CSV with a header (cogrid's `tracks.csv`, or the truth layout
//! `frame,time,id,class,x,y,heading,length,width,moving`).

use std::path::Path;

use clap::ValueEnum;
use cogrid_eval::formats::{kitti, mot, LabelBox};

use super::CliError;

/// A tracker file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    /// KITTI tracking labels (space-separated, 17 or 18 fields).
    Kitti,
    /// MOTChallenge CSV (`frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z`, frames from 1).
    Mot,
    /// CSV with a header: cogrid's `tracks.csv` or the truth box layout.
    Csv,
}

/// The format of `text` when none is given: a header line means CSV, space-separated fields KITTI, else MOT.
pub fn guess(text: &str) -> Format {
    let first = text
        .trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if first.starts_with("frame") {
        Format::Csv
    } else if first.split_whitespace().count() >= 17 {
        Format::Kitti
    } else {
        Format::Mot
    }
}

/// Reads `path` in `format` (guessed from its content when `None`).
///
/// # Errors
///
/// [`CliError::File`] if the file cannot be read; [`CliError::Eval`] or
/// [`CliError::Track`] (naming the file and line) if it is malformed.
pub fn read(path: &Path, format: Option<Format>) -> Result<(Format, Vec<LabelBox>), CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::read(path, e))?;
    let format = format.unwrap_or_else(|| guess(&text));
    let boxes = match format {
        Format::Kitti => kitti::parse(&text, path)?,
        Format::Mot => mot::parse(&text, path)?,
        Format::Csv if text.lines().next().is_some_and(|h| h.contains("vx")) => {
            let (rows, _) = cogrid_track::read_tracks_csv(&text, path)?;
            rows.iter().map(super::reference::track_row_box).collect()
        }
        Format::Csv => cogrid_eval::truth::parse_csv(&text, path)?
            .iter()
            .map(|b| {
                LabelBox::new(
                    b.frame, b.id, &b.class, b.x, b.y, b.heading, b.length, b.width,
                )
            })
            .collect(),
    };
    Ok((format, boxes))
}
