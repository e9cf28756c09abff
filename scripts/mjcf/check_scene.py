#!/usr/bin/env python3
"""MuJoCo check of the exported capture scene (`sandbox export mjcf --scene`).

Loads `crates/astronaut/golden/scene.xml` and its coordinate map `scene.joints.json` (both written by
`sandbox export mjcf --scene --out crates/astronaut/golden/scene.xml`) and

- checks that the map's qpos/qvel indices are MuJoCo's own joint addresses;
- at the keyframe `initial`, measures the weld residual (the equality rows of `efc_pos`: the
  keyframe is the dynamic coupling's assembled state, so the welds hold there);
- steps the scene for 1 s and requires that MuJoCo raised no warning;
- at the keyframe and at seeded random states (hinge angles inside their ranges, random hinge
  rates, random free-body orientations and angular velocities, free-body linear velocities zero so
  that the change of velocity coordinates has no rate term) writes the joint-space mass matrix
  (mj_fullM), the bias forces (qfrc_bias: Coriolis, centrifugal, gyroscopic; gravity is zero) and
  the passive forces (qfrc_passive: the eq. 6 springs and dampers) to
  `crates/astronaut/golden/mujoco_scene.json`, which `tests/it/mjcf_scene.rs` compares with our
  CRBA, RNEA and eq. 6 torques.

Run from the repository root through `scripts/mjcf/run.sh` (a venv with MuJoCo from pip).
"""
import json
import os
import sys

import mujoco
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GOLDEN = os.path.join(ROOT, "crates", "astronaut", "golden")
SEED = 1492
N_RANDOM = 4
# The welds are solved by the dynamic coupling's projection to ~1e-12 m; MuJoCo reads the
# keyframe from 17-digit decimal text.
WELD_RESIDUAL_MAX = 1e-9


def main():
    m = mujoco.MjModel.from_xml_path(os.path.join(GOLDEN, "scene.xml"))
    d = mujoco.MjData(m)
    jm = json.load(open(os.path.join(GOLDEN, "scene.joints.json")))
    assert (m.nq, m.nv) == (jm["nq"], jm["nv"]), (m.nq, m.nv)
    for name, e in list(jm["joints"].items()) + list(jm["free_joints"].items()):
        j = m.joint(name)
        assert (int(j.qposadr[0]), int(j.dofadr[0])) == (e["qpos"], e["qvel"]), name

    key = m.key("initial").id
    mujoco.mj_resetDataKeyframe(m, d, key)
    mujoco.mj_forward(m, d)
    eq = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    residual = float(np.abs(d.efc_pos[: d.nefc][eq]).max())
    assert eq.sum() == 18, f"{eq.sum()} equality rows, expected 3 welds x 6"
    assert residual < WELD_RESIDUAL_MAX, f"weld residual at the keyframe {residual}"

    # One simulated second from the keyframe: no warning (no instability, no overflow).
    for _ in range(int(round(1.0 / m.opt.timestep))):
        mujoco.mj_step(m, d)
    warnings = {mujoco.mjtWarning(i).name: int(d.warning[i].number)
                for i in range(len(d.warning)) if d.warning[i].number}
    assert not warnings, warnings
    assert np.all(np.isfinite(d.qpos)), "non-finite state after 1 s"

    rng = np.random.default_rng(SEED)
    states = []
    for s in range(N_RANDOM + 1):
        mujoco.mj_resetDataKeyframe(m, d, key)
        if s > 0:
            for name, e in jm["joints"].items():
                lo, hi = m.jnt_range[m.joint(name).id]
                d.qpos[e["qpos"]] = rng.uniform(lo, hi)
                d.qvel[e["qvel"]] = rng.uniform(-2, 2)
            for name, e in jm["free_joints"].items():
                u = rng.normal(size=4)
                d.qpos[e["qpos"] + 3:e["qpos"] + 7] = u / np.linalg.norm(u)
                d.qvel[e["qvel"]:e["qvel"] + 3] = 0.0
                d.qvel[e["qvel"] + 3:e["qvel"] + 6] = rng.uniform(-1, 1, 3)
        mujoco.mj_forward(m, d)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, full)
        states.append({"keyframe": s == 0, "qpos": d.qpos.tolist(), "qvel": d.qvel.tolist(),
                       "mass_matrix": full.tolist(), "bias": d.qfrc_bias.tolist(),
                       "passive": d.qfrc_passive.tolist()})
    out = {"generator": f"scripts/mjcf/check_scene.py, MuJoCo {mujoco.__version__}",
           "weld_residual_at_keyframe": residual, "warnings_after_1s": warnings,
           "nq": m.nq, "nv": m.nv, "states": states}
    with open(os.path.join(GOLDEN, "mujoco_scene.json"), "w") as fh:
        json.dump(out, fh)
    print(f"scene.xml: nq={m.nq} nv={m.nv}, weld residual at the keyframe {residual:.2e}, "
          f"no warnings over 1 s; wrote mujoco_scene.json ({len(states)} states)")


if __name__ == "__main__":
    sys.exit(main())
