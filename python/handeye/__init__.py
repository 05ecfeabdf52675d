"""handeye: camera-to-robot calibration (A_i X = Y B_i) from Python.

Frames are named ``target_from_source`` (``p_target = T @ p_source``), SI units
(metres, radians) unless a name says otherwise.

OpenCV drop-ins (same names in snake case, argument order, shapes, meaning and
return values as ``cv2.calibrateHandEye`` / ``cv2.calibrateRobotWorldHandEye``;
``method`` is one of the toolkit's closed forms)::

    R_cam2gripper, t_cam2gripper = handeye.calibrate_hand_eye(
        R_gripper2base, t_gripper2base, R_target2cam, t_target2cam)
    R_base2world, t_base2world, R_gripper2cam, t_gripper2cam = \\
        handeye.calibrate_robot_world_hand_eye(
            R_world2cam, t_world2cam, R_base2gripper, t_base2gripper)

The pipeline of ``handeye calibrate``::

    ds = handeye.load_dataset("dataset.yaml")
    res = handeye.calibrate(ds, robot_noise="auto", loo=True)
    res.flange_from_camera            # 4x4, metres
    res.save("out")                   # out/result.yaml and out/report.html

Every refusal raises :class:`handeye.Error` (a ``ValueError``) with the
command line's message.
"""

import json as _json
import math as _math
import warnings as _warnings

import numpy as _np

from ._handeye import Error, Result
from ._handeye import calibrate_hand_eye, calibrate_robot_world_hand_eye
from . import _handeye

__all__ = [
    "Error", "Dataset", "Result", "calibrate_hand_eye",
    "calibrate_robot_world_hand_eye", "load_dataset", "calibrate", "detect",
    "simulate", "METHODS",
]

Error.__module__ = Result.__module__ = __name__

#: The closed forms ``method`` accepts (core/closed_form.h), default first.
METHODS = ("dq_two_step", "quat_two_step", "dq_one_step", "li", "shah")

class Dataset:
    """A calibration dataset (io/formats/FORMATS.md), in SI units.

    Made from arrays: ``setup`` ("eye_in_hand" | "eye_to_hand"), ``camera``
    and ``target`` (and ``robot``) as the dicts of dataset.yaml, and one
    entry per sample in ``base_from_flange`` (4x4), ``joints``, ``corners``
    (K x 3: [id, u, v] per corner, pixels), ``camera_from_target`` (4x4),
    ``images`` (paths), ``ids`` (strings; default "0", "1", ...). Checked
    as dataset.yaml is (the reader's messages).
    """

    def __init__(self, setup="eye_in_hand", *, camera=None, target=None,
                 robot=None, base_from_flange=None, joints=None,
                 corners=None, camera_from_target=None, images=None,
                 ids=None):
        doc = {"format": "handeye-dataset/1", "setup": setup}
        for key, value in (("camera", camera), ("target", target),
                           ("robot", robot)):
            if value is not None:
                doc[key] = _plain(value, key)
        columns = {"base_from_flange": base_from_flange, "joints": joints,
                   "corners": corners,
                   "camera_from_target": camera_from_target,
                   "images": images, "ids": ids}
        given = {k: list(v) for k, v in columns.items() if v is not None}
        counts = {k: len(v) for k, v in given.items()}
        if len(set(counts.values())) > 1:
            raise Error("Dataset: one entry per sample in every list, got " +
                        ", ".join("%s %d" % kv for kv in counts.items()))
        n = next(iter(counts.values()), 0)
        samples = []
        for i in range(n):
            sample = {"id": str(given["ids"][i]) if "ids" in given
                      else str(i)}
            for key in ("base_from_flange", "camera_from_target"):
                if key in given and given[key][i] is not None:
                    sample[key] = {"matrix": _matrix(given[key][i],
                                                     "%s[%d]" % (key, i))}
            if "joints" in given and given["joints"][i] is not None:
                sample["joints"] = _numbers(given["joints"][i],
                                            "joints[%d]" % i, 1)
            if "corners" in given and given["corners"][i] is not None:
                sample["corners"] = _corners(given["corners"][i],
                                             "corners[%d]" % i)
            if "images" in given and given["images"][i]:
                sample["image"] = str(given["images"][i])
            samples.append(sample)
        doc["samples"] = samples
        text = _json.dumps(doc, indent=0, allow_nan=False)
        self._d = _handeye._parse_dataset(text, "Dataset()")
        _warn(self._d.warnings)

    @classmethod
    def _wrap(cls, d):
        self = cls.__new__(cls)
        self._d = d
        return self

    setup = property(lambda self: self._d.setup, doc="eye_in_hand | eye_to_hand")
    path = property(lambda self: self._d.path or None,
                    doc="the file it was read from, or None")
    ids = property(lambda self: self._d.ids, doc="the sample ids, in order")
    base_from_flange = property(
        lambda self: self._d.base_from_flange,
        doc="each sample's robot pose (4x4; from the joints through the "
            "robot when it gives joints), or None")
    corners = property(lambda self: self._d.corners,
                       doc="each sample's corners, K x 3 [id, u, v]")
    camera_from_target = property(
        lambda self: self._d.camera_from_target,
        doc="each sample's measured target pose (4x4) or None")
    ground_truth = property(
        lambda self: self._d.ground_truth,
        doc="simulated data: the two true transforms by frame name, or None")
    is_rig = property(lambda self: self._d.is_rig)

    def __len__(self):
        return len(self._d)

    def __repr__(self):
        return "<handeye.Dataset %s, %d samples%s>" % (
            self.setup, len(self), ", " + self.path if self.path else "")

    def yaml(self):
        """The dataset as dataset.yaml text (SI units)."""
        return self._d.yaml()

    def save(self, path):
        """Writes the dataset to ``path`` (atomically)."""
        self._d.save(str(path))


