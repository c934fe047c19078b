#!/usr/bin/env bash
# spacs log info/dump/csv/diff on a real recording and on damaged copies of it.
# usage: log_cli_test.sh SPACS SPACS_BRIDGE C_API_CLIENT
set -euo pipefail
spacs=$1 bridge=$2 client=$3
work=$(mktemp -d /tmp/spacs-logcli-XXXXXX)
trap 'rm -rf "$work"' EXIT
instance="logcli-$$"
"$bridge" --instance "$instance" --record "$work/run.sol" --record-metadata '{"scenario":"cli-test"}' 2>"$work/bridge.log" &
daemon=$!
for _ in $(seq 50); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
SPACS_FSUIPC="shm://$instance" "$client" write 0x00C0FFEE
SPACS_FSUIPC="shm://$instance" "$client" read 0x00C0FFEE
kill -TERM $daemon; wait $daemon

expect() { # expect CODE PATTERN -- command...
  local code=$1 pattern=$2; shift 3
  local out rc=0
  out=$("$@" 2>&1) || rc=$?
  if [ "$rc" != "$code" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAILED: $* (exit $rc, wanted $code and /$pattern/)"; echo "$out"; exit 1
  fi
}

expect 0 "complete" -- "$spacs" log info "$work/run.sol"
expect 0 "fsuipc-c-client" -- "$spacs" log info "$work/run.sol"
expect 0 '"scenario": "cli-test"' -- "$spacs" log info --json "$work/run.sol"
expect 0 "write 0x330A fsuipc_signature" -- "$spacs" log dump "$work/run.sol"
expect 0 "(4 bytes) EEFFC000" -- "$spacs" log dump "$work/run.sol"
expect 0 "^frame,log_time_s,fsuipc_version" -- "$spacs" log csv "$work/run.sol" fsuipc_version
expect 2 "not a numeric catalog offset" -- "$spacs" log csv "$work/run.sol" 0x4000
expect 0 "identical" -- "$spacs" log diff "$work/run.sol" "$work/run.sol"

# A flipped byte in the last record's payload: corrupt, with record number and byte offset.
size=$(stat -c %s "$work/run.sol")
cp "$work/run.sol" "$work/corrupt.sol"
printf '\xff' | dd of="$work/corrupt.sol" bs=1 seek=$((size - 20)) count=1 conv=notrunc 2>/dev/null
expect 2 "corrupt: bad checksum in record [0-9]* at byte [0-9]*" -- "$spacs" log info "$work/corrupt.sol"
expect 2 "corrupt" -- "$spacs" log diff "$work/run.sol" "$work/corrupt.sol"

# Cut inside the last record: truncated, with the count of whole records.
head -c $((size - 5)) "$work/run.sol" > "$work/cut.sol"
expect 2 "truncated: the file ends inside record [0-9]* at byte [0-9]* after [0-9]* whole records" -- "$spacs" log info "$work/cut.sol"
expect 2 "not a spacs offset log" -- "$spacs" log info "$bridge"
expect 2 "cannot open offset log" -- "$spacs" log info "$work/missing.sol"

# Two different recordings differ, and say where.
"$bridge" --instance "$instance" --record "$work/other.sol" 2>/dev/null &
daemon=$!
for _ in $(seq 50); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
SPACS_FSUIPC="shm://$instance" "$client" write 0x0000BEEF
SPACS_FSUIPC="shm://$instance" "$client" read 0x0000BEEF
kill -TERM $daemon; wait $daemon
expect 1 "differ" -- "$spacs" log diff "$work/run.sol" "$work/other.sol"

# offsets watch: one refresh against a live bridge, in SI and raw.
"$bridge" --instance "$instance" 2>/dev/null &
daemon=$!
for _ in $(seq 50); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
expect 0 "fsuipc_version .* raw 964689921" -- "$spacs" offsets watch --fsuipc "shm://$instance" --count 1 fsuipc_version 0x0578
expect 2 "not a catalog offset" -- "$spacs" offsets watch --fsuipc "shm://$instance" --count 1 nonsense
kill -TERM $daemon; wait $daemon
expect 3 "no spacs-bridge is serving" -- "$spacs" offsets watch --fsuipc "shm://$instance" --count 1
echo "log CLI checks passed"
