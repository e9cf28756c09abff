//! The searches of `sandbox calibrate`, for any [`Problem`]: a seeded Latin hypercube (the
//! `studies` crate's) evaluated in parallel, a bounded Nelder-Mead polish, and the
//! finite-difference Jacobian with the parameter covariance and correlations at the optimum.
//!
//! Every search works in the unit cube: coordinate `u_k` in [0, 1] is the position in parameter
//! k's range (in the logarithm for a log range, [`Parameter::value_at`]). Everything is
//! deterministic: the hypercube is a function of the seed, parallel results are collected in case
//! order, and ties go to the lower index.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::config::{Parameter, Scale};

/// One evaluation: the misfit, the weighted residuals `(ours - published) / sigma` and our value
/// of each target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    pub misfit: f64,
    pub residuals: Vec<f64>,
    pub ours: Vec<f64>,
}

/// A problem the searches minimise.
pub trait Problem: Sync {
    /// The free parameters.
    fn parameters(&self) -> &[Parameter];
    /// The evaluation at parameter values `x` (in the parameters' units); `Err` when the case
    /// fails (it is then never chosen).
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String>;
}

/// One evaluated point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Unit-cube coordinates and the parameter values.
    pub u: Vec<f64>,
    pub x: Vec<f64>,
    pub result: Result<Evaluation, String>,
}

impl Point {
    /// The misfit, +inf for a failed case.
    pub fn misfit(&self) -> f64 {
        match &self.result {
            Ok(e) if e.misfit.is_finite() => e.misfit,
            _ => f64::INFINITY,
        }
    }
}

/// Parameter values of unit-cube coordinates.
pub fn values(params: &[Parameter], u: &[f64]) -> Vec<f64> {
    params.iter().zip(u).map(|(p, &u)| p.value_at(u)).collect()
}

/// Evaluates `p` at `u`; `done` is called once the case has run.
pub fn evaluate_at(p: &impl Problem, u: &[f64], done: &(dyn Fn() + Sync)) -> Point {
    let u: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let x = values(p.parameters(), &u);
    let result = p.evaluate(&x);
    done();
    Point { u, x, result }
}

/// Evaluates every point in parallel, results in input order.
pub fn evaluate_all(p: &impl Problem, us: &[Vec<f64>], done: &(dyn Fn() + Sync)) -> Vec<Point> {
    us.par_iter().map(|u| evaluate_at(p, u, done)).collect()
}

/// `samples` unit-cube points of the `studies` crate's Latin hypercube with `seed` (one stratum per
/// sample in every coordinate).
pub fn latin_hypercube(
    params: &[Parameter],
    samples: usize,
    seed: u64,
) -> anyhow::Result<Vec<Vec<f64>>> {
    let study = serde_json::json!({
        "name": "calibration",
        "scenario": "-",
        "engine": "reference",
        "coupling": "kinematic",
        "latin_hypercube": { "samples": samples, "seed": seed },
        "parameters": params
            .iter()
            .map(|p| serde_json::json!({ "path": p.path, "range": { "start": 0.0, "stop": 1.0 } }))
            .collect::<Vec<_>>(),
    });
    let study = studies::Study::from_json(&study.to_string())?;
    Ok(study
        .cases()
        .into_iter()
        .map(|c| c.params.into_iter().map(|(_, u)| u).collect())
        .collect())
}

/// The index of the smallest misfit (the first on ties), `None` if every case failed.
pub fn best_index(points: &[Point]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        if p.misfit().is_finite() && best.is_none_or(|b| p.misfit() < points[b].misfit()) {
            best = Some(i);
        }
    }
    best
}

/// The result of a polish.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polish {
    pub best: Point,
    pub evaluations: usize,
    pub iterations: usize,
    /// Why it stopped: `converged` or `budget`.
    pub stop: String,
}

