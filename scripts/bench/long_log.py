"""A 10-minute, 1 kHz, four-wheel log for the end-to-end benchmarks: the simulator's
10-second joint braking (roadid simulate) tiled 60 times, time running on, its 11 input
columns only, each number at a logger's resolution (time to the ms, the rest to 7
significant digits).

Usage: long_log.py SIMULATED.csv OUT.csv
"""

import sys


def main(source, out_path):
    with open(source) as f:
        header = f.readline().rstrip("\n").split(",")[:11]
        rows = [line.rstrip("\n").split(",")[:11] for line in f]
    span = float(rows[-1][0])
    with open(out_path, "w") as out:
        out.write(",".join(header) + "\n")
        for k in range(60):
            for row in rows:
                t = float(row[0]) + k * span
                out.write("%.3f," % t + ",".join("%.7g" % float(x) for x in row[1:]) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:3])
