//! The names of the numbers: result keys `<label>/<row>/<column>`, the one name a number has in
//! `data/published/`, in the sections' artifacts and in `results.json` (for instance
//! `tab:propmod/phi/frequency`, `text:drift/Janus:e/value_at_J2000`). The error bar printed with a
//! number is keyed `<label>/<row>/<column>/<part>`, the part `sigma` (±), `plus` or `minus` (an
//! asymmetric pair).
//!
//! - [`Label`]: the LaTeX label of a table (`tab:…`) or a figure (`fig:…`, `fig01`), or the
//!   passage of the running text a number comes from (`text:<topic>`), its kind parsed once;
//! - [`Column`]: the column of a key, the quantities the judgement treats apart (amplitude,
//!   phase, period, frequency) as variants, so that code naming one cannot misspell it;
//! - [`ResultKey`]: label, row, column and printed-bar part;
//! - [`KeyPrefix`]: a label, a label and row, or a whole key: what an artifact declares owed,
//!   quoted or beyond the paper.
//!
//! A key is parsed where it enters (a published file, a `results.json`, the tolerance policy)
//! and carried typed from there; it is printed back, and serialised, as the same text. Keys are
//! ordered as their text is (the order of the published values); [`ResultKey::parts`] orders
//! them by label, row, column and bar (the order of the values beyond the paper).
//!
//! Rows and columns are non-empty and hold no `/`, so that a key splits unambiguously.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::cmp::Ordering;
use std::fmt;
use std::str::FromStr;

/// A key, label, row or column that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KeyError {
    #[error("result key `{given}` is not <label>/<row>/<column>[/sigma|plus|minus] with non-empty parts")]
    Key { given: String },
    #[error("label `{given}` is not a table (`tab:…`), a figure (`fig:…`, `fig<digits>`) or a passage of the text (`text:…`)")]
    Label { given: String },
    #[error("column `{given}` of a result key is empty or holds a `/`")]
    Column { given: String },
    #[error("key prefix `{given}` is not <label>/, <label>/<row>/, <label>/<row>/<column> or <label>/<row>/<column>/")]
    Prefix { given: String },
}

/// A part of a printed error bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum BarPart {
    /// The symmetric bar `± σ`.
    Sigma,
    /// The upper bar of an asymmetric pair `+p`.
    Plus,
    /// The lower bar of an asymmetric pair `−m` (positive).
    Minus,
}

impl BarPart {
    pub const ALL: [BarPart; 3] = [BarPart::Sigma, BarPart::Plus, BarPart::Minus];

    /// The name of the part in a result key (`…/sigma`).
    pub fn as_str(self) -> &'static str {
        match self {
            BarPart::Sigma => "sigma",
            BarPart::Plus => "plus",
            BarPart::Minus => "minus",
        }
    }

    /// The part named `text`, if any.
    pub fn parse(text: &str) -> Option<BarPart> {
        BarPart::ALL.into_iter().find(|p| p.as_str() == text)
    }
}

/// What a label names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LabelKind {
    /// A table of the paper, or one of ours (`tab:…`).
    Table,
    /// A figure (`fig:…`, or the paper's `fig01`).
    Figure,
    /// A passage of the running text, caption or appendix (`text:<topic>`).
    Text,
}

impl LabelKind {
    /// Every kind, in the order tables, figures, passages of the text.
    pub const ALL: [LabelKind; 3] = [LabelKind::Table, LabelKind::Figure, LabelKind::Text];

    /// The prefix of a label of this kind: `tab:`, `fig:`, `text:` (the paper's `fig01` aside).
    pub fn prefix(self) -> &'static str {
        match self {
            LabelKind::Table => "tab:",
            LabelKind::Figure => "fig:",
            LabelKind::Text => "text:",
        }
    }

    /// The kind of the label `text`, if it is a label.
    pub fn of(text: &str) -> Option<LabelKind> {
        let named = |kind: LabelKind| {
            text.strip_prefix(kind.prefix())
                .is_some_and(|name| !name.is_empty())
        };
        let numbered_figure = || {
            text.strip_prefix("fig")
                .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        };
        LabelKind::ALL
            .into_iter()
            .find(|&kind| named(kind))
            .or_else(|| numbered_figure().then_some(LabelKind::Figure))
    }
}

