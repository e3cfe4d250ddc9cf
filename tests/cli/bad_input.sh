#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Bad input as an adversarial user gives it (issue 15), one family a case:
#   usage     unknown subcommands and options: `omniprof: error:`, exit 2, the nearest valid name;
#             --json adds {"error", "key"} on stdout
#   values    numeric options: NaN, negative, out of range, inverted: exit 2 naming the option and
#             the allowed values in words; every numeric option of every subcommand is tried
#   messages  damaged datasets and files the program names correctly (exit 1)
#   friction  simulate's progress line on a terminal only; calibrate mirror --live's promise
# bad_input.sh CASE OMNIPROF WORK
set -u
case_name=$1 omniprof=$2 work=$3
fail() { echo "FAIL [$case_name]: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

# expect STATUS REGEX ARGS...: omniprof ARGS exits STATUS and its stderr matches REGEX.
expect() {
  local status=$1 pattern=$2
  shift 2
  "$omniprof" "$@" > out.txt 2> err.txt < /dev/null
  local rc=$?
  [ "$rc" = "$status" ] || fail "omniprof $*: exit $rc, expected $status: $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "omniprof $*: stderr does not match '$pattern': $(cat err.txt)"
  grep -q "^omniprof: error: " err.txt || fail "omniprof $*: not an 'omniprof: error:' message: $(cat err.txt)"
}

case $case_name in
usage)
  expect 2 "unknown subcommand 'desing' of 'omniprof'; did you mean 'design'\?" desing
  expect 2 "unknown subcommand 'mirorr' of 'calibrate'; did you mean 'mirror'\?" calibrate mirorr
  expect 2 "unknown option '--ouput' of 'design'; did you mean '--output'|unknown option '--ouput' of 'design'" design --ouput x
  expect 2 "unknown option '--ouput' of 'process'; did you mean '--output'\?" process ds --ouput x.ply
  expect 2 "unknown option '--treshold' of 'calibrate mirror'; did you mean '--threshold'\?" calibrate mirror ds --treshold 3
  expect 2 "unknown option '--frams' of 'simulate'; did you mean '--frames'\?" simulate mirror -o s --frams=3
  expect 2 "--max-range: 'abc' is not a number" design --max-range abc
  expect 2 "--output is required" process ds
  expect 2 "--bit-depth" simulate mirror -o s --bit-depth 10
  # With --json a usage error and a runtime error are also one JSON object on stdout.
  expect 2 "--max-range" design --max-range abc --json
  python3 - out.txt <<'PY' || fail "usage error with --json: $(cat out.txt)"
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["key"] == "--max-range" and "not a number" in doc["error"], doc
PY
  expect 2 "--ouput" design --ouput x --json
  python3 -c "import json,sys; d=json.load(open('out.txt')); assert d['key']=='--ouput', d" || fail "$(cat out.txt)"
  expect 1 "max-error" design --max-error 1e-7 --json
  python3 -c "import json,sys; d=json.load(open('out.txt')); assert d['key']=='max-error' and 'no mirror' in d['error'], d" \
      || fail "runtime error with --json: $(cat out.txt)"
  expect 1 "does not exist|cannot|no such" process no-such-dataset --output x.ply --json
  python3 -c "import json,sys; d=json.load(open('out.txt')); assert d['error'] and 'key' in d, d" \
      || fail "runtime error without a key, --json: $(cat out.txt)"
  # Without --json stdout stays empty on an error.
  expect 2 "unknown option" design --bogus
  [ ! -s out.txt ] || fail "stdout not empty without --json: $(cat out.txt)"
  ;;
