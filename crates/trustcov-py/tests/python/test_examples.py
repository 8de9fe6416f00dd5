"""The notebook-style Fig. 5 example runs and writes a PNG."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[4] / "examples" / "python"


def test_fig5_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "fig5.png"
    r = subprocess.run([sys.executable, str(EXAMPLES / "fig5.py"), str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The paper's numbers: robot 2's weight ends lowest, at about 0.27.
    assert "robot 2 has h = 0.2" in r.stdout
    assert "0.27" in r.stdout
