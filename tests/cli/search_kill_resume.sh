#!/usr/bin/env bash
# A search killed with SIGKILL mid-way and resumed ends with the output of an uninterrupted one:
# the same envelope.csv and an identical export, no row twice.
#
#   tests/cli/search_kill_resume.sh GAITPROOF_EXE REPO_ROOT
set -euo pipefail
exe="$1"
root="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "search_kill_resume: $*" >&2; exit 1; }
campaign="$root/campaigns/smoke_lipm.yaml"
args=(--directions 8 --phases 4 --resolution 0.01 --max-impulse 3 --threads 1 --quiet)
"$exe" envelope "$campaign" --out "$work/whole" "${args[@]}" >/dev/null
stored() { { "$exe" status "$1/results.db" 2>/dev/null || true; } | sed -n 's/^episodes: \([0-9]*\) .*/\1/p'; }
killed=0
for try in 1 2 3 4 5; do
  rm -rf "$work/cut"
  "$exe" envelope "$campaign" --out "$work/cut" "${args[@]}" >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 2000); do
    n=$(stored "$work/cut")
    if [ -n "$n" ] && [ "$n" -ge 20 ]; then break; fi
    sleep 0.005
  done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  if [ ! -f "$work/cut/envelope.csv" ]; then killed=1; break; fi
done
[ "$killed" = 1 ] || fail "the envelope ended before it could be killed, 5 times"
before=$(stored "$work/cut")
"$exe" envelope "$campaign" --out "$work/cut" "${args[@]}" --resume >"$work/resumed.out"
grep -q "resumed: $before episodes read" "$work/resumed.out" || fail "the resumed search did not read the $before stored episodes: $(cat "$work/resumed.out")"
cmp -s "$work/whole/envelope.csv" "$work/cut/envelope.csv" || fail "envelope.csv differs after the kill and resume"
cmp -s <("$exe" export "$work/whole/results.db") <("$exe" export "$work/cut/results.db") || fail "the export differs after the kill and resume"
echo "search_kill_resume: killed at $before stored episodes; the resumed envelope equals the uninterrupted one ($(stored "$work/whole") episodes)"
