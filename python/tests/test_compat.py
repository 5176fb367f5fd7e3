"""make_compatible, CompatibleSet and set files against `multimorph compat` on the same input files."""

import json

import numpy as np
import pytest

import multimorph as mm
from conftest import GRID, NAMES, run_cli


def test_positions_and_faces_equal_the_clis_bit_for_bit(py_set, cli_compat, tmp_path):
    assert py_set.names == NAMES and len(py_set) == 3
    P = py_set.positions
    assert P.shape == (3, py_set.num_vertices, 3) and py_set.faces.shape[1] == 3
    for i, name in enumerate(NAMES):
        V, F = mm.read_mesh(cli_compat / f"{name}.obj")
        assert np.array_equal(P[i], V), name
        assert np.array_equal(py_set.faces, F)
        # write_mesh of the Python result is the CLI's file, byte for byte.
        mm.write_mesh(tmp_path / f"{name}.obj", *py_set.mesh(name))
        assert (tmp_path / f"{name}.obj").read_bytes() == (cli_compat / f"{name}.obj").read_bytes()


def test_set_file_equals_the_clis(py_set, cli_compat, tmp_path):
    assert mm.encode_set(py_set) == (cli_compat / "set.glb").read_bytes()
    mm.write_set(tmp_path / "set.glb", py_set)
    back = mm.read_set(tmp_path / "set.glb")
    assert back.names == NAMES and back.report is None
    # The base is stored float32, the others as float32 deltas from it.
    assert np.array_equal(back.positions[0], py_set.positions[0].astype(np.float32).astype(np.float64))
    assert np.allclose(back.positions, py_set.positions, rtol=0, atol=1e-6)
    # A list of mesh files of one connectivity is a set too (named after the stems).
    files = mm.read_set([cli_compat / f"{name}.obj" for name in NAMES])
    assert files.names == NAMES and np.array_equal(files.positions, py_set.positions)


def test_report_matches_report_json(py_set, cli_compat):
    r, cli = py_set.report, json.loads((cli_compat / "report.json").read_text())
    assert r["method"] == "remesh" and r["grid"] == GRID == cli["grid"]
    assert r["vertices"] == cli["vertices"] == py_set.num_vertices
    assert [i["name"] for i in r["inputs"]] == NAMES
    for mine, theirs in zip(r["inputs"], cli["inputs"]):
        assert mine["input_vertices"] == theirs["input_vertices"]
        assert mine["hausdorff"] * 100 == pytest.approx(theirs["hausdorff_percent"], rel=1e-12)
        assert mine["sphere_map"]["mean_log_area_ratio"] == theirs["sphere_map"]["mean_log_area_ratio"]
        assert 0 < mine["hausdorff"] < 0.2
        g, h = mine["registration"], theirs["registration"]
        assert g["registered"] == h["warped"] and g["untangled"] == h["map_untangled"]
        for moves in ("follow_reference", "meet_stuck"):
            assert mine[moves] == theirs[moves]


def test_one_mesh_on_a_grid_has_the_grids_size():
    V, F = mm.make_shape("capsule", 8)
    s = mm.make_compatible([(V, F)], grid="ico:2", measure=False, align="none")
    assert s.names == ["object"] and s.num_vertices == 162 and s.report["inputs"][0]["hausdorff"] == 0
    two = mm.make_compatible([(V, F), (V * 2, F)], grid="octa:4", align="world")
    assert two.names == ["object", "object-2"]  # the library's naming rule
    assert np.allclose(two.positions[1], 2 * two.positions[0], atol=1e-9)


def test_overlay_equals_the_cli(shapes_dir, tmp_path):
    paths = [shapes_dir / "cube.obj", shapes_dir / "sphere.obj"]
    run_cli("compat", *paths, "-m", "overlay", "-o", tmp_path)
    s = mm.make_compatible([mm.read_mesh(p) for p in paths], names=["cube", "sphere"], method="overlay")
    assert s.report["method"] == "overlay"
    for i, name in enumerate(["cube", "sphere"]):
        V, F = mm.read_mesh(tmp_path / f"{name}.obj")
        assert np.array_equal(s.positions[i], V) and np.array_equal(s.faces, F)


def test_landmarks_from_a_list_and_from_a_file(inputs, tmp_path):
    meshes = [mm.read_mesh(p) for p in inputs[:2]]
    marks = [[0, tuple(meshes[0][0][5])], [3, tuple(meshes[1][0][7])]]
    by_list = mm.make_compatible(meshes, names=NAMES[:2], grid="ico:2", landmarks=marks, measure=False)
    (tmp_path / "marks.json").write_text(json.dumps({NAMES[0]: [0, list(marks[0][1])], NAMES[1]: [3, list(marks[1][1])]}))
    by_file = mm.make_compatible(meshes, names=NAMES[:2], grid="ico:2", landmarks=tmp_path / "marks.json",
                                 measure=False)
    assert np.array_equal(by_list.positions, by_file.positions)
    without = mm.make_compatible(meshes, names=NAMES[:2], grid="ico:2", measure=False)
    assert not np.array_equal(by_list.positions, without.positions)  # the landmarks were used
    # Each landmark is an output vertex exactly on it in every output.
    outputs = by_list.report["landmark_outputs"]
    for i, (V, F) in enumerate(meshes):
        for k, mark in enumerate(marks[i]):
            at = V[mark] if isinstance(mark, int) else np.array(mark)
            assert np.abs(by_list.positions[i][outputs[k]] - at).max() <= 1e-9 * np.ptp(V, axis=0).max()
        assert by_list.report["inputs"][i]["landmark_error"] <= 1e-9
    with pytest.raises(mm.InvalidInput):
        mm.make_compatible(meshes, landmarks=[[0], [1, 2]])  # different counts


def test_frames_and_normalize(inputs):
    meshes = [mm.read_mesh(p) for p in inputs[:2]]
    s = mm.make_compatible(meshes, grid="ico:2", normalize=True, measure=False)
    for P in s.positions:
        box = P.max(0) - P.min(0)
        assert np.linalg.norm(box) == pytest.approx(1.0) and np.allclose((P.max(0) + P.min(0)) / 2, 0, atol=1e-12)
    with pytest.raises(mm.InvalidInput, match="frame"):
        mm.make_compatible(meshes, frame="wobbly")
