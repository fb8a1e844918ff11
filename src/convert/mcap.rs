//! ROS 2 bag (MCAP) → recording folder, one source folder per PointCloud2
//! topic (feature `mcap`).

use std::path::Path;

use cogrid_lidar::formats::checks::RecordingWarning;
use cogrid_lidar::formats::mcap::{open_mcap, McapOptions};
use cogrid_lidar::formats::recording::{sensor_model_name, SourceInfo};
use cogrid_lidar::SensorModel;

use super::kitti::KITTI_BODY;
use super::{ConvertError, ConvertOptions, ConvertReport, Output};

/// The sensor model of a scan by its highest ring: up to 16, 32, 64 or more
/// beams (VLP-16, VLP-32C, HDL-64E, VLS-128), and that ring; `None` without rings.
fn model_from_rings(rings: &[u16]) -> Option<(SensorModel, u16)> {
    let top = *rings.iter().max()?;
    let model = match top as usize + 1 {
        0..=16 => SensorModel::Vlp16,
        17..=32 => SensorModel::Vlp32c,
        33..=64 => SensorModel::Hdl64e,
        _ => SensorModel::Vls128,
    };
    Some((model, top))
}

/// The sensor model of a source: `given`, else guessed from the rings of its
/// first scan (an HDL-64E without rings), with the warning that says what was
/// guessed from what and how to choose instead.
fn sensor_of(
    given: Option<SensorModel>,
    topic: &str,
    rings: &[u16],
) -> (SensorModel, Option<String>) {
    if let Some(m) = given {
        return (m, None);
    }
    let how = "`cogrid convert --sensor NAME` (ConvertOptions::sensor) chooses another";
    match model_from_rings(rings) {
        Some((m, top)) => {
            let beams = top as usize + 1;
            let what = format!(
                "sensor model {} guessed from the ring count: the first scan of {topic} has rings 0..={top} ({beams} beams); {how}",
                sensor_model_name(m)
            );
            (m, Some(what))
        }
        None => {
            let m = SensorModel::Hdl64e;
            let what = format!(
                "sensor model {} assumed: the scans of {topic} have no ring field to guess from; {how}",
                sensor_model_name(m)
            );
            (m, Some(what))
        }
    }
}

