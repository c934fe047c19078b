#!/usr/bin/env bash
# The Windows side under Wine (tools/spacs test --full; README "Windows").
#   1. the SDK-style C client (tests/bridge/c_api_client.c, built for Windows)
#      against spacs-winhost.exe through FSUIPC's window-message protocol:
#      the SDK's error cases, a value written by one process, read by another;
#   2. spacs-winhost --upstream: a Windows client and a Linux client share the
#      Linux spacs-bridge's offset space over tcp;
#   3. spacs-winhost --relay-listen: a Linux client reaches the "real" FSUIPC
#      of the Windows side (here the first spacs-winhost) over tcp.
# usage: run_wine_tests.sh MINGW_BIN_DIR LINUX_BIN_DIR
set -euo pipefail
win=$1 linux=$2
wine=/usr/lib/wine/wine64
export WINEPREFIX=$(mktemp -d /tmp/spacs-wine-XXXXXX) WINEDEBUG=-all
instance="wine-$$"
cleanup() {
  /usr/lib/wine/wineserver -k 2>/dev/null || true
  [ -n "${bridge_pid:-}" ] && kill -TERM "$bridge_pid" 2>/dev/null || true
  rm -rf "$WINEPREFIX"
}
trap cleanup EXIT
step() { echo "wine tests: $*"; }

step "preparing a headless Wine prefix"
$wine wineboot -i >/dev/null 2>&1
$wine reg add 'HKCU\Software\Wine\Drivers' /v Graphics /d null /f >/dev/null 2>&1
/usr/lib/wine/wineserver -w

# Waits until an FSUIPC host answers the Windows client (Open succeeds).
wait_for_host() {
  for _ in $(seq 60); do
    SPACS_QUIET=1 $wine "$win/c_api_client.exe" write 0 >/dev/null 2>&1 && return 0
    sleep 0.25
  done
  echo "no FSUIPC host came up under Wine"; return 1
}

step "1. C client against spacs-winhost (own offset space)"
$wine "$win/spacs-winhost.exe" > "$WINEPREFIX/winhost.log" 2>&1 &
wait_for_host
$wine "$win/c_api_client.exe" errors
$wine "$win/c_api_client.exe" write 0x1234ABCD
$wine "$win/c_api_client.exe" read 0x1234ABCD
if $wine "$win/c_api_client.exe" read 0x11111111 2>/dev/null; then echo "a wrong value read back"; exit 1; fi

step "3. spacs-winhost --relay-listen: Linux reads the Windows FSUIPC over tcp"
$wine "$win/spacs-winhost.exe" --relay-listen 127.0.0.1:0 > "$WINEPREFIX/relay.log" 2>&1 &
port=
for _ in $(seq 60); do
  port=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$WINEPREFIX/relay.log" | head -1)
  [ -n "$port" ] && break; sleep 0.25
done
[ -n "$port" ] || { cat "$WINEPREFIX/relay.log"; exit 1; }
SPACS_FSUIPC="tcp://127.0.0.1:$port" "$linux/c_api_client" read 0x1234ABCD
SPACS_FSUIPC="tcp://127.0.0.1:$port" "$linux/c_api_client" write 0x00C0FFEE
$wine "$win/c_api_client.exe" read 0x00C0FFEE
/usr/lib/wine/wineserver -k; sleep 0.5

step "2. spacs-winhost --upstream: Windows and Linux clients share the Linux bridge"
"$linux/spacs-bridge" --instance "$instance" --listen 127.0.0.1:0 2> "$WINEPREFIX/bridge.log" &
bridge_pid=$!
lport=
for _ in $(seq 60); do
  lport=$(sed -n 's/.*listening for tcp clients on port \([0-9]*\).*/\1/p' "$WINEPREFIX/bridge.log" | head -1)
  [ -n "$lport" ] && break; sleep 0.1
done
$wine "$win/spacs-winhost.exe" --upstream "tcp://127.0.0.1:$lport" > "$WINEPREFIX/upstream.log" 2>&1 &
wait_for_host
$wine "$win/c_api_client.exe" write 0xFEEDBEEF
SPACS_FSUIPC="shm://$instance" "$linux/c_api_client" read 0xFEEDBEEF
SPACS_FSUIPC="shm://$instance" "$linux/c_api_client" write 0x0BADF00D
$wine "$win/c_api_client.exe" read 0x0BADF00D
$wine "$win/c_api_client.exe" errors
step "all passed"
