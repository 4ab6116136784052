//! Progress reporting of the pipeline's long stages: indicatif bars on a terminal, nothing
//! otherwise (not a TTY, or `CI=true`). Computes nothing of the paper.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// Progress bars handed to the stages (or none).
#[derive(Debug, Clone)]
pub struct Progress {
    bars: Option<MultiProgress>,
}

impl Progress {
    /// Bars on stderr when it is a terminal and `CI` is not `true`.
    pub fn for_terminal() -> Self {
        let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
        if ci || !std::io::stderr().is_terminal() {
            Self::hidden()
        } else {
            Progress {
                bars: Some(MultiProgress::with_draw_target(ProgressDrawTarget::stderr())),
            }
        }
    }

    /// No bars.
    pub fn hidden() -> Self {
        Progress { bars: None }
    }

    /// Whether bars are drawn.
    pub fn is_visible(&self) -> bool {
        self.bars.is_some()
    }

    /// A bar of `total_steps` steps named `stage` (hidden when progress is hidden). Finish it
    /// with `finish_and_clear` or `finish_with_message`.
    pub fn bar(&self, stage: &str, total_steps: u64) -> ProgressBar {
        match &self.bars {
            None => ProgressBar::hidden(),
            Some(multi) => {
                let bar = multi.add(ProgressBar::new(total_steps));
                let style =
                    ProgressStyle::with_template("{prefix:>24} [{bar:30}] {pos}/{len} {elapsed} {msg}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar())
                        .progress_chars("=> ");
                bar.set_style(style);
                bar.set_prefix(stage.to_string());
                bar
            }
        }
    }
}
