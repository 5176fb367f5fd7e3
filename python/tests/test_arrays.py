"""The NumPy conventions: dtypes and shapes accepted and refused, copies avoided, lifetimes."""

import gc

import numpy as np
import pytest

import multimorph as mm


@pytest.fixture
def cube():
    return mm.make_shape("cube", 4)


def test_results_are_numpy_arrays_of_the_documented_types(cube):
    V, F = cube
    assert V.dtype == np.float64 and V.ndim == 2 and V.shape[1] == 3 and V.flags.c_contiguous
    assert F.dtype == np.int32 and F.ndim == 2 and F.shape[1] == 3
    # The arrays own the library's buffers (no copy on the way out), and stay valid on their own.
    assert not V.flags.owndata and V.base is not None
    expected = V.copy()
    del F
    gc.collect()
    assert np.array_equal(V, expected)


def test_float32_vertices_refused_naming_the_argument(cube):
    V, F = cube
    with pytest.raises(TypeError, match=r"V: expected a float64 array of shape \(n, 3\), got dtype float32"):
        mm.analyze(V.astype(np.float32), F)


def test_wrong_vertex_shape_refused(cube):
    V, F = cube
    with pytest.raises(ValueError, match=r"V: expected a float64 array of shape \(n, 3\), got shape \(\d+, 2\)"):
        mm.analyze(V[:, :2], F)
    with pytest.raises(ValueError, match=r"got shape \(\d+,\)"):
        mm.analyze(V.ravel(), F)


def test_float_faces_refused(cube):
    V, F = cube
    with pytest.raises(TypeError, match=r"F: expected an int32 or int64 array of shape \(m, 3\), got dtype float64"):
        mm.analyze(V, F.astype(np.float64))
    with pytest.raises(ValueError, match=r"F: expected an integer array of shape \(m, 3\), got shape \(\d+, 4\)"):
        mm.analyze(V, np.zeros((5, 4), np.int32))


def test_int64_faces_and_strided_vertices_give_the_same_result(cube, tmp_path):
    V, F = cube
    expected = mm.encode_mesh(V, F, format="obj")
    assert mm.encode_mesh(V, F.astype(np.int64), format="obj") == expected
    fortran = np.asfortranarray(V)
    assert not fortran.flags.c_contiguous
    assert mm.encode_mesh(fortran, F, format="obj") == expected
    wide = np.zeros((len(V), 5))
    wide[:, 1:4] = V
    assert mm.encode_mesh(wide[:, 1:4], F[:, :], format="obj") == expected  # a strided view, not a copy
    assert mm.encode_mesh(V.tolist(), F.tolist(), format="obj") == expected  # plain lists


def test_index_beyond_int32_refused(cube):
    V, F = cube
    bad = F.astype(np.int64)
    bad[0, 0] = 2**40
    with pytest.raises(ValueError, match="F: vertex index 1099511627776 does not fit a 32-bit int"):
        mm.analyze(V, bad)


def test_blender_positions_are_a_live_read_only_view():
    V0, F = mm.make_shape("sphere", 6)
    s = mm.CompatibleSet(["a", "b"], F, np.stack([V0, 2 * V0]))
    b = mm.Blender(s)
    view = b.positions
    assert view.dtype == np.float32 and view.shape == (len(V0), 3)
    assert np.shares_memory(view, b.positions)  # every access is the same buffer, no copy
    with pytest.raises(ValueError):
        view[0, 0] = 1.0
    b.set_weights([0.0, 1.0])
    assert np.array_equal(view, (2 * V0).astype(np.float32))  # the earlier view sees the update
    del b
    gc.collect()
    assert np.array_equal(view, (2 * V0).astype(np.float32))  # the view keeps the Blender alive


def test_compatible_set_from_arrays_checks_shapes():
    V, F = mm.make_shape("cube", 3)
    s = mm.CompatibleSet(["a", "b"], F, [V, V + 1])
    assert s.positions.shape == (2, len(V), 3) and s.positions.dtype == np.float64
    assert np.array_equal(s.positions[1], V + 1)
    assert np.array_equal(s.faces, F)
    assert s.index_of("b") == 1 and np.array_equal(s.mesh("b")[0], V + 1) and np.array_equal(s.mesh(0)[1], F)
    with pytest.raises(mm.InvalidInput, match="a, b"):  # the message lists the names
        s.index_of("c")
    with pytest.raises(mm.InvalidInput):
        mm.CompatibleSet(["a", "b"], F, [V, V[:-1]])  # different vertex counts
    with pytest.raises(ValueError, match=r"positions: expected a float64 array of shape \(N, V, 3\)"):
        mm.CompatibleSet(["a"], F, V)


def test_weights_of_the_wrong_count_or_type_refused():
    V, F = mm.make_shape("cube", 3)
    s = mm.CompatibleSet(["a", "b", "c"], F, [V, V + 1, V + 2])
    with pytest.raises(mm.InvalidInput, match="weights: 4 values for a set of 3 objects"):
        mm.blend(s, [0.1, 0.2, 0.3, 0.4])
    with pytest.raises(TypeError, match="weights: expected real numbers"):
        mm.blend(s, np.array(["x", "y", "z"]))
    with pytest.raises(ValueError, match=r"weights: expected a vector of shape \(n,\)"):
        mm.blend(s, np.zeros((3, 1)))
