#![doc = include_str!("../README.md")]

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
