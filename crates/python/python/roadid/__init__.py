"""roadid from Python: the same reading, mapping, estimator and results as the CLI.

- ``identify(log, config=None, dbc=())`` identifies a log and returns a dict of numpy
  arrays, one entry per sample and wheel in the CLI's row order (sample by sample, wheels
  ``fl``, ``fr``, ``rl``, ``rr``), with the CLI's columns (``COLUMNS``): ``time, wheel,
  slip, mu, fx, fz, road, mu_max, s_op, confidence, mu_max_lo, mu_max_hi, mu_seen, mu_sliding,
  mu_max_table, scale, scale_std, target_slip, flags``. Numbers are float64 (NaN where not available), ``wheel`` and ``road`` are
  strings (``road`` is None where no road is identified), ``flags`` the quality flags'
  bits (``FLAG_NAMES``). ``identify(..., frame=True)`` gives a pandas DataFrame.
- ``log`` is a path, the bytes of a file (CSV, MDF, candump or ASC trace), an asammdf
  ``MDF`` object (its channels go in with their own time axes and units), a pandas
  DataFrame, or a dict of arrays on one time axis whose keys may carry units
  (``"vx [km/h]"``); a time column, or a DataFrame's float index, gives the time.
- ``config`` is a dict (as ``default_config()`` gives), a path to a JSON configuration,
  or None for the default.
- ``truth`` is the engineer's marks of known road or μmax (a ``STEM.truth.json`` file, as
  the workbench saves it and the CLI reads it with ``--truth``): a path, the file's text,
  or its dict. For a log given as a path without ``truth``, its sidecar
  ``STEM.truth.json`` beside it is used where there is one, as the CLI does. With marks
  the result gains ``road_true`` (the marked road's name, None where no mark gives one)
  and ``mu_max_true`` (NaN where none), the CLI's ``road_true`` and ``mu_max_true``.
- ``read_log(log, dbc=())`` gives a log's channels on its one time base as roadid reads
  them: ``{name: (unit, array)}``.
- A log or configuration roadid cannot read is a ``ValueError`` with the CLI's message;
  a file that cannot be opened is Python's own ``OSError``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Mapping

import numpy as np

from . import _roadid

__all__ = ["identify", "read_log", "default_config", "FLAG_NAMES", "COLUMNS", "WHEELS"]

#: The wheels, in the order of the ``wheel`` codes.
WHEELS = ("fl", "fr", "rl", "rr")
#: Each quality flag's bit, as ``roadid_core::SampleFlags`` defines them.
FLAG_NAMES = dict(_roadid.flag_names())
#: The result's columns, in the CLI's order.
COLUMNS = tuple(_roadid.column_names())


def default_config() -> dict:
    """roadid's default configuration, as a dict."""
    return json.loads(_roadid.default_config())


def _config_json(config: Any) -> str | None:
    if config is None:
        return None
    if isinstance(config, (str, os.PathLike)):
        with open(config, encoding="utf-8") as f:
            return f.read()
    return json.dumps(config)


def _truth_json(truth: Any, log: Any) -> str | None:
    """A truth file's text: ``truth`` as a path, text or dict, else ``log``'s sidecar."""
    if truth is None:
        if not isinstance(log, (str, os.PathLike)):
            return None
        sidecar = _roadid.sidecar_path(os.fspath(log))
        if not os.path.exists(sidecar):
            return None
        truth = sidecar
    if isinstance(truth, os.PathLike) or (isinstance(truth, str) and not truth.lstrip().startswith("{")):
        with open(truth, encoding="utf-8") as f:
            return f.read()
    if isinstance(truth, str):
        return truth
    return json.dumps(truth)


def _dbcs(dbc: Iterable[Any]) -> list[tuple[str, bytes]]:
    out = []
    for d in [dbc] if isinstance(dbc, (str, os.PathLike)) else dbc:
        with open(d, "rb") as f:
            out.append((os.fspath(d), f.read()))
    return out


