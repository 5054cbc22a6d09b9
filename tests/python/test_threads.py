# The GIL is released while episodes run (two Python threads run episodes at the same time),
# and Ctrl-C stops a run between batches with the finished batches stored (docs/python.md §5).
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import gaitproof as gp


def test_two_python_threads_run_episodes_at_the_same_time(smoke):
    a, b = gp.Session.load(smoke, threads=1), gp.Session.load(smoke, threads=1)
    scenarios = [a.scenario(gp.Push(force=(0, 3, 0), pulse_s=0.05, phase=0.5))] * 8
    b_starting = threading.Event()
    errors = []

    def wait_for_b(done, total):
        # After A's first batch, A's next one starts only once B is about to start its run.
        if done == 2 and not b_starting.wait(60):
            errors.append("B did not start")

    def run_a():
        try:
            a.run(scenarios, batch=2, progress=wait_for_b)
        except Exception as e:  # reported below
            errors.append(repr(e))

    def run_b():
        try:
            b_starting.set()
            b.run(scenarios, batch=8)
        except Exception as e:
            errors.append(repr(e))

    ta = threading.Thread(target=run_a)
    ta.start()
    tb = threading.Thread(target=run_b)
    tb.start()
    ta.join()
    tb.join()
    assert not errors
    # The intervals in which the batches ran without the GIL: B's single batch overlaps one of A's.
    (b0, b1), = b.last_batches
    assert any(a0 < b1 and b0 < a1 for a0, a1 in a.last_batches[1:]), (a.last_batches, b.last_batches)


def test_ctrl_c_stops_between_batches_and_keeps_what_finished(tmp_path, smoke):
    s = gp.Session.load(smoke, threads=2)
    db = tmp_path / "interrupted.db"
    seen = []

    def interrupt(done, total):
        seen.append(done)
        if done == 4:
            signal.raise_signal(signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        s.run([s.empty_scenario()] * 12, out=db, batch=4, progress=interrupt)
    assert seen == [4]
    assert gp.manifest(db)["stored"] == 4
    assert list(gp.read(db)["index"]) == [0, 1, 2, 3]


def test_sigint_from_outside_stops_a_sampled_run(tmp_path, smoke):
    db = tmp_path / "sampled.db"
    ready = tmp_path / "first-batch-done"
    script = textwrap.dedent(f"""
        import os, pathlib, time, gaitproof as gp
        s = gp.Session.load({smoke!r}, threads=1)
        def progress(done, total):
            if done == 2:
                pathlib.Path({str(ready)!r}).write_text("x")
                while True:  # the parent's SIGINT arrives here, between batches
                    time.sleep(0.01)
        try:
            s.run_sampled(range(10), out={str(db)!r}, batch=2, progress=progress)
        except KeyboardInterrupt:
            raise SystemExit(130)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], env=os.environ.copy())
    try:
        while proc.poll() is None and not ready.exists():
            time.sleep(0.02)
        assert ready.exists(), "the child ended before its first batch finished"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=120) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
    frame = gp.read(db)
    assert list(frame["index"]) == [0, 1]
