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
