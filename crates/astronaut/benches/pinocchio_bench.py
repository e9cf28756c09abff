#!/usr/bin/env python3
"""Time Pinocchio (Python bindings) on the same STS-49 models the Rust benchmarks use.

Builds the models with the golden-vector script's independent builder, then times rnea, crba and aba
(best of 7 repeats of 20000 calls each) at a seeded random state. The figures include the Python-binding
call overhead (argument conversion, GIL), estimated by timing `computeTotalMass` (O(n) trivial work) and
reported beside them. Run from the repository root, right after
`cargo bench -p astronaut --bench algorithms`, so both see the same machine load:

    python3 crates/astronaut/benches/pinocchio_bench.py
"""
import importlib.util
import os
import timeit

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("golden", os.path.join(HERE, "..", "golden", "make_golden.py"))
golden = importlib.util.module_from_spec(spec)
spec.loader.exec_module(golden)

N = 20000


def best(stmt):
    return min(timeit.repeat(stmt, number=N, repeat=7)) / N * 1e6


def main():
    seg, joints, palm, free = golden.load_geometry()
    print(f"Pinocchio {pin.__version__} (Python bindings), microseconds per call, best of 7 x {N}")
    for label, balls, with_free in (("astronaut31_quaternion", "quaternion", False),
                                    ("astronaut31_euler", "euler", False),
                                    ("system43_quaternion", "quaternion", True)):
        b = golden.Builder(balls, with_free)
        b.build(seg, joints, palm, free)
        m, d = b.model, b.data
        rng = np.random.default_rng(12345)
        q = pin.randomConfiguration(m, -1.2 * np.ones(m.nq), 1.2 * np.ones(m.nq)) if balls == "euler" else None
        if q is None:
            q, _ = b.to_pin(b.random_q(rng))
        v = rng.uniform(-1, 1, m.nv)
        a = rng.uniform(-1, 1, m.nv)
        tau = rng.uniform(-10, 10, m.nv)
        t_rnea = best(lambda: pin.rnea(m, d, q, v, a))
        t_crba = best(lambda: pin.crba(m, d, q))
        t_aba = best(lambda: pin.aba(m, d, q, v, tau))
        t_over = best(lambda: pin.computeTotalMass(m, d))
        print(f"{label:24s} njoints={m.njoints - 1:2d} nv={m.nv}: rnea {t_rnea:.2f}  crba {t_crba:.2f}  "
              f"aba {t_aba:.2f}  (binding overhead ~{t_over:.2f})")


if __name__ == "__main__":
    main()
