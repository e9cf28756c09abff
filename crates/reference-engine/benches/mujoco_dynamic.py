"""MuJoCo timing of the dynamic-coupling scene, the anchor of the Rust benchmark (`cargo bench -p reference-engine --bench dynamic`).

Builds the same 43-dof scene in MuJoCo: the astronaut from `sandbox export mjcf` (balls as three
hinges, 31 dof), the capture bar and the satellite as free bodies (6 + 6 dof), the three loop closures
as weld equalities (right boot to the world, each palm to the bar at its initial relative pose), eq. 6
joint springs and dampers (k, b of Table 1, spring reference = the Table 1 posture), zero gravity, the
satellite spinning at 1 rpm, 1 ms time step (MuJoCo's default Euler, implicit in joint damping).
MuJoCo has no v-guide contact law, stops or hand push here, so it does strictly less work per step
than our run. Prints the wall time per step and per 8 s, and the largest weld drift (m).

Usage: cargo run --release -p sandbox -- export mjcf --out /tmp/astronaut.xml
       python3 crates/reference-engine/benches/mujoco_dynamic.py /tmp/astronaut.xml assets/sts49.json
"""
import json
import math
import sys
import time

import mujoco
import numpy as np

astro_xml, asset = sys.argv[1], sys.argv[2]
scn = json.load(open(asset))
text = open(astro_xml).read()

# Initial posture and the frames the welds hold.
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
r_w = bar["wheel_diameter"]["value"] / 2
# Bar frame at its CoM: wheel centre 0.81 m left (-z) and 0.31 m forward (+x) of it (docs/model.md, "Geometry").
wheel_body = np.array([bar["com_behind_front"]["value"], 0.0, -bar["com_right_of_wheel"]["value"]])
half = bar["guide_spacing"]["value"] / 2
guide_left = wheel_body + np.array([0, 0, -half])
bar_pos = (pl + pr) / 2 - wheel_body
gap = scn["initial"]["gap"]["value"]
ring_c = np.array(sat["ring"]["centre_body"]["value"])
wheel = bar_pos + wheel_body
sat_pos = np.array([bar_pos[0] + guide_left[0] + gap - ring_c[0], wheel[1] - ring_c[1], wheel[2] - ring_c[2]])
spin = sat["spin_rate"]["value"] * 2 * math.pi / 60

# Joint springs and dampers (Table 1, per joint name without side prefix).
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
# The keyframe only covers the astronaut; drop it and set the posture by hand.
start = text.index("  <keyframe>")
end = text.index("</keyframe>") + len("</keyframe>")
key_qpos = m0.key_qpos[0].copy()
text = text[:start] + text[end:]
m = mujoco.MjModel.from_xml_string(text)
assert m.nv == 43, m.nv
m.qpos_spring[:31] = key_qpos  # spring reference = Table 1 posture (eq. 6 bias)
d = mujoco.MjData(m)

# The hand push of eq. 4 at t = 0 (C_p (R - e) with e = shoulder midpoint to wheel centre), held
# constant and split between the palms, applied as world forces at the palm sites (a constant
# xfrc_applied, so Python does nothing inside the timed loop).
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
    d.qvel[40] = spin  # satellite angular velocity about x (free joint: lin 3, ang 3)
    mujoco.mj_forward(m, d)
    for palm, body in (("left_palm", "l_hand"), ("right_palm", "r_hand")):
        ip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, palm)
        ib = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        f = np.array([push / 2, 0.0, 0.0])
        d.xfrc_applied[ib, :3] = f
        d.xfrc_applied[ib, 3:] = np.cross(d.site_xpos[ip] - d.xipos[ib], f)

def site_pair_gap(a, b):
    ia = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, a)
    ib = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, b)
    return np.linalg.norm(d.site_xpos[ia] - d.site_xpos[ib])

steps = int(round(8.0 / m.opt.timestep))
times = []
for rep in range(5):
    reset()
    t0 = time.perf_counter()
    drift = 0.0
    for _ in range(steps):
        mujoco.mj_step(m, d)
        if rep == 0:
            drift = max(drift, site_pair_gap("right_boot", "boot_anchor"),
                        site_pair_gap("left_palm", "bar_left"), site_pair_gap("right_palm", "bar_right"))
    times.append(time.perf_counter() - t0)
    if rep == 0:
        max_drift = drift
best = min(times[1:])
print(f"mujoco {mujoco.__version__}: nv = {m.nv}, {steps} steps of {m.opt.timestep * 1e3:.1f} ms, push {push:.2f} N")
print(f"8 s run: best {best:.3f} s, median {sorted(times[1:])[len(times[1:]) // 2]:.3f} s "
      f"({best / steps * 1e6:.1f} us per step); max weld drift {max_drift:.2e} m")
