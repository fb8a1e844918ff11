//! ROS 2 bags in MCAP (feature `mcap`): `sensor_msgs/msg/PointCloud2` scans
//! posed by `tf2_msgs/msg/TFMessage` (`/tf`, `/tf_static`),
//! `nav_msgs/msg/Odometry` or `sensor_msgs/msg/NavSatFix`, all CDR-encoded.
//!
//! **Sources.** Each PointCloud2 topic is one source. When the PointCloud2
//! topics start with two or more different first components (`/car1/…`,
//! `/car2/…`), each of those is a vehicle namespace; otherwise the bag is one
//! vehicle at the root. A source is named after its namespace (`car1`, or the
//! bag's file stem at the root; the topic is appended when two sources would
//! share a name) unless [`McapOptions::names`] says otherwise. One bag per
//! vehicle is one source per bag.
//!
//! **Poses.** A scan's pose is `T_world_sensor` at the scan's header stamp,
//! chained through the transform graph from the message's `frame_id` to the
//! world frame ([`McapOptions::world_frame`], else the first of `map`,
//! `world`, `odom`, [`NAVSAT_WORLD`] that the sensor connects to). The graph of
//! a source holds the TFMessage, Odometry (edges `header.frame_id ←
//! child_frame_id`) and NavSatFix (edges [`NAVSAT_WORLD`] ← the fix's
//! `frame_id`) topics of its namespace (`/car1/tf`, `/car1/tf_static`,
//! `/car1/odom`, …), then those outside every vehicle namespace (`/tf`,
//! `/tf_static`, `/gps/fix`, …); a frame pair seen in the namespace wins. Dynamic edges are interpolated in
//! time; the *match residual* of a scan is how far (s) its stamp lies from the
//! nearest sample of a dynamic edge of its chain, warned about beyond
//! [`McapOptions::tolerance_s`].
//!
//! **NavSatFix.** WGS84 → local ENU (x east, y north, z up, metres) about
//! [`McapOptions::enu_origin`], else the bag's first valid fix; every source of
//! the bag shares it. Orientation is not measured by a fix: the heading is the
//! direction of travel between the neighbouring fixes (roll = pitch = 0), held
//! while the vehicle stands; this is reported as an assumption.
//!
//! **Streaming.** [`open_mcap`] reads the bag once for its topics, transforms
//! and scan stamps (point bytes are not kept); [`McapBag::scans`] reads it
//! again and yields one scan at a time, so memory is bounded by one message
//! (and one decompressed chunk). Errors name the file, the topic, the
//! message's index on its topic and the byte offset read so far.
//!
//! PointCloud2 fields, found by name:
//!
//! | field | types | becomes |
//! |---|---|---|
//! | `x`, `y`, `z` | float32 or float64 | positions (m, the message's `frame_id`) |
//! | `intensity`, else `reflectivity` | any number | `intensity`, as stored |
//! | `ring`, else `line` (Livox), else `channel` | any integer | `ring` |
//! | `time` (Velodyne) | float, s after the stamp | `time` |
//! | `t` (Ouster), `offset_time` (Livox) | integer, ns after the stamp | `time` |
//! | `timestamp` (Livox, Hesai) | float64, absolute: ns when > 10¹⁵, else s | `time` − stamp |
//!
//! Points at the origin (no return) or with a non-finite coordinate are dropped
//! and counted; `is_bigendian`, `point_step` and `row_step` padding are honoured.

mod cdr;
mod chunks;
mod navsat;
mod odometry;
mod pointcloud2;
mod tf;

use std::collections::{BTreeMap, HashMap};
use std::io::Read;
use std::path::{Path, PathBuf};

use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

pub use navsat::EnuOrigin;

use self::cdr::{Cdr, CdrError};
use self::chunks::Chunk;
use self::pointcloud2::Layout;
use self::tf::{TfGraph, TfSamples, Transform};
use super::checks::{check_poses_and_times, CheckParams, RecordingWarning};
use super::kitti::ReadReport;
use crate::deskew::{deskew, DeskewStats, PoseTrack};
use crate::{LidarError, PointCloud};

/// The frame NavSatFix positions are in: local ENU about the bag's origin.
pub const NAVSAT_WORLD: &str = "wgs84_enu";

