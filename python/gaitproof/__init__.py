"""gaitproof from Python: load a campaign, run chosen or sampled episodes, read results
databases, replay episodes and check formulas, with results as pandas data frames.

    import gaitproof as gp
    s = gp.Session.load("campaigns/paper_lipm.yaml")
    sc = s.empty_scenario().with_pushes(gp.Push(force=(0, 8, 0), pulse_s=0.05, phase=0.5))
    frame = s.run([sc])              # one row per episode, the fields of `gaitproof export`
    frame.loc[0, "FALL-01.passed"]

docs/python.md describes every function and the frames' columns.
"""
from __future__ import annotations

import copy
import json
import os
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable, List, Optional, Sequence, Tuple

import numpy as np
import pandas as pd

from . import _gaitproof as _core

InputError = _core.InputError
"""Bad input (a campaign file, a scenario, a database, a formula): nothing ran. A ValueError;
the message names the file or the field."""
RuntimeFailure = _core.RuntimeFailure
"""A failure while running (an I/O error, a broken invariant). A RuntimeError."""
InternalError = _core.InternalError
"""Any other error of the C++ side, with its message. A RuntimeError."""


class ReplayMismatch(RuntimeError):
    """A replayed episode did not reproduce its database row."""


__all__ = ["Session", "Scenario", "Fault", "Push", "InputError", "RuntimeFailure", "InternalError",
           "ReplayMismatch", "read", "manifest", "replay", "stl_check", "pushes", "Robustness"]


@dataclass
class Push:
    """One push of a push fault. Its start: `phase` alone (at phase * T_nominal after the
    exchange that began the step in which the fault's trigger fired), `t_s` (at that time),
    `step` with `phase` (in step `step`), or none of them (at the trigger's firing)."""
    force: Sequence[float]
    pulse_s: float
    phase: Optional[float] = None
    t_s: Optional[float] = None
    step: Optional[int] = None
    profile: str = "rect"  # or "half_sine"


@dataclass
class Fault:
    """What one fault of the campaign draws in an episode."""
    present: bool = True
    value: List[float] = field(default_factory=list)
    pushes: List[Push] = field(default_factory=list)
    channel: str = ""  # informational: the campaign's channel for this fault


@dataclass
class Scenario:
    """Everything an episode draws: one Fault per fault of the campaign, in order, and the key
    of its process noise."""
    faults: List[Fault]
    noise_seed: int = 0
    noise_index: int = 0

    def with_pushes(self, *pushes: Push, fault: Optional[int] = None) -> "Scenario":
        """A copy with `pushes` as the pushes of fault `fault` (default: the first push fault)."""
        out = copy.deepcopy(self)
        if fault is None:
            fault = next((i for i, f in enumerate(out.faults) if f.channel.startswith("push.")), None)
            if fault is None:
                raise InputError("with_pushes: the campaign has no push fault")
        if not 0 <= fault < len(out.faults):
            raise InputError(f"with_pushes: fault {fault} is outside [0, {len(out.faults)})")
        out.faults[fault].pushes = list(pushes)
        return out

    def replace(self, **changes) -> "Scenario":
        """A copy with the given fields changed (noise_seed, noise_index, faults)."""
        out = copy.deepcopy(self)
        for k, v in changes.items():
            if not hasattr(out, k):
                raise InputError(f"Scenario.replace: unknown field '{k}' (expected faults, noise_seed, noise_index)")
            setattr(out, k, v)
        return out


# ---- frames ----

_INT_COLUMNS = ("index", "steps")
_NULLABLE_INT_COLUMNS = ("figures.integrator_steps", "figures.rhs_evaluations")
_FLOAT_COLUMNS = ("t_fall_s", "sim_time_s", "figures.mean_step_time_s", "figures.com_displacement_W_m[0]",
                  "figures.com_displacement_W_m[1]", "figures.mean_speed_mps", "figures.heading_change_rad")
