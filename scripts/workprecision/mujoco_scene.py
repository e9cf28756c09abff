"""The dynamic-coupling scene in MuJoCo, built from the astronaut MJCF of `sandbox export mjcf`.

The same construction as `crates/reference-engine/benches/mujoco_dynamic.py`: the astronaut (balls
as three hinges, 31 dof, rooted at the left ankle), the capture bar and the satellite as free
bodies (6 + 6 dof), the three loop closures as weld equalities (right boot to the world, each palm
to the bar at its initial relative pose), eq. 6 joint springs and dampers (k, b of Table 1, spring
reference = the Table 1 posture), zero gravity, the satellite spinning at 1 rpm, the hand push of
eq. 4 at t = 0 held constant and split between the palms (`xfrc_applied`). No v-guide contact law
and no joint stops: every difference from our scene is listed in docs/benchmarks.md.
"""
import json
import math

import mujoco
import numpy as np


def build(astro_xml, asset, dt, integrator="euler"):
    """(model, data, reset, weld_drift): `reset()` puts the scene at t = 0 with the push applied;
    `weld_drift(d)` is the largest weld position error (m) of the state in `d`."""
    scn = json.load(open(asset))
    text = open(astro_xml).read()
    m0 = mujoco.MjModel.from_xml_string(text)
    d0 = mujoco.MjData(m0)
    mujoco.mj_resetDataKeyframe(m0, d0, 0)
    mujoco.mj_kinematics(m0, d0)

    def site(name):
        i = mujoco.mj_name2id(m0, mujoco.mjtObj.mjOBJ_SITE, name)
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, d0.site_xmat[i])
        return d0.site_xpos[i].copy(), q

    pl, ql = site("left_palm")
    pr, qr = site("right_palm")
    pb, qb = site("right_boot")
    bar = scn["bar"]
    sat = scn["satellite"]
    wheel_body = np.array([bar["com_behind_front"]["value"], 0.0, -bar["com_right_of_wheel"]["value"]])
    half = bar["guide_spacing"]["value"] / 2
    guide_left = wheel_body + np.array([0, 0, -half])
    bar_pos = (pl + pr) / 2 - wheel_body
    gap = scn["initial"]["gap"]["value"]
    ring_c = np.array(sat["ring"]["centre_body"]["value"])
    wheel = bar_pos + wheel_body
    sat_pos = np.array([bar_pos[0] + guide_left[0] + gap - ring_c[0], wheel[1] - ring_c[1], wheel[2] - ring_c[2]])
    spin = sat["spin_rate"]["value"] * 2 * math.pi / 60

    joints = scn["astronaut"]["joints"]
    deg = math.pi / 180

    def spring(name):
        base = name.split(".")[0]
        base = base[2:] if base[:2] in ("l_", "r_") else base
        j = joints[base]
        return j["stiffness"]["value"] / deg, j["damping"]["value"] / deg

    lines = []
    for line in text.splitlines():
        if "<joint " in line and 'type="hinge"' in line:
            name = line.split('name="')[1].split('"')[0]
            k, b = spring(name)
            line = line.replace("/>", f' stiffness="{k}" damping="{b}"/>')
        lines.append(line)
    text = "\n".join(lines)
    fmt = lambda v: " ".join(repr(float(x)) for x in v)
    bi = bar["principal_inertia"]["value"]
    si = sat["principal_inertia"]["value"]
    extra = f"""
    <site name="boot_anchor" pos="{fmt(pb)}" quat="{fmt(qb)}"/>
    <body name="bar" pos="{fmt(bar_pos)}">
      <freejoint name="bar"/>
      <inertial pos="0 0 0" mass="{bar['mass']['value']}" diaginertia="{fmt(bi)}"/>
      <site name="bar_left" pos="{fmt(pl - bar_pos)}" quat="{fmt(ql)}"/>
      <site name="bar_right" pos="{fmt(pr - bar_pos)}" quat="{fmt(qr)}"/>
    </body>
    <body name="satellite" pos="{fmt(sat_pos)}">
      <freejoint name="satellite"/>
      <inertial pos="0 0 0" mass="{sat['mass']['value']}" diaginertia="{fmt(si)}"/>
    </body>
  </worldbody>
  <equality>
    <weld site1="right_boot" site2="boot_anchor"/>
    <weld site1="left_palm" site2="bar_left"/>
    <weld site1="right_palm" site2="bar_right"/>
  </equality>"""
    text = text.replace("  </worldbody>", extra, 1)
    start = text.index("  <keyframe>")
    end = text.index("</keyframe>") + len("</keyframe>")
    key_qpos = m0.key_qpos[0].copy()
    text = text[:start] + text[end:]
    m = mujoco.MjModel.from_xml_string(text)
    assert m.nv == 43, m.nv
    m.qpos_spring[:31] = key_qpos
    m.opt.timestep = dt
    m.opt.integrator = {
        "euler": mujoco.mjtIntegrator.mjINT_EULER,
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    }[integrator]
    d = mujoco.MjData(m)

    hand = scn["hand"]
    ls, _ = site("left_shoulder")
    rs, _ = site("right_shoulder")
    e0 = np.linalg.norm(wheel - (ls + rs) / 2)
    push = hand["c_p"]["value"] * (hand["reach"]["value"] - e0)

    def reset():
        mujoco.mj_resetData(m, d)
        d.qpos[:31] = key_qpos
        d.qpos[31:34] = bar_pos
        d.qpos[34:38] = [1, 0, 0, 0]
        d.qpos[38:41] = sat_pos
        d.qpos[41:45] = [1, 0, 0, 0]
        d.qvel[40] = spin
        mujoco.mj_forward(m, d)
        for palm, body in (("left_palm", "l_hand"), ("right_palm", "r_hand")):
            ip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, palm)
            ib = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
            f = np.array([push / 2, 0.0, 0.0])
            d.xfrc_applied[ib, :3] = f
            d.xfrc_applied[ib, 3:] = np.cross(d.site_xpos[ip] - d.xipos[ib], f)

    pairs = [
        (mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, a), mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, b))
        for a, b in (("right_boot", "boot_anchor"), ("left_palm", "bar_left"), ("right_palm", "bar_right"))
    ]

    def weld_drift(data):
        return max(np.linalg.norm(data.site_xpos[a] - data.site_xpos[b]) for a, b in pairs)

    return m, d, reset, weld_drift


def run(m, d, reset, weld_drift, duration=8.0, sample=0.01):
    """One run: (wall time s, bar CoM at every `sample` s as an (n, 3) array, largest weld drift m).
    The timed loop is `mj_step` alone; the samples and the drift are read between steps outside
    the clock."""
    import time

    steps = int(round(duration / m.opt.timestep))
    every = max(1, int(round(sample / m.opt.timestep)))
    reset()
    bar = [d.qpos[31:34].copy()]
    drift = 0.0
    wall = 0.0
    done = 0
    while done < steps:
        n = min(every, steps - done)
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d)
        wall += time.perf_counter() - t0
        done += n
        bar.append(d.qpos[31:34].copy())
        mujoco.mj_kinematics(m, d)  # site positions of the current qpos (mj_step left the last step's)
        drift = max(drift, weld_drift(d))
    return wall, np.array(bar), drift