/// A label: `tab:smajan`, `fig:errepime`, `fig01`, `text:drift`. Holds no `/`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Label {
    text: String,
    kind: LabelKind,
}

impl Label {
    /// Parses a label.
    pub fn parse(text: &str) -> Result<Label, KeyError> {
        let error = || KeyError::Label {
            given: text.to_string(),
        };
        if text.contains('/') {
            return Err(error());
        }
        let kind = LabelKind::of(text).ok_or_else(error)?;
        Ok(Label {
            text: text.to_string(),
            kind,
        })
    }

    /// A label written in the code (`Label::new("tab:lapla")`); a malformed one is a mistake of
    /// the code, and panics naming it.
    pub fn new(text: &str) -> Label {
        Label::parse(text).unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn kind(&self) -> LabelKind {
        self.kind
    }

    pub fn is_table(&self) -> bool {
        self.kind == LabelKind::Table
    }

    pub fn is_figure(&self) -> bool {
        self.kind == LabelKind::Figure
    }

    pub fn is_text(&self) -> bool {
        self.kind == LabelKind::Text
    }

    /// The label as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The topic of a passage of the text (`text:drift` → `drift`).
    pub fn topic(&self) -> Option<&str> {
        self.text.strip_prefix("text:").filter(|_| self.is_text())
    }

    /// The key `<label>/<row>/<column>`.
    pub fn key(&self, row: impl AsRef<str>, column: impl Into<Column>) -> ResultKey {
        ResultKey::new(self.clone(), row, column)
    }

    /// The key `<label>/<qualifier>:<row>/<column>`: a row named with the body (or the item) it
    /// belongs to, `tab:err/Janus:psi/amplitude`.
    pub fn qualified_key(
        &self,
        qualifier: impl AsRef<str>,
        row: impl AsRef<str>,
        column: impl Into<Column>,
    ) -> ResultKey {
        self.key(qualified_row(qualifier.as_ref(), row.as_ref()), column)
    }

    /// Every key of this label.
    pub fn all_keys(&self) -> KeyPrefix {
        KeyPrefix {
            label: self.clone(),
            row: None,
            column: None,
            bars_only: false,
        }
    }

    /// Every key of this label and `row`.
    pub fn row_keys(&self, row: impl AsRef<str>) -> KeyPrefix {
        let row = row.as_ref();
        assert_name("row", row);
        KeyPrefix {
            label: self.clone(),
            row: Some(row.to_string()),
            column: None,
            bars_only: false,
        }
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(&self.text)
    }
}

impl FromStr for Label {
    type Err = KeyError;
    fn from_str(text: &str) -> Result<Self, KeyError> {
        Label::parse(text)
    }
}

/// A label written in the code (`"tab:lapla"`); a malformed one panics naming it.
impl From<&str> for Label {
    fn from(text: &str) -> Label {
        Label::new(text)
    }
}

impl From<&Label> for Label {
    fn from(label: &Label) -> Label {
        label.clone()
    }
}

impl Serialize for Label {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.text)
    }
}

impl<'de> Deserialize<'de> for Label {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Label::parse(&text).map_err(serde::de::Error::custom)
    }
}

impl AsRef<str> for Label {
    fn as_ref(&self) -> &str {
        &self.text
    }
}

impl PartialEq<str> for Label {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for Label {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

impl PartialEq<String> for Label {
    fn eq(&self, other: &String) -> bool {
        self.text == *other
    }
}

impl PartialOrd for Label {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Label {
    fn cmp(&self, other: &Self) -> Ordering {
        self.text.cmp(&other.text)
    }
}

/// The row `<qualifier>:<row>` (`Janus:psi`).
pub fn qualified_row(qualifier: &str, row: &str) -> String {
    format!("{qualifier}:{row}")
}

/// The body-like head of a row `<head>:<rest>` (`Janus:T_u` → `Janus`), if it has one.
pub fn row_qualifier(row: &str) -> Option<&str> {
    row.split_once(':').map(|(head, _)| head)
}

/// The column of a key. The quantities the judgement and the print checks treat apart are
/// variants; any other column (`Analytical 1`, `Janus`, `value_at_J2000`) is kept by name.
/// Two columns are equal when their names are ([`Column::Named`]`("phase")` is
/// [`Column::Phase`]).
#[derive(Debug, Clone)]
pub enum Column {
    /// The amplitude of a term of a series.
    Amplitude,
    /// The phase at J2000 of a term, in degrees.
    Phase,
    /// The period of a term.
    Period,
    /// The frequency of a proper mode.
    Frequency,
    /// Any other column, by name.
    Named(String),
}

impl Column {
    const SPECIAL: [Column; 4] = [
        Column::Amplitude,
        Column::Phase,
        Column::Period,
        Column::Frequency,
    ];