_VERDICT_FLOATS = ("worst_margin", "t_worst_s", "first_violation_s", "violation_duration_s",
                   "undefined_duration_s", "char_scale")


def _typed(name: str, values: list):
    """A column's values (a list from the compiled module, None where a row has none) as the
    array of its fixed dtype; a column of no fixed dtype stays a list, its dtype inferred."""
    kind = name.rsplit(".", 1)[-1] if "." in name and not name.startswith("figures.") else None
    if name in _INT_COLUMNS or kind == "n_samples":
        return pd.array(values, dtype="Int64") if None in values else np.array(values, dtype="int64")
    if name == "seed":
        return np.array(values, dtype="uint64")
    if name in _NULLABLE_INT_COLUMNS:
        return pd.array(values, dtype="Int64")
    if name in _FLOAT_COLUMNS or kind in _VERDICT_FLOATS:
        return np.array(values, dtype="float64")
    if name in ("fell", "terminated_early") or kind == "passed":
        return pd.array(values, dtype="boolean") if None in values else np.array(values, dtype="bool")
    return values


def _frame(columns: dict) -> pd.DataFrame:
    """The data frame of the columns the compiled module returns, with fixed dtypes (each column
    converted once, then one frame built: no column is set on a frame)."""
    if not columns:
        return pd.DataFrame()
    return pd.DataFrame({name: _typed(name, values) for name, values in columns.items()})


def _concat(parts: List[dict]) -> pd.DataFrame:
    """One frame of the batches' columns (joined as lists first: one frame built, not one per
    batch); a column some batch lacks holds None in its rows."""
    parts = [p for p in parts if p]
    if not parts:
        return pd.DataFrame()
    if len(parts) == 1:
        return _frame(parts[0])
    names, rows = [], 0
    joined = {}
    for part in parts:
        n = len(next(iter(part.values())))
        for name, values in part.items():
            if name not in joined:
                joined[name] = [None] * rows
                names.append(name)
            joined[name].extend(values)
        rows += n
        for name in names:
            if len(joined[name]) < rows:
                joined[name].extend([None] * (rows - len(joined[name])))
    return _frame({name: joined[name] for name in names})


