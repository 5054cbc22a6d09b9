#!/usr/bin/env python3
"""Writes the ablation table of docs/ablation.md from the runs of scripts/ablation.sh.

    scripts/ablation_table.py OUT DOC PLANT...

Per plant and row (full controller, each compensation off, open loop): survival with its
two-sided 95 % Clopper-Pearson interval and each requirement's failure rate (the report's
summary.json), and against the full controller on the same scenarios the episodes only the row
falls in, only the full controller falls in, and McNemar's exact two-sided p on survival and
per requirement (gaitproof diff's diff.json). The table replaces the text between the markers
<!-- ablation-table --> and <!-- /ablation-table --> of DOC.
"""
import json
import os
import sys

ROWS = [("full", "full controller"), ("no_zmp_y", "Z_y off"), ("no_step_time", "dT off"),
        ("no_step_width", "L_y off"), ("no_zmp_x", "Z_x off (S9)"), ("no_step_length", "L_x off"),
        ("open_loop", "open loop")]
NAMES = {"lipm": "LIPM (`stress_lipm.yaml`)", "gtx3": "GTX-III (`stress_gtx3.yaml`)"}


def fmt_p(p):
    return "1" if p >= 0.9995 else ("%.2g" % p)


def table(out, plant):
    lines = []
    full = json.load(open(os.path.join(out, plant, "full", "summary.json")))
    req_ids = [r["id"] for r in full["requirements"] if r["id"] not in ("FALL-01", "SOLVER-01")]
    head = ["row", "episodes", "survival [95 % CI]"] + [r + " fails" for r in req_ids] + \
           ["only row falls", "only full falls", "McNemar p (falls)"] + ["McNemar p " + r for r in req_ids]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for key, label in ROWS:
        d = os.path.join(out, plant, key)
        if not os.path.exists(os.path.join(d, "summary.json")):
            continue
        s = json.load(open(os.path.join(d, "summary.json")))
        e = s["episodes"]
        ci = e["survival_interval"]
        reqs = {r["id"]: r for r in s["requirements"]}
        cells = [label, str(e["n"]),
                 "%.1f %% [%.1f, %.1f]" % (100 * e["survival_rate"], 100 * ci["lo"], 100 * ci["hi"])]
        cells += ["%.1f %%" % (100 * reqs[r]["failure_rate"]) if r in reqs else "-" for r in req_ids]
        if key == "full":
            cells += ["", "", ""] + [""] * len(req_ids)
        else:
            diff = json.load(open(os.path.join(d, "diff.json")))
            sv = diff["survival"]
            cells += [str(sv["only_b_fails"]), str(sv["only_a_fails"]), fmt_p(sv["mcnemar_p_two_sided"])]
            dreq = {r["id"]: r for r in diff["requirements"]}
            cells += [fmt_p(dreq[r]["mcnemar_p_two_sided"]) if r in dreq else "-" for r in req_ids]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(["**%s**, %s:" % (NAMES[plant], "paired episodes: the same seed and indices in every row"),
                      ""] + lines)


def main():
    out, doc, plants = sys.argv[1], sys.argv[2], sys.argv[3:]
    body = "\n\n".join(table(out, p) for p in plants)
    text = open(doc).read()
    start, end = "<!-- ablation-table -->", "<!-- /ablation-table -->"
    if start not in text or end not in text:
        sys.exit("ablation_table.py: %s has no %s ... %s markers" % (doc, start, end))
    a = text.index(start) + len(start)
    b = text.index(end)
    # Keep the other plant's table when only one plant was run.
    old = text[a:b]
    parts = {}
    for chunk in old.strip().split("\n\n**"):
        chunk = chunk if chunk.startswith("**") else "**" + chunk
        for p in NAMES:
            if chunk.startswith("**" + NAMES[p]):
                parts[p] = chunk.strip()
    for p in plants:
        parts[p] = table(out, p)
    body = "\n\n".join(parts[p] for p in ("lipm", "gtx3") if p in parts)
    open(doc, "w").write(text[:a] + "\n" + body + "\n" + text[b:])


if __name__ == "__main__":
    main()
