# The Python examples run: examples/python/push_probe.py, and the notebook
# examples/python/envelope.ipynb executed with `jupyter nbconvert --execute` (docs/python.md §7).
import json
import os
import subprocess
import sys

import gaitproof as gp


def test_push_probe_example(tmp_path, source_dir, gaitproof_exe):
    db = tmp_path / "probe.db"
    r = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / "push_probe.py"),
                        str(source_dir / "campaigns" / "smoke_lipm.yaml"), str(db), "4"],
                       capture_output=True, text=True, check=True)
    rows = [line for line in r.stdout.splitlines() if line.strip() and line.split()[0].replace(".", "").isdigit()]
    assert len(rows) == 4, r.stdout
    m = gp.manifest(db)
    assert m["kind"] == "example:push_probe" and m["stored"] >= 4
    subprocess.run([gaitproof_exe, "replay", str(db), "--episode", str(m["stored"] - 1)], check=True,
                   capture_output=True)
    bad = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / "push_probe.py"),
                          str(source_dir / "campaigns" / "smoke_lipm.yaml.missing"), str(tmp_path / "x.db")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "smoke_lipm.yaml.missing" in bad.stderr


def test_envelope_notebook_executes(tmp_path, source_dir):
    notebook = source_dir / "examples" / "python" / "envelope.ipynb"
    committed = json.loads(notebook.read_text())
    for cell in committed["cells"]:
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None, "commit the notebook with outputs cleared"
    env = dict(os.environ, GAITPROOF_SOURCE_DIR=str(source_dir))
    env.pop("MPLBACKEND", None)  # the kernel's inline backend puts the figures in the outputs
    subprocess.run(["/usr/bin/jupyter", "nbconvert", "--to", "notebook", "--execute", str(notebook),
                    "--output-dir", str(tmp_path), "--output", "executed.ipynb",
                    "--ExecutePreprocessor.timeout=600", "--ExecutePreprocessor.kernel_name=python3"],
                   check=True, capture_output=True, text=True, env=env, cwd=tmp_path)
    executed = json.loads((tmp_path / "executed.ipynb").read_text())
    outputs = [o for c in executed["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "the notebook draws its envelope"
