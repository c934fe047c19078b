#!/usr/bin/env bash
# Re-records the golden logs (tests/replay/golden_replay_test.sh replays them).
# Run it when a change is meant to alter the controller's or the plant's
# behaviour, look at what changed (spacs log diff OLD NEW), and commit the new
# logs with a message that says why. Each log is a 3-process lockstep run
# (bridge, plant, controller) of the scenario beside it.
# usage: tests/data/golden/record.sh [BUILD_BIN_DIR]   (default build/bin)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../../../build/bin}
work=$(mktemp -d /tmp/spacs-golden-XXXXXX)
trap 'rm -rf "$work"' EXIT
for scenario in "$here"/golden-*.json; do
  name=$(basename "$scenario" .json)
  "$bin/spacs" run "$scenario" --lockstep --out "$work/$name" > "$work/$name.out" 2>&1 ||
    { cat "$work/$name.out"; exit 1; }
  cp "$work/$name/offsets.sol" "$here/$name.sol"
  echo "$name.sol: $(stat -c %s "$here/$name.sol") bytes"
done
