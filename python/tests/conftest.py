# SPDX-License-Identifier: MIT
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def cli():
    """The command line built beside the module (ctest passes its path)."""
    path = os.environ.get("FRICTIONLAB_CLI")
    if not path or not pathlib.Path(path).exists():
        pytest.fail("FRICTIONLAB_CLI must name the built frictionlab executable")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("FRICTIONLAB_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
