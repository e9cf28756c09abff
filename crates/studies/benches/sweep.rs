//! Sweep benchmarks: the 1,000-case compliance sweep (`assets/studies/compliance_1000.json`) on the
//! reference engine's kinematic and dynamic couplings, against two baselines timed in the same
//! run: one case of the same engine and coupling (so `1000 x case / sweep` is the parallel
//! speed-up), and the same sweep with a closed-form runner (the machinery's own overhead: case
//! list, rayon, JSON lines, locking).

use std::io;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use scenario::{Coupling, EngineKind};
use studies::{run_cases, CaptureParams, CaseOutcome, CaseSpec, CaseSummary, Study};

const SCENARIO: &str = include_str!("../../../assets/sts49.json");
const CAPTURE: &str = include_str!("../../../assets/capture.json");
const STUDY: &str = include_str!("../../../assets/studies/compliance_1000.json");

fn reference_case(
    spec: &CaseSpec,
    capture: &CaptureParams,
    coupling: Coupling,
) -> Result<CaseOutcome, String> {
    let pairs: Vec<(String, String)> = spec
        .params
        .iter()
        .map(|(p, v)| (p.clone(), format!("{v:?}")))
        .collect();
    let text = scenario::apply_overrides(SCENARIO, &pairs).map_err(|e| e.to_string())?;
    let s =
        scenario::Scenario::from_json_str(&text, "assets/sts49.json").map_err(|e| e.to_string())?;
    let traj = engines::sweep_trajectory(EngineKind::Reference, coupling, &s)?;
    let rows = studies::trajectory::rows_from_trajectory(
        &traj,
        &s.satellite.ring.normal_body.into_inner(),
    );
    studies::reduce::reduce(&rows, capture).map_err(|e| e.to_string())
}

fn closed_form(spec: &CaseSpec) -> Result<CaseOutcome, String> {
    let k = spec.get("contact.k_normal").unwrap_or(1000.0);
    let b = spec.get("contact.b_normal").unwrap_or(50.0);
    let d = std::f64::consts::PI / (k / 73.21).sqrt();
    Ok(CaseOutcome {
        summary: CaseSummary {
            first_contact_s: Some(0.0),
            contact_duration_s: d,
            total_contact_s: d,
            contact_intervals: 1,
            sat_final_vx_m_per_s: b * 1e-4,
            spin_initial_deg_per_s: 6.0,
            spin_final_deg_per_s: 6.0,
            spin_down_deg_per_s: 0.0,
            sat_yaw_rate_deg_per_s: 0.0,
            sat_pitch_rate_deg_per_s: 0.0,
            peak_hand_force_n: 0.0,
            peak_contact_force_n: k * 1e-3,
        },
        capture: None,
    })
}

fn benches(c: &mut Criterion) {
    let capture = CaptureParams::from_json(CAPTURE).expect("assets/capture.json");
    let cases = Study::from_json(STUDY)
        .expect("compliance_1000.json")
        .cases();
    assert_eq!(cases.len(), 1000);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a 2-thread pool");

    let mut g = c.benchmark_group("studies");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let default_case = CaseSpec {
        case: 0,
        params: vec![],
    };
    for (name, coupling) in [
        ("case/reference_kinematic_default", Coupling::Kinematic),
        ("case/reference_dynamic_default", Coupling::Dynamic),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                reference_case(&default_case, &capture, coupling).expect("the default case runs")
            })
        });
    }
    g.bench_function("sweep/compliance_1000/closed_form_2_threads", |b| {
        b.iter(|| {
            pool.install(|| run_cases(&cases, &closed_form, &mut io::sink(), &|_| {}))
                .expect("sink")
        })
    });
    g.measurement_time(Duration::from_secs(30));
    for (name, coupling) in [
        (
            "sweep/compliance_1000/reference_kinematic_2_threads",
            Coupling::Kinematic,
        ),
        (
            "sweep/compliance_1000/reference_dynamic_2_threads",
            Coupling::Dynamic,
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let stats = pool
                    .install(|| {
                        run_cases(
                            &cases,
                            &|s: &CaseSpec| reference_case(s, &capture, coupling),
                            &mut io::sink(),
                            &|_| {},
                        )
                    })
                    .expect("sink");
                assert_eq!(stats.ok + stats.failed, 1000);
                stats
            })
        });
    }
    g.finish();
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
