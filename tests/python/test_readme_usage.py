"""The README's Usage commands, run in order as a newcomer pastes them, with short durations.

The commands are read from README.md itself (the first ```sh block under "## Usage"), so the
README cannot drift from what works. They run in a fresh folder that holds only `scenarios/`
(a link to the repository's) and `../shared/robotarium_python_simulator` (a link to rps), with
the built `hybridnav` first on PATH. The only changes made to a command: a `--set
timing.duration_s=...` appended to the ones that simulate, and the rps check run of the exported
main.py is not held to real time and draws no figure (rps's sim_in_real_time and show_figure off).
"""
import os
import pathlib
import re
import shlex
import subprocess
import sys
import time

import pytest

SOURCE = pathlib.Path(os.environ.get("HYBRIDNAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("HYBRIDNAV_BINARY", SOURCE / "build" / "hybridnav"))

# Simulated seconds per command kind: long enough for `render --at 5 12.5`, short enough to be quick.
DURATION_S = {"run": 13, "sweep": 1, "export": 3, "import": 3}


def usage_commands():
    """The Usage section's shell commands, continuation lines joined and comments removed."""
    text = (SOURCE / "README.md").read_text()
    section = text.split("\n## Usage", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    commands, pending = [], ""
    for line in block.splitlines():
        line = re.sub(r"\s+#.*$", "", line).rstrip()
        if line.endswith("\\"):
            pending += line[:-1].strip() + " "
            continue
        line = (pending + line.strip()).strip()
        pending = ""
        if line:
            commands.append(line)
    return commands


def shortened(command):
    """The command with a short duration for the subcommands that simulate."""
    words = shlex.split(command)
    if words[0] == "hybridnav" and len(words) > 1:
        kind = words[1]
        if kind in DURATION_S:
            return command + f" --set timing.duration_s={DURATION_S[kind]}"
    return command.replace("python3 main.py", f"python3 -c {shlex.quote(FAST_RPS)}")


# Runs main.py with rps's Robotarium forced to sim_in_real_time=False, show_figure=False.
FAST_RPS = ("import runpy, rps.robotarium as r; i = r.Robotarium.__init__; "
            "r.Robotarium.__init__ = lambda self, *a, **k: i(self, *a, **dict(k, sim_in_real_time=False, show_figure=False)); "
            "runpy.run_path('main.py', run_name='__main__')")


def rps_dir():
    path = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE.parent / "shared" / "robotarium_python_simulator"))
    return path if (path / "rps").is_dir() else None


def test_usage_block_is_found():
    commands = usage_commands()
    assert len(commands) >= 15
    assert all(c.startswith(("hybridnav ", "(cd ")) for c in commands), commands


def test_usage_commands_work_in_order(tmp_path):
    rps = rps_dir()
    root = tmp_path / "clone"
    root.mkdir()
    (root / "scenarios").symlink_to(SOURCE / "scenarios")
    if rps is not None:
        (tmp_path / "shared").mkdir()
        (tmp_path / "shared" / "robotarium_python_simulator").symlink_to(rps)
    env = dict(os.environ, PATH=os.pathsep.join([str(BINARY.parent), os.path.dirname(sys.executable), os.environ.get("PATH", "")]), MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)

    for command in usage_commands():
        needs_rps = "robotarium_python_simulator" in command or "import robotarium" in command
        if needs_rps and rps is None:
            pytest.skip(f"rps not found (set HYBRIDNAV_RPS_DIR): the commands from `{command}` on were not run")
        started = time.monotonic()
        run = subprocess.run(["bash", "-c", shortened(command)], cwd=root, env=env,
                             capture_output=True, text=True, timeout=240)
        print(f"{time.monotonic() - started:6.2f} s  {command}")
        assert run.returncode == 0, f"`{command}` exited {run.returncode}:\n{run.stdout[-2000:]}\n{run.stderr[-2000:]}"

    # What the commands say they make is there.
    for path in ["runs/e2/summary.json", "runs/k2/trajectory.csv", "runs/swap8-hybrid/trajectory.csv",
                 "runs/swap8-orca/trajectory.csv", "runs/swap8-hybrid/overview_compare.png",
                 "runs/e2/overview.png", "runs/e2.mp4", "runs/sweep/campaign.csv",
                 "runs/merged/campaign.csv", "runs/e2-export/main.py",
                 "runs/e2-export/hybridnav_poses.npy", "runs/e2-robotarium/trajectory.csv",
                 "runs/e2-robotarium/summary.json"]:
        assert (root / path).is_file(), path
    snapshots = sorted(p.name for p in (root / "runs/e2/snapshots").glob("*.png"))
    assert "t_5.00.png" in snapshots or "t_005.00.png" in snapshots, snapshots
