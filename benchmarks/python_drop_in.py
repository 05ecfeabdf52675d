"""handeye.calibrate_hand_eye against cv2.calibrateHandEye in one process,
on the same 20 (or N) noisy poses: the median over many timeit repeats of
one call, per method.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_drop_in.py [N]
"""

import statistics
import sys
import timeit

import cv2
import numpy as np

import handeye


def rotvec(w):
    a = np.linalg.norm(w)
    k = w / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def scene(n, seed=1):
    rng = np.random.default_rng(seed)
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = rotvec(np.array([0.3, -0.5, 1.2])), [0.05, -0.03, 0.1]
    Y = np.eye(4)
    Y[:3, :3], Y[:3, 3] = rotvec(np.array([3.0, 0.2, -0.1])), [0.6, 0.1, -0.2]
    Rg, tg, Rc, tc = [], [], [], []
    for _ in range(n):
        A = np.eye(4)
        axis = rng.normal(size=3)
        A[:3, :3] = rotvec(axis / np.linalg.norm(axis) * rng.uniform(0.3, 1.2))
        A[:3, 3] = rng.uniform(-0.4, 0.4, size=3) + [0.4, 0, 0.5]
        B = np.linalg.inv(X) @ np.linalg.inv(A) @ Y
        N = np.eye(4)
        N[:3, :3] = rotvec(rng.normal(scale=np.radians(0.1), size=3))
        N[:3, 3] = rng.normal(scale=5e-4, size=3)
        B = B @ N
        Rg.append(A[:3, :3].copy()); tg.append(A[:3, 3:4].copy())
        Rc.append(B[:3, :3].copy()); tc.append(B[:3, 3:4].copy())
    return Rg, tg, Rc, tc


def median_us(fn, repeat=200, number=50):
    times = timeit.repeat(fn, repeat=repeat, number=number)
    return 1e6 * statistics.median(times) / number


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    args = scene(n)
    rows = []
    for name in handeye.METHODS:
        rows.append(("handeye " + name, median_us(
            lambda: handeye.calibrate_hand_eye(*args, method=name))))
    rows.append(("handeye dq_two_step refine=True", median_us(
        lambda: handeye.calibrate_hand_eye(*args, refine=True),
        repeat=20, number=5)))
    for name in ("TSAI", "PARK", "HORAUD", "ANDREFF", "DANIILIDIS"):
        flag = getattr(cv2, "CALIB_HAND_EYE_" + name)
        rows.append(("cv2 " + name, median_us(
            lambda: cv2.calibrateHandEye(*args, method=flag))))
    ours = dict(rows)["handeye dq_two_step"]
    theirs = dict(rows)["cv2 TSAI"]
    print("n = %d poses, median of 200 repeats x 50 calls (CPU wall, one "
          "process)" % n)
    for name, us in rows:
        print("  %-34s %9.1f us" % (name, us))
    print("cv2.calibrateHandEye (default TSAI) / handeye.calibrate_hand_eye "
          "(default dq_two_step): %.2f" % (theirs / ours))


if __name__ == "__main__":
    main()
