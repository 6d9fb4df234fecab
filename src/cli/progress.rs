//! The progress line on stderr for long runs (shown after two seconds, on
//! a terminal only).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::experiment::run::{self, Progress, RunError, RunOutput};
use crate::physics::Params;

/// Runs `params` with a progress bar.
pub fn run_with_progress(params: &Params) -> Result<RunOutput, RunError> {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template(
            "{msg} [{bar:30}] {percent}% elapsed {elapsed}, about {eta} left",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let started = Instant::now();
    let show_after = Duration::from_secs(2);
    let mut shown = false;
    let t_end = params.t_end;
    let mut progress = |p: Progress| {
        if !shown && started.elapsed() > show_after && std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        let (msg, frac) = match p {
            Progress::Equilibrating(f) => (format!("equilibrating {:.0}%", 100.0 * f), 0.0),
            Progress::Running(t) => (format!("t = {t:.3} s of {t_end} s"), t / t_end),
        };
        bar.set_message(msg);
        bar.set_position((frac * 1000.0) as u64);
    };
    let out = run::run(params, &mut progress);
    bar.finish_and_clear();
    out
}
