#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# `omniprof capture` against the bare Aravis grab loop (aravis_grab) over loopback, run
# the same way in the same session (docs/performance.md, "Capture"):
#
#   benchmarks/capture_speed.sh BUILD_DIR [DURATION_S] [REPS] [CASES] [BUFFERS]
#
# A case is CAMERA:PACKET_SIZE:FRAME_RATE; CAMERA is `stock` (Aravis's fake with its own
# test pattern) or `corridor` (our fake showing virtual-sensor corridor frames); both at
# 2048 x 1728 Mono8; both use BUFFERS stream buffers (default: AravisConfig's 16). Per case the grab loop and capture alternate REPS times, so a change
# in machine load falls on both. Capture records the raw dataset and extracts every frame
# (corridor: also the cloud). Completed frames per second are taken the same way for both:
# (complete frames - 1) over the host time from the first complete frame to the last.
# Prints one JSON line per run, then one summary line per case: median fps of each side, and
# the median of the REPS pairs' ratios (the pairs alternate their order).
# CAPTURE_ARGS (environment) is appended to capture's command line, e.g. "--no-extract";
# PIN=1 keeps the fake camera and the app on separate CPUs (needs at least 2).
# Runs itself inside a private network namespace: nothing leaves loopback.
set -eu
if [ "${OMNIPROF_IN_NETNS:-}" != 1 ]; then
  exec env OMNIPROF_IN_NETNS=1 unshare -rn sh -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
fi
build=$(cd "$1" && pwd)
duration=${2:-10}
reps=${3:-3}
cases=${4:-"stock:1400:400 stock:8192:400 corridor:1400:400 corridor:8192:400 corridor:8192:50"}
buffers=${5:-16}
# PIN=1: the fake camera on CPU 0, the grab loop and capture on the others, as a real
# camera does its own work: what the app spends then cannot slow the camera down.
camera_cpu="" app_cpu=""
if [ "${PIN:-0}" = 1 ]; then
  last=$(($(nproc) - 1))
  camera_cpu="taskset -c 0" app_cpu="taskset -c 1-$last"
fi
omniprof=$build/apps/omniprof
grab=$build/benchmarks/aravis_grab
fake=$build/tests/omniprof_fake_camera
work=$(mktemp -d /tmp/omniprof_capture_speed.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
width=2048 height=1728

# The virtual sensor at 2048 x 1728 with the mirror centred, for both cameras' extraction.
"$omniprof" simulate corridor --frames 1 --output "$work/s" > /dev/null
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
s = json.load(open(f"{work}/s/sensor.json"))
s["camera"]["width"] = 2048
s["mirror"]["center"] = [1023.5, s["mirror"]["center"][1]]
json.dump(s, open(f"{work}/sensor.json", "w"))
json.dump({"scene": "corridor", "sensor": s}, open(f"{work}/sim.json", "w"))
PY

start_camera() {
  if [ "$1" = stock ]; then
    $camera_cpu arv-fake-gv-camera-0.8 -i 127.0.0.1 > "$work/fake.log" 2>&1 &
    camera_pid=$!
    sleep 1.5
  else
    $camera_cpu "$fake" corridor --frames 50 --config "$work/sim.json" > "$work/fake.log" &
    camera_pid=$!
    for _ in $(seq 300); do grep -q ready "$work/fake.log" 2>/dev/null && break; sleep 0.1; done
  fi
}

: > "$work/runs.jsonl"
run_grab() {
  $app_cpu "$grab" 127.0.0.1 --width $width --height $height --packet-size "$ps" --frame-rate "$rate" \
      --buffers "$buffers" --duration "$duration" > "$work/grab.json"
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); \
print(json.dumps({'run': 'grab', 'case': sys.argv[2], 'rep': int(sys.argv[3]), **d}))" "$work/grab.json" "$c" "$1" \
      | tee -a "$work/runs.jsonl"
}
run_capture() {
  rm -rf "$work/d"
  local cloud=()
  [ "$camera" = corridor ] && [[ "${CAPTURE_ARGS:-}" != *--no-extract* ]] && cloud=(--cloud "$work/d/cloud.ply")
  $app_cpu "$omniprof" capture "aravis:127.0.0.1?packet_socket=false&packet_size=$ps&width=$width&height=$height&buffer_count=$buffers&sensor=$work/sensor.json" \
      --rate "$rate" --duration "$duration" --output "$work/d" "${cloud[@]}" --json --quiet ${CAPTURE_ARGS:-} > "$work/out.json"
  python3 - "$c" "$work/out.json" "$work/d" "$1" <<'PY' | tee -a "$work/runs.jsonl"
import csv, json, sys
case, out, dataset, rep = sys.argv[1:5]
d = json.load(open(out))
rows = list(csv.DictReader(open(f"{dataset}/frames.csv")))
t = [int(r["host_timestamp_ns"]) for r in rows if r["status"] == "ok"]
fps = (len(t) - 1) / ((t[-1] - t[0]) * 1e-9) if len(t) > 1 else 0.0
keys = ("frames", "profiles", "points", "completed", "incomplete", "dropped", "underruns",
        "missing_packets", "queue_high_water", "spilled", "behind_high_water")
print(json.dumps({"run": "capture", "case": case, "rep": int(rep), "fps": round(fps, 3), "rows": len(rows),
                  **{k: d[k] for k in keys}}))
PY
}
for c in $cases; do
  IFS=: read -r camera ps rate <<< "$c"
  start_camera "$camera"
  # Pairs in the order AB, BA, AB, ...: a drift of the fake camera's own speed over the
  # minutes of a case falls on both sides alike.
  for rep in $(seq "$reps"); do
    if [ $((rep % 2)) = 1 ]; then run_grab "$rep"; run_capture "$rep"; else run_capture "$rep"; run_grab "$rep"; fi
  done
  kill "$camera_pid"; wait "$camera_pid" 2>/dev/null || true
done

python3 - "$work/runs.jsonl" <<'PY'
import json, statistics, sys
runs = [json.loads(line) for line in open(sys.argv[1])]
for case in dict.fromkeys(r["case"] for r in runs):
    g = [r for r in runs if r["case"] == case and r["run"] == "grab"]
    c = [r for r in runs if r["case"] == case and r["run"] == "capture"]
    fg = statistics.median(r["fps"] for r in g)
    fc = statistics.median(r["fps"] for r in c)
    # The ratio of each adjacent pair, then their median.
    grab_of = {r["rep"]: r["fps"] for r in g}
    pair = [r["fps"] / grab_of[r["rep"]] for r in c if grab_of.get(r["rep"])]
    # Frames the app itself lost: delivered but not recorded, recorded but not extracted.
    lost = sum((r["completed"] + r["incomplete"] - r["frames"]) + (r["frames"] - r["profiles"]) for r in c)
    print(json.dumps({"summary": case, "grab_fps": round(fg, 2), "capture_fps": round(fc, 2),
                      "ratio": round(statistics.median(pair), 3) if pair else None,
                      "pair_ratios": [round(x, 3) for x in pair],
                      "grab_failed": sum(r["failed"] for r in g), "capture_incomplete": sum(r["incomplete"] for r in c),
                      "capture_underruns": sum(r["underruns"] for r in c), "spilled": sum(r["spilled"] for r in c),
                      "lost_by_app": lost}))
PY
