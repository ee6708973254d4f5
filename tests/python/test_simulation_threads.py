"""Several Python threads share one hybridnav.Simulation: no freeze, no error, every pair of methods meets.

The workload (shared_simulation_workload.py) runs in a child process with a watchdog: a freeze
(the deadlock of issue 27: step waiting for the simulation's lock with the GIL held while summary
waits for the GIL with the lock held) fails this test with every thread's stack instead of
hanging ctest.
"""
import json
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import EXPERIMENT2

WORKLOAD = pathlib.Path(__file__).with_name("shared_simulation_workload.py")
SECONDS = 10       # the whole workload, every window of methods together
WATCHDOG_S = 60    # the child prints its threads' stacks and exits after this (faulthandler)
TIMEOUT_S = 90     # and is killed after this


def test_eight_threads_share_one_simulation_without_freezing(tmp_path):
    env = dict(os.environ, WORKLOAD_SCENARIO=str(EXPERIMENT2), WORKLOAD_WATCHDOG_S=str(WATCHDOG_S))
    try:
        child = subprocess.run([sys.executable, str(WORKLOAD), str(SECONDS), str(tmp_path)], env=env,
                               capture_output=True, text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"the threads froze (killed after {TIMEOUT_S} s):\n{e.stderr or ''}")
    if "Timeout (" in child.stderr:
        pytest.fail(f"the threads froze (no progress for {WATCHDOG_S} s); their stacks:\n{child.stderr}")
    assert child.returncode == 0, child.stderr
    report = json.loads(child.stdout.strip().splitlines()[-1])
    assert report["errors"] == []
    # Every pair of methods was seen running at the same time (close with every other one too).
    assert report["missing_pairs"] == []
    assert report["calls"] > 1000
