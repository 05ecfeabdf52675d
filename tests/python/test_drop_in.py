"""The OpenCV drop-ins: the truth on noise-free data, cv2's types and shapes,
cv2's answer on the same data, the pose-only refinement and its covariance."""

import cv2
import numpy as np
import pytest

import handeye
from conftest import (HandEyeScene, inv, matrix_to_rotvec, pose,
                      rotation_angle_deg, rotvec_to_matrix)


def assert_same_types(ours, theirs):
    assert type(ours) is type(theirs)
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert type(a) is type(b)
        assert a.shape == b.shape and a.dtype == b.dtype
        assert a.flags.c_contiguous and a.flags.writeable


@pytest.mark.parametrize("method", handeye.METHODS)
def test_hand_eye_noise_free_gives_the_truth(method):
    s = HandEyeScene(20, seed=1)
    R, t = handeye.calibrate_hand_eye(*s.gripper2base(), *s.target2cam(),
                                      method=method)
    assert np.abs(R - s.X[:3, :3]).max() < 1e-9
    assert np.abs(t - s.X[:3, 3:4]).max() < 1e-9
    assert_same_types((R, t), cv2.calibrateHandEye(*s.gripper2base(),
                                                   *s.target2cam()))


@pytest.mark.parametrize("method", handeye.METHODS)
def test_robot_world_noise_free_gives_the_truth(method):
    s = HandEyeScene(20, seed=2)
    out = handeye.calibrate_robot_world_hand_eye(
        *s.target2cam(), *s.base2gripper(), method=method)
    base2world, gripper2cam = inv(s.Y), inv(s.X)
    for got, want in zip(out, (base2world[:3, :3], base2world[:3, 3:4],
                               gripper2cam[:3, :3], gripper2cam[:3, 3:4])):
        assert np.abs(got - want).max() < 1e-9
    theirs = cv2.calibrateRobotWorldHandEye(*s.target2cam(),
                                            *s.base2gripper())
    assert_same_types(out, theirs)
    # OpenCV reads the same directions: its answer is the truth too.
    for got, want in zip(theirs, out):
        assert np.abs(got - want).max() < 1e-6


def test_every_input_form_gives_the_same_answer():
    s = HandEyeScene(12, seed=3)
    Rg, tg = s.gripper2base()
    Rc, tc = s.target2cam()
    want = handeye.calibrate_hand_eye(Rg, tg, Rc, tc)
    forms = [
        (np.array(Rg), np.array(tg), np.array(Rc), np.array(tc)),  # N x 3 x 1
        (np.array(Rg), np.array(tg)[:, :, 0], tuple(Rc),
         [v.ravel() for v in tc]),                                   # N x 3, 3
        ([cv2.Rodrigues(R)[0] for R in Rg], tg,                      # rotvecs
         np.array([matrix_to_rotvec(R) for R in Rc]), tc),
        ([R.astype(np.float32).astype(np.float64) for R in Rg], tg, Rc, tc),
        ([np.asfortranarray(R) for R in Rg], [v.T for v in tg], Rc, tc),
    ]
    for k, form in enumerate(forms):
        got = handeye.calibrate_hand_eye(*form)
        tol = 1e-6 if k == 3 else 1e-9  # float32 rounding
        assert np.abs(got[0] - want[0]).max() < tol, k
        assert np.abs(got[1] - want[1]).max() < tol * 10, k


def test_noisy_answer_is_close_to_opencv_on_the_same_data():
    s = HandEyeScene(20, seed=4, rot_noise_deg=0.1, trans_noise_m=0.0005)
    R, t = handeye.calibrate_hand_eye(*s.gripper2base(), *s.target2cam())
    for cv_method in (cv2.CALIB_HAND_EYE_PARK, cv2.CALIB_HAND_EYE_DANIILIDIS):
        Rc, tc = cv2.calibrateHandEye(*s.gripper2base(), *s.target2cam(),
                                      method=cv_method)
        assert rotation_angle_deg(R, Rc) < 0.1
        assert np.linalg.norm(t - tc) < 0.003
    # ... and both near the truth (an inverted convention is tens of
    # degrees and centimetres away).
    assert rotation_angle_deg(R, s.X[:3, :3]) < 0.1
    assert np.linalg.norm(t.ravel() - s.X[:3, 3]) < 0.003
    # The robot-world form is OpenCV's equation term for term: li and shah
    # give OpenCV's answer to rounding on noisy data as well.
    for ours, theirs_flag in (("shah", cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH),
                              ("li", cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI)):
        out = handeye.calibrate_robot_world_hand_eye(
            *s.target2cam(), *s.base2gripper(), method=ours)
        theirs = cv2.calibrateRobotWorldHandEye(
            *s.target2cam(), *s.base2gripper(), method=theirs_flag)
        assert rotation_angle_deg(out[0], theirs[0]) < 1e-7, ours
        assert rotation_angle_deg(out[2], theirs[2]) < 1e-7, ours
        assert np.linalg.norm(out[1] - theirs[1]) < 1e-9, ours
        assert np.linalg.norm(out[3] - theirs[3]) < 1e-9, ours
        assert rotation_angle_deg(out[2], s.X[:3, :3].T) > 1e-4  # noisy


