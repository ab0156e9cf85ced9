//! Shared by the many-run subcommands: a progress bar that shows only on a terminal, and the
//! rayon pool of `-j N` threads.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A progress bar of `len` steps on stderr when it is a terminal, hidden otherwise (so logs and
/// pipes get no control characters).
pub fn bar(len: u64, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{per_sec}} eta {{eta}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        pb.set_style(style);
    }
    pb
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
