#!/usr/bin/env python3
"""The pushes behind a falsification benchmark's falls, and the robustness the optimiser saw.

    scripts/falsifier_pushes.py OUT_DIR/*/results.db

For every falling episode: the push last applied before the fall (its occurrence, start, phase
of its step, support side, horizontal direction and magnitude, vertical component) and the time
from it to the fall. Then, over all episodes, how FALL-01's robustness is distributed: how many
distinct values, how many episodes sit on the levels the support criterion's unsupported time
makes (1 - k x period / flight_time_max), and the range of the rest.
"""
import collections, json, math, sqlite3, sys

REQ = "FALL-01"
falls, rob = [], []
for db in sys.argv[1:]:
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    for idx, params, fell, t_fall in con.execute("SELECT idx, params_json, fell, t_fall_s FROM episodes"):
        if not fell:
            continue
        pushes = [p for p in json.loads(params)["pushes"] if p["t_s"] < t_fall]
        k = len(pushes) - 1
        p = pushes[-1]
        fx, fy, fz = p["force_N"]
        falls.append((db, idx, k, p["t_s"], p["phase"], p["support"], math.degrees(math.atan2(fy, fx)) % 360,
                      math.hypot(fx, fy), fz, t_fall - p["t_s"]))
    rob += [m for (m,) in con.execute("SELECT worst_margin FROM verdicts WHERE requirement_id = ?", (REQ,))]
print("falls: database, row, last push before the fall: occurrence, start s, phase, support, direction deg, |F_xy| N, F_z N; fall after s")
for f in falls:
    print("  %s row %d: push %d at %.3f s, phase %.2f, %s support, %.0f deg, %.2f N, F_z %.2f N; falls %.2f s later" % f)
levels = collections.Counter(round(m, 6) for m in rob if m is not None)
print(f"{REQ} robustness over {len(rob)} episodes: {len(levels)} distinct values")
for lv in (0.84, 0.68, 0.52):
    print(f"  at {lv} (the support criterion: {round((1 - lv) * 0.05 / 0.008)} control periods unsupported): {levels.get(lv, 0)}")
rest = [m for m in rob if m is not None and m >= 0 and all(abs(m - lv) > 1e-6 for lv in (0.84, 0.68, 0.52))]
if rest:
    rest.sort()
    print(f"  the others that stand: {len(rest)}, from {rest[0]:.3f} to {rest[-1]:.3f}, median {rest[len(rest) // 2]:.3f}")
print(f"  violated (falls): {sum(1 for m in rob if m is not None and m < 0)}")
