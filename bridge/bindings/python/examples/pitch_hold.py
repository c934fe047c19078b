#!/usr/bin/python3
"""A pitch and wings-level autopilot in Python, flying spacs-plant in lockstep.

    spacs-bridge --instance demo &
    spacs-plant --mode lockstep --scenario herbst-case1 --duration-s 10 --fsuipc shm://demo &
    /usr/bin/python3 pitch_hold.py --fsuipc shm://demo --pitch-deg 10

Each frame: read the attitude and body rates (one batch), compute the elevator
and aileron inputs, write them with the frame's ack (one batch). The
elevator loop is PI on pitch with pitch-rate damping, starting from the
surface position the plant was trimmed at; the aileron loop holds the wings
level. Prints one JSON object with what it achieved.
"""
import argparse
import json
import math
import sys

import spacs

# Gains on normalised inputs (1 = full deflection; elevator + pushes the nose
# down, aileron + rolls left: spacs's aerospace sign rule, see spacs.offset()).
K_THETA, K_THETA_I, K_Q = 6.0, 4.0, 2.0
K_PHI, K_P = 2.0, 0.4
SETTLE_S = 2.0  # errors are judged after this much sim time

READS = ["pitch", "bank", "pitch_rate", "roll_rate", "elevator_indicator", "indicated_airspeed"]


def clamp(x, limit=1.0):
    return max(-limit, min(limit, x))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fsuipc", default="", help="FSUIPC URI (default: $SPACS_FSUIPC or shm://default)")
    parser.add_argument("--pitch-deg", type=float, default=None,
                        help="pitch attitude to hold (default: the first frame's)")
    args = parser.parse_args()

    frames = 0
    worst_theta_rad = worst_phi_rad = 0.0
    integral = 0.0
    theta_ref = u_trim = None
    last_t = None
    with spacs.connect(args.fsuipc, name="pitch_hold.py") as fs:
        disconnect = spacs.DISCONNECT_ELEVATOR | spacs.DISCONNECT_AILERON
        for frame in fs.lockstep_frames(reads=READS, disconnect=disconnect):
            frames += 1
            theta, phi = frame["pitch"], frame["bank"]
            if theta_ref is None:
                theta_ref = theta if args.pitch_deg is None else math.radians(args.pitch_deg)
                u_trim = frame["elevator_indicator"]
            dt = 0.0 if last_t is None else frame.sim_time_s - last_t
            last_t = frame.sim_time_s
            error = theta - theta_ref  # + nose above the reference: push
            integral = clamp(integral + error * dt, 0.5)
            elevator = clamp(u_trim + K_THETA * error + K_THETA_I * integral + K_Q * frame["pitch_rate"])
            aileron = clamp(K_PHI * phi + K_P * frame["roll_rate"])
            if frame.sim_time_s >= SETTLE_S:
                worst_theta_rad = max(worst_theta_rad, abs(error))
                worst_phi_rad = max(worst_phi_rad, abs(phi))
            fs.step({"elevator_input": elevator, "aileron_input": aileron})
        result = {
            "frames": frames,
            "last_frame": frame.number,
            "sim_time_s": frame.sim_time_s,
            "pitch_ref_deg": math.degrees(theta_ref),
            "max_pitch_error_deg": math.degrees(worst_theta_rad),
            "final_pitch_error_deg": math.degrees(error),
            "max_abs_bank_deg": math.degrees(worst_phi_rad),
            "final_ias_mps": frame["indicated_airspeed"],
            "final_elevator_deflection_rad": fs.read("elevator_deflection"),
            "last_elevator_input": elevator,
        }
    json.dump(result, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except spacs.FsuipcError as e:
        print(f"pitch_hold.py: {e}", file=sys.stderr)
        sys.exit(3)
