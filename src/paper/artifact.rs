//! Artifacts: what each paper section regenerates. An artifact is one table, figure or
//! set of text numbers of the paper (keyed by its LaTeX label), holding the regenerated
//! values under the result keys `<label>/<row>/<column>` used by `data/published/`, the
//! rows for its CSV export, its figure data, and written notes (for instance why a value
//! deviates from the printed one). Artifacts never contain published numbers: the
//! comparison with `data/published/` is made afterwards, in `crate::comparison`.

use crate::key::{BarPart, IntoResultKey, KeyPrefix, Label, ResultKey};
use crate::units::Unit;
use serde::{Deserialize, Serialize};

/// The paper's sections, in order (also the `--only` names of the report).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Section {
    /// The inputs of the model: `tab:param`, the constants the paper does not print, the ephemeris.
    Inputs,
    OrbitalMotion,
    Rotation,
    Validations,
    Discussion,
    Appendix,
    Supplemental,
    /// What this project computes past the paper (its own numbering of tables and figures).
    BeyondPaper,
}

impl Section {
    pub const ALL: [Section; 8] = [
        Section::Inputs,
        Section::OrbitalMotion,
        Section::Rotation,
        Section::Validations,
        Section::Discussion,
        Section::Appendix,
        Section::Supplemental,
        Section::BeyondPaper,
    ];
    /// Name used on the command line and in file names.
    pub fn slug(self) -> &'static str {
        match self {
            Section::Inputs => "inputs",
            Section::OrbitalMotion => "orbital-motion",
            Section::Rotation => "rotation",
            Section::Validations => "validations",
            Section::Discussion => "discussion",
            Section::Appendix => "appendix",
            Section::Supplemental => "supplemental",
            Section::BeyondPaper => "beyond-paper",
        }
    }
    /// Heading as in the paper.
    pub fn title(self) -> &'static str {
        match self {
            Section::Inputs => "Inputs of the model",
            Section::OrbitalMotion => "2. An analysis of the orbital motion",
            Section::Rotation => "3. The rotation",
            Section::Validations => "3.5 Analytical validations",
            Section::Discussion => "4. Discussion",
            Section::Appendix => "Appendices A–C",
            Section::Supplemental => "Supplemental material",
            Section::BeyondPaper => "Beyond the paper",
        }
    }
    /// Parses a slug.
    pub fn from_slug(s: &str) -> Option<Section> {
        Section::ALL.into_iter().find(|x| x.slug() == s)
    }
}

/// One regenerated number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegeneratedValue {
    /// `<label>/<row>/<column>` (same key as the published value it answers).
    pub key: ResultKey,
    pub value: f64,
    /// Unit of `value` (the vocabulary of `data/published/`, [`Unit`]).
    pub unit: Unit,
    /// Written explanation of a deviation from the printed value, with the largest deviation
    /// it accounts for: a deviation beyond that range is unexplained.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explanation: Option<Explanation>,
    /// How far the rounding of the printed inputs moves this value, relative, measured in the
    /// run: added to the value's tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input_rounding_rel: Option<f64>,
    /// How far the value moves when the window of the run it was analysed on moves, relative,
    /// measured in the run: added to the value's tolerance beside the input rounding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_window_rel: Option<f64>,
}

/// Why a regenerated value may differ from the printed one, and by how much at most.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Explanation {
    /// The cause, in words (with the numbers it rests on).
    pub text: String,
    /// The largest relative deviation |x − p| / |p| this cause accounts for.
    pub covers_rel: f64,
    /// For a cause that is the spread between two readings of the same quantity: the other
    /// reading over ours. The cause then covers only a printed value between the two.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other_reading_ratio: Option<f64>,
    /// For the largest error of a representation: how the error and the signal's largest
    /// excursion respond to a free libration that our run does not hold (measured by a probe
    /// run). The comparison pairs it with an excursion the paper prints.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free_libration: Option<FreeLibrationResponse>,
    /// For a value that follows another printed quantity through a sensitivity measured in the
    /// run: the comparison carries that quantity's deviation from its print into this value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propagated: Option<Propagation>,
}

