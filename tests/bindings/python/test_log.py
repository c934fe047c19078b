"""spacs.log against `spacs log csv`, a second implementation of the same decoding."""
import csv
import io
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import spacs
from support import SOURCE_DIR, Bridge, program

GOLDEN = os.path.join(SOURCE_DIR, "tests", "data", "golden", "golden-symmetric.sol")
NAMES = ["pitch", "indicated_airspeed", "elevator_input", "angle_of_attack", "spacs_frame_counter"]


def spacs_log_csv(path, names, client=None):
    args = [program("spacs"), "log", "csv", path, *names] + (["--client", client] if client else [])
    text = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return {name: body[:, i] for i, name in enumerate(header)}


class GoldenLogTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.log = spacs.log.load(GOLDEN)

    def assert_same_table(self, mine, theirs):
        self.assertEqual(mine.keys(), theirs.keys())
        np.testing.assert_array_equal(mine["frame"], theirs["frame"])
        # The CLI prints times with 9 and values with 12 significant digits.
        np.testing.assert_allclose(mine["log_time_s"], theirs["log_time_s"], rtol=1e-8, atol=1e-9)
        for name in NAMES:
            np.testing.assert_allclose(mine[name], theirs[name], rtol=1e-11, atol=1e-12, err_msg=name)

    def test_table_matches_spacs_log_csv(self):
        self.assert_same_table(self.log.table(NAMES), spacs_log_csv(GOLDEN, NAMES))

    def test_table_of_one_client_matches_spacs_log_csv(self):
        self.assertIn("spacs-controller", self.log.clients)
        self.assert_same_table(self.log.table(NAMES, client="spacs-controller"),
                               spacs_log_csv(GOLDEN, NAMES, client="spacs-controller"))

    def test_series_are_consistent_with_the_record_headers(self):
        self.assertEqual(self.log.state, "complete")
        self.assertIn("scenario", self.log.metadata)
        # A read of 0x66CC answers the frame counter the host stamped on the batch.
        counter = self.log["spacs_frame_counter"]
        reads = ~counter.is_write
        self.assertGreater(reads.sum(), 100)
        np.testing.assert_array_equal(counter.value[reads], counter.frame[reads])
        self.assertTrue(np.all(np.diff(counter.time_s) >= 0))
        # Airspeed is a state offset: the simulator writes it, the controller reads it.
        ias = self.log["indicated_airspeed"]
        self.assertEqual({self.log.clients[c] for c in ias.client[ias.is_write]}, {"spacs-plant"})
        self.assertIn("spacs-controller", {self.log.clients[c] for c in ias.client[~ias.is_write]})

    def test_unknown_names_and_clients_are_keyerrors(self):
        with self.assertRaisesRegex(KeyError, "nonesuch"):
            self.log.table(["nonesuch"])
        with self.assertRaisesRegex(KeyError, "nobody"):
            self.log.table(["pitch"], client="nobody")
        with self.assertRaisesRegex(KeyError, "carries no values of 'parking_brake'"):
            self.log["parking_brake"]


class DamagedLogTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_a_truncated_log_keeps_its_whole_records(self):
        cut = os.path.join(self.dir, "cut.sol")
        with open(GOLDEN, "rb") as f:
            data = f.read()
        with open(cut, "wb") as f:
            f.write(data[: len(data) // 2])
        log = spacs.log.load(cut)
        self.assertEqual(log.state, "truncated")
        self.assertIn("truncated", log.problem)
        self.assertGreater(len(log["pitch"].value), 0)

    def test_a_file_that_is_no_log_names_itself(self):
        bogus = os.path.join(self.dir, "bogus.sol")
        with open(bogus, "wb") as f:
            f.write(b"not an offset log at all")
        with self.assertRaisesRegex(RuntimeError, "bogus.sol"):
            spacs.log.load(bogus)


class RecordedLogTest(unittest.TestCase):
    """A log the bridge records of this process's own writes."""

    def test_written_values_come_back_from_the_recording(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "run.sol")
            with Bridge("log", "--record", path) as bridge:
                with spacs.connect(bridge.uri, name="py-writer") as fs:
                    for u in (0.1, -0.2, 0.3):
                        fs.write("elevator_input", u)
                self.assertEqual(bridge.stop(), 0)
            log = spacs.log.load(path)
            self.assertEqual(log.state, "complete")
            elevator = log["elevator_input"]
            mine = [log.clients[c] == "py-writer" for c in elevator.client]
            values = elevator.value[np.array(mine) & elevator.is_write]
            # As the S16s of 0x0BB2: full travel is 16383.
            np.testing.assert_array_equal(np.round(values * 16383), [round(u * 16383) for u in (0.1, -0.2, 0.3)])
            theirs = spacs_log_csv(path, ["elevator_input"], client="py-writer")
            self.assertAlmostEqual(theirs["elevator_input"][-1], values[-1], delta=1e-11)  # 12 digits printed


if __name__ == "__main__":
    unittest.main()
