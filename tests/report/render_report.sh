#!/usr/bin/env bash
# Browser check of the HTML report (run by CI): opens report.html in Debian's headless Chromium,
# fails on any console error, and fails when the screenshot is blank (too few non-white pixels
# or colours). Needs the `chromium` package and python3 (standard library only).
#
#   tests/report/render_report.sh [BUILD_DIR] [REPORT.html] [SCREENSHOT.png]
#
# Without REPORT.html it runs the report test that writes BUILD_DIR/report_render/report.html.
# `--self-test` checks that the checker itself rejects a blank page and a page with a script
# error, so that a passing run means something.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if ! command -v chromium >/dev/null 2>&1; then
  echo "render_report: chromium is not installed (apt-get install -y chromium)" >&2
  exit 2
fi

# check_page HTML PNG: renders HTML to PNG; non-zero when the page logs a console error or the
# screenshot is blank.
check_page() {
  local html="$1" png="$2"
  local profile log
  profile="$(mktemp -d)"
  log="$(mktemp)"
  rm -f "$png"
  timeout 180 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --enable-logging=stderr --v=0 \
    --screenshot="$png" --window-size=1200,3000 "file://$(realpath "$html")" 2>"$log" >/dev/null || true
  rm -rf "$profile"
  local status=0
  if grep -E "Uncaught|ERROR:CONSOLE|CONSOLE\([0-9]+\)\] \"(Uncaught|Error)" "$log" >&2; then
    echo "render_report: console errors while rendering $html" >&2
    status=1
  fi
  rm -f "$log"
  if [ ! -s "$png" ]; then
    echo "render_report: no screenshot written for $html" >&2
    return 1
  fi
  if ! python3 - "$png" <<'PY'
import struct, sys, zlib

path = sys.argv[1]
data = open(path, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit("not a PNG: " + path)
pos, idat, width, height, depth, ctype = 8, b"", 0, 0, 0, 0
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    chunk = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR":
        width, height, depth, ctype = struct.unpack(">IIBB", chunk[:10])
    elif kind == b"IDAT":
        idat += chunk
    pos += 12 + length
if depth != 8 or ctype not in (2, 6):
    sys.exit("unsupported PNG format (depth %d, colour type %d)" % (depth, ctype))
bpp = 3 if ctype == 2 else 4
raw = zlib.decompress(idat)
stride = width * bpp
prev = bytearray(stride)
colours, non_white, i = set(), 0, 0
for y in range(height):
    f = raw[i]
    line = bytearray(raw[i + 1:i + 1 + stride])
    i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b = prev[x]
        c = prev[x - bpp] if x >= bpp else 0
        if f == 1:
            line[x] = (line[x] + a) & 255
        elif f == 2:
            line[x] = (line[x] + b) & 255
        elif f == 3:
            line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
    prev = line
    for x in range(0, stride, bpp * 2):  # every other pixel is plenty
        px = bytes(line[x:x + 3])
        colours.add(px)
        if px != b"\xff\xff\xff":
            non_white += 1
total = width * height // 2
fraction = non_white / max(1, total)
print("render_report: %dx%d screenshot, %d distinct colours, %.1f %% non-white"
      % (width, height, len(colours), 100 * fraction))
if len(colours) < 16 or fraction < 0.02:
    sys.exit("render_report: the screenshot looks blank")
PY
  then
    status=1
  fi
  return $status
}

if [ "${1:-}" = "--self-test" ]; then
  dir="$(mktemp -d)"
  printf '<!DOCTYPE html><html><body></body></html>\n' >"$dir/blank.html"
  # Colourful enough to pass the blank check: only the console check can reject it.
  printf '<!DOCTYPE html><html><body><div style="width:1100px;height:2800px;%s"></div><script>undefined_function();</script></body></html>\n' \
    "background:linear-gradient(red,blue)" >"$dir/error.html"
  failures=0
  if check_page "$dir/blank.html" "$dir/blank.png" 2>/dev/null; then
    echo "render_report self-test: a blank page passed" >&2
    failures=1
  fi
  if check_page "$dir/error.html" "$dir/error.png"; then
    echo "render_report self-test: a page with a script error passed" >&2
    failures=1
  fi
  rm -rf "$dir"
  [ $failures -eq 0 ] && echo "render_report self-test: the checker rejects blank and erroring pages"
  exit $failures
fi

build="${1:-build}"
report="${2:-}"
shot="${3:-$build/report_render/report.png}"
if [ -z "$report" ]; then
  "$build/tests/tests_report" \
    "report writes a self-contained HTML report with labelled figures and the summaries" >/dev/null
  report="$build/report_render/report.html"
fi
[ -f "$report" ] || { echo "render_report: $report not found" >&2; exit 2; }
mkdir -p "$(dirname "$shot")"
check_page "$report" "$shot"
echo "render_report: $report renders without console errors; screenshot $shot"
