//! `sandbox compare`: the scenario on the reference engine and on rapier, their differences, an
//! overlay plot, and (`--convergence`) rapier's convergence table against the reference (the study
//! itself is [`engines::convergence`]; this module prints, plots and writes).
//!
//! Both engines run the coupling given by `--coupling` (default kinematic). Output: a printed
//! table, `compare.json`, the two runs overlaid in `replay.html` and `compare_overlay.{svg,png}` in
//! `--out`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use engines::convergence::{convergence, reference_trajectory, ConvergenceRow};
use engines::torques::peak_torques;
use rapier_engine::RapierOptions;
use report::{compare_trajectories as compare, TrajectoryComparison as Comparison};
use scenario::Coupling;

use crate::cli;
use crate::inputs::{load_scenario, DEFAULT_SCENARIO};
use crate::output::OutputDir;
use crate::plots::{render, Figure, Panel, Series};

/// Default output directory of the comparison.
pub const DEFAULT_OUT: &str = "out/compare";

#[derive(clap::Args, Debug, Clone)]
pub struct CompareArgs {
    /// Scenario file (JSON).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Coupling of both runs.
    #[arg(long, value_parser = cli::coupling(), default_value = "kinematic")]
    pub coupling: Coupling,
    /// rapier ball joints: `chain` (three revolutes, exact Euler angles) or `spherical`.
    #[arg(long, default_value = "chain")]
    pub ball: String,
    /// rapier contact geometry: `parry` (narrow phase, faceted ring) or `analytic` (circle).
    #[arg(long, default_value = "parry")]
    pub geometry: String,
    /// rapier time step, s (default: 1 ms kinematic, 2 ms dynamic, from the convergence study).
    #[arg(long)]
    pub dt: Option<f64>,
    /// rapier solver iterations (default 1).
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Override a scenario value, e.g. `--set contact.k_normal=2000` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Also run the convergence study (dt = 2, 1, 0.5, 0.25 ms x 1-4 iterations).
    #[arg(long)]
    pub convergence: bool,
    /// Output directory.
    #[arg(long, default_value = DEFAULT_OUT)]
    pub out: PathBuf,
    /// Skip the plot.
    #[arg(long)]
    pub no_plots: bool,
}

impl Default for CompareArgs {
    fn default() -> Self {
        CompareArgs {
            scenario: DEFAULT_SCENARIO.into(),
            coupling: Coupling::Kinematic,
            ball: "chain".into(),
            geometry: "parry".into(),
            dt: None,
            iterations: None,
            set: Vec::new(),
            convergence: false,
            out: DEFAULT_OUT.into(),
            no_plots: false,
        }
    }
}

fn options(args: &CompareArgs) -> Result<RapierOptions> {
    let mut o = engines::rapier::default_options(args.coupling);
    o.ball_model = engines::rapier::parse_ball(&args.ball)
        .with_context(|| format!("`--ball {}`: expected `chain` or `spherical`", args.ball))?;
    o.contact_geometry = engines::rapier::parse_geometry(&args.geometry).with_context(|| {
        format!(
            "`--geometry {}`: expected `parry` or `analytic`",
            args.geometry
        )
    })?;
    if let Some(dt) = args.dt {
        o.dt = dt;
    }
    if let Some(it) = args.iterations {
        o.solver_iterations = it;
    }
    o.validate()?;
    Ok(o)
}

fn opt(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.3}"))
}

fn opt_diff(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:+.3}"))
}

