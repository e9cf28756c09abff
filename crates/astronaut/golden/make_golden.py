#!/usr/bin/env python3
"""Golden vectors for the multibody crate, made with Pinocchio (pip install pin, version 4.x).

Builds the STS-49 astronaut independently of the Rust builder, straight from the raw asset
`assets/sts49.json` (segment geometry of docs/model.md, Table 1 inertias, torso = head + trunk + PLSS by the
parallel-axis theorem), as a Pinocchio tree rooted at the left ankle, and writes RNEA (with external
forces), CRBA, ABA, palm placements and palm Jacobians at seeded random states to
`crates/astronaut/golden/*.json`, converted to the Rust crate's conventions:

- stacked spatial vectors angular:linear (Pinocchio uses linear:angular);
- coordinates in the scenario's joint order (Euler balls roll, yaw, pitch; quaternions x, y, z, w);
- inverted (left-leg) quaternion balls: the Rust q is the anatomical R_distal_in_proximal = A, the
  Pinocchio joint carries A^T, so q_pin = conj(q); v_pin = -A v (v = distal angular velocity in distal
  axes), a_pin = -A a (the velocity-product term vanishes: A [v]x v = 0);
- free bodies: v_rust = (angular, linear) body twist, v_pin = (linear, angular).
With v_pin = T v_rust: tau_rust = T^T tau_pin, M_rust = T^T M_pin T, ddq_rust = T^-1 ddq_pin, J_rust = J_pin T.

The right foot is the asset's `mass_properties.foot` and `anthropometry.foot_com` (an estimate from de
Leva 1996; frame at the right ankle centre).

Run from the repository root:  python3 crates/astronaut/golden/make_golden.py
"""
import json
import os

import numpy as np
import pinocchio as pin

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
OUT = os.path.dirname(os.path.abspath(__file__))
N_STATES = 5
SEED = 20240613

JOINTS = ["l_ankle", "l_knee", "l_hip", "r_ankle", "r_knee", "r_hip", "sacroiliac",
          "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist"]
HINGES = {"l_knee", "r_knee", "l_elbow", "r_elbow"}
# The tree grows distal -> proximal through these (left boot = ground).
INVERTED = {"l_ankle", "l_knee", "l_hip"}


def val(q):
    return q["value"]


