"""setuptools front end of the CMake build (pyproject.toml): `pip install --no-build-isolation .`

The extension hybridnav._hybridnav is built by CMake (target hybridnav_python) for the interpreter
running pip, in build/pip/ (tests and benchmarks off; ccache when found), or, with
HYBRIDNAV_BUILD_DIR=DIR, taken from that already configured build (DIR is brought up to date with
`cmake --build DIR --target hybridnav_python`; its interpreter must match). HYBRIDNAV_BUILD_JOBS
sets the parallel jobs (default 2). The Python files come from python/hybridnav/.
"""

import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        jobs = os.environ.get("HYBRIDNAV_BUILD_JOBS", "2")
        build_dir = os.environ.get("HYBRIDNAV_BUILD_DIR")
        if build_dir:
            build_dir = pathlib.Path(build_dir).resolve()
            if not (build_dir / "CMakeCache.txt").exists():
                raise RuntimeError(f"HYBRIDNAV_BUILD_DIR={build_dir} is not a configured CMake build (no CMakeCache.txt)")
        else:
            build_dir = ROOT / "build" / "pip"
            configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                         f"-DPython_EXECUTABLE={sys.executable}", "-DHYBRIDNAV_BUILD_TESTS=OFF",
                         "-DHYBRIDNAV_BUILD_BENCH=OFF"]
            if shutil.which("ccache"):
                configure += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DCMAKE_C_COMPILER_LAUNCHER=ccache"]
            subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "-j", jobs, "--target", "hybridnav_python"], check=True)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = build_dir / "python" / "hybridnav" / f"_hybridnav{suffix}"
        if not built.exists():
            found = sorted(p.name for p in (build_dir / "python" / "hybridnav").glob("_hybridnav*"))
            raise RuntimeError(f"{built} was not built (found {found}): the build is for another interpreter than "
                               f"{sys.executable}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    packages=["hybridnav"],
    package_dir={"hybridnav": "python/hybridnav"},
    ext_modules=[Extension("hybridnav._hybridnav", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build"}},
    zip_safe=False,
)
