"""handeye.calibrate_hand_eye against cv2.calibrateHandEye in one process,
on the same 20 (or N) noisy poses: per method the median CPU time of one call
over many rounds, the methods timed in turn within each round.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_drop_in.py [N [ROUNDS]]
"""

import statistics
import sys
import time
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


def interleaved_us(fns, rounds, number):
    """Median microseconds of CPU time (the process's) per call of each of
    `fns`, timed in turn within every round: on a loaded machine wall time
    would charge the longer calls with other processes' time slices."""
    times = [[] for _ in fns]
    for _ in range(rounds):
        for k, fn in enumerate(fns):
            timer = timeit.Timer(fn, timer=time.process_time)
            times[k].append(timer.timeit(number=number) / number)
    return [1e6 * statistics.median(t) for t in times]


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    args = scene(n)
    names, fns = [], []
    for name in handeye.METHODS:
        names.append("handeye " + name)
        fns.append(lambda name=name: handeye.calibrate_hand_eye(
            *args, method=name))
    for name in ("TSAI", "PARK", "HORAUD", "ANDREFF", "DANIILIDIS"):
        flag = getattr(cv2, "CALIB_HAND_EYE_" + name)
        names.append("cv2 " + name)
        fns.append(lambda flag=flag: cv2.calibrateHandEye(*args, method=flag))
    us = dict(zip(names, interleaved_us(fns, rounds, 20)))
    refine = interleaved_us(
        [lambda: handeye.calibrate_hand_eye(*args, refine=True),
         lambda: handeye.calibrate_hand_eye(*args, refine=True,
                                            return_covariance=True)],
        max(5, rounds // 20), 2)
    us["handeye dq_two_step refine=True"] = refine[0]
    us["handeye ... return_covariance=True"] = refine[1]
    print("n = %d poses; median over %d interleaved rounds of the time per "
          "call (CPU time, one process)" % (n, rounds))
    for name, t in us.items():
        print("  %-36s %9.1f us" % (name, t))
    print("cv2.calibrateHandEye (default TSAI) / handeye.calibrate_hand_eye "
          "(default dq_two_step): %.1f" %
          (us["cv2 TSAI"] / us["handeye dq_two_step"]))


if __name__ == "__main__":
    main()
