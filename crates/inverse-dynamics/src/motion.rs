//! Motion input of the inverse-dynamics pass: joint angles over time (from a recorded [`Trajectory`] or
//! a motion CSV), their rates and accelerations, and the palm loads.
//!
//! # Motion CSV
//! Header `t,<dof>,...` with the 31 coordinate names in the scenario's order (`l_ankle.roll`, ...,
//! `r_wrist.pitch`), angles in degrees as the paper reports them; optionally followed by the 31
//! `qd.<dof>` columns (deg/s) and then the 31 `qdd.<dof>` columns (deg/s^2). Missing rates are
//! differentiated from the angles, missing accelerations from the rates, by [`differentiate`] (uniform
//! time step required). Lines that are empty or start with `#` are skipped (they still count in the
//! line numbers of errors); fields may be quoted. A motion CSV carries no palm loads.

use nalgebra::{DVector, Vector3};
use task_physics::trajectory::Trajectory;
use thiserror::Error;

/// Why a motion was rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MotionError {
    /// Header column mismatch.
    #[error("motion csv header: column {column}: expected `{expected}`, found `{found}`")]
    Header {
        /// 1-based column.
        column: usize,
        /// Documented name.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// Wrong number of header columns.
    #[error("motion csv header: {found} columns; expected 1 + 31 (angles), optionally + 31 (qd.*) and + 31 (qdd.*)")]
    ColumnCount {
        /// Number of columns found.
        found: usize,
    },
    /// A bad data cell.
    #[error("motion csv line {line}, column `{column}`: {problem}")]
    Cell {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// Too few samples, or a bad time axis.
    #[error("motion: {0}")]
    Time(String),
    /// A trajectory CSV that does not parse.
    #[error(transparent)]
    Trajectory(#[from] task_physics::trajectory::TrajectoryError),
    /// A trajectory CSV cell that parses but is NaN, infinite or out of its domain.
    #[error("trajectory csv line {line}, column `{column}`: {problem}")]
    TrajectoryCell {
        /// 1-based line.
        line: usize,
        /// Column name (`q.l_ankle.roll`, `hand.push.x`, ...).
        column: String,
        /// What is wrong.
        problem: String,
    },
}

/// A motion: per sample, time, anatomical angles (rad), rates (rad/s), accelerations (rad/s^2) and,
/// when known, the loads on the palms.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Joint angles, rad, scenario coordinate order.
    pub angles: Vec<DVector<f64>>,
    /// Joint rates, rad/s.
    pub rates: Vec<DVector<f64>>,
    /// Joint accelerations, rad/s^2.
    pub accels: Vec<DVector<f64>>,
    /// Force of the bar on the left and right palm (world, N), per sample; `None` = no loads.
    pub palm_loads: Option<Vec<[Vector3<f64>; 2]>>,
}

/// Relative tolerance on the uniformity of the time step (CSV times carry ~15 digits).
const TOL_UNIFORM_STEP: f64 = 1e-6;

/// First and second time derivatives, one vector per sample.
pub type Derivatives = (Vec<DVector<f64>>, Vec<DVector<f64>>);

/// First and second time derivatives of a uniformly sampled signal by 4th-order finite differences:
/// 5-point central stencils inside, 5-point one-sided stencils at the two first and two last samples.
/// `x[k]` is the signal at sample `k` (one vector per sample). Needs at least 5 samples.
pub fn differentiate(t: &[f64], x: &[DVector<f64>]) -> Result<Derivatives, MotionError> {
    let n = t.len();
    if n < 5 || x.len() != n {
        return Err(MotionError::Time(format!(
            "{n} samples: differentiation needs at least 5"
        )));
    }
    let h = (t[n - 1] - t[0]) / (n - 1) as f64;
    if h.is_nan() || h <= 0.0 {
        return Err(MotionError::Time("times must increase".into()));
    }
    for k in 1..n {
        let d = t[k] - t[k - 1];
        if (d - h).abs() > TOL_UNIFORM_STEP * h {
            return Err(MotionError::Time(format!(
                "non-uniform time step at t = {} s ({} s, mean {} s); differentiation needs a uniform step",
                t[k], d, h
            )));
        }
    }
    let d1 = |c: [f64; 5], s: usize| -> DVector<f64> {
        (&x[s] * c[0] + &x[s + 1] * c[1] + &x[s + 2] * c[2] + &x[s + 3] * c[3] + &x[s + 4] * c[4])
            / (12.0 * h)
    };
    let d2 = |c: [f64; 5], s: usize| -> DVector<f64> {
        (&x[s] * c[0] + &x[s + 1] * c[1] + &x[s + 2] * c[2] + &x[s + 3] * c[3] + &x[s + 4] * c[4])
            / (12.0 * h * h)
    };
    let mut xd = Vec::with_capacity(n);
    let mut xdd = Vec::with_capacity(n);
    for k in 0..n {
        // Stencils (Fornberg 1988) over samples s..s+5, evaluated at offset k - s.
        let (first, second) = match k {
            0 => (
                d1([-25.0, 48.0, -36.0, 16.0, -3.0], 0),
                d2([35.0, -104.0, 114.0, -56.0, 11.0], 0),
            ),
            1 => (
                d1([-3.0, -10.0, 18.0, -6.0, 1.0], 0),
                d2([11.0, -20.0, 6.0, 4.0, -1.0], 0),
            ),
            _ if k == n - 2 => (
                d1([-1.0, 6.0, -18.0, 10.0, 3.0], n - 5),
                d2([-1.0, 4.0, 6.0, -20.0, 11.0], n - 5),
            ),
            _ if k == n - 1 => (
                d1([3.0, -16.0, 36.0, -48.0, 25.0], n - 5),
                d2([11.0, -56.0, 114.0, -104.0, 35.0], n - 5),
            ),
            _ => (
                d1([1.0, -8.0, 0.0, 8.0, -1.0], k - 2),
                d2([-1.0, 16.0, -30.0, 16.0, -1.0], k - 2),
            ),
        };
        xd.push(first);
        xdd.push(second);
    }
    Ok((xd, xdd))
}

/// The records of a motion CSV with the 1-based line each starts on: fields trimmed, blank lines
/// and lines starting with `#` (after any indentation) skipped.
fn records(
    text: &str,
) -> impl Iterator<Item = Result<(usize, csv::StringRecord), MotionError>> + '_ {
    task_physics::trajectory::csv_records(text, true).map(|r| {
        r.map_err(|(line, problem)| MotionError::Cell {
            line,
            column: String::new(),
            problem,
        })
    })
}

