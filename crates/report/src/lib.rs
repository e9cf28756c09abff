#![doc = include_str!("../README.md")]

pub mod comparison;
pub mod published;
pub mod series;
pub mod summary;

pub use comparison::{compare, BudgetConstants, Comparison, MomentumBudget, Ours, Row};
pub use published::{Published, PublishedEntry, PublishedError, PublishedValue};
pub use series::{RunSeries, SeriesError, SeriesMeta};
pub use summary::*;

#[cfg(test)]
mod tests;
