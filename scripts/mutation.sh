#!/usr/bin/env bash
# Measures the nightly's power: runs scripts/nightly.sh against each seeded regression of the
# mutant catalogue (tests/mutants/catalogue.json, patches in tests/mutants/patches/) in a scratch
# copy of the source, and writes mutation.json and mutation.html: per mutant, killed or not, by
# which gate, at which budget, and the time taken (docs/nightly.md §6).
#
#   scripts/mutation.sh [--budget small|full] [--out DIR] [--mutants ID,ID] [--kind parameter|code|all]
#                       [--campaigns A,B] [--threads N] [--source DIR]
#
#   --budget B      the nightly's budget (default small)
#   --out DIR       scratch copy, runs, mutation.json and mutation.html (default reports/out/mutation)
#   --mutants IDS   only these mutants (default: every mutant of --kind)
#   --kind K        parameter, code or all (default all)
#   --campaigns     passed to the nightly (default: the nightly's own list)
#   --threads N     passed to the nightly
#   --source DIR    the source tree the scratch copy is made of and whose scripts/nightly.sh runs
#                   (default: this repository; another checkout measures another nightly)
#
# A parameter mutant edits a robot spec or campaign file: the nightly runs the binary of
# $GAITPROOF (default build/src/cli/gaitproof) on the scratch copy's files. A code mutant edits a
# source file: the scratch copy is built incrementally (scratch/build, target gaitproof) and the
# nightly runs that binary. The baselines are the source's reports/baselines, never the
# scratch's. Outcomes: killed (the nightly exited 1; the gates that caught it are read from each
# campaign's compare.json), survived (exit 0), not judged (a comparison refused or a run failed:
# the nightly exited 3), build failed (the mutant does not compile). Exit 0 when every mutant was
# run, 2 on bad usage, 3 when the scratch copy cannot be made.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

budget=small
out="$root/reports/out/mutation"
only=""
kind=all
campaigns=""
threads=""
source="$root"
while [ $# -gt 0 ]; do
  case "$1" in
    --budget) budget="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --mutants) only="${2:-}"; shift 2 ;;
    --kind) kind="${2:-}"; shift 2 ;;
    --campaigns) campaigns="${2:-}"; shift 2 ;;
    --threads) threads="${2:-}"; shift 2 ;;
    --source) source="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "mutation: unknown argument '$1' (expected --budget, --out, --mutants, --kind, --campaigns, --threads, --source)" >&2; exit 2 ;;
  esac
done
case "$budget" in small|full) ;; *) echo "mutation: --budget: expected small or full, got '$budget'" >&2; exit 2 ;; esac
case "$kind" in parameter|code|all) ;; *) echo "mutation: --kind: expected parameter, code or all, got '$kind'" >&2; exit 2 ;; esac
[ -f "$source/scripts/nightly.sh" ] || { echo "mutation: --source: $source has no scripts/nightly.sh" >&2; exit 2; }
catalogue="$root/tests/mutants/catalogue.json"
[ -f "$catalogue" ] || { echo "mutation: no catalogue $catalogue" >&2; exit 3; }
exe="${GAITPROOF:-$root/build/src/cli/gaitproof}"
[ -x "$exe" ] || { echo "mutation: no gaitproof binary $exe (set GAITPROOF or build)" >&2; exit 3; }
source="$(cd "$source" && pwd)"

# The mutants to run: "id kind" lines.
list="$(python3 - "$catalogue" "$kind" "$only" <<'PY'
import json, sys
cat = json.load(open(sys.argv[1]))
kind, only = sys.argv[2], [x for x in sys.argv[3].split(",") if x]
ids = {m["id"] for m in cat["mutants"]}
for x in only:
    if x not in ids:
        print(f"mutation: --mutants: no mutant '{x}' in the catalogue", file=sys.stderr); sys.exit(2)
for m in cat["mutants"]:
    if (kind == "all" or m["kind"] == kind) and (not only or m["id"] in only):
        print(m["id"], m["kind"])
PY
)" || exit 2

mkdir -p "$out" || { echo "mutation: cannot create $out" >&2; exit 3; }
scratch="$out/scratch"
rm -rf "$scratch.src"
mkdir -p "$scratch.src"
# A clean copy of the source (no build, no outputs), kept pristine; each mutant runs on a copy.
( cd "$source" && git ls-files -z 2>/dev/null | xargs -0 tar -cf - ) | tar -xf - -C "$scratch.src" ||
  { echo "mutation: cannot copy $source" >&2; exit 3; }

results="$out/results.tsv"
: >"$results"
nightly_args=(--budget "$budget")
[ -n "$campaigns" ] && nightly_args+=(--campaigns "$campaigns")
[ -n "$threads" ] && nightly_args+=(--threads "$threads")
export GAITPROOF_BASELINES="$source/reports/baselines"

