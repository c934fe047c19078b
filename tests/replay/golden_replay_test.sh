#!/usr/bin/env bash
# The committed golden logs (tests/data/golden/*.sol) must reproduce: a fresh
# controller served the recorded replies issues the recorded writes, and a
# fresh plant driven by the recorded controls publishes the recorded state.
# Bit for bit is reported when it holds; the pass criterion is the stated
# cross-build tolerances (tests/data/golden/tolerances.txt), since the logs
# were recorded by one build and are replayed by any.
# usage: golden_replay_test.sh SPACS GOLDEN_DIR
set -euo pipefail
spacs=$1 golden=$2
mapfile -t specs < <(grep -v '^#' "$golden/tolerances.txt" | sed '/^\s*$/d')
tolerance_args=()
for s in "${specs[@]}"; do tolerance_args+=(--tolerance "$s"); done
count=0
for log in "$golden"/*.sol; do
  for side in controller plant; do
    if out=$("$spacs" log replay --$side "$log" 2>&1); then
      echo "$(basename "$log") $side: $(tail -1 <<<"$out")"
    elif out2=$("$spacs" log replay --$side "$log" "${tolerance_args[@]}" 2>&1); then
      echo "$(basename "$log") $side: within the cross-build tolerances, not bit for bit: $(tail -1 <<<"$out2")"
    else
      echo "FAILED: $(basename "$log") $side does not reproduce (re-record with tests/data/golden/record.sh only if the change is meant):"
      echo "$out2"
      exit 1
    fi
    count=$((count + 1))
  done
done
[ "$count" -ge 6 ] || { echo "FAILED: expected at least 3 golden logs in $golden"; exit 1; }
echo "golden replays passed ($count)"
