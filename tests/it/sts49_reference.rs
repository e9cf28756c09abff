//! STS-49 on the reference engine: conservation through contact, momentum bookkeeping of the
//! satellite, the default run's summary against golden values, determinism and convergence.

use multibody::integrator::{Dopri5, Dopri5Workspace, OdeSystem, Rk4};
use nalgebra::Vector3;
use reference_engine::bar_satellite::{BarSatellite, STATE_LEN};
use reference_engine::ik::IkSettings;
use reference_engine::kinematic::{self, Integrator, KinematicRun, KinematicSettings};
use reference_engine::laws::Laws;
use reference_engine::posture::PostureSolver;
use reference_engine::rigid_body::{BodyState, MassProperties, BODY_STATE_LEN};
use report::{RunSeries, SeriesMeta, Summary};
use scenario::Scenario;

const SCENARIO_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/sts49.json");

fn scenario_with(sets: &[(&str, &str)]) -> Scenario {
    let text = std::fs::read_to_string(SCENARIO_PATH).expect("assets/sts49.json is readable");
    let text = if sets.is_empty() {
        text
    } else {
        scenario::apply_overrides(&text, sets).expect("overrides apply")
    };
    Scenario::from_json_str(&text, "assets/sts49.json").expect("the scenario is valid")
}

fn bodies(s: &Scenario) -> (MassProperties, MassProperties) {
    (
        MassProperties {
            mass: s.bar.mass,
            inertia_body: s.bar.inertia,
        },
        MassProperties {
            mass: s.satellite.mass,
            inertia_body: s.satellite.inertia,
        },
    )
}

/// The two-body ODE of the kinematic coupling with its initial state (shoulder midpoint of the
/// t = 0 posture, as the engine does).
fn system(s: &Scenario) -> (BarSatellite<Laws<'_>>, [f64; STATE_LEN]) {
    let posture = PostureSolver::new(s, IkSettings::default()).expect("astronaut builds");
    let y = kinematic::initial_state(s, posture.bar_position0);
    let (bar, sat) = bodies(s);
    // The fixed shoulder midpoint only matters with the hands on; the initial posture's is used.
    let shoulder = posture.wheel_centre0 - Vector3::new(0.5, 0.0, 0.0);
    (BarSatellite::new(bar, sat, Laws::new(s, shoulder)), y)
}

/// DOPRI5 at 1e-12 over a few hundred steps: the invariants drift by roundoff and the local error
/// of the quadratic angular-momentum invariant, both far below this.
const TOL_MOMENTUM_REL: f64 = 1e-9;
/// Same budget for the energy of torque-free motion.
const TOL_ENERGY_REL: f64 = 1e-9;

fn tight() -> Dopri5 {
    Dopri5 {
        rtol: 1e-12,
        atol: 1e-12,
        h_max: 1e-2,
        ..Dopri5::default()
    }
}

#[test]
fn hands_off_contact_on_conserves_momentum_through_contact() {
    // The bar drifts into the spinning ring at 0.1 m/s: several bounces with friction.
    let s = scenario_with(&[("initial.bar_velocity", "[0.1, 0, 0]")]);
    let (mut sys, mut y) = system(&s);
    sys.laws.hands_enabled = false;
    let (p0, l0) = sys.momentum(&y);
    let t_out: Vec<f64> = (1..=400).map(|i| 0.01 * i as f64).collect();
    let mut max_normal: f64 = 0.0;
    let mut ws = Dopri5Workspace::new(STATE_LEN);
    let mut probe = BarSatellite::new(sys.bar, sys.satellite, Laws::new(&s, Vector3::zeros()));
    probe.laws.hands_enabled = false;
    tight()
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, |_, t, y| {
            probe.loads_at(t, y);
            let tf = probe.laws.last.expect("evaluated");
            max_normal = max_normal.max(tf.left.f_n).max(tf.right.f_n);
        })
        .expect("integrates");
    assert!(
        max_normal > 10.0,
        "the test must go through contact (peak normal force {max_normal} N)"
    );
    let (p1, l1) = sys.momentum(&y);
    assert!(
        (p1 - p0).norm() <= TOL_MOMENTUM_REL * p0.norm(),
        "linear momentum {p0} -> {p1}"
    );
    assert!(
        (l1 - l0).norm() <= TOL_MOMENTUM_REL * l0.norm(),
        "angular momentum {l0} -> {l1}"
    );
}

