//! Work-precision points of the dynamic coupling (8 s STS-49 run, 43 dof, three welds): each
//! integrator setting named on the command line is run `REPS` times, the settings alternating
//! within each repetition, and one line per setting is printed:
//!
//! ```text
//! name  best_s  median_s  max_bar_error_m  max_closure_m  accepted  rejected  evaluations
//! ```
//!
//! `max_bar_error_m` is the largest distance over the output samples between the bar's centre of
//! mass and the first setting's (the reference: name the tightest setting first). With `--dump`,
//! the first setting's bar positions follow as `t x y z` lines after a `# reference` line.
//!
//! Settings: `dopri5:RTOL:ATOL:MAX_STEP`, `ros34pw2:RTOL:ATOL:MAX_STEP`, `ros2:DT`, `rk4:DT`,
//! each optionally followed by `@N`: the implicit operator reused for up to `N` further steps
//! (default `reference_engine::dynamic::IMPLICIT_REUSE`).
//!
//! `target/release/examples/dynamic_workprecision [--reps N] [--dump] SETTING...`

use reference_engine::dynamic::{simulate, DynamicIntegrator, DynamicOptions};
use std::time::Instant;

fn parse(full: &str) -> Result<(DynamicIntegrator, Option<usize>), String> {
    let (spec, reuse) = match full.split_once('@') {
        Some((s, r)) => (
            s,
            Some(
                r.parse::<usize>()
                    .map_err(|e| format!("`{full}`: reuse: {e}"))?,
            ),
        ),
        None => (full, None),
    };
    let parts: Vec<&str> = spec.split(':').collect();
    let num = |i: usize| -> Result<f64, String> {
        parts
            .get(i)
            .ok_or_else(|| format!("`{spec}`: missing field {i}"))?
            .parse::<f64>()
            .map_err(|e| format!("`{spec}`: field {i}: {e}"))
    };
    let integrator = match parts[0] {
        "dopri5" => DynamicIntegrator::Adaptive {
            rtol: num(1)?,
            atol: num(2)?,
            max_step: num(3)?,
        },
        "ros34pw2" => DynamicIntegrator::Ros34Pw2 {
            rtol: num(1)?,
            atol: num(2)?,
            max_step: num(3)?,
        },
        "ros2" => DynamicIntegrator::Ros2 { dt: num(1)? },
        "rk4" => DynamicIntegrator::Rk4 { dt: num(1)? },
        other => return Err(format!("unknown integrator `{other}` in `{spec}`")),
    };
    Ok((integrator, reuse))
}

fn main() {
    let text = include_str!("../../../assets/sts49.json");
    let scn = scenario::Scenario::from_json_str(text, "assets/sts49.json")
        .expect("the shipped scenario is valid");
    let mut reps = 3usize;
    let mut dump = false;
    let mut output_interval = None;
    let mut specs = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--reps" => {
                reps = args
                    .next()
                    .and_then(|r| r.parse().ok())
                    .expect("--reps takes a count")
            }
            "--dump" => dump = true,
            "--output-interval" => {
                output_interval = args.next().and_then(|r| r.parse::<f64>().ok());
            }
            s => specs.push((s.to_string(), parse(s).unwrap_or_else(|e| panic!("{e}")))),
        }
    }
    assert!(!specs.is_empty(), "name at least one setting");
    let mut times = vec![Vec::new(); specs.len()];
    let mut runs = Vec::new();
    for rep in 0..reps.max(1) {
        for (k, (_, (integrator, reuse))) in specs.iter().enumerate() {
            let mut o = DynamicOptions::from_scenario(&scn);
            o.integrator = *integrator;
            if let Some(r) = reuse {
                o.implicit_reuse = *r;
            }
            if let (Some(dt), true) = (output_interval, k > 0) {
                o.output_interval = dt;
            }
            let start = Instant::now();
            let run = simulate(&scn, &o).unwrap_or_else(|e| panic!("{}: {e}", specs[k].0));
            times[k].push(start.elapsed().as_secs_f64());
            if rep == 0 {
                runs.push(run);
            }
        }
    }
    let reference = &runs[0].trajectory.samples;
    for (k, (name, _)) in specs.iter().enumerate() {
        let r = &runs[k];
        let err = r
            .trajectory
            .samples
            .iter()
            .filter_map(|a| {
                let i = (a.t / reference[1].t).round() as usize;
                reference
                    .get(i)
                    .filter(|b| (b.t - a.t).abs() < 1e-9)
                    .map(|b| (a.bar.position - b.bar.position).norm())
            })
            .fold(0.0, f64::max);
        let mut t = times[k].clone();
        t.sort_by(f64::total_cmp);
        println!(
            "{name} {:.6} {:.6} {:.3e} {:.3e} {} {} {}",
            t[0],
            t[t.len() / 2],
            err,
            r.max_closure_position,
            r.stats.accepted,
            r.stats.rejected,
            r.stats.evaluations
        );
    }
    if dump {
        println!("# reference");
        for s in reference {
            let p = s.bar.position;
            println!("{} {:.17e} {:.17e} {:.17e}", s.t, p.x, p.y, p.z);
        }
    }
}
