//! The command-line tool: argument definitions and the subcommands. The
//! binary (`src/main.rs`) only parses arguments and reports errors.

mod bench;
mod solve;
mod trajectory;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Exit status: every line solved.
pub const EXIT_OK: u8 = 0;
/// Exit status: at least one line produced an error record.
pub const EXIT_RECORD_ERRORS: u8 = 1;
/// Exit status: bad arguments, or the input could not be read.
pub const EXIT_USAGE: u8 = 2;

/// Exact minimum-time trajectories under ||a|| <= rbar (Feng & Krogh).
#[derive(Debug, Parser)]
#[command(name = "tangent", version, about, long_about = None, after_help = "Exit status: 0 all lines solved, 1 some lines were error records, 2 usage or I/O error.")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a batch: JSON lines {"w0":[..],"z0":[..],"rbar":r,"id":..} in,
    /// one result or error record a line out, in order.
    Solve {
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Solve one problem and print its trajectory as JSON lines.
    Trajectory {
        /// Initial position relative to the goal, comma-separated (n = 1..3).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        w0: Vec<f64>,
        /// Initial velocity, comma-separated.
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        z0: Vec<f64>,
        /// Acceleration bound (> 0).
        #[arg(long)]
        rbar: f64,
        /// Samples per second.
        #[arg(long, default_value_t = 2.0)]
        rate: f64,
    },
    /// Time the solver on seeded random 3-D moves (w0, z0 uniform in [-1, 1]^3,
    /// rbar = 2, splitmix64) and print one JSON object.
    Bench {
        /// Number of cases.
        #[arg(long, default_value_t = 100_000)]
        n: usize,
        /// Seed of the generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

/// Errors that end a command (usage or I/O); printed on one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// The input file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The path (or `<stdin>`).
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Output could not be written.
    #[error("cannot write output: {0}")]
    Write(#[from] std::io::Error),
    /// A single-problem command could not solve its problem.
    #[error("{0}")]
    Solve(#[from] crate::SolveError),
    /// An argument is out of range.
    #[error("{0}")]
    Argument(String),
}

/// Runs a parsed command; returns the exit status.
pub fn run(cli: Cli) -> Result<u8, CliError> {
    match cli.command {
        Command::Solve { file, threads } => solve::run(file.as_deref(), threads),
        Command::Trajectory { w0, z0, rbar, rate } => trajectory::run(&w0, &z0, rbar, rate),
        Command::Bench { n, seed } => bench::run(n, seed),
    }
}