def load_dataset(path):
    """Reads dataset.yaml (or JSON) as ``handeye calibrate --dataset`` does."""
    d = _handeye._read_dataset(str(path))
    _warn(d.warnings)
    return Dataset._wrap(d)


def calibrate(dataset, **options):
    """Runs ``handeye calibrate`` on ``dataset``: every closed form, the
    refinement, the covariance, leave-one-out and the QA verdict.

    The options are the command's flags as keywords, with their defaults:
    method="dq_two_step", refine=True, refine_robot=False,
    refine_intrinsics=False, loss="huber", loss_scale_px=1.0,
    robot_noise="auto" (| "none" | "joints" | "pose"), joint_sigma_deg=0,
    pose_sigma_deg=0, pose_sigma_mm=0, pose_loss_scale_deg=1.0,
    pose_loss_scale_mm=5.0, loo=True, and the QA limits qa_max_rms_px=1.0,
    qa_max_rotation_std_deg=0.1, qa_max_translation_std_mm=1.0,
    qa_min_sigma_ratio=0.5, qa_max_pose_rotation_deg=0.5,
    qa_max_pose_translation_mm=5.0, qa_max_robot_rotation_deg=0.5,
    qa_max_robot_translation_mm=5.0, qa_max_robot_joint_deg=0.1, and the
    plausibility limits qa_max_robot_deg=1.0, qa_max_robot_mm=10.0.
    Returns a :class:`Result`.
    """
    if not isinstance(dataset, Dataset):
        raise Error("calibrate: expected a handeye.Dataset, got " +
                    type(dataset).__name__)
    return _handeye._calibrate(dataset._d, options)


def detect(dataset):
    """Target corners from the dataset's images (all cores), and the
    intrinsics from the views when the camera has none, as ``handeye
    detect`` does; returns a new Dataset."""
    if not isinstance(dataset, Dataset):
        raise Error("detect: expected a handeye.Dataset, got " +
                    type(dataset).__name__)
    d = _handeye._detect(dataset._d)
    _warn(d.warnings)
    return Dataset._wrap(d)


def diagnose(dataset):
    """Which convention mistake the data fit best, as ``handeye diagnose``
    finds it: a dict with ``interpretations`` (best first; each with
    robot_poses, camera_poses, setup, robot_length_scale,
    camera_length_scale, angle_unit, rotation_residual_deg,
    translation_residual_mm, consistent, plausible and ``equivalent``, the
    interpretations the data cannot tell apart), ``as_given_rank`` (1 =
    the file as given fits best), ``fix`` (one sentence in the file's
    terms), ``views``, ``notes`` and ``yaml`` (diagnose.yaml's text)."""
    if not isinstance(dataset, Dataset):
        raise Error("diagnose: expected a handeye.Dataset, got " +
                    type(dataset).__name__)
    return _handeye._diagnose(dataset._d)


def simulate(setup="eye_in_hand", views=20, pixel_noise=0.3, seed=1,
             robot="paper", joint_noise_deg=0.0, pose_noise_deg=0.0,
             pose_noise_mm=0.0, distortion=False, outliers=0.0,
             outlier_px=20.0, bad_views=0):
    """A synthetic dataset with ground truth, as ``handeye simulate`` makes
    it (the same flags, the default camera and 9 x 6 chessboard)."""
    d = _handeye._simulate(setup, views, pixel_noise, seed, robot,
                           joint_noise_deg, pose_noise_deg, pose_noise_mm,
                           distortion, outliers, outlier_px, bad_views)
    return Dataset._wrap(d)


def _warn(messages):
    for m in messages:
        _warnings.warn(m, stacklevel=3)


def _array(value, what):
    try:
        a = _np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Error("%s: expected an array of numbers" % what) from None
    if not _np.all(_np.isfinite(a)):
        raise Error("%s: not a finite number" % what)
    return a


def _matrix(value, what):
    a = _array(value, what)
    if a.shape != (4, 4):
        raise Error("%s: expected a 4x4 rigid transform, got shape %s" %
                    (what, a.shape))
    return a.tolist()


def _numbers(value, what, ndim):
    a = _array(value, what)
    if a.ndim != ndim:
        raise Error("%s: expected %d dimension(s), got shape %s" %
                    (what, ndim, a.shape))
    return a.tolist()


def _corners(value, what):
    a = _array(value, what)
    if a.size == 0:
        return []
    if a.ndim != 2 or a.shape[1] != 3:
        raise Error("%s: expected K x 3 [id, u, v], got shape %s" %
                    (what, a.shape))
    ids = a[:, 0]
    if not _np.all(ids == _np.round(ids)):
        raise Error("%s: corner ids (column 0) must be integers" % what)
    return [[int(r[0]), float(r[1]), float(r[2])] for r in a]


def _plain(value, what):
    """A dict of the dataset format with numpy values made JSON numbers."""
    if isinstance(value, dict):
        return {str(k): _plain(v, "%s.%s" % (what, k))
                for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, what) for v in value]
    if isinstance(value, _np.ndarray):
        return _plain(value.tolist(), what)
    if isinstance(value, _np.generic):
        return value.item()
    if isinstance(value, float) and not _math.isfinite(value):
        raise Error("%s: not a finite number" % what)
    return value
