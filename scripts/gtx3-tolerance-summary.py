#!/usr/bin/env python3
"""Distributions behind spec/requirements/walking_gtx3.yaml (docs/requirements.md §7).

Reads `gaitproof export` of each study database and prints, per campaign and requirement, the
episodes' worst margins (min, 5th percentile, median, max, in mm for metre-valued margins) and,
for the episodes that fell, how long before the fall each requirement was first violated.

  scripts/gtx3-tolerance-summary.py STUDY_DIR [GAITPROOF]
"""
import json
import subprocess
import sys
from pathlib import Path


def export(exe, db):
    out = subprocess.run([exe, "export", str(db)], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def quantile(xs, q):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    k = (len(xs) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def main():
    study = Path(sys.argv[1])
    exe = sys.argv[2] if len(sys.argv) > 2 else str(Path(__file__).resolve().parent.parent / "build/src/cli/gaitproof")
    for db in sorted(study.glob("*/results.db")):
        rows = export(exe, db)
        fell = [r for r in rows if r["fell"]]
        print(f"\n## {db.parent.name}: {len(rows)} episodes, {len(fell)} fell")
        ids = [v["id"] for v in rows[0]["verdicts"]]
        print("| requirement | unit | min | p05 | median | max | passes (margin >= 0) | falls violated before the fall | lead time min / median (s) |")
        print("|---|---|---|---|---|---|---|---|---|")
        for rid in ids:
            vs = [next(v for v in r["verdicts"] if v["id"] == rid) for r in rows]
            unit = vs[0]["unit"]
            scale = 1000.0 if unit == "m" else 1.0
            w = [v["worst_margin"] * scale for v in vs if v["worst_margin"] is not None]
            passes = sum(1 for v in vs if v["passed"])
            leads = []
            for r in fell:
                v = next(v for v in r["verdicts"] if v["id"] == rid)
                if v["first_violation_s"] is not None and r["t_fall_s"] is not None and v["first_violation_s"] < r["t_fall_s"]:
                    leads.append(r["t_fall_s"] - v["first_violation_s"])
            lead = f"{min(leads):.3f} / {quantile(leads, 0.5):.3f}" if leads else "-"
            print(f"| {rid} | {'mm' if unit == 'm' else unit} | {min(w):.2f} | {quantile(w, 0.05):.2f} | {quantile(w, 0.5):.2f} | "
                  f"{max(w):.2f} | {passes}/{len(rows)} | {len(leads)}/{len(fell)} | {lead} |")


if __name__ == "__main__":
    main()
