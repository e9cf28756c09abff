//! Torque-free asymmetric rigid body (Euler's equations + unit-quaternion attitude) under DOPRI5:
//! energy and world angular momentum conserved to 1e-10 relative over 100 s, quaternion kept on the
//! unit sphere by the projection hook, bit-identical reruns.

use multibody::integrator::{Dopri5, Dopri5Workspace, OdeSystem, OutputMode, Rk4, Rk4Workspace};

/// State `[q_w, q_x, q_y, q_z, omega_body (3)]`; `q` maps body to world.
struct FreeBody {
    inertia: [f64; 3],
    normalise: bool,
}

fn quat_rotate(q: &[f64], v: [f64; 3]) -> [f64; 3] {
    // v' = v + 2 w (u x v) + 2 u x (u x v), u = vector part.
    let (w, u) = (q[0], [q[1], q[2], q[3]]);
    let c = cross(u, v);
    let cc = cross(u, c);
    [
        v[0] + 2.0 * (w * c[0] + cc[0]),
        v[1] + 2.0 * (w * c[1] + cc[1]),
        v[2] + 2.0 * (w * c[2] + cc[2]),
    ]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl OdeSystem for FreeBody {
    fn dim(&self) -> usize {
        7
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        let (q, w) = (&y[0..4], [y[4], y[5], y[6]]);
        // q' = q (x) (0, omega_body) / 2
        dydt[0] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
        dydt[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
        dydt[2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
        dydt[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
        // Euler: I w' = (I w) x w
        let i = self.inertia;
        let l = [i[0] * w[0], i[1] * w[1], i[2] * w[2]];
        let g = cross(l, w);
        dydt[4] = g[0] / i[0];
        dydt[5] = g[1] / i[1];
        dydt[6] = g[2] / i[2];
    }
    fn project(&mut self, _t: f64, y: &mut [f64]) -> bool {
        if !self.normalise {
            return false;
        }
        let norm = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt();
        for v in &mut y[0..4] {
            *v /= norm;
        }
        true
    }
}

/// Kinetic energy (J) and world angular momentum (N m s).
fn invariants(inertia: [f64; 3], y: &[f64]) -> (f64, [f64; 3]) {
    let w = [y[4], y[5], y[6]];
    let l_body = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
    let energy = 0.5 * (l_body[0] * w[0] + l_body[1] * w[1] + l_body[2] * w[2]);
    (energy, quat_rotate(&y[0..4], l_body))
}

/// Inertia of the STS-49 bar-like asymmetric body, spinning mostly about the unstable middle axis
/// so that the motion tumbles (the hardest case for drift).
const INERTIA: [f64; 3] = [0.9, 1.5, 2.2];
const Y0: [f64; 7] = [1.0, 0.0, 0.0, 0.0, 0.05, 2.0, 0.03];

fn run(settings: Dopri5, normalise: bool) -> (Vec<[f64; 7]>, f64) {
    let mut sys = FreeBody {
        inertia: INERTIA,
        normalise,
    };
    let mut ws = Dopri5Workspace::new(7);
    let mut y = Y0;
    let t_out: Vec<f64> = (0..=1000).map(|i| 0.1 * i as f64).collect();
    let mut states = Vec::new();
    let mut max_norm_err: f64 = 0.0;
    settings
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, |_, _, y| {
            let n = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt();
            max_norm_err = max_norm_err.max((n - 1.0).abs());
            states.push(y.try_into().unwrap());
        })
        .unwrap();
    (states, max_norm_err)
}

/// rtol = atol = 1e-13: a tight tolerance, so the per-step error (and the linear-in-time drift of
/// the invariants it causes) stays far below 1e-10 over 100 s.
const TIGHT: Dopri5 = Dopri5 {
    rtol: 1e-13,
    atol: 1e-13,
    h_init: 0.0,
    h_max: f64::INFINITY,
    h_min: 0.0,
    max_steps: 10_000_000,
    safety: 0.9,
    beta: 0.04,
    fac_min: 0.2,
    fac_max: 10.0,
    output: OutputMode::Dense,
};

#[test]
fn torque_free_body_conserves_energy_and_momentum_over_100_s() {
    const TOL_INVARIANT: f64 = 1e-10; // relative, over 100 s
    const TOL_QUAT_NORM: f64 = 1e-15; // projection leaves only roundoff
    let (states, norm_err) = run(TIGHT, true);
    let (e0, l0) = invariants(INERTIA, &Y0);
    let l0_norm = (l0[0] * l0[0] + l0[1] * l0[1] + l0[2] * l0[2]).sqrt();
    let mut max_de: f64 = 0.0;
    let mut max_dl: f64 = 0.0;
    for y in &states {
        let (e, l) = invariants(INERTIA, y);
        max_de = max_de.max(((e - e0) / e0).abs());
        let dl = [l[0] - l0[0], l[1] - l0[1], l[2] - l0[2]];
        max_dl = max_dl.max((dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2]).sqrt() / l0_norm);
    }
    assert!(max_de < TOL_INVARIANT, "energy drift {max_de}");
    assert!(max_dl < TOL_INVARIANT, "angular momentum drift {max_dl}");
    assert!(norm_err < TOL_QUAT_NORM, "|q| - 1 = {norm_err}");
    // The body really tumbles: omega_y changes sign (intermediate-axis instability).
    assert!(
        states.iter().any(|y| y[5] < 0.0),
        "no tumbling: the test would be too easy"
    );
}

#[test]
fn without_projection_the_quaternion_drifts() {
    // At a loose tolerance the unprojected quaternion leaves the sphere by more than roundoff; the
    // projected one does not. This proves the hook is what keeps |q| = 1.
    let loose = Dopri5 {
        rtol: 1e-5,
        atol: 1e-5,
        ..TIGHT
    };
    let (_, drift_free) = run(loose, false);
    let (_, drift_projected) = run(loose, true);
    assert!(drift_free > 1e-9, "unprojected drift {drift_free}");
    assert!(drift_projected < 1e-15, "projected drift {drift_projected}");
}

#[test]
fn projected_rk4_keeps_order_four() {
    // Hairer-Lubich-Wanner IV.4 Thm 4.2: projection does not lower the order. Compare with a
    // tight DOPRI5 reference at t = 5 s.
    const ORDER_TOL: f64 = 0.3;
    let (reference, _) = run(TIGHT, true);
    let reference = reference[50];
    let err = |h: f64| {
        let mut sys = FreeBody {
            inertia: INERTIA,
            normalise: true,
        };
        let mut ws = Rk4Workspace::new(7);
        let mut y = Y0;
        Rk4 { h }
            .integrate(&mut sys, &mut ws, 0.0, &mut y, &[5.0], |_, _, _| {})
            .unwrap();
        y.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(0.02), err(0.01));
    let order = (e1 / e2).log2();
    assert!(
        (order - 4.0).abs() < ORDER_TOL,
        "order {order} ({e1} -> {e2})"
    );
}

#[test]
fn reruns_are_bit_identical() {
    let (a, _) = run(TIGHT, true);
    let (b, _) = run(TIGHT, true);
    for (ya, yb) in a.iter().zip(&b) {
        for (x, z) in ya.iter().zip(yb) {
            assert_eq!(x.to_bits(), z.to_bits());
        }
    }
}
