//! The STS-49 calibration: the [`Problem`] of one scenario on one engine and coupling, and the
//! whole search (hypercube, polish, Jacobian) with its report.

use anyhow::{anyhow, Context, Result};
use rayon::prelude::*;
use report::Summary;
use scenario::{Coupling, EngineKind, Scenario};
use serde::{Deserialize, Serialize};
use serde_json::json;

use super::config::{Parameter, RawSearch, Scale};
use super::objective::{Misfit, Objective};
use super::search::{
    self, evaluate_all, identifiability, jacobian, nelder_mead, Evaluation, Identifiability, Point,
    Polish, Problem,
};
use crate::run::SimOptions;

/// One scenario text, engine and coupling, with the free parameters and the objective.
pub struct Sts49Problem<'a> {
    pub text: &'a str,
    pub origin: &'a str,
    pub engine: EngineKind,
    pub coupling: Coupling,
    pub params: Vec<Parameter>,
    pub objective: &'a Objective,
}

impl Sts49Problem<'_> {
    /// The scenario text with the parameters set to `x`.
    pub fn text_at(&self, x: &[f64]) -> Result<String> {
        let mut t = self.text.to_string();
        for (p, v) in self.params.iter().zip(x) {
            t = scenario::set_value(&t, &p.path, json!(v))
                .with_context(|| format!("{}: setting `{}` = {v}", self.origin, p.path))?;
        }
        Ok(t)
    }

    /// The validated scenario at `x`.
    pub fn scenario_at(&self, x: &[f64]) -> Result<Scenario> {
        Ok(Scenario::from_json_str(&self.text_at(x)?, self.origin)?)
    }

    /// Runs the scenario at `x` (with the posture and the torques when `posture`) and scores it.
    pub fn run(&self, x: &[f64], posture: bool) -> Result<(Summary, Misfit)> {
        let s = self.scenario_at(x)?;
        let opts = SimOptions {
            coupling: self.coupling,
            integrator: None,
            posture,
            stop_at: None,
        };
        let run = crate::simulate(self.engine, &s, self.origin, &opts, &mut |_| {})?;
        let summary = run.series.summarize()?;
        let misfit = self.objective.misfit(&summary);
        Ok((summary, misfit))
    }
}

impl Problem for Sts49Problem<'_> {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        let (_, m) = self.run(x, false).map_err(|e| format!("{e:#}"))?;
        Ok(Evaluation {
            misfit: m.total,
            residuals: m.residual_vector(),
            ours: m.residuals.iter().map(|r| r.ours).collect(),
        })
    }
}

/// How the budget (simulated cases) is shared.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    pub total: usize,
    pub hypercube: usize,
    /// Evaluations of each of the `starts` polishes.
    pub polish_each: usize,
    pub starts: usize,
    /// Jacobian cases (two per continuous parameter) and the final recorded run.
    pub jacobian: usize,
    pub final_run: usize,
}

impl Budget {
    /// `total` cases for `n_continuous` polished parameters: 2 per parameter for the Jacobian and
    /// one final run first, then `share` of the rest to the polish (split over `starts`), the rest
    /// (at least `starts`) to the hypercube.
    pub fn split(total: usize, n_continuous: usize, starts: usize, share: f64) -> Result<Self> {
        let fixed = 2 * n_continuous + 1;
        let need = fixed + starts;
        if total < need {
            return Err(anyhow!(
                "a budget of {total} cases is too small: the Jacobian and the final run take {fixed} and the \
                 hypercube at least {starts} (one per polish start); use --budget {need} or more"
            ));
        }
        let rest = total - fixed;
        let polish = ((rest as f64 * share).floor() as usize).min(rest - starts);
        let polish_each = polish / starts;
        Ok(Budget {
            total,
            hypercube: rest - polish_each * starts,
            polish_each,
            starts,
            jacobian: 2 * n_continuous,
            final_run: 1,
        })
    }
}

