"""8 threads share one hybridnav.Simulation and call its methods at random for a given time.

Run by test_simulation_threads.py in a child process (so that a freeze fails the test instead of
hanging it): `python3 shared_simulation_workload.py SECONDS OUT_DIR`. Prints one JSON line: the
calls made, the pairs of methods seen running at once and every unexpected outcome.
"""
import faulthandler
import itertools
import json
import os
import random
import sys
import threading
import time
import warnings

import numpy as np

import hybridnav

THREADS = 8
METHODS = ["step", "step_unicycle", "step_single_integrator", "step_controller", "controller_command",
           "controller_command_hypothetical", "refused_value", "observation", "summary", "trajectory", "events",
           "series", "snapshot", "reset", "properties"]


def methods(sim, out_dir, name):
    """name -> a call on sim (the whole public API of a Simulation but close)."""
    n = 3
    zeros = np.zeros((n, 2))

    def hypothetical():
        obs = sim.observation()
        shifted = dict(obs, measured_positions=obs["measured_positions"] + 0.05)
        return sim.controller_command(shifted)

    def refused():  # a bad value: always refused, whatever the other threads do
        try:
            sim.step_single_integrator(np.full((n, 2), 1e308))
        except ValueError as e:
            assert "u: robot 1" in str(e), e
            return
        raise AssertionError("1e308 was accepted")

    def stepping(step):
        def run():
            try:
                return step()
            except hybridnav.SimulationEnded:
                sim.reset()  # the run ended: start again (this is the test's own reset, also concurrent)
                return step()
        return run

    def properties():
        return (sim.tick, sim.time_s, sim.finished, sim.closed, sim.robot_count, sim.tick_count,
                sim.control_period_s, sim.mode)

    return {
        "step": stepping(lambda: sim.step(zeros + 1.0)),
        "step_unicycle": stepping(lambda: sim.step_unicycle(np.full(n, 0.02), np.zeros(n))),
        "step_single_integrator": stepping(lambda: sim.step_single_integrator(np.tile([0.01, 0.0], (n, 1)))),
        "step_controller": stepping(lambda: sim.step(sim.controller_command())),
        "controller_command": lambda: sim.controller_command(),
        "controller_command_hypothetical": hypothetical,
        "refused_value": refused,
        "observation": sim.observation,
        "summary": sim.summary,
        "trajectory": sim.trajectory,
        "events": sim.events,
        "series": sim.series,
        "snapshot": lambda: sim.snapshot(os.path.join(out_dir, f"{name}.png"), size=(160, 100)),
        "reset": sim.reset,
        "properties": properties,
    }


class Tracker:
    """Which method each thread is in, and the pairs of methods seen running at the same time."""

    def __init__(self):
        self.lock = threading.Lock()  # a Python lock held for a few lines, never across a call
        self.running = {}
        self.pairs = set()
        self.calls = 0
        self.errors = []

    def enter(self, thread, method):
        with self.lock:
            for other in self.running.values():
                self.pairs.add(tuple(sorted((method, other))))
            self.running[thread] = method
            self.calls += 1

    def leave(self, thread):
        with self.lock:
            del self.running[thread]

    def wait_until_running(self, names, deadline):
        """Waits (polling) until a thread is inside each of names, or the deadline passes."""
        while time.monotonic() < deadline:
            with self.lock:
                if set(names) <= set(self.running.values()):
                    return
            time.sleep(0.0001)

    def error(self, text):
        with self.lock:
            if len(self.errors) < 20:
                self.errors.append(text)