/// A value's dependence on another regenerated quantity, measured in the run: d ln(value) /
/// d ln(quantity at `from_key`). The comparison multiplies it by that quantity's relative
/// deviation from its own print; what remains of this value's deviation is judged with its
/// tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Propagation {
    pub from_key: ResultKey,
    pub log_sensitivity: f64,
}

/// How a signal of a rotation run answers a free libration added to it, measured by rerunning
/// the final run from a start tilted off the equilibrium by `probe_amplitude` (`tab:err`).
/// All quantities are in `unit`, the unit of the value the response is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FreeLibrationResponse {
    pub unit: Unit,
    /// The tilt of the probe, which is the amplitude of the free libration it starts.
    pub probe_amplitude: f64,
    /// Largest value of the signal minus its constant term, in our run.
    pub excursion: f64,
    /// Secant slope, from our run to the probe run, of the excursion against the free amplitude.
    pub excursion_per_amplitude: f64,
    /// Secant slope of the value (the largest error) against the free amplitude.
    pub value_per_amplitude: f64,
}

impl FreeLibrationResponse {
    /// The free amplitude that brings our excursion to `excursion` (same unit), if positive.
    pub fn amplitude_for_excursion(&self, excursion: f64) -> Option<f64> {
        let amplitude = (excursion - self.excursion) / self.excursion_per_amplitude;
        (amplitude.is_finite() && amplitude > 0.0).then_some(amplitude)
    }
}

impl Explanation {
    /// A remark that bounds no deviation (`covers_rel` 0): context for the reader, never a cause.
    pub fn remark(text: impl Into<String>) -> Self {
        Explanation {
            text: text.into(),
            covers_rel: 0.0,
            other_reading_ratio: None,
            free_libration: None,
            propagated: None,
        }
    }
    /// Whether the cause accounts for a printed value `published` against our `value` (both in
    /// the same unit) at relative deviation `relative`; a printed value stands for the interval
    /// of half a unit of its last digit, `printed_half_unit`, about it.
    pub fn covers(&self, value: f64, published: f64, relative: f64, printed_half_unit: f64) -> bool {
        let between = self.other_reading_ratio.is_none_or(|ratio| {
            let other = value * ratio;
            (value.min(other) - printed_half_unit..=value.max(other) + printed_half_unit).contains(&published)
        });
        relative <= self.covers_rel && between
    }
}

