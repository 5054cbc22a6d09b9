#!/usr/bin/env bash
# The MPI case CI runs: the smoke campaign under `mpirun -np 2` must export exactly what one
# thread of one process exports, and leave one database (no shard files behind).
#
#   tests/mpi/mpirun_test.sh GAITPROOF_EXE REPO_ROOT [NP]
# Exits non-zero on any difference or failure; exits 0 with a note when the binary has no MPI.
set -euo pipefail
exe="$1"
root="$2"
np="${3:-2}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
campaign="$root/campaigns/smoke_lipm.yaml"

command -v mpirun >/dev/null || { echo "mpirun_test: mpirun not installed" >&2; exit 1; }

"$exe" run "$campaign" --out "$work/one" --threads 1 --quiet >/dev/null
mpirun --allow-run-as-root --oversubscribe -np "$np" "$exe" run "$campaign" --out "$work/mpi" --threads 1 --quiet

test -f "$work/mpi/results.db" || { echo "mpirun_test: no merged results.db" >&2; exit 1; }
if [ -d "$work/mpi/shards" ]; then
  echo "mpirun_test: shard databases left behind: $(ls "$work/mpi/shards")" >&2
  exit 1
fi
"$exe" export "$work/one/results.db" >"$work/one.jsonl"
"$exe" export "$work/mpi/results.db" >"$work/mpi.jsonl"
test -s "$work/one.jsonl"
if ! cmp -s "$work/one.jsonl" "$work/mpi.jsonl"; then
  echo "mpirun_test: the -np $np export differs from the 1-thread export" >&2
  diff <(cut -c1-200 "$work/one.jsonl") <(cut -c1-200 "$work/mpi.jsonl") | head -20 >&2
  exit 1
fi
"$exe" status "$work/mpi/results.db" | grep -q "complete" || { echo "mpirun_test: merged database incomplete" >&2; exit 1; }
# The manifest records the ranks and the MPI library.
if command -v sqlite3 >/dev/null; then
  sqlite3 "$work/mpi/results.db" "SELECT provenance_json FROM manifest" | grep -q "\"mpi_ranks\":$np" ||
    { echo "mpirun_test: the manifest does not record mpi_ranks = $np" >&2; exit 1; }
fi
# Resuming a complete MPI run runs nothing and succeeds.
mpirun --allow-run-as-root --oversubscribe -np "$np" "$exe" run "$campaign" --out "$work/mpi" --threads 1 --quiet --resume >/dev/null
cmp -s "$work/one.jsonl" <("$exe" export "$work/mpi/results.db")
lines=$(wc -l <"$work/one.jsonl")
echo "mpirun_test: -np $np export identical to the 1-thread export ($lines episodes)"

# A sweep under mpirun: the ranks split its rows (points x episodes) like a campaign's.
sed -e 's/^name: .*/name: smoke-sweep/' -e "s#^robot: ../#robot: $root/#" -e "s#^requirements: ../#requirements: $root/#" \
  "$campaign" >"$work/sweep.yaml"
printf 'sweep:\n  - name: zmp_y\n    paths:\n      - robot.limits.zmp_y_m[1]\n      - -robot.limits.zmp_y_m[0]\n    values: [0.015, 0.02, 0.025]\n' >>"$work/sweep.yaml"
"$exe" run "$work/sweep.yaml" --out "$work/sweep1" --threads 1 --quiet >/dev/null
mpirun --allow-run-as-root --oversubscribe -np "$np" "$exe" run "$work/sweep.yaml" --out "$work/sweepN" --threads 1 --quiet >/dev/null
cmp -s <("$exe" export "$work/sweep1/results.db") <("$exe" export "$work/sweepN/results.db") ||
  { echo "mpirun_test: the -np $np sweep export differs from the 1-thread export" >&2; exit 1; }
test -f "$work/sweepN/sweep.html" || { echo "mpirun_test: the MPI sweep wrote no sweep.html" >&2; exit 1; }
echo "mpirun_test: -np $np sweep export identical to the 1-thread export ($("$exe" export "$work/sweep1/results.db" | wc -l) rows)"

# One writer per folder under mpirun too: two jobs started together into one folder, exactly
# one proceeds and the other exits 2 (the lock, or the database the winner left); the winner's
# export is the 1-thread export.
"$exe" run "$root/campaigns/paper_lipm.yaml" --episodes 400 --out "$work/one400" --threads 1 --quiet >/dev/null
"$exe" export "$work/one400/results.db" >"$work/one400.jsonl"
set +e
mpirun --allow-run-as-root --oversubscribe -np "$np" "$exe" run "$root/campaigns/paper_lipm.yaml" --episodes 400 \
  --out "$work/race" --threads 1 --quiet >"$work/race1.log" 2>&1 &
p1=$!
mpirun --allow-run-as-root --oversubscribe -np "$np" "$exe" run "$root/campaigns/paper_lipm.yaml" --episodes 400 \
  --out "$work/race" --threads 1 --quiet >"$work/race2.log" 2>&1 &
p2=$!
wait $p1; c1=$?
wait $p2; c2=$?
set -e
codes=$(printf '%s\n' "$c1" "$c2" | sort | tr '\n' ' ')
if [ "$codes" != "0 2 " ]; then
  echo "mpirun_test: two jobs into one folder exited $c1 and $c2 (expected one 0 and one 2)" >&2
  cat "$work/race1.log" "$work/race2.log" | tail -20 >&2
  exit 1
fi
cmp -s "$work/one400.jsonl" <("$exe" export "$work/race/results.db") ||
  { echo "mpirun_test: the winning job's export differs from the 1-thread export" >&2; exit 1; }
echo "mpirun_test: two jobs into one folder: one ran, the other exited 2"
