#!/usr/bin/env python3
"""Deviation of pushed episodes from the planned (undisturbed) path, per axis.

An exploratory measurement, not part of the test suite. For each given results database it
replays surviving episodes with their traces, replays the same campaign's undisturbed
reference (a campaign file with no faults, one episode), and reports the RMS over t >= FROM_S
of the COM's deviation from the reference in the world frame: sagittal (x, along the walking
direction) and lateral (y).

  scripts/path_deviation.py GAITPROOF REFERENCE_CAMPAIGN.yaml RESULTS.db [--episodes N] [--from-s 4.8]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


def read_trace(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(float(r["t"]), float(r["com_x_W"]), float(r["com_y_W"])) for r in rows]


def replay(exe, db, index, out_csv):
    subprocess.run([exe, "replay", db, "--episode", str(index), "--trace", out_csv],
                   check=True, stdout=subprocess.DEVNULL)
    return read_trace(out_csv)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("exe")
    ap.add_argument("reference_campaign")
    ap.add_argument("db")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--from-s", type=float, default=4.8)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="gaitproof_path_")
    subprocess.run([a.exe, "run", a.reference_campaign, "--out", os.path.join(work, "ref"),
                    "--episodes", "1", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    ref = replay(a.exe, os.path.join(work, "ref", "results.db"), 0, os.path.join(work, "ref.csv"))
    ref_at = {round(t, 6): (x, y) for t, x, y in ref}
    lines = subprocess.run([a.exe, "export", a.db], check=True, capture_output=True, text=True).stdout
    survivors = [json.loads(l)["index"] for l in lines.splitlines() if not json.loads(l)["fell"]]
    chosen = survivors[: a.episodes]
    sx = sy = 0.0
    n = 0
    per_episode = []
    for i in chosen:
        tr = replay(a.exe, a.db, i, os.path.join(work, f"e{i}.csv"))
        ex = ey = 0.0
        m = 0
        for t, x, y in tr:
            if t < a.from_s:
                continue
            r = ref_at.get(round(t, 6))
            if r is None:
                continue
            ex += (x - r[0]) ** 2
            ey += (y - r[1]) ** 2
            m += 1
        if m:
            per_episode.append((i, math.sqrt(ex / m), math.sqrt(ey / m)))
            sx += ex
            sy += ey
            n += m
    if not n:
        sys.exit("no samples")
    print(f"{a.db}: {len(per_episode)} surviving episodes, t >= {a.from_s} s, {n} samples")
    print(f"RMS deviation from the undisturbed path: sagittal {math.sqrt(sx / n):.4f} m, "
          f"lateral {math.sqrt(sy / n):.4f} m")
    lateral_larger = sum(1 for _, x, y in per_episode if y > x)
    print(f"episodes with lateral RMS > sagittal RMS: {lateral_larger} of {len(per_episode)}")


if __name__ == "__main__":
    main()
