"""render and images, against `multimorph render` (deterministic: the same bytes)."""

import numpy as np
import pytest

import multimorph as mm
from conftest import run_cli


def test_mesh_render_equals_the_cli_png(shapes_dir, tmp_path):
    path = shapes_dir / "cylinder.obj"
    run_cli("render", path, "--size", "96x64", "--view", "40,10", "--wireframe", "--color", "#336699",
            "-o", tmp_path / "cli.png")
    image = mm.render(*mm.read_mesh(path), width=96, height=64, azimuth=40, elevation=10, wireframe=True,
                      color="#336699")
    assert image.shape == (64, 96, 3) and image.dtype == np.uint8
    assert mm.encode_png(image) == (tmp_path / "cli.png").read_bytes()
    mm.write_image(tmp_path / "py.png", image)
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_set_render_equals_the_cli_png(cli_compat, tmp_path):
    set_file = cli_compat / "set.glb"
    run_cli("render", set_file, "--polygon", "0.1,0.2", "--size", "80x60", "-o", tmp_path / "cli.png")
    s = mm.read_set(set_file)
    image = mm.render(s, weights=mm.polygon_weights(3, (0.1, 0.2)), width=80, height=60)
    assert mm.encode_png(image) == (tmp_path / "cli.png").read_bytes()
    # The same as rendering the blend.
    assert np.array_equal(image, mm.render(mm.blend(s, mm.polygon_weights(3, (0.1, 0.2))), s.faces, width=80,
                                           height=60))


def test_background_colour_and_overlay():
    V, F = mm.make_shape("sphere", 6)
    image = mm.render(V, F, width=40, height=30, background=(10, 20, 30), supersample=1)
    assert tuple(image[0, 0]) == (10, 20, 30) and tuple(image[15, 20]) != (10, 20, 30)
    big = mm.render(V * 1.2, F, width=40, height=30, supersample=1, overlay=(V, F), overlay_color="255,0,0",
                    margin=0.0)
    assert big.shape == (30, 40, 3)


def test_bad_arguments():
    V, F = mm.make_shape("sphere", 4)
    with pytest.raises(mm.InvalidInput):
        mm.render(V, F, width=0)
    with pytest.raises(mm.InvalidInput):
        mm.render(V, F, color="purple")
    with pytest.raises(TypeError, match="render: give"):
        mm.render(V)
    with pytest.raises(TypeError, match=r"image: expected a uint8 array of shape \(H, W, 3\)"):
        mm.encode_png(np.zeros((4, 4, 3), np.float32))
    with pytest.raises(ValueError, match=r"image: expected a uint8 array of shape \(H, W, 3\)"):
        mm.encode_png(np.zeros((4, 4), np.uint8))
    with pytest.raises(mm.InvalidInput):
        mm.write_image("/tmp/x.bmp", np.zeros((4, 4, 3), np.uint8))
