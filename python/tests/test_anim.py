"""Animation settings and the animated glTF, against `multimorph animate` on the same files."""

import numpy as np
import pytest

import multimorph as mm
from conftest import NAMES, run_cli


def animation(**options):
    a = mm.Animation(3, names=NAMES, **options)
    a.add_key(0.0, [1, 0, 0])
    a.add_key(1.0, [0, 1, 0])
    a.add_point_key(2.5, (0.1, -0.2))
    return a


def test_keys_and_evaluation():
    a = animation()
    assert a.objects == 3 and a.start_time == 0 and a.end_time == 2.5
    assert [k[0] for k in a.keys] == [0.0, 1.0, 2.5] and a.keys[2][2] == (0.1, -0.2)
    assert np.allclose(a.evaluate(0.25), [0.75, 0.25, 0])  # linear between keys
    assert np.allclose(a.evaluate(9.0), mm.polygon_weights(3, (0.1, -0.2)))  # clamped after the last key
    a.mode = "average"
    assert np.allclose(a.coefficients(0.25), [0, 0.25, 0])  # relative form, base 0: c_i = w_i / sum w
    a.interpolation = "step"
    assert np.allclose(a.evaluate(0.9), [1, 0, 0])
    with pytest.raises(mm.InvalidInput):
        a.add_key(1.0, [0, 0, 1])  # a key at that time exists
    with pytest.raises(ValueError, match=r"weights: expected a vector of shape \(3,\)"):
        a.add_key(3.0, [0, 1])
    with pytest.raises(mm.InvalidInput):
        a.interpolation = "bouncy"


@pytest.mark.parametrize("fmt", ["json", "xml"])
def test_settings_round_trip(fmt, tmp_path):
    a = animation(interpolation="cubic", mode="average", base=1)
    text = mm.format_settings(a, fmt)
    b = mm.parse_settings(text)
    assert mm.format_settings(b, fmt) == text
    assert (b.interpolation, b.mode, b.base, b.names) == ("cubic", "average", 1, NAMES)
    mm.write_settings(tmp_path / f"keys.{fmt}", a)
    assert mm.format_settings(mm.read_settings(tmp_path / f"keys.{fmt}"), fmt) == text
    with pytest.raises(mm.IoError):
        mm.parse_settings("{not json", "inline")


@pytest.mark.parametrize("options", [{}, {"interpolation": "cubic"}, {"mode": "average"}])
def test_write_animation_equals_the_cli_byte_for_byte(options, cli_compat, tmp_path):
    keys = tmp_path / "keys.json"
    mm.write_settings(keys, animation(**options))
    run_cli("animate", cli_compat / "set.glb", "--keys", keys, "--fps", "24", "-o", tmp_path / "cli.glb")
    s = mm.read_set(cli_compat / "set.glb")
    mm.write_animation(tmp_path / "py.glb", s, mm.read_settings(keys), fps=24)
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    # What was written reads back as the set.
    assert np.array_equal(mm.read_set(tmp_path / "py.glb").positions, s.positions)


@pytest.mark.parametrize("interpolation", ["linear", "cubic"])
def test_write_animation_with_inbetweens_equals_the_cli(interpolation, cli_compat, tmp_path):
    # Object 1 is object 2's shape at 0.4: the track gets a key where object 2's weight crosses it.
    a = mm.Animation(3, interpolation=interpolation, names=NAMES)
    a.add_key(0.0, [1, 0, 0])
    a.add_key(1.0, [0, 0, 1])
    a.add_key(2.0, [0, 0, 0.2])
    keys = tmp_path / "keys.json"
    mm.write_settings(keys, a)
    inbetween = f"--inbetween={NAMES[1]}={NAMES[2]}@0.4"
    run_cli("animate", cli_compat / "set.glb", "--keys", keys, inbetween, "--save-settings", tmp_path / "with.json",
            "-o", tmp_path / "cli.glb")
    s = mm.read_set(cli_compat / "set.glb")
    mm.write_animation(tmp_path / "py.glb", s, mm.read_settings(tmp_path / "with.json"))
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()


def test_write_animation_refusals(py_set, tmp_path):
    with pytest.raises(mm.InvalidInput, match="settings for 4 objects, the set has 3"):
        a = mm.Animation(4)
        a.add_key(0, [1, 0, 0, 0])
        a.add_key(1, [0, 1, 0, 0])
        mm.write_animation(tmp_path / "x.glb", py_set, a)
    with pytest.raises(mm.InvalidInput, match="plays exactly in glTF"):
        mm.write_animation(tmp_path / "x.glb", py_set, animation(), bake=4)  # nothing to bake
    with pytest.raises(mm.InvalidInput, match="at least 1"):
        mm.write_animation(tmp_path / "x.glb", py_set, animation(method="rigid"), bake=0)
    assert not (tmp_path / "x.glb").exists()


@pytest.mark.parametrize("bake", [None, 2])
def test_a_rigid_animation_is_baked_as_the_cli_bakes_it(bake, cli_compat, tmp_path):
    keys = tmp_path / "keys.json"
    mm.write_settings(keys, animation(method="rigid"))
    more = [] if bake is None else ["--bake", bake]
    out = run_cli("animate", cli_compat / "set.glb", "--keys", keys, *more, "-o", tmp_path / "cli.glb")
    s = mm.read_set(cli_compat / "set.glb")
    report = mm.write_animation(tmp_path / "py.glb", s, mm.read_settings(keys), bake=bake)
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    assert report["baked"] and report["adaptive"] == (bake is None) and not report["capped"]
    assert f"baked the rigid path: {report['samples']} samples" in out
    assert f"at most {100 * report['distance']:.4f} % of the diagonal" in out
    assert report["morph_targets"] == report["samples"]  # one per sample, the base as the mesh
    if bake is None:
        assert 0 < report["distance"] <= 1e-3
    else:
        assert report["samples"] == 2 * bake + 1  # two key intervals


def test_a_smooth_inbetween_path_is_baked(cli_compat, tmp_path):
    a = mm.Animation(3, names=NAMES)
    a.add_key(0.0, [1, 0, 0])
    a.add_key(1.0, [0, 0, 1])
    a.inbetweens = [(1, 2, 0.4)]
    assert a.inbetweens == [(1, 2, 0.4)] and a.inbetween_path == "linear"
    assert not mm.write_animation(tmp_path / "exact.glb", mm.read_set(cli_compat / "set.glb"), a)["baked"]
    a.inbetween_path = "smooth"
    keys = tmp_path / "keys.json"
    mm.write_settings(keys, a)
    assert '"inbetween_path": "smooth"' in keys.read_text()
    run_cli("animate", cli_compat / "set.glb", "--keys", keys, "-o", tmp_path / "cli.glb")
    report = mm.write_animation(tmp_path / "py.glb", mm.read_set(cli_compat / "set.glb"), a)
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    assert report["baked"] and report["morph_targets"] == 2 and report["distance"] <= 1e-3
    with pytest.raises(mm.InvalidInput):
        a.inbetween_path = "curvy"