while read -r id mkind; do
  [ -n "$id" ] || continue
  patch_file="$root/tests/mutants/patches/$id.patch"
  runs="$out/runs/$id"
  rm -rf "$runs"
  mkdir -p "$runs"
  start=$(date +%s.%N)
  # Copy the pristine tree over the scratch one (keeping scratch/build for incremental builds).
  mkdir -p "$scratch"
  ( cd "$scratch.src" && tar -cf - . ) | tar -xf - -C "$scratch"
  if ! patch -s -p1 -d "$scratch" <"$patch_file" >"$runs/patch.log" 2>&1; then
    printf '%s\t%s\tbuild failed\t\t%s\n' "$id" "$mkind" "0" >>"$results"
    continue
  fi
  bin="$exe"
  outcome=""
  if [ "$mkind" = code ]; then
    # tar restores the pristine file's old time stamp: touch what the last code mutant changed
    # and what this one changes, so that make rebuilds both.
    this_file="$(sed -n 's|^+++ b/||p' "$patch_file" | head -1)"
    [ -n "${last_code_file:-}" ] && touch "$scratch/$last_code_file"
    touch "$scratch/$this_file"
    last_code_file="$this_file"
    if ! { cmake -S "$scratch" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release \
             -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache >"$runs/build.log" 2>&1 &&
           cmake --build "$scratch/build" -j2 --target gaitproof >>"$runs/build.log" 2>&1; }; then
      outcome="build failed"
    fi
    bin="$scratch/build/src/cli/gaitproof"
  fi
  rc=""
  if [ -z "$outcome" ]; then
    GAITPROOF="$bin" bash "$scratch/scripts/nightly.sh" "${nightly_args[@]}" --out "$runs" >"$runs/nightly.log" 2>&1
    rc=$?
    case $rc in
      0) outcome="survived" ;;
      1) outcome="killed" ;;
      *) outcome="not judged" ;;
    esac
  fi
  end=$(date +%s.%N)
  gates="$(python3 - "$runs" <<'PY'
import glob, json, sys
caught = []
for f in sorted(glob.glob(sys.argv[1] + "/*/*/compare.json")):
    j = json.load(open(f))
    for g, v in j.get("gates", {}).items():
        if v: caught.append(f"{j['campaign']}:{g}")
print(",".join(caught))
PY
)"
  secs=$(python3 -c "print(round($end - $start, 1))")
  printf '%s\t%s\t%s\t%s\t%s\n' "$id" "$mkind" "$outcome" "$gates" "$secs" >>"$results"
  echo "mutation: $id ($mkind): $outcome${gates:+ by $gates} in ${secs} s"
done <<<"$list"

python3 - "$catalogue" "$results" "$out" "$budget" "$source" <<'PY'
import html, json, sys
cat = {m["id"]: m for m in json.load(open(sys.argv[1]))["mutants"]}
out, budget, source = sys.argv[3], sys.argv[4], sys.argv[5]
rows = []
for line in open(sys.argv[2]):
    id_, kind, outcome, gates, secs = line.rstrip("\n").split("\t")
    m = cat[id_]
    rows.append({"id": id_, "kind": kind, "plants": m["plants"], "file": m["file"], "why": m["why"],
                 "outcome": outcome, "killed": outcome == "killed",
                 "gates": [g for g in gates.split(",") if g], "budget": budget, "seconds": float(secs)})
killed = sum(r["killed"] for r in rows)
doc = {"format": "gaitproof-mutation-1", "budget": budget, "source": source,
       "mutants": rows, "killed": killed, "run": len(rows)}
json.dump(doc, open(out + "/mutation.json", "w"), indent=1)
def cls(o): return {"killed": "pass", "survived": "fail"}.get(o, "open")
with open(out + "/mutation.html", "w") as f:
    f.write("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>gaitproof mutation</title>"
            "<style>body{font-family:sans-serif;margin:24px auto;max-width:1100px}table{border-collapse:collapse;font-size:13px}"
            "td,th{border:1px solid #ccc;padding:3px 7px;text-align:left}.pass{color:#1b7f3b}.fail{color:#b00020;font-weight:bold}"
            ".open{color:#8a6d00}</style></head><body>\n")
    f.write(f"<h1>gaitproof mutation: {killed} of {len(rows)} mutants killed at --budget {html.escape(budget)}</h1>\n")
    for kind in ("parameter", "code"):
        sub = [r for r in rows if r["kind"] == kind]
        if sub: f.write(f"<p>{kind}: {sum(r['killed'] for r in sub)} of {len(sub)} killed.</p>\n")
    f.write("<table><tr><th>mutant</th><th>kind</th><th>plants</th><th>what</th><th>outcome</th><th>caught by</th><th>seconds</th></tr>\n")
    for r in rows:
        f.write(f"<tr><td><code>{html.escape(r['id'])}</code></td><td>{r['kind']}</td><td>{','.join(r['plants'])}</td>"
                f"<td>{html.escape(r['why'])}</td><td class=\"{cls(r['outcome'])}\">{html.escape(r['outcome'])}</td>"
                f"<td>{html.escape(', '.join(r['gates']))}</td><td>{r['seconds']}</td></tr>\n")
    f.write("</table></body></html>\n")
print(f"mutation: {killed} of {len(rows)} killed; {out}/mutation.json, {out}/mutation.html")
PY
