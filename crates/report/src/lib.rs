//! Run summary and published-results comparison for the STS-49 capture, shared by every engine.
//!
//! An engine produces a trajectory; [`Summary`] holds the outcome numbers the paper reports
//! (contact intervals, satellite velocity and rates, bar motion, arm extension, joint angles, peak
//! joint torques) and [`compare`] puts each entry of `published.json` beside ours with the difference
//! and a note where the paper contradicts itself.
//!
//! The run analysis every engine and study shares lives here once: contact intervals, their
//! interpolated zero crossings and unions ([`intervals`]), the comparison of two recorded
//! trajectories ([`compare_trajectories`]) and peak joint torques per joint ([`peak_torques`]).
//!
//! # Conventions
//! SI units everywhere except angles and angular rates in the summary, which are in degrees and deg/s
//! because the summary is an output edge and the paper reports degrees. Rates are world-frame
//! components: roll about X (the spin axis), yaw about Y, pitch about Z. Bar angles follow the model's
//! `R = Rx(roll) Ry(yaw) Rz(pitch)` convention, relative to the initial bar orientation.
//!
//! # What this crate does not do
//! It runs no simulation, touches no file and prints nothing: it takes data and returns data/text.
//! The physical constants of the momentum budget come from the caller (the scenario), never from here.

pub mod comparison;
pub mod intervals;
pub mod joints;
pub mod peak_torques;
pub mod published;
pub mod series;
pub mod summary;
pub mod trajectory_comparison;

pub use comparison::{compare, BudgetConstants, Comparison, MomentumBudget, Ours, Row};
pub use intervals::{contact_span, positive_intervals, trapezoid, union, ContactSpan, Interval};
pub use joints::JointGroups;
pub use peak_torques::{peak_per_joint, torque_rows, TorqueRow};
pub use published::{Published, PublishedEntry, PublishedError, PublishedValue};
pub use series::{RunSeries, SeriesError, SeriesMeta};
pub use summary::*;
pub use trajectory_comparison::{
    compare_trajectories, TrajectoryCompareError, TrajectoryComparison,
};

#[cfg(test)]
mod tests;
