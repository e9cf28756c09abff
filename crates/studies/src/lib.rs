#![doc = include_str!("../README.md")]

pub mod capture;
pub mod case;
pub mod error;
pub mod fingerprint;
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