const POINTCLOUD2: &str = "sensor_msgs/msg/PointCloud2";
const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";
const ODOMETRY: &str = "nav_msgs/msg/Odometry";
const NAVSATFIX: &str = "sensor_msgs/msg/NavSatFix";

/// `std_msgs/msg/Header`: stamp (ns) and frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Header<'a> {
    pub stamp_ns: i64,
    pub frame_id: &'a str,
}

pub(crate) fn read_header<'a>(r: &mut Cdr<'a>) -> Result<Header<'a>, CdrError> {
    let sec = r.i32("stamp.sec")? as i64;
    let nanosec = r.u32("stamp.nanosec")? as i64;
    let frame_id = r.string("frame_id")?;
    Ok(Header {
        stamp_ns: sec * 1_000_000_000 + nanosec,
        frame_id,
    })
}

/// Options of [`open_mcap`].
#[derive(Debug, Clone, PartialEq)]
pub struct McapOptions {
    /// PointCloud2 topics to read (empty: all of them).
    pub topics: Vec<String>,
    /// `(topic or namespace, source name)`: names of sources instead of the
    /// namespace's last component.
    pub names: Vec<(String, String)>,
    /// The world frame of the poses (default: the first of `map`, `world`,
    /// `odom`, [`NAVSAT_WORLD`] the sensor connects to).
    pub world_frame: Option<String>,
    /// Largest match residual (s) between a scan stamp and its poses without a
    /// warning; default 0.05.
    pub tolerance_s: f64,
    /// The ENU origin of NavSatFix poses (default: the bag's first valid fix).
    pub enu_origin: Option<EnuOrigin>,
    /// Limits of the pose and time checks.
    pub checks: CheckParams,
}

impl Default for McapOptions {
    fn default() -> Self {
        McapOptions {
            topics: Vec::new(),
            names: Vec::new(),
            world_frame: None,
            tolerance_s: 0.05,
            enu_origin: None,
            checks: CheckParams::default(),
        }
    }
}

/// One source of a bag: a PointCloud2 topic with its poses.
#[derive(Debug, Clone)]
pub struct McapSource {
    /// Source name (a folder name of the recording).
    pub name: String,
    /// The PointCloud2 topic.
    pub topic: String,
    /// The sensor frame (`frame_id` of the scans).
    pub frame_id: String,
    /// The world frame of [`McapSource::poses`].
    pub world_frame: String,
    /// Scan stamps (s since the Unix epoch, as in the bag).
    pub times: Vec<f64>,
    /// Sensor → world pose of each scan, at its stamp.
    pub poses: Vec<Isometry3<f64>>,
    /// Match residual of each scan (s, see the module doc).
    pub residuals_s: Vec<f64>,
    /// `true` if points carry a time (so they can be motion-compensated).
    pub has_point_time: bool,
    stamps_ns: Vec<i64>,
    track: Option<PoseTrack>,
}

/// An opened bag: its sources, poses and warnings; [`McapBag::scans`] streams the points.
#[derive(Debug, Clone)]
pub struct McapBag {
    /// The bag file.
    pub path: PathBuf,
    /// Sources in order of their first scan.
    pub sources: Vec<McapSource>,
    /// The ENU origin used for NavSatFix poses, when there were fixes.
    pub enu_origin: Option<EnuOrigin>,
    /// What the checks found, and what was assumed.
    pub warnings: Vec<RecordingWarning>,
    origin_ns: i64,
}

/// A scan as [`McapBag::scans`] yields it.
#[derive(Debug, Clone)]
pub struct McapScan {
    /// Index into [`McapBag::sources`].
    pub source: usize,
    /// Index of the scan in its source (its pose is `sources[source].poses[scan]`).
    pub scan: usize,
    /// The points, sensor frame (m); `time` holds offsets from the stamp (s).
    pub cloud: PointCloud,
    /// Points in the message and points dropped.
    pub report: ReadReport,
    /// Motion compensation, when done.
    pub deskew: Option<DeskewStats>,
}

struct ChannelInfo {
    topic: String,
    schema: String,
    encoding: String,
    count: usize,
}

