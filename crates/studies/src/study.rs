//! Study files: which scenario, engine and coupling, which parameters by path, and how they are
//! sampled (a grid of lists, linspaces and logspaces, or a seeded Latin hypercube).
//!
//! Read in two stages: the raw serde types below (`deny_unknown_fields`, errors naming the JSON path)
//! and [`RawStudy::validate`], which produces a [`Study`]. The case list is a pure function of the
//! validated study ([`Study::cases`]), so every machine and every shard agrees on what case 17 is.
//!
//! ```json
//! {
//!   "name": "compliance",
//!   "scenario": "../sts49.json",
//!   "engine": "reference",
//!   "coupling": "kinematic",
//!   "parameters": [
//!     { "path": "contact.k_normal", "logspace": { "start": 100, "stop": 10000, "n": 9 } },
//!     { "path": "contact.b_normal", "list": [10, 50, 100] }
//!   ]
//! }
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use scenario::{Coupling, EngineKind};

use crate::capture::{CaptureParams, RawCapture};
use crate::case::CaseSpec;
use crate::error::{parse_json, StudyError};
use crate::prng::Xoshiro256StarStar;
use crate::shard::Shard;

/// Any case of a study by id, without building the whole case list of a grid.
pub enum CaseLookup<'a> {
    Grid(&'a Study),
    Listed(Vec<CaseSpec>),
}

impl CaseLookup<'_> {
    /// Number of cases of the study.
    pub fn len(&self) -> usize {
        match self {
            CaseLookup::Grid(s) => s.n_cases(),
            CaseLookup::Listed(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The case with this id, if the study has it.
    pub fn get(&self, case: u64) -> Option<CaseSpec> {
        match self {
            CaseLookup::Grid(s) => (case < s.n_cases() as u64).then(|| s.grid_case(case)),
            CaseLookup::Listed(v) => usize::try_from(case).ok().and_then(|i| v.get(i)).cloned(),
        }
    }
}

/// Largest number of cases a study may define: far beyond any run we plan, small enough that a
/// typo (`"n": 1000000`) is caught before it allocates.
pub const MAX_CASES: usize = 10_000_000;

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    /// Scenario file, relative to the study file.
    pub scenario: String,
    pub engine: EngineKind,
    pub coupling: Coupling,
    /// Fixed overrides applied to every case before the swept parameters.
    #[serde(default)]
    pub overrides: BTreeMap<String, f64>,
    pub parameters: Vec<RawParameter>,
    /// Present: sample the parameter ranges by a Latin hypercube; absent: a full grid.
    #[serde(default)]
    pub latin_hypercube: Option<RawLatinHypercube>,
    /// Capture criterion for this study; absent: the binary uses `assets/capture.json`.
    #[serde(default)]
    pub capture: Option<RawCapture>,
    /// Wall-clock budget of one case, s (absent: none beyond the engines' step budgets). A case
    /// past it is recorded as failed and the sweep goes on (docs/limits.md).
    #[serde(default)]
    pub case_timeout: Option<f64>,
}

/// Largest `case_timeout`, s (one week: beyond it the value is a typo, not a budget).
pub const MAX_CASE_TIMEOUT_S: f64 = 604_800.0;

/// A case timeout in seconds as a [`std::time::Duration`]: finite, > 0 and at most
/// [`MAX_CASE_TIMEOUT_S`]; `field` names it in the error.
pub fn case_timeout(field: &str, seconds: f64) -> Result<std::time::Duration, StudyError> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_CASE_TIMEOUT_S) {
        return Err(StudyError::invalid(
            field,
            seconds,
            format!("must be a number of seconds > 0 and at most {MAX_CASE_TIMEOUT_S}"),
        ));
    }
    std::time::Duration::try_from_secs_f64(seconds)
        .map_err(|e| StudyError::invalid(field, seconds, e.to_string()))
}

/// One swept parameter: exactly one of `list`, `linspace`, `logspace` (grid) or `range` (Latin
/// hypercube).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParameter {
    pub path: String,
    #[serde(default)]
    pub list: Option<Vec<f64>>,
    #[serde(default)]
    pub linspace: Option<RawSpace>,
    #[serde(default)]
    pub logspace: Option<RawSpace>,
    #[serde(default)]
    pub range: Option<RawRange>,
}

