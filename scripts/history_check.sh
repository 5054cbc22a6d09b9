#!/usr/bin/env bash
# Measures the history's regression flag on the smoke campaign (campaigns/smoke_lipm.yaml):
#
#   scripts/history_check.sh OUT [A/A PAIRS (40)] [SYNTHETIC BUILDS (30)] [WEAK FROM (20)]
#
# 1. A/A: the same code at fresh seeds 1, 2, ..., PAIRS + 1, each run a build of
#    OUT/aa/history.db; every build is compared with the one before (PAIRS A/A pairs). Prints
#    how many builds were flagged (the false-alarm rate).
# 2. A synthetic history OUT/synthetic/history.db of BUILDS builds at fresh seeds 1001, ...
#    (100 episodes each), with a deliberately weakened controller from build WEAK on: the
#    step-width clamp narrowed to [0.098, 0.102] m and the step-time clamp to [0.78, 0.82] s
#    (robot.limits; the same protocol). Prints the flagged builds; nightly.html is written to
#    OUT/synthetic/ and, when Chromium is installed, its screenshot to OUT/synthetic/nightly.png.
#
# The gaitproof binary is $GAITPROOF when set, else build/src/cli/gaitproof.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: scripts/history_check.sh OUT [PAIRS] [BUILDS] [WEAK FROM]}"
pairs="${2:-40}"
builds="${3:-30}"
weak_from="${4:-20}"
exe="${GAITPROOF:-$root/build/src/cli/gaitproof}"
threads="${THREADS:-2}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# A/A.
rm -rf "$out/aa"
mkdir -p "$out/aa"
for s in $(seq 1 $((pairs + 1))); do
  "$exe" run "$root/campaigns/smoke_lipm.yaml" --out "$out/aa/seed$s" --seed "$s" --threads "$threads" --quiet >/dev/null
  "$exe" history append "$out/aa/history.db" "$out/aa/seed$s/results.db" >/dev/null
done
"$exe" history report "$out/aa/history.db" --out "$out/aa" >/dev/null || true
python3 - "$out/aa/nightly.json" "$pairs" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j["campaigns"][0]
print("A/A: %d pairs of the smoke campaign at fresh seeds, %d flagged %s, alpha %g"
      % (int(sys.argv[2]), len(c["flagged_builds"]), c["flagged_builds"], j["alpha"]))
PY

# The synthetic history with a weakened controller.
rm -rf "$out/synthetic"
mkdir -p "$out/synthetic"
sed -e 's/step_width_m: \[0.06, 0.16\]/step_width_m: [0.098, 0.102]/' \
    -e 's/step_time_s: \[0.4, 1.2\]/step_time_s: [0.78, 0.82]/' \
    "$root/spec/robots/gtx3.yaml" >"$out/synthetic/gtx3_weakened.yaml"
grep -q 'step_width_m: \[0.098, 0.102\]' "$out/synthetic/gtx3_weakened.yaml"
sed -e "s|robot: ../spec/robots/gtx3.yaml|robot: $out/synthetic/gtx3_weakened.yaml|" \
    -e "s|requirements: ../spec/|requirements: $root/spec/|" \
    "$root/campaigns/smoke_lipm.yaml" >"$out/synthetic/smoke_lipm_weakened.yaml"
for b in $(seq 1 "$builds"); do
  campaign="$root/campaigns/smoke_lipm.yaml"
  [ "$b" -ge "$weak_from" ] && campaign="$out/synthetic/smoke_lipm_weakened.yaml"
  "$exe" run "$campaign" --out "$out/synthetic/build$b" --seed $((1000 + b)) --episodes 100 \
    --threads "$threads" --quiet >/dev/null
  "$exe" history append "$out/synthetic/history.db" "$out/synthetic/build$b/results.db" >/dev/null
done
"$exe" history report "$out/synthetic/history.db" --out "$out/synthetic" >/dev/null || true
python3 - "$out/synthetic/nightly.json" "$builds" "$weak_from" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j["campaigns"][0]
print("synthetic: %s builds, weakened from build %s: flagged %s, regression in effect since %s"
      % (sys.argv[2], sys.argv[3], c["flagged_builds"], c["regression_since"]))
PY
if command -v chromium >/dev/null 2>&1; then
  bash "$root/tests/report/render_report.sh" "$root/build" "$out/synthetic/nightly.html" "$out/synthetic/nightly.png"
fi
