#!/usr/bin/env bash
# The bad-input trial (docs/fuzzing.md, "Bad-input trial"): well over 150 hostile or mistaken
# invocations of every command, each under a timeout, and for each: the exit code expected
# (2 for bad input, 3 where the README says a runtime failure, 0 where the input is acceptable),
# the file or option named in the message, no signal, no hang past the timeout, a bounded
# message, and nothing half-written (the refused output absent, no temporary file left).
#
#   scripts/bad-input-trial.sh BINARY [TABLE.md]
#
# Prints a markdown table (also written to TABLE.md when given) and exits 1 if any row fails.
set -uo pipefail
bin="$(realpath "$1")"
table="${2:-}"
root="$(cd "$(dirname "$0")/.." && pwd)"
limit="${TRIAL_TIMEOUT_S:-60}"
W="$(mktemp -d "${TMPDIR:-/tmp}/gaitproof-trial.XXXXXX")"
trap 'rm -rf "$W"' EXIT
cd "$W"
smoke="$root/campaigns/smoke_lipm.yaml"
sens="$root/campaigns/sensitivity_lipm.yaml"
walking="$root/spec/requirements/walking.yaml"
gtx3spec="$root/spec/robots/gtx3.yaml"

# --- fixtures -------------------------------------------------------------------------------
"$bin" run "$smoke" --out "$W/db" --episodes 3 --quiet > /dev/null || { echo "fixture run failed" >&2; exit 1; }
db="$W/db/results.db"
"$bin" envelope "$smoke" --out "$W/env" --directions 2 --phases 1 --resolution 0.1 --max-impulse 3 --quiet > /dev/null \
  || { echo "fixture envelope failed" >&2; exit 1; }
env="$W/env/envelope.json"
ln -s loop "$W/loop"
echo x > "$W/file"
mkdir -p "$W/dir"
"$bin" replay "$db" --episode 0 --trace "$W/trace.csv" > /dev/null

# A campaign: the smoke campaign with absolute paths, `sed` expression $2 applied, into $1.
campaign() { sed -e "s#\.\./spec/#$root/spec/#g" -e "$2" "$smoke" > "$W/$1"; echo "$W/$1"; }
# A GTX-III campaign whose robot is the shipped spec with its URDF replaced by $2.
gtx3_with_urdf() {
  sed -e "s#\.\./spec/#$root/spec/#g" -e 's#^plant: .*#plant: gtx3#' \
      -e "s#^robot: .*#robot: {file: $gtx3spec, override: {multibody: {urdf: $2}}}#" \
      -e 's#^duration_s: .*#duration_s: 1.0#' -e 's#until_s: [0-9.]*#until_s: 1.0#' "$smoke" > "$W/$1"
  echo "$W/$1"
}
urdf="$root/plants/gtx3/gtx3.urdf"
# A URDF: the shipped one with `sed` expression $2 applied, into $1.
urdf_with() { sed -e "$2" "$urdf" > "$W/$1"; echo "$W/$1"; }
python3 - "$W" <<'EOF'
import sys
w = sys.argv[1]
open(w + "/deep_req.yaml", "w").write(
    "confidence: 0.95\nrequirements:\n  - {id: DEEP, stl: \"" + "not " * 100000 + "zmp_margin > 0\", max_failure_probability: 0.01}\n")
open(w + "/deep_paren_req.yaml", "w").write(
    "confidence: 0.95\nrequirements:\n  - {id: DEEP, stl: \"" + "(" * 20000 + "zmp_margin > 0" + ")" * 20000 + "\", max_failure_probability: 0.01}\n")
