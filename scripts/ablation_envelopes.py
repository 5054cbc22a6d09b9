#!/usr/bin/env python3
"""Prints the envelope table of docs/ablation.md §4 from the runs of scripts/ablation-envelopes.sh.

    scripts/ablation_envelopes.py OUT PLANT...

Per plant and row (the full controller, each compensation held nominal): the envelope's episodes,
its mean, weakest and strongest boundary over the 24 x 4 cells (the largest impulse survived, N*s),
the cells where no push was survived (boundary 0), and against the full controller the median
ratio of the boundaries (row / full, over the cells where the full controller's is above 0) and
the cells where the row's boundary is below the full controller's by more than the search's
resolution. A row whose unpushed walk falls has no envelope (`gaitproof envelope` refuses it):
its line says when it falls.
"""
import json
import os
import statistics
import sys

ROWS = [("full", "full controller"), ("no_zmp_y", "Z_y off"), ("no_step_time", "dT off"),
        ("no_step_width", "L_y off"), ("no_zmp_x", "Z_x off (S9)"), ("no_step_length", "L_x off")]
NAMES = {"lipm": "LIPM (`paper_lipm.yaml`)", "gtx3": "GTX-III (`paper_gtx3.yaml`)"}


def cells(env):
    return {(round(c["direction_deg"], 6), round(c["phase"], 6)): c["impulse_max_Ns"] for c in env["cells"]}


def table(out, plant):
    full_env = json.load(open(os.path.join(out, plant, "full", "env", "envelope.json")))
    full = cells(full_env)
    res = full_env["resolution_Ns"]
    lines = ["**%s**, 24 directions x 4 phases, resolution %.3g N*s:" % (NAMES[plant], res), "",
             "| row | episodes | mean (N·s) | weakest (N·s) | strongest (N·s) | cells with none survived | "
             "median ratio to full | cells below full |", "|---|---|---|---|---|---|---|---|"]
    for key, label in ROWS:
        path = os.path.join(out, plant, key, "env", "envelope.json")
        none = os.path.join(out, plant, key, "no_envelope.txt")
        if os.path.exists(none):
            why = open(none).read().strip().splitlines()[-1]
            why = why[why.find("falls at"):].split(")")[0] if "falls at" in why else why
            lines.append("| %s | none: the unpushed walk %s | | | | | | |" % (label, why))
            continue
        if not os.path.exists(path):
            continue
        env = json.load(open(path))
        c = cells(env)
        v = list(c.values())
        zero = sum(1 for x in v if x <= 0.0)
        if key == "full":
            ratio, below = "", ""
        else:
            ratios = [c[k] / full[k] for k in c if k in full and full[k] > 0.0]
            ratio = "%.3f" % statistics.median(ratios) if ratios else "-"
            below = str(sum(1 for k in c if k in full and c[k] < full[k] - res))
        lines.append("| %s | %d | %.3f | %.3f | %.3f | %d | %s | %s |" % (
            label, env["episodes"], statistics.mean(v), min(v), max(v), zero, ratio, below))
    return "\n".join(lines)


def main():
    out, plants = sys.argv[1], sys.argv[2:]
    print("\n\n".join(table(out, p) for p in plants))


if __name__ == "__main__":
    main()
