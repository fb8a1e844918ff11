//! The scores of `cogrid evaluate`: detection precision / recall / F1,
//! CLEAR MOT, IDF1 and HOTA from `cogrid-eval`, with every score that has no
//! defined value kept as `None` and a reason (printed "—", `null` in JSON),
//! never a made-up 1.

use std::collections::BTreeMap;

use cogrid_eval::{clear_mot, hota, identity, DetectionAccumulator, Gate, TrackingFrame};
use serde::Serialize;

use super::CliError;

/// Detection counts and scores (gated Hungarian per frame, counts summed over frames).
#[derive(Debug, Clone, Serialize)]
pub struct Detection {
    /// Matched pairs.
    pub tp: usize,
    /// Unmatched tracker objects.
    pub fp: usize,
    /// Unmatched reference objects.
    #[serde(rename = "fn")]
    pub fn_: usize,
    /// TP / (TP + FP).
    pub precision: Option<f64>,
    /// TP / (TP + FN).
    pub recall: Option<f64>,
    /// 2 TP / (2 TP + FP + FN).
    pub f1: Option<f64>,
    /// Mean distance of the matched pairs (m).
    pub mean_distance_m: Option<f64>,
}

/// CLEAR MOT (py-motmetrics conventions; see `cogrid_eval::clear_mot`).
#[derive(Debug, Clone, Serialize)]
pub struct Clear {
    /// `1 − (misses + switches + FP) / reference objects`.
    pub mota: Option<f64>,
    /// Mean matched distance (m; lower is better).
    pub motp_m: Option<f64>,
    /// Identity switches.
    pub switches: usize,
    /// Fragmentations.
    pub fragmentations: usize,
    /// Reference ids tracked in ≥ 80 % of their frames.
    pub mostly_tracked: usize,
    /// Tracked in [20 %, 80 %).
    pub partially_tracked: usize,
    /// Tracked in < 20 %.
    pub mostly_lost: usize,
    /// Matches without a switch.
    pub matches: usize,
    /// Misses.
    pub misses: usize,
    /// False positives.
    pub false_positives: usize,
    /// Distinct reference ids.
    pub reference_ids: usize,
}

/// Identity scores.
#[derive(Debug, Clone, Serialize)]
pub struct Ids {
    /// IDF1.
    pub idf1: Option<f64>,
    /// Identity precision.
    pub idp: Option<f64>,
    /// Identity recall.
    pub idr: Option<f64>,
    /// Identity true positives.
    pub idtp: usize,
    /// Identity false positives.
    pub idfp: usize,
    /// Identity false negatives.
    pub idfn: usize,
}

/// HOTA (TrackEval's algorithm, similarity `max(0, 1 − d / gate)`).
#[derive(Debug, Clone, Serialize)]
pub struct HotaScores {
    /// HOTA.
    pub hota: Option<f64>,
    /// Detection accuracy.
    pub det_a: Option<f64>,
    /// Association accuracy.
    pub ass_a: Option<f64>,
    /// Localisation accuracy.
    pub loc_a: Option<f64>,
}

/// Every score, with the reasons of the undefined ones.
#[derive(Debug, Clone, Serialize)]
pub struct Scores {
    /// Detection.
    pub detection: Detection,
    /// CLEAR MOT.
    pub clear_mot: Clear,
    /// Identity.
    pub identity: Ids,
    /// HOTA.
    pub hota: HotaScores,
    /// Score name → why it has no value.
    pub undefined: BTreeMap<String, String>,
}

fn div(n: usize, d: usize) -> Option<f64> {
    (d > 0).then(|| n as f64 / d as f64)
}

