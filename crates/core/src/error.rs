//! The core's one error type: a configuration that cannot be run.
//!
//! Samples are never an error: a non-finite, implausible or out-of-order sample is
//! skipped, counted and flagged (see [`crate::estimator`]), so the core is total on any
//! input.

use thiserror::Error;

use crate::bounds::{self, Rule, Shown};

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    #[error("{section}.{field} = {}: {rule}", Shown(*value))]
    Parameter {
        section: &'static str,
        field: &'static str,
        value: f64,
        rule: Rule,
    },
    #[error("roads[{index}] ({name}): {field} = {}: {rule}", Shown(*value))]
    Road {
        index: usize,
        name: String,
        field: &'static str,
        value: f64,
        rule: Rule,
    },
    #[error("roads[{index}]: the name is empty")]
    RoadName { index: usize },
    #[error("roads: the name {name:?} is used twice (roads[{first}] and roads[{second}])")]
    DuplicateRoad {
        name: String,
        first: usize,
        second: usize,
    },
    #[error("roads: the road table is empty; at least one road is needed")]
    NoRoads,
    #[error("roads: {count} roads, more than the {limit} a table may have")]
    TooManyRoads { count: usize, limit: usize },
    #[error("input.limits.sentinels: {count} values, more than the {limit} allowed")]
    TooManySentinels { count: usize, limit: usize },
    #[error(
        "vehicle: cg_to_front_axle_m + cg_to_rear_axle_m = {} m but wheelbase_m = {} m; they must agree within 1 mm",
        Shown(*sum),
        Shown(*wheelbase)
    )]
    Wheelbase { sum: f64, wheelbase: f64 },
    #[error("input: {name:?} is not a roadid signal; the signals are: {known}")]
    UnknownSignal { name: String, known: String },
}

impl ConfigError {
    /// `section.field = value` against its bounds ([`crate::bounds::PARAMETERS`]), as a
    /// configuration error naming them.
    pub(crate) fn check(
        section: &'static str,
        field: &'static str,
        value: f64,
    ) -> Result<(), ConfigError> {
        bounds::within(section, field, value).map_err(|rule| ConfigError::Parameter {
            section,
            field,
            value,
            rule,
        })
    }
}
