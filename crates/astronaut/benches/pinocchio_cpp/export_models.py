#!/usr/bin/env python3
"""Writes the benchmark models (built by golden/make_golden.py's independent builder) as plain text for
bench.cpp: one line per joint `type parent ax ay az  R(9, row-major) p(3)  mass c(3) I(9)`.
Usage: python3 export_models.py OUTDIR"""
import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("golden", os.path.join(HERE, "..", "..", "golden", "make_golden.py"))
golden = importlib.util.module_from_spec(spec)
spec.loader.exec_module(golden)


def main(out):
    seg, joints, palm, free = golden.load_geometry()
    for label, balls, with_free in (("astronaut31_quaternion", "quaternion", False),
                                    ("astronaut31_euler", "euler", False),
                                    ("system43_quaternion", "quaternion", True)):
        b = golden.Builder(balls, with_free)
        b.build(seg, joints, palm, free)
        m = b.model
        with open(os.path.join(out, label + ".txt"), "w") as f:
            for j in range(1, m.njoints):
                jm = m.joints[j]
                name = jm.shortname()
                if name == "JointModelRevoluteUnaligned":
                    typ, ax = "R", jm.extract().axis
                elif name == "JointModelSpherical":
                    typ, ax = "S", [0, 0, 0]
                elif name == "JointModelFreeFlyer":
                    typ, ax = "F", [0, 0, 0]
                else:
                    raise SystemExit(f"unexpected joint {name}")
                pl = m.jointPlacements[j]
                y = m.inertias[j]
                vals = [*ax, *pl.rotation.flatten(), *pl.translation, y.mass, *y.lever, *y.inertia.flatten()]
                f.write(f"{typ} {m.parents[j]} " + " ".join(repr(float(v)) for v in vals) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
