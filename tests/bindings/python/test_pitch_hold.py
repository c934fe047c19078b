"""The example controller examples/pitch_hold.py flies spacs-plant through spacs-bridge.

The su30mka of herbst-case1 starts trimmed at 8.24 deg of pitch; the example is
told to hold 12 deg. Without its commands the pitch would stay near 8.24 deg
(an error of 3.8 deg), so holding 12 deg proves that the Python controller's
elevator commands, acknowledged frame by frame, flew the aircraft.
"""
import json
import os
import subprocess
import sys
import unittest

from support import SOURCE_DIR, Bridge, program

EXAMPLE = os.path.join(SOURCE_DIR, "bridge", "bindings", "python", "examples", "pitch_hold.py")
DURATION_S, DT_S = 8.0, 0.001
SU30_ELEVATOR_TRAVEL_RAD = 0.5235987755982988  # 30 deg: plant_emulator/aircraft/su30mka.json


class PitchHoldFlightTest(unittest.TestCase):
    def test_python_controller_holds_a_new_pitch_attitude_in_lockstep(self):
        with Bridge("fly") as bridge:
            plant = subprocess.Popen([program("spacs-plant"), "--mode", "lockstep", "--scenario", "herbst-case1",
                                      "--duration-s", str(DURATION_S), "--fsuipc", bridge.uri],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            try:
                controller = subprocess.run([sys.executable, EXAMPLE, "--fsuipc", bridge.uri, "--pitch-deg", "12"],
                                            capture_output=True, text=True, timeout=120)
                plant_rc = plant.wait(timeout=60)
            finally:
                if plant.poll() is None:
                    plant.kill()
                plant_stderr = plant.stderr.read()
                plant.stderr.close()
        self.assertEqual(controller.returncode, 0, controller.stderr)
        self.assertEqual(plant_rc, 0, plant_stderr)
        result = json.loads(controller.stdout)
        # Every frame of the run handled once: frames 1 .. duration/dt + 1.
        frames = round(DURATION_S / DT_S) + 1
        self.assertEqual((result["frames"], result["last_frame"]), (frames, frames))
        self.assertAlmostEqual(result["sim_time_s"], DURATION_S, places=9)
        self.assertLess(result["max_pitch_error_deg"], 1.0, "after 2 s of settling")
        self.assertLess(abs(result["final_pitch_error_deg"]), 0.1)
        self.assertLess(result["max_abs_bank_deg"], 1.0)
        self.assertTrue(50.0 < result["final_ias_mps"] < 150.0, "not diverged")
        # The disconnected elevator followed the last command (input 1 = full travel, + trailing edge down).
        self.assertAlmostEqual(result["final_elevator_deflection_rad"],
                               result["last_elevator_input"] * SU30_ELEVATOR_TRAVEL_RAD, delta=0.005)


if __name__ == "__main__":
    unittest.main()