/// Bounded Nelder-Mead (reflection 1, expansion 2, contraction 1/2, shrink 1/2; Lagarias et al.
/// 1998) in the unit cube from `start`, over the coordinates that are not [`Scale::Choice`] (those
/// stay at `start`'s). Trial points are clamped to the cube. Stops after `max_evaluations`
/// evaluations or when the simplex's misfits differ by at most `tolerance` and its size is below
/// 1e-4 of the ranges.
pub fn nelder_mead(
    p: &impl Problem,
    start: &Point,
    step: f64,
    max_evaluations: usize,
    tolerance: f64,
    done: &(dyn Fn() + Sync),
) -> Polish {
    let free: Vec<usize> = p
        .parameters()
        .iter()
        .enumerate()
        .filter(|(_, q)| q.scale != Scale::Choice)
        .map(|(k, _)| k)
        .collect();
    let count = std::cell::Cell::new(0usize);
    let eval = |u: &[f64]| {
        count.set(count.get() + 1);
        evaluate_at(p, u, done)
    };
    let evaluations = || count.get();
    let n = free.len();
    let mut simplex: Vec<Point> = vec![start.clone()];
    for &k in &free {
        if simplex.len() > max_evaluations {
            break;
        }
        let mut u = start.u.clone();
        u[k] = if u[k] + step <= 1.0 {
            u[k] + step
        } else {
            u[k] - step
        };
        simplex.push(eval(&u));
    }
    let mut iterations = 0;
    let order = |s: &mut Vec<Point>| {
        // Stable: equal misfits keep their order.
        s.sort_by(|a, b| a.misfit().total_cmp(&b.misfit()));
    };
    let stop;
    loop {
        order(&mut simplex);
        if simplex.len() < n + 1 {
            stop = "budget";
            break;
        }
        let spread = simplex[n].misfit() - simplex[0].misfit();
        let best_u = &simplex[0].u;
        let size = simplex[1..]
            .iter()
            .flat_map(|v| free.iter().map(move |&k| (v.u[k] - best_u[k]).abs()))
            .fold(0.0, f64::max);
        if spread.is_finite() && spread <= tolerance && size < 1e-4 {
            stop = "converged";
            break;
        }
        if evaluations() >= max_evaluations {
            stop = "budget";
            break;
        }
        iterations += 1;
        let mut centroid = start.u.clone();
        for &k in &free {
            centroid[k] = simplex[..n].iter().map(|v| v.u[k]).sum::<f64>() / n as f64;
        }
        let along = |t: f64| -> Vec<f64> {
            let mut u = centroid.clone();
            for &k in &free {
                u[k] = (centroid[k] + t * (simplex[n].u[k] - centroid[k])).clamp(0.0, 1.0);
            }
            u
        };
        let reflected = eval(&along(-1.0));
        let (f0, fs, fw) = (
            simplex[0].misfit(),
            simplex[n - 1].misfit(),
            simplex[n].misfit(),
        );
        let fr = reflected.misfit();
        if fr < f0 {
            if evaluations() >= max_evaluations {
                simplex[n] = reflected;
                continue;
            }
            let expanded = eval(&along(-2.0));
            simplex[n] = if expanded.misfit() < fr {
                expanded
            } else {
                reflected
            };
            continue;
        }
        if fr < fs {
            simplex[n] = reflected;
            continue;
        }
        if evaluations() >= max_evaluations {
            if fr < fw {
                simplex[n] = reflected;
            }
            continue;
        }
        let (contracted, reference) = if fr < fw {
            (eval(&along(-0.5)), fr)
        } else {
            (eval(&along(0.5)), fw)
        };
        if contracted.misfit() < reference {
            simplex[n] = contracted;
            continue;
        }
        if fr < fw {
            simplex[n] = reflected;
        }
        // Shrink toward the best vertex.
        let best_u = simplex[0].u.clone();
        for vertex in simplex.iter_mut().take(n + 1).skip(1) {
            if evaluations() >= max_evaluations {
                break;
            }
            let mut u = vertex.u.clone();
            for &k in &free {
                u[k] = best_u[k] + 0.5 * (u[k] - best_u[k]);
            }
            *vertex = eval(&u);
        }
    }
    order(&mut simplex);
    Polish {
        best: simplex.swap_remove(0),
        evaluations: evaluations(),
        iterations,
        stop: stop.into(),
    }
}