/// A message as the stream hands it over.
struct Msg<'a> {
    topic: &'a str,
    schema: &'a str,
    log_time: u64,
    data: &'a [u8],
}

/// Reads an MCAP file front to back, one record at a time; chunks are
/// decompressed here ([`chunks::Chunk`]), not by the `mcap` crate.
struct Stream {
    path: PathBuf,
    file: std::fs::File,
    reader: LinearReader,
    chunk: Chunk,
    schemas: HashMap<u16, String>,
    channels: HashMap<u16, ChannelInfo>,
    consumed: u64,
}

impl Stream {
    fn open(path: &Path) -> Result<Stream, LidarError> {
        let file = std::fs::File::open(path).map_err(|e| LidarError::io(path, e))?;
        Ok(Stream {
            path: path.to_path_buf(),
            file,
            reader: LinearReader::new_with_options(
                LinearReaderOptions::default().with_emit_chunks(true),
            ),
            chunk: Chunk::new(),
            schemas: HashMap::new(),
            channels: HashMap::new(),
            consumed: 0,
        })
    }

    /// Hands the next message with a non-empty `data` to `f`; `None` at the end.
    fn next<R>(
        &mut self,
        mut f: impl FnMut(&Msg<'_>) -> Result<R, String>,
    ) -> Option<Result<R, LidarError>> {
        let malformed = |path: &Path, consumed: u64, what: String| {
            LidarError::malformed(path, format!("at or before byte {consumed}: {what}"))
        };
        loop {
            // The records of the chunk read last, before reading on.
            if let Some(r) = self.chunk.next_record() {
                let r = r
                    .map_err(|w| malformed(&self.path, self.consumed, w))
                    .map(|(op, body)| {
                        let mut records = Records {
                            path: &self.path,
                            consumed: self.consumed,
                            schemas: &mut self.schemas,
                            channels: &mut self.channels,
                        };
                        records.handle(op, body, &mut f)
                    });
                match r {
                    Ok(None) => continue,
                    Ok(Some(r)) => return Some(r),
                    Err(e) => return Some(Err(e)),
                }
            }
            let event = match self.reader.next_event()? {
                Ok(e) => e,
                Err(e) => {
                    let what = format!("not a readable MCAP file: {e}");
                    return Some(Err(malformed(&self.path, self.consumed, what)));
                }
            };
            match event {
                LinearReadEvent::ReadRequest(n) => {
                    let buf = self.reader.insert(n);
                    match self.file.read(buf) {
                        Ok(got) => {
                            self.reader.notify_read(got);
                            self.consumed += got as u64;
                        }
                        Err(e) => return Some(Err(LidarError::io(&self.path, e))),
                    }
                }
                LinearReadEvent::Record { opcode, data } if opcode == mcap::records::op::CHUNK => {
                    let loaded = match mcap::parse_record(opcode, data) {
                        Ok(Record::Chunk { header, data }) => self.chunk.load(&header, &data),
                        Ok(_) => Err("a chunk opcode without a chunk".into()),
                        Err(e) => Err(format!("bad chunk: {e}")),
                    };
                    if let Err(w) = loaded {
                        return Some(Err(malformed(&self.path, self.consumed, w)));
                    }
                }
                LinearReadEvent::Record { opcode, data } => {
                    let mut records = Records {
                        path: &self.path,
                        consumed: self.consumed,
                        schemas: &mut self.schemas,
                        channels: &mut self.channels,
                    };
                    if let Some(r) = records.handle(opcode, data, &mut f) {
                        return Some(r);
                    }
                }
            }
        }
    }
}

/// What a record updates (schemas, channels) or hands on (messages), wherever
/// it was read from: the file or a chunk.
struct Records<'s> {
    path: &'s Path,
    consumed: u64,
    schemas: &'s mut HashMap<u16, String>,
    channels: &'s mut HashMap<u16, ChannelInfo>,
}

