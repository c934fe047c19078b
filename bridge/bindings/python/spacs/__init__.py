"""spacs from Python: fly your own controller against spacs-plant, analyse offset logs.

    import spacs
    with spacs.connect("shm://default", name="my-autopilot") as fs:
        theta_rad = fs.read("pitch")               # catalog name: SI units (+ nose up)
        raw = fs.read(0x02BC, 4)                   # raw address: bytes (IAS, knots*128)
        fs.queue_read("indicated_airspeed")        # one batch, one round trip:
        fs.queue_write("elevator_input", -0.1)
        ias_mps, = fs.process()

    for frame in fs.lockstep_frames(reads=["pitch"], disconnect=spacs.DISCONNECT_ELEVATOR):
        fs.step({"elevator_input": 0.5 * (frame["pitch"] - 0.05)})   # commands + ack, one batch

Errors: spacs.FsuipcError (.code, .name: "FSUIPC_ERR_NOFS", ...) when FSUIPC fails,
KeyError for a name not in the catalog, ValueError for a bad address, size or value.
The transports are those of spacs-controller --fsuipc: shm://NAME, local[://NAME],
tcp://HOST:PORT, replay:FILE. spacs.offsets() lists the catalog; spacs.log reads .sol logs.
"""
from collections import namedtuple

from . import _spacs
from ._spacs import FsuipcError
from . import log

__all__ = ["connect", "Client", "Frame", "FsuipcError", "Offset", "offsets", "offset", "log",
           "DISCONNECT_ELEVATOR", "DISCONNECT_AILERON", "DISCONNECT_RUDDER", "DISCONNECT_ALL_THROTTLES"]

# 0x310A axis-disconnect bits (FSUIPC; spacs/offsets/well_known.hpp).
DISCONNECT_ELEVATOR = 1 << 0
DISCONNECT_AILERON = 1 << 1
DISCONNECT_RUDDER = 1 << 2
DISCONNECT_ALL_THROTTLES = 1 << 3
# FSUIPC forgets 0x310A 10 s after its last write; lockstep_frames refreshes it more often.
_DISCONNECT_REFRESH_S = 1.0
# 0x66F2 bit 4: the simulator ended its run (its last frame).
_SIM_STOPPED = 1 << 4
# Doorbell waits are sliced so that Ctrl-C interrupts a script waiting for a frame.
_WAIT_SLICE_S = 0.2

Offset = namedtuple("Offset", "name address size type access unit encoding description")


def offsets():
    """The offset catalog: a list of Offset(name, address, size, type, access, unit, ...)."""
    return [Offset(**row) for row in _spacs.catalog()]


def offset(name):
    """The catalog entry called `name`; KeyError naming it when there is none."""
    for entry in offsets():
        if entry.name == name:
            return entry
    raise KeyError(f"no offset named '{name}' in the catalog (spacs.offsets() names them all)")


def _error(code, detail):
    name = _spacs.status_name(code)
    error = FsuipcError(f"{name}: {detail}")
    error.code, error.name = code, name
    return error


def connect(uri="", name="python", role="client", timeout_s=1.5):
    """Opens an FSUIPC connection and runs the SDK's Open handshake.

    uri: shm://NAME, local[://NAME], tcp://HOST:PORT, replay:FILE; "" = $SPACS_FSUIPC or shm://default.
    name: shown in the bridge's client table and in offset logs.
    role: "client" (a controller) or "simulator" (may write the state offsets, as spacs-plant).
    FsuipcError FSUIPC_ERR_NOFS when no live host answers within timeout_s.
    """
    return Client(_spacs.Session.open(uri, name, role, float(timeout_s)))


class Frame:
    """One lockstep frame: .number, .sim_time_s, .status bits, and the requested reads by name."""

    def __init__(self, number, sim_time_s, status, values):
        self.number, self.sim_time_s, self.status, self.values = number, sim_time_s, status, values

    def __getitem__(self, name):
        return self.values[name]

    @property
    def stopped(self):
        """The simulator's last frame: acknowledge it (step) and stop."""
        return bool(self.status & _SIM_STOPPED)

    def __repr__(self):
        return f"Frame({self.number}, t={self.sim_time_s:.3f} s, {self.values})"


