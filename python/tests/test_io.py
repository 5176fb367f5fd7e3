"""read_mesh / write_mesh / encode_mesh against the files the CLI writes."""


import numpy as np
import pytest

import multimorph as mm
from conftest import NAMES, RESOLUTION


def test_shapes_equal_the_clis_files_bit_for_bit(shapes_dir, tmp_path):
    for name in NAMES:
        V, F = mm.make_shape(name, RESOLUTION)
        Vc, Fc = mm.read_mesh(shapes_dir / f"{name}.obj")
        assert np.array_equal(V, Vc) and np.array_equal(F, Fc)
        # Writing the same mesh gives the CLI's bytes.
        mm.write_mesh(tmp_path / f"{name}.obj", V, F)
        assert (tmp_path / f"{name}.obj").read_bytes() == (shapes_dir / f"{name}.obj").read_bytes()
        assert mm.encode_mesh(V, F, format="obj") == (shapes_dir / f"{name}.obj").read_bytes()


@pytest.mark.parametrize("ext", ["ply", "off", "obj", "wrl"])
def test_exact_round_trip(ext, tmp_path):
    V, F = mm.make_shape("capsule", 6)
    path = tmp_path / f"capsule.{ext}"
    mm.write_mesh(str(path), V, F)  # str and pathlib both work
    V2, F2 = mm.read_mesh(path)
    assert np.array_equal(V, V2) and np.array_equal(F, F2)


def test_float32_round_trips(tmp_path):
    V, F = mm.make_shape("capsule", 6)
    V32 = V.astype(np.float32).astype(np.float64)
    mm.write_mesh(tmp_path / "c.glb", V, F)
    V2, F2 = mm.read_mesh(tmp_path / "c.glb")
    assert np.array_equal(V2, V32) and np.array_equal(F2, F)
    mm.write_mesh(tmp_path / "c.stl", V, F)  # a triangle soup, welded back on reading (in its own order)
    V3, F3 = mm.read_mesh(tmp_path / "c.stl")
    assert len(F3) == len(F)
    assert np.array_equal(np.unique(V3, axis=0), np.unique(V32, axis=0))


def test_options_change_the_bytes():
    V, F = mm.make_shape("cube", 3)
    plain = mm.encode_mesh(V, F, format="obj")
    with_normals = mm.encode_mesh(V, F, format="obj", crease_angle=30.0)
    assert b"vn " not in plain and b"vn " in with_normals
    assert mm.encode_mesh(V, F, format="ply", ascii=True).startswith(b"ply\nformat ascii")


def test_write_errors(tmp_path):
    V, F = mm.make_shape("cube", 3)
    with pytest.raises(mm.IoError, match="unknown|format"):
        mm.write_mesh(tmp_path / "x.unknownext", V, F)
    bad = F.copy()
    bad[0, 0] = len(V)
    with pytest.raises(mm.InvalidInput):
        mm.write_mesh(tmp_path / "x.obj", V, bad)
    with pytest.raises(mm.IoError):
        mm.write_mesh(tmp_path / "no_such_dir" / "deeper" / "x.obj", V, F)


def test_formats():
    assert {"obj", "ply", "off", "stl"} <= set(mm.readable_formats())
    assert {"obj", "ply", "glb", "gltf"} <= set(mm.writable_formats())


def test_weld(tmp_path):
    V, F = mm.make_shape("cube", 3)
    soup_V = V[F].reshape(-1, 3)  # every corner its own vertex
    soup_F = np.arange(len(soup_V), dtype=np.int64).reshape(-1, 3)
    mm.write_mesh(tmp_path / "soup.obj", soup_V, soup_F)
    assert len(mm.read_mesh(tmp_path / "soup.obj")[0]) == len(soup_V)
    assert len(mm.read_mesh(tmp_path / "soup.obj", weld=0.0)[0]) == len(V)
