#!/usr/bin/env python3
"""Replay a recorded run (`trajectory.csv`) in MuJoCo's viewer on the exported scene.

    sandbox export mjcf --scene --out out/scene.xml
    sandbox run --out out/sts49
    python3 scripts/mjcf/replay_viewer.py out/scene.xml out/sts49/trajectory.csv [--speed 0.5]

Each sample's 31 joint angles (`q.l_ankle.roll`, ...) go to the hinges through `scene.joints.json`,
the bar's and the satellite's CoM positions and orientations (`bar.x` ... `bar.qz`) to their free
joints; MuJoCo only draws (`mj_kinematics`), it does not simulate. Needs a display.
"""
import argparse
import csv
import json
import time

import mujoco
import mujoco.viewer


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("trajectory")
    ap.add_argument("--speed", type=float, default=1.0)
    args = ap.parse_args()
    m = mujoco.MjModel.from_xml_path(args.scene)
    d = mujoco.MjData(m)
    jm = json.load(open(args.scene[: -len(".xml")] + ".joints.json"))
    rows = list(csv.DictReader(open(args.trajectory)))
    with mujoco.viewer.launch_passive(m, d) as viewer:
        t_prev = None
        for row in rows:
            if not viewer.is_running():
                break
            t = float(row["t"])
            for name, e in jm["joints"].items():
                d.qpos[e["qpos"]] = float(row["q." + name])
            for body, short in (("bar", "bar"), ("satellite", "sat")):
                a = jm["free_joints"][body]["qpos"]
                d.qpos[a:a + 7] = [float(row[f"{short}.{c}"]) for c in ("x", "y", "z", "qw", "qx", "qy", "qz")]
            mujoco.mj_kinematics(m, d)
            viewer.sync()
            if t_prev is not None:
                time.sleep(max(0.0, (t - t_prev) / args.speed))
            t_prev = t


if __name__ == "__main__":
    main()
