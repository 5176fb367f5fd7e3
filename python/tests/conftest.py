"""Shared fixtures: the CLI binary the results are compared with, and one small compatible set made by
both the CLI (`multimorph compat`) and the module from the same input files."""

import os
import pathlib
import subprocess

import pytest

import multimorph as mm

NAMES = ["cube", "cylinder", "sphere"]
RESOLUTION = 10
GRID = "ico:3"


def cli_path():
    path = os.environ.get("MM_CLI")
    if not path:  # beside the build-tree package: build/<preset>/python/multimorph -> build/<preset>/bin
        path = str(pathlib.Path(mm.__file__).resolve().parents[2] / "bin" / "multimorph")
    return path


def run_cli(*args):
    """Runs the CLI; returns its stdout. A failure shows its stderr."""
    done = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError(f"multimorph {' '.join(map(str, args))} failed ({done.returncode}):\n{done.stderr}")
    return done.stdout


def cli_stderr(*args):
    """Runs the CLI expecting a failure; returns (exit code, stderr)."""
    done = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    assert done.returncode != 0, f"multimorph {' '.join(map(str, args))} succeeded"
    return done.returncode, done.stderr


@pytest.fixture(scope="session")
def shapes_dir(tmp_path_factory):
    """cube.obj, cylinder.obj, sphere.obj and torus.obj as `multimorph shapes` writes them."""
    out = tmp_path_factory.mktemp("shapes")
    run_cli("shapes", *NAMES, "torus", "-r", RESOLUTION, "-o", out)
    return out


@pytest.fixture(scope="session")
def inputs(shapes_dir):
    return [shapes_dir / f"{name}.obj" for name in NAMES]


@pytest.fixture(scope="session")
def cli_compat(inputs, tmp_path_factory):
    """The CLI's compat output folder: NAME.obj per input, set.glb, report.json."""
    out = tmp_path_factory.mktemp("compat")
    run_cli("compat", *inputs, "-g", GRID, "-o", out)
    return out


@pytest.fixture(scope="session")
def py_set(inputs):
    """The same compatible set made by the module."""
    return mm.make_compatible([mm.read_mesh(p) for p in inputs], names=NAMES, grid=GRID)
