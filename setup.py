"""pip install --no-build-isolation .  (in a venv made with --system-site-packages,
so that Debian's numpy is seen): builds the Python module with CMake, offline."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        # GEOGRASP_BUILD_DIR: reuse a CMake build folder (configured again with the options below).
        build = os.path.abspath(os.environ.get("GEOGRASP_BUILD_DIR") or os.path.join(self.build_temp, "cmake"))
        os.makedirs(build, exist_ok=True)
        subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               "-DGEOGRASP_PYTHON=ON", "-DGEOGRASP_BUILD_APPS=OFF", "-DGEOGRASP_BUILD_TESTS=OFF",
                               "-DGEOGRASP_INSTALL=OFF", "-DPython_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", build, "--target", "_geograsp", "-j", str(os.cpu_count() or 1)])
        built = os.path.join(build, "python", "geograsp")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        name = next(f for f in os.listdir(built) if f.startswith("_geograsp") and f.endswith(".so"))
        shutil.copyfile(os.path.join(built, name), target)


setup(
    name="geograsp",
    version="0.1.0",
    description="Grasping points for unknown objects from one point cloud (Zapata-Impata et al., IJARS 2019)",
    license="BSD-3-Clause",
    packages=["geograsp"],
    package_dir={"": "python"},
    package_data={"geograsp": ["__init__.pyi", "py.typed"]},
    ext_modules=[CMakeExtension("geograsp._geograsp")],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
    options={"build": {"build_base": "build-python"}},  # not build/: that is the CMake build folder
)
