//! The tolerance policy (`data/tolerances.toml`): how each printed number of the paper is
//! judged, by kind of quantity and table, each rule with its physical reason.
//!
//! A rule selects published values by label, column, row, key, table kind (term table or
//! not) or the `approx` mark, and gives them a class (`must`: CI fails when the value leaves
//! its tolerance without an explanation that covers the deviation; `should`: reported only)
//! and a tolerance: relative, absolute, a floor tied to the table's leading printed term (the
//! level below which a line is not resolved), the phase reach of the proper modes a term
//! combines, the printed error bar, and always the printed precision (a value that rounds to
//! the printed digits is reproduced). The first rule whose selectors all match applies; every
//! published value must match one, so nothing is left unjudged.

use crate::key::{Label, ResultKey};
use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue, ToleranceClass};
use crate::units::Unit;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Errors of the policy file.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    #[error("cannot read tolerance policy {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("tolerance policy {path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Parse {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },
    #[error("tolerance policy {path}: rule `{rule}`: {message}")]
    Rule {
        path: PathBuf,
        rule: String,
        message: String,
    },
    #[error("tolerance policy {path}: no rule judges the published value `{key}` (every value needs one)")]
    Unjudged { path: PathBuf, key: String },
    #[error("tolerance policy {path}: rule `{rule}` names key `{key}`, which is not published")]
    UnknownKey {
        path: PathBuf,
        rule: String,
        key: String,
    },
}

/// Which term of a table the floor is a fraction of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FloorReference {
    /// The largest printed amplitude of a non-constant term (the sma tables, whose constant
    /// term is the mean semi-major axis, not a line).
    #[default]
    LeadingPeriodic,
    /// The largest printed amplitude, constant term included (the obliquity, whose mean
    /// value is the quantity itself).
    Leading,
}

/// One rule of the policy file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// Short identifier, shown beside each judged cell.
    pub id: String,
    /// Why this tolerance: the physics and what our inputs reach. Required.
    pub reason: String,
    /// Labels the rule applies to (`tab:smajan`, `text:drift`); all when absent.
    pub labels: Option<Vec<String>>,
    /// Columns the rule applies to; all when absent.
    pub columns: Option<Vec<String>>,
    /// Rows the rule applies to (exact names, or a prefix ending in `*`); all when absent.
    pub rows: Option<Vec<String>>,
    /// Only term tables (`true`) or only other tables (`false`).
    pub term_table: Option<bool>,
    /// Only values printed as approximate (`true`) or only exact ones (`false`).
    pub approx: Option<bool>,
    /// Only printed error bars (`true`); a rule without it judges the values, never their bars.
    #[serde(default)]
    pub error_bar: bool,
    pub class: ToleranceClass,
    /// Relative tolerance (fraction of the published value).
    pub rel: Option<f64>,
    /// Absolute tolerance, in the published value's unit.
    pub abs: Option<f64>,
    /// Absolute floor as a fraction of the table's leading printed amplitude (same body column).
    pub floor_fraction: Option<f64>,
    #[serde(default)]
    pub floor_reference: FloorReference,
    /// Absolute floor in the value's unit (e.g. a cut-off stated in the caption).
    pub floor_abs: Option<f64>,
    /// Phases: add Σ |k_i| × reach_i over the row's combination ([`Policy::phase_reach_deg`]).
    #[serde(default)]
    pub add_phase_reach: bool,
    /// Accept a value inside the printed error bar (`±σ`, `+p/−m`).
    #[serde(default)]
    pub within_error_bar: bool,
}

/// The policy file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PolicyFile {
    /// Phase accuracy at J2000 of each proper mode of the orbit (deg), by mode name.
    phase_reach_deg: BTreeMap<String, PhaseReach>,
    #[serde(rename = "rule")]
    rules: Vec<Rule>,
    #[serde(rename = "same_quantity", default)]
    same_quantities: Vec<SameQuantity>,
    #[serde(rename = "phase_modulated", default)]
    phase_modulated: Vec<PhaseModulated>,
    #[serde(rename = "secular_exchange", default)]
    secular_exchanges: Vec<SecularExchange>,
    #[serde(rename = "free_libration", default)]
    free_librations: Vec<FreeLibrationInPrint>,
    #[serde(rename = "printed_input", default)]
    printed_inputs: Vec<PrintedInput>,
}

/// Printed cells that are inputs of the project printed back (or literal zeros, or ratios of
/// inputs): counted apart from the reproduced cells (`comparison::provenance`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrintedInput {
    pub labels: Vec<Label>,
    /// Columns; all when absent.
    pub columns: Option<Vec<String>>,
    /// Rows; all when absent.
    pub rows: Option<Vec<String>>,
    pub reason: String,
}

