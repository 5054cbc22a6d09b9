#!/usr/bin/env python3
"""The verdicts of spec/requirements/walking_gtx3.yaml from the tolerance study (docs/requirements.md §7).

Its formulas are the study's, or a minimum of two of them, so each verdict follows from the
study's worst margins: ZMP-03 = Z048, REC-01 = REC800, CP-02 = min(C400, C0 + 0.12). The fall
lead times of CP-02's depth bound come from replayed traces (FALLS files, *.txt: lines
"<db> <index> <t_fall> <first violation of always cp_margin >= -0.12 | none>").

  scripts/gtx3-shipped-set.py STUDY_DIR FALLS_FILE... [GAITPROOF]
"""
import json
import subprocess
import sys
from pathlib import Path


def main():
    study = Path(sys.argv[1])
    falls_files = [a for a in sys.argv[2:] if a.endswith(".txt")]
    exe = next((a for a in sys.argv[2:] if not a.endswith(".txt")), "build/src/cli/gaitproof")
    depth = {}
    for ff in falls_files:
        for line in Path(ff).read_text().splitlines():
            db, i, tf, fv = line.split()
            depth[(Path(db).name, int(i))] = None if fv == "none" else float(fv)
    for db in sorted(study.glob("*/results.db")):
        name = db.parent.name
        rows = [json.loads(l) for l in subprocess.run([exe, "export", str(db)], check=True, capture_output=True,
                                                      text=True).stdout.splitlines() if l.strip()]
        passes = {"ZMP-03": 0, "CP-02": 0, "REC-01": 0}
        all_pass = 0
        falls = warned = unknown = 0
        leads = []
        for r in rows:
            v = {x["id"]: x for x in r["verdicts"]}
            ok = {"ZMP-03": v["Z048"]["passed"],
                  "CP-02": v["C400"]["passed"] and v["C0"]["worst_margin"] + 0.12 >= 0,
                  "REC-01": v["REC800"]["passed"] if "REC800" in v else True}
            for k in ok:
                passes[k] += ok[k]
            all_pass += all(ok.values()) and not r["fell"]
            if not r["fell"]:
                continue
            falls += 1
            tf = r["t_fall_s"]
            firsts = [x["first_violation_s"] for x in (v["Z048"], v["C400"], v.get("REC800", {"first_violation_s": None}))
                      if x["first_violation_s"] is not None and x["first_violation_s"] < tf]
            key = (name, r["index"])
            if key not in depth:
                unknown += 1
            elif depth[key] is not None and depth[key] < tf - 1e-6:  # printed to 9 digits: the same tick is not before
                firsts.append(depth[key])
            if firsts:
                warned += 1
                leads.append(tf - min(firsts))
        leads.sort()
        lead = f"{leads[0]:.3f} / {leads[len(leads) // 2]:.3f} / {leads[-1]:.3f}" if leads else "-"
        print(f"{name}: {len(rows)} episodes; pass ZMP-03 {passes['ZMP-03']}, CP-02 {passes['CP-02']}, "
              f"REC-01 {passes['REC-01']}; every requirement and no fall {all_pass}; falls {falls}, "
              f"violated before the fall {warned} (depth bound not replayed for {unknown}); lead min/median/max {lead} s")


if __name__ == "__main__":
    main()
