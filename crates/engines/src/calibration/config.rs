//! The calibration file (`assets/calibration.json`): the objective's targets and tolerances, the
//! penalties, the free parameters with their bounds, and the search settings. Read through
//! `serde_path_to_error`, so a bad field is named; [`CalibrationFile::parameters`] checks the
//! parameters.

use serde::{Deserialize, Serialize};

/// A number with its unit and why it has this value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quantity {
    pub value: f64,
    pub unit: String,
    pub source: String,
}

/// Which number of a run's summary a target compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OursKind {
    /// First touch of the left v-guide, s.
    LeftFirstContact,
    /// First touch of the right v-guide, s.
    RightFirstContact,
    /// End of the last contact, s.
    ContactEnd,
    /// Satellite CoM velocity along world X at the end of the run, m/s.
    FinalXVelocity,
    /// Spin (roll) rate at the start minus at the end of the run, deg/s.
    SpinDown,
    /// Satellite body-frame rate about y at the end of the last contact, deg/s.
    ImpartedYaw,
    /// Satellite body-frame rate about z at the end of the last contact, deg/s.
    ImpartedPitch,
}

/// One target: a `published.json` quantity (minus another, for a difference) and its tolerance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTarget {
    pub quantity: String,
    /// Name in the reports (absent: `quantity`).
    #[serde(default)]
    pub label: Option<String>,
    #[serde(default)]
    pub minus: Option<String>,
    pub ours: OursKind,
    pub sigma: Quantity,
}

/// The penalties' settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPenalties {
    pub reach_scale: Quantity,
    /// The `published.json` quantity that is the hand-force limit.
    pub force_limit_quantity: String,
    pub force_scale: Quantity,
    pub settle_time: Quantity,
    pub extra_interval_weight: Quantity,
}

/// How a parameter is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Uniform in the value.
    Linear,
    /// Uniform in the logarithm of the value (bounds > 0).
    Log,
    /// Only the values `start` and `stop` (e.g. a sign, -1 or +1): sampled as two halves of the
    /// hypercube's range, held fixed by the polish.
    Choice,
}

/// One free parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParameter {
    /// Short name (the `--free` option names an optional one).
    pub name: String,
    /// Scenario path it sets (as `--set` reads it).
    pub path: String,
    pub start: f64,
    pub stop: f64,
    pub scale: Scale,
    pub unit: String,
    /// Free only when asked for (`sandbox calibrate --free NAME`).
    #[serde(default)]
    pub optional: bool,
    pub source: String,
}

/// Search settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSearch {
    /// Default total number of simulated cases (`--budget`).
    pub budget: usize,
    /// Share of the budget left after the Jacobian that goes to the local polish.
    pub polish_share: f64,
    /// Number of best hypercube points the polish starts from (in parallel).
    pub polish_starts: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Initial simplex size and the central-difference step of the Jacobian, as fractions of each
    /// parameter's (log-)range.
    pub simplex_step: f64,
    pub jacobian_step: f64,
    /// The polish stops when the simplex's misfits differ by less than this.
    pub misfit_tolerance: f64,
    pub source: String,
}

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    pub format: String,
    pub description: String,
    pub targets: Vec<RawTarget>,
    pub penalties: RawPenalties,
    pub parameters: Vec<RawParameter>,
    pub search: RawSearch,
}

/// The format tag this reader understands.
pub const FORMAT: &str = "eva-sandbox calibration 1";

/// Largest budget accepted: far beyond a run of minutes, small enough to catch a typo.
pub const MAX_BUDGET: usize = 100_000;

/// Why the calibration file is not usable.
#[derive(Debug, thiserror::Error)]
#[error("{origin}: `{field}`: {problem}")]
pub struct ConfigError {
    pub origin: String,
    pub field: String,
    pub problem: String,
}

/// A checked free parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    pub name: String,
    pub path: String,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    pub unit: String,
}

impl Parameter {
    /// The value at `u` in [0, 1] of the (log-)range; a choice takes `lo` below 1/2, else `hi`.
    pub fn value_at(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match self.scale {
            Scale::Linear => self.lo + u * (self.hi - self.lo),
            Scale::Log => (self.lo.ln() + u * (self.hi.ln() - self.lo.ln())).exp(),
            Scale::Choice => {
                if u < 0.5 {
                    self.lo
                } else {
                    self.hi
                }
            }
        }
    }

