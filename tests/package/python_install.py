"""The Python package installed three ways, each used from outside the source tree:

1. `cmake --install BUILD --prefix WORK/prefix`: the package lands in the prefix's
   lib/pythonX.Y/dist-packages (Debian) or site-packages, and imports from there;
2. `pip install --no-build-isolation .` into a fresh `python3 -m venv --system-site-packages`
   (HYBRIDNAV_BUILD_DIR=BUILD: the configured build's extension is reused, nothing is compiled or
   downloaded), then a Robotarium example runs from the venv: rps's sensors/sensor_readings.py when
   rps is found (HYBRIDNAV_RPS_DIR or ../shared/robotarium_python_simulator), else a small script;
3. `cmake --install BUILD --prefix VENV` into a second venv: its site-packages.

    python3 python_install.py BUILD SOURCE WORK
"""

import os
import pathlib
import shutil
import subprocess
import sys

BUILD, SOURCE, WORK = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
ENV["MPLBACKEND"] = "Agg"
ENV["PYTHONDONTWRITEBYTECODE"] = "1"

SCRIPT = """
import numpy as np
from hybridnav import robotarium
r = robotarium.Robotarium(number_of_robots=2, show_figure=False, sim_in_real_time=False, skip_initialization=True,
                          initial_conditions=np.array([[-0.5, 0.5], [0.0, 0.0], [0.0, np.pi]]))
for _ in range(30):
    x = r.get_poses()
    r.set_velocities(np.arange(2), np.array([[0.1, 0.1], [0.0, 0.0]]))
    r.step()
r.debug()
assert x[0, 0] > -0.5 and x[0, 1] < 0.5, x
"""


def run(what, cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    p = subprocess.run([str(c) for c in cmd], env=kw.pop("env", ENV), cwd=kw.pop("cwd", WORK), capture_output=True,
                       text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"{what} failed ({p.returncode}):\n{p.stdout[-4000:]}\n{p.stderr[-4000:]}")
    return p.stdout


def imported_from(python):
    return pathlib.Path(run("import hybridnav", [python, "-c", "import hybridnav, hybridnav.robotarium; print(hybridnav.__file__)"]).strip())


shutil.rmtree(WORK, ignore_errors=True)
WORK.mkdir(parents=True)

# 1. cmake --install into a plain prefix.
run("cmake --install", ["cmake", "--install", BUILD, "--prefix", WORK / "prefix"])
found = sorted((WORK / "prefix" / "lib").glob("python3*/*-packages/hybridnav/__init__.py"))
assert len(found) == 1, f"the package is not installed once under {WORK / 'prefix' / 'lib'}: {found}"
env = dict(ENV, PYTHONPATH=str(found[0].parent.parent))
out = run("import from the prefix", [PYTHON, "-c", "import hybridnav; print(hybridnav.__file__)"], env=env).strip()
assert pathlib.Path(out).parent == found[0].parent, out

# 2. pip into a venv, reusing the configured build.
venv = WORK / "venv"
run("python3 -m venv", [PYTHON, "-m", "venv", "--system-site-packages", venv])
pip_env = dict(ENV, HYBRIDNAV_BUILD_DIR=str(BUILD))
run("pip install", [venv / "bin" / "python", "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps",
                    "--no-cache-dir", "--quiet", SOURCE], env=pip_env)
site = imported_from(venv / "bin" / "python")
assert str(site).startswith(str(venv)), f"hybridnav imported from {site}, not from the venv"
rps = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE.parent / "shared" / "robotarium_python_simulator"))
if (rps / "rps" / "robotarium.py").exists():
    out = run("rps's sensor_readings.py from the venv",
              [venv / "bin" / "python", SOURCE / "tests" / "python" / "robotarium_runner.py", "--impl", "hybridnav",
               "--mode", "physics", "--script", rps / "rps" / "examples" / "sensors" / "sensor_readings.py",
               "--steps", "20", "--out", WORK / "sensor_readings.npz", "--rps-dir", rps])
else:
    print(f"rps not found at {rps}: running a small Robotarium script instead")
    out = run("a Robotarium script from the venv", [venv / "bin" / "python", "-c", SCRIPT])
assert "Your simulation took approximately" in out, out
print(out[-400:])

# 3. cmake --install into a venv: its site-packages.
venv2 = WORK / "venv2"
run("python3 -m venv", [PYTHON, "-m", "venv", "--system-site-packages", venv2])
run("cmake --install into a venv", ["cmake", "--install", BUILD, "--prefix", venv2])
site2 = imported_from(venv2 / "bin" / "python")
assert "site-packages" in str(site2) and str(site2).startswith(str(venv2)), site2
print("ok:", found[0].parent, site, site2)
