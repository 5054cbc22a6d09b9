#!/usr/bin/env bash
# Regenerates the envelopes the stress campaigns draw from (campaigns/envelopes/*.json): the
# closed loop's push-recovery envelope on each plant, measured on the paper's protocol (whose
# trigger the stress campaigns share), on the grid docs/search.md uses (24 directions x 4 phases).
#   scripts/stress-envelopes.sh [lipm] [gtx3]        (default: both)
# GAITPROOF names the binary (default ./build/src/cli/gaitproof), THREADS the worker threads
# (default: all cores). Each envelope.json is copied as `gaitproof envelope` writes it; a
# campaign holds only its cells' boundaries (directions, phases, pulse length, impulse_max_Ns),
# so a regenerated file with the same boundaries leaves the stress campaigns' hashes unchanged.
set -euo pipefail
gp=${GAITPROOF:-./build/src/cli/gaitproof}
root=$(cd "$(dirname "$0")/.." && pwd)
plants=${*:-lipm gtx3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in $plants; do
  case $p in lipm|gtx3) ;; *) echo "stress-envelopes.sh: unknown plant '$p' (expected lipm or gtx3)" >&2; exit 2;; esac
  "$gp" envelope "$root/campaigns/paper_$p.yaml" --directions 24 --phases 4 --threads "${THREADS:-0}" \
    --quiet --out "$tmp/$p" > "$tmp/$p.log"
  cp "$tmp/$p/envelope.json" "$root/campaigns/envelopes/${p}_closed_loop.json"
  echo "campaigns/envelopes/${p}_closed_loop.json: $(tail -1 "$tmp/$p.log")"
done
