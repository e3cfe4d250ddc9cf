#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Bad input and faults as a user meets them (issue 15): bad_inputs.sh CASE OMNIPROF WORK
#   overlap   an output that is, holds or lies inside the replayed dataset is refused, input intact
#   stale     --overwrite replaces the whole dataset: no old frame_poses.csv or truth.json survives,
#             even when the new capture records nothing
#   bounds    --threads beyond the maximum, /dev/zero as a cloud or sensor file: clear errors, no debris
#   outputs   every output checked before any work: a bad --overlay/--cloud/--mcap leaves nothing
#   diskfull  simulate on a full disk leaves no half dataset; the next run needs no --overwrite
#   signals   process (also while --refine refines, simulate, and calibrate mount while it solves) on
#             SIGINT/SIGTERM/SIGHUP: exit 128+N, no output, no temporary; SIGKILL's temporary is
#             removed by the next run
set -u
case_name=$1 omniprof=$2 work=$3
fail() { echo "FAIL [$case_name]: $*" >&2; exit 1; }
json_get() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
# Runs a command that must fail; its stderr must hold the given text.
refused() {
  local text=$1
  shift
  "$@" > /dev/null 2> err.txt && fail "accepted: $*"
  grep -qF -- "$text" err.txt || fail "'$*': the error does not say '$text': $(cat err.txt)"
}
# Fails when anything but the named entries is in the folder (hidden ones included).
only() {
  local dir=$1
  shift
  local have want
  have=$(ls -A "$dir" | sort | tr '\n' ' ')
  want=$([ $# -gt 0 ] && printf '%s\n' "$@" | sort | tr '\n' ' ')
  [ "$have" = "$want" ] || fail "$dir holds '$have', expected '$want'"
}
fingerprint() { (cd "$1" && find . -type f | sort | xargs md5sum); }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

case $case_name in
overlap)
  "$omniprof" capture "sim:board?frames=3" --output x --format png --quiet || fail "capture failed"
  mkdir z && "$omniprof" capture "sim:board?frames=3" --output z/d --quiet || fail "capture failed"
  before_x=$(fingerprint x) before_z=$(fingerprint z)
  refused "overlaps the replayed dataset" "$omniprof" capture replay:x --output x --overwrite --format png --quiet
  refused "overlaps the replayed dataset" "$omniprof" capture replay:x/ --output ./x --overwrite --quiet
  refused "overlaps the replayed dataset" "$omniprof" capture replay:x --output x/sub --quiet
  refused "overlaps the replayed dataset" "$omniprof" capture replay:z/d --output z --overwrite --quiet
  grep -qF -- "error: output:" err.txt || fail "the error does not name the output: $(cat err.txt)"
  [ "$(fingerprint x)" = "$before_x" ] && [ "$(fingerprint z)" = "$before_z" ] || fail "the input changed"
  only . x z err.txt
  "$omniprof" capture replay:x --output y --quiet || fail "a replay into another folder failed"
  ;;
stale)
  "$omniprof" simulate corridor --frames 3 --format raw --output S > /dev/null || fail "simulate failed"
  "$omniprof" capture "sim:corridor?frames=3" --odometry csv:S/odometry.csv --output D --quiet || fail "capture"
  [ -e D/frame_poses.csv ] || fail "the odometry capture wrote no frame_poses.csv"
  "$omniprof" capture "sim:corridor?frames=3" --output D --overwrite --quiet || fail "overwrite failed"
  [ -e D/frame_poses.csv ] && fail "the old frame_poses.csv survived --overwrite"
  "$omniprof" process D --output c.ply --json > p.json || fail "process failed"
  [ "$(json_get p.json skipped_frames)" = 0 ] || fail "frames skipped after the overwrite: $(cat p.json)"
  "$omniprof" capture "sim:board?frames=2" --output S --overwrite --quiet || fail "overwrite failed"
  [ -e S/truth.json ] && fail "the old truth.json survived --overwrite"
  # A capture that records nothing (its first frame meets the file-size limit) still
  # replaces the old dataset, and leaves nothing of it beside the folder.
  prlimit --fsize=100000 "$omniprof" capture "sim:corridor?frames=2" --output S --overwrite --quiet 2> err.txt \
      && fail "capture succeeded past the file-size limit"
  [ "$(wc -l < S/frames.csv)" = 1 ] || fail "frames.csv of the failed capture: $(cat S/frames.csv)"
  only . S D c.ply p.json err.txt
  ;;
