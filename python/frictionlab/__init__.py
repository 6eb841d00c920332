# SPDX-License-Identifier: MIT
"""frictionlab: friction identification, estimation, compensation and contouring control.

The same C++ code as the ``frictionlab`` command line, with the same validation and numbers:

- :func:`run` one scenario (a built-in name or a YAML path) with ``set`` overrides (the keys of
  ``--set``); the result's ``metrics`` are those of ``summary.json``, its ``trace`` read-only
  numpy views of the recorder's memory (SI units, see ``units``).
- :func:`load`, :func:`describe`, :func:`list`, :func:`reproduce`: the command line's verbs.
- :mod:`frictionlab.friction`, :mod:`frictionlab.identify`, :mod:`frictionlab.rt`.

Errors: bad input raises :class:`InvalidParameter` (a ``ValueError``) with the command line's
message; a run that diverges returns ``ok = False`` (or raises :class:`Diverged` with
``check=True``). Runs release the GIL.
"""
from __future__ import annotations

import math as _math
import os as _os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from . import _frictionlab as _core
from ._frictionlab import Diverged, InvalidParameter, describe

__version__ = _core.__version__
__all__ = ["run", "load", "describe", "list", "reproduce", "RunResult", "Scenario", "InvalidParameter",
           "Diverged", "friction", "identify", "rt"]

Scenario = _core.Scenario
_builtin_list = list


def _value_text(key: str, value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)  # shortest round trip; nan is refused by the loader, naming the key
    if isinstance(value, str):
        return value
    if isinstance(value, (_builtin_list, tuple)):
        return "[" + ", ".join(_value_text(key, v) for v in value) + "]"
    try:
        return _value_text(key, float(value))  # numpy scalars
    except (TypeError, ValueError):
        raise InvalidParameter(f"--set {key}: a value must be a number, bool, string or list, got "
                               f"{type(value).__name__}") from None


def _overrides(set: Union[None, Mapping[str, Any], Sequence[str]]) -> List[str]:
    """The ``--set a.b.c=value`` strings of a dict (or a list of such strings), in order."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        return [f"{k}={_value_text(k, v)}" for k, v in set.items()]
    return [str(s) for s in set]


class RunResult:
    """The result of one run.

    ok, message: whether the run finished, and why not (time, signal and value).
    metrics: {name: value} exactly as summary.json (NaN where summary.json has null).
    metric_units: {name: unit}.
    parameters: every parameter used (the "parameters" of summary.json).
    trace: {signal: numpy array}, read-only views of the recorder's memory (no copy), valid as
        long as any of them lives, also after this object is deleted.
    units: {signal: unit} (SI unless the name says otherwise).
    record: summary.json's content (without "version").
    """

    __slots__ = ("_run", "scenario")

    def __init__(self, run, scenario):
        self._run = run
        self.scenario = scenario

    ok = property(lambda self: self._run.ok)
    message = property(lambda self: self._run.message)
    failure_time = property(lambda self: self._run.failure_time, doc="[s], NaN when ok")
    samples = property(lambda self: self._run.samples)
    metrics = property(lambda self: self._run.metrics)
    metric_units = property(lambda self: self._run.metric_units)
    trace = property(lambda self: self._run.trace)
    units = property(lambda self: self._run.units)
    record = property(lambda self: self._run.record)

    @property
    def parameters(self) -> Dict[str, Any]:
        return self.scenario.parameters

    def write_csv(self, path: Union[str, "_os.PathLike[str]"]) -> None:
        """Writes the trace as the command line's trace.csv."""
        self._run.write_csv(_os.fspath(path))

    def __repr__(self) -> str:
        state = "ok" if self.ok else f"failed: {self.message}"
        return f"<frictionlab.RunResult {self.scenario.source} ({self.scenario.kind}) {state}, {self.samples} samples>"


def load(scenario: Union[str, "_os.PathLike[str]"], set=None) -> Scenario:
    """Loads and validates a scenario (built-in name or YAML path) with overrides; raises
    InvalidParameter with file:line, key, value and what is allowed."""
    return _core._load(_os.fspath(scenario), _overrides(set))


def run(scenario: Union[str, "_os.PathLike[str]", Scenario], set=None, check: bool = False,
        keep_trace: bool = True) -> RunResult:
    """Runs one scenario (as ``frictionlab run SCENARIO --set k=v ...``), the GIL released.

    With ``check=True`` a failed run raises Diverged with its message instead of returning
    ``ok = False``."""
    s = scenario if isinstance(scenario, Scenario) else load(scenario, set)
    if isinstance(scenario, Scenario) and set:
        raise InvalidParameter("run: pass set= to load(), not with an already loaded Scenario")
    result = RunResult(s._run(keep_trace), s)
    if check and not result.ok:
        raise Diverged(result.message)
    return result


def list() -> Dict[str, List[tuple]]:  # noqa: A001 (the command line's verb)
    """What is registered: {"studies": [(name, summary)], "scenarios": [(name, description)],
    "kinds": [(name, description)]}, as ``frictionlab list``."""
    return {"studies": _core._studies(), "scenarios": _core._builtin_scenarios(), "kinds": _core._kinds()}


def reproduce(studies: Optional[Sequence[str]] = None, quick: bool = False, jobs: int = 1, set=None,
              out: Union[str, "_os.PathLike[str]"] = "out/reproduce", traces: bool = False,
              quiet: bool = True) -> int:
    """Reproduces studies (all when None) into ``out`` as ``frictionlab reproduce``; returns 0 when
    every case ran, 1 when any failed. Raises InvalidParameter on bad input before anything runs."""
    if isinstance(studies, str):
        studies = [studies]
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        raise InvalidParameter(f"jobs must be an integer, got {jobs!r}")
    return _core._reproduce(_builtin_list(studies or []), bool(quick), jobs, _overrides(set), _os.fspath(out),
                            bool(traces), bool(quiet))


from . import friction, identify, rt  # noqa: E402  (submodules use the names above)