    /// The column named `text` (non-empty, no `/`).
    pub fn parse(text: &str) -> Result<Column, KeyError> {
        if text.is_empty() || text.contains('/') {
            return Err(KeyError::Column {
                given: text.to_string(),
            });
        }
        Ok(Column::SPECIAL
            .into_iter()
            .find(|c| c.as_str() == text)
            .unwrap_or_else(|| Column::Named(text.to_string())))
    }

    pub fn as_str(&self) -> &str {
        match self {
            Column::Amplitude => "amplitude",
            Column::Phase => "phase",
            Column::Period => "period",
            Column::Frequency => "frequency",
            Column::Named(name) => name,
        }
    }
}

/// A column named in the code; a malformed name is a mistake of the code, and panics naming it.
impl From<&str> for Column {
    fn from(text: &str) -> Column {
        Column::parse(text).unwrap_or_else(|e| panic!("{e}"))
    }
}

impl From<String> for Column {
    fn from(text: String) -> Column {
        Column::from(text.as_str())
    }
}

impl From<&String> for Column {
    fn from(text: &String) -> Column {
        Column::from(text.as_str())
    }
}

impl From<&Column> for Column {
    fn from(column: &Column) -> Column {
        column.clone()
    }
}

impl fmt::Display for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl PartialEq for Column {
    fn eq(&self, other: &Column) -> bool {
        self.as_str() == other.as_str()
    }
}

impl Eq for Column {}

impl std::hash::Hash for Column {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.as_str().hash(state);
    }
}

impl PartialEq<str> for Column {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Column {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<String> for Column {
    fn eq(&self, other: &String) -> bool {
        self.as_str() == other
    }
}

impl PartialOrd for Column {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Column {
    fn cmp(&self, other: &Self) -> Ordering {
        self.as_str().cmp(other.as_str())
    }
}

impl Serialize for Column {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Column {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Column::parse(&text).map_err(serde::de::Error::custom)
    }
}

fn assert_name(what: &str, name: &str) {
    assert!(
        !name.is_empty() && !name.contains('/'),
        "{what} `{name}` of a result key is empty or holds a `/`"
    );
}

/// A parsed result key.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ResultKey {
    pub label: Label,
    /// Row name, or the integer combination of a term-table row (`1,-1,0`).
    pub row: String,
    pub column: Column,
    /// The part of the number's printed error bar this key names, if it names one.
    pub bar: Option<BarPart>,
}

impl ResultKey {
    /// The key `<label>/<row>/<column>`; a row that is empty or holds a `/` is a mistake of the
    /// code that names it, and panics.
    pub fn new(label: Label, row: impl AsRef<str>, column: impl Into<Column>) -> Self {
        let row = row.as_ref();
        assert_name("row", row);
        ResultKey {
            label,
            row: row.to_string(),
            column: column.into(),
            bar: None,
        }
    }

    /// The key of the part `bar` of this number's printed error bar.
    pub fn with_bar(&self, bar: BarPart) -> Self {
        ResultKey {
            bar: Some(bar),
            ..self.clone()
        }
    }

    /// Label, row, column and bar: ordered so, the keys sort by label first, then by row, column
    /// and bar (`tab:a/x/y` before `tab:a-b/x/y`, which the text order puts after it).
    pub fn parts(&self) -> (&Label, &str, &Column, Option<BarPart>) {
        (&self.label, &self.row, &self.column, self.bar)
    }

    /// The head of the row, `Janus` in `Janus:T_u`.
    pub fn row_qualifier(&self) -> Option<&str> {
        row_qualifier(&self.row)
    }

