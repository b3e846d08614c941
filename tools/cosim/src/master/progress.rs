//! The progress bar of a run.

use std::time::{Duration, Instant};

/// The progress bar on stderr (`indicatif`): shown only when enabled, stderr is a terminal and
/// the run has lasted over a second.
pub(super) struct Progress {
    on: bool,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    pub(super) fn new(enabled: bool) -> Progress {
        use std::io::IsTerminal;
        Progress {
            on: enabled && std::io::stderr().is_terminal(),
            start: Instant::now(),
            bar: None,
        }
    }

    pub(super) fn update(&mut self, done: u64, total: u64) {
        if !self.on {
            return;
        }
        if self.bar.is_none() && self.start.elapsed() < Duration::from_secs(1) {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let style = indicatif::ProgressStyle::with_template(
                "[{bar:40}] {percent:>3}%  {elapsed} elapsed, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("#>-");
            indicatif::ProgressBar::new(total)
                .with_style(style)
                .with_elapsed(self.start.elapsed())
        });
        bar.set_position(done);
    }

    pub(super) fn finish(&mut self) {
        // The summary line that follows says how long the run took.
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
