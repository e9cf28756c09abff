use super::*;

fn param(name: &str, lo: f64, hi: f64, scale: Scale) -> Parameter {
    Parameter {
        name: name.into(),
        path: format!("p.{name}"),
        lo,
        hi,
        scale,
        unit: "1".into(),
    }
}

/// A nonlinear least-squares problem with a known minimum (misfit 0) at `truth`: four residuals
/// of three parameters, one of them on a log range, with cross terms.
struct Synthetic {
    params: Vec<Parameter>,
    truth: [f64; 3],
}

impl Synthetic {
    fn new() -> Self {
        Synthetic {
            params: vec![
                param("a", 0.0, 2.0, Scale::Linear),
                param("b", 1.0, 100.0, Scale::Log),
                param("c", 0.0, 1.0, Scale::Linear),
            ],
            truth: [1.3, 20.0, 0.4],
        }
    }

    fn model(x: &[f64]) -> [f64; 4] {
        [
            x[0] + 0.2 * x[2],
            x[1].ln() * (1.0 + 0.1 * x[0]),
            x[2] * x[2] + x[0] * x[2],
            (x[0] - x[2]).exp(),
        ]
    }
}

impl Problem for Synthetic {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        let (m, t) = (Self::model(x), Self::model(&self.truth));
        let residuals: Vec<f64> = m.iter().zip(&t).map(|(a, b)| (a - b) / 0.01).collect();
        Ok(Evaluation {
            misfit: residuals.iter().map(|r| r * r).sum(),
            residuals,
            ours: m.to_vec(),
        })
    }
}

fn nothing() {}

#[test]
fn hypercube_has_one_sample_per_stratum_and_is_seeded() {
    let p = Synthetic::new();
    let us = latin_hypercube(&p.params, 16, 7).unwrap();
    assert_eq!(us.len(), 16);
    for k in 0..3 {
        let mut strata: Vec<usize> = us.iter().map(|u| (u[k] * 16.0) as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..16).collect::<Vec<_>>(), "coordinate {k}");
    }
    assert_eq!(us, latin_hypercube(&p.params, 16, 7).unwrap());
    assert_ne!(us, latin_hypercube(&p.params, 16, 8).unwrap());
}

#[test]
fn synthetic_problem_recovers_its_parameters() {
    // Hypercube of 32, then the polish from the best point: the known parameters come back to
    // 1e-4 of each range (the polish converges to the simplex size 1e-4 of the unit cube).
    let p = Synthetic::new();
    let us = latin_hypercube(&p.params, 32, 3).unwrap();
    let points = evaluate_all(&p, &us, &nothing);
    let best = &points[best_index(&points).unwrap()];
    assert!(best.misfit() > 1.0, "the hypercube alone does not find it");
    let polish = nelder_mead(&p, best, 0.05, 2000, 1e-12, &nothing);
    assert_eq!(polish.stop, "converged");
    let x = &polish.best.x;
    assert!((x[0] - 1.3).abs() < 2e-4 * 2.0, "{x:?}");
    assert!((x[1].ln() - 20f64.ln()).abs() < 2e-4 * 100f64.ln(), "{x:?}");
    assert!((x[2] - 0.4).abs() < 2e-4, "{x:?}");
    assert!(polish.best.misfit() < 1e-3, "{}", polish.best.misfit());
}

#[test]
fn polish_keeps_to_its_budget_and_the_bounds() {
    // The truth is outside the box in `a`: the polish ends on the bound a = 2.
    let mut p = Synthetic::new();
    p.truth = [2.5, 20.0, 0.4];
    let start = evaluate_at(&p, &[0.5, 0.5, 0.5], &nothing);
    let polish = nelder_mead(&p, &start, 0.1, 40, 0.0, &nothing);
    assert!(polish.evaluations <= 40, "{}", polish.evaluations);
    assert_eq!(polish.stop, "budget");
    let long = nelder_mead(&p, &start, 0.1, 3000, 1e-12, &nothing);
    assert!(long.best.u.iter().all(|u| (0.0..=1.0).contains(u)));
    assert!((long.best.x[0] - 2.0).abs() < 1e-3, "{:?}", long.best.x);
}

/// A linear problem r = A u: its Jacobian is A and its covariance (A^T A)^-1 exactly.
struct Linear {
    params: Vec<Parameter>,
    a: DMatrix<f64>,
}

impl Problem for Linear {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        let u = DVector::from_iterator(
            x.len(),
            self.params.iter().zip(x).map(|(p, &v)| p.unit_of(v)),
        );
        let r = &self.a * u;
        Ok(Evaluation {
            misfit: r.norm_squared(),
            residuals: r.iter().copied().collect(),
            ours: vec![],
        })
    }
}

#[test]
fn correlations_of_a_linear_problem_are_exact() {
    let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.5, 0.0, 2.0, 1.0, 1.0]);
    let p = Linear {
        params: vec![
            param("a", 0.0, 4.0, Scale::Linear),
            param("b", 0.0, 1.0, Scale::Linear),
        ],
        a: a.clone(),
    };
    let at = evaluate_at(&p, &[0.5, 0.5], &nothing);
    let (free, j) = jacobian(&p, &at, 0.01, &nothing).unwrap();
    assert_eq!(free, vec![0, 1]);
    assert!((&j - &a).abs().max() < 1e-10, "{j}");
    let id = identifiability(&p.params, &free, &at.x, &j);
    let c = (a.transpose() * &a).try_inverse().unwrap();
    let corr = id.correlation.unwrap();
    let want = c[(0, 1)] / (c[(0, 0)] * c[(1, 1)]).sqrt();
    assert!((corr[0][1] - want).abs() < 1e-9, "{} {want}", corr[0][1]);
    assert!((corr[0][0] - 1.0).abs() < 1e-12);
    let sigma = id.sigma.unwrap();
    assert!((sigma[0] - c[(0, 0)].sqrt() * 4.0).abs() < 1e-9);
}

#[test]
fn parameters_entering_only_together_are_reported_unidentifiable() {
    // r depends on u_a + u_b only: J has rank 1, no covariance.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 2.0, 2.0]);
    let p = Linear {
        params: vec![
            param("a", 0.0, 1.0, Scale::Linear),
            param("b", 0.0, 1.0, Scale::Linear),
        ],
        a,
    };
    let at = evaluate_at(&p, &[0.5, 0.5], &nothing);
    let (free, j) = jacobian(&p, &at, 0.01, &nothing).unwrap();
    let id = identifiability(&p.params, &free, &at.x, &j);
    assert!(id.correlation.is_none() && id.sigma.is_none());
    assert!(id.singular_values[1] < 1e-9 * id.singular_values[0]);
}