open(w + "/deep.urdf", "w").write("<robot name='x'>" + "<a>" * 100000 + "</a>" * 100000 + "</robot>\n")
open(w + "/big_field.csv", "w").write("time_s,x\n0," + "1" * (64 << 20) + "\n")
open(w + "/long_word.csv", "w").write("time_s,x\n0," + "a" * 5000 + "\n")
open(w + "/nan_time.csv", "w").write("time_s,x\n0,1\nnan,2\n1,3\n")
open(w + "/twice.csv", "w").write("time_s,x,x\n0,1,-1\n0.5,2,-2\n1,3,-3\n")
open(w + "/crlf.csv", "w").write("time_s,x\r\n0,1\r\n0.5,2\r\n1,3\r\n")
open(w + "/no_time.csv", "w").write("x,y\n0,1\n1,2\n")
open(w + "/ragged.csv", "w").write("time_s,x\n0,1\n1\n")
open(w + "/text.csv", "w").write("time_s,x\n0,abc\n")
open(w + "/one_row.csv", "w").write("time_s,x\n0,1\n")
open(w + "/uneven.csv", "w").write("time_s,x\n0,1\n0.5,2\n2,3\n")
open(w + "/huge.yaml", "w").write("a: [" + "1," * (9 << 20) + "1]\n")
bomb = "".join("%s: &%s [%s]\n" % (c, c, ", ".join(["*" + p] * 10)) for p, c in zip("abcdefgh", "bcdefghi"))
open(w + "/bomb_base.txt", "w").write(bomb)
import json
env = json.load(open(w + "/env/envelope.json"))
for name, value in [("neg", -5.0), ("null", None), ("str", "x"), ("big", 1e300)]:
    e = json.loads(json.dumps(env))
    e["cells"][0]["impulse_max_Ns"] = value
    json.dump(e, open(w + "/env_%s.json" % name, "w"))
e = json.loads(json.dumps(env)); del e["cells"][0]["phase"]; json.dump(e, open(w + "/env_nophase.json", "w"))
e = json.loads(json.dumps(env)); e["cells"] = 5; json.dump(e, open(w + "/env_cells.json", "w"))
open(w + "/env_notjson.json", "w").write("{" * 100000)
EOF
bomb_override="$W/bomb.yaml"
{
  sed -e "s#\.\./spec/#$root/spec/#g" -e '/^robot: /d' "$smoke"
  echo "robot:"
  echo "  file: $gtx3spec"
  echo "  override:"
  echo "    a: &a [x, x, x, x, x, x, x, x, x, x]"
  prev=a
  for c in b c d e f g h i; do
    echo "    $c: &$c [*$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev]"
    prev=$c
  done
} > "$bomb_override"
printf 'name: %s\n' "x" > /dev/null

