//! Shared by the many-run subcommands: a progress bar that shows only on a terminal, and the
//! rayon pool of `-j N` threads.

use anyhow::{Context, Result};
use indicatif::{HumanDuration, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A progress bar of `len` steps on stderr when it is a terminal, hidden otherwise (so logs and
/// pipes get no control characters).
pub fn bar(len: u64, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{per_sec}} eta {{settled_eta}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        pb.set_style(style.with_key("settled_eta", settled_eta));
    }
    pb
}

/// The time left, once there is a rate to estimate it from: before the first step (and in the
/// first half second) indicatif's estimate is days, so "…" stands there.
fn settled_eta(state: &ProgressState, w: &mut dyn std::fmt::Write) {
    let _ = w.write_str(&eta_text(state.pos(), state.elapsed(), state.eta()));
}

fn eta_text(pos: u64, elapsed: Duration, eta: Duration) -> String {
    if pos == 0 || elapsed < Duration::from_millis(500) {
        "…".to_string()
    } else {
        HumanDuration(eta).to_string()
    }
}

/// A thread pool of `jobs` workers (default: rayon's, one per core).
pub fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(j) = jobs {
        if j == 0 {
            anyhow::bail!("-j must be at least 1");
        }
        b = b.num_threads(j);
    }
    b.build().context("cannot start the worker threads")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_eta_is_shown_before_there_is_a_rate() {
        let days = Duration::from_secs(2 * 86_400);
        assert_eq!(eta_text(0, Duration::from_secs(3), days), "…");
        assert_eq!(eta_text(5, Duration::from_millis(100), days), "…");
        assert_eq!(
            eta_text(5, Duration::from_secs(2), Duration::from_secs(42)),
            "42 seconds"
        );
    }
}
