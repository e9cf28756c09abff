//! Runs one algorithm N times on one model, for load-independent instruction counts under valgrind
//! (this shared machine's timings vary by +-50%):
//! `valgrind --tool=callgrind target/release/examples/instruction_count q31 crba 1000`
//! (models `q31`, `e31`, `q43`; algorithms `rnea`, `crba`, `aba`, `fk`,
//! `none`); subtract the `none` run and divide by N.

use astronaut::{Astronaut, BallJoints};
use multibody::configuration::random_configuration;
use multibody::{aba::aba, crba::crba, rnea::rnea, Workspace};
use nalgebra::DVector;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    assert!(
        args.len() == 4,
        "usage: instruction_count MODEL ALGORITHM N"
    );
    let (model, alg, n): (&str, &str, usize) = (&args[1], &args[2], args[3].parse().unwrap());
    let scn =
        scenario::Scenario::from_json_str(include_str!("../../../assets/sts49.json"), "a").unwrap();
    let (balls, free) = match model {
        "q31" => (BallJoints::Quaternion, false),
        "e31" => (BallJoints::EulerChain, false),
        _ => (BallJoints::Quaternion, true),
    };
    let a = Astronaut::from_scenario(&scn, balls, free).unwrap();
    let m = &a.model;
    let mut ws = Workspace::new(m);
    let mut s = 1u64;
    let mut r = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut q = random_configuration(m, &mut r);
    if balls == BallJoints::EulerChain {
        q *= 1.2 / std::f64::consts::PI;
    }
    let v = DVector::from_fn(m.nv, |_, _| 0.3);
    for _ in 0..n {
        match alg {
            "rnea" => {
                std::hint::black_box(rnea(m, &mut ws, &q, &v, &v, None)[0]);
            }
            "crba" => {
                std::hint::black_box(crba(m, &mut ws, &q)[(0, 0)]);
            }
            "aba" => {
                std::hint::black_box(aba(m, &mut ws, &q, &v, &v, None)[0]);
            }
            "fk" => {
                multibody::kinematics::forward_kinematics(m, &mut ws, &q);
                std::hint::black_box(ws.world_from_body[1].translation[0]);
            }
            "none" => {}
            other => panic!("unknown algorithm `{other}`"),
        }
    }
}
