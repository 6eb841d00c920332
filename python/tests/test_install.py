# SPDX-License-Identifier: MIT
"""The documented install route: a --system-site-packages venv and cmake --install --component python."""
import os
import pathlib
import shutil
import subprocess

import pytest


def test_install_into_a_venv(tmp_path):
    build = os.environ.get("FRICTIONLAB_BUILD_DIR")
    if not build:
        pytest.fail("FRICTIONLAB_BUILD_DIR must name the build tree")
    cmake = shutil.which("cmake")
    assert cmake, "cmake not on PATH"
    venv = tmp_path / ".venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True)
    done = subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(venv)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # only the venv's site-packages
    code = ("import frictionlab, numpy; r = frictionlab.run('mass_lugre_pid', set={'loop.duration': 0.1});"
            "print(frictionlab.__file__); print(r.ok, len(r.trace['t']))")
    done = subprocess.run([str(venv / "bin" / "python"), "-c", code], capture_output=True, text=True, env=env,
                          cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    where, result = done.stdout.splitlines()
    assert pathlib.Path(where).resolve().is_relative_to(venv.resolve())
    assert result == "True 101"
    assert (pathlib.Path(where).parent / "__init__.pyi").exists()
