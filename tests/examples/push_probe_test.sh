#!/usr/bin/env bash
# The example program runs on the smoke campaign, and the episodes it kept replay.
# Usage: push_probe_test.sh PUSH_PROBE GAITPROOF SOURCE_DIR
set -euo pipefail
probe=$1 gp=$2 src=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$probe" "$src/campaigns/smoke_lipm.yaml" "$dir/probe.db" 4 > "$dir/out.txt"
cat "$dir/out.txt"
[ "$(grep -cE '^ +[0-9.]+ ' "$dir/out.txt")" -eq 4 ] || { echo "expected 4 direction rows"; exit 1; }
n=$(sqlite3 "$dir/probe.db" "select count(*) from episodes")
[ "$n" -ge 4 ] || { echo "expected at least 4 stored episodes, got $n"; exit 1; }
"$gp" replay "$dir/probe.db" --episode 0
"$gp" replay "$dir/probe.db" --episode $((n - 1)) --trace "$dir/last.csv"
[ -s "$dir/last.csv" ]
# A database of chosen episodes is not a campaign to resume or merge.
if "$gp" merge "$dir/m.db" "$dir/probe.db" 2> "$dir/err.txt"; then echo "merge accepted chosen episodes"; exit 1; fi
grep -q "chosen episodes" "$dir/err.txt"
# Bad usage exits 2.
set +e
"$probe" "$src/campaigns/smoke_lipm.yaml.missing" "$dir/x.db"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "missing campaign: exit $rc, expected 2"; exit 1; }
echo "push_probe example: ok"