impl Records<'_> {
    /// A message of a known schema goes to `f`; `None` for every other record.
    fn handle<R>(
        &mut self,
        opcode: u8,
        data: &[u8],
        f: &mut impl FnMut(&Msg<'_>) -> Result<R, String>,
    ) -> Option<Result<R, LidarError>> {
        let at = |what: String| {
            LidarError::malformed(
                self.path,
                format!("at or before byte {}: {what}", self.consumed),
            )
        };
        let record = match mcap::parse_record(opcode, data) {
            Ok(r) => r,
            Err(e) => return Some(Err(at(format!("bad record: {e}")))),
        };
        match record {
            Record::Schema { header, .. } => {
                self.schemas.insert(header.id, header.name);
            }
            Record::Channel(c) => {
                let schema = self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
                self.channels.entry(c.id).or_insert(ChannelInfo {
                    topic: c.topic,
                    schema,
                    encoding: c.message_encoding,
                    count: 0,
                });
            }
            Record::Message { header, data } => {
                let Some(ch) = self.channels.get_mut(&header.channel_id) else {
                    let what = format!("message on unknown channel {}", header.channel_id);
                    return Some(Err(at(what)));
                };
                let index = ch.count;
                ch.count += 1;
                let known = [POINTCLOUD2, TF_MESSAGE, ODOMETRY, NAVSATFIX];
                if !known.contains(&ch.schema.as_str()) {
                    return None;
                }
                if ch.encoding != "cdr" {
                    let what = format!(
                        "{} message {index}: encoding `{}`, not cdr",
                        ch.topic, ch.encoding
                    );
                    return Some(Err(at(what)));
                }
                let m = Msg {
                    topic: &ch.topic,
                    schema: &ch.schema,
                    log_time: header.log_time,
                    data: &data,
                };
                let r = f(&m).map_err(|what| {
                    format!(
                        "{} message {index} (log time {} ns): {what}",
                        m.topic, m.log_time
                    )
                });
                return Some(r.map_err(at));
            }
            _ => {}
        }
        None
    }
}

/// The first path component of a topic (`/car1/lidar/points` → `/car1`).
fn first_component(topic: &str) -> &str {
    let t = topic.strip_prefix('/').unwrap_or(topic);
    match t.find('/') {
        Some(i) => &topic[..i + (topic.len() - t.len())],
        None => "",
    }
}

/// The vehicle scope of a topic: its first component when that is a
/// vehicle's namespace, else the root `` (shared by every vehicle).
fn scope_of<'a>(topic: &'a str, vehicles: &[String]) -> &'a str {
    let f = first_component(topic);
    if vehicles.iter().any(|v| v == f) {
        f
    } else {
        ""
    }
}

struct ScanTopic {
    topic: String,
    frame_id: String,
    stamps_ns: Vec<i64>,
    has_time: bool,
}

