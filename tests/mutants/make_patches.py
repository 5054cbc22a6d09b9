#!/usr/bin/env python3
"""Writes tests/mutants/patches/<id>.patch from catalogue.json: each mutant replaces one exact,
unique text of one file of the repository (run from anywhere; refuses a text that is absent or
occurs more than once, naming the mutant)."""
import difflib, json, os, sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
cat = json.load(open(os.path.join(here, "catalogue.json")))
out = os.path.join(here, "patches")
os.makedirs(out, exist_ok=True)
bad = 0
for m in cat["mutants"]:
    path = os.path.join(root, m["file"])
    text = open(path).read()
    n = text.count(m["old"])
    if n != 1:
        print(f"{m['id']}: {m['file']}: the text to mutate occurs {n} times, expected once", file=sys.stderr)
        bad += 1
        continue
    new = text.replace(m["old"], m["new"])
    diff = difflib.unified_diff(text.splitlines(True), new.splitlines(True), "a/" + m["file"], "b/" + m["file"])
    with open(os.path.join(out, m["id"] + ".patch"), "w") as f:
        f.writelines(diff)
sys.exit(2 if bad else 0)
