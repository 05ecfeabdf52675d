"""The README's "From Python" example runs as printed, and says what it
claims: the ported OpenCV snippet agrees with the pipeline's answer, and
save() writes both files."""

import os
import re

import numpy as np


def readme_example():
    path = os.path.join(os.environ["HANDEYE_SOURCE_DIR"], "README.md")
    with open(path) as f:
        text = f.read()
    start = text.index("\n## From Python\n")
    end = text.find("\n## ", start + 1)
    section = text[start:end if end > 0 else len(text)]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "no python block in the README's From Python section"
    return "\n".join(blocks)


def test_readme_example_runs(tmp_path, monkeypatch, capsys):
    code = readme_example()
    monkeypatch.chdir(tmp_path)
    scope = {"__name__": "__readme__"}
    exec(compile(code, "README.md (From Python)", "exec"), scope)
    assert (tmp_path / "out_python" / "result.yaml").is_file()
    assert (tmp_path / "out_python" / "report.html").is_file()
    X = scope["res"].flange_from_camera
    R, t = scope["R_cam2gripper"], scope["t_cam2gripper"]
    assert R.shape == (3, 3) and t.shape == (3, 1)
    # PnP + the closed form against the refinement on the same views:
    # within a degree and a few millimetres.
    cos = (np.trace(R.T @ X[:3, :3]) - 1) / 2
    assert np.degrees(np.arccos(min(1.0, cos))) < 1.0
    assert np.linalg.norm(t.ravel() - X[:3, 3]) < 0.005
    assert scope["cov"].shape == (6, 6)
    assert "flange_from_camera" in capsys.readouterr().out
