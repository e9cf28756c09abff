//! The recorded trajectory both engines produce and the inverse-dynamics pass and reports consume,
//! with a CSV form that round-trips bit for bit.
//!
//! # CSV columns, in order (SI: m, m/s, rad, rad/s, rad/s^2, N)
//! 1. `t`
//! 2. For `bar` then `sat` (13 each): `{b}.x {b}.y {b}.z` CoM position (world), `{b}.qw {b}.qx
//!    {b}.qy {b}.qz` orientation quaternion body -> world, `{b}.vx {b}.vy {b}.vz` CoM velocity
//!    (world), `{b}.wx {b}.wy {b}.wz` angular velocity (world).
//! 3. For `left` then `right` v-guide (12 each): `{s}.contact` (0/1), `{s}.d_n`, `{s}.d_r`,
//!    `{s}.f_n`, `{s}.f_r`, `{s}.f_t` (see [`crate::contact`]), `{s}.fx {s}.fy {s}.fz` force of the
//!    satellite on the bar (world), `{s}.px {s}.py {s}.pz` its application point (world).
//! 4. Hands (16): `hand.e`, `hand.e_dot`, `hand.f_n` (eq. 4), `hand.push_x/y/z` (commanded push),
//!    `hand.left_x/y/z`, `hand.right_x/y/z` (commanded tangential forces, eq. 5),
//!    `hand.received_x/y/z` (total force the bar actually receives from the astronaut: the
//!    commanded total in the kinematic coupling, the constraint force in the dynamic one).
//! 5. Joints: `q.{dof}` for each of the 31 dof (names `l_ankle.roll` ... `r_wrist.pitch`, in the
//!    scenario's coordinate order), then `qd.{dof}`, then `qdd.{dof}`.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so `read_csv(write_csv(x)) == x`
//! bit for bit. Records are written and read by the `csv` crate: a field holding a comma, a quote or
//! a line break (a coordinate name, say) is quoted; blank lines are skipped, and reader errors name
//! the physical line and the column.

use crate::body::BodyState;
use crate::contact::ContactForce;
use crate::hand::HandForces;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::fmt::Write as _;
use std::io::Write;
use thiserror::Error;

/// One v-guide's contact state as recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSample {
    /// d_n > 0.
    pub in_contact: bool,
    /// Penetration, m.
    pub d_n: f64,
    /// Radial deviation, m.
    pub d_r: f64,
    /// Normal force, N.
    pub f_n: f64,
    /// Radial force along r, N.
    pub f_r: f64,
    /// Friction along t, N.
    pub f_t: f64,
    /// Force on the bar, world, N.
    pub force: Vector3<f64>,
    /// Application point, world, m.
    pub point: Vector3<f64>,
}

impl From<&ContactForce> for ContactSample {
    fn from(c: &ContactForce) -> Self {
        ContactSample {
            in_contact: c.in_contact,
            d_n: c.d_n,
            d_r: c.d_r,
            f_n: c.f_n,
            f_r: c.f_r,
            f_t: c.f_t,
            force: c.force,
            point: c.point,
        }
    }
}

/// The hands' forces as recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandSample {
    /// Arm extension, m.
    pub e: f64,
    /// Its rate, m/s.
    pub e_dot: f64,
    /// F_Hn, N.
    pub f_n: f64,
    /// Commanded push, world, N.
    pub push: Vector3<f64>,
    /// Commanded tangential force of the left hand, world, N.
    pub left: Vector3<f64>,
    /// Commanded tangential force of the right hand, world, N.
    pub right: Vector3<f64>,
    /// Total force the bar receives from the astronaut, world, N.
    pub received: Vector3<f64>,
}

impl HandSample {
    /// The record of commanded hand forces that the bar receives in full (kinematic coupling).
    pub fn commanded(h: &HandForces) -> Self {
        use scenario::Side;
        HandSample {
            e: h.e,
            e_dot: h.e_dot,
            f_n: h.f_normal,
            push: h.push,
            left: h.tangential(Side::Left),
            right: h.tangential(Side::Right),
            received: h.total_force(),
        }
    }
}

