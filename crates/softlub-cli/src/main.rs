//! The `softlub` command line.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd_units;

/// Soft-lubrication dynamics of a heavy cylinder near a compliant wall
/// (Salez & Mahadevan, J. Fluid Mech. 2015).
#[derive(Debug, Parser)]
#[command(name = "softlub", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// SI inputs to epsilon, xi, kappa, scales, wall regime and validity checks.
    Units(cmd_units::UnitsArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Units(a) => cmd_units::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