values)
  # The cases of the issue, each naming its option and what it allows.
  expect 2 "--threshold: nan is not a finite number: allowed from 0 to 65535" calibrate mirror ds --threshold nan
  expect 2 "--threshold: -5 is out of range: allowed from 0 to 65535" calibrate mirror ds --threshold -5
  expect 2 "--max-residual: -1 is out of range: allowed above 0" calibrate mirror ds --max-residual -1
  expect 2 "--min-segments: -3 is out of range: allowed at least 3" calibrate params ds --target-length 0.3 --output o.json --min-segments -3
  expect 2 "--roi: 500 500 100 100 is empty" calibrate params ds --target-length 0.3 --output o.json --roi 500 500 100 100
  expect 2 "--roi: 500 500 100 100 is empty" measure board ds --roi 500 500 100 100
  expect 2 "--loss-scale: nan is not a finite number" calibrate params ds --target-length 0.3 --output o.json --loss-scale nan
  expect 2 "--target-length: -1 is out of range: allowed above 0" calibrate params ds --target-length -1 --output o.json
  expect 2 "--direction-tolerance: -5 is out of range: allowed above 0 and at most 180" measure board ds --direction-tolerance -5
  expect 2 "--frames: -1 is out of range: allowed at least 1" capture "sim:mirror?frames=3" --output c --frames -1
  expect 2 "--duration: nan is not a finite number: allowed above 0" capture "sim:mirror?frames=3" --output c --duration nan
  expect 2 "--duration: -1 is out of range: allowed above 0" capture "sim:mirror?frames=3" --output c --duration -1
  expect 2 "--read-noise: nan is not a finite number: allowed from 0 to 255" simulate mirror --output s --read-noise nan
  expect 2 "--frames: 99999999999 is out of range: allowed from 1 to 1000000" simulate mirror --output s --frames 99999999999
  expect 2 "--width: 99999999999 is out of range: allowed from 1 to 65536" design --width 99999999999
  expect 2 "--width: '12.5' is not an integer" design --width 12.5
  expect 2 "--max-error: 1e999 is not a finite number" design --max-error 1e999
  expect 2 "--seed: -1 is out of range" simulate mirror --output s --seed -1
  expect 2 "--rate: 0 is out of range: allowed above 0" serve ds --rate 0
  [ ! -e c ] && [ ! -e s ] && [ ! -e o.json ] || fail "a refused value left files behind"
  # Every numeric option of every subcommand, read from its --help: NaN and a number beyond
  # every integer type are usage errors naming the option, with a readable range.
  for cmd in design extract "bench extract" capture simulate process process-many evaluate view \
             "calibrate mirror" "calibrate params" "measure board" serve; do
    # shellcheck disable=SC2086
    "$omniprof" $cmd --help > help.txt || fail "$cmd --help"
    options=$(grep -Eo -- '--[a-z-]+( |,[^ ]+ )(FLOAT|INT|UINT)' help.txt | awk '{print $1 " " $NF}' | sed 's/,.*//')
    [ -n "$options" ] || [ "$cmd" = evaluate ] || fail "$cmd: no numeric option found in --help"
    while read -r option type; do
      [ -n "$option" ] || continue
      bad=nan
      [ "$type" = FLOAT ] || bad=99999999999999999999999
      values=("$bad")
      [ "$option" != --roi ] || values=("$bad" 0 0 0)  # four values
      # shellcheck disable=SC2086
      "$omniprof" $cmd "$option" "${values[@]}" > out.txt 2> err.txt < /dev/null
      rc=$?
      [ "$rc" = 2 ] || fail "$cmd $option $bad: exit $rc: $(cat err.txt)"
      grep -q -- "^omniprof: error: $option: $bad is " err.txt || fail "$cmd $option $bad: $(cat err.txt)"
      ! grep -Eq '[0-9]{25}' err.txt || fail "$cmd $option: an unreadable range: $(cat err.txt)"
    done <<< "$options"
  done
  ;;
