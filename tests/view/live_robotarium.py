"""The Robotarium facade with show_figure=True and no display for the browser test (browser_view.js,
case robotarium): the live page instead of a window. Waits for "go" on stdin, runs 90 iterations
of a unicycle command, prints "stepped T" (the last trajectory row's time), then sleeps until
Ctrl-C (SIGINT), which must end it as KeyboardInterrupt does."""
import os
import sys
import time

import numpy as np

os.environ.pop("DISPLAY", None)
os.environ.pop("WAYLAND_DISPLAY", None)
from hybridnav import robotarium  # noqa: E402

start = np.array([[-0.5, 0.0, 0.5], [0.0, 0.3, 0.0], [0.0, 1.0, 2.0]])
r = robotarium.Robotarium(number_of_robots=3, show_figure=True, initial_conditions=start, sim_in_real_time=False,
                          skip_initialization=True)
assert r.live_url and r.live_url.startswith("http://127.0.0.1:"), r.live_url
sys.stdin.readline()  # "go": the page is open
for k in range(90):
    r.get_poses()
    r.set_velocities(np.arange(3), np.array([[0.1, 0.1, 0.1], [0.5, -0.5, 0.0]]))
    r.step()
    time.sleep(0.006)
print(f"stepped {r.simulation.trajectory()['t_s'][-1]!r}", flush=True)
while True:
    time.sleep(0.05)  # Ctrl-C ends it here
