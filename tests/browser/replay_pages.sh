#!/usr/bin/env bash
# The replay pages end to end (docs/replay.md):
#   replay_pages.sh GAITPROOF SOURCE_DIR MODE
# gtx3, lipm: a fallen episode's page in headless Chromium (tests/browser/replay_page_test.mjs);
# diff: the same episode on both plants on one page; links: every replay link of report.html
# points at a page that the printed command writes; bad-input: exit 2, nothing written.
# Exit 77 (skipped, with the reason) when node, Chromium or web/node_modules is absent.
set -euo pipefail
bin="$1"; src="$2"; mode="$3"
skip() { echo "SKIPPED: $*"; exit 77; }
command -v node > /dev/null || skip "node not found"
if [ "$mode" != "bad-input" ] && [ "$mode" != "links" ]; then
  [ -x "${CHROMIUM:-/usr/bin/chromium}" ] || skip "chromium not found (scripts/setup.sh installs it)"
  [ -d "$src/web/node_modules/playwright-core" ] || skip "web/node_modules/playwright-core missing (scripts/setup.sh)"
fi
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

run_campaign() {  # PLANT: runs tests/browser/push_PLANT.yaml into $work/PLANT
  "$bin" run "$src/tests/browser/push_$1.yaml" --out "$work/$1" --quiet > /dev/null
}
first_fall() {  # DB: the index of its first fallen episode
  "$bin" export "$1" | node -e '
    const lines = require("fs").readFileSync(0, "utf8").trim().split("\n").map(JSON.parse);
    const f = lines.find((r) => r.fell);
    if (!f) { console.error("no fallen episode"); process.exit(1); }
    console.log(f.index);'
}
page_test() { node "$src/tests/browser/replay_page_test.mjs" "$@"; }

case "$mode" in
  gtx3|lipm)
    run_campaign "$mode"
    i="$(first_fall "$work/$mode/results.db")"
    "$bin" replay "$work/$mode/results.db" --episode "$i" --html "$work/page.html" > /dev/null
    page_test "$work/page.html" --runs 1 ${GAITPROOF_SHOTS:+--shots "$GAITPROOF_SHOTS"}
    ;;
  diff)
    run_campaign lipm
    run_campaign gtx3
    i="$(first_fall "$work/gtx3/results.db")"
    "$bin" replay "$work/gtx3/results.db" --episode "$i" --against "$work/lipm/results.db" --html "$work/diff.html" > /dev/null
    page_test "$work/diff.html" --runs 2 ${GAITPROOF_SHOTS:+--shots "$GAITPROOF_SHOTS"}
    ;;
  links)
    "$bin" run "$src/campaigns/smoke_lipm.yaml" --episodes 12 --out "$work/smoke" --quiet > /dev/null
    "$bin" report "$work/smoke/results.db" --out "$work/report" > "$work/report.out" || true
    cmd="$(sed -n 's/^replay pages (linked from report.html): //p' "$work/report.out")"
    if [ -z "$cmd" ]; then
      grep -q 'href="replay/' "$work/report/report.html" && fail "report.html links replay pages but printed no command"
      skip "this build has no replay page (report.html links none)"
    fi
    # Before the command: the links name pages not yet made; the command makes every one.
    ${cmd/#gaitproof/$bin} > /dev/null
    n=0
    for href in $(grep -o 'href="replay/[^"]*"' "$work/report/report.html" | sed 's/^href="//; s/"$//' | sort -u); do
      [ -s "$work/report/$href" ] || fail "report.html links $href, which the printed command did not write"
      n=$((n + 1))
    done
    [ "$n" -gt 0 ] || fail "report.html links no replay page"
    echo "$n replay links, each a written page"
    ;;
  bad-input)
    run_campaign lipm
    db="$work/lipm/results.db"
    expect2() {  # WHAT ARGS...: exit 2, an error naming WHAT, no page written
      local what="$1"; shift
      set +e; "$bin" replay "$@" > "$work/out" 2> "$work/err"; local rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "replay $* exited $rc, expected 2 ($(cat "$work/err"))"
      grep -qF -- "$what" "$work/err" || fail "replay $*: the error does not name $what: $(cat "$work/err")"
      [ -z "$(find "$work" -name '*.html')" ] || fail "replay $* left a page behind"
    }
    expect2 "--episode 99" "$db" --episode 99 --html "$work/p.html"
    expect2 "$work/nofolder" "$db" --episode 0 --html "$work/nofolder/p.html"
    expect2 "$work/lipm" "$db" --episode 0 --html "$work/lipm"
    "$bin" run "$src/tests/browser/push_lipm.yaml" --episodes 1 --out "$work/one" --quiet > /dev/null
    expect2 "$work/one/results.db" "$db" --episode 1 --against "$work/one/results.db" --html "$work/p.html"
    expect2 "--episodes 7" "$db" --episodes 0,7 --html-dir "$work/pages"
    [ ! -e "$work/pages" ] || fail "a refused --episodes list made its folder"
    echo "bad input: exit 2 naming it, nothing written"
    # The trace CSV in PlotJuggler's CSV loader conventions: a header, the time column first and
    # increasing, every row as wide as the header.
    "$bin" replay "$db" --episode 0 --trace "$work/trace.csv" > /dev/null
    node -e '
      const rows = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n").map((l) => l.split(","));
      const head = rows[0];
      if (head[0] !== "t") throw new Error("first column " + head[0] + ", expected t");
      for (const c of ["base_x_W", "q_r_knee"]) if (head.includes(c)) throw new Error("a LIPM trace has " + c);
      for (const c of ["com_z_W", "foot_r_x_W", "foot_l_contact"]) if (!head.includes(c)) throw new Error("no column " + c);
      let last = -Infinity;
      for (const r of rows.slice(1)) {
        if (r.length !== head.length) throw new Error("a row of " + r.length + " cells under " + head.length + " names");
        const t = Number(r[0]);
        if (!(t > last)) throw new Error("t not increasing at " + r[0]);
        last = t;
      }
      console.log("trace CSV: " + (rows.length - 1) + " rows of " + head.length + " columns, t first and increasing");
    ' "$work/trace.csv"
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
