"""Builds the compiled module `reuleaux._reuleaux` with CMake for `pip install .` (pyproject.toml
holds the metadata). REULEAUX_BUILD_DIR reuses a configured build folder (e.g. build/) instead of
configuring a fresh one; CMake's own options can be passed in CMAKE_ARGS."""
import os
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        source = os.path.abspath(os.path.dirname(__file__))
        build = os.environ.get("REULEAUX_BUILD_DIR") or os.path.join(os.path.abspath(self.build_temp), "cmake")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DREULEAUX_BUILD_TESTS=OFF",
                                   "-DREULEAUX_BUILD_ANALYSIS=OFF", "-DPython_EXECUTABLE=" + sys.executable,
                                   *shlex.split(os.environ.get("CMAKE_ARGS", ""))])
        subprocess.check_call(["cmake", "--build", build, "--target", "_reuleaux", "--parallel", str(os.cpu_count() or 2)])
        built = os.path.join(build, "python", "reuleaux")
        module = next(f for f in os.listdir(built) if f.startswith("_reuleaux") and f.endswith(".so"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        self.copy_file(os.path.join(built, module), target)


setup(ext_modules=[Extension("reuleaux._reuleaux", sources=[])], cmdclass={"build_ext": CMakeBuild})
