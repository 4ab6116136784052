//! The comparison as the report and the notebooks name it: the typed judgement lives in
//! [`crate::comparison`]; this module keeps the names the notebooks call
//! (`report::compare::compare`, `status_counts`, `Status`).

pub use crate::comparison::{
    compare, compare_with, status_counts, CompareError, ComparisonRow, Reason, Reference, Status,
};
