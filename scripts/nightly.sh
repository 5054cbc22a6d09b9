#!/usr/bin/env bash
# The nightly job a team puts in cron or CI: runs the shipped paper campaigns (LIPM and GTX-III,
# closed loop and open loop), compares each against its committed baseline
# (reports/baselines/<campaign file>.json), records the runs as one build in the history
# database, writes the nightly page (nightly.html) and a JUnit file, and exits non-zero on a
# regression.
#
#   scripts/nightly.sh [--budget small|full] [--out DIR] [--history FILE] [--threads N] [--campaigns A,B]
#
#   --budget small   the small column of scripts/nightly.campaigns (at most 5 minutes on two cores)
#   --budget full    its full column (at most 60 minutes on two cores; "own": the campaign's count)
#   --out DIR        where the night's runs go (DIR/<UTC time>/<campaign>/) and where nightly.html,
#                    nightly.json and junit.xml are written (default reports/out/nightly)
#   --history FILE   the history database, kept across nights (default DIR/history.db)
#   --threads N      worker threads per run (default: all cores)
#   --campaigns A,B  campaign file names without .yaml (default: every line of scripts/nightly.campaigns)
#
# The gaitproof binary is $GAITPROOF when set, else build/src/cli/gaitproof (built by
# scripts/build.sh when absent); the baselines are read from $GAITPROOF_BASELINES when set, else
# reports/baselines. Exit codes: 0 no regression, 1 a regression (a comparison with
# a baseline, or the history's latest build against the build before it), 2 bad usage or input,
# 3 a run or report that failed.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

budget=full
out="$root/reports/out/nightly"
history=""
threads=""
campaign_list=""
# The nightly's campaigns and their episode counts per budget, one line each (scripts/nightly.campaigns;
# docs/nightly.md §5 says how the counts were chosen). A campaign joins the nightly by a line there.
table="${GAITPROOF_NIGHTLY_CAMPAIGNS:-$root/scripts/nightly.campaigns}"
while [ $# -gt 0 ]; do
  case "$1" in
    --budget) budget="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --history) history="${2:-}"; shift 2 ;;
    --threads) threads="${2:-}"; shift 2 ;;
    --campaigns) campaign_list="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "nightly: unknown argument '$1' (expected --budget small|full, --out DIR, --history FILE, --threads N, --campaigns A,B)" >&2; exit 2 ;;
  esac
done
case "$budget" in
  small) column=2 ;;
  full) column=3 ;;
  *) echo "nightly: --budget: expected small or full, got '$budget'" >&2; exit 2 ;;
esac
[ -f "$table" ] || { echo "nightly: no campaign list $table" >&2; exit 2; }
# episodes_of NAME: the budget's count from the list ("own": the campaign file's count; a campaign
# --campaigns names that the list lacks runs its own count at full, and is an error at small).
episodes_of() {
  awk -v c="$1" -v k="$column" '$1 !~ /^#/ && $1 == c { print $k; found = 1 } END { if (!found) print "?" }' "$table"
}
if [ -z "$campaign_list" ]; then
  campaign_list="$(awk '$1 !~ /^#/ && NF >= 3 { printf "%s%s", sep, $1; sep = "," }' "$table")"
fi
[ -n "$out" ] || { echo "nightly: --out: expected a folder, got an empty string" >&2; exit 2; }
if [ -n "$threads" ] && ! [[ "$threads" =~ ^[1-9][0-9]*$ ]]; then
  echo "nightly: --threads: expected a positive integer, got '$threads'" >&2; exit 2
fi
[ -n "$history" ] || history="$out/history.db"

exe="${GAITPROOF:-$root/build/src/cli/gaitproof}"
if [ ! -x "$exe" ]; then
  bash "$root/scripts/build.sh" || { echo "nightly: the build failed" >&2; exit 3; }
fi

