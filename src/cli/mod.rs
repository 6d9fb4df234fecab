//! The command line: `granular-gas [flags]` opens the interactive window;
//! `granular-gas <subcommand> [flags]` runs a headless job.
//!
//! Exit status: 0 success; 2 bad input (a parameter out of range, an unknown
//! preset, an unwritable or unreadable file); 3 the run stopped on a
//! detected failure of the physics (runaway heating, inelastic collapse).

pub mod args;
mod bench;
mod calibrate;
mod figures;
#[cfg(feature = "gui")]
mod gui;
mod progress;
mod run;
#[cfg(feature = "gui")]
mod snapshot;
mod tradeoff;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use args::SimArgs;

/// Event-driven simulation of a 2D granular gas of inelastic hard disks with
/// multiplicative driving (Cafiero, Luding & Herrmann, PRL 84, 6014 (2000)).
#[derive(Parser, Debug)]
#[command(
    name = "granular-gas",
    version,
    about,
    long_about = "Event-driven simulation of a 2D granular gas of inelastic hard disks with \
multiplicative driving (Cafiero, Luding & Herrmann, PRL 84, 6014 (2000)).\n\n\
Without a subcommand it opens the interactive window (the flags below set its first run); \
with one it runs a headless job.",
    args_conflicts_with_subcommands = true,
    allow_negative_numbers = true
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[cfg(feature = "gui")]
    #[command(flatten)]
    gui: gui::GuiArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one simulation (equilibrate, switch on dissipation and driving,
    /// measure) and print what it measured
    #[command(allow_negative_numbers = true)]
    Run(Box<run::RunArgs>),
    /// Measure the engine's speed on standard scenes
    #[command(allow_negative_numbers = true)]
    Bench(bench::BenchArgs),
    /// Render a PNG snapshot of the gas (simulated now, or from a saved state)
    #[cfg(feature = "gui")]
    #[command(allow_negative_numbers = true)]
    Snapshot(Box<snapshot::SnapshotArgs>),
    /// Render a PNG snapshot of the gas (not in this build: it has no renderer)
    #[cfg(not(feature = "gui"))]
    #[command(disable_help_flag = true)]
    Snapshot {
        /// Ignored: the build has no renderer.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        rest: Vec<String>,
    },
    /// Reproduce the paper's measurements: ensembles, fits, charts (resumable, shardable)
    Figures(figures::FiguresArgs),
    /// Chart speed against accuracy: mean-field theory, the event-driven engine over its
    /// settings and a soft-disk integrator, against a converged reference
    Tradeoff(tradeoff::TradeoffArgs),
    /// Calibrate the stationarity test: its false alarms and detections on synthetic
    /// series with a known answer and on an elastic gas, stationary by construction
    Calibrate(calibrate::CalibrateArgs),
    /// List the presets named after the paper's figures
    Presets,
}

/// What a build without the renderer and the window says about itself.
#[cfg(not(feature = "gui"))]
pub const HEADLESS: &str = "it was built with --no-default-features (no `gui` feature); \
    build with the default features for the window, snapshots and bench --render";

/// A failure, with the exit status it maps to.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: exit status 2.
    Input(String),
    /// The physics stopped the run: exit status 3.
    Stopped(String),
}

impl Failure {
    fn report(&self) -> ExitCode {
        match self {
            Failure::Input(m) => {
                eprintln!("error: {m}");
                ExitCode::from(2)
            }
            Failure::Stopped(m) => {
                eprintln!("run stopped: {m}");
                ExitCode::from(3)
            }
        }
    }
}

/// Parses the command line and runs the subcommand.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        #[cfg(feature = "gui")]
        None => gui::gui(&cli.gui),
        #[cfg(not(feature = "gui"))]
        None => Err(Failure::Input(format!(
            "this build has no window: {HEADLESS}; the subcommands run, figures, tradeoff, bench \
             and presets work headless (see --help)"
        ))),
        Some(command) => match command {
            Command::Run(a) => run::run(&a),
            Command::Bench(a) => bench::bench(&a),
            #[cfg(feature = "gui")]
            Command::Snapshot(a) => snapshot::snapshot(&a),
            #[cfg(not(feature = "gui"))]
            Command::Snapshot { .. } => Err(Failure::Input(format!(
                "snapshot needs the renderer, which this build lacks: {HEADLESS}"
            ))),
            Command::Figures(a) => figures::figures(&a),
            Command::Tradeoff(a) => tradeoff::tradeoff(&a),
            Command::Calibrate(a) => calibrate::calibrate(&a),
            Command::Presets => {
                print!("{}", args::preset_table());
                Ok(())
            }
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.report(),
    }
}