/// One output instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Capture bar.
    pub bar: BodyState,
    /// Satellite.
    pub satellite: BodyState,
    /// Left and right v-guide.
    pub contact: [ContactSample; 2],
    /// Hands.
    pub hand: HandSample,
    /// Joint angles, rad (coordinate order).
    pub q: Vec<f64>,
    /// Joint rates, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations, rad/s^2.
    pub qdd: Vec<f64>,
}

/// A recorded run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Coordinate names (`l_ankle.roll`, ...), the order of `q`, `qd`, `qdd`.
    pub dof_names: Vec<String>,
    /// Samples in time order.
    pub samples: Vec<Sample>,
}

/// Why a trajectory CSV was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// The header does not have the documented columns.
    #[error("trajectory csv header: column {column}: expected `{expected}`, found `{found}`")]
    Header {
        /// 1-based column.
        column: usize,
        /// The documented name.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// A data row is malformed.
    #[error("trajectory csv line {line}, column `{column}`: {problem}")]
    Row {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// The text is empty.
    #[error("trajectory csv: empty input (no header)")]
    Empty,
    /// A sample's vectors do not match `dof_names` (when writing).
    #[error(
        "trajectory sample {index} (t = {t}): expected {expected} joint values, found {found}"
    )]
    Length {
        /// Sample index.
        index: usize,
        /// Its time.
        t: f64,
        /// `dof_names.len()`.
        expected: usize,
        /// The offending length.
        found: usize,
    },
}

/// Error of [`Trajectory::write_csv`].
#[derive(Debug, Error)]
pub enum WriteError {
    /// The trajectory is inconsistent.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// The writer failed.
    #[error("writing the trajectory csv: {0}")]
    Io(#[from] std::io::Error),
}

/// The records of a CSV text with the 1-based line each starts on; fields are trimmed and blank
/// lines skipped.
fn records(
    text: &str,
) -> impl Iterator<Item = Result<(usize, csv::StringRecord), TrajectoryError>> + '_ {
    csv_records(text, false).map(|r| {
        r.map_err(|(line, problem)| TrajectoryError::Row {
            line,
            column: String::new(),
            problem,
        })
    })
}

/// The records of a CSV text (ours: the trajectory here, motion files in `inverse-dynamics`) with
/// the 1-based line each starts on: fields trimmed, blank lines skipped and, with `comments`, lines
/// whose first field starts with `#`. An unreadable record gives its line and the reader's message.
pub fn csv_records(
    text: &str,
    comments: bool,
) -> impl Iterator<Item = Result<(usize, csv::StringRecord), (usize, String)>> + '_ {
    // Physical line numbers from byte offsets: the csv crate's own count runs ahead of blank lines.
    let mut lines = LineCounter {
        text,
        offset: 0,
        line: 1,
    };
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes())
        .into_records()
        .filter_map(move |r| match r {
            Ok(rec) if rec.len() == 1 && rec[0].is_empty() => None,
            Ok(rec) if comments && rec.get(0).is_some_and(|c| c.starts_with('#')) => None,
            Ok(rec) => Some(Ok((lines.line_of(rec.position()), rec))),
            Err(e) => Some(Err((lines.line_of(e.position()), e.to_string()))),
        })
}

/// The 1-based line of increasing byte offsets into `text`, counted incrementally.
struct LineCounter<'a> {
    text: &'a str,
    offset: usize,
    line: usize,
}

impl LineCounter<'_> {
    fn line_of(&mut self, pos: Option<&csv::Position>) -> usize {
        let Some(byte) = pos.map(|p| p.byte() as usize) else {
            return self.line;
        };
        // A record's position is where the previous one ended: step over the blank lines between.
        let bytes = self.text.as_bytes();
        let mut byte = byte.min(bytes.len());
        while byte < bytes.len() && matches!(bytes[byte], b'\n' | b'\r') {
            byte += 1;
        }
        if byte > self.offset {
            let seen = &bytes[self.offset..byte];
            self.line += seen.iter().filter(|&&b| b == b'\n').count();
            self.offset = byte;
        }
        self.line
    }
}

/// Quaternion norm tolerance when reading: the writer stores unit quaternions exactly, so only a
/// hand-edited file can miss it.
const TOL_QUAT_NORM: f64 = 1e-9;