/// Opens a bag: reads its topics, transforms and scan stamps (not the
/// points), builds each source's poses and runs the checks.
///
/// # Errors
///
/// Errors name the file, topic, message index and byte: [`LidarError::Io`]
/// if the file cannot be opened or read; [`LidarError::Malformed`] if it is
/// not a valid MCAP file (bad record, chunk or compression), a message does
/// not decode, a cloud topic changes its `frame_id`, there is no PointCloud2
/// message (on the selected topics), or a cloud's frame has no transform
/// chain to a world frame.
///
/// # Examples
///
/// ```
/// use cogrid_lidar::formats::mcap::{open_mcap, McapOptions};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/mcap/livox_two_vehicles.mcap");
/// let bag = open_mcap(path, &McapOptions::default())?;
/// for s in &bag.sources {
///     println!("{}: {} scans from {} in {}", s.name, s.times.len(), s.topic, s.world_frame);
/// }
/// assert_eq!(bag.sources.len(), 2);
/// let mut points = 0;
/// for scan in bag.scans(true)? {
///     let scan = scan?;
///     points += scan.cloud.len();
///     assert!(scan.deskew.is_some(), "Livox points carry their times");
/// }
/// assert_eq!(points, 7461 + 6782);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn open_mcap(path: impl AsRef<Path>, options: &McapOptions) -> Result<McapBag, LidarError> {
    let path = path.as_ref();
    let mut s = Stream::open(path)?;
    let mut clouds: Vec<ScanTopic> = Vec::new();
    let mut tf_by_topic: BTreeMap<String, TfSamples> = BTreeMap::new();
    let mut odom_by_topic: BTreeMap<String, TfSamples> = BTreeMap::new();
    let mut fixes: BTreeMap<String, Vec<navsat::Fix>> = BTreeMap::new();
    let mut warnings = Vec::new();
    let mut stamp_zero = Vec::new();
    let mut all_clouds = std::collections::BTreeSet::new();
    while let Some(r) = s.next(|m| {
        let e = |e: CdrError| e.to_string();
        match m.schema {
            POINTCLOUD2 => {
                all_clouds.insert(first_component(m.topic).to_string());
                if !options.topics.is_empty() && !options.topics.iter().any(|t| t == m.topic) {
                    return Ok(());
                }
                let c = pointcloud2::parse(m.data).map_err(e)?;
                let layout = Layout::of(&c)?;
                let k = match clouds.iter().position(|x| x.topic == m.topic) {
                    Some(k) => k,
                    None => {
                        clouds.push(ScanTopic {
                            topic: m.topic.to_string(),
                            frame_id: tf::strip(c.header.frame_id).to_string(),
                            stamps_ns: Vec::new(),
                            has_time: layout.has_time(),
                        });
                        clouds.len() - 1
                    }
                };
                let t = &mut clouds[k];
                if tf::strip(c.header.frame_id) != t.frame_id {
                    return Err(format!(
                        "frame_id `{}` differs from the topic's first `{}`",
                        c.header.frame_id, t.frame_id
                    ));
                }
                let stamp = if c.header.stamp_ns == 0 {
                    stamp_zero.push(m.topic.to_string());
                    m.log_time as i64
                } else {
                    c.header.stamp_ns
                };
                t.stamps_ns.push(stamp);
            }
            TF_MESSAGE => {
                let is_static = m.topic.ends_with("/tf_static");
                let samples = tf_by_topic.entry(m.topic.to_string()).or_default();
                for t in tf::parse(m.data).map_err(e)? {
                    samples.add(t, is_static);
                }
            }
            ODOMETRY => {
                let t = odometry::parse(m.data).map_err(e)?;
                odom_by_topic
                    .entry(m.topic.to_string())
                    .or_default()
                    .add(t, false);
            }
            NAVSATFIX => {
                let f = navsat::parse(m.data).map_err(e)?;
                fixes.entry(m.topic.to_string()).or_default().push(f);
            }
            _ => {}
        }
        Ok(())
    }) {
        r?;
    }
    if clouds.is_empty() {
        return Err(LidarError::malformed(
            path,
            if options.topics.is_empty() {
                "no sensor_msgs/msg/PointCloud2 message".to_string()
            } else {
                format!("no PointCloud2 message on {:?}", options.topics)
            },
        ));
    }
    stamp_zero.dedup();
    for t in stamp_zero {
        warnings.push(RecordingWarning::Assumed {
            source: t.clone(),
            what: "scans with a zero header stamp are timed by their log time".into(),
        });
    }
    let origin_ns = clouds[0].stamps_ns[0];
    // NavSatFix → ENU poses, one edge per fix topic.
    let enu_origin = options.enu_origin.or_else(|| {
        fixes
            .values()
            .flatten()
            .filter(|f| f.status >= 0)
            .min_by_key(|f| f.stamp_ns)
            .map(|f| EnuOrigin {
                lat_deg: f.lat_deg,
                lon_deg: f.lon_deg,
                alt_m: f.alt_m,
            })
    });
    let mut fix_by_topic: BTreeMap<String, TfSamples> = BTreeMap::new();
    if let Some(o) = enu_origin {
        for (topic, v) in &fixes {
            let good: Vec<&navsat::Fix> = v.iter().filter(|f| f.status >= 0).collect();
            let samples = fix_by_topic.entry(topic.clone()).or_default();
            for t in fix_poses(&o, &good) {
                samples.add(t, false);
            }
            warnings.push(RecordingWarning::Assumed {
                source: topic.clone(),
                what: format!(
                    "NavSatFix positions in ENU about lat {:.8}°, lon {:.8}°, alt {:.3} m; heading from the direction of travel, roll = pitch = 0; {} of {} fixes without a fix skipped",
                    o.lat_deg,
                    o.lon_deg,
                    o.alt_m,
                    v.len() - good.len(),
                    v.len()
                ),
            });
        }
    }
    let stem = path
        .file_stem()
        .map_or("mcap".into(), |s| s.to_string_lossy().into_owned());
    // Vehicles: the first components of the bag's PointCloud2 topics (selected
    // or not) when there are several, else one vehicle at the root.
    let mut vehicles: Vec<String> = all_clouds.into_iter().collect();
    if vehicles.len() < 2 {
        vehicles.clear();
    }
    let mut sources = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for c in clouds {
        let ns = scope_of(&c.topic, &vehicles);
        let given = options
            .names
            .iter()
            .find(|(k, _)| *k == c.topic || k.trim_end_matches('/') == ns)
            .map(|(_, v)| v.clone());
        let mut name = given.unwrap_or_else(|| match ns.rsplit('/').next() {
            Some(n) if !n.is_empty() => n.to_string(),
            _ => stem.clone(),
        });
        if names.contains(&name) {
            name = format!("{name}{}", c.topic.replace('/', "_"));
        }
        names.push(name.clone());
        // The vehicle's own topics first (a frame pair there wins), then the shared ones.
        let mut samples = TfSamples::default();
        for scope in [ns, ""] {
            for by in [&tf_by_topic, &odom_by_topic, &fix_by_topic] {
                for (topic, x) in by.iter() {
                    if scope_of(topic, &vehicles) == scope {
                        samples.merge_missing(x);
                    }
                }
            }
            if ns.is_empty() {
                break;
            }
        }
        let (graph, notes) = TfGraph::new(&samples, origin_ns);
        for what in notes {
            warnings.push(RecordingWarning::Assumed {
                source: name.clone(),
                what,
            });
        }
        let candidates: Vec<String> = match &options.world_frame {
            Some(w) => vec![w.clone()],
            None => ["map", "world", "odom", NAVSAT_WORLD]
                .map(String::from)
                .to_vec(),
        };
        let found = candidates
            .iter()
            .find_map(|w| graph.chain(&c.frame_id, w).map(|ch| (w.clone(), ch)));
        let Some((world, chain)) = found else {
            return Err(LidarError::malformed(
                path,
                format!(
                    "{}: no transform chain from `{}` to {} (frames in tf, odometry and fixes: {:?})",
                    c.topic,
                    c.frame_id,
                    candidates.join(" or "),
                    graph.frames()
                ),
            ));
        };
        let mut src = McapSource {
            name: name.clone(),
            topic: c.topic.clone(),
            frame_id: c.frame_id.clone(),
            world_frame: world,
            times: Vec::new(),
            poses: Vec::new(),
            residuals_s: Vec::new(),
            has_point_time: c.has_time,
            stamps_ns: c.stamps_ns.clone(),
            track: None,
        };
        for (k, &st) in c.stamps_ns.iter().enumerate() {
            let (pose, residual) = graph.at(&chain, st);
            if residual > options.tolerance_s {
                warnings.push(RecordingWarning::PoseTimeResidual {
                    source: name.clone(),
                    scan: k,
                    residual_s: residual,
                    tolerance_s: options.tolerance_s,
                });
            }
            src.times.push(st as f64 * 1e-9);
            src.poses.push(pose);
            src.residuals_s.push(residual);
        }
        if c.has_time {
            let ts = graph.sample_times(&chain);
            if ts.len() >= 2 {
                let poses = ts.iter().map(|&t| graph.at(&chain, t).0).collect();
                let times = ts.iter().map(|&t| (t - origin_ns) as f64 * 1e-9).collect();
                src.track = PoseTrack::new(times, poses).ok();
            }
        }
        warnings.extend(check_poses_and_times(
            &name,
            &src.times,
            &src.poses,
            &options.checks,
        ));
        sources.push(src);
    }
    Ok(McapBag {
        path: path.to_path_buf(),
        sources,
        enu_origin,
        warnings,
        origin_ns,
    })
}

