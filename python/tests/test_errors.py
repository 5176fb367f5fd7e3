"""Errors keep the library's types and messages."""

import numpy as np
import pytest

import multimorph as mm
from conftest import cli_stderr


def test_hierarchy():
    assert issubclass(mm.InvalidInput, ValueError)
    assert issubclass(mm.IoError, OSError)
    assert issubclass(mm.TopologyError, ValueError)
    assert issubclass(mm.SolverError, RuntimeError)
    for cls in (mm.InvalidInput, mm.IoError, mm.TopologyError, mm.SolverError):
        assert issubclass(cls, mm.Error) and cls.__module__ == "multimorph" and cls.__doc__
    assert not issubclass(mm.IoError, ValueError)


def test_missing_file_is_an_io_error_with_the_path(tmp_path):
    missing = tmp_path / "missing.obj"
    with pytest.raises(mm.IoError) as e:
        mm.read_mesh(missing)
    assert str(e.value).startswith(str(missing) + ": ")
    # The CLI prints the same message for the same file.
    _, stderr = cli_stderr("info", missing)
    assert str(e.value) in stderr


def test_malformed_file_is_an_io_error(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    with pytest.raises(mm.IoError, match="bad.obj"):
        mm.read_mesh(bad)


def test_genus_one_is_a_topology_error(shapes_dir):
    V, F = mm.read_mesh(shapes_dir / "torus.obj")
    with pytest.raises(mm.TopologyError, match="genus 1"):
        mm.sphere_map(V, F)
    with pytest.raises(mm.TopologyError, match="torus: genus 1"):
        mm.make_compatible([mm.make_shape("cube", 3), (V, F)], names=["cube", "torus"])


def test_bad_options_are_invalid_input_with_the_clis_message(inputs, tmp_path):
    meshes = [mm.read_mesh(p) for p in inputs[:2]]
    with pytest.raises(mm.InvalidInput) as e:
        mm.make_compatible(meshes, grid="ico:x")
    _, stderr = cli_stderr("compat", *inputs[:2], "-g", "ico:x", "-o", tmp_path / "out")
    assert str(e.value) and str(e.value) in stderr
    with pytest.raises(mm.InvalidInput, match="grid applies to method remesh"):
        mm.make_compatible(meshes, method="overlay", grid="ico:3")
    with pytest.raises(mm.InvalidInput, match="simplify applies to method overlay"):
        mm.make_compatible(meshes, simplify=100)
    with pytest.raises(mm.InvalidInput, match="method shrink: expected remesh or overlay"):
        mm.make_compatible(meshes, method="shrink")
    with pytest.raises(mm.InvalidInput, match="sphere"):  # the message lists the shapes
        mm.make_shape("no_such_shape")


def test_nan_positions_are_a_topology_error():
    V, F = mm.make_shape("sphere", 4)
    V = V.copy()
    V[3, 1] = np.nan
    with pytest.raises(mm.TopologyError):
        mm.render(V, F, width=8, height=8)


def test_a_python_exception_in_a_progress_callback_stops_the_call():
    V, F = mm.make_shape("sphere", 8)

    class Stop(Exception):
        pass

    def progress(stage, fraction):
        raise Stop(stage)

    with pytest.raises(Stop):
        mm.sphere_map(V, F, progress=progress)