/// The printed table of one comparison (a = reference, b = rapier).
pub fn table(c: &Comparison) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "{:<42} {:>12} {:>12} {:>12}\n",
        "quantity", "reference", "rapier", "difference"
    ));
    for (i, side) in ["left", "right"].iter().enumerate() {
        s.push_str(&format!(
            "{:<42} {:>12} {:>12} {:>12}\n",
            format!("contact start, {side} (s)"),
            opt(c.contact_a[i].start),
            opt(c.contact_b[i].start),
            opt_diff(c.contact_start_diff[i])
        ));
        s.push_str(&format!(
            "{:<42} {:>12} {:>12} {:>12}\n",
            format!("contact end, {side} (s)"),
            opt(c.contact_a[i].end),
            opt(c.contact_b[i].end),
            opt_diff(c.contact_end_diff[i])
        ));
    }
    let v = |k: usize| nalgebra::Vector3::from(c.satellite_velocity[k]).norm();
    s.push_str(&format!(
        "{:<42} {:>12.5} {:>12.5} {:>11.2}%\n",
        "satellite final speed (m/s)",
        v(0),
        v(1),
        100.0 * c.satellite_velocity_rel_diff
    ));
    for (i, name) in ["roll", "yaw", "pitch"].iter().enumerate() {
        s.push_str(&format!(
            "{:<42} {:>12.4} {:>12.4} {:>12.4}\n",
            format!("satellite final {name} rate (deg/s)"),
            c.satellite_rates[0][i].to_degrees(),
            c.satellite_rates[1][i].to_degrees(),
            (c.satellite_rates[1][i] - c.satellite_rates[0][i]).to_degrees()
        ));
    }
    s.push_str(&format!(
        "{:<42} {:>12} {:>12} {:>11.2}%\n",
        "satellite final angular velocity (rel.)",
        "",
        "",
        100.0 * c.satellite_rates_rel_diff
    ));
    s.push_str(&format!(
        "{:<42} {:>12.4} {:>12.4} {:>12.4}\n",
        "spin-down (deg/s)",
        c.spin_down[0].to_degrees(),
        c.spin_down[1].to_degrees(),
        (c.spin_down[1] - c.spin_down[0]).to_degrees()
    ));
    s.push_str(&format!(
        "{:<42} {:>12} {:>12} {:>12.2e}\n{:<42} {:>12} {:>12} {:>12.2e}\n",
        "bar position difference, RMS (m)",
        "",
        "",
        c.bar_position_rms,
        "bar position difference, max (m)",
        "",
        "",
        c.bar_position_max
    ));
    s.push_str(&format!(
        "{:<42} {:>12} {:>12} {:>12.2e}\n{:<42} {:>12} {:>12} {:>12.2e}\n",
        "bar attitude difference, RMS (deg)",
        "",
        "",
        c.bar_attitude_rms.to_degrees(),
        "bar attitude difference, max (deg)",
        "",
        "",
        c.bar_attitude_max.to_degrees()
    ));
    s
}

fn yaw_deg(q: &nalgebra::UnitQuaternion<f64>, q0: &nalgebra::UnitQuaternion<f64>) -> f64 {
    let r = (q0.inverse() * q).to_rotation_matrix();
    rapier_engine::astronaut::xyz_euler(&r)[1].to_degrees()
}

fn overlay(
    reference: &task_physics::Trajectory,
    rapier: &task_physics::Trajectory,
    dir: &std::path::Path,
) -> Result<()> {
    let series = |label: &str,
                  t: &task_physics::Trajectory,
                  f: &dyn Fn(&task_physics::Sample) -> f64| Series {
        label: label.into(),
        x: t.samples.iter().map(|s| s.t).collect(),
        y: t.samples.iter().map(f).collect(),
    };
    let x0 = |t: &task_physics::Trajectory| t.samples[0].bar.position.x;
    let (xr, xp) = (x0(reference), x0(rapier));
    let (q0r, q0p) = (
        reference.samples[0].bar.orientation,
        rapier.samples[0].bar.orientation,
    );
    let fig = Figure {
        stem: "compare_overlay".into(),
        title: "STS-49 on two engines: reference vs rapier".into(),
        x_label: "time (s)".into(),
        panels: vec![
            Panel {
                title: "bar CoM X translation from start".into(),
                y_label: "X (m)".into(),
                series: vec![
                    series("reference", reference, &|s| s.bar.position.x - xr),
                    series("rapier", rapier, &|s| s.bar.position.x - xp),
                ],
            },
            Panel {
                title: "bar yaw from start (R = Rx Ry Rz)".into(),
                y_label: "yaw (deg)".into(),
                series: vec![
                    series("reference", reference, &|s| {
                        yaw_deg(&s.bar.orientation, &q0r)
                    }),
                    series("rapier", rapier, &|s| yaw_deg(&s.bar.orientation, &q0p)),
                ],
            },
            Panel {
                title: "normal contact force".into(),
                y_label: "F_n (N)".into(),
                series: vec![
                    series("reference left", reference, &|s| s.contact[0].f_n),
                    series("rapier left", rapier, &|s| s.contact[0].f_n),
                    series("reference right", reference, &|s| s.contact[1].f_n),
                    series("rapier right", rapier, &|s| s.contact[1].f_n),
                ],
            },
        ],
    };
    render(&fig, dir)
}

