"""blend, Blender and the weights, against `multimorph blend` on the same set file."""

import numpy as np
import pytest

import multimorph as mm
from conftest import run_cli


@pytest.fixture(scope="module")
def set_file(cli_compat):
    return cli_compat / "set.glb"


@pytest.fixture(scope="module")
def four(tmp_path_factory):
    """A 4-object set (for the tetrahedron) written as a set file."""
    V, F = mm.make_shape("sphere", 6)
    rng = np.random.default_rng(3)
    s = mm.CompatibleSet(["a", "b", "c", "d"], F, [V + 0.1 * rng.standard_normal(V.shape) for _ in range(4)])
    path = tmp_path_factory.mktemp("four") / "four.glb"
    mm.write_set(path, s)
    return path


def cli_blend(set_file, tmp_path, *args):
    out = tmp_path / "cli.obj"
    run_cli("blend", set_file, *args, "--no-normals", "-o", out)
    return out.read_bytes()


def py_blend(s, tmp_path, *args, **kwargs):
    V = mm.blend(s, *args, **kwargs)
    assert V.dtype == np.float64 and V.shape == (s.num_vertices, 3)
    mm.write_mesh(tmp_path / "py.obj", V, s.faces)
    return (tmp_path / "py.obj").read_bytes()


@pytest.mark.parametrize(
    "cli_args,weights,options",
    [
        (["--polygon", "0.1,0.2"], mm.polygon_weights(3, (0.1, 0.2)), {}),
        (["--polygon", "0.3,-0.1", "--coords", "mean-value"],
         mm.polygon_weights(3, (0.3, -0.1), coordinates="mean-value"), {}),
        (["--weights", "0.2,0.3,0.5", "--mode", "average"], [0.2, 0.3, 0.5], {"mode": "average"}),
        (["--weights", "0.7,0.4", "--base", "cylinder"], [0.7, 0.4], {"base": "cylinder"}),
        (["--weights", "sphere=0.6"], {"sphere": 0.6}, {}),
        (["--mode", "mean"], None, {"mode": "mean"}),
        (["--weights", "0.25,0.5,0.25", "--method", "rigid"], [0.25, 0.5, 0.25], {"method": "rigid"}),
        (["--weights", "sphere=0.7", "--inbetween", "cylinder=sphere@0.4"], {"sphere": 0.7},
         {"inbetweens": ["cylinder=sphere@0.4"]}),
        (["--weights", "sphere=0.7", "--inbetween", "cylinder=sphere@0.4", "--inbetween-path", "smooth"],
         {"sphere": 0.7}, {"inbetweens": ["cylinder=sphere@0.4"], "inbetween_path": "smooth"}),
    ],
)
def test_blend_equals_the_cli_bit_for_bit(set_file, tmp_path, cli_args, weights, options):
    s = mm.read_set(set_file)
    assert py_blend(s, tmp_path, weights, **options) == cli_blend(set_file, tmp_path, *cli_args)


def test_tetra_csv_and_masks_equal_the_cli(four, tmp_path):
    s = mm.read_set(four)
    w = mm.tetra_weights((0.1, 0.0, 0.2))
    assert py_blend(s, tmp_path, w) == cli_blend(four, tmp_path, "--tetra", "0.1,0,0.2")
    csv = tmp_path / "data.csv"
    csv.write_text("name,x,y,z\nfirst,1,10,3\nsecond,2,30,9\nthird,4,20,6\n")
    w = mm.csv_weights(csv, 1, ["x", "y", "z"])
    assert np.allclose(w, [1 / 3, 1.0, 1.0])
    assert py_blend(s, tmp_path, w) == cli_blend(four, tmp_path, "--csv", csv, "--row", "1", "--columns", "x,y,z")
    (tmp_path / "b.mask").write_text("0\n5 0.5\n9\n")
    mask = np.zeros(s.num_vertices)
    mask[[0, 5, 9]] = [1, 0.5, 1]
    assert py_blend(s, tmp_path, [0, 1, 1, 0], masks={"b": mask}) == cli_blend(
        four, tmp_path, "--weights", "0,1,1,0", "--mask", f"b={tmp_path / 'b.mask'}")


def test_weight_one_reproduces_a_target_exactly(py_set):
    P = py_set.positions
    for i in range(3):
        w = np.zeros(3)
        w[i] = 1
        assert np.array_equal(mm.blend(py_set, w), P[i])
    assert np.array_equal(mm.blend(py_set), P[0])  # no weights: the base
    assert np.array_equal(mm.blend(py_set, "cube=0.2,sphere=0.3"), mm.blend(py_set, [0.2, 0, 0.3]))