/// A parameter's value at the optimum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fitted {
    pub name: String,
    pub path: String,
    pub unit: String,
    pub lo: f64,
    pub hi: f64,
    pub value: f64,
    /// The value in the input scenario.
    pub before: f64,
    /// Standard deviation from `(J^T J)^-1` (continuous parameters, when identifiable).
    pub sigma: Option<f64>,
}

/// Final velocity and spin-down: two numbers, one constraint (both are the normal impulse).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpulseCheck {
    /// `mu r_s m / I_xx`, (deg/s) per (m/s): the spin-down per final velocity if friction slides
    /// at `mu` throughout (normal impulse J_n: `dv = J_n / m`, `d omega = mu r_s J_n / I_xx`).
    pub predicted_ratio: f64,
    /// The published spin-down / final velocity.
    pub published_ratio: f64,
    /// Over the hypercube cases with a final velocity above 1e-3 m/s: the ratio's mean, min, max,
    /// the number of cases and the correlation coefficient of spin-down with velocity.
    pub cases: usize,
    pub ratio_mean: f64,
    pub ratio_min: f64,
    pub ratio_max: f64,
    pub correlation: f64,
    /// Cosine of the angle between the two targets' Jacobian rows at the optimum (+-1: they
    /// constrain the parameters along the same direction).
    pub jacobian_row_cosine: Option<f64>,
}

/// Everything `sandbox calibrate` reports and writes (`fit.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub engine: String,
    pub coupling: String,
    pub scenario: String,
    pub budget: Budget,
    /// Cases simulated, and how many of them failed.
    pub cases_run: usize,
    pub cases_failed: usize,
    pub parameters: Vec<Fitted>,
    /// The misfit of the final run at the optimum (posture and torques on, as `sandbox run`).
    pub misfit: Misfit,
    /// The misfit of the input scenario itself, when it was run.
    pub misfit_before: Option<Misfit>,
    /// The best hypercube point and each polish.
    pub hypercube_best: f64,
    pub polishes: Vec<PolishSummary>,
    /// Jacobian-based identifiability at the optimum, over the continuous parameters (`names`).
    pub identifiability: Option<NamedIdentifiability>,
    pub impulse: Option<ImpulseCheck>,
    /// Every hypercube case: unit-cube coordinates, values, misfit (`null`: failed), our targets.
    pub hypercube: Vec<CaseRow>,
}

/// One polish.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolishSummary {
    pub start_misfit: f64,
    pub misfit: f64,
    pub evaluations: usize,
    pub iterations: usize,
    pub stop: String,
    pub x: Vec<f64>,
}

/// [`Identifiability`] with the parameter names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NamedIdentifiability {
    pub names: Vec<String>,
    #[serde(flatten)]
    pub inner: Identifiability,
    /// The Jacobian (targets x parameters) in unit-cube coordinates.
    pub jacobian: Vec<Vec<f64>>,
    /// The error of a failed Jacobian case, if one failed.
    pub error: Option<String>,
}

/// One hypercube case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRow {
    pub x: Vec<f64>,
    pub misfit: Option<f64>,
    pub ours: Vec<f64>,
    pub error: Option<String>,
}

/// The search settings of one calibration.
#[derive(Clone, Debug)]
pub struct Settings {
    pub budget: usize,
    pub search: RawSearch,
}

