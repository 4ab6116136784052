//! The scoreboard: counts of the judged cells by status and provenance, with the headline (the
//! share reproduced among the independent cells), and the search for repeats
//! ([`mark_repeats`]) that gives a cell the provenance `repeat`.

use super::consistency::PrintInconsistency;
use super::judge::{ComparisonRow, Status};
use super::policy::printed_half_unit;
use super::provenance::{same_number, Provenance};
use crate::key::ResultKey;
use crate::paper::published::PublishedSet;
use crate::units::convert;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Marks every regenerated row that repeats the value of an earlier row as a repeat of it.
/// `order` gives the rank of a row in the paper (earlier rows are the originals); rows already
/// marked as inputs are neither originals nor repeats.
pub fn mark_repeats(rows: &mut [ComparisonRow], order: impl Fn(&ResultKey) -> usize) {
    let mut ranked: Vec<usize> = (0..rows.len()).collect();
    // Within a rank, by label, row, column and bar.
    ranked.sort_by(|&i, &j| {
        (order(&rows[i].key), rows[i].key.parts()).cmp(&(order(&rows[j].key), rows[j].key.parts()))
    });
    let mut originals: Vec<usize> = vec![];
    for i in ranked {
        let Some(value) = rows[i].value else { continue };
        if rows[i].provenance == Provenance::Input {
            continue;
        }
        let first = originals.iter().copied().find(|&j| {
            let o = &rows[j];
            o.value
                .is_some_and(|ov| same_number(ov, o.unit, value, rows[i].unit))
        });
        match first {
            Some(j) => {
                rows[i].provenance = Provenance::Repeat {
                    of: rows[j].key.clone(),
                }
            }
            None => originals.push(i),
        }
    }
}

/// Flags the cells that the paper prints twice with different values: among the rows that our
/// computation gives as one number (an original and its repeats, [`mark_repeats`]), a row whose
/// print differs from other rows' prints by more than the two prints' half units gets the
/// note naming those prints ([`PrintInconsistency::printed_twice`]), unless it already
/// carries a print inconsistency. Each cell stays judged against its own print.
pub fn flag_printed_twice(rows: &mut [ComparisonRow], published: &PublishedSet) {
    let mut groups: BTreeMap<ResultKey, Vec<usize>> = BTreeMap::new();
    for (i, row) in rows.iter().enumerate() {
        let original = match &row.provenance {
            Provenance::Repeat { of } => of.clone(),
            _ => row.key.clone(),
        };
        groups.entry(original).or_default().push(i);
    }
    let mut notes: Vec<(usize, PrintInconsistency)> = vec![];
    for members in groups.values().filter(|m| m.len() > 1) {
        for &i in members {
            let Some(this) = published.get(&rows[i].key) else {
                continue;
            };
            let differs = |j: &&usize| {
                let Some(other) = published.get(&rows[**j].key) else {
                    return false;
                };
                let in_this_unit = |x: f64| convert(x, other.unit, this.unit);
                match (in_this_unit(other.value), in_this_unit(printed_half_unit(other))) {
                    (Some(v), Some(half)) => (v - this.value).abs() > printed_half_unit(this) + half,
                    _ => false,
                }
            };
            let others: Vec<(&str, crate::units::Unit, &ResultKey)> = members
                .iter()
                .filter(|&&j| j != i)
                .filter(differs)
                .filter_map(|&j| published.get(&rows[j].key))
                .map(|other| (other.printed.as_str(), other.unit, &other.key))
                .collect();
            if !others.is_empty() {
                notes.push((i, PrintInconsistency::printed_twice(&others)));
            }
        }
    }
    for (i, note) in notes {
        if rows[i].print_inconsistency.is_none() {
            rows[i].print_inconsistency = Some(note);
        }
    }
}

/// Counts by status and provenance of a set of rows (the whole paper, a section or a table).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Scoreboard {
    pub judged: usize,
    pub reproduced: usize,
    pub deviates: usize,
    pub missing: usize,
    pub quoted: usize,
    pub print_inconsistencies: usize,
    /// Judged cells computed independently of the print, and how many of them are reproduced:
    /// the headline.
    pub independent_judged: usize,
    pub independent_reproduced: usize,
    /// Judged cells of the tables the built-in ephemeris is fitted to, and how many agree.
    pub calibrated_judged: usize,
    pub calibrated_reproduced: usize,
    /// Inputs printed back, and repeats of a number judged elsewhere.
    pub inputs: usize,
    pub repeats: usize,
    /// Deviations (or missing values) without a cause; those listed as known.
    pub unexplained: usize,
    pub known_unexplained: usize,
    /// The headline: reproduced among the independent judged cells, in percent.
    pub headline_percent: Option<f64>,
}

impl Scoreboard {
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a ComparisonRow>) -> Self {
        let mut c = Scoreboard::default();
        for r in rows {
            match r.status {
                Status::Reproduced => c.reproduced += 1,
                Status::Deviates => c.deviates += 1,
                Status::Missing => c.missing += 1,
                Status::Quoted => c.quoted += 1,
            }
            let judged = matches!(r.status, Status::Reproduced | Status::Deviates);
            let reproduced = r.status == Status::Reproduced;
            if judged {
                c.judged += 1;
                match r.provenance {
                    Provenance::Independent => {
                        c.independent_judged += 1;
                        c.independent_reproduced += usize::from(reproduced);
                    }
                    Provenance::Calibrated => {
                        c.calibrated_judged += 1;
                        c.calibrated_reproduced += usize::from(reproduced);
                    }
                    Provenance::Input => c.inputs += 1,
                    Provenance::Repeat { .. } => c.repeats += 1,
                }
            }
            if r.status != Status::Quoted && r.is_unexplained() {
                c.unexplained += 1;
                c.known_unexplained += usize::from(r.known_unexplained.is_some());
            }
            if r.print_inconsistency.is_some() {
                c.print_inconsistencies += 1;
            }
        }
        c.with_headline()
    }

    fn with_headline(mut self) -> Self {
        self.headline_percent = (self.independent_judged > 0)
            .then(|| 100.0 * self.independent_reproduced as f64 / self.independent_judged as f64);
        self
    }
}
