# SPDX-License-Identifier: MIT
# Typing stubs for frictionlab (the API of __init__.py; units in the docstrings there).
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import friction as friction, identify as identify, rt as rt

__version__: str
_Overrides = Union[None, Mapping[str, Any], Sequence[str]]

class InvalidParameter(ValueError):
    """Bad input: the message is the command line's (key, value, what is allowed, where)."""

class Diverged(RuntimeError):
    """A run that stopped (raised by run(check=True)): time, signal and value in the message."""

class Scenario:
    """A loaded, validated scenario."""
    @property
    def source(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    @property
    def metric_names(self) -> List[str]: ...

class RunResult:
    scenario: Scenario
    @property
    def ok(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def failure_time(self) -> float:
        """[s], NaN when ok."""
    @property
    def samples(self) -> int: ...
    @property
    def metrics(self) -> Dict[str, float]:
        """summary.json's metrics (NaN where it has null)."""
    @property
    def metric_units(self) -> Dict[str, str]: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...
    @property
    def trace(self) -> Dict[str, npt.NDArray[np.float64]]:
        """Read-only views of the recorder's columns (no copy); units in .units."""
    @property
    def units(self) -> Dict[str, str]: ...
    @property
    def record(self) -> Dict[str, Any]: ...
    def write_csv(self, path: Union[str, os.PathLike[str]]) -> None: ...

def load(scenario: Union[str, os.PathLike[str]], set: _Overrides = ...) -> Scenario: ...
def run(scenario: Union[str, os.PathLike[str], Scenario], set: _Overrides = ..., check: bool = ...,
        keep_trace: bool = ...) -> RunResult: ...
def describe(kind: str) -> str: ...
def list() -> Dict[str, List[Tuple[str, str]]]: ...
def reproduce(studies: Optional[Sequence[str]] = ..., quick: bool = ..., jobs: int = ..., set: _Overrides = ...,
              out: Union[str, os.PathLike[str]] = ..., traces: bool = ..., quiet: bool = ...) -> int: ...
