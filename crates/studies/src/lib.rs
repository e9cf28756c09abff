//! Design studies for the STS-49 capture: parameter sweeps (grids and seeded Latin hypercubes),
//! the capture criterion, resumable and shardable result files, tables and sensitivities.
//!
//! The crate knows nothing of any engine and depends on none: a case runner is any
//! `Fn(&CaseSpec) -> Result<CaseOutcome, String> + Sync` ([`sweep::Runner`]), and the `engines`
//! crate provides the one that runs the real engines (the `sandbox` binary wires it in). Cases
//! run in parallel on the current rayon pool; each finished case becomes one line of
//! `results.jsonl` ([`case::CaseRecord`]).
//!
//! # Conventions
//! - Parameters are addressed by scenario path (`contact.k_normal`, `astronaut.joints[3].k`) and
//!   carry the scenario's SI units. Outputs are SI except rates and angles, which are in degrees at
//!   this output edge and say so in their names (`spin_down_deg_per_s`, `angle_missing_deg`).
//! - A case id is the case's index in [`study::Study::cases`], a pure function of the study file;
//!   grids vary the last parameter fastest.
//! - Randomness comes only from [`prng`] (xoshiro256** seeded by splitmix64, written out here).
//! - Determinism: a case's record depends only on the case and the runner, never on thread count
//!   or scheduling; finalised files ([`results::to_jsonl`]) are sorted by case id.
//!
//! # What this crate does not do
//! It does not simulate: engines do, and [`trajectory`] only samples their recorded runs into
//! rows. It does not touch the filesystem or the terminal (the binary does: it passes text and
//! `impl Write`), or draw plots (the binary does, with plotters).

pub mod capture;
pub mod case;
pub mod error;
pub mod prng;
pub mod recommend;
pub mod reduce;
pub mod results;
pub mod sensitivity;
pub mod shard;
pub mod study;
pub mod sweep;
pub mod table;
pub mod trajectory;

pub use capture::{CaptureOutcome, CaptureParams, SeatSample};
pub use case::{CaseOutcome, CaseRecord, CaseSpec, CaseSummary};
pub use error::{ResultsError, StudyError};
pub use shard::Shard;
pub use study::Study;
pub use sweep::{run_cases, Runner, SweepStats};