impl RegeneratedValue {
    /// The value at `key` (typed, or a key written in the code as text: a malformed text is a
    /// mistake of the code, and panics naming it).
    pub fn new(key: impl IntoResultKey, value: f64, unit: Unit) -> Self {
        RegeneratedValue {
            key: key.into_result_key(),
            value,
            unit,
            explanation: None,
            input_rounding_rel: None,
            analysis_window_rel: None,
        }
    }
    /// Attaches the relative change of the value that the rounding of the printed inputs makes,
    /// measured in the run (the comparison adds it to the tolerance).
    pub fn with_input_rounding(mut self, relative: f64) -> Self {
        self.input_rounding_rel = Some(relative);
        self
    }
    /// Attaches the relative change of the value when the window of the run it was analysed on
    /// moves, measured in the run (the comparison adds it to the tolerance).
    pub fn with_analysis_window(mut self, relative: f64) -> Self {
        self.analysis_window_rel = Some(relative);
        self
    }
    /// Attaches the cause of a deviation from the printed value and the largest relative
    /// deviation it accounts for (`covers_rel`, e.g. 0.01 for "up to 1 %"); the comparison
    /// counts a larger deviation as unexplained.
    pub fn because(mut self, covers_rel: f64, reason: impl Into<String>) -> Self {
        self.explanation = Some(Explanation {
            text: reason.into(),
            covers_rel,
            other_reading_ratio: None,
            free_libration: None,
            propagated: None,
        });
        self
    }
    /// Attaches a cause that is the spread between our value and `other_reading`, another
    /// reading of the same quantity (another convention the paper may have used, both measured
    /// here): it covers a printed value between the two, and nothing outside them.
    pub fn because_between(mut self, other_reading: f64, reason: impl Into<String>) -> Self {
        let ratio = other_reading / self.value;
        let covers_rel = if ratio.abs() >= 1.0 {
            1.0 - 1.0 / ratio.abs()
        } else {
            1.0 / ratio.abs() - 1.0
        };
        self.explanation = Some(Explanation {
            text: reason.into(),
            covers_rel,
            other_reading_ratio: Some(ratio),
            free_libration: None,
            propagated: None,
        });
        self
    }
    /// Attaches a dependence on another regenerated quantity (the key of its original cell) with
    /// the sensitivity d ln(value) / d ln(quantity) measured in the run; it bounds nothing by
    /// itself (see [`Propagation`]).
    pub fn propagated_from(
        mut self,
        from_key: impl IntoResultKey,
        log_sensitivity: f64,
        reason: impl Into<String>,
    ) -> Self {
        self.explanation = Some(Explanation {
            text: reason.into(),
            covers_rel: 0.0,
            other_reading_ratio: None,
            free_libration: None,
            propagated: Some(Propagation {
                from_key: from_key.into_result_key(),
                log_sensitivity,
            }),
        });
        self
    }
    /// Attaches a remark on the value that bounds no deviation (`covers_rel` 0): context for
    /// the reader, never a cause.
    pub fn noting(mut self, remark: impl Into<String>) -> Self {
        self.explanation = Some(Explanation::remark(remark));
        self
    }
    /// Attaches the measured response of the value to a free libration (see
    /// [`FreeLibrationResponse`]) to its explanation; a value without one gets an explanation
    /// that covers no deviation by itself (`covers_rel` 0).
    pub fn with_free_libration_response(
        mut self,
        response: FreeLibrationResponse,
        text: impl Into<String>,
    ) -> Self {
        let explanation = self.explanation.get_or_insert_with(|| Explanation {
            text: String::new(),
            covers_rel: 0.0,
            other_reading_ratio: None,
            free_libration: None,
            propagated: None,
        });
        let text = text.into();
        if explanation.text.is_empty() {
            explanation.text = text;
        } else {
            explanation.text = format!("{} {text}", explanation.text);
        }
        explanation.free_libration = Some(response);
        self
    }
}

/// A value the artifact cannot give yet, with the reason (e.g. the computation it waits for).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissingValue {
    /// A key, or a key prefix such as `tab:freqlib/` for a whole table.
    pub key_prefix: KeyPrefix,
    pub reason: String,
}

/// How a series is drawn. The renderer stacks them so that bands and bars lie under lines,
/// lines under markers, and [`SeriesStyle::Highlighted`] markers above everything.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum SeriesStyle {
    /// A polyline through the points.
    #[default]
    Line,
    /// Markers; a series of one point is a marked location, labelled with its name beside it.
    Points,
    /// Large outlined markers drawn above every other series (inputs or observations marked on
    /// computed curves).
    Highlighted,
    /// A filled band, `y` its lower edge and `upper` its upper edge at each `x` (the min–max
    /// envelope of a long sampled series).
    Band { upper: Vec<f64> },
    /// A histogram: `x` the centres of equal bins of width `width`, `y` the counts; filled as
    /// one outline.
    Bars { width: f64 },
    /// A vertical line across the panel at each `x` (`y` is ignored for the axis range), labelled
    /// with the series name at its top instead of in the legend.
    VerticalLine,
    /// An element of a schematic drawing (no legend): a stroke or the name written at the points.
    Sketch { stroke: SketchStroke, colour: usize },
}