#[test]
fn contact_off_free_spin_conserves_energy_and_momentum() {
    let s = scenario_with(&[
        ("initial.satellite_transverse_rates", "[0.01, -0.02]"),
        ("initial.bar_velocity", "[0.02, 0.01, 0]"),
    ]);
    let (mut sys, mut y) = system(&s);
    sys.laws.hands_enabled = false;
    sys.laws.contact_enabled = false;
    // Spin the bar too, so both bodies tumble.
    let mut bar = BodyState::read(&y[..BODY_STATE_LEN]);
    bar.omega = Vector3::new(0.05, -0.03, 0.2);
    bar.write(&mut y[..BODY_STATE_LEN]);
    let e0 = sys.kinetic_energy(&y);
    let (p0, l0) = sys.momentum(&y);
    let mut ws = Dopri5Workspace::new(STATE_LEN);
    tight()
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &[8.0], |_, _, _| {})
        .expect("integrates");
    let e1 = sys.kinetic_energy(&y);
    let (p1, l1) = sys.momentum(&y);
    assert!(
        (e1 - e0).abs() <= TOL_ENERGY_REL * e0,
        "energy {e0} -> {e1}"
    );
    assert!(
        (p1 - p0).norm() <= TOL_MOMENTUM_REL * p0.norm(),
        "linear momentum {p0} -> {p1}"
    );
    assert!(
        (l1 - l0).norm() <= TOL_MOMENTUM_REL * l0.norm(),
        "angular momentum {l0} -> {l1}"
    );
}

/// The default run's ODE with quadratures appended: the contact impulse on the satellite (total and
/// normal-only), and the contact moment about its CoM (total and friction-only), world frame.
struct WithQuadratures<'s> {
    inner: BarSatellite<Laws<'s>>,
}

const N_QUAD: usize = 12;

impl OdeSystem for WithQuadratures<'_> {
    fn dim(&self) -> usize {
        STATE_LEN + N_QUAD
    }
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.inner
            .derivative(t, &y[..STATE_LEN], &mut dy[..STATE_LEN]);
        let tf = self
            .inner
            .laws
            .last
            .expect("the derivative evaluates the laws");
        let sat = BodyState::read(&y[BODY_STATE_LEN..STATE_LEN]);
        let mut f_total = Vector3::zeros();
        let mut f_normal = Vector3::zeros();
        let mut m_total = Vector3::zeros();
        let mut m_friction = Vector3::zeros();
        for c in [&tf.left, &tf.right] {
            if !c.in_contact {
                continue;
            }
            let arm = c.point - sat.position;
            f_total -= c.force;
            f_normal -= c.n.into_inner() * c.f_n;
            m_total += arm.cross(&(-c.force));
            m_friction += arm.cross(&(-c.friction_on_bar()));
        }
        for (k, v) in [f_total, f_normal, m_total, m_friction].iter().enumerate() {
            dy[STATE_LEN + 3 * k..STATE_LEN + 3 * k + 3].copy_from_slice(v.as_slice());
        }
    }
    fn project(&mut self, t: f64, y: &mut [f64]) -> bool {
        self.inner.project(t, &mut y[..STATE_LEN])
    }
}

/// Integrator tolerance over the run: the quadrature and the state see the same stages.
const TOL_BOOKKEEPING_REL: f64 = 1e-7;
/// The normal force explains the X momentum up to the X components of the radial and friction forces
/// once the ring tilts (imparted rates ~0.02 deg/s): measured 2e-4 relative.
const TOL_NORMAL_SHARE_REL: f64 = 2e-3;
/// The friction explains the spin-down up to the radial forces' moment arm off the ring plane (the
/// penetration) and the normal forces' arm off the spin axis (v-guide radial deviation).
const TOL_FRICTION_SHARE_REL: f64 = 2e-2;

