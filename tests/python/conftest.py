"""Shared fixtures of the Python tests: the module, the CLI binary and short scenarios."""
import os
import pathlib
import subprocess

import pytest

import hybridnav  # noqa: F401  (PYTHONPATH=build/python, set by ctest)

SOURCE_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("HYBRIDNAV_BINARY", str(SOURCE_DIR / "build" / "hybridnav"))
EXPERIMENT1 = SOURCE_DIR / "scenarios" / "paper" / "experiment1.yaml"
EXPERIMENT2 = SOURCE_DIR / "scenarios" / "paper" / "experiment2.yaml"
BROKEN = SOURCE_DIR / "tests" / "worlds" / "broken"

# Noise of every kind, so replaying a CLI run tick for tick also checks the noise streams.
NOISY = {
    "timing.duration_s": "2",
    "noise.pose_sigma_m": "0.004",
    "noise.heading_sigma_rad": "0.02",
    "noise.delay_ticks": "2",
    "noise.wheel_gain_sigma": "0.03",
    "noise.wheel_bias_sigma_radps": "0.2",
}


def cli_run(scenario, out, overrides=(), mode="physics"):
    """Runs `hybridnav run` and returns its run folder."""
    cmd = [BINARY, "run", str(scenario), "--out", str(out), "--force", "--quiet", "--mode", mode]
    for key, value in overrides:
        cmd += ["--set", f"{key}={value}"]
    subprocess.run(cmd, check=True, timeout=120)
    return pathlib.Path(out)


def read_csv(path):
    """A numeric CSV file as {column: float array} (exactly the doubles written)."""
    import numpy as np

    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {c: data[:, i] for i, c in enumerate(header)}


@pytest.fixture(scope="session")
def noisy_cli_run(tmp_path_factory):
    """Experiment 2 for 2 s with every noise source, run by the CLI."""
    out = tmp_path_factory.mktemp("cli_noisy")
    return cli_run(EXPERIMENT2, out, NOISY.items())
