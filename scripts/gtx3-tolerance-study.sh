#!/usr/bin/env bash
# Runs the GTX-III campaigns with the measurement set spec/requirements/gtx3_tolerance_study.yaml
# (docs/requirements.md §7): the four undisturbed gaits and the pushed paper protocol, closed
# loop. Usage: scripts/gtx3-tolerance-study.sh OUT_DIR [PAPER_EPISODES] [THREADS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: $0 OUT_DIR [PAPER_EPISODES] [THREADS]}"
paper_episodes="${2:-200}"
threads="${3:-2}"
exe="${GAITPROOF:-$root/build/src/cli/gaitproof}"
mkdir -p "$out/campaigns"
for c in gait_forward_gtx3 gait_turn_gtx3 gait_lateral_gtx3 gait_diagonal_gtx3 paper_gtx3; do
  sed -e "s#^requirements: .*#requirements: $root/spec/requirements/gtx3_tolerance_study.yaml#" \
      -e "s#^robot: ../#robot: $root/#" -e "s#^name: \(.*\)#name: \1-study#" \
      "$root/campaigns/$c.yaml" > "$out/campaigns/$c.yaml"
  episodes=()
  [ "$c" = paper_gtx3 ] && episodes=(--episodes "$paper_episodes")
  "$exe" run "$out/campaigns/$c.yaml" --out "$out/$c" --threads "$threads" --quiet "${episodes[@]}"
done
