"""`cmake --install` puts a working package under the prefix: it imports from there, with the installed
shared library (the install RPATH), in a clean environment."""

import os
import pathlib
import subprocess
import sys

import pytest

BUILD_DIR = os.environ.get("MM_BUILD_DIR")
INSTALL_DIR = os.environ.get("MM_PYTHON_INSTALL_DIR")

CHECK = """
import multimorph as mm, sys
V, F = mm.make_shape("cube", 3)
assert mm.analyze(V, F)["genus"] == 0
libs = {line.split()[-1] for line in open("/proc/self/maps") if "libmultimorph.so" in line}
print(mm.__file__)
print(*sorted(libs), sep="\\n")
"""


@pytest.mark.skipif(not BUILD_DIR or not INSTALL_DIR, reason="run by ctest (MM_BUILD_DIR, MM_PYTHON_INSTALL_DIR)")
def test_installed_package_imports_with_the_installed_library(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ.get("CMAKE_COMMAND", "cmake"), "--install", BUILD_DIR, "--prefix", prefix],
                   check=True, capture_output=True)
    site = prefix / INSTALL_DIR
    for name in ("__init__.py", "__init__.pyi", "py.typed"):
        assert (site / "multimorph" / name).is_file(), name
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "PYTHONPATH": str(site)}
    done = subprocess.run([sys.executable, "-c", CHECK], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    module, *libs = done.stdout.split()
    assert pathlib.Path(module).is_relative_to(site)
    assert libs and all(pathlib.Path(lib).resolve().is_relative_to(prefix.resolve()) for lib in libs), libs
