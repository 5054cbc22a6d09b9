#!/usr/bin/env bash
# fuzz_for.sh TARGET CORPUS SECONDS [RUNS SEED [FLAGS...]]: fuzzes TARGET for SECONDS from a copy of the
# committed CORPUS (new inputs go to the copy, never into the repository) and prints libFuzzer's
# final statistics. With RUNS and SEED it stops after RUNS inputs from libFuzzer's seed SEED (or
# at SECONDS): the same inputs on every machine, so the test suite's short run is repeatable.
# FLAGS go to libFuzzer as they are (e.g. -dict=FILE -max_len=N).
# Exits non-zero on a finding (crash, sanitizer report, escaped exception, leak); the
# reproducer is kept in the copy's folder, whose path is printed.
set -euo pipefail
target=$1 corpus=$2 seconds=$3
fixed=()
[ $# -ge 5 ] && fixed=(-runs="$4" -seed="$5" "${@:6}")
work=$(mktemp -d "${TMPDIR:-/tmp}/gaitproof-fuzz.XXXXXX")
mkdir -p "$work/corpus" "$work/artifacts"
if "$target" "${fixed[@]}" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=4096 \
     -artifact_prefix="$work/artifacts/" "$work/corpus" "$corpus" > "$work/log" 2>&1; then
  grep -E "^(#[0-9]+ *DONE|stat::)" "$work/log" || tail -5 "$work/log"
  rm -rf "$work"
else
  tail -60 "$work/log"
  echo "fuzz_for.sh: finding in $target; reproducer and log in $work" >&2
  exit 1
fi