def _floats(values: Any) -> bytes:
    return np.ascontiguousarray(values, dtype="<f8").tobytes()


def _is_numeric(values: np.ndarray) -> bool:
    return values.dtype.kind in "biuf"


def _signals_of_mdf(mdf: Any) -> list[tuple[str, str, bytes, bytes]]:
    signals = []
    for signal in mdf.iter_channels():
        samples = np.asarray(signal.samples)
        if samples.ndim != 1 or not _is_numeric(samples):
            continue
        unit = signal.unit if isinstance(signal.unit, str) else ""
        signals.append((signal.name, unit, _floats(signal.timestamps), _floats(samples)))
    return signals


def _columns_of(table: Any) -> list[tuple[str, bytes]]:
    columns = []
    # A DataFrame whose index holds times (asammdf's to_dataframe) gives its time.
    if hasattr(table, "index") and not isinstance(table, Mapping):
        index = np.asarray(table.index)
        if index.dtype.kind == "f":
            name = getattr(table.index, "name", None)
            columns.append((name if isinstance(name, str) else "time", _floats(index)))
    for name, values in table.items():
        values = np.asarray(values)
        if _is_numeric(values):
            columns.append((str(name), _floats(values)))
    return columns


def _raw(log: Any, config: str | None, dbc: Iterable[Any], truth: str | None) -> dict:
    if isinstance(log, (str, os.PathLike)):
        with open(log, "rb") as f:
            data = f.read()
        return _roadid.identify_bytes(data, os.fspath(log), config, _dbcs(dbc), truth)
    if isinstance(log, (bytes, bytearray, memoryview)):
        return _roadid.identify_bytes(bytes(log), "log", config, _dbcs(dbc), truth)
    if hasattr(log, "iter_channels"):
        return _roadid.identify_signals(_signals_of_mdf(log), config, truth)
    if isinstance(log, Mapping) or hasattr(log, "items"):
        return _roadid.identify_columns(_columns_of(log), config, truth)
    raise ValueError(
        f"a log is a path, bytes, an asammdf MDF, a DataFrame or a dict of arrays, not {type(log).__name__}"
    )


def identify(log: Any, config: Any = None, dbc: Iterable[Any] = (), frame: bool = False,
             truth: Any = None):
    """Identifies ``log`` (see the module's help): a dict of numpy arrays, or a DataFrame."""
    raw = _raw(log, _config_json(config), dbc, _truth_json(truth, log))
    roads = np.array(list(raw["road_names"]) + [None], dtype=object)
    out: dict[str, np.ndarray] = {}
    for name in COLUMNS:
        if name == "wheel":
            out[name] = np.array(WHEELS, dtype=object)[np.frombuffer(raw["wheel"], "u1")]
        elif name == "road":
            out[name] = roads[np.frombuffer(raw["road"], "<i4")]
        elif name == "flags":
            out[name] = np.frombuffer(raw["flags"], "<u2").copy()
        else:
            out[name] = np.frombuffer(raw[name], "<f8").copy()
    if "road_true" in raw:
        marked = np.array(list(raw["road_true_names"]) + [None], dtype=object)
        out["road_true"] = marked[np.frombuffer(raw["road_true"], "<i4")]
        out["mu_max_true"] = np.frombuffer(raw["mu_max_true"], "<f8").copy()
    if frame:
        import pandas as pd

        return pd.DataFrame(out)
    return out


def read_log(log: Any, dbc: Iterable[Any] = ()) -> dict:
    """A log file's channels on its one time base: ``{name: (unit, float64 array)}``."""
    if isinstance(log, (str, os.PathLike)):
        with open(log, "rb") as f:
            data, name = f.read(), os.fspath(log)
    else:
        data, name = bytes(log), "log"
    return {
        n: (unit, np.frombuffer(values, "<f8").copy())
        for n, unit, values in _roadid.read_log(data, name, _dbcs(dbc))
    }