def load_geometry():
    d = json.load(open(os.path.join(ROOT, "assets", "sts49.json")))
    a = d["astronaut"]
    mp = a["mass_properties"]
    an = {k: val(v) for k, v in a["anthropometry"].items()}

    def row(name):
        return val(mp[name]["mass"]), np.diag(val(mp[name]["principal_inertia"]))

    down = lambda l: np.array([0.0, -l, 0.0])
    seg = {}  # name -> (mass, com in anatomical frame, inertia about com)
    for side in "lr":
        m, i = row("lower_leg"); seg[f"{side}_lower_leg"] = (m, down(an["lower_leg_com"]), i)
        m, i = row("upper_leg"); seg[f"{side}_upper_leg"] = (m, down(an["upper_leg_com"]), i)
        m, i = row("upper_arm"); seg[f"{side}_upper_arm"] = (m, down(an["upper_arm_com"]), i)
        m, i = row("forearm"); seg[f"{side}_forearm"] = (m, down(an["forearm_com"]), i)
        m, i = row("hand"); seg[f"{side}_hand"] = (m, down(an["hand_com"]), i)
    m, i = row("pelvis"); seg["pelvis"] = (m, np.array([0.0, an["pelvis_com_height"], 0.0]), i)
    parts = [(row(n)[0], np.array(an[f"{n}_com"]), row(n)[1]) for n in ("head", "trunk", "plss")]
    mt = sum(p[0] for p in parts)
    ct = sum(p[0] * p[1] for p in parts) / mt
    it = sum(p[2] + p[0] * (np.dot(p[1] - ct, p[1] - ct) * np.eye(3) - np.outer(p[1] - ct, p[1] - ct))
             for p in parts)
    seg["torso"] = (mt, ct, it)
    hw, sh, sw = an["hip_half_width"], an["shoulder_height"], an["shoulder_half_width"]
    z = lambda s: np.array([0.0, 0.0, s])
    # joint -> (proximal, distal, centre in proximal frame)
    joints = {
        "l_ankle": ("l_lower_leg", None, down(an["lower_leg_length"])),
        "l_knee": ("l_upper_leg", "l_lower_leg", down(an["upper_leg_length"])),
        "l_hip": ("pelvis", "l_upper_leg", z(-hw)),
        "r_ankle": ("r_lower_leg", None, down(an["lower_leg_length"])),
        "r_knee": ("r_upper_leg", "r_lower_leg", down(an["upper_leg_length"])),
        "r_hip": ("pelvis", "r_upper_leg", z(hw)),
        "sacroiliac": ("pelvis", "torso", np.array([0.0, an["sacroiliac_height"], 0.0])),
        "l_shoulder": ("torso", "l_upper_arm", np.array([0.0, sh, -sw])),
        "l_elbow": ("l_upper_arm", "l_forearm", down(an["upper_arm_length"])),
        "l_wrist": ("l_forearm", "l_hand", down(an["forearm_length"])),
        "r_shoulder": ("torso", "r_upper_arm", np.array([0.0, sh, sw])),
        "r_elbow": ("r_upper_arm", "r_forearm", down(an["upper_arm_length"])),
        "r_wrist": ("r_forearm", "r_hand", down(an["forearm_length"])),
    }
    palm = down(an["hand_length"])
    m, i = row("foot")
    seg["r_foot"] = (m, np.array(an["foot_com"]), i)
    free = {
        "satellite": (val(d["satellite"]["mass"]), np.diag(val(d["satellite"]["principal_inertia"]))),
        "bar": (val(d["bar"]["mass"]), np.diag(val(d["bar"]["principal_inertia"]))),
    }
    return seg, joints, palm, free


