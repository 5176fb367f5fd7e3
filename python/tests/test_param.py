"""sphere_map against `multimorph param` (which writes the map as a mesh)."""

import json

import numpy as np
import pytest

import multimorph as mm
from conftest import run_cli


@pytest.mark.parametrize("method", ["auto", "tutte"])
def test_sphere_map_equals_the_cli_bit_for_bit(method, shapes_dir, tmp_path):
    path = shapes_dir / "cylinder.obj"
    out, report = tmp_path / "map.obj", tmp_path / "map.json"
    run_cli("param", path, "-o", out, "-m", method, "--report", report)
    V, F = mm.read_mesh(path)
    U, r = mm.sphere_map(V, F, method=method)
    Uc, Fc = mm.read_mesh(out)
    assert np.array_equal(U, Uc) and np.array_equal(F, Fc)
    cli = json.loads(report.read_text())
    assert r["method"] == cli["method"] and r["sweeps"] == cli["sweeps"]
    assert r["mean_log_area_ratio"] == cli["mean_log_area_ratio"]


def test_the_map_is_bijective_and_unit(shapes_dir):
    V, F = mm.read_mesh(shapes_dir / "cube.obj")
    seen = []
    U, r = mm.sphere_map(V, F, progress=lambda stage, fraction: seen.append((stage, fraction)))
    assert U.shape == V.shape and U.dtype == np.float64
    assert np.allclose(np.linalg.norm(U, axis=1), 1.0)
    check = mm.check_sphere_map(F, U)
    assert check["bijective"] and check["flipped"] == 0 and abs(check["total_area"] - 4 * np.pi) < 1e-9
    assert r["method"] == "progressive" and r["stage_seconds"]
    assert seen and all(0.0 <= f <= 1.0 for _, f in seen)
    # A reflected map is not bijective (every triangle flipped).
    assert mm.check_sphere_map(F, U * [1, 1, -1])["flipped"] == len(F)


def test_options_are_checked():
    V, F = mm.make_shape("sphere", 5)
    with pytest.raises(mm.InvalidInput, match="method"):
        mm.sphere_map(V, F, method="magic")
    with pytest.raises(mm.InvalidInput, match="energy"):
        mm.sphere_map(V, F, energy="magic")
    U, r = mm.sphere_map(V, F, method="conformal", area_balance=False)
    assert r["method"].startswith("conformal") and mm.check_sphere_map(F, U)["bijective"]
