//! The opening of a notebook: its first cell's choices (orbit source, parameter file, published
//! directory, cache) turned into the report's [`Pipeline`], and one section run as the report runs
//! it (the stage's artifacts, the published labels the report places in the section, and the
//! comparison rows of those labels).
//!
//! Nothing here computes the paper: the pipeline does. This only spares each notebook the same
//! fifteen lines of set-up, so that a notebook opens with the library's calls.

use crate::cache::Cache;
use crate::comparison::{CompareError, ComparisonRow};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::published::{load_published_dir, PublishedError, PublishedSet};
use crate::params::{Parameters, ParamsError};
use crate::pipeline::ephemeris::EphemerisChoiceError;
use crate::pipeline::{EphemerisChoice, Pipeline, StageError, StageId};
use std::time::Instant;

/// What the first cell of a notebook chooses.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NotebookChoices {
    /// `"builtin"` (the N-body ephemeris) or `"horizons:DIR"` (HORIZONS vector tables in DIR).
    pub ephemeris_source: String,
    /// `None`: the paper's inputs (`data/parameters.toml`, built into the library).
    pub parameters_file: Option<String>,
    /// The published tables, read only for the comparisons.
    pub published_dir: String,
    /// Read and write the report's on-disk stage cache.
    pub use_report_cache: bool,
}

