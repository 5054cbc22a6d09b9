#!/usr/bin/env python3
"""The Python binding's overhead per episode against the C++ API (docs/python.md §8).

Runs paper-protocol LIPM episodes with the closed-form integrator
(campaigns/paper_lipm.yaml with `lipm: {integrator: closed_form}`) on one worker thread, in
batches of 64, two ways in the same process, interleaved:
  * C++ API: Session::RunSampled / Session::Run over the batches, timed in C++ (the outcomes
    stay C++ structs);
  * Python: session.run_sampled(...) / session.run(...), which return a pandas.DataFrame of
    every export field (timed with time.perf_counter around the call).
For chosen scenarios, the scenarios are the sampled episodes' own (read back from a first
run), so both paths run the same episodes. Prints the median CPU time of the process (all its threads) per
episode of each and the overhead (Python / C++ − 1), per repetition and overall; CPU time,
because wall time on a shared machine varies more than the overhead measured.

    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_overhead.py [--episodes N] [--repetitions R]
"""
import argparse
import pathlib
import statistics
import sys
import tempfile
import time

import gaitproof as gp
from gaitproof import _gaitproof as core

ROOT = pathlib.Path(__file__).resolve().parents[2]


def closed_form_campaign(folder: pathlib.Path) -> str:
    """paper_lipm.yaml with the closed-form integrator, its relative paths made absolute."""
    text = (ROOT / "campaigns" / "paper_lipm.yaml").read_text()
    text = text.replace("../spec/", str(ROOT / "spec") + "/")
    text = text.replace("plant: lipm\n", "plant: lipm\nlipm: {integrator: closed_form}\n", 1)
    path = folder / "paper_lipm_closed_form.yaml"
    path.write_text(text)
    return str(path)


def scenarios_of(frame, session):
    """The scenario each sampled episode ran, as gaitproof.Scenario objects."""
    out = []
    for pushes in frame["pushes"]:
        sc = session.empty_scenario()
        sc.faults[0].pushes = [gp.Push(force=tuple(p["force_N"]), pulse_s=p["duration_s"], t_s=p["t_s"])
                               for p in pushes]
        out.append(sc)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=640)
    ap.add_argument("--repetitions", type=int, default=7)
    ap.add_argument("--batch", type=int, default=64)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        campaign = closed_form_campaign(pathlib.Path(tmp))
        session = gp.Session.load(campaign, threads=1)
        api = session._core  # the C++ API session the Python calls go through
        indices = list(range(a.episodes))
        scenarios = scenarios_of(session.run_sampled(indices[:a.batch]), session)
        scenarios = (scenarios * (a.episodes // len(scenarios) + 1))[:a.episodes]
        rows = {"sampled": ([], []), "chosen": ([], [])}
        for rep in range(a.repetitions):
            for kind in ("sampled", "chosen"):
                cpp_times, py_times = rows[kind]
                if kind == "sampled":
                    t_cpp, c_cpp, n = core._time_api_run_sampled(api, indices, a.batch)
                    t0, c0 = time.perf_counter(), time.process_time()
                    frame = session.run_sampled(indices, batch=a.batch)
                else:
                    t_cpp, c_cpp, n = core._time_api_run(api, scenarios, a.batch)
                    t0, c0 = time.perf_counter(), time.process_time()
                    frame = session.run(scenarios, batch=a.batch)
                t_py, c_py = time.perf_counter() - t0, time.process_time() - c0
                assert n == len(frame) == a.episodes
                cpp_times.append(c_cpp / n)
                py_times.append(c_py / n)
                print(f"repetition {rep}, {kind}: CPU C++ API {1e3 * c_cpp / n:.4f} ms/episode, Python "
                      f"{1e3 * c_py / n:.4f} ms/episode, overhead {100 * (c_py / c_cpp - 1):+.2f} % "
                      f"(wall {1e3 * t_cpp / n:.4f} / {1e3 * t_py / n:.4f} ms)", flush=True)
        for kind, (cpp_times, py_times) in rows.items():
            c, p = statistics.median(cpp_times), statistics.median(py_times)
            per_rep = [100 * (y / x - 1) for x, y in zip(cpp_times, py_times)]
            print(f"{kind}: median CPU time C++ API {1e3 * c:.4f} ms/episode, Python {1e3 * p:.4f} ms/episode, "
                  f"overhead {100 * (p / c - 1):+.2f} % (per repetition {min(per_rep):+.2f} .. {max(per_rep):+.2f} %, "
                  f"{a.repetitions} repetitions of {a.episodes} episodes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
