#!/usr/bin/env python3
"""MuJoCo cross-check of the exported MJCF (pip install mujoco).

Loads `crates/astronaut/golden/astronaut.xml` (written by `sandbox export mjcf --out ...`), and at seeded
random joint angles, rates and accelerations writes MuJoCo's joint-space inertia matrix (mj_fullM),
inverse-dynamics forces (mj_inverse: no gravity, damping or armature, so this is RNEA) and the palm and
boot site positions to `crates/astronaut/golden/mujoco.json`, every dof named (`l_ankle.roll`, ...).
The Rust test compares them with the Euler-chain model, whose coordinates are the same anatomical angles.

Run from the repository root:  python3 crates/astronaut/golden/make_mujoco_golden.py
"""
import json
import os

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = 4242
N_STATES = 5


def main():
    m = mujoco.MjModel.from_xml_path(os.path.join(HERE, "astronaut.xml"))
    d = mujoco.MjData(m)
    names = [m.joint(i).name for i in range(m.njnt)]
    rng = np.random.default_rng(SEED)
    states = []
    for _ in range(N_STATES):
        q = rng.uniform(-1.2, 1.2, m.nq)
        v = rng.uniform(-2, 2, m.nv)
        a = rng.uniform(-2, 2, m.nv)
        d.qpos[:], d.qvel[:], d.qacc[:] = q, v, a
        mujoco.mj_forward(m, d)
        d.qacc[:] = a
        mujoco.mj_inverse(m, d)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, full)
        sites = {m.site(i).name: d.site_xpos[i].tolist() for i in range(m.nsite)}
        states.append({"q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
                       "inverse": d.qfrc_inverse.tolist(), "mass_matrix": full.tolist(), "sites": sites})
    out = {"generator": f"crates/astronaut/golden/make_mujoco_golden.py, MuJoCo {mujoco.__version__}",
           "dof_names": names, "states": states}
    with open(os.path.join(HERE, "mujoco.json"), "w") as fh:
        json.dump(out, fh)
    print(f"wrote mujoco.json: nv={m.nv} states={N_STATES}")


if __name__ == "__main__":
    main()
