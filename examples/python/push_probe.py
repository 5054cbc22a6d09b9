#!/usr/bin/env python3
"""Example: gaitproof from Python (examples/push_probe.cc, in Python).

For a few push directions, finds by bisection the largest impulse the controller survives when
pushed once, at mid-step of the step that begins at the campaign's first push trigger, using
the Python module (docs/python.md): load a campaign, build scenarios, run them, read the fall
verdict. Every episode is kept in a results database, so any one of them replays with
`gaitproof replay DB --episode I --trace FILE.csv` (or gaitproof.replay(DB, I)).

    push_probe.py CAMPAIGN.yaml OUT.db [DIRECTIONS]

The campaign's first fault must be a push (e.g. campaigns/smoke_lipm.yaml).
"""
import math
import sys

import gaitproof as gp


def main(argv):
    if len(argv) < 3:
        print(f"usage: {argv[0]} CAMPAIGN.yaml OUT.db [DIRECTIONS]", file=sys.stderr)
        return 2
    campaign, db = argv[1], argv[2]
    directions = int(argv[3]) if len(argv) > 3 else 4
    session = gp.Session.load(campaign, label="example:push_probe")
    box = session.box()
    first = box[box["fault"] == 0]
    if first.empty or not first["push"].iloc[0]:
        print(f"{campaign}: the campaign's first fault is not a push", file=sys.stderr)
        return 2
    # The push lasts the campaign's shortest pulse; its horizontal force stays inside the box.
    pulse_s = first["lo"].iloc[-1]
    cartesian = first["push_form"].iloc[0] == "cartesian"
    max_force_N = (min(abs(first["hi"].iloc[0]), abs(first["hi"].iloc[1])) if cartesian else first["hi"].iloc[0])

    print("direction_deg  impulse_survived_Ns  impulse_fell_Ns  episodes")
    for d in range(directions):
        theta = 2.0 * math.pi * d / directions

        def scenario_for(force_N):
            # One scenario per candidate force: a single push of the first fault, at phase 0.5.
            push = gp.Push(force=(force_N * math.cos(theta), force_N * math.sin(theta), 0.0), pulse_s=pulse_s, phase=0.5)
            return session.scenario(push, fault=0)

        def fell(force_N):
            return bool(session.run([scenario_for(force_N)], out=db)["fell"].iloc[0])

        # The largest force along theta whose components stay in the box (a Cartesian box is a
        # square, not a disc).
        c = max(abs(math.cos(theta)), abs(math.sin(theta)))
        lo, hi = 0.0, (max_force_N / c if cartesian else max_force_N)
        episodes = 1
        if not fell(hi):
            print(f"{360.0 * d / directions:13.1f}  {hi * pulse_s:19.4f}  {'none':>15}  {episodes:8d}")
            continue
        for _ in range(8):
            mid = 0.5 * (lo + hi)
            episodes += 1
            if fell(mid):
                hi = mid
            else:
                lo = mid
        print(f"{360.0 * d / directions:13.1f}  {lo * pulse_s:19.4f}  {hi * pulse_s:15.4f}  {episodes:8d}")
    print(f"episodes stored in {db}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except gp.InputError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    except RuntimeError as e:
        print(f"runtime failure: {e}", file=sys.stderr)
        sys.exit(3)