impl PrintedInput {
    /// Whether the declaration names the cell `key`.
    pub fn matches(&self, key: &ResultKey) -> bool {
        let in_list = |list: &Option<Vec<String>>, name: &str| {
            list.as_ref().is_none_or(|l| l.iter().any(|x| x == name))
        };
        self.labels.contains(&key.label)
            && in_list(&self.columns, key.column.as_str())
            && in_list(&self.rows, &key.row)
    }
}

/// Term tables whose lines are sidebands k·φ of carriers phase-modulated by the swaps: the
/// modulation of the carrier's angle is read from `modulation`, a printed series in φ (a sine
/// series of the angle itself, or the cosine series of a rate, whose integral it is). Used by
/// the sideband sign check of [`super::consistency`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseModulated {
    pub tables: Vec<Label>,
    pub modulation: Label,
    pub reason: String,
}

/// A pair of printed secular slopes that a law of the two-satellite problem ties together:
/// m_J X_J Ẋ_J + m_E X_E Ẋ_E = 0 for the quantity X (e or I) of Janus and Epimetheus, with the
/// printed mass ratio m_J/m_E. Used by the exchange check of [`super::consistency`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecularExchange {
    /// The quantity exchanged (a name for the notes: `e`, `I`).
    pub quantity: String,
    /// Key of the printed mass ratio m_J/m_E.
    pub mass_ratio: ResultKey,
    /// Keys of the printed X_J, X_E at the slopes' epoch.
    pub values: [ResultKey; 2],
    /// Keys of the printed slopes Ẋ_J, Ẋ_E (each with its printed 1-σ).
    pub slopes: [ResultKey; 2],
    /// The printed pair is held to break the law when its residual exceeds this many σ of the
    /// printed slopes' errors.
    pub significance_sigma: f64,
    pub reason: String,
}

/// A largest error of a representation (`tab:err`) that a free libration in the paper's run
/// may have raised: the paper prints the signal's largest value and its mean, whose difference
/// (the excursion) a free libration raises too. Used by the excursion check of
/// [`super::consistency`] and by the judge, with the response our section measures.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeLibrationInPrint {
    /// Key of the printed largest error.
    pub error: ResultKey,
    /// Key of the printed largest value of the signal.
    pub maximum: ResultKey,
    /// Key of the printed mean of the signal (the constant term of its series).
    pub mean: ResultKey,
    pub reason: String,
}

/// Two printed cells that hold the same quantity (the paper prints it twice).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SameQuantity {
    pub keys: [ResultKey; 2],
    pub reason: String,
}

/// The phase reach of one proper mode, with its reason.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseReach {
    pub deg: f64,
    pub reason: String,
}

/// The loaded policy.
#[derive(Debug, Clone)]
pub struct Policy {
    pub path: PathBuf,
    pub phase_reach_deg: BTreeMap<String, PhaseReach>,
    pub rules: Vec<Rule>,
    pub same_quantities: Vec<SameQuantity>,
    pub phase_modulated: Vec<PhaseModulated>,
    pub secular_exchanges: Vec<SecularExchange>,
    pub free_librations: Vec<FreeLibrationInPrint>,
    pub printed_inputs: Vec<PrintedInput>,
}

/// The tolerance a published value is judged with, resolved from its rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// The rule's identifier.
    pub rule: String,
    pub class: ToleranceClass,
    pub rel: Option<f64>,
    /// Absolute tolerance in the value's unit: the rule's `abs`, its floor and the phase reach,
    /// whichever is largest.
    pub abs: Option<f64>,
    /// Half a unit of the last printed digit, in the value's unit.
    pub printed_half_unit: f64,
    /// Accept values inside the printed error bar: (below, above) the value, positive.
    pub error_bar: Option<(f64, f64)>,
}

impl Tolerance {
    /// Whether `regenerated` lies within this tolerance of `published` (distance already
    /// reduced, e.g. modulo a half turn for phases, by the caller through `distance`).
    pub fn accepts_distance(&self, published: f64, signed_distance: f64) -> bool {
        let distance = signed_distance.abs();
        let within_rel = self.rel.is_some_and(|rel| distance <= rel * published.abs());
        let within_abs = self.abs.is_some_and(|abs| distance <= abs);
        let within_printed = distance <= self.printed_half_unit * (1.0 + 1e-9);
        let within_bar = self.error_bar.is_some_and(|(below, above)| {
            (signed_distance >= 0.0 && signed_distance <= above)
                || (signed_distance < 0.0 && -signed_distance <= below)
        });
        within_rel || within_abs || within_printed || within_bar
    }

