# Builds quadwind._core with the project's CMake build: the extension's target
# (python/CMakeLists.txt) links the libraries the quadwind program links, compiled from the
# one source list with the one set of flags, so that Python and the tool fly bit-identical runs.
# pip install --no-build-isolation ./python   (cmake, libconfig-dev, python3-dev, python3-numpy)
#
# The CMake build lives in setuptools' build folder (python/build/, ignored by git) and is
# kept between installs, so a second install rebuilds only what changed. The vehicle presets
# and scenarios are copied into the package as it is built, never into the source tree.
# QUADWIND_WERROR=1 makes warnings errors (scripts/test.sh); CMAKE_BUILD_PARALLEL_LEVEL the jobs.
import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)


class CMakeBuild(build_ext):
    """quadwind._core from the CMake target quadwind_python."""

    def build_extension(self, ext):
        build = os.path.join(os.path.abspath(self.build_temp), "cmake")
        os.makedirs(build, exist_ok=True)
        werror = "ON" if os.environ.get("QUADWIND_WERROR") == "1" else "OFF"
        subprocess.run(["cmake", "-S", root, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                        "-DQUADWIND_PYTHON=ON", "-DQUADWIND_TESTS=OFF", "-DQUADWIND_MPI=OFF",
                        "-DQUADWIND_WERROR=" + werror, "-DPython3_EXECUTABLE=" + sys.executable],
                       check=True, stdout=subprocess.DEVNULL)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", build, "--target", "quadwind_python", "-j", jobs],
                       check=True)
        built = glob.glob(os.path.join(build, "python", "quadwind", "_core.*.so"))
        if len(built) != 1:
            raise RuntimeError(f"the CMake build made {built or 'no module'}, not one _core")
        dest = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(built[0], dest)


class BuildPy(build_py):
    """The package, and the vehicle presets and the paper's scenarios beside it."""

    def run(self):
        super().run()
        for sub in ("vehicles", "scenarios"):
            dst = os.path.join(self.build_lib, "quadwind", "data", sub)
            os.makedirs(dst, exist_ok=True)
            for f in glob.glob(os.path.join(root, sub, "*.cfg")):
                shutil.copy(f, dst)


setup(
    ext_modules=[Extension("quadwind._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild, "build_py": BuildPy},
)
