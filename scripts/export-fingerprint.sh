#!/usr/bin/env bash
# Runs every shipped campaign for a fixed number of episodes with a given gaitproof binary and
# writes each run's `gaitproof export` to OUT/<campaign>.jsonl: 200 episodes of each LIPM
# campaign, 20 of each GTX-III campaign (per sweep point for sweep campaigns). Two binaries'
# folders compared with `diff -r` show whether a change kept every export bit for bit.
#   scripts/export-fingerprint.sh BINARY OUT [LIPM_EPISODES] [GTX3_EPISODES]
set -euo pipefail
bin="$(realpath "$1")"; out="$2"; lipm_n="${3:-200}"; gtx3_n="${4:-20}"
cd "$(dirname "$0")/.."
mkdir -p "$out"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
for c in campaigns/*.yaml; do
  name="$(basename "$c" .yaml)"
  if grep -q '^plant: *gtx3' "$c"; then n="$gtx3_n"; else n="$lipm_n"; fi
  "$bin" run "$c" --episodes "$n" --out "$work/$name" --quiet > /dev/null
  "$bin" export "$work/$name/results.db" > "$out/$name.jsonl"
  echo "$name: $n episodes, $(wc -l < "$out/$name.jsonl") rows"
done