#[test]
fn satellite_momentum_change_equals_integrated_contact_loads() {
    let s = scenario_with(&[]);
    let (sys, y0) = system(&s);
    let mut q = WithQuadratures { inner: sys };
    let mut y = y0.to_vec();
    y.extend([0.0; N_QUAD]);
    let (_, sat_mp) = bodies(&s);
    let sat0 = BodyState::read(&y0[BODY_STATE_LEN..]);
    let mut ws = Dopri5Workspace::new(STATE_LEN + N_QUAD);
    tight()
        .integrate(
            &mut q,
            &mut ws,
            0.0,
            &mut y,
            &[s.sim.duration],
            |_, _, _| {},
        )
        .expect("integrates");
    let sat1 = BodyState::read(&y[BODY_STATE_LEN..STATE_LEN]);
    let quad = |k: usize| {
        Vector3::new(
            y[STATE_LEN + 3 * k],
            y[STATE_LEN + 3 * k + 1],
            y[STATE_LEN + 3 * k + 2],
        )
    };
    let dp = sat_mp.mass * (sat1.velocity - sat0.velocity);
    let dl = sat_mp.inertia_world(&sat1) * sat1.omega - sat_mp.inertia_world(&sat0) * sat0.omega;
    let (impulse, normal, moment, friction) = (quad(0), quad(1), quad(2), quad(3));
    assert!(dp.x > 10.0, "the satellite must be pushed (dp = {dp})");
    assert!(
        (dp - impulse).norm() <= TOL_BOOKKEEPING_REL * dp.norm(),
        "dp {dp} vs impulse {impulse}"
    );
    assert!(
        (dl - moment).norm() <= TOL_BOOKKEEPING_REL * dl.norm(),
        "dL {dl} vs moment {moment}"
    );
    assert!(
        (dp.x - normal.x).abs() <= TOL_NORMAL_SHARE_REL * dp.x,
        "X momentum {} vs normal impulse {}",
        dp.x,
        normal.x
    );
    assert!(
        dl.x < 0.0,
        "friction spins the satellite down (dL_x = {})",
        dl.x
    );
    assert!(
        (dl.x - friction.x).abs() <= TOL_FRICTION_SHARE_REL * dl.x.abs(),
        "spin-down {} vs friction moment {}",
        dl.x,
        friction.x
    );
}

fn meta(s: &Scenario) -> SeriesMeta {
    SeriesMeta {
        engine: "reference".into(),
        coupling: "kinematic".into(),
        scenario: "assets/sts49.json".into(),
        satellite_mass: s.satellite.mass,
        reach: s.hand.reach,
        joints: report::JointGroups::from_astronaut(&s.astronaut),
        arm_extension_method: "fixed shoulder midpoint".into(),
        capture_watch: Some(task_physics::CaptureWatch::new(&s.contact)),
    }
}

fn summary_of(s: &Scenario, run: &KinematicRun, torques: bool) -> Summary {
    let traj = run.trajectory();
    let mut series = RunSeries::from_trajectory(&traj, &meta(s));
    if torques {
        let mut id = inverse_dynamics::InverseDynamics::new(s, astronaut::BallJoints::EulerChain)
            .expect("model");
        let h = id
            .run(
                &inverse_dynamics::motion_from_trajectory(&traj),
                inverse_dynamics::Mode::Clamped,
            )
            .expect("torques");
        series.torque_dof_names = h.dof_names.clone();
        series.torques = h
            .samples
            .iter()
            .map(|x| x.tau.as_slice().to_vec())
            .collect();
    }
    series.summarize().expect("summary")
}

