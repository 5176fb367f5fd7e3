"""glyphs: a table drawn as blended shapes, against `multimorph glyphs` (the same bytes)."""

import pytest

import multimorph as mm
from conftest import run_cli


@pytest.fixture()
def table(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("name,x,y,lon,lat\nA,1,5,0,0\nB,3,5,10,0\nC,2,9,5,8\n")
    return path


def test_glyphs_equal_the_cli_bytes(cli_compat, table, tmp_path):
    set_file = cli_compat / "set.glb"
    s = mm.read_set(set_file)
    a, b = s.names[1], s.names[2]
    for fmt in ("png", "svg", "html"):
        run_cli("glyphs", set_file, "--csv", table, "--columns", f"x={a},y={b}", "--label", "name", "--size", "48x40",
                "-o", tmp_path / f"cli.{fmt}")
        ours = mm.glyphs(s, table, {"x": a, "y": b}, format=fmt, label="name", width=48, height=40)
        assert ours == (tmp_path / f"cli.{fmt}").read_bytes(), fmt
    run_cli("glyphs", set_file, "--csv", table, "--columns", f"x={a},y={b}", "--layout", "xy:lon,lat", "--page",
            "300x200", "--normalize", "rank", "--size", "48x40", "-o", tmp_path / "map.png")
    ours = mm.glyphs(s, table, f"x={a},y={b}", layout="xy:lon,lat", page=(300, 200), normalize="rank", width=48,
                     height=40)
    assert ours == (tmp_path / "map.png").read_bytes()
    assert ours[1:4] == b"PNG"


def test_glyphs_errors(cli_compat, tmp_path):
    s = mm.read_set(cli_compat / "set.glb")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n1,2\n3,\n")
    with pytest.raises(mm.InvalidInput, match=r"bad.csv:3: record 1, column 'y': missing value"):
        mm.glyphs(s, bad, {"x": s.names[1], "y": s.names[2]})
    with pytest.raises(mm.InvalidInput, match="no object named"):
        mm.glyphs(s, bad, {"x": "nothing"})
    with pytest.raises(mm.InvalidInput, match="unknown picture format"):
        mm.glyphs(s, bad, {"x": s.names[1]}, format="gif")
    with pytest.raises(mm.IoError):
        mm.glyphs(s, tmp_path / "absent.csv", {"x": s.names[1]})
