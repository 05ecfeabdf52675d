#!/usr/bin/python3
"""Maintainer script: the real-data runs of README "Checked by hand", redone.

Runs `handeye import` then `handeye calibrate --noloo` with the current
defaults on the public datasets kept outside the repository (default
/work/shared/datasets; not part of the project, never copied into it) and
prints a Markdown table of what each run gives: views used, the final
residual, the noise model, and the two unknowns (translation in mm,
rotation vector in degrees) as `calibrate` prints them. Standard library
only; needs a built handeye (default build/bin/handeye).

  scripts/real_data_table.py [--datasets DIR] [--handeye BIN] [--work DIR]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def runs(root):
    """(name, import arguments) per dataset found under root."""
    visp = os.path.join(root, "visp_franka")
    rct = os.path.join(root, "industrial_calibration")
    eth = os.path.join(root, "ethz_robot_arm")
    table = [
        ("ViSP Franka eye-in-hand, 9x6 chessboard",
         ["--from=visp", "--in=" + os.path.join(visp, "data-eye-in-hand")]),
        ("ViSP Franka eye-to-hand, AprilTag (id from the images)",
         ["--from=visp", "--in=" + os.path.join(visp, "data-eye-to-hand")]),
        ("ROS-I 10x10 circle grid, calibrated intrinsics",
         ["--from=industrial_calibration",
          "--in=" + os.path.join(rct, "test_set_10x10"),
          "--intrinsics=542.324,543.515,320.474,226.039"]),
        ("ROS-I ChArUco, eye-to-hand",
         ["--from=industrial_calibration",
          "--in=" + os.path.join(rct, "test_set_charuco")]),
        ("ETH robot_arm streams",
         ["--from=streams",
          "--robot=" + os.path.join(
              eth, "robot_arm_complete_bag_color_and_ir_base_link_sr300_hinge.csv"),
          "--camera=" + os.path.join(
              eth, "robot_arm_complete_bag_color_and_ir_target_ir.csv"),
          "--camera_pose=target_from_camera"]),
    ]
    for name, args in table:
        paths = [a.split("=", 1)[1] for a in args
                 if a.startswith(("--in=", "--robot=", "--camera="))]
        if all(os.path.exists(p) for p in paths):
            yield name, args


def summary(text):
    """The figures of calibrate's console output."""
    def find(pattern):
        m = re.search(pattern, text, re.M)
        return m.group(1).strip() if m else "?"
    unknowns = re.findall(r"^  (\w+_from_\w+): (t = .*)$", text, re.M)
    return {
        "views": find(r"^  \w+, (\d+ of \d+ (?:views|robot poses)) used"),
        "rejected": find(r"^  \d+ corners and (\d+) views rejected"),
        "residual": find(r"^  (?:reprojection|pose residual) RMS: (.*)$"),
        "noise": find(r"^  noise model: (\w+)"),
        "unknowns": "; ".join("`%s` %s" % u for u in unknowns),
        "qa": find(r"^  (QA \w+)"),
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--datasets", default="/work/shared/datasets")
    parser.add_argument("--handeye",
                        default=os.path.join(here, "..", "build", "bin",
                                             "handeye"))
    parser.add_argument("--work", default=None,
                        help="keep the runs here (default: a temporary folder)")
    a = parser.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="handeye_real_data_")
    print("| dataset | views (before rejection) | residual RMS (closed form, refined) | "
          "noise model | unknowns (mm, deg) | QA |")
    print("|---|---|---|---|---|---|")
    failed = 0
    for k, (name, args) in enumerate(runs(a.datasets)):
        out = os.path.join(work, str(k))
        imported = subprocess.run([a.handeye, "import"] + args +
                                  ["--out=" + os.path.join(out, "imported")],
                                  capture_output=True, text=True)
        if imported.returncode != 0:
            print("| %s | import failed: %s | | | | |" %
                  (name, imported.stderr.strip().splitlines()[-1]))
            failed += 1
            continue
        cal = subprocess.run(
            [a.handeye, "calibrate",
             "--dataset=" + os.path.join(out, "imported", "dataset.yaml"),
             "--out=" + os.path.join(out, "calibrated"), "--noloo"],
            capture_output=True, text=True)
        if cal.returncode not in (0, 4):
            print("| %s | calibrate exit %d: %s | | | | |" %
                  (name, cal.returncode, cal.stderr.strip().splitlines()[-1]))
            failed += 1
            continue
        s = summary(cal.stdout)
        print("| %s | %s, %s rejected | %s | %s | %s | %s |" %
              (name, s["views"], s["rejected"], s["residual"], s["noise"],
               s["unknowns"], s["qa"]))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
