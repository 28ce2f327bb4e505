"""The example script draws its figure from the report of the two test runs."""

import os
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "coordination_vs_density.py"


def test_coordination_example_writes_a_figure(report_path, tmp_path):
    out = tmp_path / "coordination.png"
    subprocess.run([sys.executable, str(EXAMPLE), str(report_path.parent), "--out", str(out)],
                   check=True, env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True)
    assert out.read_bytes().startswith(b"\x89PNG")
