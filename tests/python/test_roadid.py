"""The roadid Python package against the roadid CLI and independent readers.

- ``identify`` gives the CLI's results bit for bit (the CLI's ``--precision full`` CSV is
  shortest round-trip text, so each float reads back exactly), whatever form the log
  comes in: a path, bytes, a pandas DataFrame, a dict of arrays, an asammdf ``MDF``.
- The CLI's Parquet output is read by pandas (pyarrow), polars and DuckDB as they are.

The CLI is ``$ROADID_BIN`` (scripts/test.sh: the debug build ``cargo test`` made).
"""

import csv
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import roadid

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("ROADID_BIN", str(ROOT / "target" / "debug" / "roadid"))
NUMBERS = [c for c in roadid.COLUMNS if c not in ("wheel", "road", "flags")]


def cli(*args):
    run = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    path = tmp_path_factory.mktemp("logs") / "joint.csv"
    cli("simulate", "paper-joint-braking", "--rate", "500", "--out", path)
    return path


def cli_rows(*args):
    text = cli("identify", *args, "--precision", "full")
    return list(csv.DictReader(text.splitlines()))


def assert_same_as_cli(result, rows):
    assert list(rows[0].keys()) == list(roadid.COLUMNS), "the CLI's header"
    assert len(result["time"]) == len(rows)
    for name in NUMBERS:
        want = np.array([float(r[name]) if r[name] else math.nan for r in rows])
        # Bit for bit: equal, NaN where the CLI's field is empty.
        np.testing.assert_array_equal(result[name], want, err_msg=name)
    assert list(result["wheel"]) == [r["wheel"] for r in rows]
    assert [r or "" for r in result["road"]] == [r["road"] for r in rows]
    names = {bit: name for name, bit in roadid.FLAG_NAMES.items()}
    flags = ["|".join(names[b] for b in sorted(names) if f & b) for f in result["flags"]]
    assert flags == [r["flags"] for r in rows]


def test_identify_a_path_or_bytes_is_the_cli_bit_for_bit(log):
    rows = cli_rows(log)
    assert_same_as_cli(roadid.identify(log), rows)
    assert_same_as_cli(roadid.identify(log.read_bytes()), rows)
    assert sum(1 for r in rows if r["road"]) > len(rows) // 2, "the log identifies"


def burckhardt_peak(c1, c2, c3):
    """μmax of c1·(1 − e^(−c2·s)) − c3·s, by hand: at s_op = ln(c1·c2/c3)/c2."""
    s_op = math.log(c1 * c2 / c3) / c2
    return c1 * (1 - math.exp(-c2 * s_op)) - c3 * s_op


def test_truth_marks_give_the_clis_truth_columns(log, tmp_path):
    drive = tmp_path / "drive.csv"
    drive.write_bytes(log.read_bytes())
    marks = {"roadid_truth": 1, "marks": [
        {"from_s": 1.0, "to_s": 3.0, "road": "wet asphalt"},
        {"from_s": 4.0, "to_s": 5.0, "mu_max": 0.42, "wheels": ["fl"]},
    ]}
    sidecar = tmp_path / "drive.truth.json"
    sidecar.write_text(json.dumps(marks))
    # The CLI takes the sidecar beside the log, as the package does for a path.
    rows = list(csv.DictReader(cli("identify", drive, "--precision", "full").splitlines()))
    assert list(rows[0].keys()) == list(roadid.COLUMNS) + ["road_true", "mu_max_true"]
    given = [roadid.identify(drive), roadid.identify(drive.read_bytes(), truth=marks),
             roadid.identify(drive.read_bytes(), truth=sidecar),
             roadid.identify(drive.read_bytes(), truth=json.dumps(marks))]
    want_mu = np.array([float(r["mu_max_true"]) if r["mu_max_true"] else math.nan for r in rows])
    for result in given:
        assert [r or "" for r in result["road_true"]] == [r["road_true"] for r in rows]
        np.testing.assert_array_equal(result["mu_max_true"], want_mu)
    # By hand: the marks are [from, to); a road's μmax is its Burckhardt curve's peak.
    result = given[0]
    t, wheel = result["time"], result["wheel"]
    wet = (t >= 1.0) & (t < 3.0)
    assert set(result["road_true"][wet]) == {"wet asphalt"}
    assert set(result["road_true"][~wet]) == {None}
    road = next(r for r in roadid.default_config()["roads"] if r["name"] == "wet asphalt")
    np.testing.assert_allclose(result["mu_max_true"][wet], burckhardt_peak(road["c1"], road["c2"], road["c3"]), rtol=1e-6)
    fl = (wheel == "fl") & (t >= 4.0) & (t < 5.0)
    assert abs(fl.sum() - 500) <= 1, "a second of fl samples at 500 Hz"
    assert np.all(result["mu_max_true"][fl] == 0.42)
    assert np.all(np.isnan(result["mu_max_true"][~(wet | fl)]))
    # Without marks, no truth columns.
    assert "road_true" not in roadid.identify(drive.read_bytes())