IFS=',' read -r -a campaigns <<<"$campaign_list"
[ ${#campaigns[@]} -gt 0 ] || { echo "nightly: --campaigns: expected campaign names, got '$campaign_list'" >&2; exit 2; }
for c in "${campaigns[@]}"; do
  [ -f "$root/campaigns/$c.yaml" ] || { echo "nightly: --campaigns: no campaign file campaigns/$c.yaml" >&2; exit 2; }
done
baselines="${GAITPROOF_BASELINES:-$root/reports/baselines}"
stamp="$(date -u +%Y%m%dT%H%M%SZ)"
night="$out/$stamp"
mkdir -p "$night" || { echo "nightly: cannot create $night" >&2; exit 3; }

xml() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g'; }
cases=""
failures=0
errors=0
ncases=0
# add_case NAME STATUS(pass|fail|error) MESSAGE LOGFILE
add_case() {
  local name msg body=""
  name="$(printf '%s' "$1" | xml)"
  msg="$(printf '%s' "$3" | xml)"
  [ -n "${4:-}" ] && [ -f "$4" ] && body="$(tail -n 60 "$4" | xml)"
  ncases=$((ncases + 1))
  case "$2" in
    pass) cases+="    <testcase classname=\"gaitproof.nightly\" name=\"$name\"/>"$'\n' ;;
    fail) failures=$((failures + 1))
          cases+="    <testcase classname=\"gaitproof.nightly\" name=\"$name\"><failure message=\"$msg\">$body</failure></testcase>"$'\n' ;;
    *) errors=$((errors + 1))
       cases+="    <testcase classname=\"gaitproof.nightly\" name=\"$name\"><error message=\"$msg\">$body</error></testcase>"$'\n' ;;
  esac
}

regression=0
failed=0
dbs=()
for c in "${campaigns[@]}"; do
  file="$root/campaigns/$c.yaml"
  dir="$night/$c"
  args=(run "$file" --out "$dir" --quiet)
  n="$(episodes_of "$c")"
  if [ "$n" = "?" ] && [ "$budget" = small ]; then
    add_case "$c: run" error "no line for $c in $table (a small budget needs its episode count)" ""
    failed=1
    continue
  fi
  case "$n" in own|"?") ;; *) args+=(--episodes "$n") ;; esac
  [ -n "$threads" ] && args+=(--threads "$threads")
  echo "nightly: $c: ${args[*]}"
  "$exe" "${args[@]}" >"$night/$c.run.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    add_case "$c: run" error "gaitproof run exited $rc" "$night/$c.run.log"
    failed=1
    continue
  fi
  add_case "$c: run" pass "" ""
  dbs+=("$dir/results.db")
  baseline="$baselines/$c.json"
  if [ ! -f "$baseline" ]; then
    add_case "$c: compare with its baseline" error "no baseline $baseline" ""
    failed=1
    continue
  fi
  "$exe" compare "$baseline" "$dir/results.db" --out "$dir" >"$night/$c.compare.log" 2>&1
  rc=$?
  case $rc in
    0) add_case "$c: compare with its baseline" pass "" "" ;;
    1) add_case "$c: compare with its baseline" fail "REGRESSION against $baseline (see $dir/compare.md)" "$night/$c.compare.log"
       regression=1 ;;
    *) add_case "$c: compare with its baseline" error "gaitproof compare exited $rc" "$night/$c.compare.log"
       failed=1 ;;
  esac
done

if [ ${#dbs[@]} -gt 0 ]; then
  "$exe" history append "$history" "${dbs[@]}" >"$night/history.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    add_case "history: append" error "gaitproof history append exited $rc" "$night/history.log"
    failed=1
  else
    "$exe" history report "$history" --out "$out" --replay-pages >>"$night/history.log" 2>&1
    rc=$?
    case $rc in
      0) add_case "history: latest build against the build before" pass "" "" ;;
      1) add_case "history: latest build against the build before" fail "REGRESSION in the history (see $out/nightly.html)" "$night/history.log"
         regression=1 ;;
      *) add_case "history: report" error "gaitproof history report exited $rc" "$night/history.log"
         failed=1 ;;
    esac
  fi
fi

{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuites name=\"gaitproof nightly\" tests=\"$ncases\" failures=\"$failures\" errors=\"$errors\">"
  echo "  <testsuite name=\"gaitproof nightly $stamp\" tests=\"$ncases\" failures=\"$failures\" errors=\"$errors\">"
  printf '%s' "$cases"
  echo "  </testsuite>"
  echo "</testsuites>"
} >"$out/junit.xml.part" && mv "$out/junit.xml.part" "$out/junit.xml"

cat "$night/history.log" 2>/dev/null
echo "nightly: runs in $night; page $out/nightly.html; JUnit $out/junit.xml"
if [ $failed -ne 0 ]; then
  echo "nightly: a step failed (see $out/junit.xml)" >&2
  exit 3
fi
if [ $regression -ne 0 ]; then
  echo "nightly: REGRESSION (see $out/junit.xml)" >&2
  exit 1
fi
echo "nightly: no regression"
exit 0