/// The strokes of a schematic ([`SeriesStyle::Sketch`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SketchStroke {
    Solid,
    /// Hidden parts of a drawn solid.
    Dashed,
    /// A polyline ending with an arrowhead at its last point.
    Arrow,
    /// The series name written centred on its first point.
    Text,
    /// The series name written from its first point rightwards (a key line of the drawing).
    KeyText,
}

/// A series of a figure panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    #[serde(default)]
    pub style: SeriesStyle,
}

impl Series {
    /// A polyline.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: SeriesStyle::Line,
        }
    }
    /// Markers.
    pub fn points(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: SeriesStyle::Points,
        }
    }
    /// A filled band between `lower` and `upper`.
    pub fn band(name: impl Into<String>, x: Vec<f64>, lower: Vec<f64>, upper: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y: lower,
            style: SeriesStyle::Band { upper },
        }
    }
    /// True for a marker series ([`SeriesStyle::Points`] or [`SeriesStyle::Highlighted`]).
    pub fn is_markers(&self) -> bool {
        matches!(self.style, SeriesStyle::Points | SeriesStyle::Highlighted)
    }
}

/// How a panel is framed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PanelFrame {
    /// A chart: axes, grid and legend.
    #[default]
    Axes,
    /// A schematic: no axes, equal scales on x and y, no legend.
    Schematic,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    #[serde(default)]
    pub frame: PanelFrame,
}

/// Data of a figure (rendering is the report's business).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    pub panels: Vec<Panel>,
    /// Panels per row in the rendered figure.
    pub columns: usize,
}

/// A regenerated table in row form, for CSV export and display.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRows {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// One table, figure or group of text numbers of the paper, regenerated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Artifact {
    /// LaTeX label (`tab:propmod`, `fig:cs`) or `text:<topic>`.
    pub label: Label,
    pub title: String,
    pub section: Section,
    pub values: Vec<RegeneratedValue>,
    #[serde(default)]
    pub missing: Vec<MissingValue>,
    /// Printed values that the paper quotes from other works (observations, literature fits)
    /// rather than computes: shown beside our results, never regenerated. The reason names the
    /// source.
    #[serde(default)]
    pub quoted: Vec<MissingValue>,
    /// Key prefixes of regenerated values that go beyond the paper (no published counterpart:
    /// a Floquet column, full-model points of a figure): kept in the golden snapshot.
    #[serde(default)]
    pub beyond_paper: Vec<KeyPrefix>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<TableRows>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figure: Option<Figure>,
    /// Notes shown with the artifact (method, conventions found, caveats).
    #[serde(default)]
    pub notes: Vec<String>,
}

/// The label of an artifact that only declares values owed ([`Artifact::declarations`]).
const DECLARATIONS_LABEL: &str = "text:declarations";

impl Artifact {
    /// An artifact that regenerates nothing and only declares values owed (a report's sections
    /// without a stage, a notebook's labels that it does not compute): compared with the
    /// others, never shown.
    pub fn declarations(title: impl Into<String>, section: Section) -> Self {
        Artifact::new(Label::new(DECLARATIONS_LABEL), title, section)
    }

    /// Whether this artifact only declares values owed ([`Artifact::declarations`]).
    pub fn is_declarations(&self) -> bool {
        self.label == DECLARATIONS_LABEL
    }

