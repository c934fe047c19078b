"""Shared by the Python binding tests: where the programs are, and a real spacs-bridge."""
import os
import signal
import subprocess
import time

BIN_DIR = os.environ.get("SPACS_BIN_DIR", "")
SOURCE_DIR = os.environ.get("SPACS_SOURCE_DIR", "")

# FSUIPC's documented encodings (reference/fsuipc.md), written out here rather
# than taken from the catalog so that the tests check the catalog against them.
KT_TO_MPS = 1852.0 / 3600.0        # 1 knot, exactly
FT_TO_M = 0.3048


def program(name):
    path = os.path.join(BIN_DIR, name)
    if not os.access(path, os.X_OK):
        raise RuntimeError(f"{path} is missing: set SPACS_BIN_DIR to the build's bin/ (ctest does)")
    return path


def instance_name(tag):
    return f"py-{tag}-{os.getpid()}"


class Bridge:
    """spacs-bridge --instance NAME [args], stopped with SIGTERM (orderly: the log is closed)."""

    def __init__(self, tag, *args):
        self.instance = instance_name(tag)
        self.uri = f"shm://{self.instance}"
        self.proc = subprocess.Popen([program("spacs-bridge"), "--instance", self.instance, *args],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        try:
            self._wait_ready()
        except BaseException:
            self.proc.kill()  # __exit__ will not run: do not leave a daemon behind
            self.proc.wait()
            raise

    def _wait_ready(self):
        deadline = time.monotonic() + 10
        while not os.path.exists(f"/dev/shm/spacs-{self.instance}"):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"spacs-bridge did not start: {self.proc.stderr.read()}")
            time.sleep(0.02)
        # The segment exists before the daemon handles SIGTERM; its heartbeat
        # ticks only once it does, so a stop right after start is orderly.
        import spacs
        while True:
            try:
                fs = spacs.connect(self.uri, name="test-harness")
                break
            except spacs.FsuipcError:  # created but not yet initialised
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.02)
        with fs:
            first = fs.read("spacs_host_heartbeat")
            while fs.read("spacs_host_heartbeat") == first:
                if time.monotonic() > deadline:
                    raise RuntimeError("spacs-bridge's heartbeat does not tick")
                time.sleep(0.01)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            self.proc.wait(timeout=10)
        return self.proc.returncode

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.stop()
        self.proc.stderr.close()
        return False