/// The table quantities of a summary, by name.
fn table(sum: &Summary) -> Vec<(&'static str, f64)> {
    let j = sum.joints.as_ref();
    let tq = sum.torques.as_ref();
    let mut v = vec![
        (
            "left_first_contact_s",
            sum.contact.left_first.unwrap_or(f64::NAN),
        ),
        (
            "right_first_contact_s",
            sum.contact.right_first.unwrap_or(f64::NAN),
        ),
        ("contact_last_s", sum.contact.last.unwrap_or(f64::NAN)),
        (
            "satellite_final_vx_m_per_s",
            sum.satellite.final_velocity[0],
        ),
        (
            "satellite_final_roll_deg_per_s",
            sum.satellite.rates_final.roll,
        ),
        (
            "satellite_final_yaw_deg_per_s",
            sum.satellite.rates_final.yaw,
        ),
        (
            "satellite_final_pitch_deg_per_s",
            sum.satellite.rates_final.pitch,
        ),
        ("bar_final_yaw_deg", sum.bar.final_yaw),
        ("bar_max_x_m", sum.bar.max_x_displacement),
        ("arm_extension_initial_m", sum.arm.initial),
        ("hand_peak_normal_n", sum.hand.peak_normal),
    ];
    if let Some(j) = j {
        v.extend([
            (
                "settled_shoulder_pitch_left_deg",
                j.settled_shoulder_pitch.left,
            ),
            ("settled_elbow_left_deg", j.settled_elbow.left),
            ("settled_wrist_pitch_left_deg", j.settled_wrist_pitch.left),
            ("max_other_deviation_deg", j.max_other_deviation),
        ]);
    }
    if let Some(t) = tq {
        v.extend([
            ("peak_left_ankle_nm", t.left_ankle.value),
            ("peak_left_knee_nm", t.left_knee.value),
            ("peak_left_hip_nm", t.left_hip.value),
            ("peak_left_shoulder_nm", t.left_shoulder.value),
        ]);
    }
    v
}

const GOLDEN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/golden/sts49_reference_kinematic.json"
);
/// Golden values are this code's own output; the tolerance admits floating-point reassociation
/// across compilers and platforms (relative 1e-7 of each value, absolute floor 1e-9), not a change
/// of physics. Regenerate with `EVA_BLESS_GOLDEN=1 cargo test --release --test it sts49` (never done
/// silently: the test then fails until the variable is unset).
const TOL_GOLDEN_REL: f64 = 1e-7;
const TOL_GOLDEN_ABS: f64 = 1e-9;

#[test]
fn default_run_summary_matches_golden() {
    let s = scenario_with(&[]);
    let run = kinematic::run(&s, &KinematicSettings::from_scenario(&s), &mut |_| {})
        .expect("default run");
    let sum = summary_of(&s, &run, true);
    let ours = table(&sum);
    if std::env::var_os("EVA_BLESS_GOLDEN").is_some() {
        let map: serde_json::Map<String, serde_json::Value> = ours
            .iter()
            .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
            .collect();
        let doc = serde_json::json!({
            "what": "summary of the default STS-49 run (reference engine, kinematic coupling, assets/sts49.json)",
            "regenerate": "EVA_BLESS_GOLDEN=1 cargo test --release --test it sts49",
            "values": map,
        });
        std::fs::create_dir_all(std::path::Path::new(GOLDEN).parent().expect("has a parent"))
            .expect("mkdir");
        std::fs::write(
            GOLDEN,
            serde_json::to_string_pretty(&doc).expect("json") + "\n",
        )
        .expect("write golden");
        panic!("golden values regenerated into {GOLDEN}; unset EVA_BLESS_GOLDEN and rerun");
    }
    let text =
        std::fs::read_to_string(GOLDEN).expect("golden file exists (EVA_BLESS_GOLDEN=1 makes it)");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("golden json");
    for (name, v) in &ours {
        let g = doc["values"][name]
            .as_f64()
            .unwrap_or_else(|| panic!("golden has no `{name}`"));
        let tol = TOL_GOLDEN_ABS + TOL_GOLDEN_REL * g.abs();
        assert!(
            (v - g).abs() <= tol,
            "`{name}`: ours {v}, golden {g} (tolerance {tol:e})"
        );
    }
}