/// Errors of opening a notebook or running its section, each naming the choice at fault.
#[derive(Debug, thiserror::Error)]
pub enum NotebookError {
    #[error("parameter file {path}")]
    Parameters {
        path: String,
        #[source]
        source: ParamsError,
    },
    #[error("the built-in parameters (data/parameters.toml)")]
    DefaultParameters(#[source] ParamsError),
    #[error("ephemeris_source")]
    Ephemeris(#[from] EphemerisChoiceError),
    #[error("published_dir {dir}")]
    Published {
        dir: String,
        #[source]
        source: PublishedError,
    },
    #[error("the stage of section {section:?}")]
    Stage {
        section: Section,
        #[source]
        source: StageError,
    },
    #[error("the comparison of section {section:?}")]
    Compare {
        section: Section,
        #[source]
        source: CompareError,
    },
}

/// A notebook's inputs and the report's pipeline built on them.
pub struct NotebookSession {
    pub params: Parameters,
    pub ephemeris: EphemerisChoice,
    pub published: PublishedSet,
    pub pipeline: Pipeline,
}

/// One section as the report runs it.
pub struct SectionRun {
    /// The stage's artifacts (from the cache when the report has run with the same inputs).
    pub artifacts: Vec<Artifact>,
    /// The published labels the report places in the section.
    pub labels: Vec<String>,
    /// The report's comparison rows of those labels.
    pub rows: Vec<ComparisonRow>,
    /// Wall time of the stage, seconds.
    pub elapsed_s: f64,
}

impl NotebookSession {
    /// Reads the parameters and the published tables and builds the pipeline.
    pub fn open(choices: &NotebookChoices) -> Result<Self, NotebookError> {
        let params = match &choices.parameters_file {
            Some(path) => Parameters::from_toml_file(path).map_err(|source| NotebookError::Parameters {
                path: path.clone(),
                source,
            })?,
            None => Parameters::paper_default().map_err(NotebookError::DefaultParameters)?,
        };
        let ephemeris: EphemerisChoice = choices.ephemeris_source.parse()?;
        let published =
            load_published_dir(&choices.published_dir).map_err(|source| NotebookError::Published {
                dir: choices.published_dir.clone(),
                source,
            })?;
        let cache = if choices.use_report_cache {
            Cache::in_directory(Cache::default_directory(), false)
        } else {
            Cache::disabled()
        };
        let pipeline = Pipeline::new(params.clone(), ephemeris.clone(), cache);
        Ok(NotebookSession {
            params,
            ephemeris,
            published,
            pipeline,
        })
    }

    /// The session's parts, for a notebook that keeps them as separate variables.
    pub fn into_parts(self) -> (Parameters, EphemerisChoice, PublishedSet, Pipeline) {
        (self.params, self.ephemeris, self.published, self.pipeline)
    }
}

impl SectionRun {
    /// The artifacts of `stages` (in order), compared over the labels the report places in
    /// `section`, as the report compares them. A cell that repeats the value of another
    /// table gets the provenance `repeat` only when the stage of that table is among `stages`
    /// (the validations repeat the rotation's tables, the discussion both).
    pub fn of(
        pipeline: &Pipeline,
        published: &PublishedSet,
        section: Section,
        stages: &[StageId],
    ) -> Result<Self, NotebookError> {
        let timer = Instant::now();
        let mut artifacts = Vec::new();
        for &stage in stages {
            let produced = pipeline
                .artifacts(stage)
                .map_err(|source| NotebookError::Stage { section, source })?;
            artifacts.extend_from_slice(produced);
        }
        let elapsed_s = timer.elapsed().as_secs_f64();
        let labels = super::section_labels(published, section);
        let rows = super::compared_rows(published, &artifacts, &labels, section)
            .map_err(|source| NotebookError::Compare { section, source })?;
        Ok(SectionRun {
            artifacts,
            labels,
            rows,
            elapsed_s,
        })
    }

    /// The stage's time, the labels compared and the count of each status, one line each.
    pub fn summary_text(&self) -> String {
        format!(
            "stage: {:.1} s, {} artifacts\nlabels: {:?}\n{}",
            self.elapsed_s,
            self.artifacts.len(),
            self.labels,
            super::status_counts_text(&self.rows)
        )
    }

    /// Prints [`SectionRun::summary_text`] and hands the run on.
    pub fn show_summary(self) -> Self {
        print!("{}", self.summary_text());
        self
    }

    /// The artifacts, the labels and the comparison rows.
    pub fn into_parts(self) -> (Vec<Artifact>, Vec<String>, Vec<ComparisonRow>) {
        (self.artifacts, self.labels, self.rows)
    }
}

/// Where an input of a notebook's first cell comes from: the user's override or the section-2
/// result.
pub fn input_source(overridden: bool) -> &'static str {
    if overridden {
        "your override"
    } else {
        "section 2"
    }
}

/// A number in scientific notation with `digits` decimals, or a dash when there is none.
pub fn scientific_or_dash(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{v:.digits$e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's inputs on the built-in ephemeris, from the crate root, without the cache.
    fn paper_choices() -> NotebookChoices {
        NotebookChoices {
            ephemeris_source: "builtin".into(),
            parameters_file: None,
            published_dir: "data/published".into(),
            use_report_cache: false,
        }
    }

    /// The error of opening a session on `choices`, which must fail.
    fn opening_error(choices: &NotebookChoices) -> NotebookError {
        NotebookSession::open(choices)
            .err()
            .expect("these choices must be refused")
    }

    #[test]
    fn a_missing_parameter_file_is_named_in_the_error() {
        let error = opening_error(&NotebookChoices {
            parameters_file: Some("no/such/parameters.toml".into()),
            ..paper_choices()
        });
        assert!(error.to_string().contains("no/such/parameters.toml"), "{error}");
    }

    #[test]
    fn a_bad_ephemeris_source_and_a_bad_published_dir_are_refused() {
        let bad_source = NotebookChoices {
            ephemeris_source: "moon-tables".into(),
            ..paper_choices()
        };
        assert!(matches!(opening_error(&bad_source), NotebookError::Ephemeris(_)));
        let error = opening_error(&NotebookChoices {
            published_dir: "no/such/dir".into(),
            ..paper_choices()
        });
        assert!(error.to_string().contains("no/such/dir"), "{error}");
    }

    #[test]
    fn the_inputs_section_compares_tab_param_as_the_report_does() {
        let session = NotebookSession::open(&paper_choices()).expect("the paper's inputs open");
        let run = SectionRun::of(
            &session.pipeline,
            &session.published,
            Section::Inputs,
            &[StageId::Inputs],
        )
        .expect("the inputs stage runs");
        assert!(run.summary_text().contains("tab:param"));
        // The table is headed by the paper's number, as in the report.
        let table =
            super::super::paper_table("tab:param", &run.rows, &session.published).expect("tab:param shows");
        let html = table.to_html().expect("the table renders");
        let number = crate::paper::catalog::paper_number("tab:param").expect("tab:param is numbered");
        assert!(
            html.contains(&format!("<h3>{number}. ")),
            "{}",
            &html[..html.len().min(400)]
        );
        assert!(run.labels.iter().any(|l| l == "tab:param"), "{:?}", run.labels);
        assert!(!run.rows.is_empty());
        assert!(run
            .rows
            .iter()
            .all(|r| run.labels.contains(&r.key.label.to_string())));
    }

    #[test]
    fn a_missing_number_is_a_dash() {
        assert_eq!(scientific_or_dash(None, 4), "—");
        assert_eq!(scientific_or_dash(Some(1234.5), 2), "1.23e3");
        assert_eq!(input_source(true), "your override");
    }
}
