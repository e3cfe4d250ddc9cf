#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# `omniprof capture` as a user runs it: capture.sh CASE OMNIPROF WORK [FAKE_CAMERA GENICAM_XML]
#   sim       a simulated capture with cloud; replayed back frame for frame
#   sigint    SIGINT mid-capture leaves a complete, readable dataset and exits 0
#   diskfull  a file-size limit (RLIMIT_FSIZE) mid-capture: clear error, what was written stays valid
#   fake      the GigE fake camera showing virtual-sensor frames (run inside netns_run.sh)
#   fake_exposure  --exposure auto converging on the fake camera from 10x too long and too short
set -u
case_name=$1 omniprof=$2 work=$3
fail() { echo "FAIL [$case_name]: $*" >&2; exit 1; }
# 60000: a 8192-byte datagram is charged 16 KiB against the loopback receive buffer, so 4 MB
# frames overflow it; see tests/integration/fake_gv_camera.hpp.
packet=60000
json_get() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
rows() { echo $(( $(wc -l < "$1/frames.csv") - 1 )); }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

case $case_name in
sim)
  "$omniprof" capture "sim:board?frames=12" --output d --cloud d/cloud.ply --json --quiet > out.json || fail "capture failed"
  [ "$(json_get out.json frames)" = 12 ] || fail "frames: $(cat out.json)"
  [ "$(json_get out.json profiles)" = 12 ] || fail "profiles"
  [ "$(json_get out.json dropped)" = 0 ] || fail "dropped"
  [ "$(json_get out.json incomplete)" = 0 ] || fail "incomplete"
  [ "$(json_get out.json points)" -gt 100 ] || fail "points"
  [ -s d/frames.raw ] && [ -s d/cloud.ply ] && [ -s d/sensor.json ] || fail "dataset files missing"
  [ "$(rows d)" = 12 ] || fail "frames.csv rows"
  "$omniprof" capture "replay:d" --output r --format pgm --json --quiet > replay.json || fail "replay failed"
  [ "$(json_get replay.json frames)" = 12 ] || fail "replayed frames"
  [ "$(ls r/frames | wc -l)" = 12 ] || fail "replayed images"
  "$omniprof" capture "sim:board?frames=2" --output badmcap --mcap x.ply 2>err.txt && fail "--mcap x.ply accepted"
  grep -q "mcap" err.txt || fail "error does not name mcap: $(cat err.txt)"
  [ ! -e badmcap ] && [ ! -e x.ply ] || fail "a refused --mcap left files behind"
  "$omniprof" capture "sim:board" --output bad --mode hardware 2>err.txt && fail "hardware mode on sim accepted"
  grep -q -- "--mode" err.txt || fail "error does not name --mode: $(cat err.txt)"
  # A YAML capture config: its acquisition options reach the source, a --set overrides one.
  printf 'acquisition:\n  frames: 3\n  rate: 50\n' > capture.yaml
  "$omniprof" capture "sim:board" --config capture.yaml --set frames=4 --output y --json --quiet > yaml.json \
      || fail "capture with a YAML config failed"
  [ "$(json_get yaml.json frames)" = 4 ] || fail "YAML acquisition options or --set not applied: $(cat yaml.json)"
  printf 'acquisition: [1, 2]\n' > bad.yaml
  "$omniprof" capture "sim:board" --config bad.yaml --output b 2>err.txt && fail "a list as acquisition accepted"
  grep -q "acquisition" err.txt || fail "the error does not name acquisition: $(cat err.txt)"
  ;;
sigint)
  "$omniprof" capture "sim:corridor?frames=100000&rate=20" --output d --json > out.json 2> progress.txt &
  pid=$!
  # Interrupt once recording is under way (progress lines come every second).
  for _ in $(seq 600); do [ "$(grep -c fps progress.txt 2>/dev/null)" -ge 3 ] && break; sleep 0.1; done
  kill -INT $pid
  wait $pid || fail "exit status $? after SIGINT"
  [ "$(json_get out.json stopped)" = True ] || fail "not reported as stopped: $(cat out.json)"
  n=$(json_get out.json frames)
  [ "$n" -gt 0 ] || fail "no frames before SIGINT"
  [ "$(rows d)" = "$n" ] || fail "frames.csv has $(rows d) rows, capture reported $n"
  grep -q "fps" progress.txt || fail "no progress line on stderr"
  "$omniprof" capture "replay:d" --output r --json --quiet > replay.json || fail "the stopped dataset does not replay"
  [ "$(json_get replay.json frames)" = "$n" ] || fail "replayed $(json_get replay.json frames) of $n"
  ;;
