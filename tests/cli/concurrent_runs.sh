#!/usr/bin/env bash
# One writer per output folder: PAIRS times, two `gaitproof run` (and then two `run --resume`)
# start at once into one --out. Every time exactly one proceeds and the other exits 2 at once,
# naming the other process and the folder; the winner's export equals that of an uninterrupted
# run (the committed smoke export, first EPISODES lines).
#
#   tests/cli/concurrent_runs.sh GAITPROOF_EXE REPO_ROOT [PAIRS [RESUME_PAIRS]]
set -uo pipefail
exe="$1"
root="$2"
pairs="${3:-20}"
episodes=4
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
campaign="$root/campaigns/smoke_lipm.yaml"
head -n "$episodes" "$root/tests/engine/data/smoke_lipm.export.jsonl" > "$work/expected.jsonl"

one=0
fail=0
check_pair() {  # label dir rc_a rc_b out_a out_b
  local label="$1" dir="$2" ra="$3" rb="$4" oa="$5" ob="$6" loser_out
  if [[ "$ra" == 0 && "$rb" == 2 ]]; then
    loser_out="$ob"
  elif [[ "$ra" == 2 && "$rb" == 0 ]]; then
    loser_out="$oa"
  else
    echo "$label: exit codes $ra and $rb (expected one 0 and one 2)"; cat "$oa" "$ob"; fail=1; return
  fi
  # The loser names the other process (or, when it came after the winner had finished, the
  # database that now exists) and the folder.
  if ! grep -q "$dir" "$loser_out" || ! grep -Eq "pid [0-9]+|already exists" "$loser_out"; then
    echo "$label: the refused run does not name the other process and the folder:"; cat "$loser_out"; fail=1; return
  fi
  if ! "$exe" export "$dir/results.db" > "$dir.export" 2>/dev/null || ! cmp -s "$dir.export" "$work/expected.jsonl"; then
    echo "$label: the winner's export differs from an uninterrupted run's"; fail=1; return
  fi
  if ls -A "$dir" | grep -q '\.part'; then echo "$label: a .part file is left in $dir"; fail=1; return; fi
  one=$((one + 1))
}

for i in $(seq 1 "$pairs"); do
  d="$work/run$i"
  "$exe" run "$campaign" --out "$d" --episodes "$episodes" --threads 1 --quiet > "$work/a$i" 2>&1 &
  pa=$!
  "$exe" run "$campaign" --out "$d" --episodes "$episodes" --threads 1 --quiet > "$work/b$i" 2>&1 &
  pb=$!
  wait "$pa"; ra=$?
  wait "$pb"; rb=$?
  check_pair "pair $i (run)" "$d" "$ra" "$rb" "$work/a$i" "$work/b$i"
done
runs_ok=$one

# Two --resume at once into a folder holding an interrupted run. The run (RESUME_EPISODES, about
# a second on one core in a Release build) is stopped with SIGTERM once it has committed its first
# batch, so the interrupt always lands before it finishes (a background job of a script ignores
# SIGINT until the program installs its handler, and a sanitizer build starts slowly); an
# interrupted run that nevertheless completed is tried again, so the pair always tests a resume
# with work left.
one=0
resume_pairs="${4:-5}"
resume_episodes=120
"$exe" run "$campaign" --out "$work/uninterrupted" --episodes "$resume_episodes" --threads 1 --quiet > /dev/null 2>&1
"$exe" export "$work/uninterrupted/results.db" > "$work/expected.jsonl"
if ! head -n 24 "$work/expected.jsonl" | cmp -s - "$root/tests/engine/data/smoke_lipm.export.jsonl"; then
  echo "the uninterrupted $resume_episodes-episode run does not begin with the committed smoke export"; fail=1
fi
for i in $(seq 1 "$resume_pairs"); do
  d="$work/resume$i"
  for attempt in 1 2 3 4 5; do
    rm -rf "$d"
    "$exe" run "$campaign" --out "$d" --episodes "$resume_episodes" --threads 1 --quiet > /dev/null 2>&1 &
    pk=$!
    for _ in $(seq 1 600); do  # up to 30 s for the first committed batch
      [ -f "$d/results.db" ] && [ "$("$exe" export "$d/results.db" 2>/dev/null | wc -l)" -gt 0 ] && break
      kill -0 "$pk" 2>/dev/null || break
      sleep 0.05
    done
    kill -TERM "$pk" 2>/dev/null  # the episodes in flight finish and are committed, the rest is absent
    wait "$pk"
    kept=$("$exe" export "$d/results.db" 2>/dev/null | wc -l)
    (( kept < resume_episodes )) && break
  done
  if (( kept >= resume_episodes )); then
    echo "pair $i (resume): five interrupted runs all completed; nothing was left to resume"; fail=1; continue
  fi
  resume_args=(run "$campaign" --out "$d" --episodes "$resume_episodes" --threads 1 --quiet --resume)
  "$exe" "${resume_args[@]}" > "$work/ra$i" 2>&1 &
  pa=$!
  "$exe" "${resume_args[@]}" > "$work/rb$i" 2>&1 &
  pb=$!
  wait "$pa"; ra=$?
  wait "$pb"; rb=$?
  check_pair "pair $i (resume, $kept of $resume_episodes kept)" "$d" "$ra" "$rb" "$work/ra$i" "$work/rb$i"
done
echo "concurrent_runs: run: exactly one proceeded in $runs_ok of $pairs pairs; resume: in $one of $resume_pairs pairs"
[[ "$fail" == 0 && "$runs_ok" == "$pairs" && "$one" == "$resume_pairs" ]]
