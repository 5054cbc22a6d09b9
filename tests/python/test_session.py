# gaitproof.Session (docs/python.md §2): loading, the box, scenarios built with keyword
# arguments, validation, runs, the frames' columns and dtypes, and bad input.
import numpy as np
import pandas as pd
import pytest

import gaitproof as gp


def test_load_box_and_empty_scenario(smoke):
    s = gp.Session.load(smoke, threads=2)
    assert s.campaign_name == "smoke-lipm"
    box = s.box()
    assert list(box.columns) == ["fault", "channel", "optional", "push", "push_form", "key", "unit", "lo", "hi",
                                 "choices", "distribution"]
    assert box.dtypes["lo"] == np.float64 and box.dtypes["push"] == np.bool_
    push = box[box["push"]]
    assert (push["channel"] == "push.com").all()
    assert (push["lo"] <= push["hi"]).all()
    sc = s.empty_scenario()
    assert len(sc.faults) == box["fault"].nunique()
    assert sc.faults[0].pushes == [] and sc.faults[0].channel == "push.com"


def test_push_keywords_and_timings(smoke):
    s = gp.Session.load(smoke, threads=2)
    timings = [gp.Push(force=(0, 8, 0), pulse_s=0.05, phase=0.5),
               gp.Push(force=(0, -8, 0), pulse_s=0.05, t_s=2.0, profile="half_sine"),
               gp.Push(force=(4, 0, 0), pulse_s=0.05, step=5, phase=0.25),
               gp.Push(force=(0, 6, 0), pulse_s=0.05)]
    scenarios = [s.scenario(p) for p in timings]
    frame = s.run(scenarios)
    assert list(frame["index"]) == [0, 1, 2, 3]
    starts = [p[0]["t_s"] if p else None for p in frame["pushes"]]
    assert starts[1] == pytest.approx(2.0)
    assert frame["pushes"][0][0]["phase"] == pytest.approx(0.5, abs=0.02)
    assert frame["pushes"][2][0]["step"] == 5
    assert frame["pushes"][1][0]["profile"] == "half_sine"
    assert frame["pushes"][0][0]["force_N"] == [0.0, 8.0, 0.0]
    # The scenario a chosen episode ran is in its row, in the export's layout.
    assert frame["scenario"][1]["faults"][0]["pushes"][0]["start"] == {"at_s": 2.0}
    assert frame["origin"][0] == {"kind": "python"}


def test_frame_columns_and_dtypes(smoke):
    s = gp.Session.load(smoke, threads=2)
    frame = s.run_sampled([0, 1, 2])
    head = ["index", "seed", "fell", "t_fall_s", "fall_reason", "status", "steps", "sim_time_s", "terminated_early",
            "figures.mean_step_time_s", "figures.com_displacement_W_m[0]", "figures.com_displacement_W_m[1]",
            "figures.mean_speed_mps", "figures.heading_change_rad", "figures.integrator_steps",
            "figures.rhs_evaluations", "figures.error"]
    assert list(frame.columns[:len(head)]) == head
    assert list(frame.columns[-2:]) == ["pushes", "faults"]
    d = frame.dtypes
    assert d["index"] == np.int64 and d["steps"] == np.int64 and d["seed"] == np.uint64
    assert d["fell"] == np.bool_ and d["terminated_early"] == np.bool_
    assert d["t_fall_s"] == np.float64 and d["sim_time_s"] == np.float64
    assert str(d["figures.integrator_steps"]) == "Int64"
    assert d["status"] == object and d["fall_reason"] == object
    for rid in ("FALL-01", "ZMP-01"):
        assert d[f"{rid}.passed"] == np.bool_
        assert d[f"{rid}.worst_margin"] == np.float64
        assert d[f"{rid}.n_samples"] == np.int64
        assert d[f"{rid}.unit"] == object
    assert (frame["FALL-01.passed"] == ~frame["fell"]).all()
    assert "origin" not in frame.columns  # sampled rows carry no origin, as in the export


