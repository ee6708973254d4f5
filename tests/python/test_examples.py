"""The Python examples, run with short horizons; their output files are checked."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import BINARY, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args):
    env = dict(os.environ)
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], env=env, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_a_plots_experiment2(tmp_path):
    out = tmp_path / "exp2.png"
    printed = run_example("a_experiment2_plots.py", "--duration", "3", "--out", out)
    assert png_size(out) == (800, 600)
    assert "least pair distance" in printed


def test_b_drives_the_robots_to_their_goals(tmp_path):
    run_example("b_go_to_goal.py", "--duration", "12", "--out", tmp_path)
    assert png_size(tmp_path / "final.png")[0] > 100
    errors = np.loadtxt(tmp_path / "final_errors.txt")
    assert errors.shape == (3,)
    assert np.all(errors < 0.1), errors  # they start 0.5-1 m away


def test_c_summarizes_a_campaign(tmp_path):
    subprocess.run([BINARY, "sweep", str(SOURCE_DIR / "scenarios" / "paper" / "example3.yaml"), "--mode", "kinematic",
                    "--set", "snapshots.times_s=[]", "--set", "timing.duration_s=5", "--set", "controller.mu=0.01,0.05",
                    "--runs", "3", "--seed", "7", "--perturb-poses", "0.05", "-j", "1", "--out", str(tmp_path)],
                   check=True, capture_output=True, timeout=120)
    printed = run_example("c_campaign_summary.py", tmp_path)
    with open(tmp_path / "cell_summary.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["controller.mu"] for r in rows] == ["0.01", "0.05"]
    assert all(r["runs"] == "3" for r in rows)
    with open(tmp_path / "campaign.csv") as f:
        runs = list(csv.DictReader(f))
    for r in rows:
        mine = [float(x["min_pair_distance_m"]) for x in runs if x["controller.mu"] == r["controller.mu"]]
        assert float(r["min_min_pair_distance_m"]) == pytest.approx(min(mine))
    assert "6 runs in 2 cells" in printed