# --- the cases -------------------------------------------------------------------------------
rows=()
fails=0
n=0
# tcase EXPECTED NAMED CLEAN -- ARGS...: runs BINARY ARGS; NAMED must appear in the output ("-":
# nothing required), CLEAN must not exist afterwards ("-": no output to check).
tcase() {
  local expect="$1" named="$2" clean="$3"
  shift 4
  n=$((n + 1))
  local out="$W/case.out"
  timeout -k 5 "$limit" "$bin" "$@" > "$out" 2>&1 < /dev/null
  local rc=$?
  local verdict=ok why=""
  [ "$rc" = "$expect" ] || { verdict=FAIL; why+=" exit $rc"; }
  [ "$rc" -ge 124 ] && [ "$expect" != 130 ] && { verdict=FAIL; why+=" signal/timeout"; }
  local named_ok=yes
  if [ "$named" != "-" ] && ! grep -qF -- "$named" "$out"; then named_ok=no; verdict=FAIL; why+=" not named"; fi
  local clean_ok=yes
  if [ "$clean" != "-" ] && [ -e "$clean" ]; then clean_ok=no; verdict=FAIL; why+=" left $clean"; fi
  if find "$W" \( -name '*.partial' -o -name '*.part-*' -o -name '.gaitproof.lock' \) -newer "$W/case.stamp" 2>/dev/null | grep -q .; then
    clean_ok=no; verdict=FAIL; why+=" temporary file left"
  fi
  local size
  size=$(wc -c < "$out")
  [ "$expect" = 2 ] && [ "$size" -gt 4096 ] && { verdict=FAIL; why+=" message of $size bytes"; }
  local shown="$*"
  shown="${shown//$W/W}"
  shown="${shown//$root/ROOT}"
  [ ${#shown} -gt 90 ] && shown="${shown:0:87}..."
  shown="${shown//|/\\|}"
  rows+=("| $n | \`$shown\` | $expect | $rc | $named_ok | $clean_ok | $size | $verdict$why |")
  [ "$verdict" = ok ] || fails=$((fails + 1))
  touch "$W/case.stamp"
}
touch "$W/case.stamp"

# 1. Option values, the same on every command (src/cli/options.h).
for cmd in falsify estimate; do
  base=("$cmd" "$smoke" --requirement FALL-01 --quiet --out "$W/o")
  [ "$cmd" = falsify ] && base+=(--budget 1)
  for v in "''" -1 18446744073709551616 1.5 0x10 " 3" abc; do
    val="$v"; [ "$v" = "''" ] && val=""
    tcase 2 --seed "$W/o" -- "${base[@]}" --seed "$val"
  done
  for v in "" -5 0 100000 1e3; do tcase 2 --threads "$W/o" -- "${base[@]}" --threads "$v"; done
  tcase 2 --budget "$W/o" -- "${base[@]}" --budget 99999999999999999999
  tcase 2 --budget "$W/o" -- "${base[@]}" --budget 0
done
for v in nan inf -inf "" 0.6 0; do
  tcase 2 --p0 "$W/o" -- estimate "$smoke" --requirement FALL-01 --quiet --out "$W/o" --p0 "$v"
done
tcase 2 --method "$W/o" -- estimate "$smoke" --requirement FALL-01 --quiet --out "$W/o" --method ""
tcase 2 --per-level "$W/o" -- estimate "$smoke" --requirement FALL-01 --quiet --out "$W/o" --per-level 1
tcase 2 --optimizer "$W/o" -- falsify "$smoke" --requirement FALL-01 --quiet --out "$W/o" --optimizer ""
tcase 2 --requirement "$W/o" -- falsify "$smoke" --requirement "" --quiet --out "$W/o"
tcase 2 --requirement "$W/o" -- falsify "$smoke" --requirement NOPE-01 --quiet --out "$W/o"
envb=(envelope "$smoke" --quiet --out "$W/o")
for v in -5 100000 "" 0; do tcase 2 --threads "$W/o" -- "${envb[@]}" --threads "$v"; done
for v in 1000000000 0 -1 ""; do tcase 2 --directions "$W/o" -- "${envb[@]}" --directions "$v"; done
for v in 2000000000 0 ""; do tcase 2 --phases "$W/o" -- "${envb[@]}" --phases "$v"; done
for v in 1e-17 0 -1 nan ""; do tcase 2 --resolution "$W/o" -- "${envb[@]}" --directions 1 --phases 1 --resolution "$v"; done
for v in 1e9 9 0 -0.1 inf; do tcase 2 --duration "$W/o" -- "${envb[@]}" --duration "$v"; done
for v in 0 -2 nan 1e9; do tcase 2 --max-impulse "$W/o" -- "${envb[@]}" --max-impulse "$v"; done
tcase 2 "key 'sweep'" "$W/o" -- sensitivity "$smoke" --quiet --out "$W/o"
senb=(sensitivity "$sens" --quiet --out "$W/o")
for v in 2000000000 1 0 ""; do tcase 2 --bootstrap "$W/o" -- "${senb[@]}" --bootstrap "$v"; done
for v in -5 100000; do tcase 2 --threads "$W/o" -- "${senb[@]}" --threads "$v"; done
for v in 1 0 20000000; do tcase 2 --size "$W/o" -- "${senb[@]}" --size "$v"; done
for v in 1.5 nan 0; do tcase 2 --confidence "$W/o" -- "${senb[@]}" --confidence "$v"; done
tcase 2 --estimator "$W/o" -- "${senb[@]}" --estimator sobol
tcase 2 --seed "$W/o" -- "${senb[@]}" --seed -1
runb=(run "$smoke" --quiet --out "$W/o")
tcase 2 --out - -- run "$smoke" --quiet --out ""
for v in 0 -1 2000 ""; do tcase 2 --threads "$W/o" -- "${runb[@]}" --threads "$v"; done
for v in 0 -3 1000000000001; do tcase 2 --episodes "$W/o" -- "${runb[@]}" --episodes "$v"; done
for v in -1 9007199254740993 ""; do tcase 2 --seed "$W/o" -- "${runb[@]}" --seed "$v"; done
for v in "" 3/2 a/b; do tcase 2 --shard "$W/o" -- "${runb[@]}" --shard "$v"; done
cerb=(certify "$smoke" --until-decided --quiet --out "$W/o")
for o in "--threads 0" "--look 0" "--max-episodes 0" "--seed -1"; do
  # shellcheck disable=SC2086
  tcase 2 "${o%% *}" "$W/o" -- "${cerb[@]}" $o
done
tcase 2 --out - -- certify "$smoke" --until-decided --quiet --out ""
tcase 2 --episode - -- replay "$db" --episode -1
tcase 2 --episode - -- replay "$db" --episode ""
tcase 2 --episode - -- replay "$db" --episode 99
tcase 2 --trace - -- replay "$db" --episode 0 --trace ""
tcase 2 --cp-threshold "$W/o" -- diff "$db" "$db" --out "$W/o" --cp-threshold nan
tcase 2 --triage-limit "$W/o" -- diff "$db" "$db" --out "$W/o" --triage-limit -1
tcase 2 --threads "$W/o" -- diff "$db" "$db" --out "$W/o" --threads 0
tcase 2 --out - -- diff "$db" "$db" --out ""
tcase 2 --alpha "$W/o" -- compare "$db" "$db" --out "$W/o" --alpha inf
tcase 2 --alpha "$W/o" -- compare "$db" "$db" --out "$W/o" --alpha 1.5
tcase 2 --builds "$W/o" -- history report "$db" --out "$W/o" --builds 0
tcase 2 --labels "$W/o" -- envelope-compare "$env" "$env" --out "$W/o" --labels a,b,c
tcase 2 --formula - -- stl check "$W/trace.csv" --formula ""
tcase 2 --id - -- stl check "$W/trace.csv" --requirements "$walking" --id ""

# 2. The same bad path in every command: exit 2 naming it.
for p in /proc/self "$W/loop" "$W/file/sub"; do
  tcase 2 "$p" - -- run "$smoke" --quiet --episodes 2 --out "$p"
  tcase 2 "$p" - -- envelope "$smoke" --quiet --directions 1 --phases 1 --out "$p"
  tcase 2 "$p" - -- falsify "$smoke" --requirement FALL-01 --budget 1 --quiet --out "$p"
  tcase 2 "$p" - -- estimate "$smoke" --requirement FALL-01 --quiet --out "$p"
  tcase 2 "$p" - -- sensitivity "$sens" --quiet --out "$p"
  tcase 2 "$p" - -- report "$db" --out "$p"
  tcase 2 "$p" - -- compare "$db" "$db" --out "$p"
  tcase 2 "$p" - -- diff "$db" "$db" --out "$p"
  tcase 2 "$p" - -- certify "$smoke" --until-decided --max-episodes 2 --quiet --out "$p"
  tcase 2 "$p" - -- replay "$db" --episode 0 --trace "$p/t.csv"
  tcase 2 "$p" - -- merge "$p/m.db" "$db"
  tcase 2 "$p" - -- history append "$p/h.db" "$db"
  tcase 2 "$p" - -- envelope-compare "$env" "$env" --out "$p"
done
for p in "$W/loop" "$W/file/sub"; do
  tcase 2 "$p" - -- status "$p"
  tcase 2 "$p" - -- export "$p"
  tcase 2 "$p" - -- validate "$p"
  tcase 2 "$p" - -- stl check "$p" --formula "x > 0"
  tcase 2 "$p" "$W/m.db" -- merge "$W/m.db" "$p"
  tcase 2 "$p" "$W/h.db" -- history append "$W/h.db" "$p"
done
tcase 2 "$W/dir" - -- status "$W/dir"
tcase 2 "is a directory" - -- validate "$W/dir"
tcase 2 "$W/file" - -- status "$W/file"
tcase 2 "$W/nope.db" - -- export "$W/nope.db"
tcase 2 "$W/nope.yaml" - -- validate "$W/nope.yaml"
tcase 2 "$W/file" "$W/file.x" -- run "$smoke" --quiet --out "$W/file"
tcase 2 "results.db" - -- run "$smoke" --quiet --out "$W/db"
tcase 2 "$W/db/results.db" - -- merge "$W/db/results.db" "$db"

# 3. Formulas and requirement files: depth and size.
tcase 2 "--formula" - -- stl check "$W/trace.csv" --formula "$(python3 -c 'print("not " * 25000 + "zmp_margin > 0")')"
tcase 2 "--formula" - -- stl check "$W/trace.csv" --formula "$(python3 -c 'print("(" * 20000 + "zmp_margin > 0" + ")" * 20000)')"
tcase 2 "--formula" - -- stl check "$W/trace.csv" --formula "$(python3 -c 'print("zmp_margin > 0 and " * 5000 + "zmp_margin > 0")')"
tcase 2 "deep_req.yaml" - -- stl check "$W/trace.csv" --requirements "$W/deep_req.yaml" --id DEEP
tcase 2 "deep_paren_req.yaml" - -- stl check "$W/trace.csv" --requirements "$W/deep_paren_req.yaml" --id DEEP
deep_campaign="$(campaign deep_campaign.yaml "s#^requirements: .*#requirements: $W/deep_req.yaml#")"
tcase 2 "deep_req.yaml" - -- validate "$deep_campaign"
tcase 2 "deep_req.yaml" "$W/o" -- run "$deep_campaign" --quiet --out "$W/o"
tcase 2 "--formula" - -- stl check "$W/trace.csv" --formula "zmp_margin == 0"
tcase 2 "--formula" - -- stl check "$W/trace.csv" --formula "always[1,0] zmp_margin > 0"

# 4. Traces read by stl check.
tcase 2 "big_field.csv" - -- stl check "$W/big_field.csv" --formula "x > 0"
tcase 2 "long_word.csv:2" - -- stl check "$W/long_word.csv" --formula "x > 0"
tcase 2 "nan_time.csv:3" - -- stl check "$W/nan_time.csv" --formula "x > 0"
tcase 2 "appears twice" - -- stl check "$W/twice.csv" --formula "x > 0"
tcase 0 - - -- stl check "$W/crlf.csv" --formula "x > 0"
tcase 2 "no_time.csv" - -- stl check "$W/no_time.csv" --formula "x > 0"
tcase 2 "ragged.csv:3" - -- stl check "$W/ragged.csv" --formula "x > 0"
tcase 2 "text.csv:2" - -- stl check "$W/text.csv" --formula "x > 0"
tcase 2 "one_row.csv" - -- stl check "$W/one_row.csv" --formula "x > 0"
tcase 2 "uneven.csv" - -- stl check "$W/uneven.csv" --formula "x > 0"
tcase 2 "/dev/zero" - -- stl check /dev/zero --formula "x > 0"
tcase 2 "$W/nope.csv" - -- stl check "$W/nope.csv" --formula "x > 0"

# 5. Campaigns, robot specs and YAML.
tcase 2 "key 'name'" - -- validate "$(campaign dotdot.yaml "s#^name: .*#name: '..'#")"
tcase 2 "key 'name'" - -- validate "$(campaign dot.yaml "s#^name: .*#name: '.'#")"
tcase 2 "key 'name'" - -- validate "$(campaign slash.yaml "s#^name: .*#name: a/b#")"
tcase 2 "key 'name'" "$root/reports/out/.." -- run "$W/dotdot.yaml" --episodes 1 --quiet
tcase 2 "/etc/passwd" - -- validate "$(campaign passwd.yaml "s#^robot: .*#robot: {file: /etc/passwd, override: {mass_kg: 5}}#")"
tcase 2 "/dev/null" - -- validate "$(campaign devnull.yaml "s#^robot: .*#robot: {file: /dev/null, override: {mass_kg: 5}}#")"
tcase 2 "bomb_base.txt" - -- validate "$(campaign bombbase.yaml "s#^robot: .*#robot: {file: $W/bomb_base.txt}#")"
tcase 2 "key 'robot'" - -- validate "$(campaign emptyrobot.yaml "s#^robot: .*#robot: {}#")"
tcase 2 "/dev/zero" - -- validate "$(campaign devzero.yaml "s#^robot: .*#robot: /dev/zero#")"
tcase 2 "bomb.yaml" - -- validate "$bomb_override"
tcase 2 "alias_bomb.yaml" - -- validate "$root/fuzz/corpus/campaign/alias_bomb.yaml"
tcase 2 "map_as_key.yaml" - -- validate "$root/fuzz/corpus/campaign/map_as_key.yaml"
tcase 2 "huge.yaml" - -- validate "$W/huge.yaml"
tcase 2 "/dev/zero" - -- validate /dev/zero
tcase 2 "duration_s" - -- validate "$(campaign longrun.yaml "s#^duration_s: .*#duration_s: 1e9#")"
tcase 2 "episodes" - -- validate "$(campaign noeps.yaml "s#^episodes: .*#episodes: -1#")"
tcase 2 "seed" - -- validate "$(campaign badseed.yaml "s#^seed: .*#seed: -1#")"
tcase 2 "badutf.yaml" - -- validate "$(campaign badutf.yaml "s#^description: .*#description: $(printf '\xff\xfe')#")"

# 6. URDFs (the GTX-III plant), when this build has it.
if "$bin" validate "$(gtx3_with_urdf gtx3_ok.yaml "$urdf")" > /dev/null 2>&1; then
  tcase 2 "loop.urdf" - -- validate "$(gtx3_with_urdf u_loop.yaml "$root/fuzz/corpus/urdf/loop.urdf")"
  tcase 2 "deep.urdf" - -- validate "$(gtx3_with_urdf u_deep.yaml "$W/deep.urdf")"
  tcase 2 "ixx_nan.urdf" - -- validate "$(gtx3_with_urdf u_nan.yaml "$root/fuzz/corpus/urdf/ixx_nan.urdf")"
  tcase 2 "no_geometry.urdf" - -- validate "$(gtx3_with_urdf u_nogeo.yaml "$root/fuzz/corpus/urdf/no_geometry.urdf")"
  tcase 2 "radius.urdf" - -- validate "$(gtx3_with_urdf u_r.yaml "$(urdf_with radius.urdf '0,/radius="[^"]*"/s//radius="-0.01"/')")"
  tcase 2 "radnan.urdf" - -- validate "$(gtx3_with_urdf u_rn.yaml "$(urdf_with radnan.urdf '0,/radius="[^"]*"/s//radius="nan"/')")"
  tcase 2 "mass.urdf" - -- validate "$(gtx3_with_urdf u_m.yaml "$(urdf_with mass.urdf '0,/mass value="[^"]*"/s//mass value="1e308"/')")"
  tcase 2 "heavy.urdf" - -- validate "$(gtx3_with_urdf u_h.yaml "$(urdf_with heavy.urdf '0,/mass value="[^"]*"/s//mass value="28"/')")"
  tcase 2 "ixxneg.urdf" - -- validate "$(gtx3_with_urdf u_i.yaml "$(urdf_with ixxneg.urdf '0,/ixx="[^"]*"/s//ixx="-5"/')")"
  tcase 2 "limits.urdf" - -- validate "$(gtx3_with_urdf u_l.yaml "$(urdf_with limits.urdf '0,/lower="[^"]*" upper="[^"]*"/s//lower="1" upper="-1"/')")"
  tcase 2 "origin.urdf" - -- validate "$(gtx3_with_urdf u_o.yaml "$(urdf_with origin.urdf '0,/xyz="[^"]*"/s//xyz="1e308 0 0"/')")"
  tcase 2 "$W/dir" - -- validate "$(gtx3_with_urdf u_dir.yaml "$W/dir")"
  tcase 2 "$W/nope.urdf" - -- validate "$(gtx3_with_urdf u_none.yaml "$W/nope.urdf")"
  tcase 2 "/dev/zero" - -- validate "$(gtx3_with_urdf u_zero.yaml /dev/zero)"
  tcase 2 "$W/file" - -- validate "$(gtx3_with_urdf u_text.yaml "$W/file")"
fi

# 7. Files read back: envelope.json, databases, baselines.
for k in neg null str big nophase cells notjson; do
  tcase 2 "env_$k.json" "$W/cmp" -- envelope-compare "$env" "$W/env_$k.json" --out "$W/cmp"
done
tcase 2 "$W/nope.json" "$W/cmp" -- envelope-compare "$env" "$W/nope.json" --out "$W/cmp"
cp "$db" "$W/rot.db"
python3 -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute(\"UPDATE episodes SET params_json='xx{' WHERE idx=1\"); c.commit()" "$W/rot.db"
tcase 2 "params_json" - -- export "$W/rot.db"
head -c 3000 "$db" > "$W/trunc.db"
tcase 2 "trunc.db" - -- status "$W/trunc.db"
tcase 2 "trunc.db" - -- report "$W/trunc.db" --out "$W/o"
head -c 100000 /dev/urandom > "$W/random.db" 2>/dev/null
tcase 2 "random.db" - -- export "$W/random.db"
tcase 2 "envelope.json" - -- compare "$env" "$db"
tcase 2 "$root/fuzz/corpus/baseline/number_overflow.json" - -- compare "$root/fuzz/corpus/baseline/number_overflow.json" "$db"
tcase 2 "holds chosen episodes" "$W/m2.db" -- merge "$W/m2.db" "$W/env/results.db"
tcase 0 "stored by envelope" - -- status "$W/env/results.db"

# --- the table ---------------------------------------------------------------------------------
{
  echo "| # | invocation (W: scratch folder, ROOT: repository) | expected | exit | named | nothing left | bytes | verdict |"
  echo "|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "$n invocations, $((n - fails)) as expected, $fails not."
} > "$W/table.md"
cat "$W/table.md"
[ -n "$table" ] && cp "$W/table.md" "$table"
[ "$fails" -eq 0 ]
