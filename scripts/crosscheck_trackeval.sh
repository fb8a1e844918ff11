#!/usr/bin/env bash
# Cross-check of `cogrid evaluate` against TrackEval (HOTA, CLEAR, Identity)
# and py-motmetrics (CLEAR MOT, IDF1) on an exported pair: a short simulation
# (default 5 s), its exact truth exported as MOTChallenge CSV (the ground
# truth) and the run's pseudo ground truth exported the same way (the
# "tracker"). Every tool scores the same centres with the same 2 m gate:
#   - py-motmetrics: Euclidean distances, pairs beyond the gate forbidden (NaN);
#   - TrackEval HOTA: similarity max(0, 1 - d / gate) (what cogrid uses);
#   - TrackEval CLEAR / Identity: similarity 1 - d / (2 gate), so their fixed
#     0.5 threshold is the same 2 m gate.
# Fails unless the values that follow the same convention agree to 1e-6.
# Conventions that differ (printed, not compared): TrackEval's mostly tracked
# is > 80 % (py-motmetrics and cogrid: >= 80 %); TrackEval's MOTP is a
# similarity, cogrid's and py-motmetrics' a distance in metres; TrackEval's
# CLEAR matching maximises summed similarity, py-motmetrics and cogrid
# maximise the number of matches first.
#
#   scripts/crosscheck_trackeval.sh [DURATION_S]
#
# COGRID=path/to/cogrid uses that binary; otherwise it is built (release).
# TrackEval and py-motmetrics are installed into a temporary venv (removed at exit).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
duration="${1:-5}"
if [ -z "${COGRID:-}" ]; then
  cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin cogrid
  COGRID="${CARGO_TARGET_DIR:-$root/target}/release/cogrid"