class Session:
    """One campaign, loaded once, whose episodes run on a pool of worker threads (one plant
    each). Call a session from one Python thread at a time; two sessions run in parallel from
    two threads (the GIL is released while episodes run)."""

    def __init__(self, core, path: str, threads: int, label: str):
        self._core = core
        self._path = path
        self._threads = threads
        self._label = label
        self._stores = {}  # out path -> the compiled session writing to it
        self._box = None
        #: The steady-clock intervals (start, end) [s] in which the last run's batches ran
        #: without the GIL.
        self.last_batches: List[Tuple[float, float]] = []

    @classmethod
    def load(cls, path, threads: Optional[int] = None, label: str = "python") -> "Session":
        """Loads and validates a campaign file (InputError naming the file and the key).
        `threads`: worker threads, None for all cores. `label`: the kind recorded in the
        databases run() writes."""
        if threads is not None and (not isinstance(threads, int) or threads < 1):
            raise InputError(f"Session.load: threads: expected a whole number >= 1 or None, got {threads!r}")
        path = os.fspath(path)
        core = _core.Session(path, threads or 0, "", label)
        return cls(core, path, threads or 0, label)

    @property
    def campaign_name(self) -> str:
        return self._core.campaign_name

    def box(self) -> pd.DataFrame:
        """The search box: one row per value a scenario sets, with the support of the campaign's
        distribution for it ([lo, hi], or choices)."""
        rows = self._core.box()
        frame = pd.DataFrame(rows, columns=["fault", "channel", "optional", "push", "push_form", "key", "unit",
                                            "lo", "hi", "choices", "distribution"])
        return frame.astype({"fault": "int64", "optional": "bool", "push": "bool", "lo": "float64", "hi": "float64"})

    def empty_scenario(self) -> Scenario:
        """Every fault of probability > 0 present, channel faults at the midpoint of their box,
        no push: a template to fill."""
        if self._box is None:
            self._box = self.box()
        channels = {int(r.fault): r.channel for r in self._box.itertuples()}
        seed, index, faults = self._core.empty_scenario()
        return Scenario([Fault(present, list(value), [], channels.get(i, "")) for i, (present, value) in enumerate(faults)],
                        seed, index)

    def scenario(self, *pushes: Push, fault: Optional[int] = None, **changes) -> Scenario:
        """The empty scenario with `pushes` on fault `fault` (default: the first push fault) and
        the given fields changed (noise_seed, noise_index)."""
        sc = self.empty_scenario()
        if pushes:
            sc = sc.with_pushes(*pushes, fault=fault)
        return sc.replace(**changes) if changes else sc

    def validate(self, scenario: Scenario) -> None:
        """Refuses (InputError naming the field) a scenario the campaign cannot run."""
        self._core.validate(scenario)

    def _batch_size(self, batch: Optional[int]) -> int:
        if batch is not None:
            if not isinstance(batch, int) or batch < 1:
                raise InputError(f"batch: expected a whole number >= 1, got {batch!r}")
            return batch
        return max(64, 16 * (self._threads or os.cpu_count() or 1))

    def _run_batches(self, items: list, run_one: Callable, batch: Optional[int], progress) -> pd.DataFrame:
        size = self._batch_size(batch)
        parts, self.last_batches = [], []
        for start in range(0, len(items), size):
            columns, interval = run_one(items[start:start + size], start)
            parts.append(columns)
            self.last_batches.append(tuple(interval))
            if progress is not None:
                progress(min(start + size, len(items)), len(items))
        return _concat(parts)

    def _store(self, out) -> "_core.Session":
        out = os.fspath(out)
        if out not in self._stores:
            self._stores[out] = _core.Session(self._path, self._threads, out, self._label)
        return self._stores[out]

    def run(self, scenarios: Iterable[Scenario], out=None, batch: Optional[int] = None,
            progress: Optional[Callable[[int, int], None]] = None) -> pd.DataFrame:
        """Runs the scenarios (all validated first: none runs if one is invalid) and returns one
        row per episode, in the order given. With `out`, every episode is also written to that
        results database of chosen episodes (created; later runs of this session with the same
        `out` add rows after it). Episodes run in batches of `batch`; between batches
        `progress(done, total)` is called and Ctrl-C stops the run (KeyboardInterrupt), the
        finished batches stored."""
        prepared = self._core.prepare(scenarios)  # every scenario converted and validated once
        core = self._core if out is None else self._store(out)
        offset = 0 if out is None else None

        def run_one(part, start):
            return core.run_prepared(prepared, start, start + len(part), start if offset is not None else 0)

        return self._run_batches(range(len(prepared)), run_one, batch, progress)

    def run_sampled(self, indices: Iterable[int], out=None, batch: Optional[int] = None,
                    progress: Optional[Callable[[int, int], None]] = None) -> pd.DataFrame:
        """Runs the campaign's sampled episodes by index, as `gaitproof run` would, one row per
        index in the order given. With `out`, they are also written to that results database of
        the campaign's sampled run (created when absent; it must not hold these indices).
        Batches, progress and Ctrl-C as run()."""
        indices = [int(i) for i in indices]
        for i in indices:
            if i < 0:
                raise InputError(f"run_sampled: episode index {i}: expected >= 0")
        db = "" if out is None else os.fspath(out)
        return self._run_batches(indices, lambda part, start: self._core.run_sampled(part, db), batch, progress)


def read(db) -> pd.DataFrame:
    """A results database's episodes, by index: one row per episode, the columns of run()."""
    return _frame(_core._columns_of_db(os.fspath(db)))


