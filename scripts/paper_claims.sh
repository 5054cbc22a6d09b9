#!/usr/bin/env bash
# The paper's claims table (docs/paper_claims.md), regenerated from runs:
#   scripts/paper_claims.sh OUT ABLATION_OUT [lipm] [gtx3]     (default: both plants)
# OUT receives the paper-protocol runs (closed and open loop), their reports, the paired diff and
# the path deviation; ABLATION_OUT is the folder scripts/ablation.sh wrote (the step-width and
# step-length rows of the stress protocols). PAPER_EPISODES (default 1000) sets the paper runs'
# episodes (the open loop's too), DEVIATION_EPISODES (default 50) the surviving episodes whose
# path deviation is measured, GAITPROOF the binary, THREADS the worker threads, DOC the page.
# A run already complete in OUT is not run again.
set -euo pipefail
out=$1 abl=$2; shift 2
plants=${*:-lipm gtx3}
gp=$(realpath "${GAITPROOF:-./build/src/cli/gaitproof}")
root=$(cd "$(dirname "$0")/.." && pwd)
n=${PAPER_EPISODES:-1000}
mkdir -p "$out"
for p in $plants; do
  for c in paper_$p paper_${p}_open_loop; do
    d="$out/$c"
    if [ ! -f "$d/summary.json" ]; then
      rm -rf "$d"
      "$gp" run "$root/campaigns/$c.yaml" --episodes "$n" --threads "${THREADS:-0}" --out "$d" --quiet > /dev/null
      "$gp" report "$d/results.db" --out "$d" > /dev/null
    fi
    [ -f "$d/export.jsonl" ] || "$gp" export "$d/results.db" > "$d/export.jsonl"
  done
  [ -f "$out/diff_$p/diff.json" ] ||
    "$gp" diff "$out/paper_$p/results.db" "$out/paper_${p}_open_loop/results.db" --triage-limit 0 --out "$out/diff_$p" > /dev/null
  if [ ! -f "$out/deviation_$p.txt" ]; then
    # The undisturbed reference: the campaign without its faults.
    sed -e "s#\.\./spec/#$root/spec/#" -e '/^faults:/,$d' "$root/campaigns/paper_$p.yaml" > "$out/reference_$p.yaml"
    python3 "$root/scripts/path_deviation.py" "$gp" "$out/reference_$p.yaml" "$out/paper_$p/results.db" \
      --episodes "${DEVIATION_EPISODES:-50}" > "$out/deviation_$p.txt"
  fi
done
python3 "$root/scripts/paper_claims.py" "$out" "$abl" "${DOC:-$root/docs/paper_claims.md}" $plants