/// ENU poses of fixes: position from the fix, heading from the neighbouring
/// fixes (held across stops; 0 = east when the vehicle never moves 0.2 m).
fn fix_poses(o: &EnuOrigin, fixes: &[&navsat::Fix]) -> Vec<Transform> {
    let p: Vec<[f64; 3]> = fixes
        .iter()
        .map(|f| o.to_enu(f.lat_deg, f.lon_deg, f.alt_m))
        .collect();
    let n = p.len();
    let mut yaw: Vec<Option<f64>> = (0..n)
        .map(|i| {
            let (a, b) = (p[i.saturating_sub(1)], p[(i + 1).min(n - 1)]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            (dx.hypot(dy) > 0.2).then(|| dy.atan2(dx))
        })
        .collect();
    let mut last = yaw.iter().flatten().next().copied().unwrap_or(0.0);
    for y in &mut yaw {
        match y {
            Some(v) => last = *v,
            None => *y = Some(last),
        }
    }
    fixes
        .iter()
        .zip(p)
        .zip(yaw)
        .map(|((f, p), y)| Transform {
            stamp_ns: f.stamp_ns,
            parent: NAVSAT_WORLD.to_string(),
            child: if f.frame.is_empty() {
                "gps".to_string()
            } else {
                f.frame.clone()
            },
            pose: Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                UnitQuaternion::from_euler_angles(0.0, 0.0, y.unwrap_or(0.0)),
            ),
        })
        .collect()
}