def manifest(db) -> dict:
    """A results database's manifest: campaign name, config hash, code version, creation time,
    episode count, seed, kind, whether complete, rows stored, the resolved campaign and the
    build's provenance (as dicts)."""
    m = _core._manifest(os.fspath(db))
    m["campaign"] = json.loads(m.pop("campaign_json"))
    m["provenance"] = json.loads(m.pop("provenance_json"))
    return m


def _trace_frame(columns, values) -> pd.DataFrame:
    return pd.DataFrame({c: np.asarray(v, dtype="float64") for c, v in zip(columns, values)}, columns=list(columns))


def replay(db, episode: int, check: bool = True) -> pd.DataFrame:
    """Re-runs one episode of a results database and returns its per-tick trace (the columns of
    `gaitproof replay --trace`, docs/commands.md). `frame.attrs` holds "reproduces" and the
    stored and replayed episodes' rows; with `check`, an episode that does not reproduce its
    row raises ReplayMismatch."""
    columns, values, reproduces, stored, replayed = _core._replay(os.fspath(db), int(episode))
    if check and not reproduces:
        raise ReplayMismatch(f"{os.fspath(db)}: episode {episode} does NOT reproduce its database row")
    frame = _trace_frame(columns, values)
    frame.attrs["reproduces"] = reproduces
    frame.attrs["stored"] = _frame(stored).iloc[0].to_dict()
    frame.attrs["replayed"] = _frame(replayed).iloc[0].to_dict()
    return frame


@dataclass
class Robustness:
    """A formula's robustness over a trace (as `gaitproof stl check`)."""
    formula: str
    robustness: float  # the worst margin over an outermost always's body, else at the first sample
    passed: bool
    unit: str
    t_worst_s: Optional[float]
    first_violation_s: Optional[float]
    violation_duration_s: float
    undefined_duration_s: float
    over_always_body: bool
    time_column: str
    period_s: float
    samples: int
    series: pd.Series  # the verdict formula's robustness at every sample, indexed by time


def stl_check(trace, formula: str) -> Robustness:
    """The robustness of `formula` (docs/requirements.md) over `trace`: a data frame (e.g.
    replay()'s) or the path of a trace CSV, with a time column time_s or t."""
    if isinstance(trace, pd.DataFrame):
        origin = "trace"
        columns = [str(c) for c in trace.columns]
        try:
            values = [trace[c].to_numpy(dtype="float64").tolist() for c in trace.columns]
        except (TypeError, ValueError) as e:
            raise InputError(f"trace: expected numeric columns ({e})") from None
    elif isinstance(trace, (str, os.PathLike)):
        origin = os.fspath(trace)
        columns, values = _core._read_trace(origin)
    else:
        raise InputError(f"stl_check: trace: expected a data frame or a CSV path, got {type(trace).__name__}")
    r = _core._stl_check(columns, values, formula, origin)
    time_values = values[columns.index(r["time_column"])]
    series = pd.Series(r.pop("series"), index=pd.Index(time_values, name=r["time_column"]), name="robustness")
    return Robustness(series=series, **r)


def pushes(frame: pd.DataFrame) -> pd.DataFrame:
    """The pushes of a frame of episodes, one row per applied push: index (the episode's), k
    (its order), fault, t_s, duration_s, force_x_N, force_y_N, force_z_N, impulse_Ns, support,
    phase, step, fell (the episode's)."""
    rows = []
    for index, fell, ps in zip(frame["index"], frame["fell"], frame["pushes"]):
        for k, p in enumerate(ps or []):
            fx, fy, fz = p["force_N"]
            rows.append((index, k, p["fault"], p["t_s"], p["duration_s"], fx, fy, fz, p["impulse_Ns"], p["support"],
                         p["phase"], p["step"], fell))
    return pd.DataFrame(rows, columns=["index", "k", "fault", "t_s", "duration_s", "force_x_N", "force_y_N",
                                       "force_z_N", "impulse_Ns", "support", "phase", "step", "fell"])
