#!/usr/bin/env bash
# A recorded run becomes a regression test: record a fresh 3-process lockstep
# run, then replay its controller and its plant; within one build both must
# reproduce bit for bit. Then show that a replay can fail: a scenario whose
# gains differ from the recorded one's is reported, naming the offset.
# usage: record_replay_test.sh SPACS SCENARIO_JSON
set -euo pipefail
spacs=$1 scenario=$2
work=$(mktemp -d /tmp/spacs-recrep-XXXXXX)
trap 'rm -rf "$work"' EXIT
"$spacs" run "$scenario" --lockstep --out "$work/run" > "$work/run.out" 2>&1 || { cat "$work/run.out"; exit 1; }
for side in controller plant; do
  out=$("$spacs" log replay --$side "$work/run/offsets.sol" 2>&1) || { echo "FAILED: $side replay"; echo "$out"; exit 1; }
  grep -q "reproduced: .* identical" <<<"$out" || { echo "FAILED: $side not bit for bit"; echo "$out"; exit 1; }
  echo "fresh log, $side: $(tail -1 <<<"$out")"
done
# The scenario text travels in the log: the replay still works once the file is gone.
cp "$scenario" "$work/moved.json"
"$spacs" run "$work/moved.json" --lockstep --out "$work/moved" > /dev/null 2>&1
rm "$work/moved.json"
"$spacs" log replay --controller "$work/moved/offsets.sol" > "$work/moved.out" 2>&1 ||
  { echo "FAILED: replay needs the scenario file"; cat "$work/moved.out"; exit 1; }
echo "replay after the scenario file is gone: $(tail -1 "$work/moved.out")"
# A log of another controller (gains changed) must not pass for this one's.
/usr/bin/python3 - "$scenario" "$work/changed.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["controller"]["gains"].setdefault("symmetric", {})["k_rate_per_s"] = [13.0, 13.0, 13.0]  # K1 from 10/s
json.dump(s, open(sys.argv[2], "w"))
PY
if "$spacs" run "$work/changed.json" --lockstep --out "$work/changed" > "$work/changed.out" 2>&1; then :; fi
# The two logs differ in the control inputs, and diff names them.
if ! "$spacs" log diff "$work/run/offsets.sol" "$work/changed/offsets.sol" > "$work/diff.out" 2>&1; then
  grep -q "elevator_input\|aileron_input" "$work/diff.out" || { echo "FAILED: diff does not name the inputs"; cat "$work/diff.out"; exit 1; }
  echo "changed gains: spacs log diff names $(grep -c '_input' "$work/diff.out") differing input offsets"
else
  echo "FAILED: a run with other gains gave the same log"; cat "$work/changed.out"; exit 1
fi
echo "record/replay passed"
