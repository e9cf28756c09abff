//! Run the STS-49 scenario from code and read its summary: load and validate the scenario, change
//! one value by path (as `sandbox run --set` does), run it on the reference engine in the paper's
//! kinematic coupling, and print the outcome.
//!
//! `cargo run --release -p engines --example run_scenario`

use anyhow::{Context, Result};
use engines::SimOptions;
use scenario::{Coupling, EngineKind, Scenario};

fn main() -> Result<()> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/sts49.json");
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {path}"))?;
    // Halve the v-guide/ring friction (published 0.25); the value is validated with the rest.
    let text = scenario::apply_overrides(&text, &[("contact.mu", "0.125")])?;
    let s = Scenario::from_json_str(&text, path)?;

    let opts = SimOptions {
        coupling: Coupling::Kinematic,
        integrator: None, // the scenario's `sim.integrator`
        posture: false,   // true also solves the posture and runs the inverse-dynamics pass
        stop_at: None,
    };
    let run = engines::simulate(EngineKind::Reference, &s, path, &opts, &mut |_t| {})?;
    let summary = run.series.summarize()?;

    let c = &summary.contact;
    let sat = &summary.satellite;
    println!(
        "first contact left / right: {:?} / {:?} s",
        c.left_first, c.right_first
    );
    println!(
        "contact span: {:.3} s, time in contact {:.3} s",
        c.span, c.total
    );
    println!("satellite final velocity: {:.5?} m/s", sat.final_velocity);
    println!(
        "spin (roll) rate: {:.3} -> {:.3} deg/s",
        sat.rates_initial.roll, sat.rates_final.roll
    );
    Ok(())
}
