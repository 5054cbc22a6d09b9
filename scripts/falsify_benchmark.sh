#!/usr/bin/env bash
# Falsification against uniform random search at equal budget, over several seeds:
#   scripts/falsify_benchmark.sh CAMPAIGN.yaml REQUIREMENT BUDGET RUNS [OUT_DIR]
# OPTIMIZERS="cmaes random" (default) chooses which to run (cmaes, xnes, random); THREADS
# (default: all cores) the worker threads of each search. RESUME=1 keeps the runs already in
# OUT_DIR: a finished one (its falsify.json) is read, an interrupted one continued with --resume
# (same result as an uninterrupted run). SEEDS="3 4 5" runs those seeds only (default 1..RUNS),
# e.g. to split one optimizer's runs over two processes into one OUT_DIR.
# Prints, per optimizer, the episodes each run needed to its first falsifier, the success rate
# and the median (a run that does not succeed counts as the budget).
set -euo pipefail
campaign=$1 req=$2 budget=$3 runs=$4
out=${5:-$(mktemp -d)}
gp=${GAITPROOF:-./build/src/cli/gaitproof}
mkdir -p "$out"
for opt in ${OPTIMIZERS:-cmaes random}; do
  eps=()
  ok=0
  for s in ${SEEDS:-$(seq 1 "$runs")}; do
    dir="$out/$opt-$s"
    if [ "${RESUME:-0}" = 1 ]; then
      [ -f "$dir/falsify.json" ] ||
        "$gp" falsify "$campaign" --requirement "$req" --budget "$budget" --optimizer "$opt" --seed "$s" --threads "${THREADS:-0}" --quiet --out "$dir" --resume > /dev/null
    else
      rm -rf "$dir"
      "$gp" falsify "$campaign" --requirement "$req" --budget "$budget" --optimizer "$opt" --seed "$s" --threads "${THREADS:-0}" --quiet --out "$dir" > /dev/null
    fi
    n=$(python3 -c "import json,sys; j=json.load(open('$dir/falsify.json')); print(j['episodes_to_first_falsification'] or '')")
    if [ -n "$n" ]; then ok=$((ok + 1)); eps+=("$n"); else eps+=("$budget"); fi
  done
  median=$(printf '%s\n' "${eps[@]}" | sort -n | python3 -c "import sys; v=[int(x) for x in sys.stdin]; v.sort(); n=len(v); print(v[n//2] if n%2 else (v[n//2-1]+v[n//2])/2)")
  echo "$opt: $ok of ${#eps[@]} runs falsified within $budget episodes; episodes to the first falsifier: ${eps[*]}; median $median"
done
