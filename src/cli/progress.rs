//! The progress line on stderr for long runs (shown after two seconds, on
//! a terminal only).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::experiment::run::Progress;

/// A progress bar that shows itself after two seconds, on a terminal.
pub struct Bar {
    bar: ProgressBar,
    started: Instant,
    /// When the bar last changed (it changes at most ten times a second:
    /// a run calls it at each of its samples).
    drawn: Option<Instant>,
    shown: bool,
    t_end: f64,
}

impl Bar {
    /// A hidden bar for a run to `t_end` (s).
    pub fn new(t_end: f64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(
                "{msg} [{bar:30}] {percent}% elapsed {elapsed}, about {eta} left",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        Bar {
            bar,
            started: Instant::now(),
            drawn: None,
            shown: false,
            t_end,
        }
    }

    /// Shows where the run is.
    pub fn update(&mut self, p: Progress) {
        if self
            .drawn
            .is_some_and(|t| t.elapsed() < Duration::from_millis(100))
        {
            return;
        }
        self.drawn = Some(Instant::now());
        if !self.shown
            && self.started.elapsed() > Duration::from_secs(2)
            && std::io::stderr().is_terminal()
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        let (msg, frac) = match p {
            Progress::Equilibrating(f) => (format!("equilibrating {:.0}%", 100.0 * f), 0.0),
            Progress::Running(t) => (format!("t = {t:.3} s of {} s", self.t_end), t / self.t_end),
        };
        self.bar.set_message(msg);
        self.bar.set_position((frac * 1000.0) as u64);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Runs `params` with a progress bar (for the pictures of `snapshot` and
/// the window's headless fallback).
#[cfg(feature = "gui")]
pub fn run_with_progress(
    params: &crate::physics::Params,
) -> Result<crate::experiment::run::RunOutput, crate::experiment::run::RunError> {
    let mut bar = Bar::new(params.t_end);
    let out = crate::experiment::run::run(params, &mut |p| bar.update(p));
    bar.finish();
    out
}
