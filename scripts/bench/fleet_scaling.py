"""Fleet throughput on Dask: roadid.fleet.run over copies of a log, on a LocalCluster of
1 and 2 worker processes (one thread each), and the per-log overhead from many small logs.

Usage: fleet_scaling.py LONG.csv SHORT.csv WORKDIR   (scripts/bench.sh runs it)
"""

import shutil
import sys
import time
from pathlib import Path

from dask.distributed import Client, LocalCluster

from roadid import fleet


def copies(source, folder, n):
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for k in range(n):
        path = folder / f"log{k:04d}.csv"
        shutil.copyfile(source, path)
        paths.append(path)
    return paths


def timed(paths, out, workers):
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        fleet.run(paths[:1], out / "warm", client=client)
        start = time.perf_counter()
        summary = fleet.run(paths, out / "run", client=client)
        seconds = time.perf_counter() - start
    assert (summary["status"] == "ok").all()
    shutil.rmtree(out)
    return seconds


def main(long_log, short_log, workdir):
    work = Path(workdir)
    longs = copies(long_log, work / "long", 6)
    shorts = copies(short_log, work / "short", 200)
    samples = sum(1 for _ in open(long_log)) - 1
    for workers in (1, 2):
        t = timed(longs, work / "out", workers)
        rate = 4 * samples * len(longs) / t / 1e6
        print(f"{workers} worker(s): 6 ten-minute logs in {t:.2f} s, {rate:.2f} M wheel-samples/s")
    for workers in (1, 2):
        t = timed(shorts, work / "out", workers)
        print(f"{workers} worker(s): 200 short logs in {t:.2f} s, {1000 * t / len(shorts):.1f} ms per log")


if __name__ == "__main__":
    main(*sys.argv[1:4])
