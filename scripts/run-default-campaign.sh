#!/usr/bin/env bash
# The main job: sets up, builds, runs the default campaign (the paper's push protocol on the
# exact LIPM, campaigns/paper_lipm.yaml) and writes its report next to its results database,
# in reports/out/paper-lipm/. An earlier run of it there is replaced.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=reports/out/paper-lipm
rm -rf "$out"
./build/src/cli/gaitproof run campaigns/paper_lipm.yaml --out "$out"
./build/src/cli/gaitproof report "$out/results.db"
./build/src/cli/gaitproof certify "$out/results.db" || true   # prints the certification table; a failed bound is information here
echo "report: $out/report.html"