messages)
  "$omniprof" simulate pipe --output pipe --frames 2 > /dev/null || fail "simulate pipe"
  # A directory or FIFO under an image's name in frames/ is named, not skipped.
  cp -r pipe dir_frame && rm dir_frame/frames/00000000.png && mkdir dir_frame/frames/00000000.png
  expect 1 "00000000.png: is a directory, not an image file" process dir_frame --output x.ply
  cp -r pipe fifo_frame && rm fifo_frame/frames/00000001.png && mkfifo fifo_frame/frames/00000001.png
  expect 1 "00000001.png: is not a regular file, not an image file" process fifo_frame --output x.ply
  # sensor.json or odometry.csv as a directory says so.
  cp -r pipe dir_sensor && rm dir_sensor/sensor.json && mkdir dir_sensor/sensor.json
  expect 1 "dir_sensor/sensor.json: is a directory, not a file" process dir_sensor --output x.ply
  cp -r pipe dir_odometry && rm -f dir_odometry/odometry.csv && mkdir dir_odometry/odometry.csv
  expect 1 "dir_odometry/odometry.csv: is a directory, not a file" process dir_odometry --output x.ply
  # An integer beyond int64 in a table is out of range, not "not an integer".
  cp -r pipe big_index && sed -i '2s/^0,/99999999999999999999,/' big_index/frames.csv
  expect 1 "frames.csv:2: index 99999999999999999999 is out of range" process big_index --output x.ply
  # A YAML integer beyond int64 is reported as such.
  cp -r pipe yaml_width && python3 - yaml_width <<'PY'
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "sensor.json")))
s["camera"]["width"] = "WIDTH"
text = json.dumps(s).replace('"WIDTH"', "99999999999999999999")
open(os.path.join(d, "sensor.yaml"), "w").write(text.replace("{", "{ ").replace(",", ", "))
os.remove(os.path.join(d, "sensor.json"))
PY
  expect 1 "camera.width: .*got 1e\+20" process yaml_width --output x.ply
  # A damaged frames.raw header is "damaged file header", never "holds no frames".
  "$omniprof" simulate mirror --output raw --frames 1 --format raw > /dev/null || fail "simulate raw"
  for size in 0 16 4294967295; do
    rm -rf bad_raw && cp -r raw bad_raw
    python3 -c "import struct,sys; f=open('bad_raw/frames.raw','r+b'); f.seek(16); f.write(struct.pack('<I',$size))"
    expect 1 "frames.raw: damaged file header" process bad_raw --output x.ply
  done
  rm -rf bad_raw && cp -r raw bad_raw && head -c 3000 raw/frames.raw > bad_raw/frames.raw
  expect 1 "frames.raw: damaged file header" process bad_raw --output x.ply
  # design --max-error far too loose: lower it, by how much.
  expect 1 "max-error: the baseline comes out <= 0: 1e\+303 mm at 3 m is looser than any mirror of this camera needs; give --max-error at most [0-9.e+]+ mm" design --max-error 1e300
  ! grep -Eq '[0-9]{20}' err.txt || fail "design: unreadable numbers: $(cat err.txt)"
  # Clouds without a frame field report no per-frame coverage; PLY and PCD do.
  "$omniprof" process pipe --output p.obj --output p.ply --output p.pcd > /dev/null || fail "process pipe"
  "$omniprof" evaluate p.obj --truth pipe > eval.txt || fail "evaluate obj"
  grep -q "coverage per frame: not known, p.obj holds no frame field" eval.txt || fail "evaluate obj: $(cat eval.txt)"
  ! grep -q "in the worst" eval.txt || fail "evaluate obj reports per-frame coverage: $(cat eval.txt)"
  "$omniprof" evaluate p.obj --truth pipe --json > eval.json || fail "evaluate obj --json"
  python3 -c "import json; d=json.load(open('eval.json')); assert d['min_coverage'] is None and d['points'] > 0, d" \
      || fail "evaluate obj --json: $(cat eval.json)"
  for cloud in p.ply p.pcd; do
    "$omniprof" evaluate $cloud --truth pipe --json > eval.json || fail "evaluate $cloud"
    python3 -c "import json; d=json.load(open('eval.json')); assert d['min_coverage'] > 0.9, d" \
        || fail "evaluate $cloud: $(cat eval.json)"
  done
  # view --color-by a field the file lacks is refused; one it has is drawn.
  expect 1 "color-by: p.obj holds no intensity field" view p.obj --output v.png --color-by intensity
  expect 1 "color-by: p.obj holds no range_sigma field" view p.obj --output v.png --color-by range_sigma
  [ ! -e v.png ] || fail "a refused view wrote its picture"
  "$omniprof" view p.ply --output v.png --color-by intensity > /dev/null || fail "view ply --color-by intensity"
  expect 2 "--color-by" view p.ply --output v.png --color-by colour
  ;;
friction)
  # simulate draws a progress line on a terminal (script(1) gives it one), like process...
  script -qec "'$omniprof' simulate mirror --output tty --frames 2" /dev/null > tty.txt || fail "simulate on a pty"
  grep -q "frames 2/2" tty.txt || fail "no progress line on a terminal: $(cat tty.txt)"
  # ...and nothing on a stderr that is not one.
  "$omniprof" simulate mirror --output notty --frames 2 > /dev/null 2> notty.txt || fail "simulate"
  [ ! -s notty.txt ] || fail "progress on a non-terminal stderr: $(cat notty.txt)"
  # calibrate mirror --live on a finite source does not promise to run until Ctrl-C.
  "$omniprof" calibrate mirror --live "sim:mirror?frames=2" > live.txt 2> live_err.txt || fail "live: $(cat live_err.txt)"
  grep -q "until the source ends or is interrupted" live_err.txt || fail "live message: $(cat live_err.txt)"
  ;;
*)
  fail "unknown case"
  ;;
esac
echo "PASS [$case_name]"
