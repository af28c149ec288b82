"""Builds the extension sbcorla._sbcorla with the project's CMake (pyproject.toml has the rest).

    /usr/bin/python3 -m pip install --no-build-isolation .

Environment:
    SBCORLA_BUILD_DIR  the CMake tree to build in (default build-pip/cmake, relative to the
                       checkout); a new one is configured for the module alone (Release, no
                       tests), an existing one (e.g. build) is built with its own options
    CMAKE_ARGS         more arguments for the configure step, e.g.
                       "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_BUILD_TYPE=RelWithDebInfo"
    SBCORLA_JOBS       parallel compile jobs (default: the machine's cores)
"""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(sbcorla VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        tree = pathlib.Path(os.environ.get("SBCORLA_BUILD_DIR", "build-pip/cmake"))
        if not tree.is_absolute():
            tree = ROOT / tree
        args = shlex.split(os.environ.get("CMAKE_ARGS", ""))
        if not (tree / "CMakeCache.txt").exists():
            # A tree of its own: the module only, optimised, for the python3 that runs pip.
            args = [f"-DPython3_EXECUTABLE={sys.executable}", "-DSBCORLA_BUILD_PYTHON=ON",
                    "-DSBCORLA_BUILD_TESTS=OFF", "-DSBCORLA_BUILD_BENCH=OFF"] + args
            if not any(a.startswith("-DCMAKE_BUILD_TYPE=") for a in args):
                args.append("-DCMAKE_BUILD_TYPE=Release")
        # An existing tree (e.g. SBCORLA_BUILD_DIR=build) keeps its options; CMAKE_ARGS may add some.
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tree)] + args, check=True)
        jobs = os.environ.get("SBCORLA_JOBS", str(os.cpu_count() or 2))
        subprocess.run(["cmake", "--build", str(tree), "--target", "_sbcorla", "-j", jobs], check=True)
        built = tree / "python" / "sbcorla" / ("_sbcorla" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.exists():
            others = [p.name for p in (tree / "python" / "sbcorla").glob("_sbcorla*")]
            raise RuntimeError(f"CMake built no {built.name} in {built.parent} (found: {others or 'none'}): is "
                               f"pybind11-dev installed, and is the tree configured for {sys.executable}?")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("sbcorla._sbcorla")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-pip"}},
)
