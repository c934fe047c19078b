#!/usr/bin/env bash
# Runs the C API client (built only against FSUIPC_User.h) against a real
# spacs-bridge: the error cases, then a value written by one process and read
# back by another; then NOFS within 2 s once the daemon is gone.
# usage: c_api_test.sh SPACS_BRIDGE C_API_CLIENT
set -euo pipefail
bridge=$1 client=$2
instance="capi-$$-$RANDOM"
export SPACS_FSUIPC="shm://$instance"
"$bridge" --instance "$instance" 2>/tmp/$instance.log &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null || true; rm -f /tmp/$instance.log' EXIT
for _ in $(seq 50); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
"$client" errors
"$client" write 0xC0DEF00D
"$client" read 0xC0DEF00D
if "$client" read 0x12345678 2>/dev/null; then echo "read of a wrong value passed" >&2; exit 1; fi
kill -TERM $daemon; wait $daemon
start=$(date +%s%N)
SPACS_QUIET=1 "$client" nohost
elapsed_ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "NOFS after ${elapsed_ms} ms"
[ "$elapsed_ms" -lt 2000 ]