/// `n` values from `start` to `stop` inclusive; `logspace` spaces them evenly in the logarithm of
/// the value (start and stop are values, not exponents).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpace {
    pub start: f64,
    pub stop: f64,
    pub n: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRange {
    pub start: f64,
    pub stop: f64,
    /// Sample uniformly in log(value) instead of value.
    #[serde(default)]
    pub log: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLatinHypercube {
    pub samples: usize,
    pub seed: u64,
}

/// How one parameter's values are chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Explicit grid values, in order.
    Grid(Vec<f64>),
    /// A range for the Latin hypercube.
    Range { start: f64, stop: f64, log: bool },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub path: String,
    pub values: Values,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Design {
    /// Cartesian product of every parameter's values; the last parameter varies fastest.
    Grid,
    LatinHypercube {
        samples: usize,
        seed: u64,
    },
}

/// A validated study.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    pub name: String,
    pub description: Option<String>,
    pub scenario: String,
    pub engine: EngineKind,
    pub coupling: Coupling,
    pub overrides: Vec<(String, f64)>,
    pub parameters: Vec<Parameter>,
    pub design: Design,
    pub capture: Option<CaptureParams>,
    /// Wall-clock budget of one case (`case_timeout`).
    pub case_timeout: Option<std::time::Duration>,
}

/// A scenario path as the scenario crate's `apply_overrides` reads it: dot-separated names, a
/// numeric segment indexing an array (`contact.k_normal`, `initial.bar_velocity.0`).
pub fn valid_path(path: &str) -> bool {
    !path.is_empty()
        && path.split('.').all(|seg| {
            !seg.is_empty() && seg.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
        })
}

impl Study {
    /// Parse and validate a study file's text.
    pub fn from_json(text: &str) -> Result<Self, StudyError> {
        parse_json::<RawStudy>(text)?.validate()
    }

    /// Number of cases the study defines.
    pub fn n_cases(&self) -> usize {
        match self.design {
            Design::Grid => self
                .parameters
                .iter()
                .map(|p| match &p.values {
                    Values::Grid(v) => v.len(),
                    Values::Range { .. } => 1,
                })
                .product(),
            Design::LatinHypercube { samples, .. } => samples,
        }
    }

    /// The case list: a deterministic function of the study (ids are indices).
    pub fn cases(&self) -> Vec<CaseSpec> {
        match self.design {
            Design::Grid => (0..self.n_cases() as u64)
                .map(|case| self.grid_case(case))
                .collect(),
            Design::LatinHypercube { samples, seed } => self.lhs_cases(samples, seed),
        }
    }

    /// The cases of one shard, the same as `shard.select(&self.cases())`. A grid builds only the
    /// shard's cases (a 2-case shard of a 10-million-case grid holds 2 cases in memory); a Latin
    /// hypercube draws its whole design, since every sample's strata depend on all the others.
    pub fn shard_cases(&self, shard: Shard) -> Vec<CaseSpec> {
        match self.design {
            Design::Grid => (shard.index..self.n_cases() as u64)
                .step_by(shard.count.min(usize::MAX as u64) as usize)
                .map(|case| self.grid_case(case))
                .collect(),
            Design::LatinHypercube { .. } => shard.select(&self.cases()),
        }
    }

    /// A lookup of any case by id for checking records on resume and merge: a grid computes each
    /// case from its id, a hypercube holds its design.
    pub fn case_lookup(&self) -> CaseLookup<'_> {
        match self.design {
            Design::Grid => CaseLookup::Grid(self),
            Design::LatinHypercube { .. } => CaseLookup::Listed(self.cases()),
        }
    }

    /// Grid case `case` (< `n_cases`): the mixed-radix digits of its id, last axis fastest.
    fn grid_case(&self, case: u64) -> CaseSpec {
        let mut rest = case as usize;
        let mut params = vec![(String::new(), 0.0); self.parameters.len()];
        for (k, p) in self.parameters.iter().enumerate().rev() {
            let Values::Grid(axis) = &p.values else {
                unreachable!("validated: grid studies hold grid values")
            };
            params[k] = (p.path.clone(), axis[rest % axis.len()]);
            rest /= axis.len();
        }
        CaseSpec { case, params }
    }

    /// Latin hypercube: per dimension (in study order) a Fisher-Yates permutation of the strata,
    /// then one uniform jitter per sample, all from one xoshiro256** stream seeded by `seed`.
    fn lhs_cases(&self, samples: usize, seed: u64) -> Vec<CaseSpec> {
        let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
        let mut columns = Vec::with_capacity(self.parameters.len());
        for p in &self.parameters {
            let Values::Range { start, stop, log } = p.values else {
                unreachable!("validated: hypercube studies hold ranges")
            };
            let mut strata: Vec<usize> = (0..samples).collect();
            for i in (1..samples).rev() {
                let j = rng.next_below(i as u64 + 1) as usize;
                strata.swap(i, j);
            }
            let column: Vec<f64> = strata
                .iter()
                .map(|&s| {
                    let u = (s as f64 + rng.next_f64()) / samples as f64;
                    if log {
                        (start.ln() + u * (stop.ln() - start.ln())).exp()
                    } else {
                        start + u * (stop - start)
                    }
                })
                .collect();
            columns.push(column);
        }
        (0..samples)
            .map(|i| CaseSpec {
                case: i as u64,
                params: self
                    .parameters
                    .iter()
                    .zip(&columns)
                    .map(|(p, c)| (p.path.clone(), c[i]))
                    .collect(),
            })
            .collect()
    }
}