/// Largest |joint angle| a motion CSV may hold, deg (two full turns: beyond it the value is not
/// a posture but a typo or an overflow).
pub const MAX_ANGLE_DEG: f64 = 720.0;
/// Largest |joint rate| a motion CSV may hold, deg/s.
pub const MAX_RATE_DEG_S: f64 = 1e6;
/// Largest |joint acceleration| a motion CSV may hold, deg/s^2.
pub const MAX_ACCEL_DEG_S2: f64 = 1e9;
/// Largest |hand force component| a trajectory CSV may hold, N (the STS-49 push is about 30 N;
/// beyond this the value is an overflow, not a push).
pub const MAX_HAND_FORCE_N: f64 = 1e7;

/// A cell as echoed in an error: at most 40 characters.
fn cut(c: &str) -> String {
    if c.chars().count() <= 40 {
        c.to_string()
    } else {
        format!(
            "{}... ({} characters)",
            c.chars().take(40).collect::<String>(),
            c.len()
        )
    }
}

/// Parse a motion CSV (see the module docs). `dof_names` are the 31 coordinate names.
pub fn parse_motion_csv(text: &str, dof_names: &[String]) -> Result<Motion, MotionError> {
    let mut records = records(text);
    let (_, header) = records
        .next()
        .ok_or_else(|| MotionError::Time("empty motion csv".into()))??;
    let cols: Vec<&str> = header.iter().collect();
    let n = dof_names.len();
    let has_qd = cols.len() > 2 * n;
    let has_qdd = cols.len() == 1 + 3 * n;
    if !(cols.len() == 1 + n || cols.len() == 1 + 2 * n || has_qdd) {
        return Err(MotionError::ColumnCount { found: cols.len() });
    }
    let mut expected = vec!["t".to_string()];
    expected.extend(dof_names.iter().cloned());
    if has_qd {
        expected.extend(dof_names.iter().map(|d| format!("qd.{d}")));
    }
    if has_qdd {
        expected.extend(dof_names.iter().map(|d| format!("qdd.{d}")));
    }
    for (k, (c, e)) in cols.iter().zip(&expected).enumerate() {
        if c != e {
            return Err(MotionError::Header {
                column: k + 1,
                expected: e.clone(),
                found: c.to_string(),
            });
        }
    }
    let deg = std::f64::consts::PI / 180.0;
    let mut t = Vec::new();
    let (mut q, mut qd, mut qdd) = (Vec::new(), Vec::new(), Vec::new());
    for record in records {
        let (line, cells) = record?;
        if cells.len() != cols.len() {
            return Err(MotionError::Cell {
                line,
                column: expected[cells.len().min(cols.len() - 1)].clone(),
                problem: format!("{} cells, header has {}", cells.len(), cols.len()),
            });
        }
        let mut row = Vec::with_capacity(cells.len());
        for (k, c) in cells.iter().enumerate() {
            let shown = cut(c);
            let v: f64 = c.parse().map_err(|_| MotionError::Cell {
                line,
                column: expected[k].clone(),
                problem: format!("`{shown}` is not a number"),
            })?;
            if !v.is_finite() {
                return Err(MotionError::Cell {
                    line,
                    column: expected[k].clone(),
                    problem: format!("`{shown}` is not finite"),
                });
            }
            // Column 0 is time; then angles, rates, accelerations (31 each).
            let (limit, unit) = match k {
                0 => (f64::INFINITY, "s"),
                k if k <= n => (MAX_ANGLE_DEG, "deg"),
                k if k <= 2 * n => (MAX_RATE_DEG_S, "deg/s"),
                _ => (MAX_ACCEL_DEG_S2, "deg/s^2"),
            };
            if v.abs() > limit {
                return Err(MotionError::Cell {
                    line,
                    column: expected[k].clone(),
                    problem: format!("{v:e} {unit} is outside +-{limit:e} {unit}"),
                });
            }
            row.push(v);
        }
        if let Some(&prev) = t.last() {
            if row[0] <= prev {
                return Err(MotionError::Cell {
                    line,
                    column: "t".into(),
                    problem: format!("time {} s does not increase (previous {} s)", row[0], prev),
                });
            }
        }
        t.push(row[0]);
        q.push(DVector::from_iterator(
            n,
            row[1..1 + n].iter().map(|x| x * deg),
        ));
        if has_qd {
            qd.push(DVector::from_iterator(
                n,
                row[1 + n..1 + 2 * n].iter().map(|x| x * deg),
            ));
        }
        if has_qdd {
            qdd.push(DVector::from_iterator(
                n,
                row[1 + 2 * n..].iter().map(|x| x * deg),
            ));
        }
    }
    if !has_qd {
        qd = differentiate(&t, &q)?.0;
    }
    if !has_qdd {
        qdd = differentiate(&t, &qd)?.0;
    }
    Ok(Motion {
        t,
        angles: q,
        rates: qd,
        accels: qdd,
        palm_loads: None,
    })
}

