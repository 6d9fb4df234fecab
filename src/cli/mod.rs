//! The command line: `granular-gas [flags]` opens the interactive window;
//! `granular-gas <subcommand> [flags]` runs a headless job.
//!
//! Exit status: 0 success; 2 bad input (a parameter out of range, an unknown
//! preset, an unwritable or unreadable file); 3 the run stopped on a
//! detected failure of the physics (runaway heating, inelastic collapse).

pub mod args;
mod bench;
mod figures;
mod gui;
mod progress;
mod run;
mod snapshot;
mod tradeoff;

pub use snapshot::encode_png;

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
    #[command(allow_negative_numbers = true)]
    Snapshot(Box<snapshot::SnapshotArgs>),
    /// Reproduce the paper's measurements: ensembles, fits, charts (resumable, shardable)
    Figures(figures::FiguresArgs),
    /// Chart speed against accuracy: mean-field theory, the event-driven engine over its
    /// settings and a soft-disk integrator, against a converged reference
    Tradeoff(tradeoff::TradeoffArgs),
    /// List the presets named after the paper's figures
    Presets,
}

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
        None => gui::gui(&cli.gui),
        Some(command) => match command {
            Command::Run(a) => run::run(&a),
            Command::Bench(a) => bench::bench(&a),
            Command::Snapshot(a) => snapshot::snapshot(&a),
            Command::Figures(a) => figures::figures(&a),
            Command::Tradeoff(a) => tradeoff::tradeoff(&a),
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