def call(tracker, thread, name, fn, closing, closed):
    """One call; its outcome must be a result or an exception the API documents for the moment."""
    was_closed = closed.is_set()
    tracker.enter(thread, name)
    try:
        result = fn()
        if was_closed and name not in ("refused_value", "close"):
            tracker.error(f"{name} worked after close()")
        if name.startswith("step") and not result["tick"] >= 1:
            tracker.error(f"{name} returned the observation of tick {result['tick']}, not the one after its step")
    except hybridnav.SimulationEnded:
        if not (name.startswith("step") or name.startswith("controller_command")):
            tracker.error(f"{name} raised SimulationEnded")
    except hybridnav.SimulationClosed:
        if not closing.is_set():
            tracker.error(f"{name} raised SimulationClosed before close()")
    except Exception as e:  # noqa: BLE001 - anything else is a failure of the test
        tracker.error(f"{name}: {type(e).__name__}: {e}")
    finally:
        tracker.leave(thread)


def schedule():
    """Windows of THREADS methods (one per thread) in which every pair of methods meets (greedy cover)."""
    names = METHODS + ["close"]
    todo = {tuple(sorted(p)) for p in itertools.combinations_with_replacement(names, 2)} - NEVER_MEET
    windows = []
    while todo:
        window = list(min(todo))
        while len(window) < THREADS:
            def gain(m):
                if m == "close" and "close" in window:
                    return (-1, 0)
                covered = {tuple(sorted(p)) for p in itertools.combinations(window, 2)}
                new_pairs = sum(tuple(sorted((m, w))) in todo - covered for w in set(window))
                return (new_pairs, sum(m in p for p in todo))
            window.append(max(names, key=gain))
        todo -= {tuple(sorted(p)) for p in itertools.combinations(window, 2)}
        windows.append(window)
    return windows


# Two refusals never meet: a refusal holds the GIL from start to end (it never reaches the lock).
NEVER_MEET = {("refused_value", "refused_value"), ("close", "close")}


def one_window(index, window, seconds, out_dir, tracker):
    """A fresh Simulation; thread k calls window[k] over and over (close: once, a third of the way in)."""
    mode = "physics" if index % 2 == 0 else "kinematic"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the kinematic Simulation says it samples
        s = hybridnav.load_scenario(os.environ["WORKLOAD_SCENARIO"], {"timing.duration_s": "2"})
        sim = hybridnav.Simulation(s, mode=mode)
    sim.reset()
    closing, closed = threading.Event(), threading.Event()
    start = time.monotonic() + 0.01
    end = start + seconds

    def worker(k):
        name = window[k]
        if name == "close":
            time.sleep(max(0.0, start + seconds / 3 - time.monotonic()))
            # close() comes while every other method of the window is in the middle of a call.
            tracker.wait_until_running([m for m in window if m != "close"], start + 0.9 * seconds)
            closing.set()
            call(tracker, k, "close", sim.close, closing, closed)
            closed.set()
            return
        fn = methods(sim, out_dir, f"t{k}")[name]
        while time.monotonic() < end:
            call(tracker, k, name, fn, closing, closed)
            # Modest CPU: the threads still meet on the lock all the time. No pause while close() may
            # come: the method is running then.
            if "close" not in window or closed.is_set():
                time.sleep(0.001 if closed.is_set() else 0.0002)

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if "close" in window and not sim.closed:
        tracker.error("the simulation is not closed after close()")
    sim.close()


def main():
    seconds, out_dir = float(sys.argv[1]), sys.argv[2]
    # A freeze prints every thread's stack and exits (the parent's timeout is the last resort).
    faulthandler.dump_traceback_later(float(os.environ.get("WORKLOAD_WATCHDOG_S", "60")), exit=True)
    tracker = Tracker()
    windows = schedule()
    for index, window in enumerate(windows):
        one_window(index, window, seconds / len(windows), out_dir, tracker)
    faulthandler.cancel_dump_traceback_later()
    names = METHODS + ["close"]
    missing = [p for p in itertools.combinations_with_replacement(sorted(names), 2)
               if p not in tracker.pairs and p not in NEVER_MEET]
    print(json.dumps({"calls": tracker.calls, "windows": len(windows), "pairs": len(tracker.pairs),
                      "missing_pairs": missing, "errors": tracker.errors}))


if __name__ == "__main__":
    main()
