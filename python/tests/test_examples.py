# SPDX-License-Identifier: MIT
"""examples/python: each example runs and writes its figure."""
import os
import subprocess
import sys

import pytest

EXAMPLES = ["01_fit_friction_csv.py", "02_run_and_plot.py", "03_replay_estimator.py"]
FIGURES = ["fit.png", "trace.png", "replay.png"]


@pytest.mark.parametrize("name,figure", zip(EXAMPLES, FIGURES))
def test_example_runs(name, figure, source_dir, tmp_path):
    script = source_dir / "examples" / "python" / name
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)], capture_output=True, text=True,
                          env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / figure).stat().st_size > 1000
    assert "wrote" in done.stdout