class Client:
    """An FSUIPC client (spacs::bridge::FsuipcClient): queue reads and writes, then process()."""

    def __init__(self, session):
        self._s = session
        self._frame = None       # the lockstep frame not yet acknowledged
        self._disconnect = None  # [bits, sim time of the last 0x310A write]

    # ---- one request, one round trip -------------------------------------------------
    def read(self, key, size=None):
        """A catalog name gives its SI value (str for text entries); an address gives bytes."""
        self._refuse_pending("read")
        self._s.queue_read(key, size)
        return self._s.process()[0]

    def write(self, key, value):
        """A catalog name takes an SI value; an address takes bytes (its length is the size)."""
        self._refuse_pending("write")
        self.queue_write(key, value)
        self._s.process()

    def read_many(self, keys):
        """Several catalog names in one batch: {name: value}."""
        self._refuse_pending("read_many")
        for key in keys:
            self._s.queue_read(key)
        return dict(zip(keys, self._s.process()))

    # ---- batches -----------------------------------------------------------------------
    def queue_read(self, key, size=None):
        """Queues a read; its value is in process()'s list at the returned index."""
        self._s.queue_read(key, size)
        return self._s.queued_reads - 1

    def queue_write(self, key, value):
        if isinstance(value, (bytearray, memoryview)):
            value = bytes(value)
        self._s.queue_write(key, value)

    def process(self):
        """Sends the queue as one batch; the queued reads' values, in order."""
        return self._s.process()

    @property
    def queued(self):
        return self._s.queued

    # ---- lockstep ----------------------------------------------------------------------
    def wait_doorbell(self, key, last_seen, timeout_s=10.0):
        """Blocks until the doorbell (spacs_lockstep_frame or _ack) differs from last_seen."""
        remaining = float(timeout_s)
        while True:
            now = self._s.wait_doorbell(key, int(last_seen), min(remaining, _WAIT_SLICE_S))
            if now is not None:
                return now
            remaining -= _WAIT_SLICE_S
            if remaining <= 0:
                raise _error(11, f"doorbell {key} still {last_seen} after {timeout_s} s "
                                 "(is spacs-plant running with --mode lockstep on this host?)")

    def lockstep_frames(self, reads=(), timeout_s=10.0, disconnect=None):
        """Yields each frame the simulator publishes, once, with `reads` read in one batch.

        Answer each with step(commands): the commands and the ack go out in one batch, the
        ack last. A frame left unanswered is acknowledged without commands before the next.
        disconnect: 0x310A bits to hold (refreshed every second of sim time, well inside
        FSUIPC's 10 s), so that the commands, not the scenario's pilot, move the surfaces.
        Ends after the simulator's last frame (Frame.stopped) is acknowledged.
        """
        self._refuse_pending("lockstep_frames")
        reads = list(reads)
        seen, first = 0, True
        self._disconnect = None if disconnect is None else [int(disconnect), None]
        while True:
            seen = self.wait_doorbell("spacs_lockstep_frame", seen, timeout_s)
            for key in ("spacs_sim_time", "spacs_sim_status", *reads):
                self._s.queue_read(key)
            values = self._s.process()
            frame = Frame(seen, values[0], int(values[1]), dict(zip(reads, values[2:])))
            if first and frame.stopped:
                continue  # the last frame of an earlier run on this host: wait for the next run
            first = False
            self._frame = frame
            yield frame
            if self._frame is frame:
                self.step()
            if frame.stopped:
                return

    def step(self, commands=None):
        """Writes {name: SI value} and then the ack of the current lockstep frame, in one batch."""
        frame = self._frame
        if frame is None:
            raise RuntimeError("step() answers a frame of lockstep_frames(); there is none waiting")
        for key, value in (commands or {}).items():
            self.queue_write(key, value)
        if self._disconnect is not None:
            bits, last = self._disconnect
            if last is None or frame.sim_time_s - last >= _DISCONNECT_REFRESH_S:
                self._s.queue_write("axis_disconnect", float(bits))
                self._disconnect[1] = frame.sim_time_s
        self._s.queue_write("spacs_lockstep_ack", float(frame.number))
        self._frame = None
        self._s.process()

    # ---- life cycle --------------------------------------------------------------------
    def close(self):
        self._s.close()

    @property
    def closed(self):
        return not self._s.is_open

    @property
    def uri(self):
        return self._s.uri

    @property
    def fsuipc_version(self):
        return self._s.fsuipc_version

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"<spacs.Client {self.uri} {'closed' if self.closed else 'open'}>"

    def _refuse_pending(self, what):
        if self._s.queued:
            raise RuntimeError(f"{what}() would send the {self._s.queued} queued requests too: "
                               "call process() first")
