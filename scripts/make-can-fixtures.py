#!/usr/bin/env python3
"""Writes tests/fixtures/can/: a simulated raw CAN bus log and asammdf's decoding of it.

  joint-braking.mf4   `roadid simulate paper-joint-braking --out …mf4`: the scenario's
                      measured signals as raw CAN frames at 100 Hz per message (three
                      messages, staggered), in an MDF4 bus-logging file
  joint-braking.dbc   the DBC the simulator writes beside it
  asammdf.json        what asammdf 8.8 (with canmatrix) decodes from the pair: per signal
                      its unit, its message's timestamps and its values
  identification.json asammdf's reading of `roadid identify joint-braking.mf4 --dbc … --out
                      result.mf4`: per channel its unit, sample count, and (for the roads,
                      through their value-to-text conversion) the texts; crates/cli/tests
                      checks that roadid's MF4 output still reads so

asammdf reading the file, and decoding it with the DBC, checks roadid's MF4 bus writer;
crates/io/tests/can_fixture.rs checks roadid's reader and decoder against asammdf's values.

Needs `pip install asammdf` (8.x) and cargo. Run from the repository root:
    python3 scripts/make-can-fixtures.py
"""

import json
import subprocess
from pathlib import Path

from asammdf import MDF

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "fixtures" / "can"


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    mf4 = OUT / "joint-braking.mf4"
    subprocess.run(
        ["cargo", "run", "--quiet", "-p", "roadid-cli", "--", "simulate",
         "paper-joint-braking", "--out", str(mf4)],
        check=True, cwd=ROOT,
    )
    dbc = mf4.with_suffix(".dbc")
    decoded = MDF(mf4).extract_bus_logging({"CAN": [(str(dbc), 0)]})
    signals = {}
    for group in decoded.groups:
        for channel in group.channels[1:]:
            s = decoded.get(channel.name)
            signals[channel.name] = {
                "unit": s.unit,
                "time": s.timestamps.tolist(),
                "values": s.samples.astype(float).tolist(),
            }
    (OUT / "asammdf.json").write_text(json.dumps(signals, indent=None) + "\n")
    print(f"{len(signals)} signals decoded by asammdf from {mf4.name}")
    result = OUT / "identification.mf4"
    subprocess.run(
        ["cargo", "run", "--quiet", "-p", "roadid-cli", "--", "identify", str(mf4),
         "--dbc", str(dbc), "--out", str(result)],
        check=True, cwd=ROOT,
    )
    read = MDF(result)
    channels = {}
    for channel in read.groups[0].channels:
        s = read.get(channel.name)
        entry = {"unit": s.unit, "samples": len(s)}
        if s.samples.dtype.kind in "SO":
            entry["texts"] = [t.decode() if isinstance(t, bytes) else str(t) for t in s.samples]
        channels[channel.name] = entry
    (OUT / "identification.json").write_text(json.dumps(channels) + "\n")
    result.unlink()
    print(f"{len(channels)} channels of roadid's MF4 output read by asammdf")


if __name__ == "__main__":
    main()