impl McapBag {
    /// Scans over all sources.
    pub fn len(&self) -> usize {
        self.sources.iter().map(|s| s.times.len()).sum()
    }

    /// `true` without scans (an opened bag always has one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Streams the scans of every source in file order, one message in memory
    /// at a time; motion-compensated to their stamps when `compensate` and the
    /// points carry times (the deskew stats say how far points moved).
    ///
    /// # Errors
    ///
    /// [`LidarError::Io`] if the bag's file cannot be opened again; the
    /// iterator's items carry the errors of reading each scan.
    pub fn scans(&self, compensate: bool) -> Result<McapScans<'_>, LidarError> {
        Ok(McapScans {
            bag: self,
            stream: Stream::open(&self.path)?,
            by_topic: self
                .sources
                .iter()
                .enumerate()
                .map(|(i, s)| (s.topic.clone(), i))
                .collect(),
            next_scan: vec![0; self.sources.len()],
            compensate,
        })
    }
}

/// The iterator of [`McapBag::scans`].
pub struct McapScans<'a> {
    bag: &'a McapBag,
    stream: Stream,
    by_topic: HashMap<String, usize>,
    next_scan: Vec<usize>,
    compensate: bool,
}

impl std::fmt::Debug for McapScans<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapScans")
            .field("path", &self.bag.path)
            .field("next_scan", &self.next_scan)
            .finish()
    }
}

impl Iterator for McapScans<'_> {
    type Item = Result<McapScan, LidarError>;

    fn next(&mut self) -> Option<Self::Item> {
        let (bag, by_topic, next_scan, compensate) = (
            self.bag,
            &self.by_topic,
            &mut self.next_scan,
            self.compensate,
        );
        loop {
            let r = self.stream.next(|m| {
                if m.schema != POINTCLOUD2 {
                    return Ok(None);
                }
                let Some(&si) = by_topic.get(m.topic) else {
                    return Ok(None);
                };
                let src = &bag.sources[si];
                let k = next_scan[si];
                if k >= src.stamps_ns.len() {
                    return Err("more scans than when the bag was opened".into());
                }
                next_scan[si] += 1;
                let c = pointcloud2::parse(m.data).map_err(|e| e.to_string())?;
                let layout = Layout::of(&c)?;
                let stamp = src.stamps_ns[k];
                let (mut cloud, dropped) = layout.decode(c.data, stamp as f64 * 1e-9);
                let deskew = match (&src.track, compensate) {
                    (Some(track), true) if cloud.time.len() == cloud.len() => Some(deskew(
                        &mut cloud,
                        (stamp - bag.origin_ns) as f64 * 1e-9,
                        track,
                        &Isometry3::identity(),
                    )),
                    _ => None,
                };
                Ok(Some(McapScan {
                    source: si,
                    scan: k,
                    cloud,
                    report: ReadReport {
                        points_in_file: layout.points(),
                        non_finite_dropped: dropped,
                    },
                    deskew,
                }))
            });
            match r? {
                Ok(Some(scan)) => return Some(Ok(scan)),
                Ok(None) => continue,
                Err(e) => return Some(Err(e)),
            }
        }
    }
}
