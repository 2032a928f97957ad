# SPDX-License-Identifier: GPL-3.0-or-later
"""docs/python.md's code blocks run, in order, as one script (in a temporary directory, with
matplotlib's Agg backend), so the page's example cannot rot."""

import os
import re

import pytest


def python_blocks(text):
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_python_md_runs(source_dir, tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    blocks = python_blocks((source_dir / "docs" / "python.md").read_text())
    assert len(blocks) >= 4
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace = {"__name__": "__docs__"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/python.md block {i + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    assert "GM" in out and "IAE" in out and "stable" in out and "gamma" in out
    assert (tmp_path / "python-example.png").stat().st_size > 10000
    assert os.path.exists(source_dir / "docs" / "python-example.png")
