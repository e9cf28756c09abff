//! The 8 s dynamic coupling on rapier at one step and iteration count, for the work-precision
//! diagram (`scripts/workprecision/`): prints `rapier DT ITERATIONS wall_s max_loop_drift_m`, then
//! the bar's centre of mass at every output sample as `t x y z` lines after a `# bar` line. The
//! analytic ring (no parry faceting), as in the dynamic comparison with the reference engine.
//!
//! `target/release/examples/dynamic_bar DT ITERATIONS`

use rapier_engine::{run, ContactGeometry, RapierOptions};
use scenario::Coupling;
use std::time::Instant;

fn main() {
    let text = include_str!("../../../assets/sts49.json");
    let scn = scenario::Scenario::from_json_str(text, "assets/sts49.json")
        .expect("the shipped scenario is valid");
    let mut args = std::env::args().skip(1);
    let dt: f64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .expect("first argument: the step, s");
    let iterations: usize = args
        .next()
        .and_then(|a| a.parse().ok())
        .expect("second argument: solver iterations");
    let o = RapierOptions {
        contact_geometry: ContactGeometry::Analytic,
        dt,
        solver_iterations: iterations,
        posture: false,
        ..RapierOptions::for_coupling(Coupling::Dynamic)
    };
    let start = Instant::now();
    let r = run(&scn, &o).unwrap_or_else(|e| panic!("rapier dt {dt} iterations {iterations}: {e}"));
    let wall = start.elapsed().as_secs_f64();
    let drift = r.loop_drift.iter().copied().fold(0.0, f64::max);
    println!("rapier {dt} {iterations} {wall:.6} {drift:.3e}");
    println!("# bar");
    for s in &r.trajectory.samples {
        let p = s.bar.position;
        println!("{} {:.17e} {:.17e} {:.17e}", s.t, p.x, p.y, p.z);
    }
}