def test_blender_equals_blend_within_float32(py_set):
    b = mm.Blender(py_set, sparse_fraction=0.0)
    assert b.num_objects == 3 and b.num_vertices == py_set.num_vertices and b.storage_bytes > 0
    assert np.array_equal(b.positions, py_set.positions[0].astype(np.float32))
    for w in ([0.2, 0.3, 0.5], [0.0, 1.0, 0.0], [1.5, -0.5, 0.25]):
        b.set_weights(w)
        exact = mm.blend(py_set, w)
        assert np.abs(b.positions - exact).max() < 1e-5
        V, F = b.mesh()
        assert np.array_equal(V, b.positions.astype(np.float64)) and np.array_equal(F, py_set.faces)
    b.set_weights([0.4, 0.6])  # relative mode: N - 1 values leave out the base
    assert np.abs(b.positions - mm.blend(py_set, [0, 0.4, 0.6])).max() < 1e-5
    b.set_coefficients([9.0, 0.4, 0.6])  # the base's coefficient is ignored
    assert np.abs(b.positions - mm.blend(py_set, [0, 0.4, 0.6])).max() < 1e-5
    avg = mm.Blender(py_set, mode="average", base="sphere")
    avg.set_weights([1, 1, 2])
    assert np.abs(avg.positions - mm.blend(py_set, [1, 1, 2], mode="average")).max() < 1e-5
    with pytest.raises(mm.InvalidInput):
        avg.set_weights([1, -1, 0])  # average mode: the weights sum to 0
    with pytest.raises(TypeError, match="takes numbers"):
        b.set_weights({"cube": 1.0})
    rigid = mm.Blender(py_set, method="rigid")
    rigid.set_weights([0.25, 0.5, 0.25])
    assert np.abs(rigid.positions - mm.blend(py_set, [0.25, 0.5, 0.25], method="rigid")).max() < 1e-5


def test_sparse_storage():
    V, F = mm.make_shape("sphere", 10)
    moved = V.copy()
    moved[:10] += 0.1  # a local target: 10 of the vertices
    s = mm.CompatibleSet(["base", "local", "all"], F, [V, moved, 2 * V])
    b = mm.Blender(s)
    assert not b.is_sparse(0) and b.is_sparse(1) and not b.is_sparse(2)
    assert b.moved_vertices(1) == 10 and b.moved_vertices(2) == len(V)
    b.set_weights([0, 0.5, 0.25])
    assert np.abs(b.positions - mm.blend(s, [0, 0.5, 0.25])).max() < 1e-5
    with pytest.raises(mm.InvalidInput, match="object 3 out of range"):
        b.is_sparse(3)


def test_space_weights():
    for n in (3, 5):
        corners = [mm.polygon_weights(n, (np.cos(a), np.sin(a)))
                   for a in np.pi / 2 + 2 * np.pi * np.arange(n) / n]
        assert np.allclose(corners, np.eye(n), atol=1e-12)  # object i at its corner
    w = mm.polygon_weights(4, (0.2, 0.1))
    assert w.shape == (4,) and w.sum() == pytest.approx(1) and (w >= 0).all()
    with pytest.raises(mm.InvalidInput):
        mm.polygon_weights(3, (2.0, 0.0))
    assert mm.polygon_weights(3, (2.0, 0.0), clamp=True).min() == pytest.approx(0, abs=1e-12)
    assert np.allclose(mm.tetra_weights((0, 0, 1)), [1, 0, 0, 0])
    assert mm.polyhedron_weights(6, (0.1, 0.2, 0.1)).sum() == pytest.approx(1)
    with pytest.raises(mm.InvalidInput):
        mm.polyhedron_weights(5, (0, 0, 0))
    with pytest.raises(ValueError, match=r"point: expected a vector of shape \(3,\)"):
        mm.tetra_weights((0, 0))


def test_bad_blend_options(py_set):
    with pytest.raises(mm.InvalidInput):
        mm.blend(py_set, [0, 1, 0], mode="sideways")
    with pytest.raises(mm.InvalidInput, match="base 7 out of range"):
        mm.blend(py_set, [0, 1, 0], base=7)
    with pytest.raises(mm.InvalidInput):
        mm.blend(py_set, {"nobody": 1.0})
    with pytest.raises(ValueError, match=r"masks\[cube\]"):
        mm.blend(py_set, [0, 1, 0], masks={"cube": np.ones(3)})


def test_inbetweens(py_set):
    names = py_set.names
    target, inbetween = names[1], names[2]
    at = mm.blend(py_set, {target: 0.4}, inbetweens=[f"{inbetween}={target}@0.4"])
    assert np.array_equal(at, py_set.positions[2])  # the in-between itself at its weight
    b = mm.Blender(py_set, inbetweens=[f"{inbetween}={target}@0.4"])
    b.set_weights([0, 0.4, 0])
    assert np.abs(b.positions - py_set.positions[2]).max() < 1e-5
    for bad in ([f"{inbetween}={target}@1"], [f"nobody={target}@0.5"], [f"{names[0]}={target}@0.5"]):
        with pytest.raises(mm.InvalidInput):
            mm.blend(py_set, {target: 0.4}, inbetweens=bad)
    with pytest.raises(mm.InvalidInput):
        mm.blend(py_set, {target: 0.4, inbetween: 0.1}, inbetweens=[f"{inbetween}={target}@0.4"])


def test_smooth_inbetween_path(py_set):
    names = py_set.names
    target, inbetween = names[1], names[2]
    ib = [f"{inbetween}={target}@0.4"]
    smooth = mm.blend(py_set, {target: 0.4}, inbetweens=ib, inbetween_path="smooth")
    assert np.array_equal(smooth, py_set.positions[2])  # through the in-between at its weight
    between = [mm.blend(py_set, {target: 0.7}, inbetweens=ib, inbetween_path=p) for p in ("linear", "smooth")]
    assert np.abs(between[0] - between[1]).max() > 1e-3  # bent between them
    b = mm.Blender(py_set, inbetweens=ib, inbetween_path="smooth")
    b.set_weights([0, 0.7, 0])
    assert np.abs(b.positions - between[1]).max() < 1e-5
    assert np.array_equal(mm.blend(py_set, {target: 0.7}, inbetween_path="smooth"), mm.blend(py_set, {target: 0.7}))
    with pytest.raises(mm.InvalidInput):
        mm.blend(py_set, {target: 0.4}, inbetweens=ib, inbetween_path="curvy")
