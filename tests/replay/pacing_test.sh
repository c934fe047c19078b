#!/usr/bin/env bash
# Lockstep is reproducible whatever the pacing: the same scenario gives the
# same offset log (every batch, every value; wall-clock times aside) run as
# fast as possible, paced at --speed 1, and paced at --speed 0.5 while the
# plant and then the controller are suspended (SIGSTOP/SIGCONT: a debugger, a
# loaded machine; in lockstep, FSUIPC's pause offset 0x0262 is not obeyed,
# README "Recording and replay").
# usage: pacing_test.sh SPACS SCENARIO_JSON
set -euo pipefail
spacs=$1 scenario=$2
work=$(mktemp -d /tmp/spacs-pacing-XXXXXX)
trap 'rm -rf "$work"' EXIT
run() { # run NAME ARGS...
  local name=$1; shift
  "$spacs" run "$scenario" --lockstep --out "$work/$name" "$@" > "$work/$name.out" 2>&1 ||
    { echo "FAILED: run $name"; cat "$work/$name.out"; exit 1; }
}
run fast
run speed1 --speed 1
run paused --speed 0.5 &
runner=$!
# Suspend each peer of the paused run for 0.4 s (below the peers' 1 s
# silence watchdogs), once the run is under way.
pause() { # pause PATTERN: the process whose command line matches
  local pid=
  for _ in $(seq 100); do
    pid=$(pgrep -f -- "$1" | head -1 || true)
    [ -n "$pid" ] && break; sleep 0.02
  done
  [ -n "$pid" ] || { echo "FAILED: no process matches $1"; exit 1; }
  kill -STOP "$pid"; sleep 0.4; kill -CONT "$pid"
}
sleep 0.8
pause "spacs-plant.*$work/paused/truth.csv"
sleep 0.3
pause "spacs-controller.*$work/paused/metrics.json"
wait $runner || { echo "FAILED: the paused run"; cat "$work/paused.out"; exit 1; }
for other in speed1 paused; do
  out=$("$spacs" log diff "$work/fast/offsets.sol" "$work/$other/offsets.sol" 2>&1) ||
    { echo "FAILED: fast and $other differ"; echo "$out"; exit 1; }
  echo "fast vs $other: $out"
done
echo "pacing test passed"