/// Scores `frames` with `gate` (metres, inclusive).
///
/// # Errors
///
/// [`CliError::Eval`] on an invalid gate or a non-finite position.
pub fn score(frames: &[TrackingFrame], gate: f64) -> Result<Scores, CliError> {
    let g = Gate::new(gate);
    g.validate()?;
    let mut acc = DetectionAccumulator::new(g)?;
    for f in frames {
        let t: Vec<[f64; 2]> = f.truth.iter().map(|o| [o.x, o.y]).collect();
        let h: Vec<[f64; 2]> = f.hypotheses.iter().map(|o| [o.x, o.y]).collect();
        acc.add_frame(f.frame, &t, &h)?;
    }
    let c = acc.counts();
    let total = acc.finish().total;
    let n_ref: usize = frames.iter().map(|f| f.truth.len()).sum();
    let n_hyp: usize = frames.iter().map(|f| f.hypotheses.len()).sum();
    let mut undefined = BTreeMap::new();
    let mut why = |name: &str, reason: &str| {
        undefined.insert(name.to_string(), reason.to_string());
    };
    let no_ref = "the reference has no object in the frames scored";
    let no_hyp = "the tracker has no object in the frames scored";
    let defined = n_ref > 0;
    let mut detection = Detection {
        tp: c.tp,
        fp: c.fp,
        fn_: c.fn_,
        precision: div(c.tp, c.tp + c.fp).filter(|_| defined),
        recall: div(c.tp, c.tp + c.fn_),
        f1: div(2 * c.tp, 2 * c.tp + c.fp + c.fn_).filter(|_| defined),
        mean_distance_m: total.mean_distance,
    };
    if !defined {
        for s in ["detection.precision", "detection.recall", "detection.f1"] {
            why(s, no_ref);
        }
        detection.recall = None;
    } else if n_hyp == 0 {
        why("detection.precision", no_hyp);
    }
    if detection.mean_distance_m.is_none() {
        why("detection.mean_distance_m", "no matched pair");
    }
    let m = clear_mot(frames, g)?;
    let clear = Clear {
        mota: m.mota,
        motp_m: m.motp,
        switches: m.num_switches,
        fragmentations: m.num_fragmentations,
        mostly_tracked: m.mostly_tracked,
        partially_tracked: m.partially_tracked,
        mostly_lost: m.mostly_lost,
        matches: m.num_matches,
        misses: m.num_misses,
        false_positives: m.num_false_positives,
        reference_ids: m.num_unique_objects,
    };
    if clear.mota.is_none() {
        why("clear_mot.mota", no_ref);
    }
    if clear.motp_m.is_none() {
        why("clear_mot.motp_m", "no matched pair");
    }
    let i = identity(frames, g)?;
    let ids = Ids {
        idf1: i.idf1.filter(|_| defined),
        idp: i.idp.filter(|_| defined),
        idr: i.idr,
        idtp: i.idtp,
        idfp: i.idfp,
        idfn: i.idfn,
    };
    for (name, v) in [
        ("identity.idf1", ids.idf1),
        ("identity.idp", ids.idp),
        ("identity.idr", ids.idr),
    ] {
        if v.is_none() {
            why(name, if defined { no_hyp } else { no_ref });
        }
    }
    let h = (defined && n_hyp > 0)
        .then(|| hota(frames, gate))
        .transpose()?;
    let hs = HotaScores {
        hota: h.as_ref().map(|h| h.hota),
        det_a: h.as_ref().map(|h| h.det_a),
        ass_a: h.as_ref().map(|h| h.ass_a),
        loc_a: h.as_ref().map(|h| h.loc_a),
    };
    if h.is_none() {
        why("hota", if defined { no_hyp } else { no_ref });
    }
    Ok(Scores {
        detection,
        clear_mot: clear,
        identity: ids,
        hota: hs,
        undefined,
    })
}

/// A score for the table: three decimals, or "—".
pub fn show(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.3}"))
}

impl Scores {
    /// The scores as a plain-text table.
    pub fn table(&self) -> String {
        let d = &self.detection;
        let c = &self.clear_mot;
        let i = &self.identity;
        let h = &self.hota;
        let mut s = String::new();
        s +=
            "detection    precision  recall   F1       TP      FP      FN      mean distance (m)\n";
        s += &format!(
            "             {:<10} {:<8} {:<8} {:<7} {:<7} {:<7} {}\n",
            show(d.precision),
            show(d.recall),
            show(d.f1),
            d.tp,
            d.fp,
            d.fn_,
            show(d.mean_distance_m)
        );
        s += "CLEAR MOT    MOTA       MOTP (m) switches fragm.  MT      PT      ML\n";
        s += &format!(
            "             {:<10} {:<8} {:<8} {:<7} {:<7} {:<7} {}\n",
            show(c.mota),
            show(c.motp_m),
            c.switches,
            c.fragmentations,
            c.mostly_tracked,
            c.partially_tracked,
            c.mostly_lost
        );
        s += "identity     IDF1       IDP      IDR\n";
        s += &format!(
            "             {:<10} {:<8} {}\n",
            show(i.idf1),
            show(i.idp),
            show(i.idr)
        );
        s += "HOTA         HOTA       DetA     AssA     LocA\n";
        s += &format!(
            "             {:<10} {:<8} {:<8} {}\n",
            show(h.hota),
            show(h.det_a),
            show(h.ass_a),
            show(h.loc_a)
        );
        for (k, why) in &self.undefined {
            s += &format!("  {k} — undefined: {why}\n");
        }
        s
    }
}
