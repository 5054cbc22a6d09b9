#!/usr/bin/env bash
# Searches under MPI: `mpirun -np NP gaitproof envelope|falsify|estimate|certify --until-decided` on the smoke campaign must write
# what one process with one thread writes (the same cells, the same falsify.json but for its wall
# time and paths, an identical export of the results database), and a resumed MPI search too.
#
#   tests/mpi/mpirun_search_test.sh GAITPROOF_EXE REPO_ROOT [NP]
set -euo pipefail
exe="$1"
root="$2"
np="${3:-2}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
campaign="$root/campaigns/smoke_lipm.yaml"
mpi=(mpirun --allow-run-as-root --oversubscribe -np "$np")
command -v mpirun >/dev/null || { echo "mpirun_search_test: mpirun not installed" >&2; exit 1; }
fail() { echo "mpirun_search_test: $*" >&2; exit 1; }
# falsify.json without the lines that differ between two runs of one search (wall time, paths).
stable() { grep -v -e '"wall_time_s"' -e '"replay"' "$1"; }

env_args=(--directions 4 --phases 2 --resolution 0.05 --max-impulse 3 --quiet)
"$exe" envelope "$campaign" --out "$work/env1" --threads 1 "${env_args[@]}" >/dev/null
"${mpi[@]}" "$exe" envelope "$campaign" --out "$work/envN" --threads 1 "${env_args[@]}" >"$work/envN.out"
grep -q "$np MPI ranks" "$work/envN.out" || fail "the envelope did not run on $np ranks: $(cat "$work/envN.out")"
cmp -s "$work/env1/envelope.csv" "$work/envN/envelope.csv" || fail "envelope.csv differs under -np $np"
"$exe" export "$work/env1/results.db" >"$work/env1.jsonl"
"$exe" export "$work/envN/results.db" >"$work/envN.jsonl"
test -s "$work/env1.jsonl"
cmp -s "$work/env1.jsonl" "$work/envN.jsonl" || fail "the envelope's export differs under -np $np"

fal_args=(--requirement FALL-01 --budget 60 --seed 3 --minimise-impulse --quiet)
"$exe" falsify "$campaign" --out "$work/fal1" --threads 1 "${fal_args[@]}" >/dev/null
"${mpi[@]}" "$exe" falsify "$campaign" --out "$work/falN" --threads 1 "${fal_args[@]}" >/dev/null
cmp -s <(stable "$work/fal1/falsify.json") <(stable "$work/falN/falsify.json") || fail "falsify.json differs under -np $np"
"$exe" export "$work/fal1/results.db" >"$work/fal1.jsonl"
"$exe" export "$work/falN/results.db" >"$work/falN.jsonl"
cmp -s "$work/fal1.jsonl" "$work/falN.jsonl" || fail "the falsification's export differs under -np $np"

# Cut under MPI, resumed under MPI: the same again.
set +e
"${mpi[@]}" "$exe" falsify "$campaign" --out "$work/falR" --threads 1 "${fal_args[@]}" --stop-after-episodes 20 >/dev/null 2>"$work/cut.err"
code=$?
set -e
[ "$code" -ne 0 ] || fail "the cut search exited 0"
grep -q -- "--resume" "$work/cut.err" || fail "no resume command printed: $(cat "$work/cut.err")"
test ! -e "$work/falR/falsify.json" || fail "an interrupted search wrote falsify.json"
"${mpi[@]}" "$exe" falsify "$campaign" --out "$work/falR" --threads 1 "${fal_args[@]}" --resume >"$work/falR.out"
grep -q "resumed:" "$work/falR.out" || fail "the resumed search read nothing back: $(cat "$work/falR.out")"
cmp -s <(stable "$work/fal1/falsify.json") <(stable "$work/falR/falsify.json") || fail "the resumed falsify.json differs"
cmp -s "$work/fal1.jsonl" <("$exe" export "$work/falR/results.db") || fail "the resumed export differs"
# A rare-event estimate (subset simulation, 3 levels of 40) under MPI: the same estimate and rows.
est_args=(--requirement CP-01 --method subset --per-level 40 --budget 200 --seed 5 --quiet)
"$exe" estimate "$campaign" --out "$work/est1" --threads 1 "${est_args[@]}" >/dev/null || [ $? -eq 3 ]
"${mpi[@]}" "$exe" estimate "$campaign" --out "$work/estN" --threads 1 "${est_args[@]}" >/dev/null || [ $? -eq 3 ]
cmp -s <(stable "$work/est1/estimate.json") <(stable "$work/estN/estimate.json") || fail "estimate.json differs under -np $np"
"$exe" export "$work/est1/results.db" >"$work/est1.jsonl"
test -s "$work/est1.jsonl"
cmp -s "$work/est1.jsonl" <("$exe" export "$work/estN/results.db") || fail "the estimate's export differs under -np $np"

# certify --until-decided under MPI: the same looks, decisions and rows as one process.
cert_args=(--until-decided --look 40 --max-episodes 160 --quiet --json)
set +e
"$exe" certify "$campaign" --out "$work/cert1" --threads 1 "${cert_args[@]}" >/dev/null
code1=$?
"${mpi[@]}" "$exe" certify "$campaign" --out "$work/certN" --threads 1 "${cert_args[@]}" >/dev/null
codeN=$?
set -e
case "$code1" in 0|1|4) ;; *) fail "certify --until-decided exited $code1" ;; esac
[ "$code1" -eq "$codeN" ] || fail "certify --until-decided exited $code1 in one process, $codeN under -np $np"
cmp -s <(grep -v '"database"' "$work/cert1/certificate.json") <(grep -v '"database"' "$work/certN/certificate.json")  \
  || fail "certificate.json differs under -np $np"
"$exe" export "$work/cert1/results.db" >"$work/cert1.jsonl"
test -s "$work/cert1.jsonl"
cmp -s "$work/cert1.jsonl" <("$exe" export "$work/certN/results.db") || fail "the certification's export differs under -np $np"

echo "mpirun_search_test: envelope, falsify, estimate and certify --until-decided under -np $np equal one process ($(wc -l <"$work/env1.jsonl") and $(wc -l <"$work/fal1.jsonl") episodes)"
