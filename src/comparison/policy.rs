//! The tolerance policy (`data/tolerances.toml`): how each printed number of the paper is
//! judged, by kind of quantity and table, each rule with its physical reason.
//!
//! A rule selects published values by label, column, row, key, table kind (term table or
//! not) or the `approx` mark, and gives them a class (`must`: CI fails when the value leaves
//! its tolerance without an explanation that covers the deviation; `should`: reported only)
//! and a tolerance: relative, absolute, a floor tied to the table's leading printed term (the
//! level below which a line is not resolved), the phase reach of the proper modes a term
//! combines (Σ |k_i| reach_i, each reach measured in the run by [`super::phase_reach`]; the
//! policy holds only which cells add it), the printed error bar, and always the printed
//! precision (a value that rounds to the printed digits is reproduced). The first rule whose selectors all match applies; every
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
    /// Phases: add Σ |k_i| × reach_i over the row's combination, with the reach of each proper
    /// mode measured in the run ([`super::phase_reach`], applied by [`Tolerance::with_phase_reach`]).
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
    #[serde(rename = "rule")]
    rules: Vec<Rule>,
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

/// The loaded policy.
#[derive(Debug, Clone)]
pub struct Policy {
    pub path: PathBuf,
    pub rules: Vec<Rule>,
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
    /// Absolute tolerance in the value's unit: the rule's `abs`, its floor and, once measured,
    /// the rule's `abs` plus the phase reach, whichever is largest.
    pub abs: Option<f64>,
    /// Half a unit of the last printed digit, in the value's unit.
    pub printed_half_unit: f64,
    /// Accept values inside the printed error bar: (below, above) the value, positive.
    pub error_bar: Option<(f64, f64)>,
    /// For a phase whose rule adds the phase reach of the proper modes it combines.
    pub phase_reach: Option<PhaseReachShare>,
}

/// The share of a phase tolerance owed to the proper modes of the cell's combination: the
/// rule's `abs` plus Σ |k_i| reach_i, with the reach of each mode measured in the run
/// ([`super::phase_reach`]), never typed.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseReachShare {
    /// |k_i| of each mode with k_i ≠ 0, in the table's order (in `tab:propmod`, the row's own
    /// mode, once).
    pub multiples: Vec<(String, u32)>,
    /// The rule's own `abs` (deg), to which the reach is added.
    pub rule_abs_deg: f64,
    /// Σ |k_i| reach_i (deg) over the modes whose reach was measured, with its terms; `None`
    /// until [`Tolerance::with_phase_reach`].
    pub measured: Option<(f64, Vec<ReachTerm>)>,
    /// The modes of the combination without a reach, each with why.
    pub without_reach: Vec<(String, String)>,
    /// What the reader should know of the reach of this cell (e.g. that it is the cell's own
    /// residual, for a calibrated mode cell).
    pub note: Option<String>,
}

/// One term |k_i| reach_i of a phase reach.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachTerm {
    pub mode: String,
    /// |k_i|.
    pub multiple: u32,
    /// The mode's reach (deg).
    pub reach_deg: f64,
}