fn finite(field: &str, v: f64) -> Result<f64, StudyError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(StudyError::invalid(field, v, "must be finite"))
    }
}

fn space(field: &str, s: &RawSpace, log: bool) -> Result<Vec<f64>, StudyError> {
    let start = finite(&format!("{field}.start"), s.start)?;
    let stop = finite(&format!("{field}.stop"), s.stop)?;
    if s.n == 0 {
        return Err(StudyError::invalid(format!("{field}.n"), 0, "must be >= 1"));
    }
    if s.n > MAX_CASES {
        return Err(StudyError::invalid(
            format!("{field}.n"),
            s.n,
            format!("must be at most {MAX_CASES} (the most cases a study may define)"),
        ));
    }
    if log {
        for (name, v) in [("start", start), ("stop", stop)] {
            if v <= 0.0 {
                return Err(StudyError::invalid(
                    format!("{field}.{name}"),
                    v,
                    "must be > 0 for a logspace",
                ));
            }
        }
    }
    if s.n == 1 {
        return Ok(vec![start]);
    }
    let last = (s.n - 1) as f64;
    Ok((0..s.n)
        .map(|i| {
            // The ends are the given values exactly, not the result of the arithmetic.
            if i == 0 {
                start
            } else if i == s.n - 1 {
                stop
            } else if log {
                (start.ln() + i as f64 / last * (stop.ln() - start.ln())).exp()
            } else {
                start + i as f64 / last * (stop - start)
            }
        })
        .collect())
}

impl RawStudy {
    /// The number of grid cases from the declared sizes alone (list lengths, `n`), checked against
    /// [`MAX_CASES`] before any axis is built.
    fn check_grid_size(&self) -> Result<(), StudyError> {
        let mut n: usize = 1;
        for (i, p) in self.parameters.iter().enumerate() {
            let (field, len) = if let Some(l) = &p.list {
                (format!("parameters[{i}].list"), l.len())
            } else if let Some(s) = &p.linspace {
                (format!("parameters[{i}].linspace.n"), s.n)
            } else if let Some(s) = &p.logspace {
                (format!("parameters[{i}].logspace.n"), s.n)
            } else {
                continue;
            };
            if len > MAX_CASES {
                return Err(StudyError::invalid(
                    field,
                    len,
                    format!("must be at most {MAX_CASES} (the most cases a study may define)"),
                ));
            }
            n = n.saturating_mul(len);
        }
        if n > MAX_CASES {
            return Err(StudyError::invalid(
                "parameters",
                format!("{n} cases"),
                format!("a grid may hold at most {MAX_CASES} cases"),
            ));
        }
        Ok(())
    }