    /// Every bar of this number (`<key>/sigma`, `…/plus`, `…/minus`) and the number itself.
    pub fn prefix(&self) -> KeyPrefix {
        KeyPrefix {
            label: self.label.clone(),
            row: Some(self.row.clone()),
            column: Some(self.column.clone()),
            bars_only: false,
        }
    }

    /// The printed bars of this number (`<key>/sigma`, `…/plus`, `…/minus`), not the number.
    pub fn bars(&self) -> KeyPrefix {
        KeyPrefix {
            bars_only: true,
            ..self.prefix()
        }
    }
}

impl FromStr for ResultKey {
    type Err = KeyError;
    fn from_str(text: &str) -> Result<Self, KeyError> {
        let error = || KeyError::Key {
            given: text.to_string(),
        };
        let mut parts = text.splitn(4, '/');
        let (Some(label), Some(row), Some(column)) = (parts.next(), parts.next(), parts.next()) else {
            return Err(error());
        };
        if row.is_empty() || column.is_empty() {
            return Err(error());
        }
        let bar = match parts.next() {
            None => None,
            Some(part) => Some(BarPart::parse(part).ok_or_else(error)?),
        };
        Ok(ResultKey {
            label: Label::parse(label).map_err(|_| error())?,
            row: row.to_string(),
            column: Column::parse(column).map_err(|_| error())?,
            bar,
        })
    }
}

/// The key's text; a width (`{:<60}`) pads the whole key.
impl fmt::Display for ResultKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if f.width().is_some() || f.precision().is_some() {
            let text: Vec<u8> = self.text_bytes().collect();
            return f.pad(&String::from_utf8_lossy(&text));
        }
        write!(f, "{}/{}/{}", self.label.as_str(), self.row, self.column.as_str())?;
        match self.bar {
            Some(bar) => write!(f, "/{}", bar.as_str()),
            None => Ok(()),
        }
    }
}

impl PartialOrd for ResultKey {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The order of the keys' text (`tab:a/x/y` after `tab:a-b/x/y`, as `/` sorts after `-`).
impl Ord for ResultKey {
    fn cmp(&self, other: &Self) -> Ordering {
        self.text_bytes().cmp(other.text_bytes())
    }
}

impl ResultKey {
    /// The bytes of the key's text, without building it.
    fn text_bytes(&self) -> impl Iterator<Item = u8> + '_ {
        let slash = std::iter::once(b'/');
        let bar = self
            .bar
            .into_iter()
            .flat_map(|b| std::iter::once(b'/').chain(b.as_str().bytes()));
        self.label
            .as_str()
            .bytes()
            .chain(slash.clone())
            .chain(self.row.bytes())
            .chain(slash)
            .chain(self.column.as_str().bytes())
            .chain(bar)
    }
}

impl Serialize for ResultKey {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for ResultKey {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// The keys an artifact declares together (owed, quoted, beyond the paper): every key of a label
/// (`tab:propmod/`), of a label and row (`text:swap/transition/`), or one number and its printed
/// bars (`tab:propmod/lambda_J/JSP2008`).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct KeyPrefix {
    pub label: Label,
    pub row: Option<String>,
    /// Only with a row.
    pub column: Option<Column>,
    /// Only with a column: the printed bars of the number and not the number itself
    /// (`tab:uncert/gamma/Janus/`).
    pub bars_only: bool,
}

impl KeyPrefix {
    /// Whether `key` is one of the keys declared.
    pub fn matches(&self, key: &ResultKey) -> bool {
        self.label == key.label
            && self.row.as_ref().is_none_or(|r| *r == key.row)
            && self.column.as_ref().is_none_or(|c| *c == key.column)
            && (!self.bars_only || key.bar.is_some())
    }