pub fn run(args: CompareArgs) -> Result<()> {
    let loaded = load_scenario(&args.scenario, &args.set)?;
    let s = &loaded.scenario;
    let o = options(&args)?;
    // Refuse a rapier run beyond its step and sample limits before the reference runs.
    o.check_sizes(s)
        .with_context(|| format!("rapier at dt = {} s (`--dt`)", o.dt))?;
    let t0 = std::time::Instant::now();
    let reference = reference_trajectory(s, &loaded.origin, o.coupling)?;
    let t_ref = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let rapier = engines::rapier::run_with(s, &o).context("rapier engine")?;
    let t_rap = t1.elapsed().as_secs_f64();
    let c = compare(&reference, &rapier.trajectory)?;
    println!(
        "STS-49 on two engines, {:?} coupling: reference ({:.2} s wall) vs rapier ({} balls, {} contact, dt = {} ms, {} iterations, {:.2} s wall)",
        o.coupling,
        t_ref,
        o.ball_model.name(),
        o.contact_geometry.name(),
        o.dt * 1e3,
        o.solver_iterations,
        t_rap
    );
    println!();
    print!("{}", table(&c));
    println!(
        "{:<42} {:>12} {:>12} {:>12.2e}",
        "rapier loop-closure drift, max (m)",
        "",
        "",
        rapier.max_loop_drift()
    );
    println!(
        "rapier ring: {} capsules, faceting error {:.3e} m; largest faceted-vs-circle radius difference in contact {:.3e} m",
        rapier.ring_segments, rapier.faceting_error, rapier.max_ring_point_difference
    );
    let torques = peak_torques(s, &reference, &rapier.trajectory);
    match &torques {
        Ok(rows) => {
            println!();
            println!(
                "{:<42} {:>12} {:>12} {:>12}",
                "peak |joint torque| (N m)", "reference", "rapier", "difference"
            );
            for r in rows {
                println!(
                    "{:<42} {:>12.3} {:>12.3} {:>+12.3}",
                    r.joint,
                    r.reference,
                    r.rapier,
                    r.rapier - r.reference
                );
            }
        }
        Err(e) => println!("peak joint torques: not available ({e:#})"),
    }
    let out = OutputDir::create(&args.out)?;
    let mut json = serde_json::json!({
        "scenario": loaded.origin,
        "reference": { "engine": "reference", "coupling": format!("{:?}", o.coupling).to_lowercase(), "wall_s": t_ref },
        "rapier": engines::rapier::diagnostics(&rapier),
        "rapier_wall_s": t_rap,
        "comparison": c,
        "peak_joint_torques": torques.as_ref().ok(),
    });
    if args.convergence {
        let study = convergence(s, &o, &reference)?;
        println!();
        println!(
            "convergence of rapier against the reference ({:?} coupling):",
            o.coupling
        );
        print!("{}", convergence_table(&study));
        json["convergence"] = serde_json::to_value(&study)?;
    }
    let stage = out.stage()?;
    stage.write_text(
        "compare.json",
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    // Both engines in one 3D replay page (reference first, rapier tinted).
    let labels = [
        format!("reference engine ({})", out.path().display()),
        format!("rapier engine ({})", out.path().display()),
    ];
    crate::replay::write_overlay(
        stage.path(),
        [
            (labels[0].as_str(), &reference),
            (labels[1].as_str(), &rapier.trajectory),
        ],
        s,
    )?;
    if !args.no_plots {
        overlay(&reference, &rapier.trajectory, stage.path())?;
    }
    stage.commit(&[])?;
    println!();
    println!(
        "wrote {}/ (compare.json, replay.html{})",
        out.path().display(),
        if args.no_plots {
            ""
        } else {
            ", compare_overlay.svg/png"
        }
    );
    Ok(())
}

/// The convergence table as text (Markdown).
pub fn convergence_table(rows: &[ConvergenceRow]) -> String {
    let mut s = String::from(
        "| dt (ms) | iters | wall (s) | start L (s) | start R (s) | end L (s) | sat v (rel) | sat w (rel) | bar pos RMS (m) | bar att RMS (deg) | loop drift (m) |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {:.2} | {} | {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.1e} |\n",
            r.dt * 1e3,
            r.iterations,
            r.wall_s,
            opt_diff(r.contact_start_left_diff),
            opt_diff(r.contact_start_right_diff),
            opt_diff(r.contact_end_left_diff),
            r.satellite_velocity_rel_diff,
            r.satellite_rates_rel_diff,
            r.bar_position_rms,
            r.bar_attitude_rms.to_degrees(),
            r.max_loop_drift
        ));
    }
    s
}
