"""Bad input raises handeye.Error (a ValueError) naming the argument, the
entry and what is wrong, with the command line's words where the command
has them; the interpreter survives every case."""

import numpy as np
import pytest

import handeye
from conftest import HandEyeScene


def cli_message(stderr):
    """The command's one line without its 'handeye calibrate: ' lead, in
    the Python module's names for options."""
    line = stderr.strip().splitlines()[-1]
    assert line.startswith("handeye calibrate: "), line
    msg = line[len("handeye calibrate: "):]
    return msg.replace("flags --", "options ").replace(
        "flag --", "option ").replace("--", "")


def test_error_is_a_value_error():
    assert issubclass(handeye.Error, ValueError)
    with pytest.raises(ValueError):
        handeye.calibrate_hand_eye([], [], [], [], method="nope")


@pytest.fixture
def scene():
    s = HandEyeScene(8, seed=11)
    return list(s.gripper2base()) + list(s.target2cam())


@pytest.mark.parametrize("arg,entry,value,message", [
    (0, 2, np.eye(4), r"R_gripper2base\[2\]: expected a 3x3 rotation matrix "
                      r"or a 3x1 rotation vector, got shape \(4, 4\)"),
    (1, 0, np.zeros((2, 1)), r"t_gripper2base\[0\]: expected a 3x1 "
                             r"translation, got shape \(2, 1\)"),
    (3, 5, np.array([[0.1], [np.nan], [0.2]]),
     r"t_target2cam\[5\]: not a finite number \(nan\)"),
    (2, 1, np.full((3, 3), np.inf), r"R_target2cam\[1\]: not a finite number"),
    (0, 3, 1.1 * np.eye(3), r"R_gripper2base\[3\]: not a rotation matrix "
                            r"\(\|R\^T R - I\| = 0.21 > 0.001\)"),
    (2, 4, np.diag([1.0, 1.0, -1.0]), r"R_target2cam\[4\]: a reflection "
                                      r"\(determinant -1\), not a rotation"),
    (0, 0, "abc", r"R_gripper2base\[0\]: expected an array of numbers, got "
                  r"str"),
    (1, 2, None, r"t_gripper2base\[2\]: expected a 3x1 translation, got "
                 r"shape \(\)"),
])
def test_bad_entries_are_named(scene, arg, entry, value, message):
    args = [list(a) for a in scene]
    args[arg][entry] = value
    with pytest.raises(handeye.Error, match=message):
        handeye.calibrate_hand_eye(*args)


def test_bad_whole_arguments(scene):
    Rg, tg, Rc, tc = scene
    with pytest.raises(handeye.Error, match=r"R_gripper2base: expected a list "
                       r"of 3x3 rotation matrices .* got shape \(8, 9\)"):
        handeye.calibrate_hand_eye(np.zeros((8, 9)), tg, Rc, tc)
    with pytest.raises(handeye.Error, match="R_target2cam: expected an array "
                       "of numbers, got object"):
        handeye.calibrate_hand_eye(Rg, tg, object(), tc)
    with pytest.raises(handeye.Error, match="R_gripper2base has 7 entries and "
                       "t_gripper2base 8: one translation per rotation"):
        handeye.calibrate_hand_eye(Rg[:7], tg, Rc, tc)
    with pytest.raises(handeye.Error, match="R_gripper2base has 8 poses and "
                       "R_target2cam 6: one camera pose per robot pose"):
        handeye.calibrate_hand_eye(Rg, tg, Rc[:6], tc[:6])
    with pytest.raises(handeye.Error, match=r"R_base2gripper has 8 poses and "
                       r"R_world2cam 6"):
        handeye.calibrate_robot_world_hand_eye(Rc[:6], tc[:6], Rg, tg)
    with pytest.raises(handeye.Error, match=r"method: unknown method 'tsai' "
                       r"\(dq_two_step \| quat_two_step"):
        handeye.calibrate_hand_eye(Rg, tg, Rc, tc, method="tsai")
    with pytest.raises(handeye.Error, match="return_covariance=True needs "
                       "refine=True"):
        handeye.calibrate_hand_eye(Rg, tg, Rc, tc, return_covariance=True)


def test_data_that_cannot_determine_the_answer(scene):
    Rg, tg, Rc, tc = scene
    with pytest.raises(handeye.Error, match="degenerate: only 2"):
        handeye.calibrate_hand_eye(Rg[:2], tg[:2], Rc[:2], tc[:2])
    eye = [np.eye(3)] * 8
    with pytest.raises(handeye.Error, match="degenerate"):
        handeye.calibrate_hand_eye(eye, tg, eye, tc)