    /// The inverse of [`Parameter::value_at`] (a choice: 0.25 for `lo`, 0.75 for `hi`).
    pub fn unit_of(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
            Scale::Log => (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln()),
            Scale::Choice => {
                if v == self.lo {
                    0.25
                } else {
                    0.75
                }
            }
        }
    }
}

impl CalibrationFile {
    /// Parses the file; `origin` names it in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let file: CalibrationFile =
            serde_path_to_error::deserialize(de).map_err(|e| ConfigError {
                origin: origin.into(),
                field: e.path().to_string(),
                problem: e.inner().to_string(),
            })?;
        let err = |field: &str, problem: String| ConfigError {
            origin: origin.into(),
            field: field.into(),
            problem,
        };
        if file.format != FORMAT {
            return Err(err(
                "format",
                format!("is `{}`, expected `{FORMAT}`", file.format),
            ));
        }
        let s = &file.search;
        if s.budget == 0 || s.budget > MAX_BUDGET {
            return Err(err(
                "search.budget",
                format!("is {}: must be 1..={MAX_BUDGET}", s.budget),
            ));
        }
        for (field, v) in [
            ("search.polish_share", s.polish_share),
            ("search.simplex_step", s.simplex_step),
            ("search.jacobian_step", s.jacobian_step),
        ] {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return Err(err(field, format!("is {v}: must be in (0, 1)")));
            }
        }
        if !(s.misfit_tolerance.is_finite() && s.misfit_tolerance >= 0.0) {
            return Err(err(
                "search.misfit_tolerance",
                format!("is {}: must be finite and >= 0", s.misfit_tolerance),
            ));
        }
        if s.polish_starts == 0 || s.polish_starts > 64 {
            return Err(err(
                "search.polish_starts",
                format!("is {}: must be 1..=64", s.polish_starts),
            ));
        }
        Ok(file)
    }

    /// The free parameters: every non-optional one and the optional ones named in `free`.
    pub fn parameters(&self, origin: &str, free: &[String]) -> Result<Vec<Parameter>, ConfigError> {
        for name in free {
            if !self
                .parameters
                .iter()
                .any(|p| &p.name == name && p.optional)
            {
                let optional: Vec<&str> = self
                    .parameters
                    .iter()
                    .filter(|p| p.optional)
                    .map(|p| p.name.as_str())
                    .collect();
                return Err(ConfigError {
                    origin: origin.into(),
                    field: "parameters".into(),
                    problem: format!(
                        "`--free {name}`: not an optional parameter (optional: {})",
                        optional.join(", ")
                    ),
                });
            }
        }
        let mut out = Vec::new();
        for (i, p) in self.parameters.iter().enumerate() {
            let field = |f: &str| format!("parameters[{i}].{f}");
            let err = |f: &str, problem: String| ConfigError {
                origin: origin.into(),
                field: field(f),
                problem,
            };
            if !(p.start.is_finite() && p.stop.is_finite() && p.start < p.stop) {
                return Err(err(
                    "start",
                    format!("[{}, {}] must be finite with start < stop", p.start, p.stop),
                ));
            }
            if p.scale == Scale::Log && p.start <= 0.0 {
                return Err(err(
                    "start",
                    format!("is {}: a log range needs > 0", p.start),
                ));
            }
            if out.iter().any(|q: &Parameter| q.path == p.path) {
                return Err(err("path", format!("`{}` is listed twice", p.path)));
            }
            if p.optional && !free.contains(&p.name) {
                continue;
            }
            out.push(Parameter {
                name: p.name.clone(),
                path: p.path.clone(),
                lo: p.start,
                hi: p.stop,
                scale: p.scale,
                unit: p.unit.clone(),
            });
        }
        if out.is_empty() {
            return Err(ConfigError {
                origin: origin.into(),
                field: "parameters".into(),
                problem: "no free parameter".into(),
            });
        }
        Ok(out)
    }
}