    /// How narrow the declaration is (1 a label, 2 a row, 3 a number, 4 its bars): the
    /// narrowest declaration that matches a key is the one that speaks for it.
    pub fn depth(&self) -> usize {
        1 + usize::from(self.row.is_some()) + usize::from(self.column.is_some()) + usize::from(self.bars_only)
    }
}

impl FromStr for KeyPrefix {
    type Err = KeyError;
    /// `<label>/`, `<label>/<row>/`, `<label>/<row>/<column>` or `<label>/<row>/<column>/`.
    fn from_str(text: &str) -> Result<Self, KeyError> {
        let error = || KeyError::Prefix {
            given: text.to_string(),
        };
        let parts: Vec<&str> = text.split('/').collect();
        let label = Label::parse(parts[0]).map_err(|_| error())?;
        let name = |s: &str| (!s.is_empty()).then(|| s.to_string());
        match parts[1..] {
            [""] => Ok(label.all_keys()),
            [row, ""] => Ok(KeyPrefix {
                row: Some(name(row).ok_or_else(error)?),
                ..label.all_keys()
            }),
            [row, column] => Ok(KeyPrefix {
                row: Some(name(row).ok_or_else(error)?),
                column: Some(Column::parse(column).map_err(|_| error())?),
                ..label.all_keys()
            }),
            [row, column, ""] => Ok(KeyPrefix {
                row: Some(name(row).ok_or_else(error)?),
                column: Some(Column::parse(column).map_err(|_| error())?),
                bars_only: true,
                ..label.all_keys()
            }),
            _ => Err(error()),
        }
    }
}

impl fmt::Display for KeyPrefix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.row, &self.column) {
            (None, _) => write!(f, "{}/", self.label),
            (Some(row), None) => write!(f, "{}/{row}/", self.label),
            (Some(row), Some(column)) if self.bars_only => write!(f, "{}/{row}/{column}/", self.label),
            (Some(row), Some(column)) => write!(f, "{}/{row}/{column}", self.label),
        }
    }
}

impl From<ResultKey> for KeyPrefix {
    fn from(key: ResultKey) -> KeyPrefix {
        key.prefix()
    }
}

impl From<&ResultKey> for KeyPrefix {
    fn from(key: &ResultKey) -> KeyPrefix {
        key.prefix()
    }
}

impl From<&Label> for KeyPrefix {
    fn from(label: &Label) -> KeyPrefix {
        label.all_keys()
    }
}

/// A prefix written in the code (`"text:inversion/"`); a malformed one panics naming it.
impl From<&str> for KeyPrefix {
    fn from(text: &str) -> KeyPrefix {
        text.parse().unwrap_or_else(|e| panic!("{e}"))
    }
}

impl From<String> for KeyPrefix {
    fn from(text: String) -> KeyPrefix {
        KeyPrefix::from(text.as_str())
    }
}