def test_a_dataframe_or_dict_of_columns_is_read_as_the_file_is(log):
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(log)
    rows = cli_rows(log)
    assert_same_as_cli(roadid.identify(frame), rows)
    columns = {name: frame[name].to_numpy() for name in frame.columns
               if frame[name].dtype.kind == "f"}
    assert_same_as_cli(roadid.identify(columns), rows)
    as_frame = roadid.identify(log, frame=True)
    assert list(as_frame.columns[:9]) == ["time", "wheel", "slip", "mu", "fx", "fz",
                                         "road", "mu_max", "s_op"]


def test_an_asammdf_mdf_goes_straight_in(log, tmp_path):
    asammdf = pytest.importorskip("asammdf")
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(log)
    time = frame.iloc[:, 0].to_numpy()
    mdf = asammdf.MDF(version="4.10")
    signals = []
    for header in frame.columns[1:]:
        values = frame[header].to_numpy()
        if values.dtype.kind != "f":
            continue
        name, _, unit = header.partition(" [")
        signals.append(asammdf.Signal(values, time, name=name, unit=unit.rstrip("]")))
    mdf.append(signals)
    path = tmp_path / "joint.mf4"
    mdf.save(path, overwrite=True)
    with asammdf.MDF(path) as opened:
        result = roadid.identify(opened)
    # Every channel shares the master, so none is interpolated: the file's values.
    assert_same_as_cli(result, cli_rows(path))


def test_a_configuration_dict_or_file_is_the_cli_config(log, tmp_path):
    config = roadid.default_config()
    config["estimator"]["window_s"] = 0.3
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    rows = cli_rows(log, "--config", path)
    assert_same_as_cli(roadid.identify(log, config=config), rows)
    assert_same_as_cli(roadid.identify(log, config=path), rows)
    default = roadid.identify(log)
    assert not np.array_equal(default["mu_max"], roadid.identify(log, config=config)["mu_max"],
                              equal_nan=True)


def test_read_log_gives_the_channels_roadid_reads(log):
    channels = roadid.read_log(log)
    with open(log) as f:
        header = next(csv.reader(f))
    assert channels["vx"][0] == "m/s"
    vx = np.loadtxt(log, delimiter=",", skiprows=1, usecols=header.index("vx [m/s]"))
    np.testing.assert_array_equal(channels["vx"][1], vx)


def test_bad_input_is_a_value_error_with_the_clis_message():
    with pytest.raises(ValueError, match="no data rows"):
        roadid.identify(b"time,vx\n")
    with pytest.raises(ValueError, match="forgetting_factor"):
        config = roadid.default_config()
        config["estimator"]["forgetting_factor"] = 1.5
        roadid.identify({"time": [0.0, 0.001], "vx": [1.0, 1.0]}, config=config)
    with pytest.raises(ValueError, match="a log is a path"):
        roadid.identify(42)


