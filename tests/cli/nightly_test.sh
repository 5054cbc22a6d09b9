#!/usr/bin/env bash
# scripts/nightly.sh end to end at its smallest budget: two nights into one history (the second
# paired with the first), the page, the JUnit file, exit 0; then one campaign against a baseline
# it falls short of (the closed-loop baseline given to the open-loop campaign): exit 1, the
# failure in the JUnit file; bad usage exits 2.
#
#   tests/cli/nightly_test.sh GAITPROOF_EXE REPO_ROOT
set -euo pipefail
exe="$1"
root="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export GAITPROOF="$exe"
# The shipped campaign list at fewer episodes than scripts/nightly.campaigns' small budget (which
# is sized for power, docs/nightly.md §5): the test checks the plumbing, not the power.
printf '%s\n' "# test list" "paper_lipm 100 1000" "paper_lipm_open_loop 100 1000" \
  "paper_gtx3 6 own" "paper_gtx3_open_loop 6 own" >"$work/campaigns.list"
export GAITPROOF_NIGHTLY_CAMPAIGNS="$work/campaigns.list"

fail() { echo "nightly_test: $*" >&2; exit 1; }

for night in 1 2; do
  rc=0
  bash "$root/scripts/nightly.sh" --budget small --out "$work/nightly" --threads 2 >"$work/night$night.log" 2>&1 || rc=$?
  [ $rc -eq 0 ] || { cat "$work/night$night.log"; fail "night $night exited $rc, expected 0"; }
done
test -s "$work/nightly/nightly.html" || fail "no nightly.html"
test -s "$work/nightly/junit.xml" || fail "no junit.xml"
if command -v xmllint >/dev/null 2>&1; then xmllint --noout "$work/nightly/junit.xml" || fail "junit.xml is not well-formed"; fi
grep -q 'tests="9" failures="0" errors="0"' "$work/nightly/junit.xml" || { cat "$work/nightly/junit.xml"; fail "expected 9 passing test cases"; }
python3 - "$work/nightly/nightly.json" <<'PY' || fail "nightly.json does not hold the two builds of the four campaigns"
import json, sys
j = json.load(open(sys.argv[1]))
names = sorted(c["campaign"] for c in j["campaigns"])
assert names == ["paper-gtx3", "paper-gtx3-open-loop", "paper-lipm", "paper-lipm-open-loop"], names
for c in j["campaigns"]:
    assert c["builds"] == 2, c
    assert c["latest"]["build"] == 2 and c["latest"]["comparable"] and c["latest"]["paired"], c
    assert c["flagged_builds"] == [], c
PY
if command -v chromium >/dev/null 2>&1; then
  bash "$root/tests/report/render_report.sh" "$(dirname "$(dirname "$(dirname "$exe")")")" \
    "$work/nightly/nightly.html" "$work/nightly.png" || fail "nightly.html does not render cleanly"
fi

# A regression: the open-loop campaign against the closed-loop baseline.
mkdir -p "$work/baselines"
cp "$root/reports/baselines/paper_lipm.json" "$work/baselines/paper_lipm_open_loop.json"
rc=0
GAITPROOF_BASELINES="$work/baselines" bash "$root/scripts/nightly.sh" --budget small --out "$work/regress" \
  --campaigns paper_lipm_open_loop --threads 2 >"$work/regress.log" 2>&1 || rc=$?
[ $rc -eq 1 ] || { cat "$work/regress.log"; fail "a regression exited $rc, expected 1"; }
grep -q '<failure message="REGRESSION against' "$work/regress/junit.xml" || fail "the regression is not in junit.xml"
# Every replay page nightly.html links was written (history report --replay-pages); the open
# loop's failing episodes are linked when this build makes pages.
for page in "$work/nightly/nightly.html" "$work/regress/nightly.html"; do
  for href in $(grep -o 'href="replay/[^"]*"' "$page" | sed 's/^href="//; s/"$//'); do
    test -s "$(dirname "$page")/$href" || fail "$page links $href, which was not written"
  done
done
if "$exe" replay --help 2>&1 | grep -q -- '--html-dir' && [ -d "$root/web/node_modules" ]; then
  grep -q 'href="replay/paper-lipm-open-loop/episode-' "$work/regress/nightly.html" ||
    fail "the regression night's failing episodes link no replay page"
fi

rc=0
bash "$root/scripts/nightly.sh" --budget tiny --out "$work/bad" >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "--budget tiny exited $rc, expected 2"
echo "nightly_test: two nights recorded and paired, page and JUnit written, a regression exits 1"