/// Runs the calibration of `problem`: the hypercube in parallel, the polishes from its
/// `starts` best points in parallel, the Jacobian at the best point, and a final run there with the
/// posture (the recorded misfit). `done` is called after every simulated case.
pub fn calibrate(
    problem: &Sts49Problem,
    settings: &Settings,
    done: &(dyn Fn() + Sync),
) -> Result<(Report, Summary)> {
    let params = &problem.params;
    let n_cont = params.iter().filter(|p| p.scale != Scale::Choice).count();
    let s = &settings.search;
    let budget = Budget::split(settings.budget, n_cont, s.polish_starts, s.polish_share)?;
    let us = search::latin_hypercube(params, budget.hypercube, s.seed)?;
    let points = evaluate_all(problem, &us, done);
    let mut cases_run = points.len();
    let mut cases_failed = points.iter().filter(|p| p.result.is_err()).count();
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].misfit().is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        points[a]
            .misfit()
            .total_cmp(&points[b].misfit())
            .then(a.cmp(&b))
    });
    let Some(&first) = order.first() else {
        let why = points
            .iter()
            .find_map(|p| p.result.clone().err())
            .unwrap_or_default();
        return Err(anyhow!(
            "every one of the {} hypercube cases failed (the first: {why})",
            points.len()
        ));
    };
    let hypercube_best = points[first].misfit();
    let starts: Vec<&Point> = order
        .iter()
        .take(budget.starts)
        .map(|&i| &points[i])
        .collect();
    let polishes: Vec<Polish> = starts
        .par_iter()
        .map(|p| {
            nelder_mead(
                problem,
                p,
                s.simplex_step,
                budget.polish_each,
                s.misfit_tolerance,
                done,
            )
        })
        .collect();
    for p in &polishes {
        cases_run += p.evaluations;
    }
    let mut best = points[first].clone();
    for p in &polishes {
        if p.best.misfit() < best.misfit() {
            best = p.best.clone();
        }
    }
    let (identifiability, jac) = match jacobian(problem, &best, s.jacobian_step, done) {
        Ok((free, j)) => {
            let inner = identifiability(params, &free, &best.x, &j);
            let rows = (0..j.nrows())
                .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
                .collect();
            (
                Some(NamedIdentifiability {
                    names: free.iter().map(|&k| params[k].name.clone()).collect(),
                    inner,
                    jacobian: rows,
                    error: None,
                }),
                Some(j),
            )
        }
        Err(e) => {
            cases_failed += 1;
            (
                Some(NamedIdentifiability {
                    names: vec![],
                    inner: Identifiability {
                        singular_values: vec![],
                        sigma: None,
                        correlation: None,
                    },
                    jacobian: vec![],
                    error: Some(e),
                }),
                None,
            )
        }
    };
    cases_run += budget.jacobian;
    let (summary, misfit) = problem
        .run(&best.x, true)
        .context("the final run at the optimum")?;
    done();
    cases_run += 1;
    let sigma = identifiability
        .as_ref()
        .and_then(|i| i.inner.sigma.clone().map(|s| (i.names.clone(), s)));
    let parameters = params
        .iter()
        .zip(&best.x)
        .map(|(p, &value)| -> Result<Fitted> {
            let before = scenario::get_value(problem.text, &p.path)?
                .as_f64()
                .ok_or_else(|| anyhow!("{}: `{}` is not a number", problem.origin, p.path))?;
            Ok(Fitted {
                name: p.name.clone(),
                path: p.path.clone(),
                unit: p.unit.clone(),
                lo: p.lo,
                hi: p.hi,
                value,
                before,
                sigma: sigma
                    .as_ref()
                    .and_then(|(names, s)| names.iter().position(|n| n == &p.name).map(|i| s[i])),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let impulse = impulse_check(problem, &points, jac.as_ref())?;
    let report = Report {
        engine: problem.engine.name().into(),
        coupling: problem.coupling.name().into(),
        scenario: problem.origin.into(),
        budget,
        cases_run,
        cases_failed,
        parameters,
        misfit,
        misfit_before: None,
        hypercube_best,
        polishes: polishes
            .iter()
            .zip(&starts)
            .map(|(p, s)| PolishSummary {
                start_misfit: s.misfit(),
                misfit: p.best.misfit(),
                evaluations: p.evaluations,
                iterations: p.iterations,
                stop: p.stop.clone(),
                x: p.best.x.clone(),
            })
            .collect(),
        identifiability,
        impulse,
        hypercube: points
            .iter()
            .map(|p| CaseRow {
                x: p.x.clone(),
                misfit: p.result.as_ref().ok().map(|e| e.misfit),
                ours: p
                    .result
                    .as_ref()
                    .map(|e| e.ours.clone())
                    .unwrap_or_default(),
                error: p.result.clone().err(),
            })
            .collect(),
    };
    Ok((report, summary))
}

/// The velocity / spin-down check over the hypercube and at the optimum (`None` when the
/// objective lacks either target).
fn impulse_check(
    problem: &Sts49Problem,
    points: &[Point],
    jac: Option<&nalgebra::DMatrix<f64>>,
) -> Result<Option<ImpulseCheck>> {
    use super::config::OursKind;
    let targets = &problem.objective.targets;
    let (Some(iv), Some(is)) = (
        targets
            .iter()
            .position(|t| t.ours == OursKind::FinalXVelocity),
        targets.iter().position(|t| t.ours == OursKind::SpinDown),
    ) else {
        return Ok(None);
    };
    let s = Scenario::from_json_str(problem.text, problem.origin)?;
    let predicted = (s.contact.mu * s.satellite.ring.radius * s.satellite.mass
        / s.satellite.inertia[(0, 0)])
        .to_degrees();
    let pairs: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.result.as_ref().ok())
        .map(|e| (e.ours[iv], e.ours[is]))
        .filter(|(v, _)| *v > 1e-3)
        .collect();
    let n = pairs.len();
    let ratios: Vec<f64> = pairs.iter().map(|(v, w)| w / v).collect();
    let mean = |xs: &mut dyn Iterator<Item = f64>| {
        let (s, c) = xs.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
        if c == 0 {
            f64::NAN
        } else {
            s / c as f64
        }
    };
    let mv = mean(&mut pairs.iter().map(|p| p.0));
    let mw = mean(&mut pairs.iter().map(|p| p.1));
    let cov = mean(&mut pairs.iter().map(|(v, w)| (v - mv) * (w - mw)));
    let var_v = mean(&mut pairs.iter().map(|(v, _)| (v - mv).powi(2)));
    let var_w = mean(&mut pairs.iter().map(|(_, w)| (w - mw).powi(2)));
    let jacobian_row_cosine = jac.map(|j| {
        let (a, b) = (j.row(iv), j.row(is));
        a.dot(&b) / (a.norm() * b.norm())
    });
    Ok(Some(ImpulseCheck {
        predicted_ratio: predicted,
        published_ratio: targets[is].published / targets[iv].published,
        cases: n,
        ratio_mean: mean(&mut ratios.iter().copied()),
        ratio_min: ratios.iter().copied().fold(f64::INFINITY, f64::min),
        ratio_max: ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        correlation: cov / (var_v * var_w).sqrt(),
        jacobian_row_cosine,
    }))
}

/// The calibrated scenario text: `text` with the fitted values, each value's `source` saying it
/// was calibrated (and from what), and `sim.coupling` set to the calibrated coupling.
pub fn calibrated_text(problem: &Sts49Problem, report: &Report) -> Result<String> {
    let x: Vec<f64> = report.parameters.iter().map(|p| p.value).collect();
    let mut t = problem.text_at(&x)?;
    for p in &report.parameters {
        // The source sits beside the value of a `{value, unit, source}` quantity; an array
        // element (e.g. `initial.bar_velocity.0`) shares its array's source.
        let quantity = match p.path.rsplit_once('.') {
            Some((head, last)) if last.parse::<usize>().is_ok() => head.to_string(),
            _ => p.path.clone(),
        };
        let source = format!(
            "CALIBRATED by `sandbox calibrate` ({} engine, {} coupling; was {}): the value of `{}` that, with the \
             other free parameters, minimises the misfit {:.3} against the published numbers (docs/model.md, \
             'Calibration'; the fit's report is the .fit.json file beside this one)",
            report.engine, report.coupling, p.before, p.name, report.misfit.total
        );
        t = scenario::set_value(&t, &format!("{quantity}.source"), json!(source))
            .with_context(|| format!("{}: setting `{quantity}.source`", problem.origin))?;
    }
    t = scenario::set_value(&t, "sim.coupling", json!(problem.coupling.name()))?;
    Scenario::from_json_str(&t, problem.origin)?;
    Ok(t)
}
