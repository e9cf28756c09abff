//! Identities between the algorithms on random trees (Pinocchio's and MuJoCo's style of test): CRBA
//! equals RNEA columns, ABA inverts RNEA, M is symmetric positive definite, the frame Jacobian matches
//! finite differences of the kinematics, energy and momentum agree with M and the Jacobians.

mod common;

use common::{random_state, random_tree, Rng};
use multibody::configuration::{difference, integrate};
use multibody::jacobian::{compute_frame_jacobian, Jacobian};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::spatial::{log3, SpatialForce};
use multibody::{aba::aba, crba::crba, rnea::rnea, Workspace};
use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Round-off of O(n) recursions over ~10 bodies with O(1) data.
const TOL_IDENTITY: f64 = 1e-9;
/// Central differences with h = 1e-6: truncation O(h^2) ~ 1e-12 times third derivatives, round-off
/// ~ eps/h ~ 1e-10.
const TOL_FINITE_DIFFERENCE: f64 = 1e-7;

fn runner() -> TestRunner {
    // Seeded: the same cases on every run and machine.
    let seed = [7u8; 32];
    TestRunner::new_with_rng(
        Config {
            cases: 48,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
    )
}

fn rel_err(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / (1.0 + b.norm())
}

fn random_fext(n: usize, rng: &mut Rng) -> Vec<SpatialForce> {
    (0..n)
        .map(|_| SpatialForce::new(rng.vec3(1.0), rng.vec3(1.0)))
        .collect()
}

#[test]
fn crba_equals_rnea_columns() {
    runner()
        .run(&(any::<u64>(), 1usize..12), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut ws = Workspace::new(&model);
            let mut rng = Rng(seed ^ 1);
            let (q, _, _) = random_state(&model, &mut rng);
            let m = crba(&model, &mut ws, &q).clone();
            let zero = DVector::zeros(model.nv);
            let g = rnea(&model, &mut ws, &q, &zero, &zero, None).clone();
            for k in 0..model.nv {
                let mut e = DVector::zeros(model.nv);
                e[k] = 1.0;
                let col = rnea(&model, &mut ws, &q, &zero, &e, None) - &g;
                let err = rel_err(&col, &m.column(k).into_owned());
                prop_assert!(err < TOL_IDENTITY, "column {k}: rel err {err:e}");
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    runner()
        .run(&(any::<u64>(), 1usize..12), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut ws = Workspace::new(&model);
            let mut rng = Rng(seed ^ 2);
            let (q, _, _) = random_state(&model, &mut rng);
            let m = crba(&model, &mut ws, &q).clone();
            prop_assert!((&m - m.transpose()).norm() <= 1e-14 * m.norm());
            prop_assert!(m.clone().cholesky().is_some(), "M not positive definite");
            Ok(())
        })
        .unwrap();
}

#[test]
fn aba_inverts_rnea_with_external_forces() {
    runner()
        .run(&(any::<u64>(), 1usize..12), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut ws = Workspace::new(&model);
            let mut rng = Rng(seed ^ 3);
            let (q, v, a) = random_state(&model, &mut rng);
            let fext = random_fext(model.n_bodies(), &mut rng);
            let tau = rnea(&model, &mut ws, &q, &v, &a, Some(&fext)).clone();
            let a2 = aba(&model, &mut ws, &q, &v, &tau, Some(&fext)).clone();
            let err = rel_err(&a2, &a);
            prop_assert!(err < TOL_IDENTITY, "rel err {err:e}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn kinetic_energy_equals_half_v_m_v_and_momentum_matches_jacobians() {
    runner()
        .run(&(any::<u64>(), 1usize..10), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut ws = Workspace::new(&model);
            let mut rng = Rng(seed ^ 4);
            let (q, v, _) = random_state(&model, &mut rng);
            let m = crba(&model, &mut ws, &q).clone();
            let t = multibody::kinetic_energy::kinetic_energy(&model, &mut ws, &q, &v);
            let t_m = 0.5 * v.dot(&(&m * &v));
            prop_assert!((t - t_m).abs() < TOL_IDENTITY * (1.0 + t_m.abs()));
            // Linear momentum = total mass x centre-of-mass velocity (finite difference of the CoM).
            let h = multibody::momentum::momentum(&model, &mut ws, &q, &v);
            let dt = 1e-6;
            let mut qp = q.clone();
            let mut qm = q.clone();
            integrate(&model, &q, &v, dt, &mut qp);
            integrate(&model, &q, &v, -dt, &mut qm);
            let cp = multibody::center_of_mass::center_of_mass(&model, &mut ws, &qp);
            let cm = multibody::center_of_mass::center_of_mass(&model, &mut ws, &qm);
            let vcom = (cp - cm) / (2.0 * dt) * model.total_mass();
            prop_assert!(
                (h.linear - vcom).norm() < TOL_FINITE_DIFFERENCE * (1.0 + vcom.norm()),
                "{:?} vs {:?}",
                h.linear,
                vcom
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn frame_jacobian_matches_finite_differences() {
    runner()
        .run(&(any::<u64>(), 1usize..10), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut ws = Workspace::new(&model);
            let mut rng = Rng(seed ^ 5);
            let (q, v, _) = random_state(&model, &mut rng);
            let mut jac = Jacobian::zeros(model.nv);
            for f in 0..model.frames.len() {
                compute_frame_jacobian(&model, &mut ws, &q, f, &mut jac);
                let jv = &jac * &v;
                let h = 1e-6;
                let mut qp = q.clone();
                let mut qm = q.clone();
                integrate(&model, &q, &v, h, &mut qp);
                integrate(&model, &q, &v, -h, &mut qm);
                forward_kinematics(&model, &mut ws, &qp);
                let tp = frame_placement(&model, &ws, f);
                forward_kinematics(&model, &mut ws, &qm);
                let tm = frame_placement(&model, &ws, f);
                let lin = (tp.translation - tm.translation) / (2.0 * h);
                let omega = log3(&(tp.rotation * tm.rotation.transpose())) / (2.0 * h);
                let ang_j = Vector3::new(jv[0], jv[1], jv[2]);
                let lin_j = Vector3::new(jv[3], jv[4], jv[5]);
                let scale = 1.0 + jv.norm();
                prop_assert!(
                    (omega - ang_j).norm() < TOL_FINITE_DIFFERENCE * scale,
                    "frame {f} angular"
                );
                prop_assert!(
                    (lin - lin_j).norm() < TOL_FINITE_DIFFERENCE * scale,
                    "frame {f} linear"
                );
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn integrate_and_difference_are_inverse() {
    runner()
        .run(&(any::<u64>(), 1usize..10), |(seed, n)| {
            let model = random_tree(seed, n);
            let mut rng = Rng(seed ^ 6);
            let (q, v, _) = random_state(&model, &mut rng);
            // Keep rotations below pi so the shorter-way logarithm recovers v.
            let v = v * 0.5;
            let mut q1 = q.clone();
            integrate(&model, &q, &v, 1.0, &mut q1);
            let mut v2 = DVector::zeros(model.nv);
            difference(&model, &q, &q1, &mut v2);
            let err = rel_err(&v2, &v);
            prop_assert!(err < TOL_IDENTITY, "rel err {err:e}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn algorithms_are_bit_deterministic() {
    let model = random_tree(42, 11);
    let mut rng = Rng(43);
    let (q, v, a) = random_state(&model, &mut rng);
    let fext = random_fext(model.n_bodies(), &mut rng);
    let run = || {
        let mut ws = Workspace::new(&model);
        let mut out: Vec<u64> = Vec::new();
        out.extend(
            rnea(&model, &mut ws, &q, &v, &a, Some(&fext))
                .iter()
                .map(|x| x.to_bits()),
        );
        out.extend(crba(&model, &mut ws, &q).iter().map(|x| x.to_bits()));
        let tau = ws.tau.clone();
        out.extend(
            aba(&model, &mut ws, &q, &v, &tau, Some(&fext))
                .iter()
                .map(|x| x.to_bits()),
        );
        out
    };
    assert_eq!(run(), run());
}
