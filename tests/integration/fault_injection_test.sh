#!/usr/bin/env bash
# kill -9 of the bridge, the plant or the controller at a random moment,
# repeated (README "Reliability"), in lockstep and in real time.
#   supervised rounds (under `spacs run`):
#     - spacs run ends within 10 s of the kill, exit 3, naming the victim;
#     - offsets.sol reads back: complete, unfinished, or truncated with the
#       count of whole records (never unreadable);
#   unsupervised rounds (the three processes started by hand, no supervisor
#   to stop the survivors first):
#     - each survivor notices by itself, says what happened and exits 3:
#       the controller within 1 s of its last frame ("plant stopped publishing
#       frames", or "bridge lost"), the plant within its 2 s lockstep watchdog
#       ("did not acknowledge", or "host lost").
# usage: fault_injection_test.sh SPACS [ROUNDS] [SEED]
set -euo pipefail
spacs=$1 rounds=${2:-6} seed=${3:-1}
RANDOM=$seed
scenario="$(cd "$(dirname "$0")/../.." && pwd)/controller/scenarios/herbst-case1.json"
work=$(mktemp -d /tmp/spacs-faults-XXXXXX)
trap 'pkill -KILL -P $$ 2>/dev/null || true; rm -rf "$work"' EXIT
victims=(spacs-plant spacs-controller spacs-bridge)
fail() { echo "FAILED round $round ($victim, $mode): $*"; for f in "$dir"/*.log "$dir/spacs.err"; do [ -e "$f" ] || continue; echo "== $f"; tail -8 "$f"; done; exit 1; }

for round in $(seq 1 "$rounds"); do
  victim=${victims[$(( (round - 1) % 3 ))]}
  if [ $(( (round - 1) / 3 % 2 )) -eq 0 ]; then mode=lockstep; args=(--lockstep --speed 4); else mode=realtime; args=(); fi
  dir="$work/round$round"
  "$spacs" run herbst-case1 "${args[@]}" --out "$dir" 2> "$work/spacs$round.err" &
  spacs_pid=$!
  # Kill once the loop is flying: the controller has logged its start.
  for _ in $(seq 200); do grep -qs "strategy" "$dir/controller.log" && break; sleep 0.05; done
  delay_ms=$(( 500 + RANDOM % 2500 ))
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  target=$(pgrep -P "$spacs_pid" -f "/$victim " || true)  # -x would see only 15 characters
  [ -n "$target" ] || fail "no $victim child to kill"
  kill -KILL "$target"
  killed=$(date +%s%N)
  rc=0; wait "$spacs_pid" || rc=$?
  elapsed_ms=$(( ($(date +%s%N) - killed) / 1000000 ))
  cp "$work/spacs$round.err" "$dir/spacs.err"
  [ "$rc" -eq 3 ] || fail "spacs run exited $rc, wanted 3"
  [ "$elapsed_ms" -lt 10000 ] || fail "spacs run took ${elapsed_ms} ms to end"
  grep -q "$victim killed by signal 9" "$dir/spacs.err" || fail "spacs run did not name $victim"
  # Whoever died, the run's segment goes with the run (a killed bridge cannot remove it itself).
  [ ! -e "/dev/shm/spacs-run-$spacs_pid" ] || fail "spacs run left /dev/shm/spacs-run-$spacs_pid behind"
  info_rc=0; info=$("$spacs" log info "$dir/offsets.sol" 2>&1) || info_rc=$?
  if ! grep -Eq "complete|unfinished|truncated: .* whole records" <<<"$info"; then fail "offsets.sol: $info"; fi
  [ "$info_rc" -eq 0 ] || grep -q truncated <<<"$info" || fail "log info exit $info_rc: $info"
  echo "round $round: killed $victim ($mode) after ${delay_ms} ms; spacs run ended in ${elapsed_ms} ms; $(head -1 <<<"$info" | sed 's/.*format 1, //')"
done

bin=$(dirname "$spacs")
# Waits up to $2 s for background process $1 to end and sets `code` to its
# exit status (or "running"). Not in $(...): a subshell cannot wait for our children.
wait_exit() {
  local pid=$1 limit_ms=$(( $2 * 1000 )) t=0
  while kill -0 "$pid" 2>/dev/null && [ $t -lt $limit_ms ]; do sleep 0.05; t=$((t + 50)); done
  if kill -0 "$pid" 2>/dev/null; then code=running; else code=0; wait "$pid" 2>/dev/null || code=$?; fi
}
for round in $(seq 1 "$rounds"); do
  victim=${victims[$(( (round - 1) % 3 ))]}
  mode=lockstep
  dir="$work/alone$round"; mkdir -p "$dir"
  instance="faults-$$-$round"
  "$bin/spacs-bridge" --instance "$instance" 2> "$dir/bridge.log" & bridge=$!
  for _ in $(seq 50); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
  "$bin/spacs-plant" --fsuipc "shm://$instance" --mode lockstep --speed 4 --scenario "$scenario" 2> "$dir/plant.log" & plant=$!
  "$bin/spacs-controller" --fsuipc "shm://$instance" --lockstep --scenario "$scenario" 2> "$dir/controller.log" & controller=$!
  for _ in $(seq 200); do grep -qs "strategy" "$dir/controller.log" && break; sleep 0.05; done
  delay_ms=$(( 500 + RANDOM % 2500 ))
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  # A victim already gone was not killed by us: say why it left (its log) instead of a bare `kill` error.
  for p in $bridge $plant $controller; do kill -0 "$p" 2>/dev/null || fail "a process ended before $victim was killed"; done
  case "$victim" in
    spacs-plant) kill -KILL $plant; wait_exit $controller 3; rc=$code
      [ "$rc" = 3 ] || fail "the controller exited $rc, wanted 3 within 3 s"
      grep -q "plant stopped publishing frames" "$dir/controller.log" || fail "the controller did not say the plant stopped"
      kill -TERM $bridge ;;
    spacs-controller) kill -KILL $controller; wait_exit $plant 4; rc=$code
      [ "$rc" = 3 ] || fail "the plant exited $rc, wanted 3 within 4 s"
      grep -q "did not acknowledge" "$dir/plant.log" || fail "the plant did not say the controller stopped"
      kill -TERM $bridge ;;
    spacs-bridge) kill -KILL $bridge; wait_exit $controller 3; rc_c=$code; wait_exit $plant 4; rc_p=$code
      [ "$rc_c" = 3 ] && [ "$rc_p" = 3 ] || fail "after the bridge: controller exited $rc_c, plant $rc_p, wanted 3 and 3"
      grep -Eq "bridge lost" "$dir/controller.log" || fail "the controller did not say the bridge was lost"
      grep -Eq "host lost|FSUIPC_ERR" "$dir/plant.log" || fail "the plant did not say the host was lost"
      rm -f "/dev/shm/spacs-$instance" ;;
  esac
  wait 2>/dev/null || true
  echo "alone $round: killed $victim after ${delay_ms} ms; the survivors noticed and exited 3"
done
echo "fault injection: $rounds supervised and $rounds unsupervised rounds passed"