    /// A short human-readable description ("rel 0.03 or abs 0.05 km; printed ±0.0005").
    pub fn describe(&self, unit: Unit) -> String {
        let mut parts = vec![];
        if let Some(r) = self.rel {
            parts.push(format!("rel {r}"));
        }
        if let Some(a) = self.abs {
            parts.push(format!("abs {} {unit}", crate::units::format_number(a)));
        }
        if self.error_bar.is_some() {
            parts.push("error bar".to_string());
        }
        parts.push(format!(
            "printed ±{}",
            crate::units::format_number(self.printed_half_unit)
        ));
        parts.join(" or ")
    }
}

/// Half a unit of the last printed digit of `printed` (times 10^exponent), in the value's unit.
pub fn printed_half_unit(value: &PublishedValue) -> f64 {
    let decimals = value.printed_decimals();
    let scale = 10f64.powi(value.exponent.unwrap_or(0));
    0.5 * 10f64.powi(-(decimals as i32)) * scale
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl Policy {
    /// Reads and checks the policy file (every rule has a reason and a tolerance; per-key
    /// overrides name published keys only when checked against a set, see [`Policy::resolve_all`]).
    pub fn load(path: &Path) -> Result<Policy, PolicyError> {
        let text = std::fs::read_to_string(path).map_err(|source| PolicyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses the text of a policy file (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Policy, PolicyError> {
        let file: PolicyFile = toml::from_str(text).map_err(|e| PolicyError::Parse {
            path: path.to_path_buf(),
            line: e.span().map(|s| line_of(text, s.start)),
            message: e.message().to_string(),
        })?;
        let rule_error = |rule: &Rule, message: &str| PolicyError::Rule {
            path: path.to_path_buf(),
            rule: rule.id.clone(),
            message: message.into(),
        };
        let mut seen = std::collections::BTreeSet::new();
        for rule in &file.rules {
            if !seen.insert(rule.id.clone()) {
                return Err(rule_error(rule, "duplicate rule id"));
            }
            if rule.reason.trim().len() < 20 {
                return Err(rule_error(rule, "the reason must say why (at least a sentence)"));
            }
            if rule.class == ToleranceClass::Info && rule.labels.is_none() {
                return Err(rule_error(
                    rule,
                    "class `info` is only for named values the paper quotes from other works (give labels)",
                ));
            }
            for (name, x) in [
                ("rel", rule.rel),
                ("abs", rule.abs),
                ("floor_fraction", rule.floor_fraction),
                ("floor_abs", rule.floor_abs),
            ] {
                if x.is_some_and(|x| !x.is_finite() || x < 0.0) {
                    return Err(rule_error(rule, &format!("`{name}` must be finite and ≥ 0")));
                }
            }
        }
        Ok(Policy {
            path: path.to_path_buf(),
            phase_reach_deg: file.phase_reach_deg,
            rules: file.rules,
            same_quantities: file.same_quantities,
            phase_modulated: file.phase_modulated,
            secular_exchanges: file.secular_exchanges,
            free_librations: file.free_librations,
            printed_inputs: file.printed_inputs,
        })
    }

    fn matches(rule: &Rule, table: &PublishedTable, value: &PublishedValue) -> bool {
        let label = value.key.label.as_str();
        let in_list = |list: &Option<Vec<String>>, name: &str| {
            list.as_ref().is_none_or(|l| {
                l.iter().any(|x| match x.strip_suffix('*') {
                    Some(prefix) => name.starts_with(prefix),
                    None => x == name,
                })
            })
        };
        in_list(&rule.labels, label)
            && in_list(&rule.columns, value.column.as_str())
            && in_list(&rule.rows, &value.row)
            && rule.term_table.is_none_or(|t| t == table.is_term_table())
            && rule.approx.is_none_or(|a| a == value.approx)
            && rule.error_bar == value.bar.is_some()
    }

    /// The rule that judges `value` of `table`, if any.
    pub fn rule_for(&self, table: &PublishedTable, value: &PublishedValue) -> Option<&Rule> {
        self.rules.iter().find(|r| Self::matches(r, table, value))
    }

    /// The largest printed |amplitude| of the value's table and body column, each converted to
    /// the value's own unit first (a column may mix degrees and arcminutes).
    pub fn leading_amplitude(
        table: &PublishedTable,
        value: &PublishedValue,
        reference: FloorReference,
    ) -> Option<f64> {
        table
            .values
            .iter()
            .filter(|v| v.column == value.column)
            .filter(|v| {
                reference == FloorReference::Leading
                    || v.combination_multipliers()
                        .is_none_or(|k| k.iter().any(|&x| x != 0))
            })
            .filter_map(|v| crate::units::convert(v.value, v.unit, value.unit))
            .map(f64::abs)
            .reduce(f64::max)
    }

    /// Σ |k_i| × reach_i over the row's combination (deg), when every mode has a reach; the
    /// reach of the row's own mode in a table of the modes.
    fn phase_reach(&self, table: &PublishedTable, value: &PublishedValue) -> Option<f64> {
        let Some(modes) = table.combination.as_ref() else {
            // A table of the modes themselves (tab:propmod): the row names the mode.
            return self.phase_reach_deg.get(&value.row).map(|r| r.deg);
        };
        let k = value.combination_multipliers()?;
        let mut sum = 0.0;
        for (mode, &ki) in modes.iter().zip(&k) {
            if ki != 0 {
                sum += ki.unsigned_abs() as f64 * self.phase_reach_deg.get(mode)?.deg;
            }
        }
        Some(sum)
    }

    /// The tolerance of one published value.
    pub fn resolve(&self, table: &PublishedTable, value: &PublishedValue) -> Result<Tolerance, PolicyError> {
        let rule = self.rule_for(table, value).ok_or_else(|| PolicyError::Unjudged {
            path: self.path.clone(),
            key: value.key.to_string(),
        })?;
        let mut abs: Option<f64> = rule.abs;
        let mut raise = |x: f64| abs = Some(abs.map_or(x, |a| a.max(x)));
        if let Some(f) = rule.floor_fraction {
            if let Some(lead) = Self::leading_amplitude(table, value, rule.floor_reference) {
                raise(f * lead);
            }
        }
        if let Some(f) = rule.floor_abs {
            raise(f);
        }
        if rule.add_phase_reach {
            let reach = self.phase_reach(table, value).ok_or_else(|| PolicyError::Rule {
                path: self.path.clone(),
                rule: rule.id.clone(),
                message: format!("`{}`: a mode of its combination has no phase reach", value.key),
            })?;
            raise(rule.abs.unwrap_or(0.0) + reach);
        }
        let error_bar = rule
            .within_error_bar
            .then_some(match (value.sigma, value.minus, value.plus) {
                (Some(s), _, _) => Some((s, s)),
                (None, Some(m), Some(p)) => Some((m, p)),
                _ => None,
            });
        Ok(Tolerance {
            rule: rule.id.clone(),
            class: rule.class,
            rel: rule.rel,
            abs,
            printed_half_unit: printed_half_unit(value),
            error_bar: error_bar.flatten(),
        })
    }

    /// The tolerance of every published value; an error for a value no rule judges, and for a
    /// declaration naming a key that is not published.
    pub fn resolve_all(
        &self,
        published: &PublishedSet,
    ) -> Result<BTreeMap<ResultKey, Tolerance>, PolicyError> {
        let same = self
            .same_quantities
            .iter()
            .map(|q| ("same_quantity", &q.keys[..]));
        let exchange_keys: Vec<Vec<ResultKey>> = self
            .secular_exchanges
            .iter()
            .map(|x| {
                let mut keys = vec![x.mass_ratio.clone()];
                keys.extend(x.values.iter().chain(&x.slopes).cloned());
                keys
            })
            .collect();
        let exchanges = exchange_keys.iter().map(|k| ("secular_exchange", &k[..]));
        let free_keys: Vec<[ResultKey; 3]> = self
            .free_librations
            .iter()
            .map(|f| [f.error.clone(), f.maximum.clone(), f.mean.clone()])
            .collect();
        let free = free_keys.iter().map(|k| ("free_libration", &k[..]));
        for (rule, keys) in same.chain(exchanges).chain(free) {
            for key in keys {
                if published.get(key).is_none() {
                    return Err(PolicyError::UnknownKey {
                        path: self.path.clone(),
                        rule: rule.to_string(),
                        key: key.to_string(),
                    });
                }
            }
        }
        let mut out = BTreeMap::new();
        for table in published.tables() {
            for value in &table.values {
                out.insert(value.key.clone(), self.resolve(table, value)?);
            }
        }
        for (table, bar) in published.bars() {
            out.insert(bar.key.clone(), self.resolve(table, bar)?);
        }
        Ok(out)
    }
}