/// The Jacobian of the weighted residuals with respect to the unit-cube coordinates that are not
/// [`Scale::Choice`], by central differences of step `h` (one-sided at a bound), the cases run in
/// parallel. Returns the free coordinates' indices and the matrix (residuals x free coordinates),
/// or the first failed case's error.
pub fn jacobian(
    p: &impl Problem,
    at: &Point,
    h: f64,
    done: &(dyn Fn() + Sync),
) -> Result<(Vec<usize>, DMatrix<f64>), String> {
    let free: Vec<usize> = p
        .parameters()
        .iter()
        .enumerate()
        .filter(|(_, q)| q.scale != Scale::Choice)
        .map(|(k, _)| k)
        .collect();
    let base = at.result.clone()?;
    let mut us = Vec::with_capacity(2 * free.len());
    for &k in &free {
        let (lo, hi) = ((at.u[k] - h).max(0.0), (at.u[k] + h).min(1.0));
        for v in [lo, hi] {
            let mut u = at.u.clone();
            u[k] = v;
            us.push(u);
        }
    }
    let points = evaluate_all(p, &us, done);
    let mut j = DMatrix::zeros(base.residuals.len(), free.len());
    for (c, &k) in free.iter().enumerate() {
        let (a, b) = (&points[2 * c], &points[2 * c + 1]);
        let (ra, rb) = (a.result.clone()?, b.result.clone()?);
        let du = b.u[k] - a.u[k];
        for r in 0..base.residuals.len() {
            j[(r, c)] = (rb.residuals[r] - ra.residuals[r]) / du;
        }
    }
    Ok((free, j))
}

/// What the Jacobian says about the parameters at the optimum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identifiability {
    /// Singular values of the Jacobian (unit-cube coordinates), largest first.
    pub singular_values: Vec<f64>,
    /// Standard deviation of each free parameter from `(J^T J)^-1`, in its unit (for a log range:
    /// of the value, to first order), `None` when `J^T J` is singular.
    pub sigma: Option<Vec<f64>>,
    /// Correlation matrix `C_ij / sqrt(C_ii C_jj)` of `C = (J^T J)^-1`.
    pub correlation: Option<Vec<Vec<f64>>>,
}

/// Covariance and correlations of the parameters `free` (indices into `params`) at `x` from the
/// Jacobian `j` of the weighted residuals with respect to their unit-cube coordinates.
pub fn identifiability(
    params: &[Parameter],
    free: &[usize],
    x: &[f64],
    j: &DMatrix<f64>,
) -> Identifiability {
    let svd = j.clone().svd(false, false);
    let mut singular_values: Vec<f64> = svd.singular_values.iter().copied().collect();
    singular_values.sort_by(|a, b| b.total_cmp(a));
    let jtj = j.transpose() * j;
    let inv = jtj.clone().try_inverse().filter(|m| {
        let smallest = singular_values.last().copied().unwrap_or(0.0);
        let largest = singular_values.first().copied().unwrap_or(0.0);
        smallest > 1e-10 * largest && m.iter().all(|v| v.is_finite())
    });
    let Some(c) = inv else {
        return Identifiability {
            singular_values,
            sigma: None,
            correlation: None,
        };
    };
    // d x / d u: the range for a linear parameter, x ln(hi / lo) for a log one.
    let dxdu = DVector::from_iterator(
        free.len(),
        free.iter().map(|&k| {
            let q = &params[k];
            match q.scale {
                Scale::Log => x[k] * (q.hi / q.lo).ln(),
                _ => q.hi - q.lo,
            }
        }),
    );
    let sigma = (0..free.len())
        .map(|i| c[(i, i)].max(0.0).sqrt() * dxdu[i].abs())
        .collect();
    let correlation = (0..free.len())
        .map(|i| {
            (0..free.len())
                .map(|k| c[(i, k)] / (c[(i, i)] * c[(k, k)]).sqrt())
                .collect()
        })
        .collect();
    Identifiability {
        singular_values,
        sigma: Some(sigma),
        correlation: Some(correlation),
    }
}

#[cfg(test)]
mod tests;