/// Σ |k_i| reach_i over `multiples`, with `reach(mode)` the reach of a mode (deg) or why it
/// has none: the sum over the modes that have one, its terms, and the modes without one with
/// their reason.
pub fn compose_phase_reach(
    multiples: &[(String, u32)],
    reach: impl Fn(&str) -> Result<f64, String>,
) -> (f64, Vec<ReachTerm>, Vec<(String, String)>) {
    let (mut sum, mut terms, mut without) = (0.0, vec![], vec![]);
    for (mode, k) in multiples {
        match reach(mode) {
            Ok(r) => {
                sum += f64::from(*k) * r;
                terms.push(ReachTerm {
                    mode: mode.clone(),
                    multiple: *k,
                    reach_deg: r,
                });
            }
            Err(why) => without.push((mode.clone(), why)),
        }
    }
    (sum, terms, without)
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

    /// This tolerance with the phase reach of its modes added (a tolerance without a phase
    /// share is returned as it is): `reach(mode)` gives a mode's reach measured in the run
    /// (deg), or why it has none; the absolute tolerance becomes the rule's `abs` plus
    /// Σ |k_i| reach_i over the modes that have one, or stays the larger floor.
    pub fn with_phase_reach(&self, reach: impl Fn(&str) -> Result<f64, String>) -> Tolerance {
        let mut out = self.clone();
        let Some(share) = out.phase_reach.as_mut() else {
            return out;
        };
        let (sum, terms, without) = compose_phase_reach(&share.multiples, reach);
        let with_reach = share.rule_abs_deg + sum;
        out.abs = Some(out.abs.map_or(with_reach, |a| a.max(with_reach)));
        share.measured = Some((sum, terms));
        share.without_reach = without;
        out
    }

    /// A short human-readable description ("rel 0.03 or abs 0.05 km; printed ±0.0005"); a
    /// phase reach is given with its measured terms.
    pub fn describe(&self, unit: Unit) -> String {
        let mut parts = vec![];
        if let Some(r) = self.rel {
            parts.push(format!("rel {r}"));
        }
        if let Some(a) = self.abs {
            let reach = self
                .phase_reach
                .as_ref()
                .map(PhaseReachShare::describe)
                .unwrap_or_default();
            parts.push(format!("abs {} {unit}{reach}", crate::units::format_number(a)));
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

impl PhaseReachShare {
    /// " (= 1 + phase reach measured in this run: 2 × 0.0518 lambda + 1 × 1.66 varpi_J)".
    fn describe(&self) -> String {
        let number = crate::units::format_number;
        let mut text = match &self.measured {
            None => " + phase reach (not measured)".to_string(),
            Some((_, terms)) if terms.is_empty() => " (no phase reach)".to_string(),
            Some((sum, terms)) => format!(
                " (= {} + phase reach {} measured in this run: {})",
                number(self.rule_abs_deg),
                number(*sum),
                terms
                    .iter()
                    .map(|t| format!("{} × {} {}", t.multiple, number(t.reach_deg), t.mode))
                    .collect::<Vec<_>>()
                    .join(" + ")
            ),
        };
        for (mode, why) in &self.without_reach {
            text.push_str(&format!("; no reach for {mode}: {why}"));
        }
        if let Some(note) = &self.note {
            text.push_str(&format!("; {note}"));
        }
        text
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
            rules: file.rules,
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

    /// |k_i| of each mode of the row's combination with k_i ≠ 0; the row's own mode, once, in a
    /// table of the modes (no combination).
    fn phase_multiples(table: &PublishedTable, value: &PublishedValue) -> Option<Vec<(String, u32)>> {
        let Some(modes) = table.combination.as_ref() else {
            // A table of the modes themselves (tab:propmod): the row names the mode.
            return Some(vec![(value.row.clone(), 1)]);
        };
        let k = value.combination_multipliers()?;
        Some(
            modes
                .iter()
                .zip(&k)
                .filter(|(_, &ki)| ki != 0)
                .map(|(mode, &ki)| (mode.clone(), ki.unsigned_abs() as u32))
                .collect(),
        )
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
        let phase_reach = if rule.add_phase_reach {
            let rule_error = |message: String| PolicyError::Rule {
                path: self.path.clone(),
                rule: rule.id.clone(),
                message,
            };
            if value.unit != Unit::Deg {
                return Err(rule_error(format!(
                    "`{}`: the phase reach is in degrees, the value in {}",
                    value.key, value.unit
                )));
            }
            let multiples = Self::phase_multiples(table, value).ok_or_else(|| {
                rule_error(format!(
                    "`{}`: the row is not an integer combination of modes",
                    value.key
                ))
            })?;
            Some(PhaseReachShare {
                multiples,
                rule_abs_deg: rule.abs.unwrap_or(0.0),
                measured: None,
                without_reach: vec![],
                note: None,
            })
        } else {
            None
        };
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
            phase_reach,
        })
    }

    /// The tolerance of every published value; an error for a value no rule judges, and for a
    /// declaration naming a key that is not published.
    pub fn resolve_all(
        &self,
        published: &PublishedSet,
    ) -> Result<BTreeMap<ResultKey, Tolerance>, PolicyError> {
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
        for (rule, keys) in exchanges.chain(free) {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn published() -> PublishedSet {
        crate::paper::published::load_published_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/data/published"))
            .unwrap()
    }

    fn policy() -> Policy {
        Policy::load(&PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/tolerances.toml"
        )))
        .unwrap()
    }

    #[test]
    fn the_phase_reach_is_the_sum_of_the_multiples_of_each_mode_reach() {
        let multiples: Vec<(String, u32)> = [("lambda", 2), ("phi", 3), ("varpi_J", 1), ("omega", 1)]
            .map(|(m, k)| (m.to_string(), k))
            .to_vec();
        let reach = |mode: &str| match mode {
            "lambda" => Ok(0.05),
            "phi" => Ok(0.01),
            "varpi_J" => Ok(1.6),
            _ => Err("not regenerated".to_string()),
        };
        let (sum, terms, without) = compose_phase_reach(&multiples, reach);
        assert!((sum - (2.0 * 0.05 + 3.0 * 0.01 + 1.6)).abs() < 1e-12, "{sum}");
        assert_eq!(terms.len(), 3);
        assert_eq!(
            without,
            vec![("omega".to_string(), "not regenerated".to_string())]
        );

        // The tolerance of a phase whose rule has abs 1°: 1° + the sum, and nothing before the
        // reach is measured.
        let tolerance = Tolerance {
            rule: "term-phases".into(),
            class: ToleranceClass::Must,
            rel: None,
            abs: Some(1.0),
            printed_half_unit: 5e-4,
            error_bar: None,
            phase_reach: Some(PhaseReachShare {
                multiples,
                rule_abs_deg: 1.0,
                measured: None,
                without_reach: vec![],
                note: None,
            }),
        };
        assert!(!tolerance.accepts_distance(100.0, 1.5));
        assert!(tolerance.describe(Unit::Deg).contains("not measured"));
        let measured = tolerance.with_phase_reach(reach);
        let total = 1.0 + sum;
        assert_eq!(measured.abs, Some(total));
        assert!(measured.accepts_distance(100.0, -(total - 1e-9)));
        assert!(!measured.accepts_distance(100.0, total + 1e-6));
        let text = measured.describe(Unit::Deg);
        assert!(
            text.contains("measured in this run") && text.contains("2 × 0.05 lambda"),
            "{text}"
        );
        assert!(text.contains("no reach for omega: not regenerated"), "{text}");
        // A larger reach of one mode widens the tolerance by its multiple.
        let wider = tolerance.with_phase_reach(|m| if m == "phi" { Ok(0.11) } else { reach(m) });
        assert!((wider.abs.unwrap() - total - 3.0 * 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_phase_rule_takes_the_multiples_of_the_row_and_types_no_reach() {
        let (set, policy) = (published(), policy());
        let tolerances = policy.resolve_all(&set).unwrap();
        // tab:longijan combines (λ, φ, ϖ_J): the row 1,-2,-1 has |k| = (1, 2, 1).
        let line = &tolerances[&"tab:longijan/1,-2,-1/phase".parse::<ResultKey>().unwrap()];
        let share = line.phase_reach.as_ref().unwrap();
        let names = |m: &[(String, u32)]| m.iter().map(|(n, k)| (n.clone(), *k)).collect::<Vec<_>>();
        assert_eq!(
            names(&share.multiples),
            [("lambda", 1), ("phi", 2), ("varpi_J", 1)].map(|(n, k)| (n.to_string(), k))
        );
        // Before the run measures the reach, only the rule's own abs.
        assert_eq!(line.abs, Some(share.rule_abs_deg));
        assert!(share.measured.is_none());
        // In the table of the modes, the row is the mode.
        let mode = tolerances[&"tab:propmod/varpi_J/phase".parse::<ResultKey>().unwrap()]
            .phase_reach
            .as_ref()
            .unwrap();
        assert_eq!(names(&mode.multiples), vec![("varpi_J".to_string(), 1)]);
        // An amplitude adds no reach.
        assert!(
            tolerances[&"tab:longijan/1,-2,-1/amplitude".parse::<ResultKey>().unwrap()]
                .phase_reach
                .is_none()
        );
        // The policy types no reach: a table of typed reaches is refused.
        let text = std::fs::read_to_string(&policy.path).unwrap();
        let typed = format!("[phase_reach_deg]\nlambda = {{ deg = 0.1, reason = \"typed\" }}\n{text}");
        assert!(Policy::parse(&typed, &policy.path).is_err());
    }
}
