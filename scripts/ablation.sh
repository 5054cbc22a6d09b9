#!/usr/bin/env bash
# The ablation table of docs/ablation.md: on each plant's stress protocol, the full capture-step
# controller, each of its five compensations switched off in turn (controller.compensation,
# docs/controller.md §5.7), and the open-loop twin, on the same scenarios (same seed and
# episode indices), with McNemar's exact test against the full controller (`gaitproof diff`).
#   scripts/ablation.sh OUT [lipm] [gtx3]      (default: both plants)
# LIPM_EPISODES (default 1000) and GTX3_EPISODES (default 400) set the rows' episodes, GAITPROOF
# the binary (default ./build/src/cli/gaitproof), THREADS the worker threads (default: all
# cores), DOC the page written (default docs/ablation.md; the table between its markers). A row
# whose run is complete is not run again.
set -euo pipefail
out=$1; shift
plants=${*:-lipm gtx3}
gp=$(realpath "${GAITPROOF:-./build/src/cli/gaitproof}")
root=$(cd "$(dirname "$0")/.." && pwd)
doc=${DOC:-$root/docs/ablation.md}
mkdir -p "$out"
rows="full no_zmp_y no_step_time no_step_width no_zmp_x no_step_length open_loop"
for p in $plants; do
  case $p in lipm) n=${LIPM_EPISODES:-1000};; gtx3) n=${GTX3_EPISODES:-400};;
    *) echo "ablation.sh: unknown plant '$p' (expected lipm or gtx3)" >&2; exit 2;; esac
  for row in $rows; do
    dir="$out/$p/$row"
    mkdir -p "$dir"
    case $row in
      full) src="$root/campaigns/stress_$p.yaml"; ctl="";;
      open_loop) src="$root/campaigns/stress_${p}_open_loop.yaml"; ctl="";;
      *) src="$root/campaigns/stress_$p.yaml"; ctl="compensation: {${row#no_}: false}";;
    esac
    # The campaign with absolute paths (and the compensation switched off for an ablation row).
    sed -e "s#\.\./spec/#$root/spec/#; s#file: envelopes/#file: $root/campaigns/envelopes/#" \
        -e "s#^name: \(.*\)#name: \1-$row#" "$src" > "$dir/campaign.yaml"
    [ -n "$ctl" ] && sed -i "s#^controller: {kind: capture_step, period_s: 0.008}#controller: {kind: capture_step, period_s: 0.008, $ctl}#" "$dir/campaign.yaml"
    if [ ! -f "$dir/summary.json" ]; then
      rm -rf "$dir/run"
      "$gp" run "$dir/campaign.yaml" --episodes "$n" --threads "${THREADS:-0}" --out "$dir/run" --quiet > "$dir/run.log"
      "$gp" report "$dir/run/results.db" --out "$dir/report" > /dev/null
      cp "$dir/report/summary.json" "$dir/summary.json"
    fi
    if [ "$row" != full ] && [ ! -f "$dir/diff.json" ]; then
      "$gp" diff "$out/$p/full/run/results.db" "$dir/run/results.db" --triage-limit 0 --out "$dir/diff" > /dev/null
      cp "$dir/diff/diff.json" "$dir/diff.json"
    fi
  done
done
python3 "$root/scripts/ablation_table.py" "$out" "$doc" $plants
