"""No reference or memory leak over 10,000 calls: the arguments' reference
counts come back, the answers are owned by the caller alone, and neither
Python's allocations (tracemalloc) nor the process (RSS) grow."""

import gc
import sys
import tracemalloc

import numpy as np
import pytest

import handeye
from conftest import HandEyeScene

CALLS = 10_000


def rss_kib():
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    import os
    return pages * os.sysconf("SC_PAGE_SIZE") // 1024


def run(calls, fn):
    gc.collect()
    tracemalloc.start()
    fn()  # warm-up: caches, first allocations
    gc.collect()
    base_py = tracemalloc.get_traced_memory()[0]
    base_rss = rss_kib()
    for _ in range(calls):
        fn()
    gc.collect()
    grown_py = tracemalloc.get_traced_memory()[0] - base_py
    tracemalloc.stop()
    return grown_py, rss_kib() - base_rss


def test_drop_in_keeps_no_reference_and_no_memory():
    s = HandEyeScene(20, seed=21)
    args = [np.array(a) for a in (*s.gripper2base(), *s.target2cam())]
    lists = [list(a) for a in args]
    before = [sys.getrefcount(a) for a in args]
    before_items = [sys.getrefcount(x) for x in lists[0]]
    robot_world = [list(a) for a in (*s.target2cam(), *s.base2gripper())]
    R, t = handeye.calibrate_hand_eye(*args)
    # Fresh arrays owned by the caller alone (getrefcount adds one; the
    # counts are taken outside the asserts, which pytest's rewriting would
    # hold on to).
    counts = (sys.getrefcount(R), sys.getrefcount(t))
    assert counts == (2, 2)
    assert R.base is None and t.base is None

    def calls():
        handeye.calibrate_hand_eye(*args)
        handeye.calibrate_hand_eye(*lists)
        handeye.calibrate_robot_world_hand_eye(*robot_world)

    grown_py, grown_rss = run(CALLS, calls)
    after = [sys.getrefcount(a) for a in args]
    after_items = [sys.getrefcount(x) for x in lists[0]]
    assert after == before
    assert after_items == before_items
    # 30,000 calls: a leak of one 3x3 array each would be > 2 MB.
    assert grown_py < 64 * 1024, grown_py
    assert grown_rss < 4096, grown_rss


def test_errors_keep_no_reference_and_no_memory():
    s = HandEyeScene(8, seed=22)
    Rg, tg = s.gripper2base()
    Rc, tc = s.target2cam()
    bad = list(Rg)
    bad[3] = np.full((3, 3), np.nan)
    before = sys.getrefcount(bad[3])

    def calls():
        with pytest.raises(handeye.Error):
            handeye.calibrate_hand_eye(bad, tg, Rc, tc)
        with pytest.raises(handeye.Error):
            handeye.calibrate_hand_eye(Rg, tg, Rc, tc, method="x")

    grown_py, grown_rss = run(CALLS, calls)
    after = sys.getrefcount(bad[3])
    assert after == before
    assert grown_py < 64 * 1024, grown_py
    assert grown_rss < 4096, grown_rss


def test_refine_with_covariance_keeps_no_memory():
    s = HandEyeScene(10, seed=23, rot_noise_deg=0.1, trans_noise_m=0.001)
    args = (*s.gripper2base(), *s.target2cam())

    def calls():
        handeye.calibrate_hand_eye(*args, refine=True, return_covariance=True)

    grown_py, grown_rss = run(1000, calls)
    assert grown_py < 64 * 1024, grown_py
    assert grown_rss < 4096, grown_rss
