"""Simulation(live=True) and Robotarium(show_figure=True) without a display: the live page's server
(the browser side is tests/view/browser_view.js, cases python and robotarium)."""
import base64
import json
import os
import subprocess
import sys
import urllib.error
import urllib.request

import numpy as np
import pytest

import hybridnav
from conftest import EXPERIMENT2, SOURCE_DIR


def get(url, timeout=5):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.status, r.read()


def live_times(url, last_t, timeout=5):
    """The event names and the sample times /live sends, read until a sample at last_t (s)."""
    text, names, times = "", [], []
    with urllib.request.urlopen(url + "live", timeout=timeout) as r:
        while not times or times[-1] < last_t - 1e-9:
            chunk = r.read1(65536)
            if not chunk:
                break
            text += chunk.decode()
            *events, text = text.split("\n\n")
            for e in events:
                fields = dict(line.split(": ", 1) for line in e.split("\n") if ": " in line and not line.startswith(":"))
                if "event" in fields:
                    names.append(fields["event"])
                    if fields["event"] == "samples":
                        batch = json.loads(fields["data"])  # columns as base64 floats (view/live_observer.hpp)
                        times += np.frombuffer(base64.b64decode(batch["t"]["f64"]), dtype="<f8").tolist()
    return names, times


def test_live_serves_the_page_and_every_sample_then_stops_at_close(capsys):
    sim = hybridnav.Simulation(EXPERIMENT2, live=True)
    url = sim.live_url
    assert url.startswith("http://127.0.0.1:") and url.endswith("/")
    assert capsys.readouterr().out.count(url) == 1  # the address, printed once
    status, page = get(url)
    assert status == 200 and b"hybridnav" in page
    while sim.time_s < 1.0 - 1e-9:
        sim.step(sim.controller_command())
    rows = list(dict.fromkeys(sim.trajectory()["t_s"]))  # one row per robot and time
    names, times = live_times(url, rows[-1])
    assert names[0] == "scene" and "samples" in names
    assert times == pytest.approx(rows, abs=1e-12)  # every output sample, in order
    sim.close()
    assert sim.live_url == url  # still says where it was
    with pytest.raises((urllib.error.URLError, ConnectionError, OSError)):
        get(url, timeout=2)


def test_live_is_off_by_default_and_checked():
    sim = hybridnav.Simulation(EXPERIMENT2)
    assert sim.live_url is None
    with pytest.raises(TypeError):
        hybridnav.Simulation(EXPERIMENT2, live="yes")


def test_interpreter_exit_with_a_live_simulation_is_clean():
    # Not closed, a page-less server: exit stops it (atexit), promptly and with status 0.
    code = ("import hybridnav, sys\n"
            f"sim = hybridnav.Simulation({str(EXPERIMENT2)!r}, live=True)\n"
            "for _ in range(20): sim.step(sim.controller_command())\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=20,
                       env={**os.environ, "PYTHONPATH": os.environ.get("PYTHONPATH", "")})
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("live view at http://127.0.0.1:") == 1


@pytest.mark.parametrize("mode", ["physics", "robotarium"])
def test_robotarium_show_figure_without_a_display_serves_the_live_page(monkeypatch, mode):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    import numpy as np
    from hybridnav import robotarium

    start = np.array([[-0.5, 0.5], [0.0, 0.0], [0.0, 1.0]])
    r = robotarium.Robotarium(number_of_robots=2, show_figure=True, initial_conditions=start, sim_in_real_time=False,
                              skip_initialization=True, mode=mode)
    assert r.live_url.startswith("http://127.0.0.1:")
    assert get(r.live_url)[0] == 200
    sim = r.simulation if r.simulation is not None else r._recorder
    sim.close()
    off = robotarium.Robotarium(number_of_robots=2, show_figure=False, initial_conditions=start,
                                sim_in_real_time=False, skip_initialization=True, mode=mode)
    assert off.live_url is None
