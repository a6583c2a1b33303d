"""Two builds of a command, timed side by side: runs them interleaved (A, B, A, B, ...)
`--runs` times each and prints each one's median and least wall and user CPU time.

On these 2-core machines the same binary varies by 10-15 % from run to run, and the
machine drifts between faster and slower phases; interleaving puts both builds in the
same phases, and only a difference well beyond the spread of either is worth recording
(docs/benchmarks.md).

    python3 scripts/bench/ab.py --runs 8 /tmp/roadid-old target/release/roadid \\
        -- identify /tmp/long.csv --out /tmp/out.parquet

Each command's output goes to /dev/null; a run that fails stops the comparison.
"""
import argparse
import resource
import statistics
import subprocess
import sys
import time


def timed(command):
    """Wall and user CPU seconds of one run of `command`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - start
    return wall, resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("args", nargs=argparse.REMAINDER)
    options = parser.parse_args()
    args = options.args[1:] if options.args[:1] == ["--"] else options.args
    # A list, not a dict: the same binary twice measures the machine's own spread.
    times = [(options.a, []), (options.b, [])]
    for _ in range(options.runs):
        for binary, runs in times:
            try:
                runs.append(timed([binary, *args]))
            except subprocess.CalledProcessError as failed:
                sys.exit(f"{binary} failed with status {failed.returncode}")
    for binary, runs in times:
        walls, users = [w for w, _ in runs], [u for _, u in runs]
        print(
            f"{binary}: wall median {statistics.median(walls):.3f} s, least {min(walls):.3f} s; "
            f"user median {statistics.median(users):.3f} s ({len(runs)} runs)"
        )


if __name__ == "__main__":
    main()