def test_parquet_is_read_by_pandas_polars_and_duckdb(log, tmp_path):
    pd = pytest.importorskip("pandas")
    pl = pytest.importorskip("polars")
    duckdb = pytest.importorskip("duckdb")
    path = tmp_path / "result.parquet"
    cli("identify", log, "--out", path)
    rows = cli_rows(log)
    frame = pd.read_parquet(path)
    assert list(frame.columns) == list(rows[0].keys())
    assert len(frame) == len(rows)
    assert str(frame["wheel"].dtype) == "int8" and str(frame["flags"].dtype) == "uint16"
    np.testing.assert_array_equal(frame["time"].to_numpy(), [float(r["time"]) for r in rows])
    for name in ["slip", "mu", "fx", "mu_max"]:
        want = np.array([float(r[name]) if r[name] else math.nan for r in rows])
        # Stored as float32 at the default precision: its rounding of each float64.
        np.testing.assert_array_equal(frame[name].to_numpy(), want.astype(np.float32),
                                      err_msg=name)
    roads = frame["road"].astype(object).where(frame["road"].notna(), "").tolist()
    assert roads == [r["road"] for r in rows]
    assert pl.read_parquet(path).shape == frame.shape
    counts = dict(duckdb.sql(f"select road, count(*) from '{path}' group by road").fetchall())
    assert counts.get("snow", 0) == sum(1 for r in rows if r["road"] == "snow")


def test_a_dask_fleet_run_is_roadid_batch(log, tmp_path):
    pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    pd = pytest.importorskip("pandas")
    from roadid import fleet

    logs = tmp_path / "logs"
    logs.mkdir()
    for name, scenario in [("a", "paper-braking"), ("b", "snow-braking")]:
        cli("simulate", scenario, "--rate", "500", "--out", logs / f"{name}.csv")
    (logs / "c.csv").write_text("time,vx\n")
    paths = sorted(logs.iterdir())
    batch = tmp_path / "batch"
    run = subprocess.run([BIN, "batch", *map(str, paths), "--out", str(batch), "--format", "parquet"],
                         capture_output=True, text=True)
    assert run.returncode == 1, run.stderr
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        summary = fleet.run(paths, tmp_path / "fleet", client=client)
    want = pd.read_csv(batch / "summary.csv", keep_default_na=False)
    assert len(summary) == len(want) == 4 + 4 + 1
    assert list(summary["status"]) == list(want["status"])
    assert summary["error"].iloc[-1] == want["error"].iloc[-1]
    ok = summary["status"] == "ok"
    for column in want.columns:
        if column in ("log", "result", "status", "error", "wheel"):
            continue
        got = pd.to_numeric(summary.loc[ok, column]).to_numpy(dtype=float)
        # An empty field (no figure: mu_sliding_median of a wheel that never locked) is NaN.
        expected = pd.to_numeric(want.loc[ok.to_numpy(), column].replace("", np.nan)).to_numpy(dtype=float)
        # summary.csv holds six significant digits.
        np.testing.assert_allclose(got, expected, rtol=5e-6, atol=1e-12, err_msg=column)
    for name in ["a", "b"]:
        pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "fleet" / f"{name}.parquet"),
                                      pd.read_parquet(batch / f"{name}.parquet"))
    assert not (tmp_path / "fleet" / "c.parquet").exists()
    assert pd.read_parquet(tmp_path / "fleet" / "summary.parquet").shape == summary.shape
    # roadid batch's own summary.parquet: the fleet's figures exactly (both unrounded).
    parquet = pd.read_parquet(batch / "summary.parquet")
    assert list(parquet.columns) == list(want.columns)
    for column in want.columns:
        if column in ("log", "result"):
            continue
        mine = parquet.loc[ok.to_numpy(), column]
        theirs = summary.loc[ok, column]
        if column in ("status", "wheel", "error"):
            assert list(mine.fillna("")) == list(theirs.fillna("")), column
        else:
            np.testing.assert_array_equal(mine.to_numpy(dtype=float),
                                          theirs.to_numpy(dtype=float), err_msg=column)
    assert parquet["error"].iloc[-1] == want["error"].iloc[-1]