fi
# An absolute path: the script works in a temporary folder.
case "$COGRID" in /*) ;; *) COGRID="$PWD/$COGRID" ;; esac
if [ ! -x "$COGRID" ]; then
  echo "crosscheck: no cogrid binary at $COGRID" >&2
  exit 1
fi
work="$(mktemp -d /tmp/cogrid-crosscheck.XXXXXX)"
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install -q trackeval motmetrics numpy scipy
cd "$work"
"$COGRID" simulate --duration "$duration" --out s 2>/dev/null
"$COGRID" run s --out o --quiet >/dev/null
"$COGRID" export s/truth --format mot --out gt.txt >/dev/null 2>&1
"$COGRID" export o --format mot --out trk.txt >/dev/null 2>&1
"$COGRID" evaluate --reference s/truth --tracker trk.txt --format mot --json ours.json >/dev/null
"$work/venv/bin/python" - <<'PY'
import json, sys, warnings
import numpy as np
warnings.filterwarnings("ignore")
import motmetrics as mm
from trackeval.metrics import HOTA, CLEAR, Identity

GATE = 2.0
gt = np.loadtxt("gt.txt", delimiter=",", ndmin=2)
tr = np.loadtxt("trk.txt", delimiter=",", ndmin=2)
f0, f1 = int(gt[:, 0].min()), int(gt[:, 0].max())
frames = range(f0, f1 + 1)
tr = tr[(tr[:, 0] >= f0) & (tr[:, 0] <= f1)]
def at(a, f):
    m = a[:, 0] == f
    return a[m, 1].astype(int), a[m, 7:9]
def dist(g, h):
    return np.linalg.norm(g[:, None, :] - h[None, :, :], axis=2) if len(g) and len(h) else np.zeros((len(g), len(h)))

acc = mm.MOTAccumulator(auto_id=True)
gid = {i: k for k, i in enumerate(np.unique(gt[:, 1].astype(int)))}
tid = {i: k for k, i in enumerate(np.unique(tr[:, 1].astype(int)))} if len(tr) else {}
data = dict(num_timesteps=len(frames), num_gt_ids=len(gid), num_tracker_ids=len(tid),
            num_gt_dets=0, num_tracker_dets=0, gt_ids=[], tracker_ids=[], similarity_scores=[])
sim_clear = []
for f in frames:
    gi, gp = at(gt, f); hi, hp = at(tr, f)
    d = dist(gp, hp)
    acc.update(gi.tolist(), hi.tolist(), np.where(d <= GATE, d, np.nan))
    data["gt_ids"].append(np.array([gid[i] for i in gi], int))
    data["tracker_ids"].append(np.array([tid[i] for i in hi], int))
    data["num_gt_dets"] += len(gi); data["num_tracker_dets"] += len(hi)
    data["similarity_scores"].append(np.maximum(0.0, 1.0 - d / GATE))
    sim_clear.append(np.maximum(0.0, 1.0 - d / (2 * GATE)))
mh = mm.metrics.create()
s = mh.compute(acc, metrics=["mota", "motp", "idf1", "num_switches", "mostly_tracked",
                             "num_fragmentations", "num_misses", "num_false_positives"], name="x")
h = HOTA().eval_sequence(data)
cdata = dict(data, similarity_scores=sim_clear)
c = CLEAR({"PRINT_CONFIG": False}).eval_sequence(cdata)
i = Identity({"PRINT_CONFIG": False}).eval_sequence(cdata)
ours = json.load(open("ours.json"))
o = lambda *k: (lambda v: v)(ours[k[0]][k[1]])
rows = [  # name, cogrid, py-motmetrics, TrackEval, compared?
    ("MOTA", o("clear_mot", "mota"), s["mota"]["x"], c["MOTA"], True),
    ("MOTP (m; TrackEval: similarity)", o("clear_mot", "motp_m"), s["motp"]["x"], c["MOTP"], "mm"),
    ("ID switches", o("clear_mot", "switches"), s["num_switches"]["x"], c["IDSW"], True),
    ("misses", o("clear_mot", "misses"), s["num_misses"]["x"], c["CLR_FN"], True),
    ("false positives", o("clear_mot", "false_positives"), s["num_false_positives"]["x"], c["CLR_FP"], True),
    ("fragmentations", o("clear_mot", "fragmentations"), s["num_fragmentations"]["x"], c["Frag"], "mm"),
    ("mostly tracked (>= vs > 0.8)", o("clear_mot", "mostly_tracked"), s["mostly_tracked"]["x"], c["MT"], "mm"),
    ("IDF1", o("identity", "idf1"), s["idf1"]["x"], i["IDF1"], True),
    ("HOTA", o("hota", "hota"), None, float(np.mean(h["HOTA"])), "te"),
    ("DetA", o("hota", "det_a"), None, float(np.mean(h["DetA"])), "te"),
    ("AssA", o("hota", "ass_a"), None, float(np.mean(h["AssA"])), "te"),
    ("LocA", o("hota", "loc_a"), None, float(np.mean(h["LocA"])), "te"),
]
bad, worst = 0, 0.0
print(f"{'metric':34} {'cogrid':>12} {'py-motmetrics':>14} {'TrackEval':>12}  compared")
for name, a, m, t, cmp in rows:
    fm = lambda v: "-" if v is None else f"{float(v):.9f}".rstrip("0").rstrip(".")
    against = {True: [m, t], "mm": [m], "te": [t]}[cmp]
    diffs = [abs(float(a) - float(v)) for v in against]
    worst = max([worst] + diffs)
    ok = all(d <= 1e-6 for d in diffs)
    bad += not ok
    which = {True: "both", "mm": "py-motmetrics", "te": "TrackEval"}[cmp]
    print(f"{name:34} {fm(a):>12} {fm(m):>14} {fm(t):>12}  {which}{'' if ok else '  DIFFERS'}")
print(f"frames {f0}-{f1}, {data['num_gt_dets']} truth and {data['num_tracker_dets']} tracker objects; largest difference {worst:.2e}")
sys.exit(1 if bad else 0)
PY
echo "crosscheck: $(( $(date +%s) - start )) s (binary given or built beforehand)"
