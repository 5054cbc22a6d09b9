#!/usr/bin/env bash
# Rare-event estimates against a known probability, over several seeds:
#   scripts/estimate_benchmark.sh CAMPAIGN.yaml REQUIREMENT TRUE_P RUNS [OUT_DIR]
# METHODS="subset nais" (default) chooses the methods, PER_LEVEL (default 1000) the samples per
# level or iteration, BUDGET (default 20000) the episodes per estimate at most, THREADS (default:
# all cores) the worker threads. TRUE_P is the reference, e.g. from a plain run of the campaign
# (`gaitproof run ... --episodes N` then `gaitproof certify`; reports/baselines/rare_events.md).
# Prints, per method, each seed's estimate, interval and episodes, then the mean estimate, its
# relative error, the root-mean-square relative error of one estimate, how many intervals contain
# TRUE_P, and the mean episodes.
set -euo pipefail
campaign=$1 req=$2 truth=$3 runs=$4
out=${5:-$(mktemp -d)}
gp=${GAITPROOF:-./build/src/cli/gaitproof}
mkdir -p "$out"
for m in ${METHODS:-subset nais}; do
  for s in $(seq 1 "$runs"); do
    dir="$out/$m-$s"
    [ -f "$dir/estimate.json" ] ||
      { rm -rf "$dir"; "$gp" estimate "$campaign" --requirement "$req" --method "$m" --seed "$s" \
          --per-level "${PER_LEVEL:-1000}" --budget "${BUDGET:-20000}" --threads "${THREADS:-0}" --quiet --out "$dir" > /dev/null || true; }
  done
  python3 - "$out" "$m" "$runs" "$truth" <<'PY'
import json, math, sys
out, m, runs, truth = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
ps, covered, eps = [], 0, []
for s in range(1, runs + 1):
    e = json.load(open(f"{out}/{m}-{s}/estimate.json"))["estimate"]
    eps.append(e["episodes"])
    if not e["converged"]:
        print(f"{m} seed {s}: no estimate after {e['episodes']} episodes")
        continue
    p, lo, hi = e["probability"], e["interval"]["lo"], e["interval"]["hi"]
    ps.append(p)
    covered += lo <= truth <= hi
    print(f"{m} seed {s}: p = {p:.4g} [{lo:.3g}, {hi:.3g}], {e['episodes']} episodes")
if ps:
    mean = sum(ps) / len(ps)
    rms = math.sqrt(sum((p / truth - 1) ** 2 for p in ps) / len(ps))
    print(f"{m}: {len(ps)} of {runs} estimates; mean {mean:.4g} (relative error {mean / truth - 1:+.1%}), "
          f"RMS relative error of one estimate {rms:.1%}, {covered} of {len(ps)} intervals contain {truth:.4g}, "
          f"mean episodes {sum(eps) / len(eps):.0f}")
PY
done
