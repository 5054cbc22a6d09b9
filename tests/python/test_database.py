# gaitproof.read, manifest, replay and stl_check (docs/python.md §4), and their bad input.
import subprocess

import numpy as np
import pandas as pd
import pytest

import gaitproof as gp

TRACE_HEAD = ["t", "lambda", "t_step", "T_nominal_remaining", "est_cx", "est_vx", "est_cy", "est_vy", "y_offset",
              "dT", "L_y", "x_offset", "L_x", "true_cx", "true_vx", "true_cy", "true_vy", "zmp_x", "zmp_y", "cp_x",
              "cp_y", "step_count", "foot_x_W", "foot_y_W", "foot_yaw_W", "com_x_W", "com_y_W", "zmp_x_W", "zmp_y_W",
              "cp_x_W", "cp_y_W", "push_x_N", "push_y_N", "push_z_N"]


@pytest.fixture(scope="module")
def run_db(tmp_path_factory, smoke, gaitproof_exe):
    out = tmp_path_factory.mktemp("run")
    subprocess.run([gaitproof_exe, "run", smoke, "--episodes", "6", "--out", str(out), "--quiet"], check=True,
                   capture_output=True)
    return out / "results.db"


def test_read_is_the_export(run_db, gaitproof_exe):
    from conftest import assert_rows_match_export, export_lines
    frame = gp.read(run_db)
    assert list(frame["index"]) == list(range(6))
    assert_rows_match_export(frame, export_lines(gaitproof_exe, run_db))


def test_manifest(run_db):
    m = gp.manifest(run_db)
    assert m["campaign_name"] == "smoke-lipm"
    assert m["kind"] == "sampled" and m["complete"] and m["stored"] == 6 and m["episodes"] == 6
    assert len(m["config_hash"]) == 64
    assert m["campaign"]["name"] == "smoke-lipm"
    assert isinstance(m["provenance"], dict) and m["code_version"]


def test_replay_trace_columns_and_stl_check(run_db, tmp_path, gaitproof_exe):
    trace = gp.replay(run_db, 2)
    assert trace.attrs["reproduces"]
    assert list(trace.columns[:len(TRACE_HEAD)]) == TRACE_HEAD
    requirements = [c for c in trace.columns if c.startswith("margin_")]
    assert "margin_FALL-01" in requirements and "zmp_margin" in trace.columns and "time_s" in trace.columns
    assert (trace.dtypes == np.float64).all()
    assert trace.attrs["stored"]["index"] == 2 and trace.attrs["replayed"]["steps"] == trace.attrs["stored"]["steps"]
    # The same trace as `gaitproof replay --trace` writes.
    csv = tmp_path / "trace.csv"
    subprocess.run([gaitproof_exe, "replay", str(run_db), "--episode", "2", "--trace", str(csv)], check=True,
                   capture_output=True)
    pd.testing.assert_frame_equal(pd.read_csv(csv, float_precision="round_trip").astype("float64"), trace,
                                  check_exact=True)
    # stl_check over the frame and over the CSV, as `gaitproof stl check` reports it.
    formula = "always (zmp_margin > -0.01)"
    a, b = gp.stl_check(trace, formula), gp.stl_check(str(csv), formula)
    assert a.robustness == b.robustness and a.passed == b.passed
    assert a.over_always_body and a.samples == len(trace) and a.unit == "m"
    assert a.robustness == pytest.approx(a.series.min())
    assert a.series.index.name == "time_s" and len(a.series) == len(trace)
    cli = subprocess.run([gaitproof_exe, "stl", "check", str(csv), "--formula", formula], capture_output=True, text=True)
    line = next(x for x in cli.stdout.splitlines() if x.startswith("robustness at the first sample"))
    assert float(line.split()[5]) == pytest.approx(a.robustness, rel=1e-8)
    assert (cli.returncode == 0) == a.passed


def test_bad_input(run_db, tmp_path):
    with pytest.raises(gp.InputError, match="missing.db"):
        gp.read(tmp_path / "missing.db")
    with pytest.raises(gp.InputError, match="missing.db"):
        gp.manifest(tmp_path / "missing.db")
    with pytest.raises(gp.InputError, match="outside"):
        gp.replay(run_db, 99)
    trace = pd.DataFrame({"t": [0.0, 0.1, 0.2], "x": [1.0, -1.0, 2.0]})
    with pytest.raises(gp.InputError, match="unknown signal 'y'"):
        gp.stl_check(trace, "always (y > 0)")
    with pytest.raises(gp.InputError, match="time column"):
        gp.stl_check(trace.rename(columns={"t": "u"}), "always (x > 0)")
    with pytest.raises(gp.InputError, match="numeric"):
        gp.stl_check(trace.assign(x=["a", "b", "c"]), "always (x > 0)")
    with pytest.raises(gp.InputError, match="nothing.csv"):
        gp.stl_check(str(tmp_path / "nothing.csv"), "always (x > 0)")
    with pytest.raises(gp.InputError, match="expected a data frame or a CSV path"):
        gp.stl_check(42, "always (x > 0)")
    r = gp.stl_check(trace, "always (x > 0)")
    assert r.robustness == -1.0 and not r.passed and r.first_violation_s == pytest.approx(0.1)
