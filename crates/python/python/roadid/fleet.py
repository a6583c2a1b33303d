"""Fleet runs on Dask: every log an independent task, a pure function of
(log, configuration) -> a result file and its summary rows.

``run(logs, out_dir, config=None, dbc=(), format="parquet", client=None)`` identifies each
log as ``roadid batch`` does (the same result files, named the same way: the log's stem,
``-2``, ``-3``, ... where stems repeat; a log's sidecar ``STEM.truth.json`` gives its truth
columns, as in ``roadid batch``) and gives the summary as a pandas DataFrame, one
row per log and wheel with ``roadid batch``'s summary columns, also written to
``out_dir/summary.parquet``. A log that fails gives one row with ``status`` "failed" and
its ``error``; it never stops the run. ``client`` is a ``dask.distributed.Client`` (a
``LocalCluster``'s, or a real cluster's); without one the tasks run on Dask's local
scheduler.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Iterable

from . import _config_json, _dbcs, _roadid, _truth_json


def result_names(logs: Iterable[Any], out_dir: Any, format: str) -> list[Path]:
    """Each log's result file in ``out_dir``: ``roadid batch``'s naming (the same code)."""
    return [Path(p) for p in _roadid.result_paths([os.fspath(l) for l in logs], os.fspath(out_dir), format)]


def summarise_log(log: Any, result: Any, config_json: str | None, dbcs: list, format: str) -> list[dict]:
    """One task: ``log`` identified into ``result``; its summary rows."""
    log, result = os.fspath(log), os.fspath(result)
    try:
        with open(log, "rb") as f:
            data = f.read()
        wheels = _roadid.identify_to_file(data, log, result, format, config_json, dbcs,
                                          _truth_json(None, log))
    except (OSError, ValueError) as e:
        if os.path.exists(result):
            os.remove(result)
        return [{"log": log, "status": "failed", "error": str(e)}]
    return [{"log": log, "status": "ok", "result": result, **w} for w in wheels]


def run(logs: Iterable[Any], out_dir: Any, config: Any = None, dbc: Iterable[Any] = (),
        format: str = "parquet", client: Any = None):
    """Identifies ``logs`` on Dask; the summary DataFrame (see the module's help)."""
    import dask
    import pandas as pd

    logs = list(logs)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    config_json, dbcs = _config_json(config), _dbcs(dbc)
    tasks = [
        dask.delayed(summarise_log, pure=True)(log, result, config_json, dbcs, format)
        for log, result in zip(logs, result_names(logs, out, format))
    ]
    if client is not None:
        rows = client.gather(client.compute(tasks))
    else:
        rows = dask.compute(*tasks)
    frame = pd.DataFrame([row for job in rows for row in job])
    frame.to_parquet(out / "summary.parquet", index=False)
    return frame