    pub fn validate(&self) -> Result<Study, StudyError> {
        let name_ok = !self.name.is_empty()
            && self
                .name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
        if !name_ok {
            return Err(StudyError::invalid(
                "name",
                format!("{:?}", self.name),
                "must be non-empty letters, digits, '_' or '-' (it names the output folder)",
            ));
        }
        if self.scenario.is_empty() {
            return Err(StudyError::invalid("scenario", "\"\"", "must name a file"));
        }
        for (path, &v) in &self.overrides {
            if !valid_path(path) {
                return Err(StudyError::invalid(
                    format!("overrides.{path}"),
                    v,
                    "not a scenario path (dot-separated names and array indices)",
                ));
            }
            finite(&format!("overrides.{path}"), v)?;
        }
        if self.parameters.is_empty() {
            return Err(StudyError::invalid(
                "parameters",
                "[]",
                "needs at least one parameter",
            ));
        }
        let lhs = self.latin_hypercube.is_some();
        if !lhs {
            self.check_grid_size()?;
        }
        let mut parameters = Vec::with_capacity(self.parameters.len());
        for (i, p) in self.parameters.iter().enumerate() {
            let field = format!("parameters[{i}]");
            if !valid_path(&p.path) {
                return Err(StudyError::invalid(
                    format!("{field}.path"),
                    format!("{:?}", p.path),
                    "not a scenario path (dot-separated names and array indices)",
                ));
            }
            if parameters.iter().any(|q: &Parameter| q.path == p.path) {
                return Err(StudyError::invalid(
                    format!("{field}.path"),
                    format!("{:?}", p.path),
                    "is swept twice",
                ));
            }
            if self.overrides.contains_key(&p.path) {
                return Err(StudyError::invalid(
                    format!("{field}.path"),
                    format!("{:?}", p.path),
                    "is also a fixed override",
                ));
            }
            let given: Vec<&str> = [
                ("list", p.list.is_some()),
                ("linspace", p.linspace.is_some()),
                ("logspace", p.logspace.is_some()),
                ("range", p.range.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(n, _)| *n)
            .collect();
            if given.len() != 1 {
                return Err(StudyError::invalid(
                    field,
                    format!("{{{}}}", given.join(", ")),
                    "needs exactly one of `list`, `linspace`, `logspace`, `range`",
                ));
            }
            let values = if let Some(r) = &p.range {
                if !lhs {
                    return Err(StudyError::invalid(
                        format!("{field}.range"),
                        "{..}",
                        "a range needs a `latin_hypercube` block; a grid uses list/linspace/logspace",
                    ));
                }
                let start = finite(&format!("{field}.range.start"), r.start)?;
                let stop = finite(&format!("{field}.range.stop"), r.stop)?;
                if start >= stop {
                    return Err(StudyError::invalid(
                        format!("{field}.range.stop"),
                        stop,
                        format!("must be > start ({start})"),
                    ));
                }
                if r.log && start <= 0.0 {
                    return Err(StudyError::invalid(
                        format!("{field}.range.start"),
                        start,
                        "must be > 0 for a log range",
                    ));
                }
                Values::Range {
                    start,
                    stop,
                    log: r.log,
                }
            } else {
                if lhs {
                    return Err(StudyError::invalid(
                        field,
                        given[0],
                        "a latin_hypercube study samples ranges: use `range`",
                    ));
                }
                let v = if let Some(l) = &p.list {
                    if l.is_empty() {
                        return Err(StudyError::invalid(
                            format!("{field}.list"),
                            "[]",
                            "needs at least one value",
                        ));
                    }
                    for (j, &x) in l.iter().enumerate() {
                        finite(&format!("{field}.list[{j}]"), x)?;
                    }
                    l.clone()
                } else if let Some(s) = &p.linspace {
                    space(&format!("{field}.linspace"), s, false)?
                } else if let Some(s) = &p.logspace {
                    space(&format!("{field}.logspace"), s, true)?
                } else {
                    unreachable!("exactly one kind was checked above")
                };
                Values::Grid(v)
            };
            parameters.push(Parameter {
                path: p.path.clone(),
                values,
            });
        }
        let design = match &self.latin_hypercube {
            Some(l) => {
                if l.samples == 0 || l.samples > MAX_CASES {
                    return Err(StudyError::invalid(
                        "latin_hypercube.samples",
                        l.samples,
                        format!("must be in 1..={MAX_CASES}"),
                    ));
                }
                Design::LatinHypercube {
                    samples: l.samples,
                    seed: l.seed,
                }
            }
            None => {
                let mut n: usize = 1;
                for p in &parameters {
                    if let Values::Grid(v) = &p.values {
                        n = n.saturating_mul(v.len());
                    }
                }
                if n > MAX_CASES {
                    return Err(StudyError::invalid(
                        "parameters",
                        format!("{n} cases"),
                        format!("a grid may hold at most {MAX_CASES} cases"),
                    ));
                }
                Design::Grid
            }
        };
        let capture = self
            .capture
            .as_ref()
            .map(|c| c.validate("capture"))
            .transpose()?;
        Ok(Study {
            name: self.name.clone(),
            description: self.description.clone(),
            scenario: self.scenario.clone(),
            engine: self.engine,
            coupling: self.coupling,
            overrides: self
                .overrides
                .iter()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
            parameters,
            design,
            capture,
            case_timeout: self
                .case_timeout
                .map(|t| case_timeout("case_timeout", t))
                .transpose()?,
        })
    }
}

#[cfg(test)]
mod tests;