const BODY_FIELDS: [&str; 13] = [
    "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz",
];
const CONTACT_FIELDS: [&str; 12] = [
    "contact", "d_n", "d_r", "f_n", "f_r", "f_t", "fx", "fy", "fz", "px", "py", "pz",
];
const HAND_FIELDS: [&str; 15] = [
    "e",
    "e_dot",
    "f_n",
    "push_x",
    "push_y",
    "push_z",
    "left_x",
    "left_y",
    "left_z",
    "right_x",
    "right_y",
    "right_z",
    "received_x",
    "received_y",
    "received_z",
];

/// Number of columns before the joint columns.
const N_FIXED: usize = 1 + 2 * 13 + 2 * 12 + 15;

fn fixed_header() -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for b in ["bar", "sat"] {
        h.extend(BODY_FIELDS.iter().map(|f| format!("{b}.{f}")));
    }
    for s in ["left", "right"] {
        h.extend(CONTACT_FIELDS.iter().map(|f| format!("{s}.{f}")));
    }
    h.extend(HAND_FIELDS.iter().map(|f| format!("hand.{f}")));
    debug_assert_eq!(h.len(), N_FIXED);
    h
}

impl Trajectory {
    /// The CSV header for this trajectory's coordinates.
    pub fn header(&self) -> Vec<String> {
        let mut h = fixed_header();
        for prefix in ["q", "qd", "qdd"] {
            h.extend(self.dof_names.iter().map(|d| format!("{prefix}.{d}")));
        }
        h
    }

    /// Writes the CSV (header line, then one line per sample).
    pub fn write_csv(&self, out: impl Write) -> Result<(), WriteError> {
        let n = self.dof_names.len();
        for (index, s) in self.samples.iter().enumerate() {
            for v in [&s.q, &s.qd, &s.qdd] {
                if v.len() != n {
                    return Err(TrajectoryError::Length {
                        index,
                        t: s.t,
                        expected: n,
                        found: v.len(),
                    }
                    .into());
                }
            }
        }
        let mut csv = csv::WriterBuilder::new().from_writer(out);
        csv.write_record(self.header())
            .map_err(std::io::Error::from)?;
        let mut row: Vec<f64> = Vec::with_capacity(N_FIXED + 3 * n);
        let mut field = String::new();
        for s in &self.samples {
            row.clear();
            row.push(s.t);
            for b in [&s.bar, &s.satellite] {
                row.extend(b.position.iter());
                let q = b.orientation.quaternion();
                row.extend([q.w, q.i, q.j, q.k]);
                row.extend(b.velocity.iter());
                row.extend(b.omega.iter());
            }
            for c in &s.contact {
                row.push(if c.in_contact { 1.0 } else { 0.0 });
                row.extend([c.d_n, c.d_r, c.f_n, c.f_r, c.f_t]);
                row.extend(c.force.iter());
                row.extend(c.point.iter());
            }
            let h = &s.hand;
            row.extend([h.e, h.e_dot, h.f_n]);
            for v in [&h.push, &h.left, &h.right, &h.received] {
                row.extend(v.iter());
            }
            row.extend(s.q.iter());
            row.extend(s.qd.iter());
            row.extend(s.qdd.iter());
            for x in &row {
                field.clear();
                // Display of f64 is the shortest text that parses back to the same bits.
                write!(field, "{x}").expect("formatting into a String cannot fail");
                csv.write_field(&field).map_err(std::io::Error::from)?;
            }
            csv.write_record(None::<&[u8]>)
                .map_err(std::io::Error::from)?;
        }
        csv.flush()?;
        Ok(())
    }

