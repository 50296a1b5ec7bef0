//! Progress on stderr for long work (issue 14): a bar for the bench's runs, a spinner with the
//! elapsed time for a map's preparation. Both are hidden when stderr is not a terminal, so
//! logs, pipes and `--json -` output never see them.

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
