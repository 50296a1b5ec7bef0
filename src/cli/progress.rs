//! Progress on stderr for long work (issue 14): a bar for the bench's runs; a spinner with the
//! elapsed time naming the running step of a map's preparation, then of the query's stages.
//! Both are hidden when stderr is not a terminal, so logs, pipes and `--json -` output never
//! see them.

use std::io::IsTerminal;
use std::time::Duration;

/// A bar over `n` bench runs.
pub(super) fn bar(n: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{elapsed_precise} [{bar:40}] {pos}/{len} runs, eta {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// A spinner saying `what` is being done, ticking on its own thread; `finish_and_clear` it.
pub(super) fn spinner(what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let spinner = indicatif::ProgressBar::new_spinner();
    if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})") {
        spinner.set_style(style);
    }
    spinner.set_message(what.to_string());
    spinner.enable_steady_tick(Duration::from_millis(120));
    spinner
}

/// Passes a query's stages on to `inner` and names the running one on `spinner`.
pub(super) struct StageProgress<'a> {
    pub spinner: &'a indicatif::ProgressBar,
    pub inner: &'a mut dyn crate::pipeline::Observer,
}

impl crate::pipeline::Observer for StageProgress<'_> {
    fn wants_history(&self) -> bool {
        self.inner.wants_history()
    }

    fn starting(&mut self, stage: crate::pipeline::Stage) {
        self.spinner.set_message(stage.describe());
        self.inner.starting(stage);
    }

    fn observe(&mut self, event: crate::pipeline::StageEvent<'_>) {
        self.inner.observe(event);
    }
}