/// The motion and palm loads of a recorded trajectory: its joint angles, rates and accelerations (rad),
/// and the loads `-(push / 2 + tangential)` of the bar on each palm (commanded hand forces, eqs. 4-5).
pub fn motion_from_trajectory(traj: &Trajectory) -> Motion {
    let n = traj.dof_names.len();
    let mut m = Motion {
        t: Vec::new(),
        angles: Vec::new(),
        rates: Vec::new(),
        accels: Vec::new(),
        palm_loads: Some(Vec::new()),
    };
    for s in &traj.samples {
        m.t.push(s.t);
        m.angles.push(DVector::from_column_slice(&s.q[..n]));
        m.rates.push(DVector::from_column_slice(&s.qd[..n]));
        m.accels.push(DVector::from_column_slice(&s.qdd[..n]));
        let half = s.hand.push * 0.5;
        if let Some(l) = m.palm_loads.as_mut() {
            l.push([-(half + s.hand.left), -(half + s.hand.right)]);
        }
    }
    m
}

/// The motion and palm loads of a trajectory CSV written by `sandbox run` (see
/// [`motion_from_trajectory`]), with every value the pass reads checked first: the time and the
/// joint angles, rates and accelerations finite and within the motion-CSV limits
/// ([`MAX_ANGLE_DEG`], [`MAX_RATE_DEG_S`], [`MAX_ACCEL_DEG_S2`], converted to radians), the hand
/// forces finite and within [`MAX_HAND_FORCE_N`]. An error names the line and the column.
pub fn motion_from_trajectory_csv(text: &str) -> Result<Motion, MotionError> {
    let traj = Trajectory::read_csv(text)?;
    // The line of each sample: the records after the header, read as `read_csv` reads them.
    let lines: Vec<usize> = task_physics::trajectory::csv_records(text, false)
        .filter_map(Result::ok)
        .map(|(line, _)| line)
        .skip(1)
        .collect();
    let deg = std::f64::consts::PI / 180.0;
    for (k, s) in traj.samples.iter().enumerate() {
        let line = lines.get(k).copied().unwrap_or(k + 2);
        let bad = |column: String, problem: String| MotionError::TrajectoryCell {
            line,
            column,
            problem,
        };
        if !s.t.is_finite() {
            return Err(bad("t".into(), format!("{} is not finite", s.t)));
        }
        let joint_sets = [
            ("q", &s.q, MAX_ANGLE_DEG * deg, "rad"),
            ("qd", &s.qd, MAX_RATE_DEG_S * deg, "rad/s"),
            ("qdd", &s.qdd, MAX_ACCEL_DEG_S2 * deg, "rad/s^2"),
        ];
        for (prefix, values, limit, unit) in joint_sets {
            for (d, &v) in traj.dof_names.iter().zip(values.iter()) {
                if !v.is_finite() {
                    return Err(bad(format!("{prefix}.{d}"), format!("{v} is not finite")));
                }
                if v.abs() > limit {
                    return Err(bad(
                        format!("{prefix}.{d}"),
                        format!("{v:e} {unit} is outside +-{limit:e} {unit}"),
                    ));
                }
            }
        }
        let forces = [
            ("push", &s.hand.push),
            ("left", &s.hand.left),
            ("right", &s.hand.right),
        ];
        for (name, f) in forces {
            for (axis, &v) in ["x", "y", "z"].iter().zip(f.iter()) {
                let column = format!("hand.{name}_{axis}");
                if !v.is_finite() {
                    return Err(bad(column, format!("{v} is not finite")));
                }
                if v.abs() > MAX_HAND_FORCE_N {
                    return Err(bad(
                        column,
                        format!("{v:e} N is outside +-{MAX_HAND_FORCE_N:e} N"),
                    ));
                }
            }
        }
    }
    Ok(motion_from_trajectory(&traj))
}