#[test]
fn two_runs_give_identical_bits() {
    let s = scenario_with(&[]);
    let settings = KinematicSettings::from_scenario(&s);
    let a = kinematic::run(&s, &settings, &mut |_| {})
        .expect("run a")
        .trajectory();
    let b = kinematic::run(&s, &settings, &mut |_| {})
        .expect("run b")
        .trajectory();
    assert_eq!(a.samples.len(), b.samples.len());
    let mut ca = Vec::new();
    let mut cb = Vec::new();
    a.write_csv(&mut ca).expect("csv");
    b.write_csv(&mut cb).expect("csv");
    // The CSV is shortest round-trip formatting: equal text means equal bits.
    assert!(ca == cb, "two runs differ");
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for (p, q) in x.q.iter().zip(&y.q) {
            assert_eq!(
                p.to_bits(),
                q.to_bits(),
                "joint angle differs at t = {}",
                x.t
            );
        }
    }
}

#[track_caller]
fn check_close(what: &str, name: &str, a: f64, b: f64, bound: f64) {
    assert!(
        (a - b).abs() <= bound,
        "{what}: `{name}`: {a} vs {b} (bound {bound:e})"
    );
}

/// How much halving the adaptive tolerance may move each table quantity, by kind: an order of
/// magnitude above the changes measured (contact times 1e-8 s, velocity 6e-9 m/s, rates 4e-7 deg/s,
/// bar yaw 2e-6 deg, bar travel 2e-7 m, hand force 1e-5 N), far below the table's printed digits.
fn bound_adaptive(name: &str) -> f64 {
    match kind(name) {
        Kind::Time => 1e-6,
        Kind::Velocity => 1e-7,
        Kind::Rate => 1e-5,
        Kind::Angle => 1e-4,
        Kind::Length => 2e-6,
        Kind::Force => 1e-3,
    }
}

/// Fixed-step RK4 (1 ms, then 0.5 ms) converges only at first order through the contact onsets,
/// where the normal force switches on inside a step; measured against the adaptive run at 0.5 ms:
/// right contact 5e-5 s, velocity 1.4e-5 m/s (0.15 %), yaw rate 1e-3 deg/s, bar yaw 4e-3 deg,
/// bar travel 5e-4 m, peak hand force 0.03 N, settled left elbow 1.7e-2 deg (the arms take the
/// bar's motion, so the bar's travel difference reaches the elbow angle almost undivided). These
/// bounds are about twice that: they say what the RK4 option is good for, not that it matches the
/// adaptive run.
fn bound_rk4(name: &str) -> f64 {
    match kind(name) {
        Kind::Time => 1e-4,
        Kind::Velocity => 3e-5,
        Kind::Rate => 2e-3,
        Kind::Angle => 4e-2,
        Kind::Length => 1e-3,
        Kind::Force => 6e-2,
    }
}

enum Kind {
    Time,
    Velocity,
    Rate,
    Angle,
    Length,
    Force,
}

fn kind(name: &str) -> Kind {
    if name.ends_with("m_per_s") {
        Kind::Velocity
    } else if name.ends_with("deg_per_s") {
        Kind::Rate
    } else if name.ends_with("_s") {
        Kind::Time
    } else if name.ends_with("_deg") {
        Kind::Angle
    } else if name.ends_with("_m") {
        Kind::Length
    } else {
        Kind::Force
    }
}

#[test]
fn halving_tolerance_and_step_leaves_the_table_unchanged() {
    let s = scenario_with(&[]);
    let base = KinematicSettings {
        posture: false,
        ..KinematicSettings::from_scenario(&s)
    };
    let Integrator::Adaptive(d) = base.integrator else {
        panic!("the default integrator is adaptive")
    };
    let half_tol = KinematicSettings {
        integrator: Integrator::Adaptive(Dopri5 {
            rtol: d.rtol / 2.0,
            atol: d.atol / 2.0,
            ..d
        }),
        ..base
    };
    let rk4_half = KinematicSettings {
        integrator: Integrator::Rk4(Rk4 {
            h: s.sim.rk4_dt / 2.0,
        }),
        ..base
    };
    let run = |k: &KinematicSettings| {
        table(&summary_of(
            &s,
            &kinematic::run(&s, k, &mut |_| {}).expect("run"),
            false,
        ))
    };
    let (a, b, e) = (run(&base), run(&half_tol), run(&rk4_half));
    for i in 0..a.len() {
        let name = a[i].0;
        check_close(
            "adaptive, tolerance halved",
            name,
            a[i].1,
            b[i].1,
            bound_adaptive(name),
        );
        check_close(
            "RK4 at half the step vs adaptive",
            name,
            a[i].1,
            e[i].1,
            bound_rk4(name),
        );
    }
}