def test_refine_is_exact_on_noise_free_data_and_rejects_a_wrong_pair():
    s = HandEyeScene(20, seed=5)
    R, t = handeye.calibrate_hand_eye(*s.gripper2base(), *s.target2cam(),
                                      refine=True)
    assert np.abs(R - s.X[:3, :3]).max() < 1e-9
    assert np.abs(t - s.X[:3, 3:4]).max() < 1e-9

    s = HandEyeScene(20, seed=6, rot_noise_deg=0.05, trans_noise_m=0.0003)
    Rc, tc = s.target2cam()
    Rc[7] = rotvec_to_matrix([0.0, 0.0, np.radians(3.0)]) @ Rc[7]
    tc[7] = tc[7] + 0.02
    R0, t0 = handeye.calibrate_hand_eye(*s.gripper2base(), Rc, tc)
    R1, t1 = handeye.calibrate_hand_eye(*s.gripper2base(), Rc, tc,
                                        refine=True)
    err0 = np.linalg.norm(t0.ravel() - s.X[:3, 3])
    err1 = np.linalg.norm(t1.ravel() - s.X[:3, 3])
    assert err1 < 0.002 < err0
    assert rotation_angle_deg(R1, s.X[:3, :3]) < 0.05


def tangent_error(T_est, T_true):
    """[rx ry rz tx ty tz] with R_est = R_true Exp(r), t_est = t_true + t."""
    return np.concatenate([matrix_to_rotvec(T_true[:3, :3].T @ T_est[:3, :3]),
                           T_est[:3, 3] - T_true[:3, 3]])


def test_covariance_matches_the_scatter_over_trials():
    trials, nees = 150, []
    for seed in range(trials):
        s = HandEyeScene(20, seed=100 + seed, rot_noise_deg=0.1,
                         trans_noise_m=0.001)
        R, t, C = handeye.calibrate_hand_eye(
            *s.gripper2base(), *s.target2cam(), refine=True,
            return_covariance=True)
        assert C.shape == (6, 6) and np.allclose(C, C.T)
        e = tangent_error(pose(R, t), s.X)
        nees.append(e @ np.linalg.solve(C, e))
    # Mean NEES of a consistent 6-dof estimate: 6, std of the mean
    # sqrt(2 * 6 / trials); the covariance's sigma is estimated from 20
    # pairs, which widens it: a 5-sigma window.
    window = 5 * np.sqrt(12.0 / trials)
    assert abs(np.mean(nees) - 6.0) < window + 0.6, np.mean(nees)


def numeric_inverse_jacobian(T):
    """d(tangent of T^-1) / d(tangent of T) by central differences."""
    J = np.zeros((6, 6))
    h = 1e-6
    for k in range(6):
        d = np.zeros(6)
        d[k] = h
        plus = pose(T[:3, :3] @ rotvec_to_matrix(d[:3]), T[:3, 3] + d[3:])
        minus = pose(T[:3, :3] @ rotvec_to_matrix(-d[:3]), T[:3, 3] - d[3:])
        J[:, k] = (tangent_error(inv(plus), inv(T)) -
                   tangent_error(inv(minus), inv(T))) / (2 * h)
    return J


def test_robot_world_covariance_is_that_of_the_inverted_transforms():
    s = HandEyeScene(20, seed=7, rot_noise_deg=0.1, trans_noise_m=0.001)
    R, t, C6 = handeye.calibrate_hand_eye(*s.gripper2base(), *s.target2cam(),
                                          refine=True, return_covariance=True)
    out = handeye.calibrate_robot_world_hand_eye(
        *s.target2cam(), *s.base2gripper(), refine=True,
        return_covariance=True)
    assert len(out) == 5 and out[4].shape == (12, 12)
    C12 = out[4]
    # gripper2cam = cam2gripper^-1: its block is J C6 J^T.
    J = numeric_inverse_jacobian(pose(R, t))
    want = J @ C6 @ J.T
    assert np.abs(C12[6:, 6:] - want).max() < 1e-6 * np.abs(want).max()
    # Seeded by different closed forms, the same minimum.
    assert np.abs(out[2] - R.T).max() < 1e-8
    assert np.allclose(C12, C12.T)
    assert np.all(np.linalg.eigvalsh(C12) > 0)