diskfull)
  # 6 MB per file: frames.raw reaches it after about 1.5 corridor frames of 2320 x 1728.
  prlimit --fsize=6000000 "$omniprof" capture "sim:corridor?frames=50" --output d --json --quiet > out.json 2> err.txt
  rc=$?
  [ $rc -ne 0 ] || fail "capture succeeded past the file-size limit"
  grep -qi "error" err.txt || fail "no error message: $(cat err.txt)"
  grep -q "intact" err.txt || fail "the message does not say what was kept: $(cat err.txt)"
  n=$(json_get out.json frames)
  [ "$n" -ge 1 ] && [ "$n" -lt 50 ] || fail "frames $n"
  [ "$(rows d)" = "$n" ] || fail "frames.csv has $(rows d) rows, capture reported $n"
  "$omniprof" capture "replay:d" --output r --format pgm --json --quiet > replay.json || fail "what was written does not replay"
  [ "$(json_get replay.json frames)" = "$n" ] || fail "replayed $(json_get replay.json frames) of $n"
  ;;
fake)
  fake=$4 xml=$5
  "$fake" board --frames 1 --xml "$xml" > fake.txt &
  fpid=$!
  for _ in $(seq 100); do grep -q ready fake.txt 2>/dev/null && break; sleep 0.1; done
  read -r _ w h < fake.txt || fail "the fake camera did not start"
  "$omniprof" capture "aravis:127.0.0.1?packet_socket=false&packet_size=$packet&width=$w&height=$h" --rate 5 \
      --frames 6 --output d --cloud d/cloud.ply --json --quiet > out.json || { kill $fpid; fail "capture failed"; }
  kill $fpid; wait $fpid
  [ "$(json_get out.json frames)" = 6 ] || fail "frames: $(cat out.json)"
  [ "$(json_get out.json profiles)" = 6 ] || fail "profiles"
  [ "$(rows d)" = 6 ] || fail "frames.csv rows"
  [ "$(json_get out.json source)" = "aravis:127.0.0.1" ] || fail "source"
  # What the camera reports about itself: its DeviceTemperature and the exposure it runs at.
  camera=$(python3 -c "import json; c=json.load(open('out.json'))['camera']; print(c['temperature_c'], c['exposure_us'] is not None)")
  [ "$camera" = "41.5 True" ] || fail "camera state: $camera"
  ;;
fake_exposure)
  # The fake renders with the exposure the driver sets (1000 us: the frames as simulated);
  # auto converges from 10x too long and from 10x too short within 15 frames.
  fake=$4 xml=$5
  # A dark pipe: the extractor's threshold is absolute, and 10x the exposure is 10x the ambient too.
  echo '{"render": {"ambient": 0.5}}' > dark.json
  "$fake" pipe --frames 4 --config dark.json --xml "$xml" --exposure-reference 1000 > fake.txt &
  fpid=$!
  for _ in $(seq 100); do grep -q ready fake.txt 2>/dev/null && break; sleep 0.1; done
  read -r _ w h < fake.txt || fail "the fake camera did not start"
  finals=""
  for start in 11000 110; do
    "$omniprof" capture "aravis:127.0.0.1?packet_socket=false&packet_size=$packet&width=$w&height=$h&exposure_us=$start" \
        --rate 10 --frames 60 --exposure auto --output "d$start" --json --quiet > "out$start.json" \
        || { kill $fpid; fail "capture from $start us failed"; }
    head -1 "d$start/frames.csv" | grep -q '^index,timestamp_ns,exposure_us,' || fail "frames.csv header"
    # From the 15th frame received whole on (a loaded host loses packets on loopback, and the
    # loop rightly ignores frames with gaps): within 10 % of where the loop ended (0: taken
    # while the setting changed, exposure unknown); the start was 10x off that.
    awk -F, -v start="$start" 'NR > 1 && $6 == "ok" { e[n++] = $3; if ($3 > 0) final = $3 } END {
        printf "from %s us: %d whole frames: first %s us, 15th %s us, final %s us\n", start, n, e[0], e[15], final
        if (n < 22 || (e[0] / final < 7 && final / e[0] < 7)) exit 1
        for (k = 15; k < n; ++k) if (e[k] > 0 && (e[k] > 1.1 * final || e[k] < final / 1.1)) exit 1
        for (k = 15; k < n; ++k) unknown += e[k] == 0
        if (unknown > 2) exit 1 }' "d$start/frames.csv" \
        || { kill $fpid; fail "no convergence from $start us: $(cut -d, -f3 "d$start/frames.csv" | tr '\n' ' ')"; }
    finals="$finals $(cut -d, -f3 "d$start/frames.csv" | grep -v '^0$' | tail -1)"
  done
  kill $fpid; wait $fpid
  # Both ends meet at the same exposure.
  echo "$finals" | awk '{ if ($1 / $2 > 1.15 || $2 / $1 > 1.15) exit 1 }' || fail "different end points:$finals"
  ;;
*) fail "unknown case" ;;
esac
echo "ok [$case_name]"