/// The posture's rates are its exact time derivatives: on a smooth stretch (before contact) sampled
/// every 2 ms, central differences agree to their own truncation error, O(dt^2) (measured 9e-6 of
/// each dof's largest rate, for qdot and qddot alike). Rates from stiffness-weighted pseudo-inverses
/// (the first implementation) were off by up to 100 %, and the symmetric Lagrangian Hessian in the
/// rate equations (instead of the path derivative of J^T lambda) left 5e-3 in qddot.
const TOL_RATE_CONSISTENCY_REL: f64 = 1e-4;

#[test]
fn posture_rates_are_derivatives_of_the_posture() {
    let s = scenario_with(&[("sim.output_interval", "0.002")]);
    // The fixed-shoulder extension keeps the bar's acceleration smooth; with the posture's
    // shoulders e's anchor is renewed at every output instant, a step of O(a dt^2) in the push
    // that a second difference of the rates would see.
    let settings = KinematicSettings {
        stop_at: Some(0.6),
        extension: kinematic::Extension::InitialShoulders,
        ..KinematicSettings::from_scenario(&s)
    };
    let run = kinematic::run(&s, &settings, &mut |_| {}).expect("run");
    let p: Vec<_> = run
        .samples
        .iter()
        .map(|x| x.posture.as_ref().expect("posture solved"))
        .collect();
    let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
    let n = p[0].q.len();
    for j in 0..n {
        let scale_v = p.iter().map(|x| x.qdot[j].abs()).fold(1e-6, f64::max);
        let scale_a = p.iter().map(|x| x.qddot[j].abs()).fold(1e-6, f64::max);
        for i in 1..p.len() - 1 {
            let dt = t[i + 1] - t[i - 1];
            let fd_v = (p[i + 1].q[j] - p[i - 1].q[j]) / dt;
            let fd_a = (p[i + 1].qdot[j] - p[i - 1].qdot[j]) / dt;
            assert!(
                (fd_v - p[i].qdot[j]).abs() <= TOL_RATE_CONSISTENCY_REL * scale_v,
                "{}: qdot {} vs FD {} at t = {}",
                run.dof_names[j],
                p[i].qdot[j],
                fd_v,
                t[i]
            );
            assert!(
                (fd_a - p[i].qddot[j]).abs() <= TOL_RATE_CONSISTENCY_REL * scale_a,
                "{}: qddot {} vs FD {} at t = {}",
                run.dof_names[j],
                p[i].qddot[j],
                fd_a,
                t[i]
            );
        }
    }
}

#[test]
fn diverging_run_is_an_error_naming_the_time() {
    // The printed eq. 4 is anti-damping (`+ C_d v`); with C_d = 1e4 N s/m the push grows as
    // exp(C_d t / m_bar) = exp(137 t): the run must stop and say when, not return garbage.
    let s = scenario_with(&[("hand.c_d", "1e4")]);
    let settings = KinematicSettings {
        posture: false,
        ..KinematicSettings::from_scenario(&s)
    };
    let err = kinematic::run(&s, &settings, &mut |_| {});
    match err {
        Ok(_) => panic!("a runaway push must not integrate silently"),
        Err(e) => {
            let chain = format!(
                "{e}: {}",
                std::error::Error::source(&e)
                    .map(|x| x.to_string())
                    .unwrap_or_default()
            );
            assert!(
                chain.contains(" at t = "),
                "the error names the time: {chain}"
            );
        }
    }
}
