#!/usr/bin/env bash
# Peak memory against the run's length: the long-drive scenario (the default
# rig: three vehicles and a roadside unit, simulated in memory; overlap-free
# at any length, unlike the 50 s default scenario) run for 250, 1100 and
# 6000 frames (25, 110 and 600 s at 10 Hz) with the default configuration,
# or the configuration given as $CONFIG ($SCENARIO for another scenario). Prints frames, wall
# time, frames per second and peak RSS (the report's VmHWM) per run.
#
#   bash scripts/memory_profile.sh            # 250, 1100, 6000 frames
#   FRAMES="250 1100" bash scripts/memory_profile.sh
#   CONFIG=my.toml bash scripts/memory_profile.sh
#
# The 6000-frame run takes about a quarter of an hour on 2 cores. Not a
# test: timings and memory are machine-dependent.
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${FRAMES:-"250 1100 6000"}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
cargo build --release --example collaborative_mapping >/dev/null
BIN="${CARGO_TARGET_DIR:-$PWD/target}/release/examples/collaborative_mapping"
printf '%8s %10s %9s %12s\n' frames wall_s frames/s peak_rss_MiB
for n in $FRAMES; do
  d=$(python3 -c "print($n / 10)")
  args=(--scenario "${SCENARIO:-crates/sim/scenarios/long_drive.toml}" --duration "$d" --out "$OUT/run_$n")
  if [[ -n "${CONFIG:-}" ]]; then args+=(--config "$CONFIG"); fi
  start=$(date +%s.%N)
  "$BIN" "${args[@]}" >"$OUT/run_$n.log" 2>&1
  end=$(date +%s.%N)
  python3 - "$OUT/run_$n/metrics.json" "$start" "$end" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
rss = (m.get("peak_rss_bytes") or 0) / 2**20
print(f"{m['frames']:8d} {wall:10.1f} {m['frames'] / wall:9.1f} {rss:12.0f}")
PY
done
echo "logs and outputs in $OUT"
