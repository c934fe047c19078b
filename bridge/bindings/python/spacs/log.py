"""Offset logs (.sol) as numpy arrays.

    log = spacs.log.load("runs/herbst-case1/offsets.sol")
    pitch = log["pitch"]                 # Series: every value any batch carried
    pitch.time_s, pitch.frame, pitch.value, pitch.is_write, pitch.client
    table = log.table(["pitch", "elevator_input"], client="spacs-controller")
    table["frame"], table["pitch"]       # one row per frame, like `spacs log csv`

Values are SI (spacs.offset(name).unit); time_s counts from the start of the log.
"""
import json
from collections import namedtuple

import numpy as np

from . import _spacs

Series = namedtuple("Series", "time_s frame value is_write client batch")
Series.__doc__ = ("One offset's values in log order: log time (s), simulator frame, SI value, "
                  "write data or read reply, client index (Log.clients), batch index")


class Log:
    """An offset log read whole; a damaged tail is kept out and named in .state/.problem."""

    def __init__(self, path):
        raw = _spacs.read_log(str(path))
        self.path = str(path)
        self.header = raw["header"]
        self.metadata = json.loads(self.header["metadata_json"] or "{}")
        self.clients = list(raw["clients"])
        self.batches = raw["batches"]  # time_s, frame, client of every applied batch
        self.state, self.problem = raw["state"], raw["problem"]
        self._series = {name: Series(**s) for name, s in raw["series"].items()}

    @property
    def names(self):
        """The catalog entries this log carries values of."""
        return sorted(self._series)

    def __contains__(self, name):
        return name in self._series

    def __getitem__(self, name):
        if name not in self._series:
            raise KeyError(f"{self.path} carries no values of '{name}' "
                           f"(it has {len(self._series)} offsets: Log.names lists them)")
        return self._series[name]

    def table(self, names, client=None):
        """One row per frame, the values as they stood after the frame's last batch
        (NaN before the first), as `spacs log csv` prints: a dict of arrays with
        'frame', 'log_time_s' and one column per name. client: only its batches."""
        batch_frame = self.batches["frame"]
        keep = np.ones(len(batch_frame), dtype=bool)
        if client is not None:
            if client not in self.clients:
                raise KeyError(f"no client '{client}' in {self.path} (clients: {', '.join(self.clients)})")
            ids = [i for i, c in enumerate(self.clients) if c == client]
            keep = np.isin(self.batches["client"], ids)
        kept = np.flatnonzero(keep)
        frames = batch_frame[kept]
        # A row closes where the next kept batch has another frame, and at the end.
        last = np.flatnonzero(np.append(frames[1:] != frames[:-1], True)) if len(kept) else kept
        row_end = kept[last]
        out = {"frame": batch_frame[row_end], "log_time_s": self.batches["time_s"][row_end]}
        catalog = {row["name"] for row in _spacs.catalog()}
        for name in names:
            if name not in catalog:
                raise KeyError(f"no offset named '{name}' in the catalog (spacs.offsets() names them all)")
            s = self._series.get(name)
            column = np.full(len(row_end), np.nan)
            if s is not None:
                mine = keep[s.batch]
                batch, value = s.batch[mine], s.value[mine]
                latest = np.searchsorted(batch, row_end, side="right") - 1
                column = np.where(latest >= 0, value[np.maximum(latest, 0)], np.nan)
            out[name] = column
        return out


def load(path):
    """Reads an offset log; RuntimeError naming the file when it is not one."""
    return Log(path)