@pytest.mark.parametrize("flags,options", [
    (["--loss=foo"], {"loss": "foo"}),
    (["--robot_noise=maybe"], {"robot_noise": "maybe"}),
    (["--method=tsai"], {"method": "tsai"}),
    (["--pose_sigma_deg=0.1"], {"pose_sigma_deg": 0.1}),
    (["--joint_sigma_deg=0.1", "--pose_sigma_deg=0.1", "--pose_sigma_mm=1"],
     {"joint_sigma_deg": 0.1, "pose_sigma_deg": 0.1, "pose_sigma_mm": 1}),
    (["--loss_scale_px=-1"], {"loss_scale_px": -1}),
    (["--qa_max_rms_px=-2"], {"qa_max_rms_px": -2.0}),
    (["--robot_noise=none", "--joint_sigma_deg=0.2"],
     {"robot_noise": "none", "joint_sigma_deg": 0.2}),
    (["--refine_robot", "--robot_noise=pose"],
     {"refine_robot": True, "robot_noise": "pose"}),
])
def test_option_errors_have_the_commands_words(tmp_path, cli, flags, options):
    p = cli("calibrate", "--out=" + str(tmp_path / "o"), *flags, check=False)
    assert p.returncode == 2
    ds = handeye.simulate(views=5, seed=1)
    with pytest.raises(handeye.Error) as e:
        handeye.calibrate(ds, **options)
    assert str(e.value) == cli_message(p.stderr)


def test_option_names_and_types(tmp_path):
    ds = handeye.simulate(views=5, seed=1)
    with pytest.raises(handeye.Error, match="calibrate: unknown option "
                       "'robot_nosie'"):
        handeye.calibrate(ds, robot_nosie="none")
    with pytest.raises(handeye.Error, match="option loo: expected True or "
                       "False"):
        handeye.calibrate(ds, loo=1)
    with pytest.raises(handeye.Error, match="option loss_scale_px: expected a "
                       "number"):
        handeye.calibrate(ds, loss_scale_px="2")
    with pytest.raises(handeye.Error, match="option method: expected a "
                       "string"):
        handeye.calibrate(ds, method=3)
    with pytest.raises(handeye.Error, match="calibrate: expected a "
                       "handeye.Dataset, got str"):
        handeye.calibrate("dataset.yaml")


def test_dataset_file_errors_have_the_commands_words(tmp_path, cli):
    missing = str(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    ds = handeye.simulate(views=4, seed=1)
    text = ds.yaml().replace("setup: eye_in_hand", "setup: eye_on_hand")
    assert text != ds.yaml()
    bad.write_text(text)
    for path in (missing, str(bad)):
        p = cli("calibrate", "--dataset=" + path, "--out=" + str(tmp_path / "o"),
                check=False)
        assert p.returncode == 2
        with pytest.raises(handeye.Error) as e:
            handeye.load_dataset(path)
        assert str(e.value) == cli_message(p.stderr)


def test_dataset_from_bad_arrays():
    cam = {"width": 640, "height": 480, "model": "pinhole",
           "intrinsics": [500, 500, 319.5, 239.5]}
    board = {"type": "chessboard", "cols": 4, "rows": 3, "square": 0.02}
    good = [np.eye(4)] * 3
    with pytest.raises(handeye.Error, match=r"base_from_flange\[1\]: expected "
                       r"a 4x4 rigid transform, got shape \(3, 3\)"):
        handeye.Dataset(base_from_flange=[np.eye(4), np.eye(3), np.eye(4)])
    with pytest.raises(handeye.Error, match=r"corners\[0\]: not a finite"):
        handeye.Dataset(camera=cam, target=board, base_from_flange=good,
                        corners=[[[0, np.nan, 1.0]], [], []])
    with pytest.raises(handeye.Error, match=r"corners\[2\]: expected K x 3"):
        handeye.Dataset(camera=cam, target=board, base_from_flange=good,
                        corners=[[], [], [[0, 1.0]]])
    with pytest.raises(handeye.Error, match="one entry per sample"):
        handeye.Dataset(base_from_flange=good, corners=[[], []])
    # The reader's own checks, its words: a corner id outside the board.
    with pytest.raises(handeye.Error, match=r"sample \"0\".*corner id 99"):
        handeye.Dataset(camera=cam, target=board, base_from_flange=good,
                        corners=[[[99, 10.0, 10.0]], [], []])
    with pytest.raises(handeye.Error, match="setup"):
        handeye.Dataset("eye_on_hand", base_from_flange=good)


def test_calibrate_on_too_few_views_is_an_error():
    ds = handeye.simulate(views=2, seed=1)
    with pytest.raises(handeye.Error):
        handeye.calibrate(ds)