impl Serialize for KeyPrefix {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for KeyPrefix {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// A key written in the code as text (`"tab:lapla/Saturn/a"`) or built typed; a malformed text
/// is a mistake of the code, and panics naming it.
pub trait IntoResultKey {
    fn into_result_key(self) -> ResultKey;
}

impl IntoResultKey for ResultKey {
    fn into_result_key(self) -> ResultKey {
        self
    }
}

impl IntoResultKey for &ResultKey {
    fn into_result_key(self) -> ResultKey {
        self.clone()
    }
}

impl IntoResultKey for &str {
    fn into_result_key(self) -> ResultKey {
        self.parse().unwrap_or_else(|e| panic!("{e}"))
    }
}

impl IntoResultKey for String {
    fn into_result_key(self) -> ResultKey {
        self.as_str().into_result_key()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_and_print_back() {
        for text in [
            "tab:propmod/phi/frequency",
            "tab:smajan/1,-1,-1/amplitude",
            "text:drift/Janus:e/value_at_J2000",
            "tab:uncert/gamma/Epimetheus/plus",
            "text:drift/Janus:e/value_at_J2000/sigma",
            "fig01/x/y",
        ] {
            let key: ResultKey = text.parse().unwrap();
            assert_eq!(key.to_string(), text);
        }
        let key: ResultKey = "tab:compamplibra/Epimetheus:gamma/Analytical 1".parse().unwrap();
        assert_eq!(
            (key.label.as_str(), key.row.as_str(), key.column.as_str()),
            ("tab:compamplibra", "Epimetheus:gamma", "Analytical 1")
        );
        assert_eq!(key.row_qualifier(), Some("Epimetheus"));
        let bar: ResultKey = "tab:uncert/gamma/Janus/sigma".parse().unwrap();
        assert_eq!(bar.bar, Some(BarPart::Sigma));
        assert_eq!(
            bar,
            Label::new("tab:uncert")
                .key("gamma", "Janus")
                .with_bar(BarPart::Sigma)
        );
        for bad in [
            "",
            "tab:x",
            "tab:x/row",
            "tab:x//col",
            "/r/c",
            "tab:x/r/c/d",
            "tab:x/r/c/sigma/plus",
            "table:x/r/c",
            "tab:/r/c",
        ] {
            assert!(bad.parse::<ResultKey>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_label_is_parsed_once_into_its_kind() {
        assert_eq!(Label::new("tab:smajan").kind(), LabelKind::Table);
        assert_eq!(Label::new("fig:errepime").kind(), LabelKind::Figure);
        assert_eq!(Label::new("fig01").kind(), LabelKind::Figure);
        let text = Label::new("text:drift");
        assert!(text.is_text() && !text.is_table());
        assert_eq!(text.topic(), Some("drift"));
        for bad in ["tab:", "figure", "fig0a", "text", "skipped", "tab:a/b"] {
            assert!(Label::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_judged_columns_are_variants_and_any_other_is_kept_by_name() {
        assert_eq!(Column::parse("phase").unwrap(), Column::Phase);
        assert_eq!(Column::parse("amplitude").unwrap(), Column::Amplitude);
        assert_eq!(Column::parse("Phase").unwrap(), Column::Named("Phase".into()));
        assert!(Column::parse("").is_err() && Column::parse("a/b").is_err());
        let json = serde_json::to_string(&Column::Period).unwrap();
        assert_eq!(json, "\"period\"");
        assert_eq!(serde_json::from_str::<Column>(&json).unwrap(), Column::Period);
    }

    #[test]
    fn keys_sort_by_their_parts_on_request() {
        let (a, b): (ResultKey, ResultKey) = ("tab:a/x/y".parse().unwrap(), "tab:a-b/x/y".parse().unwrap());
        assert!(a > b && a.parts() < b.parts());
        let bar = a.with_bar(BarPart::Sigma);
        assert!(a.parts() < bar.parts() && bar.parts() < a.with_bar(BarPart::Plus).parts());
    }

    #[test]
    fn a_width_pads_the_whole_key() {
        let key: ResultKey = "tab:a/x/y/sigma".parse().unwrap();
        assert_eq!(format!("[{key:<18}]"), "[tab:a/x/y/sigma   ]");
        assert_eq!(format!("[{:>7}]", Label::new("tab:a")), "[  tab:a]");
        assert_eq!(format!("[{:<6}]", Column::Phase), "[phase ]");
    }

    #[test]
    fn keys_sort_as_their_text() {
        let mut keys: Vec<ResultKey> = ["tab:a/x/y", "tab:a-b/x/y", "tab:a/x/amplitude", "tab:a/x/Amp"]
            .iter()
            .map(|t| t.parse().unwrap())
            .collect();
        keys.sort();
        let mut texts = vec!["tab:a/x/y", "tab:a-b/x/y", "tab:a/x/amplitude", "tab:a/x/Amp"];
        texts.sort();
        assert_eq!(keys.iter().map(ToString::to_string).collect::<Vec<_>>(), texts);
    }

    #[test]
    fn prefixes_match_their_label_row_or_number_and_print_back() {
        let key: ResultKey = "text:swap/transition/duration_months".parse().unwrap();
        for (text, depth, matches) in [
            ("text:swap/", 1, true),
            ("text:swap/transition/", 2, true),
            ("text:swap/transition/duration_months", 3, true),
            ("text:swap/Janus/", 2, false),
            ("text:drift/", 1, false),
            ("text:swap/transition/duration_months/", 4, false),
        ] {
            let prefix: KeyPrefix = text.parse().unwrap();
            assert_eq!(prefix.to_string(), text);
            assert_eq!(prefix.depth(), depth, "{text}");
            assert_eq!(prefix.matches(&key), matches, "{text}");
        }
        assert!(key.prefix().matches(&key.with_bar(BarPart::Plus)));
        assert!(key.bars().matches(&key.with_bar(BarPart::Plus)) && !key.bars().matches(&key));
        for bad in [
            "text:swap",
            "text:swap//",
            "text:swap/a/b/c",
            "text:swap/a/b/c/",
            "swap/",
        ] {
            assert!(bad.parse::<KeyPrefix>().is_err(), "{bad}");
        }
    }
}
