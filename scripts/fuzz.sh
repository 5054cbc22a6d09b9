#!/usr/bin/env bash
# Fuzzes the loaders for a given time per target (fuzz/README.md).
#
#   scripts/fuzz.sh SECONDS [TARGET...]     # targets: campaign robot_spec requirements urdf baseline results_db
#
# Builds build-fuzz/ (scripts/sanitize.sh's clang + libFuzzer + ASan + UBSan build) if needed,
# then runs each target for SECONDS on all cores' worth of one job, keeping what it discovers in
# build-fuzz/fuzz-corpus/TARGET/ and findings in build-fuzz/fuzz-artifacts/TARGET/. Prints per
# target: executions, executions per second, coverage (cov, ft), corpus size, peak RSS. Exits 1
# if any target had a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/fuzz.sh SECONDS [TARGET...]" >&2; exit 2; }
seconds=$1; shift
case "$seconds" in ''|*[!0-9]*) echo "scripts/fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2;; esac
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(campaign robot_spec requirements urdf baseline results_db)
if [ ! -x build-fuzz/fuzz/fuzz_campaign ]; then
  scripts/sanitize.sh -L fuzz -R "replays its corpus" >/dev/null
fi
cmake --build build-fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"
failed=0
printf '%-14s %12s %10s %8s %8s %8s %8s  %s\n' target executions exec/s cov ft corpus rss_mb result
for t in "${targets[@]}"; do
  exe=build-fuzz/fuzz/fuzz_$t
  [ -x "$exe" ] || { echo "scripts/fuzz.sh: unknown target '$t' (no $exe)" >&2; exit 2; }
  corpus=build-fuzz/fuzz-corpus/$t artifacts=build-fuzz/fuzz-artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  log=build-fuzz/fuzz-$t.log
  result=ok
  "$exe" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$artifacts/" "$corpus" "fuzz/corpus/$t" >"$log" 2>&1 || { result="FINDING (see $log)"; failed=1; }
  line=$(grep -E "^#[0-9]+" "$log" | tail -1)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$line"); ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$line")
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log")
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log")
  rss=$(sed -nE 's/^stat::peak_rss_mb: *([0-9]+)/\1/p' "$log")
  printf '%-14s %12s %10s %8s %8s %8s %8s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" \
    "$(ls "$corpus" | wc -l)" "${rss:-?}" "$result"
done
exit $failed
