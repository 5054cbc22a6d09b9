#!/usr/bin/env bash
# The push-recovery envelope of the full controller and of each ablation of docs/ablation.md
# (each of the five compensations held at its nominal value, controller.compensation), on the
# paper's protocol, on the grid of the shipped envelopes (24 directions x 4 phases), and each
# ablation's envelope against the full controller's (`gaitproof envelope-compare`):
#   scripts/ablation-envelopes.sh OUT [lipm] [gtx3]      (default: both plants)
# GAITPROOF the binary (default ./build/src/cli/gaitproof), THREADS the worker threads (default:
# all cores). An envelope already written in OUT is not searched again. Prints one markdown table
# per plant (scripts/ablation_envelopes.py).
set -euo pipefail
out=$1; shift
plants=${*:-lipm gtx3}
gp=$(realpath "${GAITPROOF:-./build/src/cli/gaitproof}")
root=$(cd "$(dirname "$0")/.." && pwd)
rows="full no_zmp_y no_step_time no_step_width no_zmp_x no_step_length"
mkdir -p "$out"
for p in $plants; do
  case $p in lipm|gtx3) ;; *) echo "ablation-envelopes.sh: unknown plant '$p' (expected lipm or gtx3)" >&2; exit 2;; esac
  for row in $rows; do
    dir="$out/$p/$row"
    mkdir -p "$dir"
    # The paper campaign with absolute paths, and the compensation switched off for an ablation.
    sed -e "s#\.\./spec/#$root/spec/#" -e "s#^name: \(.*\)#name: \1-$row#" "$root/campaigns/paper_$p.yaml" > "$dir/campaign.yaml"
    if [ "$row" != full ]; then
      sed -i "s#^controller: {kind: capture_step, period_s: 0.008}#controller: {kind: capture_step, period_s: 0.008, compensation: {${row#no_}: false}}#" "$dir/campaign.yaml"
      grep -q "compensation: {${row#no_}: false}" "$dir/campaign.yaml" ||
        { echo "ablation-envelopes.sh: $dir/campaign.yaml: the controller line was not found" >&2; exit 3; }
    fi
    if [ ! -f "$dir/env/envelope.json" ] && [ ! -f "$dir/no_envelope.txt" ]; then
      rm -rf "$dir/env"
      rc=0
      "$gp" envelope "$dir/campaign.yaml" --directions 24 --phases 4 --threads "${THREADS:-0}" --quiet \
        --out "$dir/env" > "$dir/envelope.log" 2>&1 || rc=$?
      if [ $rc -ne 0 ]; then
        # An ablation that falls on the unpushed walk has no envelope (exit 3, saying so): kept
        # as the row's result; any other failure stops the script.
        grep -q "does not stand" "$dir/envelope.log" || { cat "$dir/envelope.log" >&2; exit $rc; }
        cp "$dir/envelope.log" "$dir/no_envelope.txt"
      fi
    fi
    [ -f "$dir/no_envelope.txt" ] && continue
    if [ "$row" != full ] && [ ! -f "$dir/compare/envelope_compare.csv" ]; then
      "$gp" envelope-compare "$out/$p/full/env/envelope.json" "$dir/env/envelope.json" --labels full,"$row" \
        --out "$dir/compare" > "$dir/compare.log"
    fi
  done
done
python3 "$root/scripts/ablation_envelopes.py" "$out" $plants
