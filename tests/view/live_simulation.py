"""A Python Simulation(live=True) for the browser test (browser_view.js, case python): prints the
live page's address (the module does), waits for "go" on stdin, steps Experiment 3 with the
scenario's controller for 3 s, reset()s, steps 2 s more, prints "stepped T" with the time of the
last trajectory row, then waits for stdin to close and exits without close(): the server is
stopped at interpreter exit."""
import sys
import time

import hybridnav

scenario = hybridnav.load_scenario(sys.argv[1], overrides={"snapshots.times_s": "[]"})
sim = hybridnav.Simulation(scenario, live=True)
assert sim.live_url and sim.live_url.startswith("http://127.0.0.1:"), sim.live_url
sys.stdin.readline()  # "go": the page is open


def run_for(seconds):
    while sim.time_s < seconds - 1e-9:
        sim.step(sim.controller_command())
        time.sleep(0.002)  # spread over a second or so of wall time, so that the page sees it move


run_for(3.0)
sim.reset()
run_for(2.0)
print(f"stepped {sim.trajectory()['t_s'][-1]!r} {sim.time_s!r}", flush=True)
sys.stdin.read()  # until the test closes stdin