bounds)
  "$omniprof" capture "sim:board?frames=2" --output d --quiet || fail "capture failed"
  for n in 257 100000 -1; do
    refused "threads: must be between 0 (one per core) and 256" "$omniprof" process d --threads $n --output c.ply
  done
  "$omniprof" process d --threads 256 --output c.ply > /dev/null || fail "the documented maximum failed"
  ln -s /dev/zero zero.ply && ln -s /dev/zero zero.pcd && ln -s /dev/zero zero.obj
  for f in zero.ply zero.pcd zero.obj; do
    refused "not a regular file" timeout 60 "$omniprof" view $f --output v.png
  done
  refused "/dev/zero" timeout 60 "$omniprof" process d --sensor /dev/zero --output c2.ply
  printf 'ply\nformat binary_little_endian 1.0\nelement vertex 658812288346769701\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > huge.ply
  refused "element vertex 658812288346769701 is more than" "$omniprof" view huge.ply --output v.png
  sed 's/658812288346769701/-5/' huge.ply > minus.ply
  refused "element vertex '-5' is not a count" "$omniprof" view minus.ply --output v.png
  only . d c.ply zero.ply zero.pcd zero.obj huge.ply minus.ply err.txt
  ;;
outputs)
  "$omniprof" simulate board --frames 1 --output b > /dev/null || fail "simulate failed"
  frame=$(ls b/frames/* | head -1)
  refused "no/such/dir/o.png" "$omniprof" extract "$frame" --sensor b/sensor.json --output ok.csv --overlay no/such/dir/o.png
  refused "no/such/ok.csv" "$omniprof" extract "$frame" --sensor b/sensor.json --output no/such/ok.csv --overlay o.png
  refused "x.xyz" "$omniprof" capture "sim:board?frames=2" --output c1 --cloud x.xyz --quiet
  refused "no/x.ply" "$omniprof" capture "sim:board?frames=2" --output c2 --cloud no/x.ply --quiet
  refused "no/x.mcap" "$omniprof" capture "sim:board?frames=2" --output c3 --mcap no/x.mcap --quiet
  refused "no/x.ply" "$omniprof" process b --output c.ply --output no/x.ply
  only . b err.txt
  "$omniprof" capture "sim:board?frames=2" --output c4 --cloud c4/cloud.ply --quiet || fail "a cloud in the dataset failed"
  [ -s c4/cloud.ply ] || fail "no cloud in the dataset folder"
  ;;
diskfull)
  # 6 MB per file: frames.raw reaches it after about 1.5 corridor frames of 2320 x 1728.
  prlimit --fsize=6000000 "$omniprof" simulate corridor --frames 4 --format raw --output d > /dev/null 2> err.txt \
      && fail "simulate succeeded past the file-size limit"
  grep -qi "error" err.txt || fail "no error message: $(cat err.txt)"
  only . err.txt
  "$omniprof" simulate board --frames 2 --output d > /dev/null || fail "the next run was refused"
  before=$(fingerprint d)
  prlimit --fsize=100000 "$omniprof" simulate corridor --frames 2 --format raw --output d --overwrite > /dev/null 2>&1 \
      && fail "simulate succeeded past the file-size limit"
  [ "$(fingerprint d)" = "$before" ] || fail "a failed --overwrite damaged the old dataset"
  only . d err.txt
  ;;
signals)
  # A dataset slow enough to interrupt: one corridor frame, 300 times (no odometry: all processed).
  # (And one of 120 for --refine.)
  "$omniprof" simulate corridor --frames 1 --output base > /dev/null || fail "simulate failed"
  repeat_frame() {
    mkdir -p "$1/frames" && cp base/sensor.json "$1/"
    echo "index,timestamp_ns,host_timestamp_ns,status,bit_depth" > "$1/frames.csv"
    for i in $(seq 0 $(($2 - 1))); do
      ln base/frames/00000000.png "$1/frames/$(printf %08d "$i").png"
      echo "$i,$((i * 40000000)),$((i * 40000000)),ok,8" >> "$1/frames.csv"
    done
  }
  repeat_frame big 300
  repeat_frame mid 120
  mkdir out
  wait_for_temporary() {
    for _ in $(seq 600); do compgen -G "out/.c.ply.tmp-*" > /dev/null && return 0; sleep 0.1; done
    fail "no temporary file appeared"
  }
  # Waits for the run that got SIG$1; its exit status must be 128 + N and err.txt match $2.
  ended_by() {
    wait $pid
    local rc=$?
    [ $rc = $((128 + $(kill -l $1))) ] || fail "SIG$1: exit status $rc: $(cat err.txt)"
    grep -q "$2" err.txt || fail "the message does not say '$2': $(cat err.txt)"
    only out
  }
  for sig in INT TERM HUP; do
    "$omniprof" process big --threads 1 --output out/c.ply 2> err.txt &
    pid=$!
    wait_for_temporary
    kill -$sig $pid
    ended_by $sig "SIG$sig"
  done
  # process --refine in its refinement stage: the signal follows its "refining" line at once
  # (stderr through a pipe, no polling), while the refiner works on the 120 frames.
  mkfifo stages
  for sig in INT TERM HUP; do
    "$omniprof" process mid --threads 2 --output out/c.ply --refine 2> stages &
    pid=$!
    exec 3< stages
    while read -r line <&3; do [[ $line == refining* ]] && break; done
    kill -$sig $pid
    cat <&3 > err.txt
    exec 3<&-
    ended_by $sig "SIG$sig: interrupted while refining the trajectory"
  done
  # calibrate mount in its solve (a short L corridor, the mount 15 mm off: several rounds).
  echo '{"lcorridor": {"first_leg": 2.0, "second_leg": 2.0}, "drive": {"frame_spacing": 0.01}}' > short.json
  "$omniprof" simulate lcorridor --output turn --format pgm --config short.json > /dev/null || fail "simulate failed"
  python3 -c "import json; s = json.load(open('turn/sensor.json')); s['mount']['translation'][1] += 0.015
json.dump(s, open('perturbed.json', 'w'))"
  "$omniprof" calibrate mount turn --sensor perturbed.json --min-gap 50 --output out/m.json 2> stages &
  pid=$!
  exec 3< stages
  while read -r line <&3; do [[ $line == calibrating* ]] && break; done
  kill -INT $pid
  cat <&3 > err.txt
  exec 3<&-
  ended_by INT "SIGINT: interrupted while calibrating the mount"
  rm -r stages turn
  "$omniprof" process big --threads 1 --output out/c.ply 2> err.txt &
  pid=$!
  wait_for_temporary
  kill -KILL $pid
  wait $pid
  compgen -G "out/.c.ply.tmp-*" > /dev/null || fail "SIGKILL left no temporary (nothing to clean)"
  "$omniprof" process base --output out/c.ply > /dev/null || fail "the next run failed"
  only out c.ply
  # simulate: the staged folder goes with the signal, and an old dataset at the output stays.
  before=$(fingerprint base)
  "$omniprof" simulate corridor --frames 300 --output base --overwrite 2> err.txt &
  pid=$!
  for _ in $(seq 600); do [ -n "$(ls .base.tmp-*/frames 2> /dev/null)" ] && break; sleep 0.1; done
  kill -TERM $pid
  wait $pid
  rc=$?
  [ $rc = 143 ] || fail "simulate on SIGTERM: exit status $rc: $(cat err.txt)"
  grep -q "SIGTERM" err.txt || fail "the message does not name SIGTERM: $(cat err.txt)"
  compgen -G ".base.tmp-*" > /dev/null && fail "simulate left its staged folder"
  [ "$(fingerprint base)" = "$before" ] || fail "an interrupted simulate --overwrite changed the old dataset"
  ;;
*) fail "unknown case" ;;
esac
echo "ok [$case_name]"
