"""Runs one of rps's example scripts, unchanged but for its `import rps.robotarium` line, on rps
itself or on hybridnav.robotarium, and saves the poses after every step (tests/python/
test_robotarium_examples.py, bench/robotarium_step.py).

    python3 robotarium_runner.py --impl rps|hybridnav [--mode physics|kinematic|robotarium]
        --script PATH --steps N --out FILE.npz [--seed 0]

--steps N cuts the script short after N steps past the initialization, by the same wrapper of
Robotarium.step for both simulators (the scripts' own loops run 1000-5000 steps or until every
robot arrives). sim_in_real_time is forced off in both runs (it only paces the wall clock). Python's and numpy's global generators are seeded with --seed before the script
runs. The figure is made (the scripts draw on it) but never rendered: matplotlib's backend is
the null one below, in both runs alike.
"""

import argparse
import json
import os
import pathlib
import random
import re
import sys
import time

import numpy as np


class _Stop(Exception):
    pass


def null_backend():
    """A matplotlib backend whose canvas never renders (the scripts' figures cost nothing)."""
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase, FigureManagerBase

    class Canvas(FigureCanvasBase):
        def draw(self, *args, **kwargs):
            pass

        def draw_idle(self, *args, **kwargs):
            pass

        def flush_events(self):
            pass

    module = type(sys)("hybridnav_null_backend")
    module.FigureCanvas = Canvas
    module.FigureManager = FigureManagerBase
    module.show = lambda *a, **k: None
    sys.modules["hybridnav_null_backend"] = module
    matplotlib.use("module://hybridnav_null_backend")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--impl", choices=["rps", "hybridnav"], required=True)
    ap.add_argument("--mode", default="physics")
    ap.add_argument("--script", required=True)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rps-dir", default=os.environ.get("HYBRIDNAV_RPS_DIR", ""))
    args = ap.parse_args()

    sys.path.insert(0, args.rps_dir)
    null_backend()
    source = pathlib.Path(args.script).read_text()
    if args.impl == "hybridnav":
        changed, count = re.subn(r"^import rps\.robotarium as robotarium$", "from hybridnav import robotarium",
                                 source, flags=re.M)
        assert count == 1, f"{args.script}: no `import rps.robotarium as robotarium` line"
        source = changed
        from hybridnav import robotarium as module
        cls = module.Robotarium
        orig_init = cls.__init__

        def init(self, **kwargs):
            orig_init(self, **dict(kwargs, mode=args.mode, sim_in_real_time=False))
        cls.__init__ = init
    else:
        import rps.robotarium as module
        cls = module.Robotarium
        orig_init = cls.__init__

        def init(self, **kwargs):
            orig_init(self, **dict(kwargs, sim_in_real_time=False))
        cls.__init__ = init

    record = {"poses": [], "initializing": [], "step_s": []}
    robots = []
    orig_step = cls.step

    def step(self):
        if not robots:
            robots.append(self)
        if not self.initializing and sum(1 for f in record["initializing"] if not f) >= args.steps:
            raise _Stop()
        t = time.perf_counter()
        orig_step(self)
        record["step_s"].append(time.perf_counter() - t)
        record["poses"].append(self._poses.copy())
        record["initializing"].append(bool(self.initializing))
    cls.step = step

    random.seed(args.seed)
    np.random.seed(args.seed)
    sys.argv = [args.script]
    workdir = pathlib.Path(args.out).resolve().parent
    os.chdir(workdir)  # data_saving writes its .npy files here
    finished = True
    try:
        exec(compile(source, args.script, "exec"), {"__name__": "__main__", "__file__": args.script})
    except _Stop:
        finished = False
    r = robots[0]
    if not finished:
        r.debug()  # the script's own debug() call comes after its loop
    errors = dict(r._errors)
    np.savez(args.out, poses=np.array(record["poses"]), initializing=np.array(record["initializing"]),
             step_s=np.array(record["step_s"]), errors=json.dumps(errors), finished=finished)


if __name__ == "__main__":
    main()
