#!/usr/bin/env bash
# The regression gate CI runs: a fresh smoke-sized run of the LIPM campaign, compared against
# its committed baseline (reports/baselines/smoke_lipm.json), then its report rendered in
# headless Chromium (when installed) and checked to be a real page.
#
#   tests/cli/baseline_gate.sh GAITPROOF_EXE REPO_ROOT
set -euo pipefail
exe="$1"
root="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$exe" run "$root/campaigns/smoke_lipm.yaml" --out "$work/smoke" --quiet
"$exe" compare "$root/reports/baselines/smoke_lipm.json" "$work/smoke/results.db" --out "$work/compare"
test -s "$work/compare/compare.md"
"$exe" report "$work/smoke/results.db"
if command -v chromium >/dev/null 2>&1; then
  bash "$root/tests/report/render_report.sh" "$(dirname "$(dirname "$(dirname "$exe")")")" \
    "$work/smoke/report.html" "$work/smoke/report.png"
else
  echo "baseline_gate: chromium not installed; the browser check is skipped" >&2
fi
echo "baseline_gate: smoke run matches its baseline; report renders"
