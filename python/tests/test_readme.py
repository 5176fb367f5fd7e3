"""The README's Python example runs as printed (the first ```python block of its "## Python" section)."""

import pathlib
import re
import runpy

import numpy as np

import multimorph as mm

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_example_runs(tmp_path, monkeypatch, capsys):
    text = README.read_text()
    section = text[text.index("\n## Python\n"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    (tmp_path / "example.py").write_text(code)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(tmp_path / "example.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert "<multimorph.CompatibleSet of 3 objects (cube, cylinder, sphere), 2562 vertices, 5120 faces>" in out
    image = (tmp_path / "blend.png").read_bytes()
    assert image.startswith(b"\x89PNG")
    V, F = mm.read_mesh(tmp_path / "blend.obj")
    assert V.shape == (2562, 3) and np.isfinite(V).all()
