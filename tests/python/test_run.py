"""hybridnav.run: the CLI's run, with its outputs as numpy arrays."""
import json
import os
import threading
import time

import numpy as np
import pytest

import hybridnav
from conftest import EXPERIMENT2, NOISY, cli_run, read_csv


def assert_same_table(table, csv):
    assert list(table) == list(csv)
    for column in csv:
        np.testing.assert_array_equal(table[column], csv[column], err_msg=column)


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
def test_run_matches_the_cli_trajectory_exactly(tmp_path, mode, noisy_cli_run):
    overrides = NOISY if mode == "physics" else {"timing.duration_s": "3"}
    cli_dir = noisy_cli_run if mode == "physics" else cli_run(EXPERIMENT2, tmp_path / "cli", overrides.items(), mode)
    r = hybridnav.run(hybridnav.load_scenario(EXPERIMENT2, overrides), mode=mode)
    assert r["ok"], r["error"]
    assert_same_table(r["trajectory"], read_csv(cli_dir / "trajectory.csv"))
    assert r["trajectory"]["t_s"].dtype == np.float64
    assert r["trajectory"]["t_s"][-1] == pytest.approx(float(overrides["timing.duration_s"]), abs=0.04)
    summary = json.loads((cli_dir / "summary.json").read_text())
    for key in ("wall_time_s", "real_time_factor", "scenario_file"):
        summary.pop(key), r["summary"].pop(key)
    assert r["summary"] == summary
    with open(cli_dir / "events.csv") as f:
        cli_kinds = [line.split(",")[1] for line in f.readlines()[1:]]
    assert list(r["events"]["kind"]) == cli_kinds
    # The series has one sample per observation; its V is V at the logged positions.
    series = r["series"]
    assert len(series["t_s"]) == len(series["V"]) == len(series["min_pair_distance_m"])
    assert np.all(np.diff(series["t_s"]) > 0)
    assert series["V"].min() >= 0


def test_run_writes_a_folder_only_when_asked(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.5"})
    hybridnav.run(s)
    assert list(tmp_path.iterdir()) == []
    r = hybridnav.run(s, out=tmp_path / "run", force=True)
    names = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert names == [".hybridnav-run", "events.csv", "scenario.yaml", "snapshots", "summary.json", "timeseries.csv",
                     "trajectory.csv"]
    assert [os.path.basename(p) for p in r["snapshots"]] == ["t_000.00.png"]
    assert all(os.path.exists(p) for p in r["snapshots"])  # where the run landed, not its staging folder
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no staging folder, no lock file left
    with pytest.raises(ValueError, match="not empty"):
        hybridnav.run(s, out=tmp_path / "run")
    # As `hybridnav run --force`: only a folder hybridnav made is replaced.
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "summary.json").write_text("the user's own")
    with pytest.raises(ValueError, match="not made by hybridnav"):
        hybridnav.run(s, out=tmp_path / "mine", force=True)
    assert (tmp_path / "mine" / "summary.json").read_text() == "the user's own"


def test_read_summary_reads_a_run_folder_strictly(tmp_path):
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.5", "snapshots.times_s": "[]"})
    r = hybridnav.run(s, out=tmp_path / "run", force=True)
    summary = hybridnav.read_summary(tmp_path / "run" / "summary.json")
    assert summary == r["summary"]
    assert summary == json.loads((tmp_path / "run" / "summary.json").read_text())
    # An unknown key is refused with the file and the key, as `hybridnav merge` refuses it.
    summary["colisions"] = 0
    (tmp_path / "bad.json").write_text(json.dumps(summary))
    with pytest.raises(RuntimeError, match=r"bad\.json: colisions: unknown key"):
        hybridnav.read_summary(tmp_path / "bad.json")


def test_run_returns_the_time_series_of_timeseries_csv(tmp_path):
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "5", "snapshots.times_s": "[]"})
    r = hybridnav.run(s, out=tmp_path / "run", force=True)
    with open(tmp_path / "run" / "timeseries.csv") as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f]
    ts = r["timeseries"]
    assert list(ts.keys()) == header
    assert len(ts["t_s"]) == len(rows) > 10
    for c, name in enumerate(header):
        for i, row in enumerate(rows):
            try:
                expected = float(row[c])
            except ValueError:  # a text column (which pair, which obstacle): NaN in the table
                assert np.isnan(ts[name][i])
                continue
            assert ts[name][i] == expected, (name, i)


def test_run_rejects_an_unknown_mode():
    with pytest.raises(ValueError, match="physics"):
        hybridnav.run(EXPERIMENT2, mode="bullet")


def test_run_releases_the_gil():
    # 90 simulated s: a few tenths of a second of physics even at several hundred times real time.
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "90", "snapshots.times_s": "[]"})
    hybridnav.run(s, mode="kinematic")  # builds the controller once
    done = threading.Event()
    ticks = []

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        start = time.perf_counter()
        hybridnav.run(s)
        end = time.perf_counter()
    finally:
        done.set()
        counter.join()
    during = [t for t in ticks if start < t < end]
    # With the GIL held the counter would stand still for the whole run.
    assert end - start > 0.05
    assert len(during) > 10