/// Converts a bag into `<out>/<source>` folders, one per PointCloud2 topic
/// (see [`cogrid_lidar::formats::mcap`] for sources, poses and fields): scans
/// in their sensor frame, motion-compensated to their stamps when
/// `options.deskew` and the points carry times; pose sensor → world at the
/// stamp; time = the stamp (s since the Unix epoch). The sensor model is
/// `options.sensor` or guessed from the ring count of each source's first
/// scan (16/32/64/128 beams; an HDL-64E without rings), the vehicle body
/// KITTI's; both are warned about when assumed, the guess naming the rings it
/// came from. Reads the bag twice, one scan in memory at a time.
///
/// `options.source_name` names the source of a bag with one PointCloud2
/// topic; `options.mcap.names` maps namespaces or topics to names.
///
/// # Errors
///
/// [`ConvertError::Read`] if the bag cannot be opened or a scan read
/// ([`cogrid_lidar::formats::mcap::open_mcap`]);
/// [`ConvertError::Empty`] if `options.source_name` is given for a bag with
/// several PointCloud2 topics, or no scan is converted;
/// [`ConvertError::OutputExists`] if `<out>/<name>` already holds scans;
/// [`ConvertError::Write`] if the recording cannot be written.
///
/// # Examples
///
/// ```no_run
/// let reports = cogrid::convert::mcap("drive.mcap".as_ref(), "rec".as_ref(), &Default::default())?;
/// for r in &reports { println!("{}: {} scans", r.source_dir.display(), r.scans); }
/// # Ok::<(), cogrid::convert::ConvertError>(())
/// ```
#[allow(
    clippy::missing_panics_doc,
    reason = "each scan's output is created just before it is written"
)]
pub fn mcap(
    input: &Path,
    out: &Path,
    options: &ConvertOptions,
) -> Result<Vec<ConvertReport>, ConvertError> {
    let mut mo = McapOptions {
        checks: options.checks,
        ..options.mcap.clone()
    };
    let bag = open_mcap(input, &mo).map_err(ConvertError::Read)?;
    if let (Some(name), [only]) = (&options.source_name, bag.sources.as_slice()) {
        mo.names = vec![(only.topic.clone(), name.clone())];
    } else if options.source_name.is_some() {
        return Err(ConvertError::Empty {
            path: input.to_path_buf(),
            what: format!(
                "{} PointCloud2 topics: name them by namespace or topic, not with one source name",
                bag.sources.len()
            ),
        });
    }
    let bag = if mo.names != options.mcap.names {
        open_mcap(input, &mo).map_err(ConvertError::Read)?
    } else {
        bag
    };
    let max = options.max_scans.unwrap_or(usize::MAX);
    let mut outputs: Vec<Option<Output>> = (0..bag.sources.len()).map(|_| None).collect();
    // A warning about one source goes to its report; one about another topic
    // (a NavSatFix topic, say) to every source's.
    let ours = |n: &str| bag.sources.iter().any(|s| s.name == n || s.topic == n);
    let mut pending: Vec<Vec<RecordingWarning>> = bag
        .sources
        .iter()
        .map(|s| {
            bag.warnings
                .iter()
                .filter(|w| {
                    let n = w.source().unwrap_or_default();
                    n == s.name || n == s.topic || !ours(n)
                })
                .cloned()
                .collect()
        })
        .collect();
    for scan in bag.scans(options.deskew).map_err(ConvertError::Read)? {
        let scan = scan.map_err(ConvertError::Read)?;
        if scan.scan >= max {
            continue;
        }
        let src = &bag.sources[scan.source];
        if outputs[scan.source].is_none() {
            let (model, assumed) = sensor_of(options.sensor, &src.topic, &scan.cloud.ring);
            let w = &mut pending[scan.source];
            if let Some(what) = assumed {
                w.push(RecordingWarning::Assumed {
                    source: src.name.clone(),
                    what,
                });
            }
            w.push(RecordingWarning::Assumed {
                source: src.name.clone(),
                what: "KITTI's vehicle body (4.5 m × 1.8 m × 1.6 m, sensor 1.73 m up): a bag does not give one".into(),
            });
            let info = SourceInfo::vehicle(src.name.clone(), model, KITTI_BODY);
            outputs[scan.source] = Some(Output::create(out, info, std::mem::take(w))?);
        }
        let o = outputs[scan.source].as_mut().expect("created above");
        o.write(
            &scan.cloud,
            &src.poses[scan.scan],
            src.times[scan.scan],
            scan.report.non_finite_dropped,
            scan.deskew,
        )?;
    }
    let mut reports = Vec::new();
    for o in outputs.into_iter().flatten() {
        reports.push(o.finish()?);
    }
    if reports.is_empty() {
        return Err(ConvertError::Empty {
            path: input.to_path_buf(),
            what: "no scan to convert".into(),
        });
    }
    Ok(reports)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sensor_is_given_or_guessed_with_what_it_came_from() {
        assert_eq!(
            sensor_of(Some(SensorModel::Os1_64), "/points", &[0, 63]),
            (SensorModel::Os1_64, None)
        );
        let (m, w) = sensor_of(None, "/points", &[3, 0, 31, 7]);
        assert_eq!(m, SensorModel::Vlp32c);
        let w = w.unwrap();
        assert!(
            w.contains("vlp32c guessed from the ring count")
                && w.contains("/points has rings 0..=31 (32 beams)")
                && w.contains("--sensor NAME"),
            "{w}"
        );
        let (m, w) = sensor_of(None, "/points", &[]);
        assert_eq!(m, SensorModel::Hdl64e);
        assert!(w.unwrap().contains("no ring field"));
        assert_eq!(model_from_rings(&[127]), Some((SensorModel::Vls128, 127)));
        assert_eq!(model_from_rings(&[15]), Some((SensorModel::Vlp16, 15)));
    }

    #[test]
    fn an_unknown_sensor_name_is_a_typed_error() {
        assert_eq!(
            super::super::sensor_model("HDL64E"),
            Ok(SensorModel::Hdl64e)
        );
        let e = super::super::sensor_model("lidar9000").unwrap_err();
        assert_eq!(e.name, "lidar9000");
        assert_eq!(e.known.len(), SensorModel::ALL.len());
        assert!(e.to_string().contains("not one of vlp16, vlp32c"), "{e}");
    }
}
