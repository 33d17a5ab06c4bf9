"""Builds the extension mscale._mscale with the project's CMake build (python/CMakeLists.txt).

MSCALE_BUILD_DIR names a build folder to use (e.g. build/, which ./run build made: only the
extension is built there); without it the whole library is configured and built under
build/setuptools (about 10 minutes on 2 cores).
"""
import glob
import os
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("MSCALE_BUILD_DIR") or os.path.join(ROOT, "build", "setuptools", "cmake")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                                   "-DMSCALE_BENCH=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "mscale_python"])
        built = glob.glob(os.path.join(build, "python", "mscale", "_mscale*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one _mscale*.so in {build}/python/mscale, found {built}")
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        if not built[0].endswith(suffix):
            raise RuntimeError(f"{built[0]} was built for another Python than {sys.executable} ({suffix}); "
                               f"configure {build} with -DPython3_EXECUTABLE={sys.executable}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    packages=["mscale"],
    package_dir={"mscale": "python/mscale"},
    package_data={"mscale": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("mscale._mscale", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.path.join("build", "setuptools")},
             "egg_info": {"egg_base": os.path.join("build", "setuptools")}},
)