def test_same_scenarios_same_rows_for_any_thread_count(smoke):
    one = gp.Session.load(smoke, threads=1)
    two = gp.Session.load(smoke, threads=2)
    sc = [one.scenario(gp.Push(force=(0, f, 0), pulse_s=0.05, phase=0.5)) for f in (-9, -3, 3, 9)]
    a, b = one.run(sc, batch=3), two.run(sc)
    pd.testing.assert_frame_equal(a, b)
    assert len(one.last_batches) == 2 and len(two.last_batches) == 1


def test_run_into_a_database_then_read_it(tmp_path, smoke, gaitproof_exe):
    from conftest import assert_rows_match_export, export_lines
    s = gp.Session.load(smoke, threads=2)
    db = tmp_path / "chosen.db"
    first = s.run([s.scenario(gp.Push(force=(0, 9, 0), pulse_s=0.05, phase=0.5))], out=db)
    second = s.run([s.scenario(gp.Push(force=(0, -9, 0), pulse_s=0.05, phase=0.25)), s.empty_scenario()], out=db)
    assert list(first["index"]) == [0] and list(second["index"]) == [1, 2]
    both = pd.concat([first, second], ignore_index=True)
    assert_rows_match_export(both, export_lines(gaitproof_exe, db))
    pd.testing.assert_frame_equal(gp.read(db), both)


def test_bad_input_is_input_error_naming_the_field(tmp_path, smoke):
    assert issubclass(gp.InputError, ValueError)
    assert issubclass(gp.RuntimeFailure, RuntimeError) and issubclass(gp.InternalError, RuntimeError)
    with pytest.raises(gp.InputError, match="smoke_lipm.yaml.missing"):
        gp.Session.load(smoke + ".missing")
    with pytest.raises(gp.InputError, match="threads"):
        gp.Session.load(smoke, threads=0)
    s = gp.Session.load(smoke, threads=1)
    outside = s.scenario(gp.Push(force=(0, 1, 0), pulse_s=0.05, phase=1.5))
    with pytest.raises(gp.InputError, match=r"faults\[0\]\.pushes\[0\]"):
        s.validate(outside)
    # None runs when one is invalid.
    db = tmp_path / "none.db"
    with pytest.raises(gp.InputError, match="scenario 1"):
        s.run([s.empty_scenario(), outside], out=db)
    with pytest.raises(gp.InputError, match=r"force: expected three numbers"):
        s.validate(s.scenario(gp.Push(force=(0, 1), pulse_s=0.05, phase=0.5)))
    with pytest.raises(gp.InputError, match=r"pulse_s: expected a number"):
        s.validate(s.scenario(gp.Push(force=(0, 1, 0), pulse_s="long", phase=0.5)))
    with pytest.raises(gp.InputError, match="profile"):
        s.validate(s.scenario(gp.Push(force=(0, 1, 0), pulse_s=0.05, phase=0.5, profile="square")))
    with pytest.raises(gp.InputError, match="t_s alone"):
        s.validate(s.scenario(gp.Push(force=(0, 1, 0), pulse_s=0.05, phase=0.5, t_s=1.0)))
    with pytest.raises(gp.InputError, match="gaitproof.Scenario"):
        s.validate(42)
    with pytest.raises(gp.InputError, match="index -1"):
        s.run_sampled([-1])
    with pytest.raises(gp.InputError, match="unknown field"):
        s.empty_scenario().replace(seed=1)
    with pytest.raises(gp.InputError, match="batch"):
        s.run([s.empty_scenario()], batch=0)


def test_run_sampled_into_a_database_refuses_stored_indices(tmp_path, smoke):
    s = gp.Session.load(smoke, threads=2)
    db = tmp_path / "sampled.db"
    s.run_sampled([0, 1], out=db)
    with pytest.raises(gp.InputError, match="episode 1 is already stored"):
        s.run_sampled([1], out=db)
    with pytest.raises(gp.InputError, match="outside the campaign"):
        s.run_sampled([10**6], out=db)
    m = gp.manifest(db)
    assert m["kind"] == "sampled" and m["stored"] == 2 and not m["complete"]
