//! The sweep machinery on the real engines (kinematic coupling): determinism across thread
//! counts on the reference engine and on rapier, and sensitivities that physics fixes exactly.

use studies::results::{parse, to_jsonl};
use studies::sensitivity::{evaluate, plan, DEFAULT_REL_STEP};
use studies::sweep::run_case;
use studies::{run_cases, CaptureParams, CaseOutcome, CaseSpec, Study};

const SCENARIO: &str = include_str!("../../../assets/sts49.json");
const CAPTURE: &str = include_str!("../../../assets/capture.json");

fn runner(
    capture: &CaptureParams,
) -> impl Fn(&CaseSpec) -> Result<CaseOutcome, String> + Sync + '_ {
    engine_runner(capture, false)
}

/// Overrides applied to the scenario, run on the reference engine or rapier, reduced.
fn engine_runner(
    capture: &CaptureParams,
    rapier: bool,
) -> impl Fn(&CaseSpec) -> Result<CaseOutcome, String> + Sync + '_ {
    move |spec: &CaseSpec| {
        let pairs: Vec<(String, String)> = spec
            .params
            .iter()
            .map(|(p, v)| (p.clone(), format!("{v:?}")))
            .collect();
        let text = scenario::apply_overrides(SCENARIO, &pairs).map_err(|e| e.to_string())?;
        let s = scenario::Scenario::from_json_str(&text, "assets/sts49.json")
            .map_err(|e| e.to_string())?;
        let engine = if rapier {
            scenario::EngineKind::Rapier
        } else {
            scenario::EngineKind::Reference
        };
        let traj = engines::sweep_trajectory(engine, scenario::Coupling::Kinematic, &s)?;
        let rows = studies::trajectory::rows_from_trajectory(
            &traj,
            &s.satellite.ring.normal_body.into_inner(),
        );
        studies::reduce::reduce(&rows, capture).map_err(|e| e.to_string())
    }
}

fn sweep_on_threads(rapier: bool, threads: usize) -> String {
    let capture = CaptureParams::from_json(CAPTURE).unwrap();
    let study = Study::from_json(include_str!("../../../assets/studies/friction.json")).unwrap();
    let cases = study.cases();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut buf = Vec::new();
    let stats = pool
        .install(|| run_cases(&cases, &engine_runner(&capture, rapier), &mut buf, &|_| {}))
        .unwrap();
    assert_eq!(stats.failed, 0);
    to_jsonl(&parse(std::str::from_utf8(&buf).unwrap()).unwrap().records)
}

#[test]
fn reference_sweep_is_identical_on_one_and_two_threads() {
    assert_eq!(sweep_on_threads(false, 1), sweep_on_threads(false, 2));
}

#[test]
fn rapier_sweep_is_identical_on_one_and_two_threads() {
    assert_eq!(sweep_on_threads(true, 1), sweep_on_threads(true, 2));
}

/// The spin-down is the friction impulse's moment over the spin inertia: proportional to mu and
/// to 1 / I_xx as long as friction does not change the normal force history. It does, slightly
/// (friction tilts the bar and so the contact geometry); 1 % bounds that second-order coupling
/// and the O(h^2) = 1e-4 central-difference error.
const TOL_EXACT_ELASTICITY: f64 = 1e-2;

#[test]
fn spin_down_scales_with_friction_and_inverse_spin_inertia() {
    let capture = CaptureParams::from_json(CAPTURE).unwrap();
    let scalars = vec![
        ("contact.mu".to_string(), 0.25),
        ("satellite.principal_inertia.0".to_string(), 6781.0),
    ];
    // Base values must be the scenario's: the plan perturbs around them.
    for (p, v) in &scalars {
        assert_eq!(scenario::get_value(SCENARIO, p).unwrap().as_f64(), Some(*v));
    }
    let plan = plan(&scalars, DEFAULT_REL_STEP);
    let r = runner(&capture);
    let records: Vec<_> = plan.cases.iter().map(|c| run_case(&r, c)).collect();
    let table = evaluate(&plan, &records);
    let (_, spin) = table
        .iter()
        .find(|(o, _)| *o == "spin_down_deg_per_s")
        .unwrap();
    let s = |path: &str| {
        spin.iter()
            .find(|x| x.path == path)
            .unwrap()
            .normalised
            .unwrap()
    };
    assert!(
        (s("contact.mu") - 1.0).abs() < TOL_EXACT_ELASTICITY,
        "{}",
        s("contact.mu")
    );
    assert!(
        (s("satellite.principal_inertia.0") + 1.0).abs() < TOL_EXACT_ELASTICITY,
        "{}",
        s("satellite.principal_inertia.0")
    );
}
