"""The pipeline from Python against the built command on the same files:
calibrate(load_dataset(p)) equals `handeye calibrate --dataset=p`'s
result.yaml, a Dataset made from arrays calibrates as its file does,
save() writes what the command writes, detect() finds what `handeye detect`
finds."""

import math
import re

import numpy as np
import pytest
import yaml

import handeye


def numbers_equal(a, b, path="", tol=1e-9, skip=("seconds",)):
    """Every leaf equal (numbers to `tol`, relative above 1), keys in
    `skip` left out. Returns the first difference or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) - set(skip) != set(b) - set(skip):
            return "%s: keys %s vs %s" % (path, sorted(a), sorted(b))
        for k in a:
            if k in skip:
                continue
            d = numbers_equal(a[k], b[k], path + "." + str(k), tol, skip)
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return "%s: %d vs %d entries" % (path, len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            d = numbers_equal(x, y, "%s[%d]" % (path, i), tol, skip)
            if d:
                return d
        return None
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        if math.isnan(a) and math.isnan(b):
            return None
        if abs(a - b) <= tol * max(1.0, abs(a), abs(b)):
            return None
        return "%s: %r vs %r" % (path, a, b)
    if isinstance(a, str) and isinstance(b, str) and a != b:
        # A snippet with numbers in it (exports): the same text around
        # numbers equal to `tol`.
        na, nb = NUMBER.findall(a), NUMBER.findall(b)
        if NUMBER.sub("#", a) == NUMBER.sub("#", b) and len(na) == len(nb):
            return numbers_equal([float(x) for x in na],
                                 [float(y) for y in nb], path, tol, skip)
    return None if a == b else "%s: %r vs %r" % (path, a, b)


NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def read_yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


@pytest.fixture(scope="module")
def eye_in_hand(tmp_path_factory):
    d = tmp_path_factory.mktemp("eih")
    ds = handeye.simulate(views=12, seed=3, joint_noise_deg=0.01)
    path = str(d / "dataset.yaml")
    ds.save(path)
    return path


@pytest.mark.parametrize("flags", [
    {},
    {"robot_noise": "none", "loss": "cauchy", "loo": False},
    {"method": "li", "robot_noise": "pose", "qa_max_rms_px": 0.2},
])
def test_calibrate_equals_the_command(eye_in_hand, tmp_path, cli, flags):
    out = tmp_path / "cli"
    args = ["calibrate", "--dataset=" + eye_in_hand, "--out=" + str(out)]
    for k, v in flags.items():
        args.append("--%s=%s" % (k, str(v).lower() if isinstance(v, bool)
                                 else v))
    cli(*args)
    want = read_yaml(out / "result.yaml")

    res = handeye.calibrate(handeye.load_dataset(eye_in_hand), **flags)
    fc = np.array(want["refined"]["flange_from_camera"]["matrix"])
    bt = np.array(want["refined"]["base_from_target"]["matrix"])
    assert np.abs(res.flange_from_camera - fc).max() < 1e-9
    assert np.abs(res.base_from_target - bt).max() < 1e-9
    unc = want["uncertainty"]
    assert res.labels == unc["covariance"]["labels"]
    C = np.array(unc["covariance"]["matrix"])
    assert res.covariance.shape == C.shape
    assert np.abs(res.covariance - C).max() <= 1e-9 * np.abs(C).max()
    assert np.allclose(res.std, np.sqrt(np.diag(C)), rtol=1e-9, atol=0)
    assert numbers_equal([dict(p) for p in res.parameters],
                         [dict(p, jackknife_std=p.get("jackknife_std"))
                          for p in unc["parameters"]]) is None
    assert res.noise["model"] == want["noise"]["model"]
    assert numbers_equal(res.noise["components"],
                         want["noise"]["components"]) is None
    assert res.qa["pass"] == want["report"]["qa"]["pass"]
    assert res.qa["summary"] == want["report"]["qa"]["summary"]
    # The whole file, but for the solver's timing.
    d = numbers_equal(yaml.safe_load(res.yaml()), want)
    assert d is None, d


def test_save_writes_what_the_command_writes(eye_in_hand, tmp_path, cli):
    cli("calibrate", "--dataset=" + eye_in_hand, "--out=" + str(tmp_path / "a"))
    res = handeye.calibrate(handeye.load_dataset(eye_in_hand))
    paths = res.save(str(tmp_path / "b"))
    assert paths == (str(tmp_path / "b" / "result.yaml"),
                     str(tmp_path / "b" / "report.html"))
    d = numbers_equal(read_yaml(tmp_path / "b" / "result.yaml"),
                      read_yaml(tmp_path / "a" / "result.yaml"))
    assert d is None, d
    html = (tmp_path / "b" / "report.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "</html>" in html
    assert len(html) > 0.9 * len((tmp_path / "a" / "report.html").read_text())


def test_dataset_from_arrays_calibrates_as_its_file(eye_in_hand):
    ds = handeye.load_dataset(eye_in_hand)
    doc = read_yaml(eye_in_hand)
    arrays = handeye.Dataset(
        "eye_in_hand", camera=doc["camera"], target=doc["target"],
        base_from_flange=ds.base_from_flange, corners=ds.corners,
        ids=ds.ids)
    assert len(arrays) == len(ds) and arrays.ids == ds.ids
    a = handeye.calibrate(arrays, robot_noise="none", loo=False)
    b = handeye.calibrate(ds, robot_noise="none", loo=False)
    assert np.abs(a.flange_from_camera - b.flange_from_camera).max() < 1e-12
    assert np.abs(a.covariance - b.covariance).max() < \
        1e-12 * np.abs(b.covariance).max()


def test_simulated_eye_to_hand_is_near_its_truth():
    ds = handeye.simulate(setup="eye_to_hand", views=15, seed=4)
    truth = ds.ground_truth
    res = handeye.calibrate(ds, loo=False)
    assert res.setup == "eye_to_hand"
    for name in ("flange_from_target", "base_from_camera"):
        T, Tt = getattr(res, name), truth[name]
        assert T.shape == (4, 4) and T.dtype == np.float64
        for k, axis in enumerate("xyz"):
            sigma = res.std[res.labels.index(name + ".t" + axis)]
            # 5 sigma per component (12 components: a false alarm ~7e-6).
            assert abs(T[k, 3] - Tt[k, 3]) < 5 * sigma, (name, axis)
    with pytest.raises(AttributeError, match="flange_from_camera"):
        res.flange_from_camera
    assert "flange_from_target" in res.summary()
    assert res.qa["pass"] in (True, False) and res.qa["checks"]


def test_rejected_names_the_bad_view():
    ds = handeye.simulate(views=15, seed=5, bad_views=1, robot="paper")
    res = handeye.calibrate(ds, robot_noise="none", loo=False)
    kinds = {(r["kind"], r["sample"]) for r in res.rejected}
    assert any(k == "view" for k, _ in kinds), res.rejected


def test_detect_finds_what_the_command_finds(tmp_path, cli):
    cli("simulate", "--render", "--views=4", "--seed=2",
        "--out=" + str(tmp_path / "sim"))
    cli("detect", "--dataset=" + str(tmp_path / "sim" / "dataset.yaml"),
        "--out=" + str(tmp_path / "det"))
    want = handeye.load_dataset(str(tmp_path / "det" / "dataset.yaml"))
    ds = handeye.load_dataset(str(tmp_path / "sim" / "dataset.yaml"))
    assert all(len(c) == 0 for c in ds.corners)
    got = handeye.detect(ds)
    assert got.ids == want.ids
    for a, b in zip(got.corners, want.corners):
        assert a.shape == b.shape and a.shape[0] > 0
        assert np.abs(a - b).max() < 1e-9



def test_diagnose_names_inverted_robot_poses(eye_in_hand):
    ds = handeye.load_dataset(eye_in_hand)
    doc = read_yaml(eye_in_hand)
    clean = handeye.diagnose(ds)
    assert clean["as_given_rank"] == 1
    assert clean["interpretations"][0]["robot_poses"] == "as_given"
    assert clean["fix"].startswith("none")
    assert 'format: "handeye-diagnose/1"' in clean["yaml"]
    # The same views with every robot pose inverted (flange_from_base given
    # as base_from_flange): the best reading inverts them back (or swaps
    # the setup, which the data cannot tell apart), as given ranks lower.
    spoiled = handeye.Dataset(
        "eye_in_hand", camera=doc["camera"], target=doc["target"],
        base_from_flange=[np.linalg.inv(T) for T in ds.base_from_flange],
        corners=ds.corners, ids=ds.ids)
    d = handeye.diagnose(spoiled)
    assert d["as_given_rank"] > 1
    best = [d["interpretations"][0]] + d["interpretations"][0]["equivalent"]
    assert any(b["robot_poses"] == "inverted" and b["setup"] == "eye_in_hand"
               and b["robot_length_scale"] == 1 for b in best), best
    assert "flange_from_base" in d["fix"]
    with pytest.raises(handeye.Error, match="diagnose"):
        handeye.diagnose("not a dataset")
