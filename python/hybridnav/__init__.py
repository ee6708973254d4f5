"""hybridnav: physics simulation of differential-drive robot teams (Bullet) with the hybrid
navigation controller; scenario loading, whole runs and a step-by-step Simulation (docs/python.md).

The compiled extension is hybridnav._hybridnav; everything in it is re-exported here, so
``import hybridnav`` works as it always has. ``hybridnav.robotarium`` is the drop-in for the
Robotarium's ``rps.robotarium`` (docs/robotarium.md); it is imported on first use.
"""

from . import _hybridnav
from ._hybridnav import *  # noqa: F401,F403  (the whole C++ API)

__doc__ = _hybridnav.__doc__ + "\n\n" + __doc__.split("\n\n", 1)[1]
__all__ = [name for name in dir(_hybridnav) if not name.startswith("_")]
