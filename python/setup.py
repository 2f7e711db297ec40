"""setuptools glue for pyproject.toml: the extension compliant_control._core is built by the project's own
CMake (the repository root is this file's parent directory), not by setuptools' compiler. build_ext configures
a build tree (build/pip under the repository root, or $COMPLIANT_PIP_BUILD_DIR) for the Python module target
only, builds it and copies into the package: the extension, the generated _paths.py (data relative to the
package) and the data the package reads (config/, models/, scenarios/ as compliant_control/data/)."""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DATA = ("config", "models", "scenarios")


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(\s*compliant_control\s+VERSION\s+([0-9.]+)", f.read())
    return m.group(1) if m else "0.0.0"


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("COMPLIANT_PIP_BUILD_DIR", os.path.join(ROOT, "build", "pip"))
        # An already configured tree (e.g. the developer's build/) is built as it is, not reconfigured: its
        # options stay the developer's, and an up-to-date extension makes the install take seconds.
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.check_call(
                ["cmake", "-S", ROOT, "-B", build_dir, *generator, "-DCMAKE_BUILD_TYPE=Release",
                 f"-DPython3_EXECUTABLE={sys.executable}", "-DCOMPLIANT_BUILD_TESTS=OFF",
                 "-DCOMPLIANT_BUILD_BENCH=OFF", "-DCOMPLIANT_BUILD_SIM=ON", "-DCOMPLIANT_BUILD_PYTHON=ON"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "compliant_python_core", "-j", jobs])

        built = os.path.join(build_dir, "python", "compliant_control")
        cores = [f for f in os.listdir(built) if f.startswith("_core") and f.endswith(".so")]
        if not cores:
            raise RuntimeError(f"CMake built no _core extension in {built} (is pybind11-dev installed?)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, cores[0]), target)

        package = os.path.dirname(target)
        with open(os.path.join(package, "_paths.py"), "w", encoding="utf-8") as f:
            f.write("# Written by setup.py: the package's data is its data/ directory.\n"
                    'DATA_DIR = ""\nDATA_RELATIVE = "data"\n')
        for name in DATA:
            dest = os.path.join(package, "data", name)
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(os.path.join(ROOT, name), dest)


BUILD = os.path.join(ROOT, "build", "setuptools")  # setuptools' own scratch, outside the source tree
os.makedirs(BUILD, exist_ok=True)

setup(
    version=project_version(),
    options={"build": {"build_base": BUILD}, "egg_info": {"egg_base": BUILD}},
    packages=["compliant_control"],
    package_data={"compliant_control": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("compliant_control._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