class Builder:
    """Pinocchio tree plus the map from Rust coordinates to Pinocchio coordinates."""

    def __init__(self, balls, with_free):
        self.balls = balls
        self.model = pin.Model()
        self.model.gravity = pin.Motion.Zero()  # orbital free fall, as the Rust astronaut model
        self.seg_joint = {}  # segment -> pinocchio joint id of its body
        self.seg_tree_origin = {}  # segment -> tree-frame origin in its anatomical frame
        # Per anatomical joint: list of (pinocchio joint id, kind) in the Rust coordinate order.
        self.coord = {}
        self.with_free = with_free

    def add(self, parent, jmodel, placement, name, inertia):
        jid = self.model.addJoint(parent, jmodel, placement, name)
        self.model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        return jid

    def add_anatomical(self, jname, parent_jid, centre, inverted, inertia, body_name):
        place = pin.SE3(np.eye(3), centre)
        sign = -1.0 if inverted else 1.0
        zero = pin.Inertia.Zero()
        if jname in HINGES:
            jid = self.add(parent_jid, pin.JointModelRevoluteUnaligned(0, 0, sign), place, jname, inertia)
            self.coord[jname] = [("rev", jid)]
            return jid
        if self.balls == "quaternion":
            jid = self.add(parent_jid, pin.JointModelSpherical(), place, jname, inertia)
            self.coord[jname] = [("sph_inv" if inverted else "sph", jid)]
            return jid
        axes = {"roll": (1, 0, 0), "yaw": (0, 1, 0), "pitch": (0, 0, 1)}
        order = ["pitch", "yaw", "roll"] if inverted else ["roll", "yaw", "pitch"]
        ids = {}
        p = parent_jid
        for k, lab in enumerate(order):
            last = k == 2
            ax = [sign * c for c in axes[lab]]
            p = self.add(p, pin.JointModelRevoluteUnaligned(*ax), place if k == 0 else pin.SE3.Identity(),
                         f"{jname}.{lab}", inertia if last else zero)
            ids[lab] = p
        self.coord[jname] = [("rev", ids["roll"]), ("rev", ids["yaw"]), ("rev", ids["pitch"])]
        return p

    def build(self, seg, joints, palm, free):
        def inertia_of(s, origin):
            m, c, i = seg[s]
            return pin.Inertia(m, c - origin, i)

        # Left leg, distal to proximal.
        ll, ul = "l_lower_leg", "l_upper_leg"
        o_ll = joints["l_ankle"][2]  # tree origin of the lower leg: the ankle
        j = self.add_anatomical("l_ankle", 0, np.zeros(3), True, inertia_of(ll, o_ll), ll)
        self.seg_joint[ll], self.seg_tree_origin[ll] = j, o_ll
        o_ul = joints["l_knee"][2]
        j = self.add_anatomical("l_knee", j, -o_ll, True, inertia_of(ul, o_ul), ul)
        self.seg_joint[ul], self.seg_tree_origin[ul] = j, o_ul
        o_pe = joints["l_hip"][2]
        j = self.add_anatomical("l_hip", j, -o_ul, True, inertia_of("pelvis", o_pe), "pelvis")
        self.seg_joint["pelvis"], self.seg_tree_origin["pelvis"] = j, o_pe
        # Everything else grows proximal to distal from the pelvis.
        rest = ["r_hip", "r_knee", "r_ankle", "sacroiliac", "l_shoulder", "l_elbow", "l_wrist",
                "r_shoulder", "r_elbow", "r_wrist"]
        for name in rest:
            prox, dist, centre = joints[name]
            parent = self.seg_joint[prox]
            c = centre - self.seg_tree_origin[prox]
            if dist is None:
                inertia = inertia_of("r_foot", np.zeros(3))
                jid = self.add_anatomical(name, parent, c, False, inertia, "r_foot")
                self.model.addFrame(pin.Frame("right_boot", jid, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
            else:
                jid = self.add_anatomical(name, parent, c, False, inertia_of(dist, np.zeros(3)), dist)
                self.seg_joint[dist], self.seg_tree_origin[dist] = jid, np.zeros(3)
        for side, hand in (("left", "l_hand"), ("right", "r_hand")):
            self.model.addFrame(pin.Frame(f"{side}_palm", self.seg_joint[hand], pin.SE3(np.eye(3), palm),
                                          pin.FrameType.OP_FRAME))
        if self.with_free:
            for name in ("satellite", "bar"):
                m, i = free[name]
                jid = self.add(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), name, pin.Inertia(m, np.zeros(3), i))
                self.coord[name] = [("free", jid)]
        self.data = self.model.createData()
        # Rust coordinate layout.
        self.layout = []  # (kind, pin joint, rust idx_q, rust idx_v)
        iq = iv = 0
        for name in JOINTS + (["satellite", "bar"] if self.with_free else []):
            for kind, jid in self.coord[name]:
                nq, nv = {"rev": (1, 1), "sph": (4, 3), "sph_inv": (4, 3), "free": (7, 6)}[kind]
                self.layout.append((kind, jid, iq, iv))
                iq += nq
                iv += nv
        self.nq, self.nv = iq, iv
        assert self.nv == self.model.nv and self.nq == self.model.nq

    def random_q(self, rng):
        q = np.zeros(self.nq)
        for kind, jid, iq, iv in self.layout:
            if kind == "rev":
                q[iq] = rng.uniform(-1.2, 1.2)
            else:
                off = iq + (3 if kind == "free" else 0)
                if kind == "free":
                    q[iq:iq + 3] = rng.uniform(-1, 1, 3)
                u = rng.normal(size=4)
                q[off:off + 4] = u / np.linalg.norm(u)
        return q

    def to_pin(self, q):
        """q_pin and T with v_pin = T v_rust."""
        qp = np.zeros(self.model.nq)
        t = np.zeros((self.model.nv, self.nv))
        for kind, jid, iq, iv in self.layout:
            j = self.model.joints[jid]
            pq, pv = j.idx_q, j.idx_v
            if kind == "rev":
                qp[pq] = q[iq]
                t[pv, iv] = 1.0
            elif kind == "sph":
                qp[pq:pq + 4] = q[iq:iq + 4]
                t[pv:pv + 3, iv:iv + 3] = np.eye(3)
            elif kind == "sph_inv":
                x, y, z, w = q[iq:iq + 4]
                qp[pq:pq + 4] = [-x, -y, -z, w]
                a = pin.Quaternion(w, x, y, z).toRotationMatrix()
                t[pv:pv + 3, iv:iv + 3] = -a
            else:
                qp[pq:pq + 7] = q[iq:iq + 7]
                t[pv:pv + 3, iv + 3:iv + 6] = np.eye(3)  # pin linear <- rust linear
                t[pv + 3:pv + 6, iv:iv + 3] = np.eye(3)  # pin angular <- rust angular
        return qp, t


def swap6(x):
    return np.concatenate([x[3:6], x[0:3]])


def run(balls, with_free, fname):
    seg, joints, palm, free = load_geometry()
    b = Builder(balls, with_free)
    b.build(seg, joints, palm, free)
    model, data = b.model, b.data
    rng = np.random.default_rng(SEED + (7 if balls == "quaternion" else 0) + (13 if with_free else 0))
    states = []
    for _ in range(N_STATES):
        q = b.random_q(rng)
        v = rng.uniform(-2, 2, b.nv)
        a = rng.uniform(-2, 2, b.nv)
        tau_in = rng.uniform(-20, 20, b.nv)
        fext_named = {s: rng.uniform(-10, 10, 6) for s in ("l_hand", "r_hand", "torso")}  # rust ang:lin
        qp, t = b.to_pin(q)
        vp, ap = t @ v, t @ a
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        for s, f in fext_named.items():
            fext[b.seg_joint[s]] = pin.Force(f[3:6], f[0:3])
        tau_pin = pin.rnea(model, data, qp, vp, ap, fext).copy()
        tau = t.T @ tau_pin
        m_pin = pin.crba(model, data, qp).copy()
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        m = t.T @ m_pin @ t
        tau_in_pin = np.linalg.solve(t.T, tau_in)
        ddq_pin = pin.aba(model, data, qp, vp, tau_in_pin, fext).copy()
        ddq = np.linalg.solve(t, ddq_pin)
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacements(model, data)
        frames = {}
        for name in ("left_palm", "right_palm", "right_boot"):
            fid = model.getFrameId(name)
            om = data.oMf[fid]
            jac = pin.computeFrameJacobian(model, data, qp, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            jac = np.vstack([jac[3:6], jac[0:3]]) @ t
            frames[name] = {
                "translation": om.translation.tolist(),
                "rotation": om.rotation.tolist(),
                "jacobian": jac.tolist(),
            }
        states.append({
            "q": q.tolist(), "v": v.tolist(), "a": a.tolist(), "tau_in": tau_in.tolist(),
            "fext": {s: f.tolist() for s, f in fext_named.items()},
            "rnea": tau.tolist(), "crba": m.tolist(), "aba": ddq.tolist(), "frames": frames,
        })
    out = {
        "generator": f"crates/astronaut/golden/make_golden.py, Pinocchio {pin.__version__}",
        "balls": balls, "free_bodies": with_free, "nq": b.nq, "nv": b.nv,
        "conventions": "rust coordinates and ang:lin stacking; fext per segment in its body frame (ang:lin)",
        "states": states,
    }
    with open(os.path.join(OUT, fname), "w") as fh:
        json.dump(out, fh)
    print(f"wrote {fname}: nq={b.nq} nv={b.nv} states={N_STATES}")


if __name__ == "__main__":
    run("euler", False, "astronaut_euler.json")
    run("quaternion", False, "astronaut_quaternion.json")
    run("quaternion", True, "system_43_quaternion.json")
    run("euler", True, "system_43_euler.json")
