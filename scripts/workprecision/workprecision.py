"""Work-precision diagram of the 8 s dynamic coupling: the largest bar centre-of-mass error over the
run against wall time, for our integrators (reference engine), rapier at several steps and
iteration counts, and MuJoCo at several steps (docs/benchmarks.md, "Work-precision of the dynamic
coupling"). Run through `scripts/workprecision/run.sh`, which builds the examples and the venv.

Our points and rapier's are measured against our converged reference (DOPRI5 at rtol 1e-11,
atol 1e-14, whose own convergence is the DOPRI5 1e-10 point). MuJoCo runs a different scene (no
v-guide contact law, constant push; see `mujoco_scene.py`), so its error is against its own
converged solution (the same Euler method at 0.1 ms; MuJoCo's RK4 diverges on this scene at
0.1 ms, the explicit joint dampers being stiff). The timings alternate: every round runs
each of our settings once, then each MuJoCo step once; the table gives the median over rounds.

usage: workprecision.py --ours EXE --rapier EXE --mjcf FILE --scenario FILE --rounds N
                        --png FILE --table FILE
"""
import argparse
import json
import statistics
import subprocess
import sys

import numpy as np

import mujoco_scene

OURS = [
    "dopri5:1e-11:1e-14:0.01",  # the reference: first
    "dopri5:1e-10:1e-13:0.01",  # its own convergence
    "dopri5:1e-9:1e-12:0.01",
    "dopri5:1e-8:1e-11:0.01",
    "dopri5:1e-7:1e-10:0.01",
    "rk4:0.0025",
    "rk4:0.001",
    "ros2:0.01",
    "ros2:0.005",
    "ros2:0.0025",
    "ros34pw2:1e-7:1e-9:0.01",
    "ros34pw2:1e-6:1e-8:0.01",
    "ros34pw2:1e-5:1e-7:0.01",
    "ros34pw2:3e-5:3e-7:0.01",
    "ros34pw2:1e-4:1e-6:0.01",
]
RAPIER = [(0.002, 1), (0.001, 1), (0.0005, 1), (0.002, 4), (0.001, 2)]
MUJOCO = [0.004, 0.002, 0.001, 0.0005, 0.00025]
MUJOCO_REFERENCE_DT = 0.0001


def ours(exe, rounds):
    """{setting: {times: [...], error, drift, steps}} and the reference's bar samples."""
    out = {}
    reference = None
    for r in range(rounds):
        text = subprocess.run([exe, "--reps", "1", "--dump"] + OURS, check=True, capture_output=True,
                              text=True).stdout
        head, ref = text.split("# reference\n")
        for line in head.strip().splitlines():
            name, best, _, err, drift, acc, rej, ev = line.split()
            p = out.setdefault(name, {"times": []})
            p["times"].append(float(best))
            p.update(error=float(err), drift=float(drift), steps=int(acc) + int(rej), evaluations=int(ev))
        if reference is None:
            reference = np.array([[float(x) for x in l.split()] for l in ref.strip().splitlines()])
        yield out, reference


def rapier(exe, reference):
    pts = {}
    for dt, it in RAPIER:
        text = subprocess.run([exe, str(dt), str(it)], check=True, capture_output=True, text=True).stdout
        head, bar = text.split("# bar\n")
        _, _, _, wall, drift = head.split()
        b = np.array([[float(x) for x in l.split()] for l in bar.strip().splitlines()])
        n = min(len(b), len(reference))
        err = float(np.max(np.linalg.norm(b[:n, 1:] - reference[:n, 1:], axis=1)))
        pts[f"rapier:{dt}:{it}"] = {"times": [float(wall)], "error": err, "drift": float(drift)}
    return pts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ours", required=True)
    ap.add_argument("--rapier", required=True)
    ap.add_argument("--mjcf", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--png", required=True)
    ap.add_argument("--table", required=True)
    ap.add_argument("--no-rapier", action="store_true")
    a = ap.parse_args()

    scenes = {dt: mujoco_scene.build(a.mjcf, a.scenario, dt) for dt in MUJOCO}
    ref_scene = mujoco_scene.build(a.mjcf, a.scenario, MUJOCO_REFERENCE_DT)
    _, mj_ref, _ = mujoco_scene.run(*ref_scene)
    mj = {dt: {"times": []} for dt in MUJOCO}
    ours_pts, reference = {}, None
    for r, (o, ref) in enumerate(ours(a.ours, a.rounds)):
        ours_pts, reference = o, ref
        for dt in MUJOCO:
            wall, bar, drift = mujoco_scene.run(*scenes[dt])
            n = min(len(bar), len(mj_ref))
            mj[dt]["times"].append(wall)
            mj[dt]["error"] = float(np.max(np.linalg.norm(bar[:n] - mj_ref[:n], axis=1)))
            mj[dt]["drift"] = drift
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    rap = {} if a.no_rapier else rapier(a.rapier, reference)

    rows = []
    for name, p in ours_pts.items():
        if name == OURS[0]:
            continue
        rows.append(("reference engine", name, statistics.median(p["times"]), p["error"], p["drift"]))
    for name, p in rap.items():
        rows.append(("rapier", name, statistics.median(p["times"]), p["error"], p["drift"]))
    for dt, p in mj.items():
        rows.append(("MuJoCo", f"euler:{dt}",
                     statistics.median(p["times"]), p["error"], p["drift"]))
    with open(a.table, "w") as f:
        f.write("| engine | setting | wall s (median) | max bar CoM error m | loop drift m |\n|---|---|---|---|---|\n")
        for eng, name, t, e, dr in rows:
            f.write(f"| {eng} | `{name}` | {t:.3f} | {e:.1e} | {dr:.1e} |\n")
        f.write(json.dumps({"mujoco_times": {str(k): v["times"] for k, v in mj.items()},
                            "ours_times": {k: v["times"] for k, v in ours_pts.items()}}) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5.5))
    groups = {}
    for eng, name, t, e, dr in rows:
        key = eng if eng != "reference engine" else name.split(":")[0]
        groups.setdefault(key, []).append((t, max(e, 1e-13), name))
    markers = {"dopri5": "o-", "rk4": "s-", "ros2": "^-", "ros34pw2": "D-", "rapier": "v--", "MuJoCo": "x--"}
    for key, pts in groups.items():
        pts.sort()
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], markers.get(key, "o-"), label=key)
    ax.axhline(1e-6, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("wall time for the 8 s run, s (median over alternating rounds, loaded 2-core machine)")
    ax.set_ylabel("largest bar centre-of-mass error over the run, m")
    ax.set_title("Dynamic coupling: work-precision (MuJoCo against its own converged run)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)


if __name__ == "__main__":
    main()
