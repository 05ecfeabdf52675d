"""Shared helpers of the Python module's tests: rigid transforms in plain
numpy (independent of the toolkit), synthetic hand-eye poses, the built
command line."""

import os
import subprocess

import numpy as np
import pytest


def rotvec_to_matrix(w):
    """Rodrigues' formula."""
    w = np.asarray(w, dtype=float).reshape(3)
    angle = np.linalg.norm(w)
    if angle < 1e-15:
        return np.eye(3)
    k = w / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def matrix_to_rotvec(R):
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return angle / (2 * np.sin(angle)) * w


def pose(R, t):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(t, dtype=float).reshape(3)
    return T


def inv(T):
    R, t = T[:3, :3], T[:3, 3]
    return pose(R.T, -R.T @ t)


def rotation_angle_deg(Ra, Rb):
    return np.degrees(np.linalg.norm(matrix_to_rotvec(Ra.T @ Rb)))


class HandEyeScene:
    """Eye in hand: base_from_flange_i (robot), camera_from_target_i
    (target in the camera), the truth flange_from_camera (X) and
    base_from_target (Y); camera_from_target_i = X^-1 A_i^-1 Y."""

    def __init__(self, n, seed, rot_noise_deg=0.0, trans_noise_m=0.0):
        rng = np.random.default_rng(seed)
        self.X = pose(rotvec_to_matrix([0.3, -0.5, 1.2]), [0.05, -0.03, 0.1])
        self.Y = pose(rotvec_to_matrix([3.0, 0.2, -0.1]), [0.6, 0.1, -0.2])
        self.A, self.B = [], []
        for _ in range(n):
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            A = pose(rotvec_to_matrix(axis * rng.uniform(0.3, 1.2)),
                     rng.uniform(-0.4, 0.4, size=3) + [0.4, 0.0, 0.5])
            B = inv(self.X) @ inv(A) @ self.Y
            if rot_noise_deg > 0 or trans_noise_m > 0:
                B = B @ pose(rotvec_to_matrix(
                    rng.normal(scale=np.radians(rot_noise_deg), size=3)),
                    rng.normal(scale=trans_noise_m, size=3))
            self.A.append(A)
            self.B.append(B)

    def gripper2base(self):
        return ([A[:3, :3].copy() for A in self.A],
                [A[:3, 3:4].copy() for A in self.A])

    def target2cam(self):
        return ([B[:3, :3].copy() for B in self.B],
                [B[:3, 3:4].copy() for B in self.B])

    def base2gripper(self):
        inv_a = [inv(A) for A in self.A]
        return ([T[:3, :3].copy() for T in inv_a],
                [T[:3, 3:4].copy() for T in inv_a])


@pytest.fixture
def cli():
    """Runs the built `handeye` command; returns the CompletedProcess."""
    exe = os.environ.get("HANDEYE_CLI")
    if not exe or not os.path.exists(exe):
        pytest.fail("HANDEYE_CLI does not name the built handeye command "
                    "(ctest sets it)")

    def run(*args, check=True):
        p = subprocess.run([exe, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError("handeye %s: exit %d\n%s" %
                                 (" ".join(args), p.returncode, p.stderr))
        return p
    return run
