#!/usr/bin/env bash
# octave_pitch_hold_flight: examples/pitch_hold.m flies spacs-plant through
# spacs-bridge in lockstep. The su30mka of herbst-case1 is trimmed at 8.24 deg
# of pitch and the script is told to hold 12 deg: without its commands the
# error would stay near 3.8 deg, so holding 12 deg shows that the MEX client's
# commands, acknowledged frame by frame, flew the aircraft.
# usage: pitch_hold_flight.sh BIN_DIR OCTAVE MATLAB_DIR EXAMPLES_DIR
set -euo pipefail
bin=$1 octave=$2 matlab_dir=$3 examples=$4
instance="octave-fly-$$"
work=$(mktemp -d /tmp/spacs-octave-XXXXXX)
bridge_pid= plant_pid=
cleanup() {
  [ -n "$plant_pid" ] && kill "$plant_pid" 2>/dev/null || true
  [ -n "$bridge_pid" ] && kill -TERM "$bridge_pid" 2>/dev/null && wait "$bridge_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
"$bin/spacs-bridge" --instance "$instance" 2>"$work/bridge.log" &
bridge_pid=$!
for _ in $(seq 100); do [ -e "/dev/shm/spacs-$instance" ] && break; sleep 0.05; done
"$bin/spacs-plant" --mode lockstep --scenario herbst-case1 --duration-s 8 --fsuipc "shm://$instance" \
  2>"$work/plant.log" &
plant_pid=$!
"$octave" -q --no-init-file --eval "
  addpath('$matlab_dir'); addpath('$examples');
  r = pitch_hold('shm://$instance', 12);
  disp(r);
  assert(r.frames == 8001 && r.last_frame == 8001, 'every frame once: %d frames, last %d', r.frames, r.last_frame);
  assert(abs(r.sim_time_s - 8) < 1e-9);
  assert(r.max_pitch_error_deg < 1.0, 'pitch error %.3f deg after settling', r.max_pitch_error_deg);
  assert(abs(r.final_pitch_error_deg) < 0.1);
  assert(r.max_abs_bank_deg < 1.0);
  % su30mka elevator travel 30 deg: the disconnected surface followed the last command.
  assert(abs(r.final_elevator_deflection_rad - r.last_elevator_input * 30 * pi / 180) < 0.005);
"
wait "$plant_pid" || { echo "spacs-plant failed:"; cat "$work/plant.log"; exit 1; }
plant_pid=
echo "octave_pitch_hold_flight: passed"