    /// Reads a CSV written by [`Trajectory::write_csv`] (the coordinate names come from the
    /// `q.*` columns).
    pub fn read_csv(text: &str) -> Result<Trajectory, TrajectoryError> {
        let mut records = records(text);
        let (_, header) = records.next().ok_or(TrajectoryError::Empty)??;
        let header: Vec<&str> = header.iter().collect();
        let fixed = fixed_header();
        for (k, expected) in fixed.iter().enumerate() {
            let found = header.get(k).copied().unwrap_or("");
            if found != expected {
                return Err(TrajectoryError::Header {
                    column: k + 1,
                    expected: expected.clone(),
                    found: found.to_string(),
                });
            }
        }
        let rest = &header[N_FIXED..];
        let dof_names: Vec<String> = rest
            .iter()
            .take_while(|c| c.starts_with("q.") && !c.starts_with("qd"))
            .map(|c| c["q.".len()..].to_string())
            .collect();
        let n = dof_names.len();
        let traj_header = Trajectory {
            dof_names: dof_names.clone(),
            samples: Vec::new(),
        }
        .header();
        for (k, expected) in traj_header.iter().enumerate().skip(N_FIXED) {
            let found = header.get(k).copied().unwrap_or("");
            if found != expected {
                return Err(TrajectoryError::Header {
                    column: k + 1,
                    expected: expected.clone(),
                    found: found.to_string(),
                });
            }
        }
        if header.len() != traj_header.len() {
            return Err(TrajectoryError::Header {
                column: traj_header.len() + 1,
                expected: "(end of line)".to_string(),
                found: header[traj_header.len()].to_string(),
            });
        }

        let mut samples = Vec::new();
        for record in records {
            let (line_no, fields) = record?;
            if fields.len() != traj_header.len() {
                return Err(TrajectoryError::Row {
                    line: line_no,
                    column: traj_header
                        .get(fields.len().min(traj_header.len() - 1))
                        .cloned()
                        .unwrap_or_default(),
                    problem: format!(
                        "expected {} fields, found {}",
                        traj_header.len(),
                        fields.len()
                    ),
                });
            }
            let mut vals = Vec::with_capacity(fields.len());
            for (k, f) in fields.iter().enumerate() {
                let v: f64 = f.parse().map_err(|_| TrajectoryError::Row {
                    line: line_no,
                    column: traj_header[k].clone(),
                    problem: format!("`{f}` is not a number"),
                })?;
                vals.push(v);
            }
            let mut it = vals.iter().copied();
            let mut next = || it.next().expect("row length checked");
            let t = next();
            let mut body = |name: &str| -> Result<BodyState, TrajectoryError> {
                let position = Vector3::new(next(), next(), next());
                let q = Quaternion::new(next(), next(), next(), next());
                if (q.norm() - 1.0).abs() > TOL_QUAT_NORM {
                    return Err(TrajectoryError::Row {
                        line: line_no,
                        column: format!("{name}.qw"),
                        problem: format!("quaternion norm {} is not 1", q.norm()),
                    });
                }
                Ok(BodyState {
                    position,
                    orientation: UnitQuaternion::new_unchecked(q),
                    velocity: Vector3::new(next(), next(), next()),
                    omega: Vector3::new(next(), next(), next()),
                })
            };
            let bar = body("bar")?;
            let satellite = body("sat")?;
            let mut contact_sample = |name: &str| -> Result<ContactSample, TrajectoryError> {
                let flag = next();
                let in_contact = match flag {
                    0.0 => false,
                    1.0 => true,
                    other => {
                        return Err(TrajectoryError::Row {
                            line: line_no,
                            column: format!("{name}.contact"),
                            problem: format!("`{other}` is not 0 or 1"),
                        })
                    }
                };
                Ok(ContactSample {
                    in_contact,
                    d_n: next(),
                    d_r: next(),
                    f_n: next(),
                    f_r: next(),
                    f_t: next(),
                    force: Vector3::new(next(), next(), next()),
                    point: Vector3::new(next(), next(), next()),
                })
            };
            let contact = [contact_sample("left")?, contact_sample("right")?];
            let hand = HandSample {
                e: next(),
                e_dot: next(),
                f_n: next(),
                push: Vector3::new(next(), next(), next()),
                left: Vector3::new(next(), next(), next()),
                right: Vector3::new(next(), next(), next()),
                received: Vector3::new(next(), next(), next()),
            };
            let q: Vec<f64> = (0..n).map(|_| next()).collect();
            let qd: Vec<f64> = (0..n).map(|_| next()).collect();
            let qdd: Vec<f64> = (0..n).map(|_| next()).collect();
            samples.push(Sample {
                t,
                bar,
                satellite,
                contact,
                hand,
                q,
                qd,
                qdd,
            });
        }
        Ok(Trajectory { dof_names, samples })
    }
}
