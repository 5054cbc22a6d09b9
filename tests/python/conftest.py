# Fixtures of the Python module's tests (docs/python.md §6): where the sources and the
# gaitproof command are, as ctest passes them (tests/python/CMakeLists.txt).
import json
import math
import os
import pathlib
import subprocess

import pandas as pd
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GAITPROOF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def smoke():
    return str(SOURCE_DIR / "campaigns" / "smoke_lipm.yaml")


@pytest.fixture(scope="session")
def gaitproof_exe():
    exe = os.environ.get("GAITPROOF_EXE")
    if not exe:
        pytest.fail("GAITPROOF_EXE is not set (ctest sets it to the gaitproof command)")
    return exe


def export_lines(exe, db):
    """`gaitproof export DB`, one dict per line."""
    out = subprocess.run([exe, "export", str(db)], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines()]


def flatten(line):
    """An export line as the columns docs/python.md §3 gives it, written out from the JSON."""
    out = {k: line[k] for k in ("index", "seed", "fell", "t_fall_s", "fall_reason", "status", "steps",
                                "sim_time_s", "terminated_early")}
    fig = line["figures"]
    for k in ("mean_step_time_s", "mean_speed_mps", "heading_change_rad", "integrator_steps", "rhs_evaluations",
              "error"):
        out["figures." + k] = fig.get(k)
    cd = fig.get("com_displacement_W_m", [None, None])
    out["figures.com_displacement_W_m[0]"], out["figures.com_displacement_W_m[1]"] = cd
    for v in line["verdicts"]:
        for k, x in v.items():
            if k != "id":
                out[f"{v['id']}.{k}"] = x
    params = line["params"]
    out["pushes"] = params.get("pushes")
    out["faults"] = params.get("faults")
    if "sweep" in params:
        out["sweep"] = params["sweep"]
    if "origin" in line:
        out["origin"] = line["origin"]
        out["scenario"] = line["scenario"]
    return out


def is_null(x):
    if x is None or x is pd.NA:
        return True
    return isinstance(x, float) and math.isnan(x)


def same(a, b):
    """Equal values, a null being None, NaN or NA on either side; numbers compared exactly."""
    if is_null(a) or is_null(b):
        return is_null(a) and is_null(b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    return a == b


def assert_rows_match_export(frame, lines):
    """Every row of `frame` equals the export line of the same position, field by field."""
    assert len(frame) == len(lines)
    for pos, line in enumerate(lines):
        flat = flatten(line)
        assert set(frame.columns) == set(flat), f"row {pos}: columns differ: {set(frame.columns) ^ set(flat)}"
        row = frame.iloc[pos]
        for name, want in flat.items():
            got = row[name]
            if hasattr(got, "item"):
                got = got.item()
            assert same(got, want), f"episode {line['index']}: field {name}: frame {got!r}, export {want!r}"