    pub fn new(label: impl Into<Label>, title: impl Into<String>, section: Section) -> Self {
        Artifact {
            label: label.into(),
            title: title.into(),
            section,
            values: vec![],
            missing: vec![],
            quoted: vec![],
            beyond_paper: vec![],
            table: None,
            figure: None,
            notes: vec![],
        }
    }
    /// Adds a regenerated value.
    pub fn push(&mut self, value: RegeneratedValue) -> &mut Self {
        self.values.push(value);
        self
    }
    /// Adds the error bar of the value at `key`, an interval about it: its lower and upper bars
    /// (positive, in `unit`) as `key/minus` and `key/plus`, and their mean as `key/sigma`, so
    /// that whichever form the paper prints is judged; the parts it does not print are beyond the
    /// paper.
    pub fn push_interval_bars(&mut self, key: &ResultKey, unit: Unit, minus: f64, plus: f64) -> &mut Self {
        self.push(RegeneratedValue::new(key.with_bar(BarPart::Minus), minus, unit));
        self.push(RegeneratedValue::new(key.with_bar(BarPart::Plus), plus, unit));
        self.push(RegeneratedValue::new(
            key.with_bar(BarPart::Sigma),
            0.5 * (minus + plus),
            unit,
        ));
        self.beyond_paper.push(key.bars());
        self
    }
    /// Adds a symmetric error bar of the value at `key` (a formal 1σ, or the half range of a
    /// quantity over a run) as `key/sigma`, in `unit`.
    pub fn push_sigma(&mut self, key: &ResultKey, unit: Unit, sigma: f64) -> &mut Self {
        self.push(RegeneratedValue::new(key.with_bar(BarPart::Sigma), sigma, unit))
    }
    /// Declares values not produced yet.
    pub fn owe(&mut self, key_prefix: impl Into<KeyPrefix>, reason: impl Into<String>) -> &mut Self {
        self.missing.push(MissingValue {
            key_prefix: key_prefix.into(),
            reason: reason.into(),
        });
        self
    }
    /// Declares printed values quoted by the paper from another work (`source` names it):
    /// they are compared with nothing and counted apart (status `quoted`).
    pub fn quote(&mut self, key_prefix: impl Into<KeyPrefix>, source: impl Into<String>) -> &mut Self {
        self.quoted.push(MissingValue {
            key_prefix: key_prefix.into(),
            reason: source.into(),
        });
        self
    }
    /// Declares the values under `key_prefix` as going beyond the paper (nothing printed to
    /// compare them with).
    pub fn beyond_paper(&mut self, key_prefix: impl Into<KeyPrefix>) -> &mut Self {
        self.beyond_paper.push(key_prefix.into());
        self
    }
    /// Adds a note.
    pub fn note(&mut self, text: impl Into<String>) -> &mut Self {
        self.notes.push(text.into());
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cause_between_two_readings_covers_the_printed_values_between_them_only() {
        // Ours 2.0, the other reading 5.0: a printed value from 2 to 5 is covered.
        let value = RegeneratedValue::new("tab:k/r/c", 2.0, Unit::Km).because_between(5.0, "two readings");
        let e = value.explanation.unwrap();
        assert!((e.covers_rel - 0.6).abs() < 1e-15);
        let relative = |p: f64| ((2.0 - p) / p).abs();
        for p in [2.0, 3.0, 5.0] {
            assert!(e.covers(2.0, p, relative(p), 0.0), "{p}");
        }
        // Outside the span: below ours even where the relative deviation is smaller than
        // covers_rel, and beyond the other reading.
        assert!(relative(1.5) <= e.covers_rel && !e.covers(2.0, 1.5, relative(1.5), 0.0));
        assert!(!e.covers(2.0, 5.5, relative(5.5), 0.0));
        // The other way round (the other reading below ours): 2 → 0.8 covers 0.8..2 and its
        // reach is 2/0.8 − 1 = 1.5.
        let e = RegeneratedValue::new("tab:k/r/c", 2.0, Unit::Km)
            .because_between(0.8, "two readings")
            .explanation
            .unwrap();
        assert!((e.covers_rel - 1.5).abs() < 1e-12);
        assert!(e.covers(2.0, 1.0, 1.0, 0.0) && !e.covers(2.0, 3.0, 1.0 / 3.0, 0.0));
        // In another unit (the comparison converts ours; the ratio carries over): 2 km = 2000 m.
        let e = RegeneratedValue::new("tab:k/r/c", 2.0, Unit::Km)
            .because_between(5.0, "two readings")
            .explanation
            .unwrap();
        assert!(e.covers(2000.0, 4000.0, 0.5, 0.0) && !e.covers(2000.0, 6000.0, 2.0 / 3.0, 0.0));
    }
}
