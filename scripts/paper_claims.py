#!/usr/bin/env python3
"""Writes docs/paper_claims.md from the runs of scripts/paper_claims.sh and scripts/ablation.sh.

    scripts/paper_claims.py OUT ABLATION_OUT DOC PLANT...

Each claim of the paper, the campaign that tests it, the statistic and the verdict rule:
  C1 the closed loop walks on under the ±10 N impulses (once per gait cycle): survival of
     paper_<plant>.yaml; holds when the two-sided 95 % Clopper-Pearson interval's lower end is at
     least 95 %, refuted when its upper end is below 95 %, else undecided;
  C2 the open-loop planner loses balance under them: paired falls of paper_<plant>_open_loop.yaml
     against the closed loop; holds when McNemar's exact one-sided p (the open loop falls more)
     is below 0.05, else not shown;
  C3 lateral deviation exceeds forward deviation: the RMS deviation of the closed loop's COM from
     the undisturbed path from 4.8 s, surviving episodes (scripts/path_deviation.py); holds when the
     lateral RMS is the larger in more episodes than not with a one-sided sign-test p below 0.05;
  C4 the step width adapts laterally (and that keeps the robot up): the stress protocol with L_y
     held nominal against the full controller, paired; holds when McNemar's one-sided p (L_y off
     falls more) is below 0.05;
  C5 the step length keeps the forward speed: the closed loop's mean forward speed over the
     surviving paper-protocol episodes against the commanded 0.0625 m/s; holds within 5 %.
"""
import json
import math
import os
import re
import sys

NAMES = {"lipm": "LIPM", "gtx3": "GTX-III"}
V_CMD = 0.0625


def load(path):
    with open(path) as f:
        return json.load(f)


def sign_test_p(k, n):
    """One-sided P(X >= k), X ~ Binomial(n, 1/2)."""
    return sum(math.comb(n, i) for i in range(k, n + 1)) / 2.0 ** n


def g(p):
    return "%.2g" % p


def claims(out, abl, p):
    rows = []
    s = load(os.path.join(out, "paper_" + p, "summary.json"))["episodes"]
    ci = s["survival_interval"]
    verdict = "holds" if ci["lo"] >= 0.95 else ("refuted" if ci["hi"] < 0.95 else "undecided")
    rows.append(("C1", "`paper_%s.yaml`" % p, "survival %d / %d = %.1f %% [%.1f, %.1f]" %
                 (s["survived"], s["n"], 100 * s["survival_rate"], 100 * ci["lo"], 100 * ci["hi"]), verdict))
    d = load(os.path.join(out, "diff_" + p, "diff.json"))["survival"]
    so = load(os.path.join(out, "paper_%s_open_loop" % p, "summary.json"))["episodes"]
    pv = d["mcnemar_p_only_b_more"]
    rows.append(("C2", "`paper_%s_open_loop.yaml` paired with `paper_%s.yaml`" % (p, p),
                 "open-loop survival %.1f %%; only the open loop falls in %d, only the closed loop in %d; "
                 "McNemar one-sided p = %s" % (100 * so["survival_rate"], d["only_b_fails"], d["only_a_fails"], g(pv)),
                 "holds" if pv < 0.05 and so["n"] > so["survived"] else "not shown"))
    txt = open(os.path.join(out, "deviation_%s.txt" % p)).read()
    m = re.search(r"sagittal ([0-9.]+) m, lateral ([0-9.]+) m", txt)
    k = re.search(r"lateral RMS > sagittal RMS: (\d+) of (\d+)", txt)
    kk, nn = int(k.group(1)), int(k.group(2))
    pv = sign_test_p(kk, nn)
    rows.append(("C3", "`paper_%s.yaml`, %d surviving episodes" % (p, nn),
                 "RMS deviation from 4.8 s: lateral %s m, sagittal %s m; lateral larger in %d of %d (sign test p = %s)" %
                 (m.group(2), m.group(1), kk, nn, g(pv)), "holds" if kk * 2 > nn and pv < 0.05 else "not shown"))
    dw = os.path.join(abl, p, "no_step_width", "diff.json")
    if os.path.exists(dw):
        d = load(dw)["survival"]
        pv = d["mcnemar_p_only_b_more"]
        rows.append(("C4", "`stress_%s.yaml`, L_y held nominal against the full controller" % p,
                     "only L_y off falls in %d, only the full controller in %d; McNemar one-sided p = %s" %
                     (d["only_b_fails"], d["only_a_fails"], g(pv)), "holds" if pv < 0.05 else "not shown"))
    else:
        rows.append(("C4", "`stress_%s.yaml` ablation" % p, "not run (scripts/ablation.sh)", "not measured"))
    speeds = []
    with open(os.path.join(out, "paper_" + p, "export.jsonl")) as f:
        for line in f:
            e = json.loads(line)
            if not e["fell"] and e["status"] == "ok":
                speeds.append(e["figures"]["mean_speed_mps"])
    v = sum(speeds) / len(speeds)
    rows.append(("C5", "`paper_%s.yaml`, %d surviving episodes" % (p, len(speeds)),
                 "mean forward speed %.4f m/s for %.4f (%+.1f %%), range %.4f-%.4f" %
                 (v, V_CMD, 100 * (v / V_CMD - 1), min(speeds), max(speeds)),
                 "holds" if abs(v / V_CMD - 1) <= 0.05 else "refuted"))
    return rows


TEXT = {"C1": "the closed loop walks on under ±10 N impulses once per gait cycle",
        "C2": "the open-loop planner loses balance under them",
        "C3": "lateral deviation exceeds forward deviation",
        "C4": "the step width adapts laterally",
        "C5": "the step length keeps the forward speed"}


def main():
    out, abl, doc, plants = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    lines = ["# The paper's claims, tested on each plant", "",
             "Regenerated by `scripts/paper_claims.sh OUT ABLATION_OUT` from the runs it makes (and the "
             "ablation runs of `scripts/ablation.sh`, [ablation.md](ablation.md)); the verdict rules are "
             "those of `scripts/paper_claims.py`: C1 holds when the 95 % interval of survival lies at or "
             "above 95 %, C2 and C4 when McNemar's one-sided exact p is below 0.05, C3 when a one-sided "
             "sign test over the episodes gives p below 0.05, C5 when the mean speed is within 5 % of the "
             "command. Every figure is a row of [measurements.md](measurements.md) §12.", "",
             "| claim | plant | campaign | statistic | verdict |", "|---|---|---|---|---|"]
    for p in plants:
        for cid, camp, stat, verdict in claims(out, abl, p):
            lines.append("| %s %s | %s | %s | %s | **%s** |" % (cid, TEXT[cid], NAMES[p], camp, stat, verdict))
    with open(doc, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
