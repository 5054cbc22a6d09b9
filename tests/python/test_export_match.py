# The same sampled episodes from Python and from `gaitproof run` give identical rows: the
# paper protocol's first 200 episodes, run_sampled(range(200)) against `gaitproof export` of
# `gaitproof run --episodes 200`, field by field (docs/python.md §3).
import subprocess

import gaitproof as gp
from conftest import assert_rows_match_export, export_lines


def test_run_sampled_200_paper_lipm_equals_gaitproof_export(tmp_path, source_dir, gaitproof_exe):
    campaign = str(source_dir / "campaigns" / "paper_lipm.yaml")
    out = tmp_path / "run"
    subprocess.run([gaitproof_exe, "run", campaign, "--episodes", "200", "--out", str(out), "--quiet"], check=True,
                   capture_output=True)
    lines = export_lines(gaitproof_exe, out / "results.db")
    assert len(lines) == 200

    s = gp.Session.load(campaign, threads=2)
    db = tmp_path / "python.db"
    frame = s.run_sampled(range(200), out=db)
    assert_rows_match_export(frame, lines)
    # What Python stored exports the same lines as what `gaitproof run` stored.
    assert export_lines(gaitproof_exe, db) == lines
    assert frame["fell"].any() and not frame["fell"].all()
