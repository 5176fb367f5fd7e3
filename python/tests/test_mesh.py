"""analyze() and the built-in shapes, against `multimorph info --json`."""

import json

import numpy as np
import pytest

import multimorph as mm
from conftest import run_cli


@pytest.mark.parametrize("name", ["cube", "torus"])
def test_analyze_equals_info_json(name, shapes_dir):
    path = shapes_dir / f"{name}.obj"
    info = json.loads(run_cli("info", path, "--json"))[0]
    d = mm.analyze(*mm.read_mesh(path))
    for key in ("genus", "components", "boundary_edges", "euler_characteristic", "closed", "manifold",
                "consistently_oriented", "orientable", "degenerate_faces", "unused_vertices", "blockers"):
        assert d[key] == info[key], key
    assert (d["num_vertices"], d["num_faces"], d["num_edges"]) == (info["vertices"], info["faces"], info["edges"])
    assert d["area"] == info["area"] and d["diagonal"] == info["bounding_box"]["diagonal"]
    assert list(d["box_min"]) == info["bounding_box"]["min"]
    assert d["morphable"] == (name != "torus")


def test_analyze_finds_a_hole_and_bad_indices():
    V, F = mm.make_shape("sphere", 5)
    open_mesh = mm.analyze(V, F[1:])
    assert not open_mesh["closed"] and open_mesh["boundary_edges"] == 3 and open_mesh["boundary_loops"] == 1
    assert not open_mesh["morphable"] and open_mesh["blockers"]
    bad = F.copy()
    bad[0, 2] = len(V) + 5
    assert mm.analyze(V, bad)["invalid_faces"] == 1


def test_shapes():
    names = mm.shape_names()
    assert names[-1] == "torus" and "letter_g" in names
    for name in names[:-1]:
        assert mm.analyze(*mm.make_shape(name, 8))["morphable"], name
    V1, F1 = mm.make_shape("cone", 12)
    V2, F2 = mm.make_shape("cone", 12)
    assert np.array_equal(V1, V2) and np.array_equal(F1, F2)  # deterministic
    assert len(mm.make_shape("cone", 24)[0]) > len(V1)
